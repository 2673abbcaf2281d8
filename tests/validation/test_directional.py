"""Directional control on the built-in scenarios: every target hit, nominal and disturbed.

Each case drills a full 3,300 m well (about a minute of wall time each).
"""

import pytest
import yaml

from drillsim.engine import run_scenario
from drillsim.scenario import load_scenario, scenario_yaml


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


@pytest.mark.parametrize("name", ["default", "bent-motor"])
def test_every_target_within_3_m(tmp_path, name):
    s = run_scenario(name, tmp_path).summary
    assert s["td_reached"]
    # the requirement with the default noise: closest approach to each centre <= 3 m
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 3.0, s["targets"]
    assert 0.0 < s["tortuosity_deg_per_30m"] < 3.0


@pytest.mark.parametrize("name", ["default", "bent-motor"])
def test_doubled_walk_and_noise_still_within_10_m(tmp_path, name):
    s = run_scenario(disturbed(name), tmp_path).summary
    assert s["td_reached"]
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 10.0, s["targets"]


def test_pursuit_steering_hits_the_targets(tmp_path):
    s = run_scenario("default", tmp_path, steering="pursuit").summary
    assert max(t["miss_distance_m"] for t in s["targets"]) <= 3.0, s["targets"]
