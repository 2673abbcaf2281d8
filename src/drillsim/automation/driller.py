"""The automated driller: optimiser, autodriller, top-drive PLC and mitigation in one controller.

Seed figure 7.1: the optimiser (extremum seeking at 1 Hz) proposes WOB and RPM setpoints
inside the search window; a mitigation protocol overrides them while a dysfunction is being
dealt with; the setpoints go through their rate limits to the autodriller, which lowers the
block under its WOB, ROP, torque and differential-pressure limiters, and to the top-drive PLC,
which ramps the speed and switches soft torque. Steering, surveys and re-planning are the
roadmap driller's (:class:`~drillsim.engine.driller.RoadmapDriller`), unchanged.

Like any outside controller it sees only :class:`~drillsim.engine.simulator.Measurements` and
answers with :class:`~drillsim.engine.simulator.Setpoints`; what it knows besides is what a
rig knows: the scenario's string, hole sections, rig ratings, roadmap and the geological
prognosis (formation tops in TVD).
"""

from __future__ import annotations

import json
import math
from collections import deque

import numpy as np

from drillsim.automation.autodriller import Autodriller, RateLimiter, TopDrivePLC
from drillsim.automation.esc import ExtremumSeeker
from drillsim.automation.mitigation import MitigationManager, StickSlipMonitor
from drillsim.automation.window import OperatingWindow, predicted_rpm_floor
from drillsim.diagnosis import DysfunctionClassifier
from drillsim.drillstring import axial_stiffness
from drillsim.engine.driller import RoadmapDriller
from drillsim.engine.equipment import TopDrive
from drillsim.engine.simulator import Measurements, Setpoints
from drillsim.formation import formation_at
from drillsim.indicators import mechanical_specific_energy
from drillsim.mechanics.string_loads import StringModel
from drillsim.scenario import Scenario, load_scenario
from drillsim.trajectory import minimum_curvature

__all__ = ["AutoDriller"]

_DRILLING = (1, 2)
_GRID_WOB = 7  # points of the predicted stick-slip window in WOB ...
_GRID_RPM = 8  # ... and in RPM
_HARD_WOB = 0.95  # the WOB command never exceeds this share of the helical-buckling WOB
_MU_LOW = 0.5  # the least bit-rock friction assumed when WOB is inferred from motor dP [-]


