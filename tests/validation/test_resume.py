"""Resume: a run killed with SIGKILL at a random moment, resumed, ends as an uninterrupted run
with the same seed, and nothing recorded before the kill is lost."""

from __future__ import annotations

import json
import os
import pickle
import signal
import sqlite3
import subprocess
import sys
import time
from contextlib import closing

import numpy as np
import pytest

from drillsim.runner import Runner, code_build, make_runner, resume_run, run_scenario
from drillsim.store import RunStore

#: Summary entries that depend on the machine's clock, not on the run.
UNSTABLE = {"run_id", "wall_time_s", "realtime_factor"}


def _stable(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in UNSTABLE}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reference")
    res = run_scenario("short", folder, driller="roadmap")
    store = RunStore(folder)
    log = store.log(res.run_id)
    events = store.events(res.run_id)
    # the seed is recorded and listed, the schema's default where the scenario names none
    assert store.runs()[0]["seed"] == 1
    store.close()
    return res.summary, log, events, folder


def test_resume_in_process_is_the_uninterrupted_run(reference, tmp_path):
    summary, log, events, _ = reference
    r = make_runner("short", tmp_path, driller="roadmap")
    r.checkpoints = False  # only the checkpoint written below, at a known time
    r.start()
    for _ in range(4000):  # past the first connection
        r.step()
    r.checkpoint()
    t_checkpoint = r.simulator.t
    for _ in range(500):  # drilled on after the checkpoint: to be removed and drilled again
        r.step()
    r.writer.commit()
    r.store.db.execute("UPDATE runs SET pid = NULL WHERE id = ?", (r.writer.run_id,))
    r.store.db.commit()
    r.store.close()  # the process "dies" here: no finish
    resumed = Runner.resume(tmp_path, 1)
    assert resumed.simulator.t == t_checkpoint
    res = resumed.run()
    assert _stable(res.summary) == _stable(summary)
    store = RunStore(tmp_path)
    got = store.log(1)
    assert len(got) == len(log)
    # every channel, bit for bit (the log is float32 in the store)
    assert np.array_equal(got.to_numpy(), log.to_numpy(), equal_nan=True)
    got_events = [e for e in store.events(1) if e[1] != "resume"]
    assert got_events == events
    assert store.integrity_ok()
    store.close()


def test_resume_refuses_a_finished_run(reference):
    folder = reference[3]  # the reference run, finished
    with pytest.raises(ValueError, match="finished"):
        resume_run(folder, 1)
    store = RunStore(folder)
    assert store.runs()[0]["state"] == "finished"  # and left as it was
    store.close()


def _interrupted_with_checkpoint(folder, steps_after: int = 300) -> int:
    """A `short` run checkpointed at 600 s, drilled on ``steps_after`` steps and left as a
    dead process leaves it; the log rows it has."""
    r = make_runner("short", folder, driller="roadmap")
    r.checkpoints = False
    r.start()
    for _ in range(600):
        r.step()
    r.checkpoint()
    for _ in range(steps_after):
        r.step()
    r.writer.commit()
    r.store.db.execute("UPDATE runs SET pid = NULL WHERE id = ?", (r.writer.run_id,))
    r.store.db.commit()
    rows = len(r.store.log(1))
    r.store.close()
    return rows


def _rewrite_checkpoint(folder, blob: bytes) -> None:
    with closing(sqlite3.connect(folder / "drillsim.sqlite")) as con, con:  # commits, closes
        con.execute("UPDATE checkpoints SET state = ? WHERE run_id = 1", (blob,))


def _checkpoint_state(folder) -> dict:
    with closing(sqlite3.connect(folder / "drillsim.sqlite")) as con:
        blob = con.execute("SELECT state FROM checkpoints WHERE run_id = 1").fetchone()[0]
    return pickle.loads(blob)


def _left_as_it_was(folder, rows: int) -> None:
    store = RunStore(folder)
    try:
        assert store.runs()[0]["state"] == "interrupted"
        assert len(store.log(1)) == rows  # nothing drilled after the checkpoint was removed
        assert store.integrity_ok()
    finally:
        store.close()


