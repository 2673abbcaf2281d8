"""Golden runs: the simulator, its drillers and the run loop give the same numbers as before.

A safety net for changes that must not change behaviour (a refactoring): the ``short``
scenario's 1 Hz log and its events, with the automated and the roadmap driller, are compared
with the stored ones (same seed), and the default scenario's summary to its printed precision.

The log is compared through a SHA-256 of every value rounded to 10 significant digits, the
events exactly; a sample of the rows is stored beside the hash so that a failure says where the
runs part. A change that alters the numbers on purpose regenerates the files, in its own
commit that says why::

    python tests/validation/test_golden_run.py            # writes tests/validation/golden/

Determinism is tested here too, beside the golden run it shares: one scenario and one seed
give the same log on every run, bit for bit, and another seed does not. The golden run of the
``short`` well with the automated driller is run a second time in a fresh store; every
simulated channel of the 1 Hz log is compared through a SHA-256 of its raw float64 bytes (the
store keeps no wall-clock column in the log), and the events exactly. The seed is recorded
with the run.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from drillsim.runner import run_scenario
from drillsim.scenario import load_scenario
from drillsim.store import RunStore

GOLDEN = Path(__file__).with_name("golden")
SAMPLE_EVERY = 250  # rows kept in the golden file to locate a difference [s of log]
#: Summary entries that depend on the machine, not on the physics.
UNSTABLE = {"run_id", "wall_time_s", "realtime_factor"}


def _digest(frame) -> str:
    values = np.asarray(frame.to_numpy(dtype=float))
    text = "\n".join(",".join(f"{v:.10g}" for v in row) for row in values)
    header = ",".join(frame.columns)
    return hashlib.sha256((header + "\n" + text).encode()).hexdigest()


def capture(scenario: str, driller: str, folder) -> dict:
    """The run's log digest, a sample of its rows, its events and its summary."""
    return _captured(run_scenario(scenario, folder, driller=driller), folder)


def _captured(res, folder) -> dict:
    """:func:`capture` of a run ``res`` done in ``folder``."""
    store = RunStore(folder)
    log = store.log(res.run_id)
    events = [[round(t, 6), kind, msg] for t, kind, msg in store.events(res.run_id)]
    store.close()
    sample = log.iloc[::SAMPLE_EVERY]
    return {
        "columns": list(log.columns),
        "rows": len(log),
        "digest": _digest(log),
        "sample_index": [float(x) for x in sample.index],
        "sample": [[float(f"{v:.10g}") for v in row] for row in sample.to_numpy(dtype=float)],
        "events": events,
        "summary": {k: v for k, v in res.summary.items() if k not in UNSTABLE},
    }


def _compare(got: dict, want: dict) -> None:
    assert got["columns"] == want["columns"]
    assert got["rows"] == want["rows"]
    if got["digest"] != want["digest"]:
        for t, a, b in zip(want["sample_index"], got["sample"], want["sample"], strict=False):
            # NaN (a channel not read in that state) equals NaN here, as it does in the digest
            differ = [
                c
                for c, x, y in zip(got["columns"], a, b, strict=True)
                if x != y and not (np.isnan(x) and np.isnan(y))
            ]
            assert not differ, f"first sampled difference at t = {t} s in {differ}"
        pytest.fail("the log differs between the sampled rows")
    assert got["events"] == want["events"]
    assert got["summary"] == want["summary"]


@pytest.fixture(scope="module")
def short_auto(tmp_path_factory):
    """The ``short`` well with the automated driller, run once for the module: its folder and
    result (the golden comparison and the determinism test's first run)."""
    folder = tmp_path_factory.mktemp("short-auto")
    return folder, run_scenario("short", folder, driller="auto")