class AutoDriller:
    """Autodriller + extremum-seeking optimiser + dysfunction mitigation.

    Parameters
    ----------
    scenario : Scenario or str
    steering : {"auto", "pursuit", "pi", "areas"}
        As for :class:`~drillsim.engine.driller.RoadmapDriller`.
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
    ):
        sc: Scenario = load_scenario(scenario)
        self.scenario = sc
        self.config = sc.controller.automation
        self.mitigation_on = sc.controller.mitigation if mitigation is None else bool(mitigation)
        self.optimise = bool(optimise)
        self.warm_start = dict(warm_start or {})
        self.prognosis = tuple(sc.formations if prognosis is None else prognosis)
        self.steer = RoadmapDriller(sc, steering=steering)
        from drillsim.wells.default import build_well

        well = build_well(sc)
        self._string = well.string
        self._wellbore = well.wellbore
        self._motor = sc.drill_string.bha.type == "bent_motor"
        td = sc.rig.top_drive
        self._top_drive = TopDrive(td.max_rpm, td.max_torque, td.base_rpm, td.inertia)
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Start a new well."""
        c = self.config
        sc = self.scenario
        self.steer.reset()
        self.adr = Autodriller(max_block_speed=sc.rig.drawworks.max_block_speed)
        self.plc = TopDrivePLC(c.rpm_rate)
        self._wob_ramp = RateLimiter(c.wob_rate)
        self.esc = ExtremumSeeker(
            [c.wob_amplitude, c.rpm_amplitude],
            [c.wob_period, c.rpm_period],
            c.gain,
            plant_lags=[self.adr.response_time, 0.0],
        )
        self.window = OperatingWindow()
        self.window.margin = c.rpm_amplitude + 5.0
        self.manager = MitigationManager(c.dwell)
        self.sss_monitor = StickSlipMonitor()
        # fed every 10 s of drilling: a 5-min window against a 10-min baseline, 1 min dwell
        self.classifier = DysfunctionClassifier(sc.bit.diameter, window=30, baseline=60, dwell=6)
        self._classify_every = 10.0
        self._classified = -math.inf
        self._mse_hist = deque(maxlen=2000)
        self.events: list = []
        self._t_prev = None
        self._formation = None
        self._mu_n = 0
        self._last_verdict = "normal"
        self._last_alarm = None
        self._tvd_md = -math.inf
        self._entered = None
        self._esc_running = False
        self._drilling_since = None
        self._torque_off = None
        self._spp_off = None
        self._max_wob = math.inf
        self._rpm_cap = math.inf
        self._wob_ceiling = math.inf
        self._sliding = False
        self._wob_at_detection = math.inf
        self._dp_at_detection = math.inf
        self._dp_ceiling = math.inf
        self._fixed = None
        self._torque_drilling = None
        self._starved = 0
        self._starve_cap = math.inf
        self._torque_alarm = -math.inf
        self._k_ax = (None, None)
        self._floor_key = None
        self._mu = None
        self._held = deque(maxlen=120)
        self._held_n = 0
        self._held_sum = 0.0
        self._dp = deque(maxlen=5)
        self._buckling_count = 0
        self._soft = False
        self._refs = None
        self._best: dict[str, dict] = {}
        self._j_smooth = None
        self._started = None
        self.status = {
            "wob_setpoint": 0.0,
            "rpm_setpoint": 0.0,
            "active_limiter": 0,
            "alarm": 0,
            "mitigation": 0,
            "soft_torque": 0,
            "esc_objective": math.nan,
        }

    # -- the rig's knowledge -------------------------------------------------------------------
    def _stiffness(self, md: float) -> float:
        key = int(md // 10.0)
        if self._k_ax[0] != key:
            self._k_ax = (key, axial_stiffness(self._string, max(md, 1.0)))
        return self._k_ax[1]

    def _update_buckling(self, m: Measurements) -> None:
        """Helical-buckling WOB of the string in the surveyed hole (after each survey)."""
        sv = self.steer._survey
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
        mode = "sliding" if self._motor else "drilling"
        self._max_wob = model.max_wob(m.hole_depth, mode, wob_cap=1.0e6)

    def _box(self, road):
        c = self.config
        wob_lo = road.wob_min if road.wob_min is not None else 0.5 * road.wob
        wob_hi = road.wob_max if road.wob_max is not None else 1.5 * road.wob
        wob_room = 2.0 * c.wob_amplitude + 1.0  # the narrowest box the perturbation fits
        rpm_room = 2.0 * c.rpm_amplitude + 1.0
        # figure 7.8: while another limiter holds the block, the WOB it allows is the bound
        n_held = self._held_n
        if len(self._held) >= 60 and n_held > 0.5 * len(self._held):
            # the estimate stays an amplitude above it: the perturbation does not give the
            # WOB loop the block back, and the ROP a limiter holds is not lost at its troughs
            held = self._held_sum / n_held + 2.0 * c.wob_amplitude
            wob_hi = max(min(wob_hi, held), wob_lo + wob_room)
        # hard limits last, and over the roadmap's lower bounds: buckling, what the
        # mitigation learned, the top drive's rating and its torque envelope
        wob_hi = min(wob_hi, c.buckling_margin * self._max_wob, self._wob_ceiling)
        wob_lo = max(min(wob_lo, wob_hi - wob_room), 0.0)
        wob_hi = max(wob_hi, wob_lo + 1.0)
        rpm_lo = road.rpm_min if road.rpm_min is not None else 0.5 * road.rpm
        rpm_hi = road.rpm_max if road.rpm_max is not None else 1.5 * road.rpm
        rpm_hi = max(rpm_hi, rpm_lo + rpm_room)
        rpm_hi = min(rpm_hi, self.scenario.rig.top_drive.max_rpm, self._rpm_cap)
        rpm_lo = max(min(rpm_lo, rpm_hi - rpm_room), 0.0)
        rpm_hi = max(rpm_hi, rpm_lo + 1.0)
        return wob_lo, wob_hi, rpm_lo, rpm_hi

    def _update_floor(self, m: Measurements, tob: float | None) -> None:
        """Predict the stick-slip window when the rock, the depth or the friction moved."""
        # the estimate needs a WOB well above the torque reading's noise
        if tob is None or m.wob <= 0.3 * self.status["wob_setpoint"] or m.rig_state != 1:
            return
        mu = 3.0 * tob / (self.scenario.bit.diameter * m.wob)
        if not (0.05 < mu < 2.5):
            return
        self._mu = mu if self._mu is None else self._mu + 0.02 * (mu - self._mu)
        self._mu_n += 1
        if self._mu_n < 60:
            return  # a minute of readings before the first prediction
        key = (self._formation.name, int(m.hole_depth // 150.0))
        if self._floor_key is not None and self._floor_key[:2] == key:
            if abs(self._mu / self._floor_key[2] - 1.0) < 0.2:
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
                self._mu,
                wob,
                rpm + motor,
                self.config.sss_threshold,
            )
            - motor
        )
        w.set_predicted_floor(wob, floor)
        self._floor_key = (*key, self._mu)

    # -- objective -----------------------------------------------------------------------------
    def _objective(self, m: Measurements, tob: float | None, bit_rpm: float) -> float:
        rop = m.rop * 3600.0  # [m/h]
        if self.config.objective == "rop":
            return rop
        mse = (
            mechanical_specific_energy(m.wob, bit_rpm, tob, m.rop, self.scenario.bit.diameter)
            if (tob is not None and m.rop > 0 and m.wob > 0 and bit_rpm > 0)
            else math.nan
        )
        if not math.isfinite(mse):
            return rop
        if self._refs is None:
            self._refs = [max(rop, 1e-3), max(mse, 1.0)]
        # Payette-type weighted objective, both terms relative to the formation's first reading
        return rop / self._refs[0] - self.config.mse_weight * mse / self._refs[1]

    # -- the step ------------------------------------------------------------------------------
    def step(self, m: Measurements) -> Setpoints:
        """The next setpoints for these readings."""
        sc = self.scenario
        c = self.config
        dt = sc.simulation.dt if self._t_prev is None else max(m.time - self._t_prev, 1e-6)
        self._t_prev = m.time
        new_survey = bool(m.surveys)
        base = self.steer.step(m)  # steering, surveys, re-planning
        self._pull_events(self.steer.events)
        road = sc.roadmap_at(m.hole_depth)
        if new_survey or self._started is None:
            self._update_buckling(m)
        # formation by the prognosis, at the bit's estimated TVD (every 0.2 m of new hole)
        if self._formation is None or m.hole_depth - self._tvd_md >= 0.2:
            self._tvd_md = m.hole_depth
            tvd = float(self.steer.project_to_bit(m)[0][2])
            formation = formation_at(self.prognosis, tvd)
            if self._formation is None:
                self._enter_formation(formation, m, road)
            elif formation.name != self._formation.name:
                # 1 m of hysteresis about the top: the TVD estimate carries the MWD's noise
                if abs(tvd - max(formation.top_tvd, self._formation.top_tvd)) > 1.0:
                    self._enter_formation(formation, m, road)
        # off-bottom references: rotating torque and standpipe pressure going back to bottom
        if m.rig_state in (3, 9) and m.surface_rpm > 1.0:
            self._torque_off = m.surface_torque
        if m.rig_state in (3, 9) and m.spp > 0:
            self._spp_off = m.spp
        tob = (
            max(m.surface_torque - self._torque_off, 0.0)
            if (self._torque_off is not None and m.surface_rpm > 1.0)
            else None
        )
        bit_rpm = m.surface_rpm + self._motor_rpm(m)
        dp = None
        if self._motor and self._spp_off is not None and m.spp > 0 and m.rig_state in _DRILLING:
            self._dp.append(m.spp - self._spp_off)
            dp = float(np.mean(self._dp))
        drilling = m.rig_state in _DRILLING
        if drilling:
            self._drilling_since = m.time if self._drilling_since is None else self._drilling_since
        else:
            self._drilling_since = None
        settled = (
            self._drilling_since is not None and m.time - self._drilling_since >= c.settle_time
        )
        self._torque_envelope(m)
        # the search window
        wob_lo, wob_hi, rpm_lo, rpm_hi = self._box(road)
        wob_hi_road = road.wob_max if road.wob_max is not None else math.inf
        self.window.set_box(wob_lo, wob_hi, rpm_lo, rpm_hi)
        if settled:
            self._update_floor(m, tob)
        # detection (always) and mitigation (when switched on)
        self._detect(m, road, tob, bit_rpm, dp, settled)
        # the optimiser
        amp = self.esc.amplitude
        lo = np.array([wob_lo, rpm_lo])
        hi = np.array([wob_hi, rpm_hi])

        def project(u):
            return self.window.project(u, amp)

        run_esc = self.optimise and m.rig_state == 1 and settled and not self.manager.active
        objective = self._objective(m, tob, bit_rpm) if drilling else math.nan
        if run_esc and math.isfinite(objective):
            if not self._esc_running:
                self.esc.resync(objective)
                self._esc_running = True
            u = self.esc.step(objective, dt, lo, hi, project)
            self._track_best(objective)
        else:
            self._esc_running = False
            if self.optimise:
                self.esc.constrain(lo, hi, project)
                u = self.esc.estimate.copy()
            else:
                # the roadmap's pair within the driller's limits (and what mitigation has
                # learned), not the window: the protocols are what protects it
                w0, r0 = self._fixed if self._fixed is not None else (road.wob, road.rpm)
                u = np.array(
                    [
                        min(max(w0, wob_lo), min(self._wob_ceiling, wob_hi_road)),
                        min(max(r0, rpm_lo), rpm_hi),
                    ]
                )
        wob_sp, rpm_sp = float(u[0]), float(u[1])
        flow = base.flow_rate
        on_bottom = True
        stop_block = False
        act = self.manager.action if self.mitigation_on else None
        if act is not None:
            r = self.manager.running
            wob_sp = r.base_wob * act.wob_factor
            rpm_sp = r.base_rpm * act.rpm_factor
            if act.rpm_to_max:
                rpm_sp = rpm_hi
            if act.wob_to_limit is not None:
                wob_sp = min(wob_sp, act.wob_to_limit * self._max_wob)
            if act.soft_torque:
                self._soft = True
            flow = min(flow * act.flow_factor, sc.rig.pumps.max_flow)
            on_bottom = not act.off_bottom
            stop_block = act.stop_block
            wob_sp = min(max(wob_sp, wob_lo), wob_hi)
            rpm_sp = min(max(rpm_sp, rpm_lo), rpm_hi)
        # rate limits (table 7.1) and the top-drive PLC
        # a hard limit whatever asks for the WOB (optimiser, roadmap or protocol): 95 % of the
        # helical-buckling WOB of the surveyed hole; the alarm comes at buckling_margin
        wob_sp = min(wob_sp, _HARD_WOB * self._max_wob)
        wob_cmd = self._wob_ramp(wob_sp, dt)
        rpm_cmd = self.plc.step(rpm_sp, dt)
        self.plc.soft_torque = self._soft
        # the autodriller
        block = None
        if m.rig_state in (1, 2, 3) and on_bottom:
            # 95 % of the drive's continuous torque at this speed (its torque-speed envelope)
            torque_sp = 0.95 * self._top_drive.torque_limit(rpm_cmd)
            if road.torque_max is not None:
                torque_sp = min(torque_sp, road.torque_max)
            dp_sp = road.dp_max
            if self._motor and dp_sp is None:
                dp_sp = sc.drill_string.bha.max_dp
            if dp_sp is not None:
                dp_sp = min(dp_sp, self._dp_ceiling)
            wob_reading, dp_per_wob = m.wob, None
            slide = self._motor and base.steering_ratio >= 0.5
            if slide != self._sliding:
                # rotate <-> slide: the bit's speed and so the ROP per WOB jump; the block
                # starts again from rest rather than at a speed the new mode cannot drill
                self.adr.suspend()
                self._sliding = slide
            if slide and dp is not None:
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
                dp_sp = min(0.8 * dp_sp, per_mu * _MU_LOW * wob_limit)
                wob_reading = None
            block = self.adr.step(
                dt,
                self._stiffness(m.hole_depth),
                wob_reading,
                m.rop,
                dp_per_wob=dp_per_wob,
                wob_setpoint=max(wob_cmd, 1.0),
                rop_setpoint=road.rop_max,
                torque=m.surface_torque if m.surface_rpm > 1.0 else None,
                torque_setpoint=torque_sp if m.surface_rpm > 1.0 else None,
                torque_off_bottom=self._torque_off or 0.0,
                dp=dp,
                dp_setpoint=dp_sp,
            )
            if stop_block:
                block = 0.0
                self.adr.block_speed = 0.0
            held = self.adr.active not in ("wob", "none") and m.rig_state == 1
            self._hold(m.wob if held else None)
        else:
            self.adr.suspend()
        self._pull_events(self.manager.events)
        self.status = {
            "wob_setpoint": wob_cmd,
            "rpm_setpoint": rpm_cmd,
            "active_limiter": self.adr.active_code if block is not None else 0,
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
            rop_max=road.rop_max if road.rop_max is not None else 0.05,
            toolface=base.toolface,
            steering_ratio=base.steering_ratio,
            on_bottom=on_bottom,
            block_speed=block if block is not None else (None if on_bottom else 0.0),
            soft_torque=self._soft,
        )

    def _hold(self, wob: float | None) -> None:
        """The last two minutes of WOB held by another limiter (None: WOB was in control)."""
        if len(self._held) == self._held.maxlen:
            old = self._held[0]
            if old is not None:
                self._held_n -= 1
                self._held_sum -= old
        self._held.append(wob)
        if wob is not None:
            self._held_n += 1
            self._held_sum += wob

    def _torque_envelope(self, m: Measurements) -> None:
        """Keep RPM where the top drive has the torque to drill (constant power above base).

        With the drilling torque ``T`` read now (smoothed over a minute), the highest RPM
        whose continuous torque still leaves 15 % of margin is ``0.85 T_max N_base / T``. If
        the torque limiter nevertheless holds the block with almost no WOB for a minute -- the
        string's own torque at this RPM takes all the drive has -- the RPM comes down 10 %
        while it is above the drive's base speed (below it the rating does not grow), and a
        critical alarm says so when lowering RPM can no longer help.
        """
        if m.rig_state != 1 or m.surface_rpm <= 1.0:
            return
        a = 1.0 / 60.0
        t = m.surface_torque
        self._torque_drilling = (
            t
            if self._torque_drilling is None
            else (self._torque_drilling + a * (t - self._torque_drilling))
        )
        td = self.scenario.rig.top_drive
        cap = 0.85 * td.max_torque * td.base_rpm / max(self._torque_drilling, 1.0)
        starved = self.adr.active == "torque" and m.wob < 0.2 * max(
            self.status["wob_setpoint"], 1.0
        )
        self._starved = self._starved + 1 if starved else 0
        if self._starved >= 60:
            self._starved = 0
            if m.surface_rpm > 1.05 * td.base_rpm:
                self._starve_cap = 0.9 * m.surface_rpm
                self.events.append(
                    (
                        m.time,
                        "limit",
                        f"torque limit at {m.surface_rpm:.0f} rpm: RPM capped at "
                        f"{self._starve_cap:.0f}",
                    )
                )
            elif m.time - self._torque_alarm >= 600.0:
                self._torque_alarm = m.time
                self.events.append(
                    (
                        m.time,
                        "alarm",
                        f"severity 3: the string takes {self._torque_drilling / 1e3:.1f} kN.m "
                        "of the top drive's rating off bottom; no WOB can be applied",
                    )
                )
        self._rpm_cap = min(cap, self._starve_cap, td.max_rpm)

    def _motor_rpm(self, m: Measurements) -> float:
        """The motor's no-load speed at the flow read [rev/min] (0 without a motor)."""
        if not self._motor:
            return 0.0
        bha = self.scenario.drill_string.bha
        return 60.0 * bha.rev_per_volume * min(m.flow_in, bha.max_flow)

    # -- detection and mitigation --------------------------------------------------------------
    def _detect(self, m, road, tob, bit_rpm, dp, settled) -> None:
        c = self.config
        t = m.time
        mgr = self.manager
        sss = self.sss_monitor.update(m.mwd_bit_rpm, m.surface_rpm) if m.rig_state == 1 else 0.0
        if m.rig_state != 1:
            self.sss_monitor.reset()
        wob_sp, rpm_sp = self.status["wob_setpoint"], self.status["rpm_setpoint"]
        # indicators
        stick = sss > c.sss_threshold
        over = self._max_wob < math.inf and m.wob > c.buckling_margin * self._max_wob
        # rotating only: sliding, the surface WOB reading is mostly wall drag
        self._buckling_count = self._buckling_count + 1 if (over and m.rig_state == 1) else 0
        buckling = self._buckling_count >= 5  # five readings in a row: not the hookload's noise
        stall = False
        if self._motor and dp is not None:
            stall = dp > c.stall_margin * self.scenario.drill_string.bha.stall_dp
        verdict = "normal"
        fresh = self._entered is not None and m.time - self._entered < 600.0
        if (
            settled
            and m.rig_state == 1
            and tob is not None
            and not mgr.active
            and m.wob > 0.3 * max(wob_sp, 1.0)
            and m.rop > 0
        ):
            if t - self._classified >= self._classify_every:
                self._classified = t
                self.classifier.update(m.wob, bit_rpm, tob, m.rop)
                self._mse_hist.append(
                    (
                        m.hole_depth,
                        mechanical_specific_energy(
                            m.wob, bit_rpm, tob, m.rop, self.scenario.bit.diameter
                        ),
                    )
                )
            verdict = self.classifier.label
            if verdict == "wear_or_balling" and self._abrupt():
                # wear builds over hundreds of metres, balling over tens; an MSE that was
                # at its baseline 8-20 m ago and is 15 % up now met a new rock
                verdict = "formation_harder"
            if fresh:
                # a prognosed formation top was just crossed: a change of the indicators
                # is the new rock, whatever the class says -- and the rock's new baseline
                verdict = "normal"
        if mgr.active and stall and mgr.running.name != "motor_stall" and self.mitigation_on:
            # a stall (severity 3) does not wait for a lesser protocol to finish
            mgr.abandon(t, "a motor stall takes precedence")
        if not mgr.active:
            name, evidence = None, {}
            if stall:
                name, evidence = "motor_stall", {"motor_dp_Pa": dp}
            elif buckling:
                name, evidence = "buckling", {"wob_N": m.wob, "buckling_wob_N": self._max_wob}
            elif stick:
                name, evidence = "stick_slip", {"sss": sss, "surface_rpm": m.surface_rpm}
            elif verdict in ("wear_or_balling", "vibration"):
                name = verdict
                evidence = {"verdict": verdict, **self.classifier.last.evidence}
            elif (
                verdict in ("formation_harder", "formation_softer")
                and self._last_verdict == "normal"
            ):
                name = "formation_change"
                evidence = {"verdict": verdict, **self.classifier.last.evidence}
            self._last_verdict = verdict
            if name is not None:
                if self.mitigation_on:
                    mgr.start(name, t, wob_sp, rpm_sp, evidence)
                    self._wob_at_detection = m.wob
                    self._dp_at_detection = dp if dp is not None else math.inf
                    if name == "stick_slip":
                        # the window learns: no more WOB and no less RPM than here
                        self.window.learn(wob_sp, rpm_sp)
                    if name == "formation_change":
                        self._restart_esc(m, keep=True)
                        self.classifier.reset()  # the new rock is the new baseline
                else:
                    # detected and alarmed, not acted on
                    key = (name, int(t // 600.0))  # one alarm per kind per 10 min
                    if key != self._last_alarm:
                        self.events.append(
                            (t, "alarm", f"severity 2: {name} detected (mitigation off)")
                        )
                        self._last_alarm = key
            return
        # a protocol is running: is its indicator clear?
        kind = mgr.running.name
        if kind == "stick_slip":
            clear = (
                m.rig_state == 1
                and sss < 0.8 * c.sss_threshold
                and len(self.sss_monitor._bit) >= 10
            )
        elif kind == "buckling":
            clear = m.wob < 0.85 * self._max_wob
        elif kind == "motor_stall":
            clear = dp is None or dp < 0.7 * self.scenario.drill_string.bha.stall_dp
        else:
            clear = self.classifier.label not in ("wear_or_balling", "vibration")
            if kind == "wear_or_balling" and mgr.running.step == 2 and not clear:
                # the protocol is through and the bit still cuts poorly: a worn bit
                if t - mgr.running.step_start >= 120.0:
                    self.events.append(
                        (t, "alarm", "severity 3: bit worn or balled; consider tripping")
                    )
                    self.classifier.reset()
                    clear = True
        if mgr.update(t, clear) == "recovered":
            self._restart_esc(m, keep=True)
            if kind in ("stick_slip", "vibration"):
                # without the optimiser the pair that cleared it is kept for the formation
                self._fixed = (self.status["wob_setpoint"], self.status["rpm_setpoint"])
            if kind == "motor_stall":
                # the dP limiter was too high for this motor: 80 % of the dP that alarmed
                self._dp_ceiling = min(self._dp_ceiling, 0.8 * self._dp_at_detection)
            if kind in ("buckling", "motor_stall"):
                # the WOB the protocol settled on is the ceiling until the next formation,
                # and never more than 90 % of the WOB at which the dysfunction showed
                self._wob_ceiling = min(
                    self._wob_ceiling,
                    self.status["wob_setpoint"] * 1.02,
                    0.9 * self._wob_at_detection,
                )
            if kind != "stick_slip":
                self.classifier.reset()

    def _abrupt(self) -> bool:
        """Was MSE still at the classifier's baseline 8 to 20 m behind the bit?"""
        ev = self.classifier.last.evidence
        if not self._mse_hist or "mse_base" not in ev:
            return False
        md = self._mse_hist[-1][0]
        back = [e for d, e in self._mse_hist if md - 20.0 <= d <= md - 8.0]
        if len(back) < 3:
            return False
        return abs(float(np.median(back)) / ev["mse_base"] - 1.0) < 0.5 * (
            self.classifier.change_threshold
        )

    def _restart_esc(self, m, keep: bool) -> None:
        """Start the optimiser again from the setpoints of the moment (or the warm start)."""
        u = np.array([self.status["wob_setpoint"], self.status["rpm_setpoint"]])
        name = self._formation.name if self._formation is not None else None
        if not keep and name in self.warm_start:
            ws = self.warm_start[name]
            u = np.array([ws["wob"], ws["rpm"]])
        self.esc.reset(u, keep_phase=True)
        self._esc_running = False

    def _enter_formation(self, formation, m, road) -> None:
        old = self._formation
        self._formation = formation
        self.window.forget()
        self._floor_key = None
        self._mu = None
        self._mu_n = 0
        self._refs = None
        self._j_smooth = None
        self._soft = False
        self.plc.soft_torque = False
        self._entered = m.time
        self._rpm_cap = math.inf
        self._starve_cap = math.inf
        self._wob_ceiling = math.inf
        self._fixed = None
        self._torque_drilling = None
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
        tau = max(self.config.wob_period, self.config.rpm_period)
        if self._j_smooth is None:
            self._j_smooth = objective
        else:
            self._j_smooth += (objective - self._j_smooth) / tau
        name = self._formation.name
        best = self._best.get(name)
        if best is None or self._j_smooth >= best["objective"]:
            self._best[name] = {
                "wob": float(self.esc.estimate[0]),
                "rpm": float(self.esc.estimate[1]),
                "objective": float(self._j_smooth),
            }

    def optimiser_results(self) -> dict:
        """Best setpoints found per formation: ``{name: {"wob": N, "rpm": rev/min,
        "objective": J}}`` (``J`` in m/h for the ROP objective)."""
        return {k: dict(v) for k, v in self._best.items()}

    def _pull_events(self, source: list) -> None:
        if source:
            self.events.extend(source)
            source.clear()
