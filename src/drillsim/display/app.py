"""The rig display's server: a FastAPI app over a live or replayed session.

Read by anyone: ``GET /`` (the page), ``/api/meta``, ``/api/state``, ``/api/history``,
``/api/events``, ``/api/surveys``, ``/api/units``, ``/api/optimisation/map`` and the
WebSocket ``/ws``, which sends the history first and then a frame about every
:data:`PUSH_EVERY` seconds (the screens' state, the chart rows logged since the last frame,
new events and surveys).

Written only with the token (header ``Authorization: Bearer <token>``, or ``X-Drillsim-Token``):
``POST /api/limits``, ``/api/roadmap``, ``/api/speed``, ``/api/run/{pause,resume,stop}``,
``/api/mitigation``, ``/api/optimiser``, ``/api/events/{id}/ack``. A change is checked at once
and applied between two steps; the answer says what changed (old -> new) or, with a 4xx status,
why it was refused. A replay is read-only: its writes are refused (409); each viewer of a replay
plays it on its own (``{"type": "replay", "action": "play" | "pause" | "seek" | "speed"}``
over the WebSocket).
"""

import asyncio
import contextlib
import hmac
import json
import math
import time
from importlib import resources
from pathlib import Path

from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles
from starlette.concurrency import run_in_threadpool

from drillsim._text import DuplicateKeyError, load_json
from drillsim.display.session import (
    SPEED_RANGE,
    LiveSession,
    OperatorError,
    ReplaySession,
    _clean,
    unit_table,
)

__all__ = ["MAX_BODY", "MAX_MESSAGE", "PUSH_EVERY", "create_app"]

#: Wall time between two frames pushed to a replay's viewer, and the longest between two
#: frames of a live run (a paused run is pushed at this pace) [s]; a drilling run pushes
#: each snapshot as the simulation makes it (:data:`~drillsim.display.session.SNAPSHOT_EVERY`).
PUSH_EVERY = 0.2
PUSH_IDLE = 1.0
#: Largest request body a write may have [bytes].
MAX_BODY = 16_384
#: Largest WebSocket message a viewer may send [bytes]; a larger one is answered with an error.
MAX_MESSAGE = 4_096
#: Chart rows per frame at most (a run at full speed logs thousands a second: thinned).
ROWS_PER_FRAME = 60
#: Frames queued for a slow viewer before the oldest are dropped.
QUEUE_FRAMES = 8


def _static_dir() -> Path:
    return Path(str(resources.files("drillsim.display") / "static"))


