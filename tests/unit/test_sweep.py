"""Sweeps: the spec, the plan of runs, and (marked slow) a sweep of 4 short runs on a Dask
LocalCluster."""

import contextlib
import socket

import pandas as pd
import pytest
import yaml

from drillsim.sweep import (
    SweepError,
    load_spec,
    plan_runs,
    read_results,
    run_one,
    run_scenarios,
    run_sweep,
    sweep_report,
)

SPEC = {
    "name": "t",
    "scenario": "short",
    "driller": "roadmap",
    "samples": 4,
    "seed": 3,
    "parameters": {
        "hole.1.friction": {"grid": [0.2, 0.3]},
        "formations.0.ucs": {"uniform": ["10 MPa", "14 MPa"]},
        "mud.density": {"choice": ["1.15 sg", "1.2 sg"]},
    },
}


def test_plan_is_the_grid_times_the_draws_and_follows_the_seed():
    spec = load_spec(SPEC)
    runs = plan_runs(spec)
    assert len(runs) == 2 * 4
    assert [r["hole.1.friction"] for r in runs] == [0.2] * 4 + [0.3] * 4
    ucs = [float(r["formations.0.ucs"].split()[0]) for r in runs]
    assert all(10.0 <= u <= 14.0 for u in ucs) and len(set(ucs)) == 8
    assert {r["mud.density"] for r in runs} <= {"1.15 sg", "1.2 sg"}
    assert plan_runs(load_spec(SPEC)) == runs  # the same seed, the same plan
    other = plan_runs(load_spec({**SPEC, "seed": 4}))
    assert other != runs
    # every run is a valid scenario, its fields set in SI by the schema
    scs = run_scenarios(spec, runs)
    assert scs[0]["formations"][0]["ucs"] == runs[0]["formations.0.ucs"]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        ({"parameters": {"hole.9.friction": {"grid": [0.2]}}}, "no item '9'"),
        ({"parameters": {"bit.nonsense.x": {"grid": [1]}}}, "no field 'nonsense'"),
        ({"parameters": {"bit.aggressiveness": {"lognormal": [1, 2]}}}, "grid, uniform"),
        ({"parameters": {"bit.aggressiveness": {"uniform": [2, 1]}}}, "low must be below"),
        ({"parameters": {"formations.0.ucs": {"uniform": ["1 cubit", "2 cubit"]}}}, "cubit"),
        # bounds in units of different dimensions: once a UnitError that named no field
        (
            {"parameters": {"roadmap.0.wob": {"uniform": ["100 kN", "12 psi"]}}},
            r"roadmap\.0\.wob\.uniform: '12 psi' cannot be compared with '100 kN'",
        ),
        ({"driller": "manual"}, "driller"),
        ({"samples": 0}, "samples"),
        ({"colour": "red"}, "unknown sweep field"),
        # once a ScenarioError traceback from the CLI when the runs were made
        ({"scenario": "nosuch"}, r"'nosuch' is not a built-in scenario \(bent-motor"),
        ({"scenario": "nowhere/missing.yaml"}, r"scenario: no file '.*missing\.yaml'"),
        ({"scenario": ["short"]}, "scenario must be a built-in name or a .yaml file"),
    ],
)
def test_bad_specs_are_refused_naming_the_field(edit, message):
    with pytest.raises(SweepError, match=message):
        load_spec({**SPEC, **edit})


def test_uniform_bounds_in_two_units_are_read_as_the_scenario_reads_them():
    # the high bound converted to the low one's unit: 3 Hz of a shaft is 180 rev/min (ISO
    # 80000-3, a turn a second), 2,000 psi is 13.79 MPa (NIST: 1 psi = 6894.757 Pa)
    spec = load_spec({**SPEC, "parameters": {"roadmap.0.rpm": {"uniform": ["100 rpm", "3 Hz"]}}})
    # pytest's default 1e-6 relative: the conversion is exact but for rounding
    assert spec.parameters["roadmap.0.rpm"] == ("uniform", [100.0, pytest.approx(180.0), "rpm"])
    spec = load_spec(
        {**SPEC, "parameters": {"formations.0.ucs": {"uniform": ["10 MPa", "2000 psi"]}}}
    )
    low, high, unit = spec.parameters["formations.0.ucs"][1]
    assert (low, unit) == (10.0, "MPa")
    assert high == pytest.approx(2000 * 6894.757293168e-6, rel=1e-12)  # exact factor


