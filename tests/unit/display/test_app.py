"""The display's HTTP and WebSocket API, in process: every screen's data, every write, each
refusal and the token rules."""

import json
import time

import pytest

pytest.importorskip("fastapi", reason="the display needs the 'display' extra")
pytest.importorskip("httpx2", reason="Starlette's test client needs httpx2")

from fastapi.testclient import TestClient

from drillsim.display.app import MAX_BODY, MAX_MESSAGE, create_app
from drillsim.display.session import LiveSession, ReplaySession
from drillsim.runner import make_runner
from drillsim.store import RunStore

TOKEN = "test-token-0123"
AUTH = {"Authorization": f"Bearer {TOKEN}"}


@pytest.fixture(scope="module")
def served(tmp_path_factory, until):
    store = tmp_path_factory.mktemp("display-app")
    s = LiveSession(make_runner("short", store), speed=400.0)
    s.start()
    s.wait_started()
    until(lambda: s.snapshot().get("run", {}).get("rig_state") == 1)
    with TestClient(create_app(s, TOKEN)) as client:
        yield s, client, store
    s.close()


def test_page_and_static_files_are_served(served):
    _, client, _ = served
    page = client.get("/")
    assert page.status_code == 200 and "drillsim rig display" in page.text
    for path in ("/static/app.js", "/static/style.css", "/static/vendor/uPlot.iife.min.js"):
        assert client.get(path).status_code == 200, path
    assert client.get("/static/vendor/LICENSE-uPlot").status_code == 200


def test_reading_endpoints(served, until):
    s, client, _ = served
    meta = client.get("/api/meta").json()
    assert meta["mode"] == "live" and meta["writable"] is True
    assert meta["run_id"] == s.run_id
    assert "wob_max" in meta["limits"]["driller"] and "rop_max" in meta["limits"]["roadmap"]
    state = client.get("/api/state").json()
    for screen in ("run", "values", "adr", "optimisation", "directional"):
        assert screen in state, screen
    units = client.get("/api/units", params={"system": "field"}).json()
    assert units["hole_depth"]["unit"] == "ft"
    assert units["hole_depth"]["factor"] == pytest.approx(1 / 0.3048)  # exact by definition
    assert client.get("/api/units", params={"system": "cgs"}).status_code == 422
    until(lambda: len(client.get("/api/history", params={"points": 20}).json()["rows"]) > 2)
    assert client.get("/api/history", params={"points": 5}).status_code == 422
    assert isinstance(client.get("/api/events").json(), list)
    assert isinstance(client.get("/api/surveys").json(), list)


def test_stick_slip_map_over_the_window(served):
    _, client, _ = served
    m = client.get("/api/optimisation/map").json()
    assert len(m["wob"]) == 10 and len(m["rpm"]) == 10
    assert len(m["sss"]) == 10 and all(len(r) == 10 for r in m["sss"])
    assert all(v >= 0 for r in m["sss"] for v in r)


@pytest.mark.parametrize(
    ("headers", "status"),
    [
        ({}, 401),
        ({"Authorization": "Bearer wrong-token"}, 403),
        ({"X-Drillsim-Token": "nope"}, 403),
    ],
)
def test_writes_need_the_token(served, headers, status):
    s, client, _ = served
    before = s.runner.controller.limits
    r = client.post("/api/limits", json={"wob_max": "50 kN"}, headers=headers)
    assert r.status_code == status
    assert r.json()["accepted"] is False and r.json()["reason"]
    assert s.runner.controller.limits == before


