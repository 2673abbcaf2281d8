import math

import numpy as np
import pytest

from drillsim.automation import RoadmapDriller
from drillsim.engine import (
    RIG_STATES,
    STAGES,
    Drawworks,
    Setpoints,
    Simulator,
    TopDrive,
    stopping_distance,
)
from drillsim.engine.sensors import Sensor, SensorGroup, draw_noise
from drillsim.interface import RigState


def test_step_interface_and_states():
    sim = Simulator("short")
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    assert m.rig_state == RigState.OFF_BOTTOM and m.bit_depth < m.hole_depth
    states = set()
    # long enough for a stand (about 30 m at the bit's 30-45 m/h) and its connection
    for _ in range(15000):
        m = sim.step(drv.step(m))
        states.add(m.rig_state)
        if m.hole_depth > sim.start_md + 31.0 and RigState.CONNECTION_TO_BOTTOM in states:
            break
    # rotating on bottom, and a full connection with its stages, happened
    assert {
        RigState.ROTATING,
        RigState.CONNECTION_PICK_UP,
        RigState.CONNECTION_PUMPS_OFF,
        RigState.CONNECTION_SLIPS,
        RigState.CONNECTION_PUMPS_ON,
        RigState.CONNECTION_TO_BOTTOM,
    } <= states
    assert all(s in RIG_STATES for s in states)
    assert STAGES[0] == "read_setpoints" and STAGES[-1] == "sensors"
    assert m.hole_depth > sim.start_md + 30.0


def test_equipment_clips_and_says_so():
    sim = Simulator("short")
    m = sim.reset()
    for _ in range(120):
        m = sim.step(Setpoints(wob=1e5, rpm=900.0, flow_rate=0.5, rop_max=0.02))
    assert "rpm" in m.clipped and "flow" in m.clipped
    assert sim.truth["rpm"] == pytest.approx(sim.top_drive.max_rpm)
    assert sim.truth["flow"] <= sim.pumps.max_flow
    assert sim.truth["spp"] <= sim.pumps.max_pressure * 1.0001


def test_truth_and_readings_differ_by_the_sensor_model():
    sim = Simulator("short")
    m = sim.reset()
    for _ in range(200):
        m = sim.step(Setpoints(wob=1e5, rpm=120.0, flow_rate=0.035))
    # the deadline sensor reads the true hookload through the sheaves (lowering while
    # drilling: the line's sheave friction adds to the reading), plus noise
    from drillsim.mechanics import deadline_hookload

    dw = sim.drawworks
    expected = deadline_hookload(
        sim.truth["hookload"], dw.lines, dw.sheave_efficiency, "lowering", dw.travelling_weight
    )
    assert m.hookload > sim.truth["hookload"]
    assert abs(m.hookload - expected) < 5 * 2e3  # five sigma of the 2 kN sensor noise
    assert math.isfinite(m.mwd_inc) and m.mwd_depth == pytest.approx(m.hole_depth - 12.0)


def test_sensor_delay_and_noise():
    s = Sensor(0.0, 1.0, 5.0, np.random.default_rng(0))
    out = [s.read(t, float(t)) for t in range(20)]
    # the reading at t is the truth at t - 5, plus the bias
    assert out[10] == pytest.approx(5.0 + 1.0) and out[19] == pytest.approx(14.0 + 1.0)
    noisy = Sensor(2.0, 0.0, 0.0, np.random.default_rng(1))
    vals = np.array([noisy.read(t, 10.0) for t in range(4000)])
    assert vals.std() == pytest.approx(2.0, rel=0.05)  # 4000 samples: 2 % sampling error


