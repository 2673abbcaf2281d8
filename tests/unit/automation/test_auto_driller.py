"""The automated driller's reading of the rig: the torque on bit and its off-bottom reference."""

import pytest

from drillsim.automation import AutoDriller
from drillsim.interface import Measurements, RigState
from drillsim.scenario import load_scenario


def _reading(t, state, depth, torque):
    return Measurements(
        time=t, rig_state=state, hookload=1.0e6, surface_torque=torque, surface_rpm=120.0,
        spp=15e6, flow_in=0.035, flow_out=0.035, block_position=10.0, bit_depth=depth,
        hole_depth=depth, rop=0.005 if state == RigState.ROTATING else 0.0,
        wob=80e3 if state == RigState.ROTATING else 0.0, mwd_depth=depth - 12.0,
        mwd_inc=10.0, mwd_azi=30.0, mwd_toolface=0.0, mwd_bit_rpm=120.0,
    )  # fmt: skip


def test_an_off_bottom_torque_from_far_up_the_hole_gives_no_torque_on_bit():
    # the torque on bit is the surface torque less the string's own, read turning off bottom.
    # A motor well that slides out of every connection never reads it again: on the
    # bent-motor well the surface torque less the reading at the shoe was the whole string's
    # torque near TD, ten times the bit's, and the MSE classifier read that as vibration
    ctl = AutoDriller(load_scenario("short"))
    off = RigState.CONNECTION_TO_BOTTOM
    on = RigState.ROTATING

    def tob(t, state, depth, torque):
        ctl.step(_reading(t, state, depth, torque))
        return ctl.readings.tob

    def stale_alarms():
        return [e for e in ctl.events if "no off-bottom torque" in e[2]]

    tob(0.0, off, 1200.0, 4000.0)  # turning off bottom at a connection: 4 kN.m
    assert tob(1.0, on, 1230.0, 7000.0) == pytest.approx(3000.0)
    # two stands (60 m) of hole past the reading, it still holds
    assert tob(2.0, on, 1260.0, 7000.0) == pytest.approx(3000.0)
    assert not stale_alarms()
    # past them it does not: no torque on bit, said once (information), not every reading
    assert tob(3.0, on, 1260.5, 7000.0) is None
    assert tob(4.0, on, 1290.0, 7000.0) is None
    alarms = stale_alarms()
    assert len(alarms) == 1 and alarms[0][2].startswith("severity 1")
    assert "last at 1200 m MD" in alarms[0][2]
    # the next turn off bottom gives a new reference
    tob(5.0, off, 1290.0, 4500.0)
    assert tob(6.0, on, 1291.0, 7000.0) == pytest.approx(2500.0)


def test_the_rop_mse_objective_does_not_jump_when_the_torque_on_bit_is_not_known():
    # the same drilling read throughout -- the same WOB, torque and ROP -- so the same
    # objective, whether the torque on bit is known or not: without it the MSE term keeps its
    # last value. It once fell back to the ROP in m/h (18 for 5 mm/s), a jump of the
    # objective that the optimiser read as a gradient
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data.setdefault("controller", {}).setdefault("automation", {})["objective"] = "rop_mse"
    ctl = AutoDriller(load_scenario(data))
    ctl.step(_reading(0.0, RigState.CONNECTION_TO_BOTTOM, 1200.0, 4000.0))
    known, unknown = [], []
    for k in range(1, 260):
        depth = 1200.0 + 0.25 * k  # past 1260 m the reference is more than 60 m up
        ctl.step(_reading(float(k), RigState.ROTATING, depth, 7000.0))
        (known if ctl.readings.tob is not None else unknown).append(ctl.status["esc_objective"])
    assert len(known) > 200 and len(unknown) > 10
    # steady drilling, steady value; 1e-12: the smoothing's float rounding, not a change
    assert known[-1] == pytest.approx(known[-2], rel=1e-12)
    assert unknown == pytest.approx([known[-1]] * len(unknown), rel=1e-12)


def test_a_motors_wob_limit_is_the_buckling_limit_of_the_mode_it_drills_in(motor_under_plan):
    # the bent-motor well at 2,000 m, the hole 3 deg under the plan: the driller slides, and
    # its helical-buckling WOB is the slide's; the slide hangs up (no hole, no motor dP, 80 kN
    # slacked off for 15 min) and the stand is rotated, under the rotating string's limit. It
    # was once the slide's in both: a lateral whose slide buckled at no WOB was rotated at
    # none either (1 m/h)
    import numpy as np

    from drillsim.mechanics import StringModel
    from drillsim.trajectory import minimum_curvature

    case = motor_under_plan
    sc, well, stations = case.scenario, case.well, case.stations
    inc, azi = case.inc, case.azi
    ctl = AutoDriller(sc)
    hole = case.md + 10.0

    def reading(t, state, spp, surveys=()):
        return Measurements(
            time=t, rig_state=state, hookload=9e5, surface_torque=0.0, surface_rpm=0.0,
            spp=spp, flow_in=0.035, flow_out=0.035, block_position=10.0, bit_depth=hole,
            hole_depth=hole, rop=0.0, wob=8e4, mwd_depth=hole - 15.0, mwd_inc=inc,
            mwd_azi=azi, mwd_toolface=0.0, mwd_bit_rpm=0.0, surveys=list(surveys),
        )  # fmt: skip

    ctl.step(reading(0.0, RigState.OFF_BOTTOM, 150e5, stations))
    views = []
    for k in range(1, 1001):
        m = reading(float(k), RigState.SLIDING, 150e5 + 5e3)
        sp = ctl.step(m)
        views.append((sp.steering_ratio, ctl.operating_view(m)["buckling_wob"]))
    # the limits of this string in the driller's surveyed hole, by mode (the survey taken as
    # the driller holds it, with the MWD's reading at the bit)
    s = ctl.directional.survey
    survey = minimum_curvature(np.append(s.md, hole), np.append(s.inc, inc), np.append(s.azi, azi))
    model = StringModel(survey, well.string, well.wellbore, sc.mud.density, max_course=30.0)
    sliding = model.max_wob(hole, "sliding", wob_cap=1.0e6)
    rotating = model.max_wob(hole, "drilling", wob_cap=1.0e6)
    assert sliding < 0.9 * rotating
    slid = [w for ratio, w in views if ratio == 1.0]
    rotated = [w for ratio, w in views if ratio == 0.0]
    assert slid and rotated  # it slid first, then gave the slide up (15 min) and rotated
    assert [e for e in ctl.events if e[1] == "slide"]
    assert all(w == pytest.approx(sliding, rel=1e-9) for w in slid)  # the same computation
    assert all(w == pytest.approx(rotating, rel=1e-9) for w in rotated)
