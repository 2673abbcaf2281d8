"""The run loop: a controller drives the plant; everything is recorded as it goes.

:class:`Runner` joins a :class:`~drillsim.interface.Controller` and the
:class:`~drillsim.engine.Simulator` and writes the run store; it knows neither side's insides.
Everything that attaches to a run -- the rig display, the OPC UA server, the Gymnasium
environment, a sweep -- uses it:

- step by step (:meth:`Runner.step`), or to the end (:meth:`Runner.run`);
- observed: each step hands a :class:`Frame` (setpoints, readings, truth, the controller's
  status) to every observer (:meth:`Runner.observe`);
- steered from outside between steps: setpoints given to :meth:`Runner.step` replace the
  controller's (an agent, an operator), :meth:`Runner.override` fixes some fields of the
  controller's, and :meth:`Runner.set_limits` clips them (a driller's limits).

The path of one setpoint: the controller returns :class:`~drillsim.interface.Setpoints`
(checked when made); the runner applies overrides and limits; the plant's ``step`` takes it
through its stages (setpoints, equipment, hydraulics, WOB transfer, bit-rock, torque & drag,
hole extension, sensors); the readings come back as
:class:`~drillsim.interface.Measurements`, and the runner logs the setpoint's effect -- the
readings, the truth and the controller's status -- in the channels of
:data:`drillsim.interface.CHANNELS`, once a logging period.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import math
import pickle
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import repeat
from pathlib import Path

import yaml

import drillsim
from drillsim._validate import as_scalar
from drillsim.automation import AutoDriller, RoadmapDriller
from drillsim.engine import Simulator
from drillsim.indicators import mse_unchecked
from drillsim.interface import (
    CHANNELS,
    CONTROLLER_CHANNELS,
    Measurements,
    RigState,
    SetpointError,
    Setpoints,
)
from drillsim.scenario import Scenario, assemble, load_scenario, scenario_yaml
from drillsim.store import RunStore
from drillsim.store.sqlite import CHECKPOINT_EVERY

__all__ = [
    "SETPOINT_LIMITS",
    "Frame",
    "RunResult",
    "Runner",
    "code_build",
    "make_runner",
    "resume_run",
    "run_scenario",
]

_CLIP_BITS = {"rpm": 1, "wob": 2, "flow": 4, "rop": 8, "torque": 16}
#: Setpoint limits :meth:`Runner.set_limits` takes, and the setpoint field each clips.
SETPOINT_LIMITS = {
    "wob_max": "wob",
    "rpm_max": "rpm",
    "flow_max": "flow_rate",
    "rop_max": "rop_max",
    "block_speed_max": "block_speed",
}
#: Steps between two optimiser-results writes (10 simulated minutes at 1 s).
_OPTIMISER_EVERY = 600
#: Steps between two progress calls (a simulated minute at 1 s).
_PROGRESS_EVERY = 60
#: The run loop's own state, saved in a checkpoint beside the plant's and the controller's.
_COUNTERS = (
    "_k",
    "_on_bottom_time",
    "_rotating_time",
    "_stick_slip_time",
    "_drilled",
    "_violations",
    "_n_events",
    "_n_sim_events",
    "_log_every",
    "_threshold",
    "_status",
    "_override",
    "_limits",
)


def code_build() -> dict:
    """The drillsim that runs here: its installed ``version`` and ``code``, a SHA-256 of its
    Python sources (every ``.py`` file of the package, by path and content).

    A checkpoint keeps the plant's and the controller's objects as they were; a resumed run
    drills on the same way only with the code that wrote them, so :meth:`Runner.resume`
    compares the checkpoint's build with this one.
    """
    version, code = _build()
    return {"version": version, "code": code}


@functools.cache
def _build() -> tuple[str, str]:
    """:func:`code_build`'s figures, computed once a process (about 10 ms)."""
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return drillsim.__version__, digest.hexdigest()


