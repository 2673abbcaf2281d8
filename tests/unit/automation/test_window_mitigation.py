"""Search window (roadmap box, stick-slip floor, learned points) and the protocol runner."""

import json

import numpy as np
import pytest
import yaml

from drillsim.automation import AutoDriller, MitigationManager, OperatingWindow, predicted_rpm_floor
from drillsim.automation.detection import DysfunctionDetector, StickSlipMonitor
from drillsim.automation.window import floor_kernel, project_kernel
from drillsim.dynamics import BitRockFriction, lumped_model, severity_grid
from drillsim.interface import Measurements, RigState
from drillsim.runner import make_runner
from drillsim.scenario import load_scenario, scenario_yaml
from drillsim.scenario.schema import AutomationSpec
from drillsim.wells.default import default_well


def window():
    w = OperatingWindow()
    w.set_box(50e3, 200e3, 60.0, 180.0)
    return w


def test_projection_raises_rpm_then_lowers_wob():
    w = window()
    w.set_predicted_floor([50e3, 100e3, 150e3, 200e3], [60.0, 100.0, 140.0, 200.0])
    # at 120 kN the floor is 116 rev/min: RPM is raised to it
    assert w.project([120e3, 90.0]) == pytest.approx([120e3, 116.0])
    # at 190 kN the floor (188) is above the top drive's 180: WOB comes down to where the
    # floor is 180, 150 kN + 40 / (60 / 50 kN) = 183.3 kN
    u = w.project([190e3, 90.0])
    assert u[0] == pytest.approx(150e3 + 40.0 / (60.0 / 50e3), rel=1e-6)
    assert u[1] == pytest.approx(180.0)
    assert w.feasible(*u)


def test_learned_stick_slip_excludes_its_quadrant():
    w = window()
    w.learn(120e3, 100.0)
    assert w.rpm_floor(130e3) == pytest.approx(110.0)  # margin 10 rev/min above it
    assert w.rpm_floor(100e3) == pytest.approx(60.0)  # less WOB: not excluded
    w.forget()
    assert w.rpm_floor(130e3) == pytest.approx(60.0)


def test_predicted_floor_rises_with_wob():
    # the default well's string at 3,000 m, the DSATS friction of its sandstone
    well = default_well()
    wob = np.array([50e3, 150e3, 250e3])
    rpm = np.array([40.0, 80.0, 120.0, 160.0, 200.0])
    floor = predicted_rpm_floor(well.string, 3000.0, well.bit_diameter, 0.72, wob, rpm)
    # stick-slip where the field finds it: more WOB needs more RPM to stay smooth
    assert floor[0] <= floor[1] <= floor[2]
    assert floor[0] < floor[2]


def test_predicted_floor_is_the_whole_grids_floor():
    # the rows stop at their first severe point from the top: the floor is the one the whole
    # simulated grid gives, to the bit (the same points, computed the same way)
    well = default_well()
    wob = np.array([40e3, 120e3, 200e3, 280e3])
    rpm = np.array([30.0, 60.0, 90.0, 120.0, 150.0, 180.0])
    mu = 0.72
    floor = predicted_rpm_floor(well.string, 2500.0, well.bit_diameter, mu, wob, rpm)
    model = lumped_model(well.string, 2500.0, 12)
    laws = [BitRockFriction(w, well.bit_diameter, 1.6 * mu, mu, 30.0) for w in wob]
    safe = severity_grid(model, laws, rpm) < 0.5
    for i in range(wob.size):
        above = [j for j in range(rpm.size) if safe[i, j:].all()]
        assert floor[i] == (rpm[above[0]] if above else np.inf)
    assert np.isfinite(floor).any() and (floor > rpm[0]).any()  # a floor inside the grid


def test_a_grid_from_no_wob_has_every_speed_safe_there(tmp_path):
    # a light roadmap WOB (0.5 t) lets the search box reach down to 0 N, and the grid's first
    # point once raised "wob must be in (0, inf) N" and ended the run at t = 191 s
    well = default_well()
    rpm = np.array([30.0, 90.0, 150.0])
    loaded = np.array([80e3, 200e3])
    floor = predicted_rpm_floor(
        well.string, 2500.0, well.bit_diameter, 0.72, np.r_[0.0, loaded], rpm
    )
    # no bit torque, no stick-slip: the lowest grid speed, as the plant's severity of 0 N is 0
    assert floor[0] == rpm[0]
    # the loaded points as a grid without the empty one gives them
    alone = predicted_rpm_floor(well.string, 2500.0, well.bit_diameter, 0.72, loaded, rpm)
    np.testing.assert_array_equal(floor[1:], alone)
    with pytest.raises(ValueError, match="wob must be a grid of WOBs >= 0 N"):
        predicted_rpm_floor(well.string, 2500.0, well.bit_diameter, 0.72, [-1.0, 1e3], rpm)
    # and the run that failed goes on past the moment it stopped
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0]["wob"] = "0.5 t"
    with make_runner(load_scenario(data), tmp_path, driller="auto") as runner:
        runner.start()
        while runner.simulator.t < 400.0:
            runner.step()
        assert runner.simulator.hole_depth > 1200.0  # drilling below the shoe