@pytest.mark.parametrize("driller", ["auto", "roadmap"])
def test_short_run_is_unchanged(tmp_path, driller, request):
    want = json.loads((GOLDEN / f"short-{driller}.json").read_text())
    if driller == "auto":
        folder, res = request.getfixturevalue("short_auto")
        got = _captured(res, folder)
    else:
        got = capture("short", driller, tmp_path)
    _compare(got, want)


def _raw_digest(values: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(values, dtype=np.float64)).hexdigest()


def _raw(folder, run_id) -> tuple:
    """A run's log as raw float64 bytes: (digest, columns, events, recorded seed, values)."""
    store = RunStore(folder)
    try:
        log = store.log(run_id)
        values = log.to_numpy(dtype=np.float64)
        events = store.events(run_id)
        recorded_seed = store.runs()[-1]["seed"]
    finally:
        store.close()
    return _raw_digest(values), list(log.columns), events, recorded_seed, values


def _seeded_run(folder, seed, max_time=None):
    sc = load_scenario("short")
    data = sc.model_dump()
    data["simulation"]["seed"] = seed
    if max_time is not None:
        data["simulation"]["max_time"] = max_time
    return _raw(folder, run_scenario(load_scenario(data), folder, driller="auto").run_id)


def test_same_seed_same_log_bit_for_bit(tmp_path, short_auto):
    seed = load_scenario("short").simulation.seed
    a = _raw(short_auto[0], short_auto[1].run_id)
    b = _seeded_run(tmp_path / "b", seed)
    assert a[1] == b[1]
    assert a[0] == b[0]  # every channel, every sample, to the last bit
    assert a[2] == b[2]  # the same events at the same times
    assert a[3] == b[3] == seed  # the seed is recorded with the run
    # another seed: its first hour (the whole well is not needed to tell the noise apart)
    # against the same hour of the first run
    c = _seeded_run(tmp_path / "c", seed + 1, max_time=3600.0)
    n = len(c[4])
    assert 0 < n < len(a[4])
    assert _raw_digest(a[4][:n]) == _raw_digest(b[4][:n])
    assert c[0] != _raw_digest(a[4][:n])  # the sensors' noise follows the seed


@pytest.mark.slow
def test_default_summary_is_unchanged(tmp_path):
    want = json.loads((GOLDEN / "default-summary.json").read_text())
    res = run_scenario("default", tmp_path)
    got = {k: v for k, v in res.summary.items() if k not in UNSTABLE}
    assert got == want


@pytest.mark.slow
def test_a_first_run_on_an_empty_kernel_cache_is_the_golden_run(tmp_path):
    # `drillsim run` on a machine whose numba cache is empty: the warm-up compiles the kernels
    # on two cores (drillsim.warmup), the helper's half read back from the cache by the run;
    # the same code, so the golden numbers to the last digit
    want = json.loads((GOLDEN / "short-auto.json").read_text())
    store = tmp_path / "store"
    cmd = [sys.executable, "-m", "drillsim", "run", "short", "--driller", "auto"]
    out = subprocess.run(
        [*cmd, "--store", str(store), "--no-exports"],
        capture_output=True,
        text=True,
        env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "COLUMNS": "200"},
        timeout=900,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    assert re.search(r"compiled \d+ kernels in [\d.]+ s on two cores", out.stdout), out.stdout
    rs = RunStore(store)
    run = rs.runs()[-1]
    rs.close()
    res = SimpleNamespace(run_id=run["run_id"], summary=run["summary"])
    _compare(_captured(res, store), want)


def _write() -> None:
    GOLDEN.mkdir(exist_ok=True)
    for driller in ("auto", "roadmap"):
        with tempfile.TemporaryDirectory() as d:
            out = capture("short", driller, d)
        (GOLDEN / f"short-{driller}.json").write_text(json.dumps(out, indent=0) + "\n")
    with tempfile.TemporaryDirectory() as d:
        s = run_scenario("default", d).summary
    summary = {k: v for k, v in s.items() if k not in UNSTABLE}
    (GOLDEN / "default-summary.json").write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    sys.exit(_write())