def _restore(blob: bytes, run_id: int) -> dict:
    """A checkpoint's state, if this build of drillsim wrote it; a ValueError that says why
    not otherwise (before anything of the run is touched)."""
    here = code_build()
    advice = (
        "a resumed run drills on the same way only with the code that wrote its checkpoint: "
        f"resume it with that drillsim, or run the scenario again (this is drillsim "
        f"{here['version']}, code {here['code'][:12]})"
    )
    try:
        state = pickle.loads(blob)  # the user's own store: trusted like code
    except Exception as exc:
        raise ValueError(
            f"run {run_id}'s checkpoint cannot be read ({type(exc).__name__}: {exc}); {advice}"
        ) from None
    build = state.get("build") if isinstance(state, dict) else None
    if build != here:
        wrote = (
            "an earlier drillsim"
            if not isinstance(build, dict)
            else f"drillsim {build.get('version')}, code {str(build.get('code'))[:12]}"
        )
        raise ValueError(f"run {run_id}'s checkpoint was written by {wrote}; {advice}")
    return state


@dataclass
class RunResult:
    """What a run did: its id in the store and the summary figures."""

    run_id: int
    summary: dict
    store: Path


@dataclass
class Frame:
    """One step of a run, as observers see it.

    Attributes
    ----------
    step : int
        Steps since the start.
    setpoints : Setpoints
        What the plant was given (after overrides and limits).
    measurements : Measurements
        What the rig read after the step.
    truth : dict
        The downhole truth of the step (SI; see :data:`drillsim.interface.CHANNELS`).
    status : dict
        The controller's own channels (:data:`drillsim.interface.CONTROLLER_CHANNELS`).
    logged : bool
        This step was written to the 1 Hz log.
    row : tuple or None
        The values written to the log, in the order of :data:`drillsim.interface.CHANNELS`
        (SI), when ``logged``.
    """

    step: int
    setpoints: Setpoints
    measurements: Measurements
    truth: dict
    status: dict = field(default_factory=dict)
    logged: bool = False
    row: tuple | None = None


def log_row(m: Measurements, truth: dict, bit_diameter: float, status: dict) -> tuple:
    """The logged values of one step, in the order of :data:`drillsim.interface.CHANNELS`."""
    # MSE of one consistent pair: the mean bit speed, which the ROP and the TOB are drilled at,
    # not the stick-slip oscillation around it (that would swing the MSE with the severity)
    mse = (
        mse_unchecked(truth["wob"], truth["bit_rpm_mean"], truth["tob"], m.rop, bit_diameter)
        if m.rop > 0 and truth["wob"] > 0
        else 0.0
    )
    clipped = sum(map(_CLIP_BITS.get, m.clipped, repeat(0))) if m.clipped else 0
    return (
        m.rig_state,
        m.bit_depth,
        m.hole_depth,
        m.block_position,
        m.hookload,
        m.surface_torque,
        m.surface_rpm,
        m.spp,
        m.flow_in,
        m.flow_out,
        m.rop,
        m.wob,
        m.mwd_inc,
        m.mwd_azi,
        m.mwd_toolface,
        m.mwd_bit_rpm,
        truth["wob"],
        truth["tob"],
        truth["bit_rpm"],
        truth["motor_dp"],
        truth["ecd"],
        mse,
        truth["sss"],
        truth["dull_grade"],
        truth["inc"],
        truth["azi"],
        truth["tvd"],
        truth["north"],
        truth["east"],
        truth["toolface"],
        truth["steering_ratio"],
        truth["max_wob"],
        clipped,
        *map(status.get, CONTROLLER_CHANNELS, repeat(0.0)),  # status.get(k, 0.0) of each
    )