def test_readings_from_the_steps_draws_are_the_readings_drawn_one_by_one():
    # a step draws its channels' noise at once; each reading takes the number a draw of its
    # own would have given, a noiseless sensor takes none
    def channels(seed):
        rng = np.random.default_rng(seed)
        return rng, [Sensor(n, 0.5, d, rng) for n, d in ((2.0, 0.0), (0.0, 3.0), (0.7, 2.0))]

    rng_a, one_by_one = channels(11)
    rng_b, at_once = channels(11)
    for t in range(50):
        truths = (100.0 + t, -3.0 * t, 0.25 * t)
        a = [s.read(float(t), x) for s, x in zip(one_by_one, truths, strict=True)]
        draws = draw_noise(rng_b, 2)  # two of the three channels are noisy
        b = [s.read(float(t), x, draws) for s, x in zip(at_once, truths, strict=True)]
        assert a == b and next(draws, None) is None
    assert rng_a.random() == rng_b.random()  # both generators left at the same state


@pytest.mark.parametrize("delay", [0.0, 2.5, 20.0])
def test_a_group_reads_as_its_channels_would_each_through_a_delay_of_their_own(delay):
    # the MWD's channels share one delay line; each reading (delayed truth, noise in the
    # channels' order, bias) is the number a sensor of its own gives, on uneven steps too
    noise, bias = (0.1, 0.0, 2.0, 1.0), (0.0, -0.5, 0.25, 3.0)
    rng_a, rng_b = np.random.default_rng(5), np.random.default_rng(5)
    alone = [Sensor(n, b, delay, rng_a) for n, b in zip(noise, bias, strict=True)]
    group = SensorGroup(noise, bias, delay)
    assert group.noisy == sum(s.noisy for s in alone) == 3
    t = 0.0
    for i in range(200):
        t += 0.5 + (i % 3) * 0.75
        truths = (0.1 * i, 360.0 - i, math.sin(i), 100.0 + i * i)
        draws_a = draw_noise(rng_a, group.noisy)
        a = [s.read(t, x, draws_a) for s, x in zip(alone, truths, strict=True)]
        draws_b = draw_noise(rng_b, group.noisy)
        assert group.read(t, truths, draws_b) == a
        assert next(draws_b, None) is None
    assert a[0] != truths[0]  # the readings were delayed or noisy: the check had work to do


def test_same_seed_same_run():
    a, b = Simulator("short"), Simulator("short")
    last = []
    for sim in (a, b):
        m = sim.reset()
        for _ in range(300):
            m = sim.step(Setpoints(wob=1e5, rpm=120.0, flow_rate=0.035))
        last.append(m)
    assert last[0].hookload == last[1].hookload and a.hole_depth == b.hole_depth


def test_stopping_distance_by_hand():
    # v t_r + v^2 / (2 a), a = (F_b - W) / (W / g + m)
    v, w, fb, m = 1.2, 1.8e6, 3.0e6, 35e3
    a = (fb - w) / (w / 9.80665 + m)
    assert stopping_distance(v, w, fb, m, 0.4) == pytest.approx(v * 0.4 + v * v / (2 * a))
    with pytest.raises(ValueError, match="brake_force"):
        stopping_distance(1.0, 2e6, 1e6, 1e4)


def test_drawworks_power_limits_speed():
    dw = Drawworks(4.5e6, 1.5, 1.0e6, 10, 0.97, 3e5)
    assert dw.max_speed(1e5) == pytest.approx(1.5)
    slow = dw.max_speed(2.5e6)
    assert slow < 1.5 and dw.limit_speed(1.5, 2.5e6) == (pytest.approx(slow), True)


def test_top_drive_envelope():
    td = TopDrive(220.0, 60e3, 110.0, 150.0)
    assert td.torque_limit(50.0) == 60e3
    assert td.torque_limit(220.0) == pytest.approx(30e3)
    assert td.limit_rpm(300.0) == (220.0, True)


def test_block_control_builds_wob_through_the_string_compliance():
    from drillsim.drillstring import axial_stiffness

    sim = Simulator("short")
    m = sim.reset()
    while m.bit_depth < m.hole_depth - 1e-6:  # lower to bottom first
        m = sim.step(Setpoints(rpm=120.0, flow_rate=0.036, block_speed=0.05))
    k = axial_stiffness(sim.string, sim.hole_depth)
    assert sim.axial_stiffness == pytest.approx(k)
    w0, rop0 = sim.wob, sim.rop
    m = sim.step(Setpoints(rpm=120.0, flow_rate=0.036, block_speed=0.005))
    # one explicit step of dWOB/dt = K (v - ROP) with the previous ROP
    assert sim.wob == pytest.approx(max(w0 + k * (0.005 - rop0) * sim.dt, 0.0), rel=1e-9)
    # held at a block speed the bit can follow (18 m/h, under the shale's founder point), the
    # WOB settles where ROP(WOB) = v
    for _ in range(600):
        m = sim.step(Setpoints(rpm=120.0, flow_rate=0.036, block_speed=0.005))
    assert sim.rop == pytest.approx(0.005, rel=0.01)
    assert m.rig_state == RigState.ROTATING and sim.wob > 0


