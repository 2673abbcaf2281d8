"""The short well drilled to TD through OPC UA: the server in another process (`drillsim serve
--opcua`), the built-in automated driller as an asyncua client here, in lock-step. Its misses
and final depth equal an in-process run's with the same seed (the scenario's)."""

import asyncio
import re
import socket
import subprocess
import sys
import time

import pytest

pytest.importorskip("asyncua", reason="the OPC UA server needs the 'opcua' extra")

from drillsim.control import drive
from drillsim.runner import run_scenario

PASSWORD = "lockstep-password"


@pytest.mark.slow
def test_short_to_td_through_opcua_equals_in_process(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"opc.tcp://127.0.0.1:{port}"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "drillsim.cli",
            "serve",
            "short",
            "--opcua",
            url,
            "--no-display",
            "--opcua-password",
            PASSWORD,
            "--store",
            str(tmp_path / "ua"),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        t0 = time.perf_counter()
        while True:
            line = proc.stdout.readline()
            assert line or proc.poll() is None, "drillsim serve --opcua ended"
            if re.search(r"OPC UA: opc\.tcp://", line):
                break
            assert time.perf_counter() - t0 < 120, "the OPC UA server did not start"
        summary = asyncio.run(drive(url, "auto", password=PASSWORD))
    finally:
        proc.terminate()
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(30)
        proc.stdout.close()
    ref = run_scenario("short", tmp_path / "ref").summary
    assert summary["td_reached"] and ref["td_reached"]
    # equal, not close: the same readings give the same setpoints, step by step
    assert summary["final_md_m"] == ref["final_md_m"]
    assert summary["simulated_time_s"] == ref["simulated_time_s"]
    assert summary["targets"] == ref["targets"]