class Runner:
    """A controller drilling a scenario's well, recorded in a run store.

    Parameters
    ----------
    scenario : Scenario or str
        A built-in name, a file or a validated scenario.
    controller : Controller
        Anything with ``step(measurements) -> Setpoints`` (and optionally ``reset(first)``,
        ``events``, ``status``, ``optimiser_results()``; :class:`drillsim.interface.Controller`).
    store_dir : str or Path
        Folder of the run store.
    realtime : float, optional
        Pace the run at this many times the wall clock (1 = live), in (0, 1e7]; as fast as
        possible if None.
    progress : callable, optional
        Called as ``progress(simulator, measurements)`` about once a simulated minute.
    extra : dict, optional
        Stored with the run (the driller's configuration).
    scenario_text : str, optional
        The scenario as stored; the validated scenario dumped to YAML if None.
    well : Well, optional
        The scenario's well objects, when already built (shared with the controller).
    simulator : Simulator, optional
        The plant, when already made (a run restored from a checkpoint); made from the
        scenario if None.
    """

    def __init__(
        self,
        scenario,
        controller,
        store_dir="drillsim-runs",
        *,
        realtime: float | None = None,
        progress: Callable | None = None,
        extra: dict | None = None,
        scenario_text: str | None = None,
        well=None,
        simulator: Simulator | None = None,
    ):
        self.scenario: Scenario = load_scenario(scenario)
        sc = self.scenario
        self.controller = controller
        if realtime is not None:  # a pace of 0, below or NaN would run unpaced without a word
            # (1e7: a thousand times faster than the loop can go, so a typo rather than a pace)
            realtime = as_scalar("realtime", realtime, lo=0.0, lo_open=True, hi=1e7)
        self.realtime = realtime
        self.progress = progress
        self.simulator = (
            Simulator(sc, well=assemble(sc) if well is None else well)
            if simulator is None
            else simulator
        )
        self.extra = dict(extra or {"driller": type(controller).__name__})
        self._text = scenario_text if scenario_text is not None else _dump_yaml(sc)
        self._store_dir = Path(store_dir)
        self._observers: list[Callable[[Frame], None]] = []
        self._event_observers: list[Callable[[float, str, str], None]] = []
        self._override: dict = {}
        self._limits: dict = {}
        self.store: RunStore | None = None
        self.writer = None
        self.measurements: Measurements | None = None
        self.summary: dict | None = None
        #: Write a checkpoint every :data:`~drillsim.store.sqlite.CHECKPOINT_EVERY` s of wall
        #: time, so that ``drillsim run --resume`` can continue the run if it is killed.
        self.checkpoints = True
        self._last_checkpoint = time.monotonic()

    # -- attaching ------------------------------------------------------------------------------
    def observe(self, callback: Callable[[Frame], None]) -> None:
        """Call ``callback(frame)`` after every step."""
        self._observers.append(callback)

    def observe_events(self, callback: Callable[[float, str, str], None]) -> None:
        """Call ``callback(time, kind, message)`` for every event recorded."""
        self._event_observers.append(callback)

    def record_event(self, t: float, kind: str, message: str) -> None:
        """Write an event (time [s], kind, message) in the store and tell the event observers
        (the plant's and the controller's events come through here; so do an operator's)."""
        self.writer.event(t, kind, message)
        self._n_events += 1
        for observe in self._event_observers:
            observe(t, kind, message)

    def edit_roadmap(self, md: float | None = None, **changes):
        """Change the roadmap step in force at ``md`` [m] (the hole depth if None): its
        parameters and technical limits (``wob``, ``rpm``, ``flow_rate``, ``wob_min`` ...
        ``dp_max``; SI numbers or strings with a unit), validated by the scenario schema's
        rules. The plant and the controller share the scenario, so both drill to the edited
        step from the next step on. Returns ``(old, new)``; raises pydantic's
        ``ValidationError`` and changes nothing for a bad value."""
        from drillsim.scenario.schema import RoadmapStep

        if "from_md" in changes:
            raise ValueError("from_md cannot be edited: the step in force at the depth is")
        sc = self.scenario
        md = self.simulator.hole_depth if md is None else float(md)
        old = sc.roadmap_at(md)
        new = RoadmapStep.model_validate({**old.model_dump(), **changes})
        # the one change a validated scenario takes in place: the operator's edit of its
        # roadmap (a list), so everyone holding the scenario sees it
        sc.roadmap[next(i for i, r in enumerate(sc.roadmap) if r is old)] = new
        return old, new

    def override(self, **fields) -> None:
        """Replace these fields of the controller's setpoints from the next step on
        (``override()`` with no fields clears them). Values are checked like any setpoint."""
        if fields:
            Setpoints().replace(**fields)  # a bad name or value fails here, not mid-run
        self._override = dict(fields)

    @property
    def limits(self) -> dict:
        """The setpoint limits set by :meth:`set_limits` (SI)."""
        return dict(self._limits)

    def set_limits(self, **limits) -> None:
        """Clip the setpoints from the next step on: ``wob_max`` [N], ``rpm_max`` [rev/min],
        ``flow_max`` [m^3/s], ``rop_max`` [m/s], ``block_speed_max`` [m/s]; None lifts one.

        The limits are replaced as a whole (copy on write), so another thread -- an OPC UA
        server beside a running display -- may set them while the run steps."""
        new = dict(self._limits)
        for name, value in limits.items():
            if name not in SETPOINT_LIMITS:
                raise ValueError(f"unknown limit {name!r}; limits: {', '.join(SETPOINT_LIMITS)}")
            if value is None:
                new.pop(name, None)
                continue
            Setpoints().replace(**{SETPOINT_LIMITS[name]: value})  # in the setpoint's range
            new[name] = float(value)
        self._limits = new

    # -- running --------------------------------------------------------------------------------
    def __enter__(self) -> Runner:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        """Close a run still open when the ``with`` block ends (its store with it): marked
        ``finished`` at its end, ``stopped`` before it, ``interrupted`` on an exception
        (resumable from its last checkpoint, as a killed run is)."""
        if self.writer is not None and self.summary is None:
            if exc_type is not None:
                self.finish("interrupted")
            else:
                self.finish("finished" if self.done else "stopped")

    def start(self) -> Measurements:
        """Register the run in the store, reset plant and controller; the first readings."""
        sc = self.scenario
        self._wall0 = time.perf_counter()
        self._k = 0
        self._on_bottom_time = 0.0
        self._rotating_time = 0.0
        self._stick_slip_time = 0.0
        self._drilled = 0.0
        self._violations = 0
        self._n_events = 0
        self._n_sim_events = 0
        self._status: dict = {}
        self._results = getattr(self.controller, "optimiser_results", None)
        self.store = RunStore(self._store_dir)
        self.writer = self.store.new_run(
            sc.name,
            self._text,
            [(c.name, c.unit) for c in CHANNELS],
            extra={**self.extra, "seed": sc.simulation.seed},
        )
        sim = self.simulator
        m = sim.reset()
        _reset(self.controller, m)
        self.measurements = m
        self._wall0 = time.perf_counter()
        rate = sc.sensors.rate if sc.sensors.rate is not None else 1.0  # null: about 1 Hz
        self._log_every = max(1, round(1.0 / (rate * sim.dt)))
        self._threshold = sc.controller.automation.sss_threshold
        return m

    @property
    def done(self) -> bool:
        """The plant has finished (TD or the time limit)."""
        return self.measurements is not None and self.measurements.done

    def step(self, setpoints: Setpoints | None = None) -> Frame:
        """One step: the controller's setpoints (or ``setpoints``), the plant, the record."""
        if self.measurements is None:
            self.start()
        sim, ctl, writer = self.simulator, self.controller, self.writer
        m = self.measurements
        sp = ctl.step(m) if setpoints is None else setpoints
        if not isinstance(sp, Setpoints):
            raise SetpointError(
                f"the controller returned {type(sp).__name__}, not drillsim.interface.Setpoints"
            )
        sp = self._steer(sp)
        depth_before = sim.hole_depth
        m = sim.step(sp)
        truth = sim.truth
        if m.rig_state in (RigState.ROTATING, RigState.SLIDING):
            self._on_bottom_time += sim.dt
            self._drilled += sim.hole_depth - depth_before
        if m.rig_state == RigState.ROTATING:
            self._rotating_time += sim.dt
            if truth["sss"] > self._threshold:
                self._stick_slip_time += sim.dt
        if sim.over_limit():
            self._violations += 1
        for st in m.surveys:
            writer.survey(m.time, *st)
        while self._n_sim_events < len(sim.events):
            self.record_event(*sim.events[self._n_sim_events])
            self._n_sim_events += 1
        ctl_events = getattr(ctl, "events", None)
        if ctl_events:
            for t_e, kind_e, msg in ctl_events:
                self.record_event(t_e, kind_e, msg)
            ctl_events.clear()
        k = self._k
        logged = k % self._log_every == 0
        row = None
        if logged:
            self._status = getattr(ctl, "status", self._status)
            row = log_row(m, truth, self.scenario.bit.diameter, self._status)
            writer.sample(m.time, row)
        self._k = k = k + 1
        if self._results is not None and k % _OPTIMISER_EVERY == 0:
            writer.optimiser(self._results())  # committed with the log: kept if the run dies
        if self.progress is not None and k % _PROGRESS_EVERY == 0:
            self.progress(sim, m)
        self.measurements = m
        frame = Frame(k, sp, m, truth, dict(self._status), logged, row)
        for observe in self._observers:
            observe(frame)
        if self.checkpoints and time.monotonic() - self._last_checkpoint >= CHECKPOINT_EVERY:
            self.checkpoint()
        if self.realtime:
            ahead = m.time / self.realtime - (time.perf_counter() - self._wall0)
            if ahead > 0:
                time.sleep(ahead)
        return frame

    # -- checkpoints and resume ---------------------------------------------------------------
    def checkpoint(self) -> None:
        """Save what a restart needs -- the plant, the controller (their random generators
        with them), the run loop's counters -- with everything recorded so far, in one
        commit. A controller that cannot be saved (an outside program's proxy) turns the
        checkpoints off, said once as an event; the run goes on."""
        state = {
            "build": code_build(),  # resumed only by the same code (see resume)
            "simulator": self.simulator,
            "controller": self.controller,
            "measurements": self.measurements,
            "counters": {name: getattr(self, name) for name in _COUNTERS},
        }
        try:
            blob = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
        except (pickle.PicklingError, TypeError, AttributeError) as exc:
            self.checkpoints = False
            self.record_event(
                self.simulator.t,
                "checkpoint",
                f"checkpoints off: the run's state cannot be saved ({exc}); a kill cannot be "
                "resumed",
            )
            return
        wall = time.perf_counter() - self._wall0
        self.writer.checkpoint(self.simulator.t, wall, blob)
        self._last_checkpoint = time.monotonic()

    @classmethod
    def resume(
        cls,
        store_dir,
        run_id: int,
        *,
        realtime: float | None = None,
        progress: Callable | None = None,
    ) -> Runner:
        """An interrupted run, taken up at its last checkpoint (:meth:`checkpoint`): what it
        recorded after the checkpoint is removed and will be drilled again, the same way --
        the random generators are restored with the plant and the controller.

        Raises
        ------
        ValueError
            Unknown run, a run finished or alive in another process, without a checkpoint,
            or with a checkpoint another build of drillsim wrote (:func:`code_build`); the
            run is then left as it was.
        FileNotFoundError
            No run store in ``store_dir``.
        """
        store = RunStore(store_dir, create=False)
        try:
            info = store.run(run_id)
            cp = store.checkpoint(run_id)
            state = None
            if info["state"] == "interrupted" and cp is not None:
                state = _restore(cp["state"], run_id)  # before anything recorded is removed
            writer = store.reopen(run_id)  # checks the state, removes what follows cp
        except BaseException:
            store.close()
            raise
        sim, ctl = state["simulator"], state["controller"]
        extra = dict(info.get("extra") or {})
        extra.setdefault("driller", type(ctl).__name__)
        self = cls(
            sim.scenario,  # the scenario plant and controller share, restored with them
            ctl,
            store_dir,
            realtime=realtime,
            progress=progress,
            extra=extra,
            scenario_text=info["scenario_yaml"],
            simulator=sim,
        )
        self.store, self.writer = store, writer
        self.measurements = state["measurements"]
        for name, value in state["counters"].items():
            setattr(self, name, value)
        self._results = getattr(ctl, "optimiser_results", None)
        self._wall0 = time.perf_counter() - cp["wall"]
        # in the store, not in the summary's count: the summary is the uninterrupted run's
        writer.event(sim.t, "resume", f"run resumed at t = {sim.t:.0f} s from its checkpoint")
        return self

    def run(self) -> RunResult:
        """Drill to the end and close the run; what it did."""
        state = "finished"
        try:
            if self.measurements is None:
                self.start()
            while not self.measurements.done:
                self.step()
        except BaseException:
            state = "interrupted"
            raise
        finally:
            self.finish(state)
        return RunResult(self.writer.run_id, self.summary, self._store_dir)

    def finish(self, state: str = "finished") -> dict:
        """Write the summary, mark the run ``state`` and close the store; the summary."""
        writer = self.writer
        if writer is None:  # stopped before the run was registered: nothing to close
            return {}
        error = None
        try:
            summary = self._summary()
        except Exception as exc:
            # the run is closed and kept whatever the summary's sums do; a finished run's
            # failure is raised once its store is closed, an interrupted one's is recorded
            error = exc
            summary = {
                "run_id": writer.run_id,
                "scenario": self.scenario.name,
                "simulated_time_s": round(float(self.simulator.t), 3),
                "summary_error": f"{type(exc).__name__}: {exc}",
            }
        writer.finish(state, summary)
        self.store.close()
        self.summary = summary
        if error is not None and state == "finished":
            raise error
        return summary

    def _summary(self) -> dict:
        """The run's summary, from the plant and the counters (see :meth:`finish`)."""
        sim, ctl, writer = self.simulator, self.controller, self.writer
        wall = time.perf_counter() - self._wall0
        misses = sim.miss_distances()
        manager = getattr(ctl, "manager", None)
        on_bottom = self._on_bottom_time
        summary = {
            "run_id": writer.run_id,
            "scenario": self.scenario.name,
            "driller": self.extra["driller"],
            "td_reached": bool(sim.hole_depth >= sim.total_depth - 1e-6),
            "final_md_m": round(float(sim.hole_depth), 3),
            "planned_td_m": round(float(sim.total_depth), 3),
            "simulated_time_s": round(float(sim.t), 3),
            "wall_time_s": round(wall, 3),
            "realtime_factor": round(float(sim.t) / wall, 1) if wall > 0 else math.inf,
            "average_rop_m_per_h": round(self._drilled / on_bottom * 3600.0, 3)
            if on_bottom > 0
            else 0.0,
            "targets": [{"name": n, "miss_distance_m": round(d, 3)} for n, d in misses],
            "tortuosity_deg_per_30m": round(sim.tortuosity(), 4),
            "limit_violations": int(self._violations),
            "stick_slip_time_fraction": round(self._stick_slip_time / self._rotating_time, 4)
            if self._rotating_time > 0
            else 0.0,
            "mitigation_events": int(manager.count) if manager is not None else 0,
            "bit_dull_grade": round(float(sim.dull), 4),
            "events": int(self._n_events),
            "surveys": len(sim.survey_log),
        }
        if self._results is not None:
            summary["optimiser"] = {
                name: {"wob_N": round(v["wob"], 1), "rpm": round(v["rpm"], 2)}
                for name, v in self._results().items()
            }
            writer.optimiser(self._results())
        return summary

    def _steer(self, sp: Setpoints) -> Setpoints:
        """The setpoints with the overrides and limits set from outside."""
        if self._override:
            sp = sp.replace(**self._override)
        if self._limits:
            changes = {}
            for name, value in self._limits.items():
                f = SETPOINT_LIMITS[name]
                current = getattr(sp, f)
                if current is not None and current > value:
                    changes[f] = value
            if changes:
                sp = sp.replace(**changes)
        return sp


