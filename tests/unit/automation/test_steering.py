import dataclasses
import json
import math

import pytest

from drillsim.runner import make_runner


def test_the_bits_tvd_on_floats_is_the_projection_to_the_bit(tmp_path):
    # the formation is looked up by the bit's TVD every 0.2 m of hole: the float form of the
    # projection (bit_tvd) and the vector form (project_to_bit) at the readings of a run, as
    # drilled and with the MWD reading other directions, before and after the first surveys
    runner = make_runner("short", tmp_path, driller="auto")
    runner.start()
    directional = runner.controller.directional
    stations = len(directional.s_md)
    compared, after = 0, 0
    for k in range(20000):  # the first survey comes at 28.5 m below the shoe, about an hour
        frame = runner.step()
        if len(directional.s_md) > stations:
            after += 1
            if after > 2000:
                break
        if k % 50:
            continue
        m = frame.measurements
        for inc, azi in ((m.mwd_inc, m.mwd_azi), (3.0, 10.0), (60.0, 300.0), (math.nan, math.nan)):
            probe = dataclasses.replace(m, mwd_inc=inc, mwd_azi=azi)
            want = float(directional.project_to_bit(probe)[0][2])
            # round-off of the turn's norm over a sensor offset of metres: 1e-9 m of TVD
            assert directional.bit_tvd(probe) == pytest.approx(want, rel=0.0, abs=1e-9)
            compared += 1
    runner.finish()
    assert after > 2000  # surveys came in: the last station moved on, and was projected from
    assert compared > 200


def test_an_unreachable_target_is_named_by_its_number_in_the_well():
    # past T1, a survey 150 deg off the plan's azimuth: T2 cannot be reached within the
    # 3 deg/30 m of the default well. The re-plan gives the planner the targets still ahead
    # (T2, T3), which numbers T2 as its target 0; the event numbers it as the well does
    from drillsim.automation.steering import DirectionalDriller
    from drillsim.interface import Measurements, RigState
    from drillsim.scenario import assemble, load_scenario

    sc = load_scenario("default")
    well = assemble(sc)
    dd = DirectionalDriller(sc, well)
    plan = well.plan
    sv = plan.survey.resample(30.0)
    past_t1 = plan.target_md[0] + 40.0
    stations = [
        (float(md), float(i), float(a), True)
        for md, i, a in zip(sv.md, sv.inc, sv.azi, strict=True)
        if md < past_t1
    ]
    md, inc, azi, _ = stations[-1]
    off = (azi + 150.0) % 360.0
    stations.append((md + 30.0, inc, off, True))
    m = Measurements(
        time=1000.0, rig_state=RigState.ROTATING, hookload=1e6, surface_torque=1e4,
        surface_rpm=120.0, spp=2e7, flow_in=0.035, flow_out=0.035, block_position=10.0,
        bit_depth=md + 42.0, hole_depth=md + 42.0, rop=0.01, wob=1e5, mwd_depth=md + 30.0,
        mwd_inc=inc, mwd_azi=off, mwd_toolface=0.0, mwd_bit_rpm=120.0, surveys=stations,
    )  # fmt: skip
    dd.command(m)
    said = [e[2] for e in dd.events if e[1] == "target"]
    assert len(said) == 1
    assert said[0].startswith("target 1 (T2: ") and "cannot be reached" in said[0]


