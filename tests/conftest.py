"""Shared test fixtures: the reference-data folder and seeded random generators."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED_DATA = Path(os.environ.get("DRILLSIM_SHARED_DATA", ROOT.parent / "shared" / "data"))


def shared_path(*parts: str) -> Path:
    """A path under the reference data folder; skips the test when it is absent."""
    path = SHARED_DATA.joinpath(*parts)
    if not path.exists():
        pytest.skip(
            f"reference data not found at {path} (the ../shared/data folder beside the "
            "project, or DRILLSIM_SHARED_DATA); these validation cases need it"
        )
    return path


@pytest.fixture
def short_55m() -> dict:
    """The ``short`` well's scenario data cut to 55 m below the shoe (its target 50 m under
    the kickoff): a whole run to TD in a third of the short well's simulated time, for tests
    of what runs a well rather than of the well (a sweep's machinery, an episode)."""
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["name"] = "short-55m"
    data["well"]["targets"][0].update(tvd="1250 m", north="1 m", east="0.5 m")
    data["well"]["hold_after"] = "5 m"
    return data


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


@pytest.fixture
def serve_process():
    """Start ``drillsim serve ARGS`` in a process of its own: ``start(args, pattern)`` waits
    (up to 120 s) for a line of its output matching the regular expression ``pattern`` and
    returns the match; ``start.expect(pattern)`` waits likewise for a later line of the last
    process started. Every process started is stopped at the end of the test."""
    import queue
    import re
    import subprocess
    import sys
    import threading
    import time

    procs = []  # (process, its output's lines as its reader thread puts them, the thread)

    def expect(pattern, what="printed the line expected"):
        proc, lines, _ = procs[-1]
        end = time.perf_counter() + 120
        while (left := end - time.perf_counter()) > 0:
            try:
                line = lines.get(timeout=left)
            except queue.Empty:
                break
            if line is None:  # the process closed its output
                break
            m = re.search(pattern, line)
            if m:
                return m
        pytest.fail(f"drillsim {' '.join(proc.args[3:])} never {what} ({pattern!r})")

    def read(stream, lines):
        for line in stream:
            lines.put(line)
        lines.put(None)

    def start(args, pattern):
        proc = subprocess.Popen(
            [sys.executable, "-m", "drillsim.cli", "serve", *map(str, args)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        lines = queue.Queue()
        # the output read as it comes, so that a wait has its timeout and a server that
        # prints much never blocks on a full pipe
        reader = threading.Thread(target=read, args=(proc.stdout, lines), daemon=True)
        reader.start()
        procs.append((proc, lines, reader))
        return expect(pattern, "started")

    start.expect = expect
    yield start
    for proc, _, reader in procs:
        proc.terminate()
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(30)
        reader.join(30)  # the output's end, now the process is gone
        proc.stdout.close()


#: Unit modules that drill whole wells or start other processes (servers, a Dask cluster):
#: shared out first with the validation modules.
_LONG_UNIT_MODULES = (
    "tests/unit/test_opcua.py",
    "tests/unit/store/test_store_faults.py",
    "tests/unit/test_sweep.py",
    "tests/unit/test_gym.py",
    "tests/unit/display/test_session.py",
    "tests/unit/io/test_wits.py",
)


def pytest_collection_modifyitems(session, config, items):
    """The validation modules (whole runs of a well) and the long unit modules before the
    other unit modules, each module's tests in their own order: the processes that share the
    tests out by module (pytest-xdist's ``--dist loadfile``, in this order with
    ``--no-loadscope-reorder``; by default xdist would hand out the modules with the most
    tests first, whatever their length) then start on the long ones and finish together on
    the short ones."""

    def rank(item):
        path = item.nodeid.split("::")[0]
        if path.startswith("tests/validation/"):
            return 0
        return 1 if path in _LONG_UNIT_MODULES else 2

    items.sort(key=rank)
