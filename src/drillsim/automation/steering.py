"""Directional drilling: surveys, the bit's projection, re-planning and steering commands.

What a directional driller does for any driller, built-in or outside: it keeps the accepted
survey stations, projects the bit from the last station along the MWD direction, reports the
bit against the plan after each survey and re-plans to the next target, and turns the plan
into the two commands a steerable tool takes, a toolface and a steering ratio -- by pursuit of
the (re-planned) path, the PI attitude controller or the steering areas; for a bent motor, as a
slide planned per stand.

It sees only :class:`~drillsim.interface.Measurements`.
"""

from __future__ import annotations

import bisect
import json
import math

import numpy as np

from drillsim.bit.steerability import torsional_windup
from drillsim.directional.control import PIAttitudeController, SteeringAreas
from drillsim.directional.response import advance_direction, turn_kernel
from drillsim.directional.toolface import high_side_to_tool, toolface_frame
from drillsim.interface import Measurements, RigState
from drillsim.scenario import Scenario, Well, assemble
from drillsim.trajectory import (
    Survey,
    TieIn,
    UnreachableTargetError,
    direction_angles,
    minimum_curvature,
    plan_trajectory,
    unit_tangent,
)
from drillsim.trajectory.planner import curve_hold

__all__ = ["STEERING_MODES", "DirectionalDriller"]

#: Steering modes: pursuit of the re-planned path, the PI attitude controller, the steering
#: areas; "auto" takes PI for an RSS and pursuit for a bent motor.
STEERING_MODES = ("auto", "pursuit", "pi", "areas")
#: Look-ahead along the path that pursuit aims at [m]: an RSS steers continuously, a bent
#: motor in discrete slides and so pursues a nearer point.
LOOKAHEAD_RSS, LOOKAHEAD_MOTOR = 60.0, 40.0
#: Look-ahead of the attitude target of the feedback controllers [m].
ATTITUDE_LOOKAHEAD = 15.0
#: PI attitude controller gains: [deg/30 m per deg], [deg/30 m per deg.m] (docs/directional.md).
PI_GAINS = (1.0, 0.005)
#: Integral gain of the toolface trim from the MWD toolface while sliding [-/step]: a 100 s
#: time constant, slower than the MWD's delay and the tool's lag.
TOOLFACE_TRIM_GAIN = 0.01
#: The RSS's hold zone in the steering areas, in standard deviations of the MWD's inclination
#: and azimuth noise (DirectionalDriller._steering_areas)
AREAS_NOISE_SIGMAS = 5.0
#: A slide hangs up (the string's friction holds the weight off the bit) when it makes less
#: than SLIDE_MIN_PROGRESS [m] of hole in SLIDE_PATIENCE [s] with at least HANG_UP_SLACK [N]
#: slacked off at surface and the motor's differential pressure under HANG_UP_DP_SHARE of
#: its rating: 1.2 m/h, where a slide with its weight on the bit builds dP with the bit's
#: torque however hard the rock; 1 t slacked off, where a bit held off bottom on purpose
#: hangs free (DirectionalDriller._hung_up)
SLIDE_MIN_PROGRESS, SLIDE_PATIENCE, HANG_UP_DP_SHARE, HANG_UP_SLACK = 0.3, 900.0, 0.1, 9.8e3
#: After the slides of HANG_UP_STANDS stands in a row have hung up, the next
#: SLIDE_RETRY_STANDS - 1 stands are rotated without trying and the one after tries again:
#: a string that cannot slide here spent SLIDE_PATIENCE of every stand finding it out again
#: (DirectionalDriller._slide_plan)
HANG_UP_STANDS, SLIDE_RETRY_STANDS = 3, 5
#: The rig states in which a slide that is wanted can hang up: sliding on bottom, and going to
#: bottom to slide with the string lying on the low side
_SLIDE_STATES = (RigState.SLIDING, RigState.OFF_BOTTOM, RigState.CONNECTION_TO_BOTTOM)