@pytest.mark.parametrize("radius", ["10 m", "0.3 m"])
def test_a_target_hit_inside_its_radius_is_not_reported_missed(radius):
    # 15 m short of T1 of the short well (radius 10 m), a survey 20 deg right of the plan's
    # azimuth: its centre needs 13 deg/30 m, over the well's limit of 2, yet the tightest
    # turn within the limit passes 0.57 m from it. That is a hit, and the driller keeps its
    # plan and says so in the survey's entry; with a 0.3 m radius it is a miss, an alarm
    import yaml

    from drillsim.automation.steering import DirectionalDriller
    from drillsim.interface import Measurements, RigState
    from drillsim.scenario import assemble, load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["well"]["targets"][0]["radius"] = radius
    sc = load_scenario(data)
    well = assemble(sc)
    dd = DirectionalDriller(sc, well)
    sv = well.plan.survey.resample(1.0)
    until = well.plan.target_md[0] - 15.0
    stations = [
        (float(md), float(i), float(a), True)
        for md, i, a in zip(sv.md, sv.inc, sv.azi, strict=True)
        if md <= until
    ][::30]
    md, inc, azi, _ = stations[-1]
    off = (azi + 20.0) % 360.0
    stations[-1] = (md, inc, off, True)
    m = Measurements(
        time=1000.0, rig_state=RigState.ROTATING, hookload=1e6, surface_torque=1e4,
        surface_rpm=120.0, spp=2e7, flow_in=0.035, flow_out=0.035, block_position=10.0,
        bit_depth=md + 2.0, hole_depth=md + 2.0, rop=0.01, wob=1e5, mwd_depth=md,
        mwd_inc=inc, mwd_azi=off, mwd_toolface=0.0, mwd_bit_rpm=120.0, surveys=stations,
    )  # fmt: skip
    dd.command(m)
    entry = json.loads([e[2] for e in dd.events if e[1] == "survey"][-1])
    assert entry["replanned"] is False
    assert 0.3 < entry["closest_approach_m"] < 10.0  # between the two radii, so both cases test
    said = [e[2] for e in dd.events if e[1] == "target"]
    if radius == "10 m":
        assert said == []
        assert entry["within_target_radius"] is True
    else:
        assert len(said) == 1 and said[0].startswith("target 0 (T1: ")
        assert "within_target_radius" not in entry


def _motor_readings(case, well):
    """The bent-motor well's directional driller fed a slide of 1,000 s at 2,000 m MD, the
    hole 3 deg under the plan's inclination (``well``, the ``motor_under_plan`` case): (the
    driller, its (time, ratio) commands)."""
    from drillsim.automation.steering import DirectionalDriller
    from drillsim.interface import Measurements, RigState

    dd = DirectionalDriller(well.scenario, well.well)
    stations, md, inc, azi = well.stations, well.md, well.inc, well.azi
    spp_off = 150e5  # [Pa]
    dp = {"hung": 0.05e5, "hard rock": 30e5, "slow": 0.05e5}[case]  # motor dP [Pa]
    rop = 2.0 / 3600 if case == "slow" else 0.0  # [m/s]: 2 m/h makes 0.5 m in 15 min

    def reading(t, state, depth, spp):
        return Measurements(
            time=t, rig_state=state, hookload=9e5, surface_torque=0.0, surface_rpm=0.0,
            spp=spp, flow_in=0.035, flow_out=0.035, block_position=10.0, bit_depth=depth,
            hole_depth=depth, rop=rop, wob=8e4, mwd_depth=depth - 15.0, mwd_inc=inc,
            mwd_azi=azi, mwd_toolface=dd.toolface, mwd_bit_rpm=100.0, surveys=stations,
        )  # fmt: skip

    hole = md + 10.0
    dd.command(reading(0.0, RigState.OFF_BOTTOM, hole, spp_off))
    commands = []
    for k in range(1, 1001):
        depth = hole + rop * k
        commands.append((k, dd.command(reading(float(k), RigState.SLIDING, depth, spp_off + dp))))
    return dd, commands


def test_a_slide_that_hangs_up_is_given_up_for_the_stand(motor_under_plan):
    # sliding, the block slacks off and no hole is made, and the motor's dP does not rise: the
    # friction of the string lying in the hole holds the weight off the bit (a horizontal
    # well's lateral once slid like this for 83 simulated hours at 0.07 m/h until the run was
    # declared stalled). After SLIDE_PATIENCE (15 min) the stand is rotated, and said
    dd, commands = _motor_readings("hung", motor_under_plan)
    assert commands[0][1][1] == 1.0  # the slide of the stand starts
    said = [e for e in dd.events if e[1] == "slide"]
    assert len(said) == 1, said
    t_said, _, message = said[0]
    assert 900.0 <= t_said <= 902.0  # the patience, 15 min, after the slide's first step
    assert "hung up" in message and "80 kN slacked off" in message and "0.1 bar" in message
    after = [ratio for t, (_, ratio) in commands if t > t_said]
    assert after and all(ratio == 0.0 for ratio in after)  # the rest of the stand rotates