def test_a_checkpoint_records_the_build_that_wrote_it(tmp_path):
    _interrupted_with_checkpoint(tmp_path, steps_after=0)
    build = _checkpoint_state(tmp_path)["build"]
    assert build == code_build()
    assert len(build["code"]) == 64  # a SHA-256 of the package's sources, in hex


@pytest.mark.parametrize(
    "change, message",
    [
        ("another build", "written by drillsim 0.0.1, code 000000000000"),
        ("no build", "written by an earlier drillsim"),
        ("unreadable", "cannot be read"),
    ],
)
def test_resume_refuses_a_checkpoint_of_another_build_and_keeps_the_run(tmp_path, change, message):
    rows = _interrupted_with_checkpoint(tmp_path)
    state = _checkpoint_state(tmp_path)
    if change == "another build":
        state["build"] = {"version": "0.0.1", "code": "0" * 64}
        blob = pickle.dumps(state)
    elif change == "no build":  # as the checkpoints of drillsim before the build was kept
        del state["build"]
        blob = pickle.dumps(state)
    else:
        blob = b"not a pickle"
    _rewrite_checkpoint(tmp_path, blob)
    with pytest.raises(ValueError, match=message) as err:
        Runner.resume(tmp_path, 1)
    assert "run the scenario again" in str(err.value)
    _left_as_it_was(tmp_path, rows)


def _kill_and_resume(folder, delay: float):
    """Start `drillsim run short` in another process, SIGKILL it ``delay`` s after its first
    checkpoint, resume it; the summary of the resumed run."""
    cmd = [
        sys.executable,
        "-m",
        "drillsim",
        "run",
        "short",
        "--store",
        str(folder),
        "--driller",
        "roadmap",
        "--no-exports",
        # paced: the short well's 21,112 simulated s take at least 5.3 s of wall time at
        # 4,000x whatever the machine, so a kill within a second of the first checkpoint (1 s
        # in) comes before the run's end; unpaced it drills in about 2 s on a quiet host, and
        # the kill once came after it had finished. Pacing only sleeps: the numbers are the same
        "--realtime",
        "4000",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    db = folder / "drillsim.sqlite"
    deadline = time.monotonic() + 120.0
    try:
        while time.monotonic() < deadline:  # bounded wait for the first checkpoint
            if db.exists():
                try:
                    with closing(sqlite3.connect(db, timeout=5.0)) as con:
                        if con.execute("SELECT COUNT(*) FROM checkpoints").fetchone()[0]:
                            break
                except sqlite3.OperationalError:
                    pass
            if proc.poll() is not None:
                pytest.fail("the run ended before its first checkpoint")
            time.sleep(0.05)
        time.sleep(delay)
        assert proc.poll() is None, "the run finished before the kill: make the delay shorter"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    store = RunStore(folder)
    before = store.log(1)
    assert store.runs()[0]["state"] == "interrupted"
    assert store.integrity_ok()
    store.close()
    out = folder / "summary.json"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "drillsim",
            "run",
            "--resume",
            "1",
            "--store",
            str(folder),
            "--no-exports",
            "--summary-json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    store = RunStore(folder)
    after = store.log(1)
    assert store.runs()[0]["state"] == "finished"
    assert store.integrity_ok()
    store.close()
    return json.loads(out.read_text()), before, after


def test_sigkill_then_resume_gives_the_same_summary(reference, tmp_path):
    summary, log, _, _ = reference
    # a random moment of the run: within the first second after its first checkpoint (a
    # checkpoint every CHECKPOINT_EVERY = 1 s of wall time), so that the kill comes before the
    # run's end (paced to at least 5.3 s: _kill_and_resume)
    delay = float(np.random.default_rng().uniform(0.0, 1.0))
    got, before, after = _kill_and_resume(tmp_path, delay)
    assert _stable({k: v for k, v in got.items() if k != "outputs"}) == _stable(summary), delay
    # nothing recorded before the kill is lost: its rows are all there, unchanged
    n = len(before)
    assert n > 0
    assert np.array_equal(after.to_numpy()[: n - 1], before.to_numpy()[: n - 1], equal_nan=True)
    assert np.array_equal(after.to_numpy(), log.to_numpy(), equal_nan=True)
