"""Directional control on the built-in scenarios: every target hit, nominal and disturbed; and
the automated driller against the roadmap's fixed parameters on the same well.

Each case drills a full 3,300 m well (about a minute of wall time each); a run shared by two
tests is drilled once.
"""

import functools

import pytest
import yaml

from drillsim.runner import run_scenario
from drillsim.scenario import load_scenario, scenario_yaml

pytestmark = pytest.mark.slow  # every case drills a full well


def disturbed(name):
    """The scenario with its formations' walk rates and its survey noise doubled."""
    data = yaml.safe_load(scenario_yaml(name))
    for f in data["formations"]:
        walk = float(str(f.get("walk_rate", "0 deg/30m")).split()[0])
        f["walk_rate"] = f"{2 * walk} deg/30m"
    sensors = data.setdefault("sensors", {})
    sensors["inc_noise"] = "0.2 deg"  # the defaults are 0.1 and 0.3 deg
    sensors["azi_noise"] = "0.6 deg"
    data["name"] = f"{name}-disturbed"
    return load_scenario(data)


@pytest.fixture(scope="module")
def drilled(tmp_path_factory):
    """``drilled(name, driller, steering)``: the run's summary, each run drilled once."""

    @functools.cache
    def run(name, driller, steering="auto"):
        folder = tmp_path_factory.mktemp(f"{name}-{driller}-{steering}")
        return run_scenario(name, folder, driller=driller, steering=steering).summary

    return run


def assert_on_target(s):
    """A run's summary reached TD, every target within 3 m, tortuosity under 3 deg/30 m."""
    assert s["td_reached"]
    # the requirement with the default noise: closest approach to each centre <= 3 m
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 3.0, s["targets"]
    # 3 deg/30 m: the plan's own dls_max in both scenarios
    assert 0.0 < s["tortuosity_deg_per_30m"] < 3.0


@pytest.mark.parametrize("name", ["default", "bent-motor"])
def test_every_target_within_3_m(drilled, name):
    # the default driller: autodriller + optimiser + mitigation
    assert_on_target(drilled(name, "auto"))


@pytest.mark.parametrize("name", ["default", "bent-motor"])
def test_doubled_walk_and_noise_still_within_10_m(tmp_path, name):
    s = run_scenario(disturbed(name), tmp_path, driller="roadmap").summary
    assert s["td_reached"]
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 10.0, s["targets"]


def test_pursuit_steering_hits_the_targets(drilled):
    s = drilled("default", "roadmap", "pursuit")
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 3.0, s["targets"]


def test_automated_driller_beats_the_roadmap_pair_safely(drilled):
    auto = drilled("default", "auto")
    fixed = drilled("default", "roadmap", "pursuit")  # the roadmap's nominal pairs
    # faster on bottom: the optimiser searches the roadmap's limits around the nominal pairs
    # (measured 73.4 m/h against about 58 m/h, ~1.27x; 1.1x leaves room for a retuned scenario)
    assert auto["average_rop_m_per_h"] > 1.1 * fixed["average_rop_m_per_h"]
    assert auto["limit_violations"] == 0
    # the nominal pairs sit in the stick-slip region of the upper claystone (~20 % of the
    # rotating time); the window and the mitigation keep the automated driller out of it
    assert fixed["stick_slip_time_fraction"] > 0.1
    assert auto["stick_slip_time_fraction"] < 0.25 * fixed["stick_slip_time_fraction"]
    assert set(auto["optimiser"]) == {"Hordaland claystone", "Balder tuff", "Heimdal sandstone"}


@pytest.mark.parametrize("name", ["default", "bent-motor"])
def test_steering_areas_hit_the_targets(drilled, name):
    # the seed's steering areas with the automated driller (`drillsim run --steering areas`),
    # held to the same bounds as the other controllers: the default well was once drilled at
    # 4.1 deg/30 m, steering on the MWD's noise, and stalled on torque at 2,910 m; the
    # bent-motor well at 8.6 deg/30 m, a whole stand slid for 1.4 deg of error, T3 missed by
    # 10.8 m and 1,848 steps over a limit
    s = drilled(name, "auto", "areas")
    assert_on_target(s)
    assert s["limit_violations"] == 0