def test_soft_torque_setpoint_lowers_the_severity():
    sim = Simulator("short")
    sim.reset()
    # 80 kN at 120 rev/min in the short well's shale: full stick-slip (the bit stops) with a
    # stiff drive; the impedance-matched drive absorbs it (docs/dynamics.md: 1.17 -> 0.03
    # on the default well)
    stiff = sim.stick_slip_severity(80e3, 120.0)
    soft = sim.stick_slip_severity(80e3, 120.0, soft=True)
    assert stiff > 1.0
    assert soft < 0.2


@pytest.mark.parametrize(
    ("wob", "rpm", "says"),
    [(-5.0, 120.0, "wob must be in"), (80e3, math.nan, "rpm must be finite"), (80e3, -1.0, "rpm")],
)
def test_the_severity_of_a_point_refuses_a_wob_or_speed_out_of_range(wob, rpm, says):
    # a negative WOB gave a severity of 0 as if it were a real point, and a NaN speed
    # numpy's "cannot convert float NaN to integer"
    sim = Simulator("short")
    sim.reset()
    with pytest.raises(ValueError, match=says):
        sim.stick_slip_severity(wob, rpm)


def test_deadline_reads_low_picking_up_and_high_lowering():
    # a deadline load cell calibrated at rest reads low while the block is hoisted and high
    # while it is lowered (sheave friction; Bourgoyne et al. 1986, 1.3). The rig crew's pick-up
    # at a connection hoists the string, drilling lowers it.
    from drillsim.mechanics import deadline_hookload

    sim = Simulator("short")
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    seen = {"hoisting": 0, "lowering": 0}
    dw = sim.drawworks
    for _ in range(15000):  # to the first connection: a stand at the bit's 20-40 m/h
        if seen["hoisting"] > 5 and seen["lowering"] > 100:
            break
        before = sim.bit_depth
        m = sim.step(drv.step(m))
        moved = sim.bit_depth - before
        if m.rig_state == RigState.CONNECTION_PICK_UP and moved < -1e-3:
            direction = "hoisting"
        elif m.rig_state == RigState.ROTATING:
            direction = "lowering"
        else:
            continue
        expected = deadline_hookload(
            sim.truth["hookload"], dw.lines, dw.sheave_efficiency, direction, dw.travelling_weight
        )
        assert abs(m.hookload - expected) < 5 * 2e3  # five sigma of the 2 kN sensor noise
        seen[direction] += 1
    assert seen["hoisting"] > 5 and seen["lowering"] > 100


def test_an_underbalanced_well_raises_a_well_control_alarm():
    # mud at 1.0 sg against a shale pore gradient of 1.03 sg, accepted on purpose: the plant
    # says so as soon as the bottomhole pressure falls under the pore pressure
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["mud"]["density"] = "1.0 sg"
    data["mud"]["allow_outside_window"] = True
    sim = Simulator(load_scenario(data))
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    for _ in range(50):
        m = sim.step(drv.step(m))
    alarms = [msg for _, kind, msg in sim.events if kind == "alarm"]
    assert any("well control" in a for a in alarms)
    # the built-in mud (1.2 sg) is overbalanced: no such alarm
    ok = Simulator("short")
    m = ok.reset()
    drv = RoadmapDriller(ok.scenario)
    for _ in range(50):
        m = ok.step(drv.step(m))
    assert not any("well control" in msg for _, _, msg in ok.events)