def random_window(rng) -> OperatingWindow:
    """A box, a predicted floor (some WOBs without a safe speed) and learned points."""
    w = OperatingWindow()
    lo_w, lo_r = rng.uniform(10e3, 80e3), rng.uniform(20.0, 80.0)
    w.set_box(lo_w, lo_w + rng.uniform(1e3, 200e3), lo_r, lo_r + rng.uniform(1.0, 150.0))
    if rng.random() < 0.8:
        floor = np.sort(rng.uniform(w.rpm_lo - 20.0, w.rpm_hi + 40.0, 7))
        floor[rng.random(7) < 0.15] = np.inf
        w.set_predicted_floor(np.linspace(w.wob_lo, w.wob_hi, 7), floor)
    for _ in range(rng.integers(0, 3)):
        w.learn(rng.uniform(w.wob_lo, w.wob_hi), rng.uniform(w.rpm_lo, w.rpm_hi))
    w.margin = rng.uniform(5.0, 15.0)
    return w


def test_compiled_floor_and_projection_are_the_methods_bit_for_bit(rng):
    lowered = corner = 0
    for _ in range(300):
        w = random_window(rng)
        box_lo, box_hi, rpm_lo, _, fw, fr, learned, margin = w.kernel_args()
        for _ in range(10):
            wob = rng.uniform(w.wob_lo - 20e3, w.wob_hi + 20e3)
            if fw.size and rng.random() < 0.3:  # on a grid point: the bisection's ties
                wob = float(rng.choice(fw))
            rpm = rng.uniform(w.rpm_lo - 20.0, w.rpm_hi + 20.0)
            aw, ar = rng.uniform(0.0, 10e3), rng.uniform(0.0, 10.0)
            assert floor_kernel(wob, rpm_lo, fw, fr, learned, margin) == w.rpm_floor(wob)
            want = w.project_pair(wob, rpm, aw, ar)
            assert project_kernel(wob, rpm, aw, ar, *w.kernel_args()) == want
            lowered += want[0] < min(max(wob, box_lo + aw), max(box_hi - aw, box_lo + aw))
            corner += want == (box_lo + aw, max(w.rpm_hi - ar, rpm_lo + ar))
    # the cases reach the branches that lower the WOB and the gentlest corner
    assert lowered > 50 and corner > 20


def test_the_kernels_see_learned_points_added_to_the_list():
    w = window()
    w.learned.append((100e3, 150.0))  # not through learn(): the list is public
    assert floor_kernel(120e3, w.rpm_lo, *w.kernel_args()[4:]) == w.rpm_floor(120e3) == 160.0


def test_protocol_steps_dwell_and_recovery():
    mgr = MitigationManager(dwell=100.0)
    mgr.start("stick_slip", 0.0, 150e3, 100.0, {"sss": 0.9})
    assert mgr.active and mgr.code == 1 and mgr.alarm == 2
    ev = json.loads(mgr.events[0][2])
    assert ev["dysfunction"] == "stick_slip" and ev["evidence"]["sss"] == 0.9
    names = []
    for t in range(1, 400):
        clear = t >= 150  # the indicator clears at 150 s
        if mgr.update(float(t), clear) == "recovered":
            break
        names.append(mgr.action.text)
    # three actions held 90, 90 and 120 s; recovery needs the last step held, then 100 s clear
    assert names[0].startswith("raise RPM") and names[100].startswith("soft torque")
    assert names[-1].startswith("lower WOB 20")
    assert t == 300
    assert not mgr.active and mgr.alarm == 0
    assert [e[1] for e in mgr.events].count("recovered") == 1


def test_stick_slip_monitor_reads_the_bit_speed_oscillation():
    mon = StickSlipMonitor(window=20.0)
    t = np.arange(60)
    bit = 100.0 * (1.0 + 0.8 * np.sin(2 * np.pi * 0.2 * t + 0.3))  # SSS 0.8 at 0.2 Hz
    for b in bit:
        v = mon.update(b, 100.0)
    # sampled at 1 Hz the peaks are caught to within sin(72 deg) = 0.95
    assert 0.7 < v <= 0.8
    assert mon.update(float("nan"), 100.0) == 0.0  # pumps off: no MWD reading


