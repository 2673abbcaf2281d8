"""What the rig display shows and what the driller changes: a live run or a stored one.

:class:`LiveSession` drills a :class:`~drillsim.runner.Runner` in a thread of its own and,
between two steps, applies what the driller changed (limits, the roadmap in force, speed,
pause, mitigation, the optimiser). Every accepted change is written to the run store as an
``operator`` event (time, MD, what, old -> new); a refused one raises :class:`OperatorError`
with the reason and changes nothing. The session hands the display two things:

- ``snapshot()``: the current state of every screen (SI; a JSON-ready dict), remade by the
  simulation thread about ten times a second of wall clock;
- ``take_rows()``: the chart rows logged since the last call (:data:`TRACK` channels).

:class:`ReplaySession` reads a stored run and gives the same frames for any time of it.

Everything here is SI, angles in degrees and rotary speed in rev/min; the page converts for
display with the factors of :func:`unit_table` (the units layer, :mod:`drillsim.units`).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import math
import threading
import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from drillsim import units
from drillsim.automation.roadmap import LIMIT_FIELDS
from drillsim.interface import CHANNELS, RigState
from drillsim.runner import Frame, Runner
from drillsim.store import RunStore

__all__ = [
    "TRACK",
    "LiveSession",
    "OperatorError",
    "PlanView",
    "ReplaySession",
    "alarm_severity",
    "dls_to_target",
    "unit_table",
]

#: The channels of the chart rows, after the time [s]: what the Drilling and Directional
#: screens draw.
TRACK: tuple[str, ...] = (
    "hookload",
    "wob_surface",
    "wob_setpoint",
    "surface_rpm",
    "rpm_setpoint",
    "surface_torque",
    "spp",
    "flow_in",
    "rop",
    "bit_depth",
    "hole_depth",
    "mse",
    "sss",
    "north",
    "east",
    "tvd",
    "rig_state",
    "active_limiter",
)
_NAMES = tuple(c.name for c in CHANNELS)
_INDEX = {n: i for i, n in enumerate(_NAMES)}
_TRACK_INDEX = tuple(_INDEX[n] for n in TRACK)
#: Wall time between two snapshots made by the simulation thread [s]: the display's frame
#: period (each snapshot is pushed to the viewers as it is made).
SNAPSHOT_EVERY = 0.2
#: Chart rows kept for the viewers between two pushes (about an hour at 1 Hz at 1x, or the
#: rows of some seconds at full speed): the store keeps them all.
ROWS_KEPT = 20_000
#: Fastest and slowest pace the driller can set [x real time]; None runs as fast as it goes.
SPEED_RANGE = (0.1, 1.0e6)
_LIMITER_NAMES = {0: "none", 1: "wob", 2: "rop", 3: "torque", 4: "differential_pressure"}


class OperatorError(ValueError):
    """A change the session refuses; ``reason`` says why (field, value, allowed range)."""

    def __init__(self, reason: str, status: int = 422):
        super().__init__(reason)
        self.reason = reason
        self.status = status


def unit_table(system: str) -> dict[str, dict]:
    """The display unit of every channel in a unit system, and the factor from SI to it.

    Parameters
    ----------
    system : {"si", "metric", "field"}

    Returns
    -------
    dict
        ``{channel: {"unit": str, "factor": float}}``; the shown value is ``SI x factor``.

    Examples
    --------
    >>> round(unit_table("field")["hookload"]["factor"], 6)  # N to klbf
    0.000225
    """
    if system not in units.SYSTEMS:
        raise OperatorError(f"units must be one of {', '.join(units.SYSTEMS)}; got {system!r}")
    out = {}
    for c in CHANNELS:
        if c.kind == "dimensionless":
            out[c.name] = {"unit": "-", "factor": 1.0}
            continue
        unit = units.unit_for(c.kind, system)
        out[c.name] = {"unit": unit, "factor": float(units.from_si(1.0, c.kind, unit))}
    return out


def alarm_severity(kind: str, message: str) -> int:
    """An event's severity on the display: 0 information, 1 notice, 2 warning, 3 alarm.

    An ``alarm`` event carries its own (``"severity 2: ..."``); a protocol acting is a notice;
    a slide given up (the weight held off the bit) is a warning; well control, a target
    missed, a time-out or a stalled run is an alarm.
    """
    if kind == "alarm":
        head = message.split(":", 1)[0]
        if head.startswith("severity "):
            try:
                return min(max(int(head.removeprefix("severity ")), 0), 3)
            except ValueError:
                return 2
        return 2
    if kind in ("well_control", "target", "timeout", "stalled"):
        return 3
    if kind == "slide":
        return 2
    if kind.startswith("mitigation") or kind in ("replan", "survey_rejected"):
        return 1
    return 0


def dls_to_target(position, tangent, target) -> float:
    """The dogleg severity of the one circular arc from the bit to a target [deg/30 m].

    The arc leaves ``position`` along ``tangent`` and passes through ``target``: with
    ``d = target - position``, its radius is ``R = |d|^2 / (2 |d - (d.t) t|)`` (the chord of a
    circle and its angle to the tangent), and ``DLS = 30 x 180 / (pi R)``. It is what the
    driller must hold from here to hit the target with one steer -- the "DLS needed" of a
    directional driller's sheet (Sawaryn & Thorogood, SPE 84246, 2005, the arc through a
    point). A target behind the bit needs more than a half circle and is returned as the arc
    all the same.

    Parameters
    ----------
    position, tangent, target : array_like, shape (3,)
        (north, east, tvd) [m]; ``tangent`` is the bit's direction (normalised here).

    Returns
    -------
    float
        [deg/30 m]; 0 for a target straight ahead.

    Examples
    --------
    >>> round(dls_to_target([0, 0, 0], [0, 0, 1], [0, 100.0, 100.0]), 3)  # quarter circle
    17.189
    """
    p = np.asarray(position, dtype=float)
    t = np.asarray(tangent, dtype=float)
    t = t / np.linalg.norm(t)
    d = np.asarray(target, dtype=float) - p
    lateral = np.linalg.norm(d - (d @ t) * t)
    if lateral < 1e-9:
        return 0.0
    radius = (d @ d) / (2.0 * lateral)
    return float(30.0 * 180.0 / (math.pi * radius))


def _num(v):
    """A JSON number or None (NaN and infinity are not JSON)."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