def test_tortuosity_of_a_hole_stopped_between_stations():
    # a run interrupted with the bit past the last station and past a 30 m course end (the
    # case a Ctrl-C hit): the tortuosity is taken to the last station, not an error
    sim = Simulator("short")
    sim.reset()
    hole = sim.hole
    for _ in range(20000):
        hole.extend(0.1, 0.0, 0.0, 0.0, 0.0, 0.0)
        n = math.floor((hole.depth - sim.start_md) / 30.0)
        if n >= 3 and hole.md[-1] < sim.start_md + 30.0 * n < hole.depth:
            break
    else:
        pytest.fail("never stopped between a station and the bit past a course end")
    t = sim.tortuosity()
    assert math.isfinite(t) and t >= 0.0


def _short(stall_time, pumps=None):
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    if pumps is not None:
        data["rig"] = {"pumps": pumps}
    data["simulation"] = {"stall_time": stall_time}
    return load_scenario(data)


# 0.2 MPa cannot push any flow through the RSS (its 1.4 MPa drop) and the nozzles
WEAK_PUMPS = {"max_pressure": "0.2 MPa"}


def test_a_rig_that_cannot_drill_ends_the_run_saying_what_held_it():
    # the pumps deliver no flow, so the bit drills nothing (the founder point of zero
    # hydraulic power): the run stops after stall_time, not at max_time a month on
    sim = Simulator(_short("1 h", WEAK_PUMPS))
    m = sim.reset()
    sp = Setpoints(wob=100e3, rpm=120.0, flow_rate=0.036, on_bottom=True)
    steps = 0
    while not m.done and steps < 10_000:
        m = sim.step(sp)
        steps += 1
    assert m.done and sim.stalled and m.time == pytest.approx(3600.0, abs=sim.dt)
    t, kind, message = sim.events[-1]
    assert kind == "stalled" and t == m.time
    assert "under 0.5 m of new hole in 1 h (simulation.stall_time)" in message
    assert "flow 0 L/min" in message and "could not deliver: flow" in message
    # without the limit the same rig grinds on
    sim = Simulator(_short(None, WEAK_PUMPS))
    m = sim.reset()
    for _ in range(5000):
        m = sim.step(sp)
    assert not m.done and not sim.stalled


def test_drilling_is_progress_and_a_whole_run_never_stalls():
    # the short well drilled by its roadmap with the shortest stall time: its connections and
    # surveys are minutes, and the hole keeps growing
    sim = Simulator(_short("1 h"))
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    while not m.done:
        m = sim.step(drv.step(m))
    assert not sim.stalled and sim.hole_depth >= sim.total_depth - 1e-6
    assert sim.events[-1][1] == "td"


def _weak_drive(max_torque="4 kN.m", stall_time=None):
    """The short scenario with a top drive rated under what its string needs drilling."""
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["rig"] = {"top_drive": {"max_torque": max_torque}}
    data["simulation"] = {"stall_time": stall_time}
    return load_scenario(data)


OFF = Setpoints(wob=0.0, rpm=150.0, flow_rate=0.0367, on_bottom=False)
ON = Setpoints(wob=100e3, rpm=150.0, flow_rate=0.0367, on_bottom=True)


