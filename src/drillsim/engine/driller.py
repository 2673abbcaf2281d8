"""The built-in driller: follows the scenario's parameter roadmap and steers towards the plan.

It sees only :class:`~drillsim.engine.simulator.Measurements` -- exactly what an outside
controller sees -- and answers with :class:`~drillsim.engine.simulator.Setpoints`.

Steering is a simple pursuit rule: the bit position is projected from the last accepted survey
along the MWD direction; the wanted direction points at the plan a look-ahead distance further
on; the toolface turns the hole towards it and the steering ratio grows with the angle to turn
(RSS), or the bent motor slides when the turn needs more than a third of its build rate.
"""

from __future__ import annotations

import math

import numpy as np

from drillsim.directional.toolface import toolface_frame
from drillsim.engine.simulator import Measurements, Setpoints
from drillsim.scenario import Scenario
from drillsim.trajectory import minimum_curvature

__all__ = ["RoadmapDriller"]


def _tangent(inc, azi):
    i, a = math.radians(inc), math.radians(azi)
    return np.array([math.sin(i) * math.cos(a), math.sin(i) * math.sin(a), math.cos(i)])


class RoadmapDriller:
    """Fixed parameters by depth from the roadmap, steering by pursuit of the plan.

    Parameters
    ----------
    scenario : Scenario
    lookahead : float
        Distance along the plan ahead of the bit that the driller aims at [m].
    """

    def __init__(self, scenario: Scenario, lookahead: float = 60.0):
        self.scenario = scenario
        from drillsim.wells.default import build_well

        self.plan = build_well(scenario).plan
        self.lookahead = lookahead
        fine = self.plan.survey.resample(1.0)
        self._plan_md = fine.md
        self._plan_pos = fine.positions
        self.is_motor = scenario.drill_string.bha.type == "bent_motor"
        bha = scenario.drill_string.bha
        if self.is_motor:
            from drillsim.directional.tendency import bent_motor_build_rate

            self.dls_max = bent_motor_build_rate(
                bha.bend_angle, bha.bit_to_bend, bha.bend_to_stabilizer
            )
        else:
            from drillsim.directional.tendency import push_the_bit_dls

            self.dls_max = push_the_bit_dls(bha.pad_offset, bha.pad_to_bit)
        self.reset()

    def reset(self):
        """Forget the surveys."""
        start = max((s.bottom for s in self.scenario.hole if s.cased), default=0.0)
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
        self.ratio = 0.0
        self._prev_state = 3
        self._stand_start = None
        self._slide_len = 0.0

    def _add_surveys(self, stations):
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

    def _steer(self, m: Measurements):
        sv = self._survey
        inc = m.mwd_inc if math.isfinite(m.mwd_inc) else sv.inc[-1]
        azi = m.mwd_azi if math.isfinite(m.mwd_azi) else sv.azi[-1]
        t_now = _tangent(inc, azi)
        # project the bit: straight on from the last survey along the MWD direction
        t_last = _tangent(sv.inc[-1], sv.azi[-1])
        ahead = max(m.hole_depth - sv.md[-1], 0.0)
        p_bit = np.array([sv.north[-1], sv.east[-1], sv.tvd[-1]]) + ahead * 0.5 * (t_last + t_now)
        md_aim = min(m.hole_depth + self.lookahead, self.plan.total_depth)
        k = min(int(np.searchsorted(self._plan_md, md_aim)), self._plan_md.size - 1)
        p_aim = self._plan_pos[k]  # the plan sampled every metre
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
        ratio = min(1.0, self.scenario.controller.steer_gain * needed / self.dls_max)
        return tf, ratio

    def _slide_plan(self, m: Measurements, tf: float, ratio: float):
        """Bent motor: slide the share of each stand the turn needs, at one toolface, then rotate.

        At the start of a stand (the first step on bottom after a connection) the needed DLS
        as a share of the motor's build rate sets the slide length, ``ratio x stand``; the
        stand is slid first, at the toolface of that moment, and rotated for the rest.
        """
        stand = self.scenario.rig.drawworks.stand_length
        on_bottom = m.rig_state in (1, 2)
        new_stand = on_bottom and (
            self._stand_start is None
            or self._prev_state >= 4
            or m.hole_depth - self._stand_start >= stand
        )
        if new_stand:
            self._stand_start = m.hole_depth
            self._slide_len = ratio * stand
            self.toolface = tf
        if self._stand_start is None:
            return tf, 0.0
        sliding = m.hole_depth - self._stand_start < self._slide_len
        return self.toolface, 1.0 if sliding else 0.0

    def step(self, m: Measurements) -> Setpoints:
        """The next setpoints for these readings."""
        self._add_surveys(m.surveys)
        road = self.scenario.roadmap[0]
        for r in self.scenario.roadmap:
            if r.from_md <= m.hole_depth:
                road = r
        tf, ratio = self._steer(m)
        if self.is_motor:
            tf, ratio = self._slide_plan(m, tf, ratio)
        self._prev_state = m.rig_state
        rop_max = road.rop_max if road.rop_max is not None else 0.05
        return Setpoints(
            wob=road.wob,
            rpm=road.rpm,
            flow_rate=road.flow_rate,
            rop_max=rop_max,
            toolface=tf,
            steering_ratio=ratio,
            on_bottom=True,
        )
