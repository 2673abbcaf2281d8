"""OPC UA writes fuzzed: any value of any type to any writable node is taken or refused with a
Bad status code -- never a server error -- and the run goes on stepping."""

import asyncio
import math
import socket

import pytest

pytest.importorskip("asyncua", reason="the OPC UA server needs the 'opcua' extra")

from asyncua import Client, ua
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drillsim.control import browse
from drillsim.opcua import RigServer

PASSWORD = "fuzz-password-1"
WRITABLE = [
    "SetPoints/WOB",
    "SetPoints/SurfaceRPM",
    "SetPoints/FlowRateIn",
    "SetPoints/ROPLimit",
    "SetPoints/HookVelocity",
    "SetPoints/Toolface",
    "SetPoints/SteeringRatio",
    "SetPoints/SoftTorque",
    "SetPoints/OnBottom",
    "SetPoints/HookVelocityControl",
    "DrillerLimits/WOBMax",
    "DrillerLimits/SurfaceRPMMax",
    "DrillerLimits/ROPMax",
    "Rig/HookLoad",
    "Simulation/Time",  # read-only: refused
]
VALUES = st.one_of(
    st.floats().map(lambda v: ua.Variant(v, ua.VariantType.Double)),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, math.inf, -math.inf, math.nan]).map(
        lambda v: ua.Variant(v, ua.VariantType.Double)
    ),
    st.booleans().map(lambda v: ua.Variant(v, ua.VariantType.Boolean)),
    st.integers(-(2**31), 2**31 - 1).map(lambda v: ua.Variant(v, ua.VariantType.Int32)),
    st.text(max_size=20).map(lambda v: ua.Variant(v, ua.VariantType.String)),
)


class _Rig:
    """A lock-step server and a writing client on one event loop of their own thread."""

    def __init__(self, tmp):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.url = f"opc.tcp://127.0.0.1:{s.getsockname()[1]}"
        self.loop = asyncio.new_event_loop()
        self.rig = RigServer.for_scenario("short", tmp, url=self.url, password=PASSWORD)
        self.run(self.rig.start())
        self.client = Client(self.url)
        self.client.set_user("driller")
        self.client.set_password(PASSWORD)
        self.run(self.client.connect())
        self.nodes = self.run(browse(self.client))
        sim = self.run(self.nodes["Simulation/Time"].get_parent())
        self.sim = sim
        self.advance = self.run(sim.get_child(f"{sim.nodeid.NamespaceIndex}:Advance"))

    def run(self, coro):
        return self.loop.run_until_complete(coro)

    def close(self):
        self.run(self.client.disconnect())
        self.run(self.rig.stop())
        self.loop.close()


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    r = _Rig(tmp_path_factory.mktemp("opcua-fuzz"))
    yield r
    r.close()


@settings(
    max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(key=st.sampled_from(WRITABLE), value=VALUES)
def test_any_write_is_taken_or_refused_and_the_run_goes_on(rig, key, value):
    node = rig.nodes[key]
    try:
        rig.run(node.write_value(value))
    except ua.UaStatusCodeError as exc:  # refused: a Bad status code with its name
        name = type(exc).__name__
        assert name in (
            "BadOutOfRange",
            "BadTypeMismatch",
            "BadNotWritable",
            "BadUserAccessDenied",
        ), name
    sp = rig.rig.runner.controller.setpoints  # whatever was taken is a valid setpoint
    for f in ("wob", "rpm", "flow_rate", "rop_max", "toolface", "steering_ratio"):
        assert math.isfinite(getattr(sp, f))
    t0 = rig.rig.runner.simulator.t
    t, done = rig.run(rig.sim.call_method(rig.advance, ua.Variant(2, ua.VariantType.UInt32)))
    assert done or t == t0 + 2.0  # the run steps on