def test_every_write_with_the_token(served, until):
    s, client, store = served
    ctl = s.runner.controller
    ok = client.post("/api/limits", json={"wob_max": "45 kN"}, headers=AUTH).json()
    assert ok["accepted"] and ok["result"]["limits"]["wob_max"] == pytest.approx(45e3)
    ok = client.post(
        "/api/roadmap", json={"rop_max": "40 m/h"}, headers={"X-Drillsim-Token": TOKEN}
    ).json()
    assert ok["accepted"] and ok["result"]["roadmap"]["rop_max"] == pytest.approx(40 / 3600)
    assert client.post("/api/speed", json={"speed": 500}, headers=AUTH).json()["accepted"]
    assert s.speed == 500.0
    assert client.post("/api/run/pause", headers=AUTH).json()["accepted"]
    assert s.paused
    assert client.post("/api/run/resume", headers=AUTH).json()["accepted"]
    assert not s.paused
    assert client.post("/api/mitigation", json={"on": False}, headers=AUTH).json()["accepted"]
    assert ctl.mitigation_on is False
    assert client.post("/api/mitigation", json={"on": True}, headers=AUTH).json()["accepted"]
    assert client.post("/api/optimiser", json={"on": False}, headers=AUTH).json()["accepted"]
    assert ctl.optimise is False
    assert client.post("/api/optimiser", json={"on": True}, headers=AUTH).json()["accepted"]
    events = client.get("/api/events").json()
    ack = client.post(f"/api/events/{events[0]['id']}/ack", headers=AUTH).json()
    assert ack["accepted"]
    assert client.get("/api/events").json()[0]["acked"] is True
    client.post("/api/limits", json={"wob_max": None}, headers=AUTH)

    def recorded():  # committed by wall time: wait for the quarter second
        rs = RunStore(store, create=False)
        try:
            return [m for _, k, m in rs.events(s.run_id) if k == "operator"]
        finally:
            rs.close()

    until(lambda: any("acknowledged event #" in m for m in recorded()), timeout=10)
    text = "\n".join(recorded())
    for what in ("limit wob_max", "rop_max", "speed", "paused", "mitigation", "optimiser"):
        assert what in text, what
    assert "acknowledged event #" in text


@pytest.mark.parametrize(
    ("path", "body", "status", "match"),
    [
        ("/api/limits", b'{"wob_max": "-1 kN"}', 422, "limits.wob_max"),
        ("/api/limits", b'{"wob_max": NaN}', 422, "limits.wob_max"),
        ("/api/limits", b'{"torque_max": "40 kN"}', 422, "dimensions differ"),
        ("/api/limits", b'{"colour": "red"}', 422, "unknown limit"),
        ("/api/limits", b"{not json", 400, "not JSON"),
        ("/api/limits", b"[1, 2, 3]", 400, "JSON object"),
        # an operator's limit written twice is ambiguous: refused, not the last one kept
        (
            "/api/limits",
            b'{"wob_max": "50 kN", "wob_max": "500 kN"}',
            400,
            "'wob_max' is given twice",
        ),
        ("/api/roadmap", b'{"rpm": 999}', 422, "roadmap.rpm"),
        ("/api/speed", b'{"speed": -3}', 422, "speed must be in"),
        ("/api/speed", b'{"speed": true}', 422, "speed must be a number"),
        ("/api/run/explode", b"", 404, "unknown action"),
        ("/api/events/999999/ack", b"", 404, "event must be"),
        ("/api/limits", b'{"wob_max": "' + b"9" * (MAX_BODY + 10) + b'"}', 413, "over"),
    ],
)
def test_refused_writes_say_why_and_change_nothing(served, path, body, status, match):
    s, client, _ = served
    limits, road, speed = s.runner.controller.limits, list(s.runner.scenario.roadmap), s.speed
    r = client.post(path, content=body, headers={**AUTH, "Content-Type": "application/json"})
    assert r.status_code == status, r.text
    assert r.json()["accepted"] is False
    assert match in r.json()["reason"]
    assert s.runner.controller.limits == limits
    assert s.runner.scenario.roadmap == road
    assert s.speed == speed


