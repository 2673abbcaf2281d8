"""The display's writes fuzzed: any JSON body to any write endpoint gets an answer -- accepted,
or refused with a 4xx status and a reason -- never a server error, and the run goes on."""

import json

import pytest

pytest.importorskip("fastapi", reason="the display needs the 'display' extra")
pytest.importorskip("httpx2", reason="Starlette's test client needs httpx2")

from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drillsim.display.app import create_app
from drillsim.display.session import LiveSession
from drillsim.runner import make_runner

TOKEN = "fuzz-token-0123"
# the names the endpoints know, so that the fuzz reaches the validation and not only the
# unknown-field refusal
NAMES = [
    "wob_max",
    "rpm_max",
    "rop_max",
    "torque_max",
    "dp_max",
    "wob",
    "rpm",
    "flow_rate",
    "wob_min",
    "speed",
    "on",
    "event",
    "from_md",
    "x",
]
VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**12), 10**12)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.sampled_from(["45 kN", "120 rpm", "30 m/h", "7 kPa", "nan", "-1 kN", "1e400 N", ""])
    | st.text(max_size=12),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=6,
)
BODIES = st.one_of(
    st.dictionaries(st.sampled_from(NAMES), VALUES, max_size=3).map(json.dumps),
    VALUES.map(json.dumps),
    st.text(max_size=40),
)
PATHS = [
    "/api/limits",
    "/api/roadmap",
    "/api/speed",
    "/api/mitigation",
    "/api/optimiser",
    "/api/events/0/ack",
    "/api/events/-1/ack",
    "/api/run/resume",
]


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    s = LiveSession(make_runner("short", tmp_path_factory.mktemp("fuzz")), speed=2000.0)
    s.start()
    s.wait_started()
    with TestClient(create_app(s, TOKEN)) as c:
        yield s, c
    s.close()


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(path=st.sampled_from(PATHS), body=BODIES)
def test_any_write_is_answered_and_the_run_goes_on(client, path, body):
    session, c = client
    r = c.post(path, content=body.encode(), headers={"Authorization": f"Bearer {TOKEN}"})
    assert r.status_code in (200, 400, 401, 403, 404, 409, 413, 422), (path, body, r.text)
    out = r.json()
    assert isinstance(out["accepted"], bool)
    if not out["accepted"]:
        assert out["reason"]
    assert session.error is None, session.error  # the run did not fail on what it took
    assert session.state in ("running", "paused", "finished")