def _stands(motor_under_plan, hung):
    """The bent-motor well's directional driller through stands whose slide hangs up (True)
    or slides (False), as ``hung`` lists them: each stand on bottom from a connection and a
    survey, its slide held 901 s (over SLIDE_PATIENCE) without progress if it hangs up, then
    the stand drilled rotating to its end. (the driller, per stand whether it tried to
    slide)."""
    from drillsim.automation.steering import DirectionalDriller
    from drillsim.interface import Measurements, RigState

    well = motor_under_plan
    dd = DirectionalDriller(well.scenario, well.well)
    stand = well.scenario.rig.drawworks.stand_length
    spp_off = 150e5  # [Pa]
    t, depth = 0.0, well.md + 10.0

    def command(state, spp, dp_on=0.0):
        nonlocal t
        t += 1.0
        m = Measurements(
            time=t, rig_state=state, hookload=9e5, surface_torque=0.0, surface_rpm=0.0,
            spp=spp + dp_on, flow_in=0.035, flow_out=0.035, block_position=10.0,
            bit_depth=depth, hole_depth=depth, rop=0.0, wob=8e4, mwd_depth=depth - 15.0,
            mwd_inc=well.inc, mwd_azi=well.azi, mwd_toolface=dd.toolface,
            mwd_bit_rpm=100.0, surveys=well.stations,
        )  # fmt: skip
        return dd.command(m)[1]

    tried = []
    for hangs in hung:
        command(RigState.CONNECTION_PICK_UP, 0.0)
        command(RigState.OFF_BOTTOM, spp_off)
        # the bit tags bottom, and the stand's survey is taken before it drills: the stand is
        # planned at its first step on bottom and again after the survey, at the same depth
        command(RigState.ROTATING, spp_off, 10e5)
        command(RigState.SURVEY, spp_off)
        top = depth
        ratio = command(RigState.SLIDING, spp_off, 0.05e5)  # the stand's first step on bottom
        tried.append(ratio == 1.0)
        if ratio == 1.0 and hangs:
            for _ in range(901):  # no hole, no motor dP: hung up
                ratio = command(RigState.SLIDING, spp_off, 0.05e5)
            assert ratio == 0.0, "the hung-up slide was not given up"
        elif ratio == 1.0:
            while ratio == 1.0:  # slides 0.5 m a step with 30 bar of dP to its length
                depth += 0.5
                ratio = command(RigState.SLIDING, spp_off, 30e5)
        depth = top + stand - 0.5
        command(RigState.ROTATING, spp_off, 10e5)  # rotated to the end of the stand
        depth = top + stand
    return dd, tried


def test_after_three_hung_up_stands_in_a_row_four_are_rotated_without_trying(
    motor_under_plan,
):
    # the horizontal bent-motor lateral hung up on every stand and spent 15 min of each
    # finding it out again: after HANG_UP_STANDS (3) in a row, SLIDE_RETRY_STANDS - 1 (4)
    # stands rotate, the fifth tries again, and hangs up again -- four more rotate
    dd, tried = _stands(motor_under_plan, [True] * 10)
    assert tried == [True, True, True, False, False, False, False, True, False, False]
    said = [e[2] for e in dd.events if e[1] == "slide"]
    assert len(said) == 4 + 2  # four hang-ups, two of them ending a run of three or more
    assert sum("slides in a row hung up" in s for s in said) == 2
    assert "3 slides in a row hung up" in said[3]
    assert "the next 4 stands are rotated" in said[3]


def test_a_slide_that_goes_between_hang_ups_starts_the_count_again(motor_under_plan):
    # two hang-ups, a stand that slides, two more: never three in a row, every stand tries
    dd, tried = _stands(motor_under_plan, [True, True, False, True, True, False])
    assert all(tried)
    assert not any("in a row" in e[2] for e in dd.events if e[1] == "slide")


@pytest.mark.parametrize("case", ["hard rock", "slow"])
def test_a_slide_with_its_weight_on_the_bit_goes_on(case, motor_under_plan):
    # a slide that loads the motor (30 bar of dP, the weight is on a bit in hard rock) or that
    # makes hole at 2 m/h, over the 1.2 m/h of the rule, is not a hang-up
    dd, commands = _motor_readings(case, motor_under_plan)
    assert [e for e in dd.events if e[1] == "slide"] == []
    assert all(ratio == 1.0 for _, (_, ratio) in commands)