def test_the_stick_slip_monitor_waits_for_the_mwd_to_see_the_rotary_turn():
    # the bent-motor well's log at the end of a slide: the bit at the motor's 63-66 rev/min,
    # then the rotary at 75 rev/min and the bit at about 139 -- but the MWD's bit speed is
    # 20 s old, so for 20 readings it still sends the motor's speed: a step, not an
    # oscillation
    surface = 75.0
    sent = [65.0] * 19 + [63.0] + [139.0] * 40  # what the MWD sends from the rotary's start
    counted, naive = StickSlipMonitor(delay=20.0), StickSlipMonitor()
    values, naive_values = [], []
    for b in sent:
        values.append(counted.update(b, surface))
        naive_values.append(naive.update(b, surface))
    # counting from the start, the window across the step reads (139 - 63) / (2 x 75) = 0.51,
    # over the driller's 0.5 threshold: a stick-slip alarm at the end of every slide
    assert max(naive_values) == pytest.approx((139.0 - 63.0) / (2 * surface))
    assert max(values) == 0.0  # the steady bit speed once the MWD sees it
    # the automated driller's monitor waits for the scenario's MWD delay (20 s by default)
    assert AutoDriller(load_scenario("short")).detector.mwd_delay == 20.0
    # a real oscillation after the delay is read as before (the test above: 0.7-0.8)
    osc = StickSlipMonitor(delay=20.0)
    t = np.arange(80)
    for b in 100.0 * (1.0 + 0.8 * np.sin(2 * np.pi * 0.2 * t + 0.3)):
        v = osc.update(b, 100.0)
    assert 0.7 < v <= 0.8
    # the pumps off (no MWD reading) or the rotary stopped start the wait again
    osc.update(float("nan"), 100.0)
    assert all(osc.update(b, 100.0) == 0.0 for b in (20.0, 180.0) * 10)


def _reading(t, rpm, torque):
    return Measurements(
        time=t, rig_state=RigState.ROTATING, hookload=1e6, surface_torque=torque,
        surface_rpm=rpm, spp=15e6, flow_in=0.035, flow_out=0.035, block_position=10.0,
        bit_depth=1300.0, hole_depth=1300.0, rop=0.005, wob=80e3, mwd_depth=1288.0,
        mwd_inc=10.0, mwd_azi=30.0, mwd_toolface=0.0, mwd_bit_rpm=rpm,
    )  # fmt: skip


def test_a_top_drive_stall_is_three_readings_standing_at_the_rating():
    det = DysfunctionDetector(AutomationSpec(), 0.2159, None)

    def read(t, rpm, torque, rpm_sp=150.0, limit=3000.0):
        f = det.update(
            _reading(t, rpm, torque), None, rpm, None, settled=False, max_wob=1e6,
            wob_setpoint=80e3, protocol_running=False, fresh_formation=False,
            rpm_setpoint=rpm_sp, torque_limit=limit,
        )  # fmt: skip
        return f.torque_stall, det.candidate(f, _reading(t, rpm, torque), None, 1e6)

    # turning at the rating is drilling hard, not a stall; standing at the rating twice is
    # not yet one (a noisy reading); the third is, and it comes first of the dysfunctions
    assert not read(0.0, 148.0, 2990.0)[0]
    assert not read(1.0, 0.4, 2950.0)[0] and not read(2.0, 0.0, 3010.0)[0]
    stalled, found = read(3.0, 0.0, 2980.0)
    assert stalled and found[0] == "torque_stall"
    assert found[1] == {"surface_torque_Nm": 2980.0, "surface_rpm": 0.0}
    assert not det.is_clear("torque_stall", _reading(3.0, 0.0, 2980.0), None, None, 1e6)
    # the string turning again clears it at once
    assert not read(4.0, 120.0, 2500.0)[0]
    assert det.is_clear("torque_stall", _reading(4.0, 120.0, 2500.0), None, None, 1e6)
    # standing with little torque (a rotary asked for, not yet turning) is not a stall
    assert not any(read(5.0 + k, 0.0, 1000.0)[0] for k in range(5))
    # nor is a rotary at rest
    assert not any(read(10.0 + k, 0.0, 2990.0, rpm_sp=0.0)[0] for k in range(5))


def test_the_top_drive_stall_protocol_is_the_drillers_practice():
    mgr = MitigationManager()
    mgr.start("torque_stall", 0.0, 80e3, 150.0, {"surface_torque_Nm": 2980.0})
    assert mgr.code == 5 and mgr.alarm == 3  # critical: the string is wound up
    acts = mgr.protocols["torque_stall"].actions
    assert acts[0].stop_block and acts[0].wob_factor == 0.75
    assert acts[1].off_bottom  # picked up, the string lets its torque go
    assert not acts[2].off_bottom and acts[2].wob_factor == 0.75