@dataclass
class _Command:
    apply: object
    future: concurrent.futures.Future


class PlanView:
    """The plan, once, for the directional screen: stations every 10 m and the targets."""

    def __init__(self, well):
        s = well.plan.survey
        md = np.append(np.arange(0.0, s.md[-1], 10.0), s.md[-1])
        pts = s.interpolate(md)
        self.md = np.asarray(pts.md)
        self.pos = np.column_stack([pts.north, pts.east, pts.tvd])
        self.targets = list(well.plan.targets)
        self.vs_azimuth = _vs_azimuth(self.targets)

    def json(self) -> dict:
        return {
            "md": self.md.round(2).tolist(),
            "north": self.pos[:, 0].round(2).tolist(),
            "east": self.pos[:, 1].round(2).tolist(),
            "tvd": self.pos[:, 2].round(2).tolist(),
            "vs_azimuth": self.vs_azimuth,
            "targets": [
                {
                    "name": t.name,
                    "north": t.north,
                    "east": t.east,
                    "tvd": t.tvd,
                    "radius": t.radius,
                }
                for t in self.targets
            ],
        }

    def to_plan(self, p) -> tuple[float, float, float]:
        """Distance to the nearest plan point [m], its direction from the bit across the hole
        as a toolface [deg] (from the high side, or from north near vertical, clockwise seen
        down the hole: :func:`drillsim.directional.toolface.toolface_frame`), and its MD [m]."""
        from drillsim.directional.toolface import toolface_frame

        d = self.pos - np.asarray(p)
        i = int(np.argmin(np.einsum("ij,ij->i", d, d)))
        v = d[i]
        i2 = min(i + 1, len(self.md) - 1)
        t = self.pos[i2] - self.pos[max(i2 - 1, 0)]
        ref, right = toolface_frame(t / (np.linalg.norm(t) or 1.0))
        ang = math.degrees(math.atan2(v @ right, v @ ref)) % 360.0
        return float(np.linalg.norm(v)), ang, float(self.md[i])

    def next_target(self, hole_depth: float, position):
        """The first target still ahead of the bit (by its distance along the plan)."""
        for t in self.targets:
            d = self.pos - t.position
            md_t = float(self.md[int(np.argmin(np.einsum("ij,ij->i", d, d)))])
            if md_t > hole_depth + 1.0:
                return t
        return None


def _vs_azimuth(targets) -> float:
    """The vertical-section azimuth [deg]: towards the last target (north if it is above the
    wellhead)."""
    if not targets:
        return 0.0
    t = targets[-1]
    if math.hypot(t.north, t.east) < 1e-6:
        return 0.0
    return math.degrees(math.atan2(t.east, t.north)) % 360.0


