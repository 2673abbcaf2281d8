"""The simulator end to end: drill the short scenario, kill a run, read what was kept."""

import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from contextlib import closing

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.interface import RigState
from drillsim.store import RunStore

runner = CliRunner()

SUMMARY_KEYS = {
    "run_id",
    "scenario",
    "td_reached",
    "final_md_m",
    "simulated_time_s",
    "wall_time_s",
    "realtime_factor",
    "average_rop_m_per_h",
    "targets",
    "limit_violations",
    "events",
}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """``drillsim run short`` once, with its exports: the store and the summary. The tests
    below read it; one that writes into the store works on a copy."""
    folder = tmp_path_factory.mktemp("short-run")
    store = folder / "runs"
    summary = folder / "summary.json"
    res = runner.invoke(
        app, ["run", "short", "--store", str(store), "--summary-json", str(summary)]
    )
    assert res.exit_code == 0, res.output
    (folder / "output.txt").write_text(res.output)  # what the engineer saw printed
    return store, json.loads(summary.read_text())


def test_short_scenario_to_td_with_store_exports_and_report(short_run, tmp_path):
    store, s = short_run
    # the printed summary gives each target's miss with its unit (the table once read "[m]"
    # as a style tag and printed the row without it)
    printed = (store.parent / "output.txt").read_text()
    for tg in s["targets"]:
        assert f"miss distance, target {tg['name']} (m)" in printed
        assert f"{tg['miss_distance_m']:.2f}" in printed
    assert SUMMARY_KEYS <= set(s)
    assert s["td_reached"] and s["limit_violations"] == 0
    assert s["final_md_m"] == pytest.approx(s["planned_td_m"], abs=0.5)
    # the roadmap driller steers by a simple rule: inside the 10 m target radius
    assert s["targets"][0]["miss_distance_m"] < 10.0
    assert s["realtime_factor"] > 100  # a floor for CI, not the benchmark figure
    out = store / f"run-{s['run_id']}"
    log = pd.read_csv(out / "log.csv")
    # 1 Hz log with UTC ISO-8601 timestamps to the millisecond, units in the names
    assert log["Time [UTC]"].str.match(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z").all()
    assert np.allclose(np.diff(log["Elapsed [s]"]), 1.0)
    assert {"Hookload [kN]", "WOB [kN]", "ROP [m/h]", "SPP [kPa]"} <= set(log.columns)
    report = (out / "report.html").read_text()
    assert "<img src='data:image/png;base64," in report
    # an engineer's report: the pages, the summary by name with its units, the inputs
    for heading in (
        "Time-depth",
        "Depth tracks",
        "ECD window and bit wear",
        "Direction against the plan",
        "Broomstick",
        "Inputs",
    ):
        assert f"<h2>{heading}</h2>" in report
    assert "<td>average on-bottom ROP</td>" in report and "<td>m/h</td>" in report
    assert "average_rop_m_per_h" not in report
    survey = pd.read_csv(out / "survey.csv")
    assert survey["Station"].iloc[-1] == "bit (projected)"
    assert survey["MD [m]"].iloc[-1] == pytest.approx(s["final_md_m"], abs=0.01)
    for fmt, suffix in (("parquet", "parquet"), ("las", "las"), ("survey", "csv")):
        target = tmp_path / f"x.{suffix}"
        r = runner.invoke(
            app,
            ["export", str(s["run_id"]), "--store", str(store), "--format", fmt, "-o", str(target)],
        )
        assert r.exit_code == 0, r.output
        assert target.stat().st_size > 400
    assert pd.read_parquet(tmp_path / "x.parquet").shape[0] == log.shape[0]
    import lasio

    las = lasio.read(tmp_path / "x.las")
    assert "HOOKLOAD" in las.keys()
    # after each accepted survey the driller reported the bit against the plan and re-planned
    st = RunStore(store)
    reports = [json.loads(msg) for _, kind, msg in st.events(s["run_id"]) if kind == "survey"]
    assert reports and {
        "distance_to_plan_m",
        "direction_to_plan_deg",
        "dls_to_next_target",
        "replanned",
    } <= set(reports[0])
    assert all(r["distance_to_plan_m"] < 5.0 for r in reports)
    accepted = [row[4] for row in st.surveys(s["run_id"])]
    assert len(accepted) >= 4 and sum(accepted) >= 3  # QC rejects the odd station, not most
    st.close()
    listed = json.loads(runner.invoke(app, ["runs", "--store", str(store), "--json"]).output)
    assert listed[0]["state"] == "finished"
    # the table beside it: the simulated time's column says its unit, and every column is
    # whole in 80 columns (rich shortens a squeezed cell with an ellipsis)
    table = runner.invoke(app, ["runs", "--store", str(store)]).output
    assert "sim. (h)" in table and "\u2026" not in table
    assert listed[0]["started_utc"][:16].replace("T", " ") in table
    assert "finished" in table and "samples" in table
    assert f"{listed[0]['samples']:,}" in table  # 21,111 samples, grouped as the other tables
    r = runner.invoke(app, ["report", "99", "--store", str(store)])
    assert r.exit_code == 2 and "no run 99" in r.output
    # by default the outputs go beside the run in the store, not into the working directory
    r = runner.invoke(app, ["export", str(s["run_id"]), "--store", str(store)])
    assert r.exit_code == 0 and (out / "log.csv").stat().st_size > 400


def test_sigkill_keeps_what_was_committed(tmp_path):
    store = tmp_path / "runs"
    env = dict(os.environ)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "drillsim.cli",
            "run",
            "default",
            "--store",
            str(store),
            "--no-exports",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
    )
    db = store / RunStore.FILE
    deadline = time.time() + 120
    samples = 0
    try:
        while time.time() < deadline:
            time.sleep(0.5)
            if db.exists():
                try:
                    con = sqlite3.connect(db, timeout=5)
                    samples = con.execute("SELECT COUNT(*) FROM log").fetchone()[0]
                    con.close()
                except sqlite3.OperationalError:
                    continue
                if samples > 3000:
                    break
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert samples > 3000, "the run did not get going"
    st = RunStore(store)
    run = st.runs()[0]
    assert run["state"] == "interrupted"
    assert st.integrity_ok()
    log = st.log(run["run_id"])
    assert len(log) >= samples  # nothing committed was lost
    # the log is whole: one row per simulated second, no gap, up to the last commit
    assert np.allclose(np.diff(log.index.to_numpy()), 1.0)
    st.close()


