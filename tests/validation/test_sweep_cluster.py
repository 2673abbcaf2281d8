"""Sweeps on a Dask cluster of separate processes, and a killed sweep that resumes.

The scheduler and the workers are started by the test as the ``dask`` command-line programs,
bound to loopback; the sweep is driven through ``drillsim sweep`` in another process and
killed with SIGKILL midway.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from drillsim.sweep import read_results, run_sweep

pytestmark = pytest.mark.slow  # sixteen runs of the short well, and a cluster

SPEC = """
name: cluster
scenario: short
driller: roadmap
samples: 4
seed: 11
parameters:
  hole.1.friction: {grid: [0.2, 0.3]}
  formations.0.ucs: {uniform: [10 MPa, 14 MPa]}
"""


def _wait_for(predicate, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def _listening(pid):
    """The (host, port) pairs a process and its children listen on (psutil: distributed's)."""
    import psutil

    root = psutil.Process(pid)
    return [
        tuple(c.laddr)
        for p in (root, *root.children(recursive=True))
        for c in p.net_connections(kind="tcp")
        if c.status == psutil.CONN_LISTEN
    ]


def test_a_sweep_on_a_separate_scheduler_and_workers(tmp_path):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(SPEC)
    info = tmp_path / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    scheduler = subprocess.Popen(
        [
            *dask,
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            # its HTTP server (health, metrics) runs without the dashboard too, by default on
            # 0.0.0.0:8787: on loopback, on a port the system picks
            "--dashboard-address",
            "127.0.0.1:0",
            "--scheduler-file",
            str(info),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    worker = None
    try:
        _wait_for(info.exists, 60, "the scheduler")
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "distributed.cli.dask_worker",
                address,
                "--nworkers",
                "2",
                "--nthreads",
                "1",
                "--no-dashboard",
                "--dashboard-address",  # each worker's HTTP server, as the scheduler's
                "127.0.0.1:0",
                "--host",
                "127.0.0.1",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        df = run_sweep(spec, tmp_path / "out", scheduler=address)
        assert len(df) == 8 and (df["error"] == "").all() and df["td_reached"].all()
        # every port the cluster's processes listen on is on loopback, HTTP servers included
        listening = _listening(scheduler.pid) + _listening(worker.pid)
        assert listening and all(host == "127.0.0.1" for host, _ in listening), listening
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                p.wait(30)


def test_a_killed_sweep_finishes_only_the_missing_runs(tmp_path):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    results = out / "results"
    proc = subprocess.Popen(
        [sys.executable, "-m", "drillsim.cli", "sweep", str(spec), "-o", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        _wait_for(
            lambda: results.is_dir() and len(list(results.glob("run-*.parquet"))) >= 2,
            300,
            "two finished runs",
        )
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its cluster, without warning
        proc.wait(30)
    before = {f.name: f.stat().st_mtime_ns for f in results.glob("run-*.parquet")}
    assert 2 <= len(before) < 8
    seen = []
    df = run_sweep(spec, out, progress=lambda d, n: seen.append((d, n)))
    assert seen[0] == (len(before), 8)  # the rerun starts from what was finished
    assert len(df) == 8 and (df["error"] == "").all()
    after = {f.name: f.stat().st_mtime_ns for f in Path(results).glob("run-*.parquet")}
    assert all(after[name] == t for name, t in before.items())  # finished runs not redone
    assert len(read_results(out)) == 8
