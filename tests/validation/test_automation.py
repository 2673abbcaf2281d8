"""The automated driller in the simulator: each dysfunction detected, mitigated and recovered
from, from the sensors alone; and a warm start that reaches the optimum sooner.

Every case is the built-in ``short`` scenario (150 m below a 1,200 m shoe) with one change
that provokes the dysfunction, run through ``Simulator.step`` like an outside controller.
"""

import json

import numpy as np
import pytest
import yaml

from drillsim.automation import AutoDriller
from drillsim.engine import Simulator
from drillsim.interface import RigState
from drillsim.runner import run_scenario
from drillsim.scenario import load_scenario, scenario_yaml
from drillsim.store import RunStore


def short(edit):
    data = yaml.safe_load(scenario_yaml("short"))
    edit(data)
    return load_scenario(data)


def drill(sc, steps, **kw):
    """Run the automated driller for ``steps`` seconds; truth and readings as arrays."""
    sim = Simulator(sc)
    ctl = AutoDriller(sc, **kw)
    m = sim.reset()
    rows, events = [], []
    for _ in range(steps):
        sp = ctl.step(m)
        m = sim.step(sp)
        t = sim.truth
        rows.append(
            (
                m.time,
                m.rig_state,
                t["wob"],
                t["max_wob"],
                t["sss"],
                t["motor_dp"],
                ctl.manager.code,
                t["tvd"],
            )
        )
        events.extend(ctl.events)
        ctl.events.clear()
        if m.done:
            break
    cols = ("t", "state", "wob", "max_wob", "sss", "motor_dp", "mitigation", "tvd")
    return dict(zip(cols, np.array(rows).T, strict=True)), events, ctl


def kinds(events):
    return [e[1] for e in events]


def first(events, kind, dysfunction=None):
    for e in events:
        if e[1] == kind and (dysfunction is None or dysfunction in e[2]):
            return e
    raise AssertionError(f"no {kind} event for {dysfunction}: {kinds(events)}")


def stick_slip_prone(d):
    # a strongly velocity-weakening rock at a pair deep in its stick-slip region
    d["formations"][0].update(aggressiveness=1.3, static_friction_ratio=2.4)
    d["roadmap"][0].update(
        wob="12 t", rpm=90, wob_min="3 t", wob_max="15 t", rpm_min=60, rpm_max=160
    )
    d["roadmap"][0]["rop_max"] = "200 m/h"


def test_stick_slip_detected_mitigated_and_recovered():
    sc = short(stick_slip_prone)
    log, events, _ = drill(sc, 1500, optimise=False)
    start = first(events, "mitigation", "stick_slip")
    evidence = json.loads(start[2])["evidence"]
    # detected from the MWD bit speed, over the alarm threshold (0.5, the scenario default)
    assert evidence["sss"] > 0.5
    assert any("soft torque on" in e[2] for e in events if e[1] == "mitigation_step")
    done = first(events, "recovered", "stick_slip")
    after = (log["t"] > done[0]) & (log["state"] == RigState.ROTATING)
    assert after.sum() > 200
    # after recovery the truth is smooth drilling: SSS well under the threshold
    assert np.percentile(log["sss"][after], 95) < 0.5
    assert any(e[1] == "alarm" and "severity 2" in e[2] for e in events)


def test_stick_slip_without_mitigation_is_only_alarmed():
    sc = short(stick_slip_prone)
    log, events, _ = drill(sc, 1500, optimise=False, mitigation=False)
    assert "mitigation" not in kinds(events)
    assert any(e[1] == "alarm" and "mitigation off" in e[2] for e in events)
    rotating = log["state"] == RigState.ROTATING
    # it goes on in stick-slip: the pair sits deep in the region (SSS about 1.5 at it), so nearly
    # all rotating time stays above the 0.5 threshold; 0.8 allows for the first build-up
    assert np.mean(log["sss"][rotating] > 0.5) > 0.8


def test_buckling_limit_approached_then_wob_reduced():
    def light_bha(d):
        # no collars: the helical-buckling WOB (~53 kN) is far below the roadmap's 14 t
        comps = d["drill_string"]["components"]
        d["drill_string"]["components"] = [c for c in comps if c["kind"] != "collar"]
        d["roadmap"][0].update(wob="14 t", rpm=150, rop_max="300 m/h")

    log, events, _ = drill(short(light_bha), 1500, optimise=False)
    start = first(events, "mitigation", "buckling")
    ev = json.loads(start[2])["evidence"]
    assert ev["wob_N"] > 0.9 * ev["buckling_wob_N"]  # detected at the alarm margin
    first(events, "recovered", "buckling")
    # the hard limit is never crossed: WOB stays under the helical-buckling WOB throughout
    assert np.all(log["wob"] <= log["max_wob"])
    late = log["t"] > 600
    assert np.all(log["wob"][late] <= 0.85 * log["max_wob"][late])