class LiveSession:
    """A run drilling in a thread, with the driller's changes applied between steps.

    Parameters
    ----------
    runner : Runner
        Not started; the session starts it (``realtime`` of the runner is not used: the
        session paces the run itself, at :attr:`speed`).
    speed : float, optional
        [x real time]; None: as fast as it goes.
    """

    mode = "live"

    def __init__(self, runner: Runner, speed: float | None = None):
        self.runner = runner
        runner.realtime = None
        self.speed = self._check_speed(speed)
        self.paused = False
        self.state = "starting"
        self.error: str | None = None
        self._commands: deque[_Command] = deque()  # appended by the server, taken here
        self._wake = threading.Event()
        self._stop = False
        self._rows: deque = deque(maxlen=ROWS_KEPT)
        self._events: list[dict] = []
        self._surveys: list[dict] = []
        self._acked: set[int] = set()
        self._snap: dict = {}
        self._snap_wall = 0.0
        self._frame: Frame | None = None
        self._row = None
        self._drilled = 0.0
        self._slid = 0.0
        self._depth = None
        self.run_id: int | None = None
        #: Called (in the simulation thread) after each new snapshot: the display's push.
        self.on_snapshot = None
        self.plan = PlanView(runner.simulator.well)
        self._thread = threading.Thread(target=self._loop, name="drillsim-run", daemon=True)
        runner.observe(self._on_frame)
        runner.observe_events(self._on_event)

    # -- the display's side ---------------------------------------------------------------------
    def start(self) -> None:
        """Start drilling (returns at once)."""
        self._thread.start()

    def wait_started(self, timeout: float = 60.0) -> None:
        """Until the run is registered in the store (or failed)."""
        t0 = time.perf_counter()
        while self.run_id is None and self.error is None and time.perf_counter() - t0 < timeout:
            time.sleep(0.01)

    def join(self, timeout: float | None = None) -> None:
        self._thread.join(timeout)

    def close(self, timeout: float = 30.0) -> None:
        """Stop the run if it still drills (recorded as ``stopped``) and wait for its thread."""
        if self._thread.is_alive():
            if not self.ended:
                with contextlib.suppress(OperatorError):
                    self.submit("stop", {})
            self._thread.join(timeout)

    @property
    def ended(self) -> bool:
        return self.state in ("finished", "stopped", "failed")

    def snapshot(self) -> dict:
        """The screens' state now (a new dict: safe to send)."""
        return self._snap

    def take_rows(self, limit: int | None = None) -> list:
        """Chart rows logged since the last call, every k-th for at most about ``limit`` of
        them (the last one always): ``[t, *TRACK]``, SI."""
        rows = self._rows
        raw = []
        while rows:
            raw.append(rows.popleft())
        if limit == 0 or not raw:
            return []
        if limit is not None and len(raw) > limit:
            last = raw[-1]
            raw = raw[:: math.ceil(len(raw) / limit)]
            if raw[-1] is not last:
                raw.append(last)
        return [[t, *(_num(row[i]) for i in _TRACK_INDEX)] for t, row in raw]

    def events(self) -> list[dict]:
        return list(self._events)

    def surveys(self) -> list[dict]:
        return list(self._surveys)

    def meta(self) -> dict:
        sc = self.runner.scenario
        return {
            "mode": self.mode,
            "scenario": sc.name,
            "driller": self.runner.extra.get("driller"),
            "run_id": self.run_id,
            "total_depth": float(self.runner.simulator.total_depth),
            "track": list(TRACK),
            "channels": [
                {"name": c.name, "unit": c.unit, "kind": c.kind, "description": c.description}
                for c in CHANNELS
            ],
            "plan": self.plan.json(),
            "limits": {
                "driller": list(LIMIT_FIELDS),
                "roadmap": list(_ROADMAP_FIELDS),
            },
        }

    def history(self, points: int = 4000) -> dict:
        """The run so far from the store, thinned to about ``points`` chart rows, with every
        event and survey (what a viewer that joins late draws first)."""
        if self.run_id is None:
            return {"rows": [], "events": self.events(), "surveys": self.surveys()}
        store = RunStore(self.runner.store.folder, create=False)
        try:
            rows = _store_rows(store, self.run_id, points)
        finally:
            store.close()
        return {"rows": rows, "events": self.events(), "surveys": self.surveys()}

    # -- the driller's changes (validated here, applied between two steps) ----------------------
    def submit(self, what: str, values: dict) -> concurrent.futures.Future:
        """Check a change now and queue it for the next step; the future gives what changed
        (``{"what", "old", "new"}``) or raises :class:`OperatorError`."""
        apply = self._prepare(what, values)  # raises OperatorError before anything is queued
        fut: concurrent.futures.Future = concurrent.futures.Future()
        if self.ended:
            raise OperatorError(f"the run has ended ({self.state}); nothing can change", 409)
        self._commands.append(_Command(apply, fut))
        self._wake.set()
        return fut

    def call_soon(self, fn) -> concurrent.futures.Future:
        """Run ``fn()`` in the simulation thread between two steps (for another server beside
        the display, whose writes to the store must come from that thread)."""
        fut: concurrent.futures.Future = concurrent.futures.Future()
        if self.ended:
            fut.set_exception(OperatorError(f"the run has ended ({self.state})", 409))
            return fut
        self._commands.append(_Command(fn, fut))
        self._wake.set()
        return fut

    def _prepare(self, what: str, values: dict):
        r = self.runner
        ctl = r.controller
        if what == "limits":
            from pydantic import ValidationError

            from drillsim.scenario.loader import format_errors
            from drillsim.scenario.schema import DrillerLimits

            unknown = set(values) - set(LIMIT_FIELDS)
            if unknown:
                raise OperatorError(
                    f"unknown limit {sorted(unknown)[0]!r}; limits: {', '.join(LIMIT_FIELDS)}"
                )
            if hasattr(ctl, "set_limits"):
                current = ctl.limits.model_dump()
            else:
                current = dict(self._runner_limits())
            given = {**current, **values}
            try:
                DrillerLimits.model_validate(given)
            except ValidationError as exc:
                found = format_errors(exc, given, DrillerLimits)
                raise OperatorError(_errors("limits", found)) from None
            return lambda: self._apply_limits(values)
        if what == "roadmap":
            from pydantic import ValidationError

            from drillsim.scenario.loader import format_errors
            from drillsim.scenario.schema import RoadmapStep

            unknown = set(values) - set(_ROADMAP_FIELDS)
            if unknown:
                raise OperatorError(
                    f"unknown roadmap field {sorted(unknown)[0]!r}; fields: "
                    f"{', '.join(_ROADMAP_FIELDS)}"
                )
            road = r.scenario.roadmap_at(r.simulator.hole_depth)
            given = {**road.model_dump(), **values}
            try:
                RoadmapStep.model_validate(given)
            except ValidationError as exc:
                found = format_errors(exc, given, RoadmapStep)
                raise OperatorError(_errors("roadmap", found)) from None
            return lambda: self._apply_roadmap(values)
        if what == "speed":
            speed = self._check_speed(values.get("speed"))
            return lambda: self._set("speed", speed)
        if what in ("pause", "resume"):
            return lambda: self._set("paused", what == "pause")
        if what == "stop":
            return self._apply_stop
        if what == "mitigation":
            on = values.get("on")
            if not isinstance(on, bool):
                raise OperatorError(f"mitigation.on must be true or false; got {on!r}")
            if not hasattr(ctl, "mitigation_on"):
                raise OperatorError(f"the {r.extra.get('driller')} driller has no mitigation", 409)
            return lambda: self._set_ctl("mitigation_on", on, "mitigation")
        if what == "optimiser":
            on = values.get("on")
            if not isinstance(on, bool):
                raise OperatorError(f"optimiser.on must be true or false; got {on!r}")
            if not hasattr(ctl, "optimise"):
                raise OperatorError(f"the {r.extra.get('driller')} driller has no optimiser", 409)
            return lambda: self._set_ctl("optimise", on, "optimiser")
        if what == "ack":
            eid = values.get("event")
            if (
                not isinstance(eid, int)
                or isinstance(eid, bool)
                or not (0 <= eid < len(self._events))
            ):
                raise OperatorError(
                    f"event must be an event id in [0, {len(self._events) - 1}]; got {eid!r}", 404
                )
            return lambda: self._apply_ack(eid)
        raise OperatorError(f"unknown change {what!r}", 404)

    @staticmethod
    def _check_speed(speed):
        if speed is None:
            return None
        if isinstance(speed, bool) or not isinstance(speed, (int, float)):
            raise OperatorError(
                f"speed must be a number or null (as fast as it goes); got {speed!r}"
            )
        lo, hi = SPEED_RANGE
        if not (math.isfinite(speed) and lo <= speed <= hi):
            raise OperatorError(f"speed must be in [{lo:g}, {hi:g}] x real time; got {speed!r}")
        return float(speed)

    # applied in the simulation thread ----------------------------------------------------------
    def _record(self, what: str, old, new) -> dict:
        r = self.runner
        sim = r.simulator
        msg = f"{what}: {_show(old)} -> {_show(new)} at {sim.hole_depth:.1f} m MD"
        r.record_event(sim.t, "operator", msg)
        return {"what": what, "old": old, "new": new, "t": sim.t, "md": sim.hole_depth}

    def _runner_limits(self) -> dict:
        out = dict.fromkeys(LIMIT_FIELDS)
        lim = self.runner.limits
        for name in ("wob_max", "rpm_max", "rop_max"):
            out[name] = lim.get(name)
        return out

    def _apply_limits(self, values: dict) -> dict:
        ctl = self.runner.controller
        if hasattr(ctl, "set_limits"):
            old = ctl.limits.model_dump()
            new = ctl.set_limits(**values).model_dump()
        else:  # an outside controller: the runner clips its setpoints
            from drillsim.scenario.schema import DrillerLimits

            old = self._runner_limits()
            new = DrillerLimits.model_validate({**old, **values}).model_dump()
            for name in ("wob_max", "rpm_max", "rop_max"):
                self.runner.set_limits(**{name: new[name]})
        changed = {k: (old[k], new[k]) for k in values if old[k] != new[k]}
        out = []
        for k, (a, b) in changed.items():
            out.append(self._record(f"limit {k} [{LIMIT_FIELDS[k]}]", a, b))
        return {"what": "limits", "changes": out, "limits": new}

    def _apply_roadmap(self, values: dict) -> dict:
        old, new = self.runner.edit_roadmap(**values)
        out = []
        a, b = old.model_dump(), new.model_dump()
        for k in values:
            if a[k] != b[k]:
                out.append(
                    self._record(
                        f"roadmap from {old.from_md:.0f} m {k} [{_ROADMAP_UNITS[k]}]", a[k], b[k]
                    )
                )
        return {"what": "roadmap", "changes": out, "roadmap": b}

    def _set(self, attr: str, value) -> dict:
        old = getattr(self, attr)
        setattr(self, attr, value)
        if attr == "speed":
            self._anchor()
        if attr == "paused":
            self.state = "paused" if value else "running"
            self._anchor()
        return self._record(attr, old, value) if old != value else {"what": attr, "old": old}

    def _set_ctl(self, attr: str, value, what: str) -> dict:
        ctl = self.runner.controller
        old = getattr(ctl, attr)
        setattr(ctl, attr, value)
        return self._record(what, old, value) if old != value else {"what": what, "old": old}

    def _apply_stop(self) -> dict:
        self._stop = True
        return self._record("run", "running", "stopped")

    def _apply_ack(self, eid: int) -> dict:
        if eid in self._acked:
            return {"what": "ack", "event": eid}
        self._acked.add(eid)
        self._events[eid]["acked"] = True
        ev = self._events[eid]
        return self._record(f"acknowledged event #{eid} ({ev['kind']})", "open", "acknowledged")

    # -- the simulation thread ------------------------------------------------------------------
    def _anchor(self) -> None:
        self._wall_anchor = time.perf_counter()
        self._t_anchor = self.runner.simulator.t

    def _drain(self) -> None:
        while self._commands:
            cmd = self._commands.popleft()
            try:
                cmd.future.set_result(cmd.apply())
            except OperatorError as exc:
                cmd.future.set_exception(exc)
            except Exception as exc:  # a schema rule met only when applied: refused, run goes on
                cmd.future.set_exception(OperatorError(str(exc)))
            self._make_snapshot()

    def _loop(self) -> None:
        r = self.runner
        state = "finished"
        try:
            r.start()
            self.run_id = r.writer.run_id
            self.state = "paused" if self.paused else "running"
            self._anchor()
            self._make_snapshot()
            step = r.step
            while True:
                if self._commands:
                    self._drain()
                if self._stop:
                    state = "stopped"
                    break
                if r.done:
                    break
                if self.paused:
                    self._wake.wait(0.05)
                    self._wake.clear()
                    continue
                if self.speed is not None:
                    ahead = (
                        self._wall_anchor
                        + (r.simulator.t - self._t_anchor) / self.speed
                        - time.perf_counter()
                    )
                    if ahead > 0:
                        self._wake.wait(min(ahead, 0.1))
                        self._wake.clear()
                        continue
                step()
        except Exception as exc:
            state = "failed"
            self.error = f"{type(exc).__name__}: {exc}"
        finally:
            try:
                r.finish(state if state != "failed" else "interrupted")
            finally:
                self.state = state
                self._make_snapshot()
                # a change queued as the run ended is refused, not left waiting
                while self._commands:
                    cmd = self._commands.popleft()
                    cmd.future.set_exception(OperatorError(f"the run has ended ({state})", 409))

    def _on_frame(self, frame: Frame) -> None:
        m = frame.measurements
        if self._depth is not None and m.hole_depth > self._depth:
            d = m.hole_depth - self._depth
            self._drilled += d
            if m.rig_state == RigState.SLIDING:
                self._slid += d
        self._depth = m.hole_depth
        for st in m.surveys:
            self._surveys.append(
                {"t": m.time, "md": st[0], "inc": st[1], "azi": st[2], "accepted": bool(st[3])}
            )
        if frame.logged:
            row = frame.row
            self._row = row
            self._rows.append((m.time, row))  # made into chart rows when taken (thinned)
        self._frame = frame
        if time.perf_counter() - self._snap_wall >= SNAPSHOT_EVERY:
            self._make_snapshot()

    def _on_event(self, t: float, kind: str, message: str) -> None:
        self._events.append(
            {
                "id": len(self._events),
                "t": t,
                "md": float(self.runner.simulator.hole_depth),
                "kind": kind,
                "message": message,
                "severity": alarm_severity(kind, message),
                "acked": False,
            }
        )

    def _make_snapshot(self) -> None:
        self._snap_wall = time.perf_counter()
        r = self.runner
        sim = r.simulator
        ctl = r.controller
        frame = self._frame
        values = {n: _num(v) for n, v in zip(_NAMES, self._row, strict=True)} if self._row else {}
        road = r.scenario.roadmap_at(sim.hole_depth)
        snap = {
            "type": "frame",
            "t": float(sim.t),
            "wall": time.time(),
            "run": {
                "mode": self.mode,
                "state": self.state,
                "paused": self.paused,
                "speed": self.speed,
                "run_id": self.run_id,
                "error": self.error,
                "hole_depth": float(sim.hole_depth),
                "bit_depth": float(sim.bit_depth),
                "total_depth": float(sim.total_depth),
                "rig_state": int(frame.measurements.rig_state) if frame else None,
                "rig_state_name": RigState(frame.measurements.rig_state).name.lower()
                if frame
                else "starting",
                "mitigation": getattr(ctl, "mitigation_on", None),
                "optimiser": getattr(ctl, "optimise", None),
                "events": len(self._events),
            },
            "values": values,
            "adr": self._adr(frame, road),
            "optimisation": self._optimisation(frame),
            "directional": self._directional(frame),
        }
        self._snap = snap
        if self.on_snapshot is not None:
            self.on_snapshot()

    def _adr(self, frame, road) -> dict:
        ctl = self.runner.controller
        sp = getattr(ctl, "adr_setpoints", None) or {}
        m = frame.measurements if frame else None
        block = getattr(ctl, "block", None)
        r = getattr(ctl, "readings", None)
        readings = {
            "wob": m.wob if m else None,
            "rop": m.rop if m else None,
            "torque": m.surface_torque if m else None,
            "differential_pressure": (r.dp if r is not None else None),
        }
        if hasattr(ctl, "limits"):
            limits = ctl.limits.model_dump()
        else:
            limits = self._runner_limits()
        active = block.active if block is not None else "none"
        return {
            "active": active,
            "limiters": [
                {
                    "name": name,
                    "setpoint": _num(sp.get(name)),
                    "reading": _num(readings[name]),
                    "active": name == active,
                }
                for name in ("wob", "rop", "torque", "differential_pressure")
            ],
            "limits": {k: _num(v) for k, v in limits.items()},
            "roadmap": {k: _num(v) for k, v in road.model_dump().items()},
            "setpoints": {
                "wob": _num(frame.setpoints.wob) if frame else None,
                "rpm": _num(frame.setpoints.rpm) if frame else None,
                "flow_rate": _num(frame.setpoints.flow_rate) if frame else None,
                "rop_max": _num(frame.setpoints.rop_max) if frame else None,
            },
        }

    def _optimisation(self, frame) -> dict:
        view = getattr(self.runner.controller, "operating_view", None)
        if view is None or frame is None:
            return {"available": False}
        out = view(frame.measurements)
        out["available"] = True
        return _clean(out)

    def _directional(self, frame) -> dict:
        if frame is None:
            return {}
        truth = frame.truth
        m = frame.measurements
        bit = [truth["north"], truth["east"], truth["tvd"]]
        out = {
            "bit": bit,
            "inc": truth["inc"],
            "azi": truth["azi"],
            "toolface_command": _num(frame.setpoints.toolface),
            "toolface_measured": _num(m.mwd_toolface),
            "steering_ratio": _num(frame.setpoints.steering_ratio),
            "slide_share": self._slid / self._drilled if self._drilled > 0 else 0.0,
        }
        ctl = self.runner.controller
        project = getattr(ctl, "project_to_bit", None) or getattr(
            getattr(ctl, "directional", None), "project_to_bit", None
        )
        pos, tangent = np.asarray(bit), None
        if project is not None:
            try:
                p, tangent = project(m)
                pos = np.asarray(p, dtype=float)
                out["projection"] = [float(x) for x in p]
            except Exception:  # before the first survey a projection may not exist
                tangent = None
        if tangent is None:
            from drillsim.trajectory.survey import unit_tangent

            tangent = unit_tangent(truth["inc"], truth["azi"])
        dist, direction, md_plan = self.plan.to_plan(pos)
        out["to_plan"] = {"distance": dist, "direction": direction, "plan_md": md_plan}
        target = self.plan.next_target(m.hole_depth, pos)
        if target is not None:
            out["next_target"] = {
                "name": target.name,
                "distance": float(np.linalg.norm(target.position - pos)),
                "dls_needed": dls_to_target(pos, tangent, target.position),
            }
        return out