def test_a_top_drive_stalls_at_its_rating_and_turns_again_picked_up():
    # the same string drilling at 100 kN needs more torque than a 4 kN.m drive gives at 150
    # rev/min (its constant-power envelope above the base speed): the rated rig drills, the
    # weak one stalls -- it does not deliver torque it does not have
    strong = Simulator("short")
    strong.place(1300.0)
    for _ in range(120):
        m = strong.step(ON)
    needed = strong.truth["surface_torque"]
    assert m.rop > 0 and not strong.top_drive_stalled

    sim = Simulator(_weak_drive())
    # by hand: constant power above the schema's 110 rev/min base speed, 4 kN.m x 110 / 150
    limit = 4000.0 * 110.0 / 150.0
    assert needed > limit  # the premise: drilling at 100 kN takes more than the rating
    sim.place(1300.0)
    for _ in range(60):
        m = sim.step(OFF)
    # off bottom the string turns within the rating
    assert not sim.top_drive_stalled and sim.truth["surface_torque"] < limit
    assert sim.truth["rpm"] == 150.0
    depth = sim.hole_depth
    stalled_steps = 0
    for _ in range(120):
        m = sim.step(ON)
        # never over the rating (1e-12: the envelope's division against the hand's)
        assert sim.truth["surface_torque"] <= limit * (1 + 1e-12)
        if sim.top_drive_stalled and sim.truth["rpm"] == 0.0:
            stalled_steps += 1
            # standing: no speed, the drive at its limit, no hole, the limit said
            assert sim.truth["surface_torque"] == pytest.approx(limit, rel=1e-12)  # as above
            assert m.rop == 0.0 and "torque" in m.clipped
            # the readings show it: the torque at the limit and the speed near zero (the
            # sensors' noise: a few percent of the limit and about a rev/min)
            assert m.surface_torque > 0.8 * limit and m.surface_rpm < 5.0
    # the stall comes once the rig's WOB control has built the WOB up (its 20 s drill-off
    # time constant), within the first of the two minutes on bottom
    assert stalled_steps > 60
    assert sim.hole_depth - depth < 0.5  # the few decimetres before the WOB built up
    alarms = [e for e in sim.events if e[1] == "alarm" and "top drive stalled" in e[2]]
    assert len(alarms) == 1 and "severity 3" in alarms[0][2]
    # picked up, the bit lets go of its weight and the string turns free again
    for _ in range(5):
        m = sim.step(OFF)
    assert not sim.top_drive_stalled and sim.truth["rpm"] == 150.0
    assert sim.events[-1][1] == "top_drive" and "turning again" in sim.events[-1][2]


def test_stopping_the_rotary_lets_a_stalled_string_go():
    sim = Simulator(_weak_drive())
    sim.place(1300.0)
    for _ in range(80):
        sim.step(ON)
    assert sim.top_drive_stalled
    sim.step(Setpoints(wob=100e3, rpm=0.0, flow_rate=0.0367, on_bottom=True))
    assert not sim.top_drive_stalled
    assert sim.events[-1][1] == "top_drive" and "rotary stopped" in sim.events[-1][2]


def _bent_motor(max_torque=None):
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("bent-motor"))
    if max_torque is not None:
        data["rig"] = {"top_drive": {"max_torque": max_torque}}
    return load_scenario(data)


def _rotate_on_bottom(sim, steps):
    """Drill rotating (no slide) at 120 kN and 60 rev/min; the dogleg [deg] and length [m]."""
    from drillsim.trajectory import dogleg

    rotate = dict(rpm=60.0, flow_rate=0.038, steering_ratio=0.0, toolface=0.0)
    sim.place(1500.0)
    for _ in range(60):
        sim.step(Setpoints(wob=0.0, on_bottom=False, **rotate))
    (inc0, azi0), depth = sim.hole.inc_azi, sim.hole_depth
    stalled = 0
    for _ in range(steps):
        sim.step(Setpoints(wob=120e3, on_bottom=True, **rotate))
        stalled += sim.top_drive_stalled
    inc1, azi1 = sim.hole.inc_azi
    return float(dogleg(inc0, azi0, inc1, azi1)), sim.hole_depth - depth, stalled


def test_a_bent_motor_under_a_stalled_top_drive_builds_like_sliding():
    # a bent motor's string rotated holds the hole straight (the bend turns with it); when
    # the top drive stalls the motor still turns the bit but the bend stands still: the bit
    # drills a curve at the motor's build rate, as when sliding, in whatever direction the
    # string stopped. Three-point build rate by hand (seed 4.1): 2 x 1.5 deg / (1.8 m +
    # 5.5 m) = 12.33 deg/30 m for the scenario's motor
    build = 2 * 1.5 / (1.8 + 5.5) * 30.0
    # the formation's walk (0.2 deg/30 m, Hordaland at 1500 m MD) and the BHA's 0.1 deg/30 m
    # drop, both scaled by sin(inc), add to or take from the tool's curvature: the tolerance
    tendencies = 0.2 + 0.1
    turning, length, stalled = _rotate_on_bottom(Simulator(_bent_motor()), 900)
    assert stalled == 0 and length > 3.0
    assert turning / length * 30.0 < tendencies
    sim = Simulator(_bent_motor("6 kN.m"))
    bent, length, stalled = _rotate_on_bottom(sim, 900)
    # the weak drive stands all the time (60 rev/min off bottom already needs 7 kN.m at
    # 1500 m) while the motor drills several metres
    assert stalled == 900 and length > 3.0
    assert bent / length * 30.0 == pytest.approx(build, abs=tendencies)
    # a string that stands has no stick-slip cycle driven from the surface, as when sliding
    assert sim.truth["sss"] == 0.0 and sim.truth["rpm"] == 0.0


