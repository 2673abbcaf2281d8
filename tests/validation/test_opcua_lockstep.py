"""The short well drilled to TD through OPC UA: the server in another process (`drillsim serve
--opcua`), the built-in automated driller as an asyncua client here, in lock-step. Its misses
and final depth equal an in-process run's with the same seed (the scenario's)."""

import asyncio
import socket

import pytest

pytest.importorskip("asyncua", reason="the OPC UA server needs the 'opcua' extra")

from drillsim.control import drive
from drillsim.runner import run_scenario

PASSWORD = "lockstep-password"


@pytest.mark.slow
def test_short_to_td_through_opcua_equals_in_process(tmp_path, serve_process):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"opc.tcp://127.0.0.1:{port}"
    serve_process(
        [
            "short",
            "--opcua",
            url,
            "--no-display",
            "--opcua-password",
            PASSWORD,
            "--store",
            tmp_path / "ua",
        ],
        r"OPC UA: opc\.tcp://",
    )
    summary = asyncio.run(drive(url, "auto", password=PASSWORD))
    ref = run_scenario("short", tmp_path / "ref").summary
    assert summary["td_reached"] and ref["td_reached"]
    # equal, not close: the same readings give the same setpoints, step by step
    assert summary["final_md_m"] == ref["final_md_m"]
    assert summary["simulated_time_s"] == ref["simulated_time_s"]
    assert summary["targets"] == ref["targets"]
    # the lock-step server stays up for its clients after TD, and says so
    said = serve_process.expect(r"run (\d+) ended at TD, ([\d,.]+) m MD: .* until Ctrl-C")
    # printed with one decimal: half of its last digit
    assert float(said.group(2).replace(",", "")) == pytest.approx(ref["final_md_m"], abs=0.05)
