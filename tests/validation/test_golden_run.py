"""Golden runs: the simulator, its drillers and the run loop give the same numbers as before.

A safety net for changes that must not change behaviour (a refactoring): the ``short``
scenario's 1 Hz log and its events, with the automated and the roadmap driller, are compared
with the stored ones (same seed), and the default scenario's summary to its printed precision.

The log is compared through a SHA-256 of every value rounded to 10 significant digits, the
events exactly; a sample of the rows is stored beside the hash so that a failure says where the
runs part. A change that alters the numbers on purpose regenerates the files, in its own
commit that says why::

    python tests/validation/test_golden_run.py            # writes tests/validation/golden/
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from drillsim.runner import run_scenario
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
    res = run_scenario(scenario, folder, driller=driller)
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


@pytest.mark.parametrize("driller", ["auto", "roadmap"])
def test_short_run_is_unchanged(tmp_path, driller):
    want = json.loads((GOLDEN / f"short-{driller}.json").read_text())
    _compare(capture("short", driller, tmp_path), want)


@pytest.mark.slow
def test_default_summary_is_unchanged(tmp_path):
    want = json.loads((GOLDEN / "default-summary.json").read_text())
    res = run_scenario("default", tmp_path)
    got = {k: v for k, v in res.summary.items() if k not in UNSTABLE}
    assert got == want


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
