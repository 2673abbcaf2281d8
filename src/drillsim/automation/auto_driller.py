"""The automated driller: optimiser, autodriller, top-drive PLC and mitigation in one controller.

Seed figure 7.1: the optimiser (extremum seeking at 1 Hz) proposes WOB and RPM setpoints
inside the search window; a mitigation protocol overrides them while a dysfunction is being
dealt with; the setpoints go through their rate limits to the autodriller, which lowers the
block under its WOB, ROP, torque and differential-pressure limiters, and to the top-drive PLC,
which ramps the speed and switches soft torque. Steering, surveys and re-planning are the
directional driller's (:class:`~drillsim.automation.steering.DirectionalDriller`), as for the
roadmap driller; detection is :class:`~drillsim.automation.detection.DysfunctionDetector`.

Like any outside controller it sees only :class:`~drillsim.interface.Measurements` and answers
with :class:`~drillsim.interface.Setpoints`; what it knows besides is what a rig knows: the
scenario's string, hole sections, rig ratings, roadmap and the geological prognosis (formation
tops in TVD).
"""

from __future__ import annotations

import json
import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from drillsim.automation.block_control import BlockController, RateLimiter, TopDrivePLC
from drillsim.automation.detection import DysfunctionDetector
from drillsim.automation.esc import ExtremumSeeker
from drillsim.automation.mitigation import MitigationManager
from drillsim.automation.roadmap import DEFAULT_ROP_MAX, _Limited
from drillsim.automation.steering import DirectionalDriller
from drillsim.automation.window import OperatingWindow, predicted_rpm_floor
from drillsim.drillstring import axial_stiffness
from drillsim.equipment import TopDrive
from drillsim.formation import formation_at
from drillsim.indicators import mse_unchecked
from drillsim.interface import SLIDE_RATIO, Measurements, RigState, Setpoints
from drillsim.mechanics.string_loads import StringModel
from drillsim.scenario import Scenario, Well, assemble, load_scenario
from drillsim.trajectory import minimum_curvature

__all__ = ["AutoDriller"]

_DRILLING = (RigState.ROTATING, RigState.SLIDING)
_OFF_BOTTOM = (RigState.OFF_BOTTOM, RigState.CONNECTION_TO_BOTTOM)
_GRID_WOB = 7  # points of the predicted stick-slip window in WOB ...
_GRID_RPM = 8  # ... and in RPM
_HARD_WOB = 0.95  # the WOB command never exceeds this share of the helical-buckling WOB
_MU_LOW = 0.5  # the least bit-rock friction assumed when WOB is inferred from motor dP [-]
_TORQUE_SHARE = 0.95  # the torque limiter's setpoint: this share of the drive's envelope
_STALL_TORQUE_BACKOFF = 0.9  # a top-drive stall lowers that share by this factor
_SLIDE_DP_SHARE = 0.8  # sliding, the dP limiter drills at this share of the dP limit
_TORQUE_MARGIN = 0.85  # the RPM cap leaves this share of the drive's torque for drilling
#: An off-bottom torque read this much shallower than the hole [m] (two stands) no longer
#: gives the torque on bit: the string's own torque grows with the hole (about 10 N.m per
#: metre at 3 km on the default well), 0.6 kN.m over 60 m against a bit's 2-5 kN.m
_TORQUE_OFF_STALE = 60.0
#: A vibration protocol whose verdict is not clear this long after its action began [s]
#: ends with a critical alarm: the action's 120 s hold, then a whole classifier window at
#: the new pair (30 samples 10 s apart) and its 60 s dwell, twice over
_VIBRATION_GIVE_UP = 2 * (120.0 + 300.0 + 60.0)


@dataclass
class _References:
    """Off-bottom references the rig reads before going back to bottom."""

    torque_off: float | None = None  # rotating off bottom [N.m]
    torque_off_md: float = -math.inf  # the hole depth it was read at [m]
    torque_off_stale: bool = False  # said so (an event) since the last reading
    spp_off: float | None = None  # circulating off bottom [Pa]
    dp: deque = field(default_factory=lambda: deque(maxlen=5))  # motor dP readings [Pa]
    torque_drilling: float | None = None  # drilling torque, smoothed over a minute [N.m]


@dataclass
class _Limits:
    """What the driller has learned not to exceed (until the next formation)."""

    max_wob: float = math.inf  # helical-buckling WOB of the surveyed hole, this step's mode [N]
    # the same for a motor's slide, and rotating (an RSS: the two alike) [N]
    max_wob_sliding: float = math.inf
    max_wob_drilling: float = math.inf
    rpm_cap: float = math.inf  # the top drive's torque envelope [rev/min]
    starve_cap: float = math.inf  # RPM where the torque limiter starved the WOB [rev/min]
    wob_ceiling: float = math.inf  # left by a buckling or stall protocol [N]
    dp_ceiling: float = math.inf  # left by a stall protocol [Pa]
    # the torque limiter's setpoint as a share of the drive's envelope, lowered by each
    # top-drive stall (a rig's: kept from formation to formation)
    torque_share: float = _TORQUE_SHARE
    fixed: tuple | None = None  # the pair that cleared stick-slip without the optimiser
    wob_at_detection: float = math.inf  # [N]
    dp_at_detection: float = math.inf  # [Pa]


@dataclass
class _Rock:
    """What the driller knows of the formation it drills."""

    formation: object = None  # the prognosed formation (FormationSpec)
    entered: float | None = None  # when [s]
    tvd_md: float = -math.inf  # hole depth of the last TVD estimate [m]
    mu: float | None = None  # bit friction estimated from torque [-]
    mu_n: int = 0  # readings in that estimate
    floor_key: tuple | None = None  # (name, depth bucket, mu) of the last window prediction
    refs: list | None = None  # ROP and MSE of the first reading (the objective's scales)
    mse_term: float = 0.0  # the objective's last MSE term [-]
    j_smooth: float | None = None  # smoothed objective