def test_motor_stall_detected_and_backed_off():
    def stall_prone(d):
        # a weak motor (3,000 ft.lbf) and a dP limit above its stall pressure: only the
        # stall protocol is left to protect it. The founder point is off: past it the soft
        # shale's balled bit turns less torque per WOB and would spare the motor by itself
        d["dysfunctions"] = {"founder": False}
        d["drill_string"]["bha"] = {
            "type": "bent_motor",
            "max_flow": "2650 L/min",
            "max_dp": "750 psi",
            "max_torque": "3000 ft.lbf",
            "stall_dp": "1350 psi",
        }
        d["roadmap"][0].update(wob="12 t", rpm=60, rop_max="300 m/h", dp_max="2000 psi")

    sc = short(stall_prone)
    log, events, _ = drill(sc, 4000, optimise=False)
    start = first(events, "mitigation", "motor_stall")
    ev = json.loads(start[2])
    assert ev["severity"] == 3
    # seen from the standpipe: motor dP over 85 % of the stall pressure (9.3 MPa)
    assert ev["evidence"]["motor_dp_Pa"] > 0.85 * 1350 * 6894.76
    first(events, "recovered", "motor_stall")
    # the same hour without the protocols: the motor spends far more time stalled
    off, _, _ = drill(sc, 4000, optimise=False, mitigation=False)

    def stalled(lg):
        drilling = np.isin(lg["state"], (RigState.ROTATING, RigState.SLIDING))
        return np.mean(lg["motor_dp"][drilling] >= 1350 * 6894.76)

    # measured 2.8 % against 22 %: at least a factor four is asked
    assert stalled(log) < 0.25 * stalled(off)


def weak_top_drive(d):
    # a 4 kN.m top drive: 2.9 kN.m at the roadmap's 150 rev/min (constant power above its
    # 110 rev/min base speed), where the short well's string takes 2.2 kN.m off bottom and
    # about 3 at the WOB the driller starts with. Its torque limiter holds 95 % of the
    # rating; a reading late and noisy lets the torque over it, and the drive stalls
    d["rig"] = {"top_drive": {"max_torque": "4 kN.m"}}


def drill_with_plant_events(sc, steps, **kw):
    """The automated driller for ``steps`` seconds: the plant's and the driller's events in
    time order, and (time, hole depth) of each step."""
    sim = Simulator(sc)
    ctl = AutoDriller(sc, **kw)
    depth = []
    _, events = _drill_on(
        sim, ctl, sim.reset(), steps, lambda m: depth.append((m.time, m.hole_depth))
    )
    events = sorted(events + sim.events, key=lambda e: e[0])
    return events, np.array(depth), sim, ctl


def _drill_on(sim, ctl, m, steps, each=None):
    """``steps`` more seconds of the automated driller from the readings ``m``, fewer if the
    run ends: the last readings and the driller's events; ``each(m)`` after every step."""
    events = []
    for _ in range(steps):
        m = sim.step(ctl.step(m))
        events.extend(ctl.events)
        ctl.events.clear()
        if each is not None:
            each(m)
        if m.done:
            break
    return m, events


def test_top_drive_stall_detected_and_drilled_through():
    sc = short(weak_top_drive)
    events, depth, _, _ = drill_with_plant_events(sc, 1500)
    stall = first(events, "alarm", "top drive stalled")
    start = first(events, "mitigation", "torque_stall")
    ev = json.loads(start[2])
    assert ev["severity"] == 3
    # seen from the readings within seconds (three of them): the torque at the drive's
    # rating, the string not turning (a few rev/min of the sensor's noise at most)
    assert 0.0 <= start[0] - stall[0] <= 5.0
    assert ev["evidence"]["surface_rpm"] < 5.0
    # the 4 kN.m drive's rating at the speed asked, by hand: constant power above 110 rev/min
    rating = 4000.0 * min(1.0, 110.0 / ev["rpm_setpoint"])
    assert ev["evidence"]["surface_torque_Nm"] > 0.9 * rating
    freed = first(events, "top_drive", "turning again")
    assert start[0] < freed[0] < start[0] + 60.0  # picked up, the string turned free
    done = first(events, "recovered", "torque_stall")
    # drilling goes on after the recovery: more than a metre of new hole
    at = depth[np.searchsorted(depth[:, 0], done[0]), 1]
    assert depth[-1, 1] > at + 1.0
    # without the protocols the driller keeps pushing on a string that cannot turn: the
    # drive stands from its first stall to the end and not a decimetre is drilled after it
    events_off, depth_off, sim_off, _ = drill_with_plant_events(sc, 1500, mitigation=False)
    stall_off = first(events_off, "alarm", "top drive stalled")
    assert not any(e[1] == "top_drive" for e in events_off)
    assert sim_off.top_drive_stalled
    then = depth_off[np.searchsorted(depth_off[:, 0], stall_off[0]), 1]
    assert depth_off[-1, 1] - then < 0.1