def _short_with_makeup(makeup, max_time=None):
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["drill_string"]["components"][-1]["tool_joint_makeup_torque"] = makeup
    if max_time is not None:
        data.setdefault("simulation", {})["max_time"] = max_time
    return load_scenario(data)


def test_a_torque_over_the_tool_joints_make_up_is_an_alarm_until_it_comes_back_under():
    # drilling at 100 kN and 150 rev/min at 1300 m takes some kN.m at the surface; pipe
    # whose connections are made up to 80 % of that is turned past its make-up. The drive
    # has the torque: it turns the string (no stall, no clip), and the plant says so
    strong = Simulator("short")
    strong.place(1300.0)
    for sp in [OFF] * 60 + [ON] * 120:
        strong.step(sp)
    needed = strong.truth["surface_torque"]
    makeup = 0.8 * needed
    sim = Simulator(_short_with_makeup(f"{makeup} N.m"))
    assert sim.makeup_torque == pytest.approx(makeup)
    sim.place(1300.0)
    for _ in range(60):
        sim.step(OFF)  # off bottom the string needs far less: nothing said
    assert not [e for e in sim.events if "make-up" in e[2]]
    for _ in range(120):
        m = sim.step(ON)
    assert not sim.top_drive_stalled and "torque" not in m.clipped
    # the same string drilled the same way from the same seed: the same torque, turned
    assert sim.truth["surface_torque"] == needed
    alarms = [e for e in sim.events if e[1] == "alarm" and "make-up" in e[2]]
    assert len(alarms) == 1 and alarms[0][2].startswith("severity 2")
    assert f"make-up torque {makeup / 1e3:.1f} kN.m" in alarms[0][2]
    for _ in range(120):
        sim.step(OFF)
    back = [e for e in sim.events if e[1] == "connections"]
    assert len(back) == 1 and back[0][0] > alarms[0][0]
    # without a make-up torque in the scenario there is nothing to hold the torque to
    assert Simulator(_short_with_makeup(None)).makeup_torque is None


def test_a_torque_swinging_about_the_make_up_raises_one_alarm_not_one_a_swing():
    # the same drilling as above, lifted off bottom for 20 s every 80 s: the torque goes over
    # the make-up and back under 95 % of it each time. A torque limiter overshooting the
    # make-up does this every few tens of seconds; an alarm a swing is ISA-18.2's chattering
    # alarm, so the plant says it is back only once it has stayed under for a minute
    strong = Simulator("short")
    strong.place(1300.0)
    for sp in [OFF] * 60 + [ON] * 120:
        strong.step(sp)
    makeup = 0.8 * strong.truth["surface_torque"]
    sim = Simulator(_short_with_makeup(f"{makeup} N.m"))
    sim.place(1300.0)
    for _ in range(60):
        sim.step(OFF)
    under = []  # the torque at the end of each lift, under 95 % of the make-up
    for _ in range(5):
        for _ in range(60):
            sim.step(ON)
        last_on = sim.t
        for _ in range(20):
            sim.step(OFF)
        under.append(sim.truth["surface_torque"] < 0.95 * makeup)
    assert all(under)  # the swing is real: each lift takes the torque back under
    alarms = [e for e in sim.events if e[1] == "alarm" and "make-up" in e[2]]
    assert len(alarms) == 1
    assert not [e for e in sim.events if e[1] == "connections"]
    for _ in range(70):  # under for over a minute: said once
        sim.step(OFF)
    back = [e for e in sim.events if e[1] == "connections"]
    assert len(back) == 1
    # a minute after the last time on bottom, not before
    assert back[0][0] >= last_on + 60.0