def test_one_ctrl_c_stops_a_run_cleanly(tmp_path):
    # SIGINT, as a terminal sends on Ctrl-C: no traceback, the run kept as interrupted, and
    # the way to its report said
    store = tmp_path / "runs"
    proc = subprocess.Popen(
        [sys.executable, "-m", "drillsim.cli", "run", "default", "--store", str(store)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    db = store / RunStore.FILE
    deadline = time.time() + 120
    rows = 0
    while time.time() < deadline and rows < 600 and proc.poll() is None:
        # drilling: ten simulated minutes of its log committed (bounded wait)
        time.sleep(0.2)
        if db.exists():
            try:
                with closing(sqlite3.connect(db, timeout=5.0)) as con:
                    rows = con.execute("SELECT COUNT(*) FROM log").fetchone()[0]
            except sqlite3.OperationalError:  # the tables not made yet
                pass
    assert rows >= 600, "the run did not start drilling"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err and "drillsim report 1" in err
    st = RunStore(store)
    assert st.runs()[0]["state"] == "interrupted"
    st.close()


def test_every_event_is_recorded(short_run):
    store, s = short_run
    st = RunStore(store)
    kinds = [k for _, k, _ in st.events(s["run_id"])]
    st.close()
    # the simulator's events (each connection, TD) and the driller's (each survey report)
    assert kinds.count("connection") >= 4 and kinds.count("td") == 1
    assert kinds.count("survey") >= 3
    assert s["events"] == len(kinds)


def test_logged_mse_does_not_swing_with_the_stick_slip(tmp_path):
    from drillsim.runner import run_scenario
    from drillsim.scenario import load_scenario

    # the roadmap pair of the short well sits in full stick-slip (SSS ~1.1): the bit speed
    # oscillates around its mean while the ROP and TOB are those of the mean speed. Teale's
    # MSE of that consistent pair is steady; pairing the ROP with the oscillating speed made
    # it follow the bit speed (correlation ~1). The first hour holds an hour of it (3,561 s
    # over SSS 0.5; the whole well adds no other state to the pairing)
    data = load_scenario("short").model_dump()
    data["simulation"]["max_time"] = 3600.0
    res = run_scenario(load_scenario(data), tmp_path, driller="roadmap")
    st = RunStore(tmp_path)
    log = st.log(res.run_id)
    st.close()
    slipping = log[(log["rig_state [-]"] == RigState.ROTATING) & (log["sss [-]"] > 0.5)]
    assert len(slipping) > 300  # a stick-slip stretch long enough to measure on
    corr = np.corrcoef(slipping["mse [Pa]"], slipping["bit_rpm [rpm]"])[0, 1]
    assert abs(corr) < 0.3  # measured 0.01; any pairing with the oscillation gives > 0.9


def test_exports_in_the_users_units_by_time_and_by_depth(short_run, tmp_path):
    import lasio

    store = tmp_path / "runs"
    shutil.copytree(short_run[0], store)  # the exports below rewrite the run's own files
    assert short_run[1]["run_id"] == 1
    out = store / "run-1"
    for fmt in ("csv", "parquet", "las", "las-depth"):
        r = runner.invoke(
            app, ["export", "1", "--store", str(store), "--format", fmt, "--units", "field"]
        )
        assert r.exit_code == 0, r.output
    csv = pd.read_csv(out / "log.csv")
    # field units in the names, the same numbers as the SI log converted (exact factors)
    assert {"Hookload [klbf]", "SPP [psi]", "Flow In [gpm]", "ROP [ft/h]", "ECD [ppg]"} <= set(
        csv.columns
    )
    st = RunStore(store)
    si = st.log(1)
    st.close()
    np.testing.assert_allclose(
        csv["Hookload [klbf]"].to_numpy(),
        si["hookload [N]"].to_numpy() / 4448.2216152605,
        rtol=1e-5,
    )  # the CSV's six significant figures
    assert set(csv["Rig State Name"]) >= {"rotating", "off_bottom", "connection_slips"}
    parquet = pd.read_parquet(out / "log.parquet")
    assert str(parquet["Time [UTC]"].dtype).startswith("datetime64")
    deep = lasio.read(out / "log-depth.las")  # read by an independent LAS reader
    assert deep.curves[0].mnemonic == "DEPT" and deep.curves[0].unit == "ft"
    depth = deep.index
    assert np.all(np.diff(depth) > 0) and depth[-1] > depth[0] + 300.0  # 150 m of hole
    assert "Rig state codes" in (out / "log-depth.las").read_text()