def test_a_late_torque_reading_stalls_the_drive_again_until_the_limiter_holds_lower():
    def late_torque(d):
        weak_top_drive(d)
        # the torque read 15 s late: the limiter overshoots most as the bit comes back to
        # bottom, and the drive stalls again while the protocol brings it back
        d["sensors"] = {"torque": {"delay": "15 s"}}

    sc = short(late_torque)
    events, depth, _, ctl = drill_with_plant_events(sc, 1500)
    again = [e for e in events if e[1] == "mitigation_end" and "starts over" in e[2]]
    assert again  # stalled going back to drilling: the protocol started over, not waited
    starts = [e for e in events if e[1] == "mitigation" and "torque_stall" in e[2]]
    assert len(starts) == len(again) + 1
    done = first(events, "recovered", "torque_stall")
    # each stall leaves the torque limiter further under the rating: after the last it
    # holds the drive without stalling, and drills on
    assert not any(
        e[0] > done[0] and e[1] == "alarm" and "top drive stalled" in e[2] for e in events
    )
    at = depth[np.searchsorted(depth[:, 0], done[0]), 1]
    assert depth[-1, 1] > at + 1.0
    rating = 4000.0 * min(1.0, 110.0 / ctl.status["rpm_setpoint"])  # by hand, as above
    # the limiter's setpoint started at 95 % of the rating; it is now lower by a tenth for
    # each stall (rounding: 1e-9 of the setpoint)
    assert ctl.adr_setpoints["torque"] <= 0.95 * 0.9 ** len(starts) * rating * (1 + 1e-9)


@pytest.mark.slow  # the short well to TD: a claim about the whole well
def test_the_torque_limiter_holds_under_the_tool_joints_make_up(tmp_path):
    # the short well drills at 5-6 kN.m; with pipe made up to 4.4 kN.m the roadmap driller
    # turns its connections past their make-up for most of the well (the unit tests count
    # that: over a thousand seconds), while the automated driller's torque limiter holds 95 %
    # of the make-up -- its late, noisy reading overshoots now and then, a few seconds each
    sc = short(
        lambda d: d["drill_string"]["components"][-1].update(tool_joint_makeup_torque="4.4 kN.m")
    )
    auto = run_scenario(sc, tmp_path, driller="auto").summary
    assert auto["td_reached"]
    # under 1 % of the run's seconds (the limiter's overshoots: a few seconds at a time)
    assert auto["limit_violations"] < 0.01 * auto["simulated_time_s"]


def test_a_make_up_under_the_strings_own_torque_is_named_in_the_drillers_alarm():
    # the short well's string takes about 1.9 kN.m rotating off bottom at the roadmap's
    # 150 rev/min (the plant's first make-up alarm says so) and still over 1.2 kN.m with the
    # RPM stepped down: under a 1 kN.m make-up no WOB can be applied, and the driller's
    # alarm names the limit that holds it, with its value, not "the rating or the make-up"
    sc = short(
        lambda d: d["drill_string"]["components"][-1].update(tool_joint_makeup_torque="1 kN.m")
    )
    events = drill_with_plant_events(sc, 900)[0]
    assert first(events, "alarm", "make-up torque 1.0 kN.m")  # the plant: over it at once
    alarm = first(events, "alarm", "no WOB can be applied")
    assert "95% of the tool joints' make-up torque, 1.0 kN.m" in alarm[2]
    assert "top drive" not in alarm[2]
    # the torque it names is the drilling torque with the WOB starved, not an off-bottom one
    assert "with almost no weight on the bit" in alarm[2] and "off bottom" not in alarm[2]


def _a_vibrating_window(ctl, m, samples=40):
    """Feed the driller's classifier a window of vibrating drilling at the pair of now: the
    same WOB and bit speed, the torque on bit swinging between 1.2 and 2.2 times its reading
    and the ROP 30 % down -- MSE up, erratic (table 7.4's vibration or shocks)."""
    tob, rpm = ctl.readings.tob, ctl.readings.bit_rpm
    for k in range(samples):
        ctl.classifier.update(m.wob, rpm, tob * (2.2 if k % 2 else 1.2), 0.7 * m.rop)