def resume_run(store_dir, run_id: int, *, realtime=None, progress=None) -> RunResult:
    """Continue an interrupted run from its last checkpoint to the end (:meth:`Runner.resume`);
    what it did. The summary is that of the uninterrupted run with the same seed."""
    return Runner.resume(store_dir, run_id, realtime=realtime, progress=progress).run()


def run_scenario(scenario, store_dir="drillsim-runs", **options) -> RunResult:
    """Drill a scenario to TD with a controller: :func:`make_runner` (its parameters and
    keyword options: ``controller``, ``realtime``, ``progress``, ``steering``, ``driller``,
    ``mitigation``, ``warm_start``), then :meth:`Runner.run`."""
    return make_runner(scenario, store_dir, **options).run()


def make_runner(
    scenario,
    store_dir="drillsim-runs",
    *,
    controller=None,
    realtime=None,
    progress=None,
    steering: str = "auto",
    driller: str | None = None,
    mitigation: bool | None = None,
    warm_start: int | None = None,
) -> Runner:
    """A :class:`Runner` for a scenario with a built-in driller (or ``controller``), not started.

    Parameters
    ----------
    scenario : Scenario or str
        A built-in name, a file or a validated scenario.
    store_dir : str or Path
        Folder of the run store.
    controller : Controller, optional
        An outside controller; if given, ``driller``, ``mitigation`` and ``warm_start`` are
        not used.
    realtime : float, optional
        Pace the run at this many times the wall clock (1 = live); as fast as possible if None.
    progress : callable, optional
        Called as ``progress(simulator, measurements)`` about once a simulated minute.
    steering : {"auto", "pursuit", "pi", "areas"}
        The built-in driller's steering: pursuit of the (re-planned) path, the PI attitude
        controller with feedback linearisation, or the steering areas; ``auto`` takes PI for
        an RSS and pursuit for a bent motor.
    driller : {"auto", "roadmap"}, optional
        ``auto``: autodriller + optimiser + mitigation (:class:`drillsim.automation.
        AutoDriller`); ``roadmap``: the fixed-parameter roadmap driller. The scenario's
        ``controller.driller`` if None.
    mitigation : bool, optional
        Run the mitigation protocols (auto driller); the scenario's setting if None.
    warm_start : int, optional
        Run id in the same store whose optimiser results start the optimiser per formation.
    """
    sc = load_scenario(scenario)
    text = (
        scenario_yaml(sc.name)
        if isinstance(scenario, str) and scenario == sc.name
        else _dump_yaml(sc)
    )
    kind = driller or sc.controller.driller
    if kind not in ("auto", "roadmap"):
        raise ValueError(f"driller must be 'auto' or 'roadmap'; got {kind!r}")
    ws = None
    if warm_start is not None and controller is None:
        if kind != "auto":
            raise ValueError("--warm-start needs the auto driller (--driller auto)")
        store = RunStore(store_dir)
        try:
            ws = store.optimiser_results(int(warm_start))
        finally:
            store.close()
    well = assemble(sc)
    if controller is not None:
        ctl = controller
        extra = {"driller": type(controller).__name__}
    elif kind == "auto":
        ctl = AutoDriller(sc, steering=steering, mitigation=mitigation, warm_start=ws, well=well)
        extra = {
            "driller": "auto",
            "mitigation": ctl.mitigation_on,
            "warm_start": warm_start,
            "automation": sc.controller.automation.model_dump(mode="json"),
        }
    else:
        ctl = RoadmapDriller(sc, steering=steering, well=well)
        extra = {"driller": "roadmap"}
    runner = Runner(
        sc,
        ctl,
        store_dir,
        realtime=realtime,
        progress=progress,
        extra=extra,
        scenario_text=text,
        well=well,
    )
    return runner


def _reset(controller, first: Measurements) -> None:
    """Reset a controller with the first readings (or without, for one that takes none)."""
    reset = getattr(controller, "reset", None)
    if reset is None:
        return
    try:
        params = inspect.signature(reset).parameters
    except (TypeError, ValueError):
        params = {}
    if params:
        reset(first)
    else:
        reset()


def _dump_yaml(sc) -> str:
    return yaml.safe_dump(sc.model_dump(mode="json"), sort_keys=False)