class DirectionalDriller:
    """Surveys, bit projection, re-planning and steering for one well.

    Parameters
    ----------
    scenario : Scenario
    well : Well, optional
        The scenario's well objects, when already built.
    lookahead : float, optional
        Distance along the path ahead of the bit that pursuit aims at [m]: 60 m for an RSS,
        40 m for a bent motor by default.
    steering : {"auto", "pursuit", "pi", "areas"}
        Pursuit of the re-planned path, the PI attitude controller, or the steering areas;
        ``auto`` (default) takes PI for an RSS and pursuit for a bent motor.
    """

    def __init__(
        self,
        scenario: Scenario,
        well: Well | None = None,
        lookahead: float | None = None,
        steering: str = "auto",
    ):
        if steering not in STEERING_MODES:
            raise ValueError(
                f"steering must be 'auto', 'pursuit', 'pi' or 'areas'; got {steering!r}"
            )
        well = assemble(scenario) if well is None else well
        self.is_motor = well.motor is not None
        # auto: PI attitude control for an RSS (continuous steering), pursuit for a motor
        # (discrete slides, planned per stand) -- the more accurate of the two for each tool
        self.steering = ("pursuit" if self.is_motor else "pi") if steering == "auto" else steering
        self.scenario = scenario
        self.well = well
        self.plan = well.plan
        self.tool_dls = well.tool_dls
        self.lookahead = (
            lookahead
            if lookahead is not None
            else (LOOKAHEAD_MOTOR if self.is_motor else LOOKAHEAD_RSS)
        )
        fine = self.plan.survey.resample(1.0)
        self._plan_md = fine.md
        self._plan_pos = fine.positions
        self.reset()

    def reset(self) -> None:
        """Forget the surveys: start again from the plan at the casing shoe."""
        start = self.well.start_md
        sv = self.plan.survey
        md = np.append(sv.md[sv.md < start], start)
        above = sv.interpolate(md)
        self.s_md = list(above.md)
        self.s_inc = list(above.inc)
        self.s_azi = list(above.azi)
        self._survey = minimum_curvature(
            np.array(self.s_md), np.array(self.s_inc), np.array(self.s_azi)
        )
        self.toolface = 0.0
        self._prev_state = RigState.OFF_BOTTOM
        self._stand_start = None
        self._slide_len = 0.0
        self._slide_ref: tuple[float, float] | None = None  # (time [s], hole depth [m])
        self._hung_in_row = 0  # stands in a row whose slide hung up
        self._stand_hung = False  # the slide of this stand hung up
        self._rotate_stands = 0  # stands still to rotate without a slide after hang-ups
        self._rotating_stand = False  # this stand is one of them
        self.active_plan = self.plan
        # the active path's depths as floats, for bisect (the index numpy's searchsorted gave)
        self._active_md = self._plan_md.tolist()
        self._active_pos = self._plan_pos
        self._target_cache = None  # (path, course index, (inc, azi)) of _attitude_target
        self.events: list = []
        self._last_md = None
        self._pi = PIAttitudeController(*PI_GAINS, self.tool_dls)
        self._areas = self._steering_areas()
        self._cmd = (0.0, 0.0)
        self._last_station: tuple | None = None  # (survey, its last tangent's down component)
        self._tf_set = 0.0
        self._tf_trim = 0.0
        self._spp_off = None

    def _steering_areas(self) -> SteeringAreas:
        """The steering areas the ``areas`` mode steers by.

        The hold zone. With the seed's 0.1 deg an RSS, which acts on every reading, steered
        on the MWD's noise (0.1 and 0.3 deg of inclination and azimuth noise by default): the
        default well was drilled at 4.1 deg/30 m of tortuosity and stalled on torque at
        2,910 m. The inner ellipse is therefore 5 standard deviations of the noise on each axis
        (the turn angle ``sin(Inc) dAz`` at most the azimuth's). Measured on the default well:
        at 3 standard deviations it still drilled at 2.4-2.6 deg/30 m and stalled once; at 5,
        TD at 1.0 deg/30 m, every target within 1.5 m.

        The band to full steering. An RSS keeps the seed's 1.4 deg. A bent motor's steering
        ratio is the share of a stand it slides (the drilling cycle of seed 8), so its band is
        the turn a stand slid whole makes, ``K_DLS x stand / 30 m``: the ratio is then the share
        of the stand that turns the error beyond the hold zone. With the seed's 1.4 deg, an
        error of 1.4 deg slid the whole stand and turned the hole 11.7 deg: the bent-motor well
        was drilled at 8.6 deg/30 m, 1,848 steps over a limit, T3 missed by 10.8 m; with the
        stand's turn, 1.2 deg/30 m, none over a limit, every target within 2.2 m.
        """
        s = self.scenario.sensors
        inner_inc = max(SteeringAreas.inner_inc, AREAS_NOISE_SIGMAS * s.inc_noise)
        inner_turn = max(SteeringAreas.inner_azi, AREAS_NOISE_SIGMAS * s.azi_noise)
        band = SteeringAreas.outer_inc - SteeringAreas.inner_inc
        if self.is_motor:
            band = self.tool_dls * self.scenario.rig.drawworks.stand_length / 30.0
        return SteeringAreas(inner_inc, inner_turn, inner_inc + band, inner_turn + band)

    @property
    def survey(self) -> Survey:
        """The accepted survey stations (the plan above the shoe), by minimum curvature."""
        return self._survey

    def command(self, m: Measurements) -> tuple[float, float]:
        """Take the new surveys (re-planning after each) and return (toolface [deg], ratio [-])."""
        if self.add_surveys(m.surveys):
            self._replan(m)
        tf, ratio = self._steer(m)
        if self.is_motor:
            tf, ratio = self._slide_plan(m, tf, ratio)
        self._cmd = (tf, ratio)
        self._prev_state = m.rig_state
        return tf, ratio

    def add_surveys(self, stations) -> bool:
        """Take the accepted new stations into the survey; True if any was new."""
        changed = False
        for md, inc, azi, accepted in stations:
            if accepted and md > self.s_md[-1] + 0.5:
                self.s_md.append(md)
                self.s_inc.append(inc)
                self.s_azi.append(azi)
                changed = True
        if changed:
            self._survey = minimum_curvature(
                np.array(self.s_md), np.array(self.s_inc), np.array(self.s_azi)
            )
        return changed

    def project_to_bit(self, m: Measurements):
        """Bit position (north, east, tvd) [m] and direction, projected from the last survey.

        The bit's direction is the MWD direction advanced over the sensor offset by the tool's
        commanded response (toolface and steering ratio); the position follows the arc from
        the last survey station to the bit.
        """
        sv = self._survey
        inc = m.mwd_inc if math.isfinite(m.mwd_inc) else sv.inc[-1]
        azi = m.mwd_azi if math.isfinite(m.mwd_azi) else sv.azi[-1]
        offset = max(m.hole_depth - m.mwd_depth, 0.0)
        tf, sr = self._cmd
        t_bit = advance_direction(unit_tangent(inc, azi), offset, sr, self.tool_dls, tf)
        t_last = unit_tangent(sv.inc[-1], sv.azi[-1])
        ahead = max(m.hole_depth - sv.md[-1], 0.0)
        p_bit = np.array([sv.north[-1], sv.east[-1], sv.tvd[-1]]) + ahead * 0.5 * (t_last + t_bit)
        return p_bit, t_bit

    def bit_tvd(self, m: Measurements) -> float:
        """The bit's TVD [m] as :meth:`project_to_bit` projects it, on floats.

        The turn over the sensor offset is the compiled
        :func:`~drillsim.directional.response.turn_kernel`, the same as
        :func:`~drillsim.directional.response.advance_direction` to round-off (tested): for
        the formation by the prognosis, read every 0.2 m of hole, where the vector form's
        arrays cost ten times as much.
        """
        sv = self._survey
        inc = m.mwd_inc if math.isfinite(m.mwd_inc) else sv.inc[-1]
        azi = m.mwd_azi if math.isfinite(m.mwd_azi) else sv.azi[-1]
        offset = max(m.hole_depth - m.mwd_depth, 0.0)
        tf, sr = self._cmd
        tx, ty, tz = unit_tangent(inc, azi).tolist()
        uz = turn_kernel(tx, ty, tz, offset, sr, self.tool_dls, tf, 0.0, 0.0)[2]
        # the last station's tangent, once per survey
        if self._last_station is None or self._last_station[0] is not sv:
            self._last_station = (sv, float(unit_tangent(sv.inc[-1], sv.azi[-1])[2]))
        ahead = max(m.hole_depth - sv.md[-1], 0.0)
        return float(sv.tvd[-1]) + ahead * 0.5 * (self._last_station[1] + uz)

    def _replan(self, m: Measurements):
        """After a survey: report the bit against the plan, and re-plan to the next target."""
        p_bit, t_bit = self.project_to_bit(m)
        inc_b, azi_b = direction_angles(t_bit)
        k = int(np.argmin(np.linalg.norm(self._plan_pos - p_bit, axis=1)))
        to_plan = self._plan_pos[k] - p_bit
        remaining = [
            t
            for t, md in zip(self.plan.targets, self.plan.target_md, strict=True)
            if md > m.hole_depth + 5.0
        ]
        entry = {
            "md": m.hole_depth,
            "distance_to_plan_m": float(np.linalg.norm(to_plan)),
            "direction_to_plan_deg": float(
                math.degrees(math.atan2(to_plan[1], to_plan[0])) % 360.0
            ),
            "bit_inc": inc_b,
            "bit_azi": azi_b,
        }
        if remaining:
            _, _, _, r_max = curve_hold(
                p_bit, t_bit, remaining[0].position, 30.0 / math.radians(self.scenario.well.dls_max)
            )
            entry["dls_to_next_target"] = math.degrees(30.0 / r_max) if r_max > 0 else math.inf
            try:
                plan = plan_trajectory(
                    TieIn(m.hole_depth, p_bit[2], p_bit[0], p_bit[1], inc_b, azi_b),
                    remaining,
                    self.scenario.well.dls_max,
                    hold_after=self.plan.total_depth - self.plan.target_md[-1],
                    step=10.0,
                )
                fine = plan.survey.resample(1.0)
                self._active_md, self._active_pos = fine.md.tolist(), fine.positions
                self.active_plan = plan
                entry["replanned"] = True
            except UnreachableTargetError as exc:
                entry["replanned"] = False
                entry["closest_approach_m"] = exc.closest_approach
                missed = remaining[exc.target_index]
                if exc.closest_approach <= missed.radius:
                    # the centre is out of reach within the DLS limit, the target is not: a
                    # path within the limit passes inside its radius (a bit a few metres
                    # short of a target it is drilling into, the usual case). The plan to it
                    # is kept and said in the survey's entry, not raised as a missed target
                    entry["within_target_radius"] = True
                else:
                    # the planner numbers the targets it was given, the ones still ahead;
                    # the event numbers them as the well does (T3 of three is target 2)
                    k = len(self.plan.targets) - len(remaining) + exc.target_index
                    self.events.append((m.time, "target", f"target {k} {exc.detail}"))
        self.events.append(
            (
                m.time,
                "survey",
                json.dumps(
                    {k: round(v, 3) if isinstance(v, float) else v for k, v in entry.items()}
                ),
            )
        )

    def _attitude_target(self, m: Measurements, lookahead: float):
        """The active plan's direction at ``lookahead`` m ahead of the bit (inc, azi) [deg]."""
        mds = self._active_md
        md = min(m.hole_depth + lookahead, mds[-1])
        k = min(bisect.bisect_left(mds, md), len(mds) - 1)
        # the direction of one course of the path: it changes only when the look-ahead point
        # enters the next course (a metre) or the path is re-planned, not every step
        cached = self._target_cache
        if cached is not None and cached[0] is self._active_pos and cached[1] == k:
            return cached[2]
        j = max(k - 1, 0)
        d = self._active_pos[k] - self._active_pos[j] if k > j else np.array([0.0, 0.0, 1.0])
        d = d / np.linalg.norm(d)
        angles = direction_angles(d)
        self._target_cache = (self._active_pos, k, angles)
        return angles

    def _steer_feedback(self, m: Measurements):
        sv = self._survey
        inc = m.mwd_inc if math.isfinite(m.mwd_inc) else sv.inc[-1]
        azi = m.mwd_azi if math.isfinite(m.mwd_azi) else sv.azi[-1]
        inc_t, azi_t = self._attitude_target(m, ATTITUDE_LOOKAHEAD)
        if self.steering == "areas":
            tf, sr = self._areas.command(inc, azi, inc_t, azi_t)
        else:
            ds = 0.0 if self._last_md is None else max(m.hole_depth - self._last_md, 0.0)
            self._last_md = m.hole_depth
            tf, sr = self._pi.command(inc, azi, inc_t, azi_t, ds)
        # the controllers' toolface is from the high side; the tool's is magnetic near vertical
        return high_side_to_tool(tf, inc, azi), sr

    def _steer(self, m: Measurements):
        if self.steering != "pursuit":
            return self._steer_feedback(m)
        sv = self._survey
        inc = m.mwd_inc if math.isfinite(m.mwd_inc) else sv.inc[-1]
        azi = m.mwd_azi if math.isfinite(m.mwd_azi) else sv.azi[-1]
        t_now = unit_tangent(inc, azi)
        # project the bit: straight on from the last survey along the MWD direction
        t_last = unit_tangent(sv.inc[-1], sv.azi[-1])
        ahead = max(m.hole_depth - sv.md[-1], 0.0)
        p_bit = np.array([sv.north[-1], sv.east[-1], sv.tvd[-1]]) + ahead * 0.5 * (t_last + t_now)
        mds = self._active_md
        md_aim = min(m.hole_depth + self.lookahead, mds[-1])
        k = min(bisect.bisect_left(mds, md_aim), len(mds) - 1)
        p_aim = self._active_pos[k]  # the active (re-planned) path sampled every metre
        want = p_aim - p_bit
        norm = np.linalg.norm(want)
        if norm < 1e-6:
            return 0.0, 0.0
        want /= norm
        turn = want - (want @ t_now) * t_now
        angle = math.degrees(math.asin(min(1.0, float(np.linalg.norm(turn)))))
        h, r = toolface_frame(t_now)
        tf = math.degrees(math.atan2(float(turn @ r), float(turn @ h))) % 360.0
        # the DLS that turns the angle over the look-ahead, as a share of the tool's capacity
        needed = angle / max(self.lookahead, 1.0) * 30.0
        ratio = min(1.0, self.scenario.controller.steer_gain * needed / self.tool_dls)
        return tf, ratio

    def _slide_plan(self, m: Measurements, tf: float, ratio: float):
        """Bent motor: slide the share of each stand the turn needs, at one toolface, then rotate.

        At the start of a stand (the first step on bottom after a connection) the needed DLS
        as a share of the motor's build rate sets the slide length, ``ratio x stand``; the
        stand is slid first, at the toolface of that moment, and rotated for the rest. A
        slide that hangs up (:meth:`_hung_up`) is given up for the stand; after
        ``HANG_UP_STANDS`` such stands in a row, ``SLIDE_RETRY_STANDS - 1`` stands are rotated
        without a slide before the next one tries again.
        """
        stand = self.scenario.rig.drawworks.stand_length
        if m.rig_state in (RigState.OFF_BOTTOM, RigState.CONNECTION_TO_BOTTOM) and m.spp > 0:
            self._spp_off = m.spp  # the motor's dP is the standpipe pressure on bottom less it
        on_bottom = m.rig_state in (RigState.ROTATING, RigState.SLIDING)
        new_stand = on_bottom and (
            self._stand_start is None
            or self._prev_state >= RigState.CONNECTION_PICK_UP
            or m.hole_depth - self._stand_start >= stand
        )
        if new_stand:
            # a stand of new hole, or the same stand planned again at its depth (after the
            # survey taken on the way to bottom, or a pick-up before any hole was made)
            fresh = (
                self._stand_start is None or m.hole_depth - self._stand_start > SLIDE_MIN_PROGRESS
            )
            if fresh:
                slid = (
                    self._stand_start is not None
                    and self._slide_len > 0.0
                    and not self._stand_hung
                    and m.hole_depth - self._stand_start >= self._slide_len
                )
                if slid:
                    self._hung_in_row = 0  # the last stand slid its length: the string can
                self._stand_hung = False
                # slides keep hanging up here: this stand rotates without trying
                self._rotating_stand = self._rotate_stands > 0
                if self._rotating_stand:
                    self._rotate_stands -= 1
            self._stand_start = m.hole_depth
            self._slide_len = 0.0 if self._rotating_stand else ratio * stand
            self.toolface = tf
        if self._stand_start is None:
            return tf, 0.0
        sliding = m.hole_depth - self._stand_start < self._slide_len
        wanted = sliding and m.rig_state in _SLIDE_STATES  # a slide that can hang up
        if wanted and self._hung_up(m):
            # what a directional driller does when the weight stays in the string: the stand
            # is rotated (the next one slides again), and the rig's crew is told why
            self._slide_len = m.hole_depth - self._stand_start
            sliding = False
            dp = m.spp - self._spp_off
            self.events.append(
                (
                    m.time,
                    "slide",
                    f"slide hung up at {m.hole_depth:.1f} m MD: under {SLIDE_MIN_PROGRESS:g} m "
                    f"of hole in {SLIDE_PATIENCE / 60:g} min with {m.wob / 1e3:.0f} kN slacked "
                    f"off and {dp / 1e5:.1f} bar of motor dP -- the string's friction holds "
                    f"the weight off the bit; the rest of the stand is rotated",
                )
            )
            self._stand_hung = True
            self._hung_in_row += 1
            if self._hung_in_row >= HANG_UP_STANDS:
                self._rotate_stands = SLIDE_RETRY_STANDS - 1
                self.events.append(
                    (
                        m.time,
                        "slide",
                        f"{self._hung_in_row} slides in a row hung up, the last at "
                        f"{m.hole_depth:.1f} m MD: the next {SLIDE_RETRY_STANDS - 1} stands are "
                        f"rotated without a slide and the one after tries again -- the string "
                        f"cannot carry its weight to the bit sliding here (less friction, a "
                        f"lighter or stiffer string, an agitator, or a rotary steerable would)",
                    )
                )
        elif not wanted:
            self._slide_ref = None
        if sliding and m.rig_state == RigState.SLIDING and math.isfinite(m.mwd_toolface):
            # trim the estimate by the MWD toolface (delayed 20 s, the tool lags 30 s more):
            # an integral with a 100 s time constant, slower than both
            err = (m.mwd_toolface - self.toolface + 180.0) % 360.0 - 180.0
            self._tf_trim += TOOLFACE_TRIM_GAIN * err
        self._tf_set = (self.toolface + self._windup_estimate(m, sliding) - self._tf_trim) % 360.0
        return self._tf_set, 1.0 if sliding else 0.0

    def _hung_up(self, m: Measurements) -> bool:
        """A slide wanted, has it hung up? Under ``SLIDE_MIN_PROGRESS`` m of hole in
        ``SLIDE_PATIENCE`` s with ``HANG_UP_SLACK`` N or more slacked off, and the motor's
        differential pressure (the standpipe pressure on bottom less the last one off bottom)
        under ``HANG_UP_DP_SHARE`` of its rating: the block slacks off and the friction of a
        string lying in the hole takes the weight, so the bit neither drills nor loads the
        motor (a lock-up, or a string buckled in the hole above), on bottom or short of it. A
        slow slide in hard rock still has its weight on the bit, and its dP."""
        ref = self._slide_ref
        if ref is None or m.hole_depth - ref[1] >= SLIDE_MIN_PROGRESS or m.wob < HANG_UP_SLACK:
            self._slide_ref = (m.time, m.hole_depth)
            return False
        if m.time - ref[0] < SLIDE_PATIENCE or self._spp_off is None or not m.spp > 0.0:
            return False
        dp = m.spp - self._spp_off
        return dp < HANG_UP_DP_SHARE * self.scenario.drill_string.bha.max_dp

    def _windup_estimate(self, m: Measurements, sliding: bool) -> float:
        """The string's twist under the motor's reactive torque, from what the rig reads [deg].

        As a directional driller does it: the motor's differential pressure is the standpipe
        pressure on bottom less the one off bottom at the same flow; the motor's torque is
        proportional to it (seed 7.6, ``TOB = T_max / dP_max dP``); the twist is
        ``T L / (G J)`` of the drill pipe. The surface toolface is set that much to the right.
        """
        if not sliding or m.rig_state != RigState.SLIDING or self._spp_off is None:
            return 0.0
        bha = self.scenario.drill_string.bha
        dp = max(m.spp - self._spp_off, 0.0)
        torque = bha.max_torque / bha.max_dp * dp
        pipe = self.well.string.components[-1]
        length = max(m.hole_depth - self.well.string.bha_length, 0.0)
        return torsional_windup(torque, length, pipe.material.shear_modulus, pipe.polar_moment)