def test_a_vertical_hole_is_held_vertical_to_a_target_straight_below(tmp_path):
    # 300 m of vertical 8 1/2 in hole from the shoe to a 10 m target straight below, PI
    # steering on the MWD's noisy readings. Below 5 deg the tool's toolface is magnetic: the
    # controller's drop (toolface 180 from the high side), sent unconverted, pushed the bit
    # towards the opposite azimuth and built the hole, which drifted to 5 deg and missed the
    # target by 11.5 m (tortuosity 0.64 deg/30 m)
    data = yaml.safe_load(scenario_yaml("short"))
    data["name"] = "vertical"
    data["well"]["targets"] = [
        {"name": "T1", "tvd": "1500 m", "north": "0 m", "east": "0 m", "radius": "10 m"}
    ]
    data["hole"][-1]["bottom"] = "1600 m"
    data["drill_string"]["components"][-1]["length"] = "1500 m"
    s = run_scenario(load_scenario(data), tmp_path, driller="roadmap", steering="pi").summary
    assert s["td_reached"]
    # a tenth of the target's radius: drilled at 0.07 m. The MWD's 0.1 deg of inclination
    # noise, followed by the PI loop, is the hole's only disturbance at vertical
    assert s["targets"][0]["miss_distance_m"] < 1.0, s["targets"]
    # the hole's extra curvature: 0.06 deg/30 m drilled, against 0.64 before
    assert s["tortuosity_deg_per_30m"] < 0.2


def test_a_bent_motor_lateral_it_cannot_slide_is_drilled_rotating_to_td(tmp_path):
    # a 1,000 m lateral at 1,500 m TVD with a bent motor on 5 in drill pipe alone: sliding,
    # the string's friction holds the weight off the bit, and the string above the curve
    # buckles under any slide. It once slid at 0.07 m/h for 83 simulated hours and stood 24 h
    # at the bottom until declared stalled, its rotating stands held to the slide's buckling
    # limit (1.6 kN, 1 m/h) and 91,906 of its steps counted over it
    data = yaml.safe_load(scenario_yaml("short"))
    data["name"] = "motor-lateral"
    data["well"]["dls_max"] = "6 deg/30m"
    data["well"]["targets"] = [
        {"name": "heel", "tvd": "1500 m", "north": "420 m", "east": "0 m", "radius": "10 m"},
        {"name": "toe", "tvd": "1510 m", "north": "1400 m", "east": "0 m", "radius": "10 m"},
    ]
    data["hole"][-1]["bottom"] = "3000 m"
    bent = yaml.safe_load(scenario_yaml("bent-motor"))
    data["drill_string"]["bha"] = bent["drill_string"]["bha"]
    comps = data["drill_string"]["components"]
    comps[1] = next(c for c in bent["drill_string"]["components"] if c["kind"] == "motor")
    comps[-1]["length"] = "2800 m"
    res = run_scenario(load_scenario(data), tmp_path)
    s = res.summary
    assert s["td_reached"]
    # 24.3 m/h drilled; the stalled run made 5 m/h to 1,835 m
    assert s["average_rop_m_per_h"] > 10.0
    # the steps over a hard limit: 27 of 252,914 (the moments a slide starts or ends), under
    # 0.1 % of the run
    assert s["limit_violations"] < 1e-3 * s["simulated_time_s"]
    from drillsim.store import RunStore

    store = RunStore(tmp_path)
    try:
        said = [e for e in store.events(res.run_id) if e[1] == "slide"]
    finally:
        store.close()
    assert said and all("hung up" in e[2] for e in said)  # each stand it could not slide
    # after three in a row the driller stops trying for four stands: the next slide it tries
    # is at least four stands of new hole on (it tried on every stand, 15 min each, before)
    gave_up = next(k for k, e in enumerate(said) if "in a row" in e[2])
    depths = [float(e[2].split(" at ")[1].split(" m MD")[0]) for e in said]
    stand = load_scenario(data).rig.drawworks.stand_length
    assert depths[gave_up + 1] - depths[gave_up] >= 4 * stand - 1.0  # 1 m: where it hangs up