class ReplaySession:
    """A stored run, read once, for the display to play back (read-only).

    Parameters
    ----------
    store_dir : str or Path
    run_id : int
    """

    mode = "replay"

    def __init__(self, store_dir, run_id: int):
        store = RunStore(store_dir, create=False)
        try:
            info = store.run(int(run_id))
            log = store.log(int(run_id))
            self._events = [
                {
                    "id": i,
                    "t": t,
                    "md": None,
                    "kind": k,
                    "message": msg,
                    "severity": alarm_severity(k, msg),
                    "acked": False,
                }
                for i, (t, k, msg) in enumerate(store.events(int(run_id)))
            ]
            self._surveys = [
                {"t": t, "md": md, "inc": inc, "azi": azi, "accepted": bool(ok)}
                for t, md, inc, azi, ok in store.surveys(int(run_id))
            ]
            self._best = store.optimiser_results(int(run_id))
        finally:
            store.close()
        self.run_id = int(run_id)
        self.info = info
        names = [c.split(" [")[0] for c in log.columns]
        self.t = log.index.to_numpy(dtype=float)
        self.data = log.to_numpy(dtype=float)
        self._col = {n: i for i, n in enumerate(names)}
        self.names = names
        md_col = self._col.get("hole_depth")
        for ev in self._events:  # the MD of each event, from the log at its time
            if md_col is not None and len(self.t):
                i = min(int(np.searchsorted(self.t, ev["t"])), len(self.t) - 1)
                ev["md"] = float(self.data[i, md_col])
        import yaml

        from drillsim.scenario import assemble, load_scenario

        self.scenario = load_scenario(yaml.safe_load(info["scenario_yaml"]))
        self.plan = PlanView(assemble(self.scenario)) if self.scenario is not None else None
        self.state = info.get("state", "finished")

    @property
    def duration(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    def events(self) -> list[dict]:
        return list(self._events)

    def surveys(self) -> list[dict]:
        return list(self._surveys)

    def meta(self) -> dict:
        return {
            "mode": self.mode,
            "scenario": self.info.get("scenario"),
            "driller": (self.info.get("extra") or {}).get("driller"),
            "run_id": self.run_id,
            "state": self.state,
            "duration": self.duration,
            "total_depth": _td(self.plan),
            "track": list(TRACK),
            "channels": [
                {"name": c.name, "unit": c.unit, "kind": c.kind, "description": c.description}
                for c in CHANNELS
            ],
            "plan": self.plan.json() if self.plan else None,
            "limits": {"driller": [], "roadmap": []},
        }

    def rows(self, t0: float = -math.inf, t1: float = math.inf, points: int | None = None) -> list:
        """Chart rows ``[t, *TRACK]`` with ``t0 < t <= t1``, thinned to about ``points``."""
        i0 = int(np.searchsorted(self.t, t0, side="right"))
        i1 = int(np.searchsorted(self.t, t1, side="right"))
        idx = np.arange(i0, i1)
        if points is not None and len(idx) > points:
            idx = idx[:: math.ceil(len(idx) / points)]
        cols = [self._col.get(n) for n in TRACK]
        out = []
        for i in idx:
            out.append(
                [
                    float(self.t[i]),
                    *(_num(self.data[i, c]) if c is not None else None for c in cols),
                ]
            )
        return out

    def history(self, points: int = 4000, until: float | None = None) -> dict:
        t1 = math.inf if until is None else until
        return {
            "rows": self.rows(points=points, t1=t1),
            "events": [e for e in self._events if e["t"] <= t1],
            "surveys": [s for s in self._surveys if s["t"] <= t1],
        }

    def frame_at(self, t: float, speed: float | None, paused: bool) -> dict:
        """The screens at time ``t`` [s] of the run, from its log."""
        i = max(min(int(np.searchsorted(self.t, t, side="right")) - 1, len(self.t) - 1), 0)
        row = self.data[i] if len(self.t) else None
        values = {n: _num(row[j]) for j, n in enumerate(self.names)} if row is not None else {}
        limiter = int(values.get("active_limiter") or 0)
        return {
            "type": "frame",
            "t": float(self.t[i]) if len(self.t) else 0.0,
            "wall": time.time(),
            "run": {
                "mode": self.mode,
                "state": "paused" if paused else "playing",
                "paused": paused,
                "speed": speed,
                "run_id": self.run_id,
                "error": None,
                "hole_depth": values.get("hole_depth"),
                "bit_depth": values.get("bit_depth"),
                "total_depth": _td(self.plan) if self.plan else None,
                "rig_state": int(values.get("rig_state") or 0),
                "rig_state_name": _state_name(values.get("rig_state")),
                "mitigation": None,
                "optimiser": None,
                "events": sum(1 for e in self._events if e["t"] <= t),
                "duration": self.duration,
            },
            "values": values,
            "adr": {
                "active": _LIMITER_NAMES.get(limiter, "none"),
                "limiters": [
                    {
                        "name": "wob",
                        "setpoint": values.get("wob_setpoint"),
                        "reading": values.get("wob_surface"),
                        "active": limiter == 1,
                    },
                    {
                        "name": "rop",
                        "setpoint": None,
                        "reading": values.get("rop"),
                        "active": limiter == 2,
                    },
                    {
                        "name": "torque",
                        "setpoint": None,
                        "reading": values.get("surface_torque"),
                        "active": limiter == 3,
                    },
                    {
                        "name": "differential_pressure",
                        "setpoint": None,
                        "reading": values.get("motor_dp"),
                        "active": limiter == 4,
                    },
                ],
                "limits": {},
                "roadmap": {},
                "setpoints": {},
            },
            "optimisation": {
                "available": False,
                "point": [values.get("wob_setpoint"), values.get("rpm_setpoint")],
                "objective": values.get("esc_objective"),
                "best": {
                    k: {"wob": v["wob"], "rpm": v["rpm"], "objective": _num(v.get("objective"))}
                    for k, v in self._best.items()
                },
            },
            "directional": {
                "bit": [values.get("north"), values.get("east"), values.get("tvd")],
                "inc": values.get("inc"),
                "azi": values.get("azi"),
                "toolface_command": values.get("toolface"),
                "toolface_measured": values.get("mwd_toolface"),
                "steering_ratio": values.get("steering_ratio"),
            },
        }


def _clean(v):
    """A JSON-ready copy: NaN and infinity become None."""
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, (float, np.floating)):
        return _num(v)
    return v