def test_websocket_history_then_frames_and_bad_messages_are_answered(served):
    s, client, _ = served
    with client.websocket_connect("/ws") as ws:
        first = json.loads(ws.receive_text())
        assert first["type"] == "history" and first["rows"]  # a late joiner sees the past
        frame = json.loads(ws.receive_text())
        assert frame["type"] == "frame"
        for key in ("adr", "optimisation", "directional", "rows", "new_events", "sent"):
            assert key in frame, key
        ws.send_text("this is not json")
        ws.send_text(json.dumps({"type": "ping", "t": 1}))
        ws.send_text("x" * (MAX_MESSAGE + 1))
        ws.send_text(json.dumps({"type": "control", "wob_max": 1}))
        ws.send_text('{"type": "ping", "type": "control"}')  # which one? neither
        got = []
        t0 = time.perf_counter()
        while len([m for m in got if m["type"] in ("error", "pong")]) < 5:
            got.append(json.loads(ws.receive_text()))
            assert time.perf_counter() - t0 < 30
        kinds = [m["type"] for m in got if m["type"] != "frame"]
        assert kinds == ["error", "pong", "error", "error", "error"]
        reasons = " ".join(m.get("reason", "") for m in got if m["type"] == "error")
        assert "not JSON" in reasons and "over" in reasons and "POST /api" in reasons
        assert "'type' is given twice" in reasons
        # and the frames go on
        assert json.loads(ws.receive_text())["type"] == "frame"
    assert s.state in ("running", "paused", "finished")


def test_a_viewer_that_leaves_mid_stream_does_not_stop_the_run(served, until):
    s, client, _ = served
    for _ in range(3):
        with client.websocket_connect("/ws") as ws:
            ws.receive_text()
    t0 = s.runner.simulator.t
    until(lambda: s.runner.simulator.t > t0 or s.ended)
    assert s.error is None


def test_no_token_means_no_writes(tmp_path):
    s = LiveSession(make_runner("short", tmp_path), speed=100.0)
    s.start()
    s.wait_started()
    try:
        with TestClient(create_app(s, None)) as client:
            assert client.get("/api/meta").json()["writable"] is False
            r = client.post("/api/run/pause", headers=AUTH)
            assert r.status_code == 403 and "without writes" in r.json()["reason"]
    finally:
        s.close()


def test_replay_is_read_only_and_each_viewer_plays_its_own(tmp_path, until):
    s = LiveSession(make_runner("short", tmp_path), speed=None)
    s.start()
    s.wait_started()
    until(lambda: s.runner.simulator.hole_depth > 1210.0)
    s.close()
    replay = ReplaySession(tmp_path, s.run_id)
    with TestClient(create_app(replay, TOKEN)) as client:
        assert client.get("/api/meta").json()["mode"] == "replay"
        r = client.post("/api/limits", json={"wob_max": "50 kN"}, headers=AUTH)
        assert r.status_code == 409 and "read-only" in r.json()["reason"]
        with client.websocket_connect("/ws") as ws:
            assert json.loads(ws.receive_text())["type"] == "history"
            ws.send_text(json.dumps({"type": "replay", "action": "speed", "speed": 1000}))
            ts = []
            while len(ts) < 3:
                m = json.loads(ws.receive_text())
                if m["type"] == "frame":
                    ts.append(m["t"])
            assert ts[-1] > ts[0]  # playing
            ws.send_text(json.dumps({"type": "replay", "action": "seek", "t": 0.0}))
            while (m := json.loads(ws.receive_text()))["type"] != "history":
                pass
            assert all(row[0] <= 0.0 for row in m["rows"])
            ws.send_text(json.dumps({"type": "replay", "action": "seek", "t": -5}))
            while (m := json.loads(ws.receive_text()))["type"] != "error":
                pass
            assert "seek needs t" in m["reason"]


def test_the_app_shuts_down_while_snapshots_keep_coming(tmp_path, until):
    # the push loop ends however its cancellation meets its wait: before Python 3.12
    # asyncio.wait_for swallows a cancel that arrives as a snapshot wakes it, and the
    # shutdown then waited forever. A run at 400x pushes a snapshot every few milliseconds;
    # each of 25 start-stop cycles must end, with a bound so that a hang fails the test (in
    # a daemon thread: a hung shutdown cannot hold the test process either)
    import threading

    s = LiveSession(make_runner("short", tmp_path), speed=400.0)
    s.start()
    s.wait_started()
    done = []
    try:

        def cycles():
            for _ in range(25):
                with TestClient(create_app(s, TOKEN)) as client:
                    assert client.get("/api/meta").status_code == 200
                done.append(1)

        worker = threading.Thread(target=cycles, daemon=True)
        worker.start()
        worker.join(120.0)  # about 25 x 0.1 s when the shutdown works
        assert not worker.is_alive(), f"the shutdown hung after {len(done)} cycles"
        assert len(done) == 25
    finally:
        s.close()