def test_a_spec_that_cannot_be_read_is_a_sweep_error_naming_it(tmp_path):
    # a binary file once escaped as UnicodeDecodeError's traceback, and a folder was read as
    # the YAML text of its own name ("a sweep spec is a mapping")
    junk = tmp_path / "junk.yaml"
    junk.write_bytes(bytes(range(128, 256)) * 4)
    with pytest.raises(SweepError, match=r"'.*junk\.yaml' cannot be read"):
        load_spec(junk)
    broken = tmp_path / "broken.yaml"
    broken.write_text("parameters: [1, 2\n")
    with pytest.raises(SweepError, match=r"broken\.yaml' cannot be read"):
        load_spec(broken)
    with pytest.raises(SweepError, match="is a folder"):
        load_spec(tmp_path)
    with pytest.raises(SweepError, match="not YAML"):
        load_spec("parameters: [1, 2")
    # YAML text longer than a file name may be is still read as YAML, not as a path
    long = yaml.safe_dump({**SPEC, "name": "x" * 5000})
    assert load_spec(long).name == "x" * 5000
    # the base scenario's file, read when the runs are made
    bad_base = tmp_path / "base.yaml"
    bad_base.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(SweepError, match=r"scenario '.*base\.yaml' cannot be read"):
        spec = load_spec({**SPEC, "scenario": str(bad_base)})
        run_scenarios(spec, plan_runs(spec))


def test_a_run_outside_the_schema_is_refused_before_anything_runs(tmp_path):
    spec = load_spec({**SPEC, "parameters": {"bit.aggressiveness": {"grid": [0.8, 50.0]}}})
    # four draws per grid point: runs 4-7 carry the bad value; the first is named, with the field
    with pytest.raises(SweepError, match=r"run 4 .*bit\.aggressiveness"):
        run_sweep(spec, tmp_path)
    assert not (tmp_path / "results").exists()


def test_a_failing_run_is_recorded_not_raised(tmp_path):
    row = run_one(3, {"name": "broken"}, str(tmp_path), "auto", None)
    assert row["run_index"] == 3 and row["error"].startswith("ScenarioError")


@pytest.mark.slow  # a two-worker Dask cluster started and four wells drilled: 11-12 s
def test_four_short_runs_on_a_local_cluster_and_the_report(tmp_path, short_55m):
    # the sweep's machinery is what is tested: four runs of the 55 m well (two draws at each
    # of the grid's two points), two at a time on the two workers
    base = tmp_path / "short-55m.yaml"
    base.write_text(yaml.safe_dump(short_55m))
    seen = []
    spec = {**SPEC, "samples": 2, "scenario": base}
    # Dask's default HTTP port held by someone else, as another cluster on the machine does: the
    # sweep must not depend on it being free (if it is taken already, that is the same case)
    with socket.socket() as other:
        with contextlib.suppress(OSError):
            other.bind(("127.0.0.1", 8787))
            other.listen()
        df = run_sweep(spec, tmp_path, workers=2, progress=lambda d, n: seen.append((d, n)))
    assert len(df) == 4 and (df["error"] == "").all()
    assert df["td_reached"].all()
    assert seen[-1] == (4, 4)
    # the results are a Parquet dataset other tools read; the parameters beside the figures
    again = pd.read_parquet(tmp_path / "results")
    assert len(again) == 4 and "param:hole.1.friction" in again.columns
    assert (tmp_path / "runs" / "run-0003").is_dir()
    # a rerun finds everything done and runs nothing
    seen.clear()
    run_sweep(spec, tmp_path, workers=1, progress=lambda d, n: seen.append((d, n)))
    assert seen == [(4, 4)]
    page = sweep_report(tmp_path).read_text()
    assert "Spearman" in page and page.count("<img") == 3
    # another sweep in the same folder is refused
    with pytest.raises(SweepError, match="another sweep"):
        run_sweep({**spec, "seed": 9}, tmp_path)
    assert len(read_results(tmp_path)) == 4