def create_app(session: LiveSession | ReplaySession, token: str | None):
    """The display's ASGI app for a session; ``token`` guards the writes (None: no writes)."""

    viewers: set[asyncio.Queue] = set()
    map_cache: dict = {}

    @contextlib.asynccontextmanager
    async def lifespan(app):
        stopping = asyncio.Event()
        live = isinstance(session, LiveSession)
        task = asyncio.create_task(_broadcast(stopping)) if live else None
        try:
            yield
        finally:
            stopping.set()
            if live:
                session.on_snapshot = None
            if task is not None:
                # the loop also ends by itself at its next wake-up (PUSH_IDLE at most): before
                # Python 3.12 asyncio.wait_for can swallow a cancellation that arrives as the
                # wait it guards completes, and the shutdown then waited forever
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await task

    app = FastAPI(title="drillsim rig display", lifespan=lifespan, docs_url="/api/docs")
    app.state.session = session
    static = _static_dir()
    app.mount("/static", StaticFiles(directory=static), name="static")

    # -- the push to every viewer (live) ---------------------------------------------------------
    async def _broadcast(stopping: asyncio.Event):
        n_events = n_surveys = 0
        fresh = asyncio.Event()
        loop = asyncio.get_running_loop()
        session.on_snapshot = lambda: loop.call_soon_threadsafe(fresh.set)
        while not stopping.is_set():
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(fresh.wait(), timeout=PUSH_IDLE)
            fresh.clear()
            if not viewers:
                session.take_rows(0)  # nobody to draw them: the store has them
                n_events = len(session.events())
                n_surveys = len(session.surveys())
                continue
            snap = dict(session.snapshot())
            rows = session.take_rows(ROWS_PER_FRAME)
            events = session.events()
            surveys = session.surveys()
            snap["rows"] = rows
            snap["new_events"] = events[n_events:]
            snap["new_surveys"] = surveys[n_surveys:]
            n_events, n_surveys = len(events), len(surveys)
            snap["sent"] = time.time()
            text = json.dumps(snap, allow_nan=False)
            for q in list(viewers):
                if q.full():
                    with contextlib.suppress(asyncio.QueueEmpty):
                        q.get_nowait()  # a slow viewer loses its oldest frame, not the run
                q.put_nowait(text)

    # -- reading ---------------------------------------------------------------------------------
    @app.get("/", include_in_schema=False)
    async def index():
        return FileResponse(static / "index.html")

    @app.get("/api/meta")
    async def meta():
        out = session.meta()
        out["writable"] = token is not None and session.mode == "live"
        out["speed_range"] = list(SPEED_RANGE)
        return out

    @app.get("/api/state")
    async def state():
        return session.snapshot() if session.mode == "live" else session.frame_at(0.0, None, True)

    @app.get("/api/history")
    async def history(points: int = 4000):
        if not (10 <= points <= 100_000):
            return _refuse(OperatorError(f"points must be in [10, 100000]; got {points}"))
        return await run_in_threadpool(session.history, points)

    @app.get("/api/events")
    async def events():
        return session.events()

    @app.get("/api/surveys")
    async def surveys():
        return session.surveys()

    @app.get("/api/units")
    async def unit_list(system: str = "metric"):
        try:
            return unit_table(system)
        except OperatorError as exc:
            return _refuse(exc)

    @app.get("/api/optimisation/map")
    async def optimisation_map():
        """The stick-slip severity over the window at the hole depth, from the bit-rock and
        torsional models (:func:`drillsim.analysis.operating_map`, 10 x 10), per 100 m."""
        if session.mode != "live":
            return _refuse(OperatorError("the map is made for a live run", 409))
        snap = session.snapshot()
        opt = snap.get("optimisation") or {}
        md = (snap.get("run") or {}).get("hole_depth")
        if not opt.get("available") or md is None:
            return _refuse(OperatorError("the optimiser's window is not known yet", 409))
        key = int(md // 100.0)
        if key not in map_cache:
            map_cache.clear()
            map_cache[key] = await run_in_threadpool(_sss_map, session, md, opt["box"])
        return map_cache[key]

    # -- writing ---------------------------------------------------------------------------------
    async def _write(request: Request, what: str, extra: dict | None = None):
        if session.mode != "live":
            return _refuse(OperatorError("a replay is read-only", 409))
        if token is None:
            return _refuse(OperatorError("this display was started without writes", 403))
        given = request.headers.get("x-drillsim-token") or ""
        auth = request.headers.get("authorization") or ""
        if auth.lower().startswith("bearer "):
            given = auth[7:].strip()
        if not given:
            return _refuse(OperatorError("a write needs the token printed at start", 401))
        if not hmac.compare_digest(given.encode(), token.encode()):
            return _refuse(OperatorError("wrong token", 403))
        size = request.headers.get("content-length")
        if size is not None and (not size.isdigit() or int(size) > MAX_BODY):
            return _refuse(OperatorError(f"request body over {MAX_BODY} bytes", 413))
        body = await request.body()
        if len(body) > MAX_BODY:
            return _refuse(OperatorError(f"request body over {MAX_BODY} bytes", 413))
        values: dict = {}
        if body.strip():
            try:
                values = load_json(body)
            except DuplicateKeyError as exc:  # which of the two? neither is taken
                return _refuse(OperatorError(str(exc), 400))
            except (ValueError, UnicodeDecodeError) as exc:
                return _refuse(OperatorError(f"the body is not JSON: {exc}", 400))
            if not isinstance(values, dict):
                return _refuse(OperatorError("the body must be a JSON object", 400))
        if extra:
            values = {**values, **extra}
        try:
            fut = session.submit(what, values)
            result = await asyncio.wait_for(asyncio.wrap_future(fut), timeout=30.0)
        except OperatorError as exc:
            return _refuse(exc)
        except TimeoutError:
            return _refuse(OperatorError("the run did not take the change in 30 s", 503))
        return {"accepted": True, "result": _clean(result)}

    @app.post("/api/limits")
    async def limits(request: Request):
        return await _write(request, "limits")

    @app.post("/api/roadmap")
    async def roadmap(request: Request):
        return await _write(request, "roadmap")

    @app.post("/api/speed")
    async def speed(request: Request):
        return await _write(request, "speed")

    @app.post("/api/run/{action}")
    async def run_control(action: str, request: Request):
        if action not in ("pause", "resume", "stop"):
            return _refuse(OperatorError(f"unknown action {action!r}; pause, resume or stop", 404))
        return await _write(request, action)

    @app.post("/api/mitigation")
    async def mitigation(request: Request):
        return await _write(request, "mitigation")

    @app.post("/api/optimiser")
    async def optimiser(request: Request):
        return await _write(request, "optimiser")

    @app.post("/api/events/{event_id}/ack")
    async def ack(event_id: int, request: Request):
        return await _write(request, "ack", {"event": event_id})

    # -- the WebSocket ---------------------------------------------------------------------------
    @app.websocket("/ws")
    async def ws(websocket: WebSocket):
        await websocket.accept()
        if session.mode == "live":
            await _live_viewer(websocket)
        else:
            await _replay_viewer(websocket)

    async def _send_history(websocket, history):
        await websocket.send_text(json.dumps({"type": "history", **history}, allow_nan=False))

    async def _live_viewer(websocket):
        q: asyncio.Queue = asyncio.Queue(maxsize=QUEUE_FRAMES)
        history = await run_in_threadpool(session.history, 4000)
        await _send_history(websocket, history)
        viewers.add(q)

        async def sender():
            while True:
                await websocket.send_text(await q.get())

        send_task = asyncio.create_task(sender())
        try:
            while True:
                msg = await _receive(websocket)
                if msg is None:
                    break
                if msg.get("type") == "ping":
                    await websocket.send_text(json.dumps({"type": "pong", "t": msg.get("t")}))
                elif "error" in msg:
                    await websocket.send_text(json.dumps({"type": "error", "reason": msg["error"]}))
                else:
                    await websocket.send_text(
                        json.dumps(
                            {
                                "type": "error",
                                "reason": f"unknown message type {msg.get('type')!r}: a live "
                                "display takes 'ping'; changes go to POST /api/... with the token",
                            }
                        )
                    )
        except WebSocketDisconnect:
            pass
        finally:
            viewers.discard(q)
            send_task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await send_task

    async def _replay_viewer(websocket):
        player = {"t": 0.0, "speed": 60.0, "paused": False}
        await _send_history(websocket, session.history(4000, until=0.0))
        incoming: asyncio.Queue = asyncio.Queue()

        async def reader():
            while True:
                msg = await _receive(websocket)
                await incoming.put(msg)
                if msg is None:
                    return

        read_task = asyncio.create_task(reader())
        last = time.perf_counter()
        try:
            while True:
                try:
                    msg = await asyncio.wait_for(incoming.get(), timeout=PUSH_EVERY)
                except TimeoutError:
                    msg = "tick"
                if msg is None:
                    break
                if isinstance(msg, dict):
                    reply = _replay_command(player, msg)
                    if reply.get("type") == "seek":
                        hist = await run_in_threadpool(session.history, 4000, player["t"])
                        await _send_history(websocket, hist)
                    elif reply:
                        await websocket.send_text(json.dumps(reply))
                    continue
                now = time.perf_counter()
                t_prev = player["t"]
                if not player["paused"]:
                    player["t"] = min(
                        player["t"] + (player["speed"] or 3600.0) * (now - last), session.duration
                    )
                last = now
                frame = session.frame_at(player["t"], player["speed"], player["paused"])
                frame["rows"] = session.rows(t_prev, player["t"], ROWS_PER_FRAME)
                frame["new_events"] = [
                    e for e in session.events() if t_prev < e["t"] <= player["t"]
                ]
                frame["new_surveys"] = [
                    s for s in session.surveys() if t_prev < s["t"] <= player["t"]
                ]
                frame["sent"] = time.time()
                await websocket.send_text(json.dumps(frame, allow_nan=False))
        except WebSocketDisconnect:
            pass
        finally:
            read_task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await read_task

    async def _receive(websocket):
        """The next message as a dict, ``{"error": ...}`` for a bad one, None at the end."""
        try:
            message = await websocket.receive()
        except (WebSocketDisconnect, RuntimeError):
            return None
        if message.get("type") == "websocket.disconnect":
            return None
        text = message.get("text")
        if text is None:
            data = message.get("bytes") or b""
            if len(data) > MAX_MESSAGE:
                return {"error": f"message over {MAX_MESSAGE} bytes, dropped"}
            try:
                text = data.decode()
            except UnicodeDecodeError:
                return {"error": "a binary message that is not UTF-8 text, dropped"}
        if len(text) > MAX_MESSAGE:
            return {"error": f"message over {MAX_MESSAGE} bytes, dropped"}
        try:
            msg = load_json(text)
        except DuplicateKeyError as exc:
            return {"error": f"{exc}; the message is dropped"}
        except ValueError:
            return {"error": "the message is not JSON, dropped"}
        if not isinstance(msg, dict):
            return {"error": "the message must be a JSON object, dropped"}
        return msg

    return app


def _replay_command(player: dict, msg: dict) -> dict:
    """Apply a replay viewer's command to its own player; what to answer."""
    if "error" in msg:
        return {"type": "error", "reason": msg["error"]}
    kind, action = msg.get("type"), msg.get("action")
    if kind == "ping":
        return {"type": "pong", "t": msg.get("t")}
    if kind != "replay":
        return {"type": "error", "reason": f"unknown message type {kind!r}"}
    if action == "play":
        player["paused"] = False
        return {"type": "ok", "action": action}
    if action == "pause":
        player["paused"] = True
        return {"type": "ok", "action": action}
    if action == "speed":
        v = msg.get("speed")
        lo, hi = SPEED_RANGE
        if v is not None and (
            isinstance(v, bool)
            or not isinstance(v, (int, float))
            or not math.isfinite(v)
            or not lo <= v <= hi
        ):
            return {"type": "error", "reason": f"speed must be in [{lo:g}, {hi:g}] or null"}
        player["speed"] = None if v is None else float(v)
        return {"type": "ok", "action": action}
    if action == "seek":
        v = msg.get("t")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            return {"type": "error", "reason": f"seek needs t [s] >= 0; got {v!r}"}
        player["t"] = float(v)
        return {"type": "seek"}
    return {"type": "error", "reason": f"unknown replay action {action!r}"}


def _refuse(exc: OperatorError):
    return JSONResponse({"accepted": False, "reason": exc.reason}, status_code=exc.status)


def _sss_map(session: LiveSession, md: float, box) -> dict:
    """Stick-slip severity and ROP over a 10 x 10 grid of the optimiser's box at ``md``."""
    import numpy as np

    from drillsim.analysis import operating_map

    wob_lo, wob_hi, rpm_lo, rpm_hi = box
    wobs = np.linspace(wob_lo, wob_hi, 10)
    rpms = np.linspace(max(rpm_lo, 1.0), rpm_hi, 10)
    sc = session.runner.scenario
    df = operating_map(sc, float(md), wobs, rpms)  # its own plant: the run is not touched
    return {
        "md": float(md),
        "wob": wobs.tolist(),
        "rpm": rpms.tolist(),
        "sss": df["sss [-]"].to_numpy().reshape(len(wobs), len(rpms)).round(4).tolist(),
        "rop": df["rop [m/s]"].to_numpy().reshape(len(wobs), len(rpms)).tolist(),
    }
