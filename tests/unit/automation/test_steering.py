import dataclasses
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