def test_over_limit_is_the_truth_over_the_buckling_wob_the_torque_limits_or_the_roadmaps():
    # drilling at 1300 m and 150 rev/min, by WOB (100 kN, which the plant holds under a
    # roadmap's wob_max) or by a block fed at 40 m/h (the WOB is what the feed builds, about
    # 46 kN, whatever the roadmap says): the check reads the step's truth against each limit
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    feed = Setpoints(wob=100e3, rpm=150.0, flow_rate=0.0367, on_bottom=True, block_speed=40 / 3600)

    def drilled(edit=None, sp=ON):
        data = yaml.safe_load(scenario_yaml("short"))
        if edit is not None:
            edit(data)
        sim = Simulator(load_scenario(data))
        sim.place(1300.0)
        assert not sim.over_limit()  # no step yet: nothing to check
        for s in [OFF] * 60 + [sp] * 180:
            sim.step(s)
        return sim

    plain = drilled()
    torque = plain.truth["surface_torque"]
    assert not plain.over_limit()  # under the buckling WOB and the drive's rating
    fed = drilled(sp=feed)
    wob = fed.truth["wob"]
    assert not fed.over_limit() and wob < 0.5 * fed.truth["max_wob"]

    def road(**limits):
        return lambda d: [e.update(limits) for e in d["roadmap"]]

    # the roadmap's limits at 90 % of what the string carries are passed; at 110 % not (the
    # roadmap's own WOB, which these setpoints do not use, must sit under its wob_max)
    low_wob = f"{0.5 * wob} N"
    assert drilled(road(wob=low_wob, wob_max=f"{0.9 * wob} N"), feed).over_limit()
    assert not drilled(road(wob=low_wob, wob_max=f"{1.1 * wob} N"), feed).over_limit()
    assert drilled(road(torque_max=f"{0.9 * torque} N.m")).over_limit()
    assert not drilled(road(torque_max=f"{1.1 * torque} N.m")).over_limit()


def test_a_run_counts_the_torque_over_the_make_up_as_limit_violations(tmp_path):
    # the roadmap driller drills the short well at about 5-6 kN.m (4.4 kN.m make-up: most
    # of its drilling turns the connections past it); the rated pipe is never over. The
    # first two hours show it: about 6,900 s over the make-up in 7,200 (28,000 in the
    # whole well's 29,600)
    from drillsim.runner import run_scenario

    over = run_scenario(_short_with_makeup("4.4 kN.m", "2 h"), tmp_path / "a", driller="roadmap")
    assert over.summary["simulated_time_s"] == 7200.0
    assert over.summary["limit_violations"] > 1000
    # the short well's own pipe, its first two hours
    from drillsim.scenario import load_scenario

    data = load_scenario("short").model_dump()
    data["simulation"]["max_time"] = 7200.0
    rated = run_scenario(load_scenario(data), tmp_path / "b", driller="roadmap")
    assert rated.summary["limit_violations"] == 0


def test_a_drive_too_weak_to_drill_ends_the_run_saying_torque():
    # the roadmap's 10 t at 150 rev/min needs about twice the weak drive's torque: it stalls
    # on bottom at once, and the run ends after stall_time naming what the rig lacked
    sim = Simulator(_weak_drive(stall_time="1 h"))
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    while not m.done:
        m = sim.step(drv.step(m))
    # no half metre of hole (the stall's measure of progress) was ever drilled: an hour on
    assert sim.stalled and m.time == pytest.approx(3600.0, abs=sim.dt)
    assert sim.hole_depth - sim.start_md < 0.5
    first, last = sim.events[0], sim.events[-1]
    assert first[1] == "alarm" and "top drive stalled" in first[2] and first[0] < 60.0
    assert last[1] == "stalled" and "0 rev/min" in last[2]
    assert "could not deliver: torque" in last[2]