def _td(plan) -> float | None:
    return float(plan.md[-1]) if plan is not None else None


def _state_name(code) -> str:
    try:
        return RigState(int(code)).name.lower()
    except (TypeError, ValueError):
        return "unknown"


def _store_rows(store: RunStore, run_id: int, points: int) -> list:
    """Chart rows of a run from the store, every k-th sample for about ``points`` of them."""
    n = store.db.execute("SELECT COUNT(*) FROM log WHERE run_id = ?", (run_id,)).fetchone()[0]
    k = max(math.ceil(n / max(points, 1)), 1)
    cur = store.db.execute(
        "SELECT t, data FROM (SELECT t, data, ROW_NUMBER() OVER (ORDER BY t) AS i FROM log "
        "WHERE run_id = ?) WHERE (i - 1) % ? = 0 ORDER BY t",
        (run_id, k),
    )
    out = []
    for t, blob in cur:
        v = np.frombuffer(blob, dtype=np.float32)
        out.append([float(t), *(_num(v[i]) if i < len(v) else None for i in _TRACK_INDEX)])
    return out


#: The roadmap fields the driller edits at the hole depth, and their SI units.
_ROADMAP_UNITS = {
    "wob": "N",
    "rpm": "rev/min",
    "flow_rate": "m3/s",
    "wob_min": "N",
    "wob_max": "N",
    "rpm_min": "rev/min",
    "rpm_max": "rev/min",
    "rop_max": "m/s",
    "torque_max": "N.m",
    "dp_max": "Pa",
}
_ROADMAP_FIELDS = tuple(_ROADMAP_UNITS)


def _show(v) -> str:
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _errors(prefix: str, found: list[tuple[str, str]]) -> str:
    """A refused change's ``(path, message)`` pairs as one line, under ``prefix``."""
    parts = []
    for path, msg in found:
        where = prefix if not path or path.startswith("(") else f"{prefix}.{path}"
        parts.append(f"{where}: {msg}")
    return "; ".join(parts)