@pytest.mark.parametrize("persists", [False, True])
def test_a_vibration_protocol_ends_cleared_or_with_a_critical_alarm(persists):
    # the classifier is the vibration protocol's only indicator. It was not fed while a
    # protocol ran, so its verdict never cleared: the protocol held its pair, the optimiser
    # stopped, to the end of the well. Now a vibration that goes away recovers; one that
    # persists ends the protocol with a critical alarm within its give-up time (960 s: the
    # 120 s hold and a whole classifier window, 300 s, with its 60 s dwell, twice)
    sc = load_scenario("short")
    sim, ctl = Simulator(sc), AutoDriller(sc)
    m, _ = _drill_on(sim, ctl, sim.reset(), 2400)  # drilling, the classifier's baseline set
    assert m.rig_state == RigState.ROTATING and ctl.classifier.label == "normal"
    _a_vibrating_window(ctl, m)
    assert ctl.classifier.label == "vibration"  # the test's window is what it means to be
    start = m.time

    def keep_vibrating(m):
        if m.rig_state == RigState.ROTATING and m.rop > 0:
            _a_vibrating_window(ctl, m, samples=2)

    m, events = _drill_on(sim, ctl, m, 1500, keep_vibrating if persists else None)
    began = first(events, "mitigation", "vibration")
    assert began[0] <= start + 1.0
    ended = first(events, "recovered", "vibration")
    if persists:
        alarm = first(events, "alarm", "vibration persists")
        assert alarm[2].startswith("severity 3")
        # give-up time after the start, then the manager's 180 s of clear (to the step: the
        # driller decides once a 1 s step)
        assert 960.0 <= alarm[0] - began[0] <= 961.0
        assert ended[0] - alarm[0] == pytest.approx(180.0, abs=1.0)
    else:
        # the driller's own readings refill the window: clear well before the give-up time
        assert ended[0] - began[0] < 960.0
        assert not [e for e in events if "vibration persists" in e[2]]
        assert ctl.manager.code == 0  # the optimiser's again


@pytest.mark.slow  # the short well almost to TD, the sand found and drilled through
def test_unexpected_formation_found_by_the_mse_classifier():
    sc = load_scenario("short")
    # the driller's prognosis misses the sand at 1,280 m TVD: the MSE rise must reveal it
    log, events, ctl = drill(sc, 20000, prognosis=sc.formations[:1])
    start = first(events, "mitigation", "formation_change")
    ev = json.loads(start[2])["evidence"]
    # the sand is the stronger rock (UCS 25 against 12 MPa), but the shale balls past its
    # founder point (drillsim.bit.dysfunction) and the sand does not at the same hydraulics:
    # the bit drills it with less energy per volume, and the MSE falls
    assert ev["verdict"] == "formation_softer"
    assert ev["mse"] < -0.15  # MSE down beyond the classifier's change threshold
    # found after the bit entered the sand (top 1,280 m TVD), within a few metres of it
    tvd_found = log["tvd"][np.searchsorted(log["t"], start[0])]
    assert 1280.0 < tvd_found < 1290.0
    assert any(e[1] == "recovered" and "formation_change" in e[2] for e in events)
    assert ctl.formation.name == "Shale"  # the prognosis still says shale: no cheating


@pytest.mark.slow  # the short well to TD twice, cold and warm
def test_warm_start_reaches_the_optimum_sooner(tmp_path):
    def open_rop(d):
        # no ROP limit and one rock: the optimum is a WOB-RPM point the optimiser must find
        # (the sand: its founder point puts it inside the window, about 45 kN / 190 rpm for
        # 42 m/h; the start at 4 t / 80 rpm drills 15 m/h)
        d["formations"] = d["formations"][1:]
        d["formations"][0]["top_tvd"] = "0 m"
        d["roadmap"][0].update(
            wob="4 t", rpm=80, wob_min="3 t", wob_max="14 t", rpm_min=60, rpm_max=200
        )
        d["roadmap"][0]["rop_max"] = "400 m/h"

    sc = short(open_rop)
    cold = run_scenario(sc, tmp_path).summary
    warm = run_scenario(sc, tmp_path, warm_start=cold["run_id"]).summary
    store = RunStore(tmp_path)
    best = store.optimiser_results(cold["run_id"])["Sand"]
    assert store.run(warm["run_id"])["extra"]["warm_start"] == cold["run_id"]
    times = []
    for run in (cold["run_id"], warm["run_id"]):
        log = store.log(run)
        on = log[log["rig_state [-]"] == RigState.ROTATING]
        rop = on["rop [m/s]"].rolling(120).mean() * 3600.0
        # the time on bottom until the ROP first comes within 5 % of the best the cold run
        # found (its smoothed objective, m/h)
        reached = np.flatnonzero(rop.to_numpy() >= 0.95 * best["objective"])
        times.append(reached[0] if reached.size else len(on))
    store.close()
    assert times[1] < 0.5 * times[0], times
    assert warm["average_rop_m_per_h"] > cold["average_rop_m_per_h"]


@pytest.mark.parametrize("bad", [-1, 999])
def test_warm_start_from_a_run_without_results_is_refused(tmp_path, bad):
    with pytest.raises(ValueError, match="no run"):
        run_scenario("short", tmp_path, warm_start=bad)