def test_the_stall_distance_is_the_one_stated_where_users_read_it():
    # the docstrings and the scenario field's description state the distance in words; they
    # follow the constant the stall check uses, or this fails
    import ast
    import importlib.util
    from pathlib import Path

    from drillsim.engine.simulator import STALL_PROGRESS, Simulator
    from drillsim.scenario.schema import SimulationSpec

    # the Gymnasium module's docstring read from its source (gymnasium is an extra)
    gym_source = Path(importlib.util.find_spec("drillsim.gym").origin).read_text()
    said = f"under {STALL_PROGRESS:g} m of"
    for where, text in (
        ("Simulator", Simulator.__doc__),
        ("drillsim.gym", ast.get_docstring(ast.parse(gym_source))),
        ("simulation.stall_time", SimulationSpec.model_fields["stall_time"].description),
    ):
        assert said in " ".join(text.split()), where


def test_the_standpipe_reads_a_flow_below_the_mwds_minimum():
    # 300 L/min: under the 600 L/min the MWD's pulses need, over none. The standpipe's
    # transducer reads the pressure the flow makes (it once read 0 there, beside a flow-in of
    # 300 L/min); the MWD sends nothing
    sim = Simulator("short")
    sim.reset()
    for _ in range(20):
        m = sim.step(Setpoints(flow_rate=0.005, on_bottom=False))
    true_spp = sim.truth["spp"]
    noise = sim.scenario.sensors.spp.noise
    assert true_spp > 0.0 and m.flow_in > 0.0
    # the reading is the truth plus its white noise: within 5 standard deviations
    assert abs(m.spp - true_spp) < 5.0 * noise
    assert math.isnan(m.mwd_inc) and math.isnan(m.mwd_toolface)


def test_the_mwd_pulses_from_the_scenarios_minimum_flow():
    # sensors.mwd_min_flow, 600 L/min by default: at 300 L/min a slim MWD rated for 150 L/min
    # sends its readings, the default one does not
    import yaml

    from drillsim.scenario import load_scenario, scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["sensors"] = {**data.get("sensors", {}), "mwd_min_flow": "150 L/min"}
    last = {}
    for name, sim in (("slim", Simulator(load_scenario(data))), ("default", Simulator("short"))):
        sim.reset()
        for _ in range(40):  # past the MWD's 20 s delay
            last[name] = sim.step(Setpoints(flow_rate=0.005, on_bottom=False))
    assert math.isfinite(last["slim"].mwd_inc) and math.isfinite(last["slim"].mwd_toolface)
    assert math.isnan(last["default"].mwd_inc)


def test_a_motor_strings_buckling_limit_is_the_slides_or_the_rotations():
    # a motor's string slides (the friction along it, no rotation) or rotates: the first
    # buckles under less WOB. The plant's limit -- its hard limit and the run's violation
    # count -- was once the slide's for both, and a lateral drilled rotating "violated" it at
    # every step (91,906 steps of one run) where the string, rotating, was far from buckling
    from drillsim.mechanics import StringModel
    from drillsim.scenario import load_scenario

    sim = Simulator(load_scenario("bent-motor"))
    for _ in range(5):
        sim.step(Setpoints(wob=5e4, rpm=0.0, flow_rate=0.035, steering_ratio=1.0))
    models = sim.models
    model = StringModel(models.survey, sim.string, sim.wellbore, sim.scenario.mud.density)
    depth = sim.hole_depth
    sliding = model.max_wob(depth, "sliding", wob_cap=2.0e6)
    rotating = model.max_wob(depth, "drilling", wob_cap=2.0e6)
    assert sliding < 0.9 * rotating  # the two differ at the shoe of this well already
    # the bisection's 1 N, and the plant's own courses of at most 30 m
    assert sim.max_wob == pytest.approx(sliding, rel=0.02, abs=1.0)
    assert sim.truth["max_wob"] == sim.max_wob
    sim.step(Setpoints(wob=5e4, rpm=120.0, flow_rate=0.035, steering_ratio=0.0))
    assert sim.max_wob == pytest.approx(rotating, rel=0.02, abs=1.0)
    assert sim.truth["max_wob"] == sim.max_wob