class _HeldWob:
    """The last two minutes of WOB held by another limiter (None: WOB was in control)."""

    def __init__(self, size: int = 120):
        self.values: deque = deque(maxlen=size)
        self.n = 0
        self.total = 0.0

    def add(self, wob: float | None) -> None:
        if len(self.values) == self.values.maxlen:
            old = self.values[0]
            if old is not None:
                self.n -= 1
                self.total -= old
        self.values.append(wob)
        if wob is not None:
            self.n += 1
            self.total += wob


@dataclass
class _Readings:
    """One step's readings as the driller interprets them."""

    tob: float | None  # torque on bit: surface less off-bottom torque [N.m]
    bit_rpm: float  # surface plus the motor's no-load speed [rev/min]
    dp: float | None  # motor differential pressure [Pa]
    drilling: bool
    settled: bool


class AutoDriller:
    """Autodriller + extremum-seeking optimiser + dysfunction mitigation.

    Parameters
    ----------
    scenario : Scenario or str
    steering : {"auto", "pursuit", "pi", "areas"}
        As for :class:`~drillsim.automation.roadmap.RoadmapDriller`.
    mitigation : bool
        Run the mitigation protocols (default: the scenario's ``controller.mitigation``).
        Without them dysfunctions are still detected and alarmed, not acted on.
    optimise : bool
        Run the optimiser; if False the setpoints are the roadmap's nominal pair (the
        autodriller and the mitigation still work).
    warm_start : dict, optional
        ``{formation name: {"wob": N, "rpm": rev/min}}``: where the optimiser starts in each
        formation (e.g. :meth:`drillsim.store.RunStore.optimiser_results` of an earlier run).
    prognosis : sequence of FormationSpec, optional
        The formation tops the driller expects (default: the scenario's formations). A
        formation missing from it is a surprise the MSE classifier has to find.
    well : Well, optional
        The scenario's well objects, when already built.
    """

    def __init__(
        self,
        scenario,
        *,
        steering: str = "auto",
        mitigation: bool | None = None,
        optimise: bool = True,
        warm_start: dict | None = None,
        prognosis=None,
        well: Well | None = None,
    ):
        sc: Scenario = load_scenario(scenario)
        self.scenario = sc
        self.config = sc.controller.automation
        self.mitigation_on = sc.controller.mitigation if mitigation is None else bool(mitigation)
        self.optimise = bool(optimise)
        self.warm_start = dict(warm_start or {})
        self.prognosis = tuple(sc.formations if prognosis is None else prognosis)
        well = assemble(sc) if well is None else well
        self.directional = DirectionalDriller(sc, well, steering=steering)
        self._string = well.string
        self._wellbore = well.wellbore
        self._motor = well.motor is not None
        td = sc.rig.top_drive
        self._top_drive = TopDrive(td.max_rpm, td.max_torque, td.base_rpm, td.inertia)
        # the driller's torque limit stays under the tool joints' make-up torque too
        self._makeup = sc.drill_string.makeup_torque
        self._road = _Limited(sc)
        self.reset()

    @property
    def limits(self):
        """The driller's limits in force (:meth:`set_limits`), a
        :class:`~drillsim.scenario.schema.DrillerLimits`."""
        return self._road.limits

    def set_limits(self, **limits):
        """Set the driller's limits -- ``wob_max`` [N], ``rpm_max`` [rev/min], ``rop_max``
        [m/s], ``torque_max`` [N.m], ``dp_max`` [Pa], or strings with a unit -- over the
        roadmap's, from the next step on: the optimiser's window, the nominal pair and the
        limiters' setpoints obey them. Returns the limits now; raises pydantic's
        ``ValidationError`` (naming the field, the value and its range) and changes nothing
        for a bad one. None lifts a limit."""
        return self._road.set(**limits)

    def roadmap_at(self, md: float):
        """The roadmap step at ``md`` [m] under the driller's limits."""
        return self._road.at(md)

    # -- state ---------------------------------------------------------------------------------
    def reset(self, first: Measurements | None = None) -> None:
        """Start a new well."""
        c = self.config
        sc = self.scenario
        self.directional.reset()
        self.block = BlockController(max_block_speed=sc.rig.drawworks.max_block_speed)
        self.plc = TopDrivePLC(c.rpm_rate)
        self._wob_ramp = RateLimiter(c.wob_rate)
        self.esc = ExtremumSeeker(
            [c.wob_amplitude, c.rpm_amplitude],
            [c.wob_period, c.rpm_period],
            c.gain,
            plant_lags=[self.block.response_time, 0.0],
        )
        # the perturbation's room the window keeps [N, rev/min], floats for its projection
        self._esc_room = (float(c.wob_amplitude), float(c.rpm_amplitude))
        self.window = OperatingWindow()
        self.window.margin = c.rpm_amplitude + 5.0
        self.manager = MitigationManager(c.dwell)
        stall_dp = sc.drill_string.bha.stall_dp if self._motor else None
        self.detector = DysfunctionDetector(
            c, sc.bit.diameter, stall_dp, mwd_delay=sc.sensors.mwd_delay
        )
        self.events: list = []
        self._t_prev = None
        self._rock = _Rock()
        self._refs = _References()
        self._limits = _Limits()
        self._held = _HeldWob()
        self._last_alarm = None
        self._esc_running = False
        self._drilling_since = None
        self._sliding = False
        self._starved = 0
        self._torque_alarm = -math.inf
        self._k_ax = (None, None)
        self._soft = False
        self._best: dict[str, dict] = {}
        self._started = None
        self.external = None  # an outside policy's (wob, rpm, flow) (command())
        self.readings = None  # the last step's interpreted readings (_Readings)
        #: The block controller's limiter setpoints of the last step (SI; None: no limiter)
        self.adr_setpoints: dict = {
            "wob": None,
            "rop": None,
            "torque": None,
            "differential_pressure": None,
        }
        self.status = {
            "wob_setpoint": 0.0,
            "rpm_setpoint": 0.0,
            "active_limiter": 0,
            "alarm": 0,
            "mitigation": 0,
            "soft_torque": 0,
            "esc_objective": math.nan,
        }

    def command(self, wob: float, rpm: float, flow_rate: float | None = None) -> None:
        """Drill at an outside policy's WOB [N] and RPM [rev/min] (and flow [m^3/s]) in place
        of the optimiser's, from the next step on, held inside the driller's window; the rate
        limits, the hard WOB limit, block control, steering and the rig crew go on as always.
        ``command(None, None)`` hands back to the optimiser."""
        if wob is None and rpm is None:
            self.external = None
            return
        for name, v, hi in (("wob", wob, 5e6), ("rpm", rpm, 1000.0)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= hi):
                raise ValueError(f"{name} must be a number in [0, {hi:g}], got {v!r}")
        if flow_rate is not None and not (math.isfinite(flow_rate) and 0.0 <= flow_rate <= 1.0):
            raise ValueError(f"flow_rate must be in [0, 1] m^3/s, got {flow_rate!r}")
        self.external = (float(wob), float(rpm), None if flow_rate is None else float(flow_rate))

    @property
    def adr(self) -> BlockController:
        """The block controller (the rig's autodriller), by its short name."""
        return self.block

    @property
    def formation(self):
        """The formation the driller believes it drills, by the prognosis (None before)."""
        return self._rock.formation

    @property
    def classifier(self):
        """The MSE/DS/DOC classifier of the detector."""
        return self.detector.classifier

    def operating_view(self, m: Measurements) -> dict:
        """The WOB x RPM window as the optimiser sees it now, for a display (SI).

        ``box`` (WOB low, high [N], RPM low, high [rev/min]); ``buckling_wob`` and
        ``buckling_alarm_wob`` [N]; ``torque_envelope``: ``[rpm, wob]`` pairs where the surface
        torque reaches the torque limiter's setpoint, by the torque per WOB read now (empty
        off bottom); ``learned_stick_slip``: the ``[wob, rpm]`` where stick-slip was found;
        ``point``: the setpoints; the objective, whether the optimiser is on, the formation
        and the best pair found per formation.
        """
        win = self.window
        status = self.status
        t_off = self._refs.torque_off or 0.0
        envelope = []
        if m.wob > 1e3 and m.surface_rpm > 1.0 and m.surface_torque > t_off:
            per_wob = (m.surface_torque - t_off) / m.wob
            road = self.roadmap_at(m.hole_depth)
            for n in np.linspace(max(win.rpm_lo - 20.0, 1.0), win.rpm_hi + 20.0, 13):
                t_lim = self._torque_setpoint(float(n), road)
                envelope.append([float(n), max((t_lim - t_off) / per_wob, 0.0)])
        formation = self.formation
        return {
            "box": [win.wob_lo, win.wob_hi, win.rpm_lo, win.rpm_hi],
            "buckling_wob": self._limits.max_wob,
            "buckling_alarm_wob": self.config.buckling_margin * self._limits.max_wob,
            "torque_envelope": envelope,
            "learned_stick_slip": [list(p) for p in win.learned],
            "point": [status["wob_setpoint"], status["rpm_setpoint"]],
            "objective": status["esc_objective"],
            "objective_kind": self.config.objective,
            "on": self.optimise,
            "formation": formation.name if formation is not None else None,
            "best": self.optimiser_results(),
        }

    # -- the rig's knowledge -------------------------------------------------------------------
    def _stiffness(self, md: float) -> float:
        key = int(md // 10.0)
        if self._k_ax[0] != key:
            self._k_ax = (key, axial_stiffness(self._string, max(md, 1.0)))
        return self._k_ax[1]

    def _update_buckling(self, m: Measurements) -> None:
        """Helical-buckling WOB of the string in the surveyed hole (after each survey)."""
        sv = self.directional.survey
        md, inc, azi = list(sv.md), list(sv.inc), list(sv.azi)
        if m.hole_depth > md[-1] + 0.5:
            md.append(m.hole_depth)
            # the MWD reading, noisy (it can read below zero near vertical)
            inc.append(min(max(m.mwd_inc, 0.0), 180.0) if math.isfinite(m.mwd_inc) else inc[-1])
            azi.append(m.mwd_azi % 360.0 if math.isfinite(m.mwd_azi) else azi[-1])
        model = StringModel(
            minimum_curvature(np.array(md), np.array(inc), np.array(azi)),
            self._string,
            self._wellbore,
            self.scenario.mud.density,
            max_course=30.0,
        )
        # a motor slides and rotates, each mode with its limit (step() takes the one steered);
        # it was once the slide's for both, and a lateral whose slide buckled at no WOB was
        # rotated at none either
        lim = self._limits
        lim.max_wob_drilling, lim.max_wob_sliding = model.max_wob_modes(
            m.hole_depth, self._motor, wob_cap=1.0e6
        )

    def _box(self, road):
        c = self.config
        lim = self._limits
        wob_lo = road.wob_min if road.wob_min is not None else 0.5 * road.wob
        wob_hi = road.wob_max if road.wob_max is not None else 1.5 * road.wob
        wob_room = 2.0 * c.wob_amplitude + 1.0  # the narrowest box the perturbation fits
        rpm_room = 2.0 * c.rpm_amplitude + 1.0
        # figure 7.8: while another limiter holds the block, the WOB it allows is the bound
        n_held = self._held.n
        if len(self._held.values) >= 60 and n_held > 0.5 * len(self._held.values):
            # the estimate stays an amplitude above it: the perturbation does not give the
            # WOB loop the block back, and the ROP a limiter holds is not lost at its troughs
            held = self._held.total / n_held + 2.0 * c.wob_amplitude
            wob_hi = max(min(wob_hi, held), wob_lo + wob_room)
        # hard limits last, and over the roadmap's lower bounds: buckling, what the
        # mitigation learned, the top drive's rating and its torque envelope
        wob_hi = min(wob_hi, c.buckling_margin * lim.max_wob, lim.wob_ceiling)
        wob_lo = max(min(wob_lo, wob_hi - wob_room), 0.0)
        wob_hi = max(wob_hi, wob_lo + 1.0)
        rpm_lo = road.rpm_min if road.rpm_min is not None else 0.5 * road.rpm
        rpm_hi = road.rpm_max if road.rpm_max is not None else 1.5 * road.rpm
        rpm_hi = max(rpm_hi, rpm_lo + rpm_room)
        rpm_hi = min(rpm_hi, self.scenario.rig.top_drive.max_rpm, lim.rpm_cap)
        rpm_lo = max(min(rpm_lo, rpm_hi - rpm_room), 0.0)
        rpm_hi = max(rpm_hi, rpm_lo + 1.0)
        return wob_lo, wob_hi, rpm_lo, rpm_hi

    def _update_floor(self, m: Measurements, tob: float | None) -> None:
        """Predict the stick-slip window when the rock, the depth or the friction moved."""
        rock = self._rock
        # the estimate needs a WOB well above the torque reading's noise
        if (
            tob is None
            or m.wob <= 0.3 * self.status["wob_setpoint"]
            or m.rig_state != RigState.ROTATING
        ):
            return
        mu = 3.0 * tob / (self.scenario.bit.diameter * m.wob)
        if not (0.05 < mu < 2.5):
            return
        rock.mu = mu if rock.mu is None else rock.mu + 0.02 * (mu - rock.mu)
        rock.mu_n += 1
        if rock.mu_n < 60:
            return  # a minute of readings before the first prediction
        key = (rock.formation.name, int(m.hole_depth // 150.0))
        if rock.floor_key is not None and rock.floor_key[:2] == key:
            if abs(rock.mu / rock.floor_key[2] - 1.0) < 0.2:
                return
        w = self.window
        wob = np.linspace(w.wob_lo, w.wob_hi, _GRID_WOB)
        rpm = np.linspace(max(w.rpm_lo, 10.0), w.rpm_hi, _GRID_RPM)
        # with a motor the bit turns at rotary + motor speed, and so does its friction
        motor = self._motor_rpm(m)
        floor = (
            predicted_rpm_floor(
                self._string,
                m.hole_depth,
                self.scenario.bit.diameter,
                rock.mu,
                wob,
                rpm + motor,
                self.config.sss_threshold,
            )
            - motor
        )
        w.set_predicted_floor(wob, floor)
        rock.floor_key = (*key, rock.mu)

    # -- objective -----------------------------------------------------------------------------
    def _objective(self, m: Measurements, tob: float | None, bit_rpm: float) -> float:
        rop = m.rop * 3600.0  # [m/h]
        if self.config.objective == "rop":
            return rop
        mse = (
            mse_unchecked(m.wob, bit_rpm, tob, m.rop, self.scenario.bit.diameter)
            if (tob is not None and m.rop > 0 and m.wob > 0 and bit_rpm > 0)
            else math.nan
        )
        rock = self._rock
        if rock.refs is None:
            if not math.isfinite(mse):
                return rop
            rock.refs = [max(rop, 1e-3), max(mse, 1.0)]
        # Payette-type weighted objective, both terms relative to the formation's first
        # reading. A reading without an MSE (no torque on bit: an off-bottom torque from far
        # up the hole) keeps the last MSE term, so the objective does not jump by that term
        # (or to the ROP in m/h) and the optimiser read the jump as a gradient
        if math.isfinite(mse):
            rock.mse_term = self.config.mse_weight * mse / rock.refs[1]
        return rop / rock.refs[0] - rock.mse_term

    # -- the step ------------------------------------------------------------------------------
    def step(self, m: Measurements) -> Setpoints:
        """The next setpoints for these readings.

        In order: steering (surveys, re-planning), the rock by the prognosis, the readings'
        interpretation, the search window, detection and mitigation, the optimiser's (or a
        protocol's) WOB and RPM, their rate limits, and block control.
        """
        sc = self.scenario
        dt = sc.simulation.dt if self._t_prev is None else max(m.time - self._t_prev, 1e-6)
        self._t_prev = m.time
        new_survey = bool(m.surveys)
        toolface, ratio = self.directional.command(m)  # steering, surveys, re-planning
        self._pull_events(self.directional.events)
        road = self._road.at(m.hole_depth)
        if new_survey or self._started is None:
            self._update_buckling(m)
        lim = self._limits  # the helical-buckling WOB of the mode steered: slide or rotate
        slide = self._motor and ratio >= SLIDE_RATIO
        lim.max_wob = lim.max_wob_sliding if slide else lim.max_wob_drilling
        self._follow_formation(m, road)
        r = self._read(m)
        self.readings = r
        self._torque_envelope(m, road)
        box = self._box(road)
        self.window.set_box(*box)
        if r.settled:
            self._update_floor(m, r.tob)
        self._detect(m, r)
        wob_sp, rpm_sp, objective = self._optimise(m, road, box, r, dt)
        flow_sp = road.flow_rate
        if self.external is not None and self.external[2] is not None:
            flow_sp = min(max(self.external[2], 0.0), sc.rig.pumps.max_flow)
        wob_sp, rpm_sp, flow, on_bottom, stop_block = self._protocol(wob_sp, rpm_sp, flow_sp, box)
        # rate limits (table 7.1) and the top-drive PLC
        # a hard limit whatever asks for the WOB (optimiser, roadmap or protocol): 95 % of the
        # helical-buckling WOB of the surveyed hole; the alarm comes at buckling_margin
        wob_sp = min(wob_sp, _HARD_WOB * self._limits.max_wob)
        wob_cmd = self._wob_ramp(wob_sp, dt)
        rpm_cmd = self.plc.step(rpm_sp, dt)
        self.plc.soft_torque = self._soft
        block = self._block_speed(
            m, road, box, r, dt, wob_cmd, rpm_cmd, ratio, on_bottom, stop_block
        )
        self._pull_events(self.manager.events)
        self.status = {
            "wob_setpoint": wob_cmd,
            "rpm_setpoint": rpm_cmd,
            "active_limiter": self.block.active_code if block is not None else 0,
            "alarm": self.manager.alarm,
            "mitigation": self.manager.code,
            "soft_torque": int(self._soft),
            "esc_objective": objective,
        }
        if self._started is None:
            self._started = m.time
        return Setpoints(
            wob=wob_cmd,
            rpm=rpm_cmd,
            flow_rate=flow,
            rop_max=road.rop_max if road.rop_max is not None else DEFAULT_ROP_MAX,
            toolface=toolface,
            steering_ratio=ratio,
            on_bottom=on_bottom,
            block_speed=block if block is not None else (None if on_bottom else 0.0),
            soft_torque=self._soft,
        )

    def _follow_formation(self, m: Measurements, road) -> None:
        """The formation by the prognosis, at the bit's estimated TVD (every 0.2 m of hole)."""
        rock = self._rock
        if rock.formation is None or m.hole_depth - rock.tvd_md >= 0.2:
            rock.tvd_md = m.hole_depth
            tvd = self.directional.bit_tvd(m)
            formation = formation_at(self.prognosis, tvd)
            if rock.formation is None:
                self._enter_formation(formation, m, road)
            elif formation.name != rock.formation.name:
                # 1 m of hysteresis about the top: the TVD estimate carries the MWD's noise
                if abs(tvd - max(formation.top_tvd, rock.formation.top_tvd)) > 1.0:
                    self._enter_formation(formation, m, road)

    def _read(self, m: Measurements) -> _Readings:
        """Off-bottom references, torque on bit, motor dP, and whether drilling has settled."""
        refs = self._refs
        if m.rig_state in _OFF_BOTTOM and m.surface_rpm > 1.0:
            refs.torque_off = m.surface_torque
            refs.torque_off_md = m.hole_depth
            refs.torque_off_stale = False
        if m.rig_state in _OFF_BOTTOM and m.spp > 0:
            refs.spp_off = m.spp
        fresh = m.hole_depth - refs.torque_off_md <= _TORQUE_OFF_STALE
        if refs.torque_off is not None and not fresh and not refs.torque_off_stale:
            # a motor well that slides out of every connection never turns off bottom: the
            # surface torque less a reference from far up the hole is the string's own
            # torque, not the bit's (ten times the bit's on the bent-motor well at TD)
            refs.torque_off_stale = True
            self.events.append(
                (
                    m.time,
                    "alarm",
                    f"severity 1: no off-bottom torque read for {_TORQUE_OFF_STALE:g} m of hole "
                    f"(last at {refs.torque_off_md:.0f} m MD): the torque on bit, the MSE and "
                    "its classifier wait for the string to turn off bottom again",
                )
            )
        tob = (
            max(m.surface_torque - refs.torque_off, 0.0)
            if (refs.torque_off is not None and fresh and m.surface_rpm > 1.0)
            else None
        )
        bit_rpm = m.surface_rpm + self._motor_rpm(m)
        dp = None
        if self._motor and refs.spp_off is not None and m.spp > 0 and m.rig_state in _DRILLING:
            refs.dp.append(m.spp - refs.spp_off)
            dp = float(np.mean(refs.dp))
        drilling = m.rig_state in _DRILLING
        if drilling:
            self._drilling_since = m.time if self._drilling_since is None else self._drilling_since
        else:
            self._drilling_since = None
        settled = (
            self._drilling_since is not None
            and m.time - self._drilling_since >= self.config.settle_time
        )
        return _Readings(tob, bit_rpm, dp, drilling, settled)

    def _optimise(self, m: Measurements, road, box, r: _Readings, dt: float):
        """The optimiser's WOB and RPM (or the roadmap's pair without it), and its objective."""
        wob_lo, wob_hi, rpm_lo, rpm_hi = box
        wob_hi_road = road.wob_max if road.wob_max is not None else math.inf
        lo = (wob_lo, rpm_lo)
        hi = (wob_hi, rpm_hi)
        if self.external is not None:
            # an outside policy's pair (command()), held inside the driller's window; the
            # rate limits, the hard WOB limit and block control still act below it
            objective = self._objective(m, r.tob, r.bit_rpm) if r.drilling else math.nan
            w_ext, r_ext = self.external[0], self.external[1]
            return (
                float(min(max(w_ext, wob_lo), wob_hi)),
                float(min(max(r_ext, rpm_lo), rpm_hi)),
                objective,
            )
        run_esc = (
            self.optimise
            and m.rig_state == RigState.ROTATING
            and r.settled
            and not self.manager.active
        )
        objective = self._objective(m, r.tob, r.bit_rpm) if r.drilling else math.nan
        if run_esc and math.isfinite(objective):
            if not self._esc_running:
                self.esc.resync(objective)
                self._esc_running = True
            # the seeker's step through the window's projection, compiled: the same numbers
            # as esc.step(objective, dt, lo, hi, project) with project(u) the window's
            # project_pair(u[0], u[1], *self._esc_room)
            u = self.esc.step_in_window(objective, dt, lo, hi, self.window, self._esc_room)
            self._track_best(objective)
        else:
            self._esc_running = False
            if self.optimise:
                self.esc.constrain_in_window(lo, hi, self.window, self._esc_room)
                u = self.esc.estimate
            else:
                # the roadmap's pair within the driller's limits (and what mitigation has
                # learned), not the window: the protocols are what protects it
                lim = self._limits
                w0, r0 = lim.fixed if lim.fixed is not None else (road.wob, road.rpm)
                u = np.array(
                    [
                        min(max(w0, wob_lo), min(lim.wob_ceiling, wob_hi_road)),
                        min(max(r0, rpm_lo), rpm_hi),
                    ]
                )
        return float(u[0]), float(u[1]), objective

    def _protocol(self, wob_sp: float, rpm_sp: float, flow: float, box):
        """A running protocol's changes to the setpoints: (wob, rpm, flow, on_bottom, stop)."""
        wob_lo, wob_hi, rpm_lo, rpm_hi = box
        on_bottom = True
        stop_block = False
        act = self.manager.action if self.mitigation_on else None
        if act is not None:
            running = self.manager.running
            wob_sp = running.base_wob * act.wob_factor
            rpm_sp = running.base_rpm * act.rpm_factor
            if act.rpm_to_max:
                rpm_sp = rpm_hi
            if act.wob_to_limit is not None:
                wob_sp = min(wob_sp, act.wob_to_limit * self._limits.max_wob)
            if act.soft_torque:
                self._soft = True
            flow = min(flow * act.flow_factor, self.scenario.rig.pumps.max_flow)
            on_bottom = not act.off_bottom
            stop_block = act.stop_block
            wob_sp = min(max(wob_sp, wob_lo), wob_hi)
            rpm_sp = min(max(rpm_sp, rpm_lo), rpm_hi)
        return wob_sp, rpm_sp, flow, on_bottom, stop_block

    def _block_speed(
        self, m, road, box, r: _Readings, dt, wob_cmd, rpm_cmd, ratio, on_bottom, stop_block
    ):
        """The block controller's lowering speed [m/s], or None off bottom."""
        sc = self.scenario
        if not (
            m.rig_state in (RigState.ROTATING, RigState.SLIDING, RigState.OFF_BOTTOM) and on_bottom
        ):
            self.block.suspend()
            return None
        _, wob_hi, _, _ = box
        wob_hi_road = road.wob_max if road.wob_max is not None else math.inf
        torque_sp = self._torque_setpoint(rpm_cmd, road)
        dp_sp = road.dp_max
        if self._motor and dp_sp is None:
            dp_sp = sc.drill_string.bha.max_dp
        if dp_sp is not None:
            dp_sp = min(dp_sp, self._limits.dp_ceiling)
        wob_reading, dp_per_wob = m.wob, None
        slide = self._motor and ratio >= SLIDE_RATIO
        if slide != self._sliding:
            # rotate <-> slide: the bit's speed and so the ROP per WOB jump; the block
            # starts again from rest rather than at a speed the new mode cannot drill
            self.block.suspend()
            self._sliding = slide
        if slide and r.dp is not None:
            # sliding: the surface WOB is wall drag; drill on the motor's dP, at 80 % of
            # the dP limit (the driller's sliding practice). The loop is tuned on the
            # motor's torque constant and the bit with a nominal friction of 1 (the
            # estimate from rotating torque carries the string's extra drag)
            bha = sc.drill_string.bha
            per_mu = bha.max_dp / bha.max_torque * sc.bit.diameter / 3.0  # [Pa/N]
            dp_per_wob = per_mu * 1.0
            # and never more dP than the WOB limit gives with the least bit friction the
            # driller allows for (0.5, PDC in soft rock): the true WOB stays under it
            wob_limit = min(wob_hi, wob_hi_road)
            dp_sp = min(_SLIDE_DP_SHARE * dp_sp, per_mu * _MU_LOW * wob_limit)
            wob_reading = None
        rotating = m.surface_rpm > 1.0
        self.adr_setpoints = {
            "wob": None if wob_reading is None else max(wob_cmd, 1.0),
            "rop": road.rop_max,
            "torque": torque_sp if rotating else None,
            "differential_pressure": dp_sp,
        }
        block = self.block.step(
            dt,
            self._stiffness(m.hole_depth),
            wob_reading,
            m.rop,
            dp_per_wob=dp_per_wob,
            wob_setpoint=max(wob_cmd, 1.0),
            rop_setpoint=road.rop_max,
            torque=m.surface_torque if rotating else None,
            torque_setpoint=torque_sp if rotating else None,
            torque_off_bottom=self._refs.torque_off or 0.0,
            dp=r.dp,
            dp_setpoint=dp_sp,
        )
        if stop_block:
            block = 0.0
            self.block.block_speed = 0.0
        held = self.block.active not in ("wob", "none") and m.rig_state == RigState.ROTATING
        self._held.add(m.wob if held else None)
        return block

    def _rig_torque(self, rpm: float) -> float:
        """The drive's continuous torque at a speed [rev/min] (its torque-speed envelope) or
        the tool joints' make-up torque, whichever is lower [N.m]."""
        torque = self._top_drive.torque_limit(rpm)
        return self._makeup if self._makeup is not None and self._makeup < torque else torque

    def _torque_setpoint(self, rpm: float, road) -> float:
        """The torque limiter's setpoint at a speed [N.m]: 95 % of :meth:`_rig_torque`, under
        the roadmap's ``torque_max``."""
        torque = self._rig_torque(rpm) * self._limits.torque_share
        return torque if road.torque_max is None else min(torque, road.torque_max)

    def _torque_envelope(self, m: Measurements, road) -> None:
        """Keep RPM where the top drive has the torque to drill (constant power above base).

        With the drilling torque ``T`` read now (smoothed over a minute), the highest RPM
        whose continuous torque still leaves 15 % of margin is ``0.85 T_max N_base / T``. If
        the torque limiter nevertheless holds the block with almost no WOB for a minute -- the
        string's own torque at this RPM takes all the drive has -- the RPM comes down 10 %
        while it is above the drive's base speed (below it the rating does not grow), and a
        critical alarm says so when lowering RPM can no longer help.
        """
        if m.rig_state != RigState.ROTATING or m.surface_rpm <= 1.0:
            return
        refs, lim = self._refs, self._limits
        a = 1.0 / 60.0
        t = m.surface_torque
        refs.torque_drilling = (
            t
            if refs.torque_drilling is None
            else (refs.torque_drilling + a * (t - refs.torque_drilling))
        )
        td = self.scenario.rig.top_drive
        cap = _TORQUE_MARGIN * td.max_torque * td.base_rpm / max(refs.torque_drilling, 1.0)
        starved = self.block.active == "torque" and m.wob < 0.2 * max(
            self.status["wob_setpoint"], 1.0
        )
        self._starved = self._starved + 1 if starved else 0
        if self._starved >= 60:
            self._starved = 0
            if m.surface_rpm > 1.05 * td.base_rpm:
                lim.starve_cap = 0.9 * m.surface_rpm
                self.events.append(
                    (
                        m.time,
                        "limit",
                        f"torque limit at {m.surface_rpm:.0f} rpm: RPM capped at "
                        f"{lim.starve_cap:.0f}",
                    )
                )
            elif m.time - self._torque_alarm >= 600.0:
                self._torque_alarm = m.time
                self.events.append(
                    (
                        m.time,
                        "alarm",
                        # the drilling torque with the WOB starved to under a fifth of its
                        # setpoint is the string's own, near enough: it is not an off-bottom
                        # reading (the string is on bottom, turning)
                        f"severity 3: the string takes {refs.torque_drilling / 1e3:.1f} kN.m "
                        f"with almost no weight on the bit (the drilling torque over a "
                        f"minute), all the torque limiter allows "
                        f"({self._binding_torque(m.surface_rpm, road)}); no WOB can be applied",
                    )
                )
        lim.rpm_cap = min(cap, lim.starve_cap, td.max_rpm)

    def _binding_torque(self, rpm: float, road) -> str:
        """Which limit sets :meth:`_torque_setpoint` at a speed, with its value: the drive's
        envelope, the tool joints' make-up or the roadmap's ``torque_max``."""
        limit, share = self._rig_torque(rpm), self._limits.torque_share
        if road.torque_max is not None and road.torque_max < share * limit:
            return f"the roadmap's torque_max, {road.torque_max / 1e3:.1f} kN.m"
        name = (
            "the tool joints' make-up torque"
            if limit == self._makeup
            else "the top drive's rating at this speed"
        )
        return f"{share:.0%} of {name}, {limit / 1e3:.1f} kN.m"

    def _motor_rpm(self, m: Measurements) -> float:
        """The motor's no-load speed at the flow read [rev/min] (0 without a motor)."""
        if not self._motor:
            return 0.0
        bha = self.scenario.drill_string.bha
        return 60.0 * bha.rev_per_volume * min(m.flow_in, bha.max_flow)

    # -- detection and mitigation --------------------------------------------------------------
    def _detect(self, m: Measurements, r: _Readings) -> None:
        """Detect (always) and run or alarm the protocols (when mitigation is on)."""
        t = m.time
        mgr = self.manager
        lim = self._limits
        wob_sp, rpm_sp = self.status["wob_setpoint"], self.status["rpm_setpoint"]
        rock = self._rock
        f = self.detector.update(
            m,
            r.tob,
            r.bit_rpm,
            r.dp,
            settled=r.settled,
            max_wob=lim.max_wob,
            wob_setpoint=wob_sp,
            # the classifier is not fed while a protocol changes the parameters, but it is
            # the vibration protocol's only indicator: fed then, or its verdict never clears
            # (the bent-motor well held one 27 h, to TD, with the optimiser stopped)
            protocol_running=mgr.active and mgr.running.name != "vibration",
            fresh_formation=rock.entered is not None and t - rock.entered < 600.0,
            rpm_setpoint=rpm_sp,
            torque_limit=self._top_drive.torque_limit(rpm_sp),
        )
        if mgr.active and self.mitigation_on:
            # a stall (severity 3) does not wait for a lesser protocol to finish
            if f.torque_stall and mgr.running.name != "torque_stall":
                mgr.abandon(t, "a top-drive stall takes precedence")
            elif f.torque_stall and not (mgr.action.stop_block or mgr.action.off_bottom):
                # stalled again going back to drilling: -25 % was not enough; the protocol
                # starts over from the WOB of now (another 25 % off, picked up first)
                mgr.abandon(t, "the top drive stalled again: the protocol starts over")
            elif f.stall and mgr.running.name not in ("motor_stall", "torque_stall"):
                mgr.abandon(t, "a motor stall takes precedence")
        if not mgr.active:
            found = self.detector.candidate(f, m, r.dp, lim.max_wob)
            if found is not None:
                self._start_protocol(*found, m, r, wob_sp, rpm_sp)
            return
        # a protocol is running: is its indicator clear?
        kind = mgr.running.name
        clear = self.detector.is_clear(kind, m, f, r.dp, lim.max_wob)
        if kind == "wear_or_balling" and mgr.running.step == 2 and not clear:
            # the protocol is through and the bit still cuts poorly: a worn bit
            if t - mgr.running.step_start >= 120.0:
                self.events.append(
                    (t, "alarm", "severity 3: bit worn or balled; consider tripping")
                )
                self.classifier.reset()
                clear = True
        if kind == "vibration" and not clear and t - mgr.running.step_start >= _VIBRATION_GIVE_UP:
            # the new pair has not cleared it: the driller is told, and the pair is kept
            self.events.append(
                (
                    t,
                    "alarm",
                    "severity 3: vibration persists at the mitigated WOB and RPM; check the "
                    "BHA and the parameters",
                )
            )
            self.classifier.reset()
            clear = True
        if mgr.update(t, clear) == "recovered":
            self._recovered(kind, m)

    def _start_protocol(self, name, evidence, m, r, wob_sp, rpm_sp) -> None:
        t = m.time
        if self.mitigation_on:
            self.manager.start(name, t, wob_sp, rpm_sp, evidence)
            self._limits.wob_at_detection = m.wob
            self._limits.dp_at_detection = r.dp if r.dp is not None else math.inf
            if name == "stick_slip":
                # the window learns: no more WOB and no less RPM than here
                self.window.learn(wob_sp, rpm_sp)
            if name == "torque_stall":
                # the limiter's overshoot reached the rating: it holds 10 % further under
                # it from now on (never under half: a stall there is not the overshoot)
                lim = self._limits
                lim.torque_share = max(_STALL_TORQUE_BACKOFF * lim.torque_share, 0.5)
            if name == "formation_change":
                self._restart_esc(m, keep=True)
                self.classifier.reset()  # the new rock is the new baseline
        else:
            # detected and alarmed, not acted on
            key = (name, int(t // 600.0))  # one alarm per kind per 10 min
            if key != self._last_alarm:
                self.events.append((t, "alarm", f"severity 2: {name} detected (mitigation off)"))
                self._last_alarm = key

    def _recovered(self, kind: str, m: Measurements) -> None:
        """A protocol's indicator stayed clear: learn from it, and optimise again."""
        lim = self._limits
        self._restart_esc(m, keep=True)
        if kind in ("stick_slip", "vibration"):
            # without the optimiser the pair that cleared it is kept for the formation
            lim.fixed = (self.status["wob_setpoint"], self.status["rpm_setpoint"])
        if kind == "motor_stall":
            # the dP limiter was too high for this motor: 80 % of the dP that alarmed
            lim.dp_ceiling = min(lim.dp_ceiling, 0.8 * lim.dp_at_detection)
        if kind in ("buckling", "motor_stall", "torque_stall"):
            # the WOB the protocol settled on is the ceiling until the next formation,
            # and never more than 90 % of the WOB at which the dysfunction showed
            lim.wob_ceiling = min(
                lim.wob_ceiling,
                self.status["wob_setpoint"] * 1.02,
                0.9 * lim.wob_at_detection,
            )
        if kind != "stick_slip":
            self.classifier.reset()

    def _restart_esc(self, m, keep: bool) -> None:
        """Start the optimiser again from the setpoints of the moment (or the warm start)."""
        u = np.array([self.status["wob_setpoint"], self.status["rpm_setpoint"]])
        name = self._rock.formation.name if self._rock.formation is not None else None
        if not keep and name in self.warm_start:
            ws = self.warm_start[name]
            u = np.array([ws["wob"], ws["rpm"]])
        self.esc.reset(u, keep_phase=True)
        self._esc_running = False

    def _enter_formation(self, formation, m, road) -> None:
        old = self._rock.formation
        self._rock = _Rock(formation=formation, entered=m.time, tvd_md=self._rock.tvd_md)
        self.window.forget()
        self._soft = False
        self.plc.soft_torque = False
        lim = self._limits
        lim.rpm_cap = math.inf
        lim.starve_cap = math.inf
        lim.wob_ceiling = math.inf
        lim.fixed = None
        self._refs.torque_drilling = None
        self.classifier.reset()
        if self.manager.active:
            self.manager.abandon(m.time, f"entered {formation.name}")
        if formation.name in self.warm_start:
            ws = self.warm_start[formation.name]
            start = np.array([ws["wob"], ws["rpm"]])
            how = "warm start"
        elif old is None:
            start = np.array([road.wob, road.rpm])
            how = "roadmap"
        else:
            start = self.esc.estimate.copy()
            how = "carried over"
        self.esc.reset(start, keep_phase=True)
        self._esc_running = False
        self.events.append(
            (
                m.time,
                "formation",
                json.dumps(
                    {
                        "formation": formation.name,
                        "md": round(m.hole_depth, 1),
                        "optimiser_start": how,
                        "wob_N": round(float(start[0]), 1),
                        "rpm": round(float(start[1]), 2),
                    }
                ),
            )
        )

    def _track_best(self, objective: float) -> None:
        """The best estimate in this formation: smoothed objective over the slow period."""
        rock = self._rock
        tau = max(self.config.wob_period, self.config.rpm_period)
        if rock.j_smooth is None:
            rock.j_smooth = objective
        else:
            rock.j_smooth += (objective - rock.j_smooth) / tau
        name = rock.formation.name
        best = self._best.get(name)
        if best is None or rock.j_smooth >= best["objective"]:
            self._best[name] = {
                "wob": float(self.esc.estimate[0]),
                "rpm": float(self.esc.estimate[1]),
                "objective": float(rock.j_smooth),
            }

    def optimiser_results(self) -> dict:
        """Best setpoints found per formation: ``{name: {"wob": N, "rpm": rev/min,
        "objective": J}}`` (``J`` in m/h for the ROP objective)."""
        return {k: dict(v) for k, v in self._best.items()}

    def _pull_events(self, source: list) -> None:
        if source:
            self.events.extend(source)
            source.clear()
