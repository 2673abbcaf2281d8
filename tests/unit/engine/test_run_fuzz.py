"""Fuzz the run: a scenario the loader takes, however extreme within its ranges, drills on --
the simulator and the automated driller never stop with an exception, and the log holds no
infinity.

Each example takes a built-in well and sets three of its fields to values drawn across their
allowed ranges (log-uniform where they span decades), written with units. The loader may refuse
the combination (a clear error, as ``test_scenario_fuzz`` holds); a scenario it takes is run for
1,500 steps with the automated or the roadmap driller. Found so: a roadmap WOB of 0.5 t, whose
search box reached 0 N and whose stick-slip floor grid then stopped the run, and a bit
aggressive enough that its friction at rest was over the bit-rock law's bound.

Marked slow: 16 runs of 1,500 steps and two of 1,200, about 10 s on one core.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from drillsim.runner import make_runner
from drillsim.scenario import ScenarioError, load_scenario, scenario_yaml
from drillsim.trajectory import UnreachableTargetError

#: (path, low, high, unit, log-uniform): fields of the built-in wells and ranges they take
FIELDS = (
    (("roadmap", 0, "wob"), 0.5, 40.0, "t", True),
    (("roadmap", 0, "rpm"), 0.0, 400.0, "rpm", False),
    (("roadmap", 0, "flow_rate"), 600.0, 4000.0, "L/min", False),
    (("roadmap", 0, "rop_max"), 0.5, 300.0, "m/h", True),
    (("hole", 1, "friction"), 0.0, 1.0, "", False),
    (("formations", 1, "ucs"), 1.0, 250.0, "MPa", True),
    (("formations", 1, "aggressiveness"), 0.05, 5.0, "", True),
    (("formations", 1, "static_friction_ratio"), 1.0, 3.0, "", False),
    (("formations", 1, "whirl_rpm"), 20.0, 400.0, "rpm", True),
    (("bit", "aggressiveness"), 0.05, 5.0, "", True),
    (("bit", "wear_coefficient"), 1e-5, 0.05, "", True),
    (("mud", "density"), 1.05, 1.55, "sg", False),
    (("sensors", "mwd_delay"), 0.0, 600.0, "s", False),
    (("sensors", "survey_interval"), 5.0, 100.0, "m", False),
    (("rig", "top_drive", "max_torque"), 3.0, 120.0, "kN.m", True),
    (("rig", "top_drive", "inertia"), 10.0, 2000.0, "kg*m**2", True),
    (("rig", "drawworks", "max_block_speed"), 0.05, 3.0, "m/s", True),
)


def _mutated(base: str, rng: np.random.Generator) -> tuple[dict, list[str]]:
    data = yaml.safe_load(scenario_yaml(base))
    data["name"] = f"{base}-fuzz"
    said = []
    for k in rng.choice(len(FIELDS), size=3, replace=False):
        path, lo, hi, unit, log = FIELDS[k]
        node = data
        for part in path[:-1]:
            if isinstance(part, int):
                if part >= len(node):
                    break
                node = node[part]
            else:
                node = node.setdefault(part, {})
        else:
            x = math.exp(rng.uniform(math.log(lo), math.log(hi))) if log else rng.uniform(lo, hi)
            node[path[-1]] = f"{x:.4g} {unit}".strip() if unit else round(float(x), 4)
            said.append(f"{'.'.join(map(str, path))} = {node[path[-1]]}")
    return data, said


CASES = [("short", 1000 + i) for i in range(10)] + [("bent-motor", 2000 + i) for i in range(6)]


@pytest.mark.slow
@pytest.mark.parametrize(("base", "seed"), CASES, ids=[f"{b}-{s}" for b, s in CASES])
def test_a_scenario_the_loader_takes_drills_on(base, seed, tmp_path):
    rng = np.random.default_rng(seed)
    data, said = _mutated(base, rng)
    try:
        scenario = load_scenario(copy.deepcopy(data))
        runner = make_runner(scenario, tmp_path, driller=("auto", "roadmap")[seed % 2])
    except (ScenarioError, UnreachableTargetError):
        return  # refused with its reason: the loader's fuzz holds what it says
    with runner:
        runner.start()
        for _ in range(1500):
            frame = runner.step()
            if frame.row is not None:
                inf = [v for v in frame.row if isinstance(v, float) and math.isinf(v)]
                assert not inf, (said, frame.measurements.time)
            if runner.done:
                break
        assert runner.simulator.t > 0.0, said


@pytest.mark.slow
def test_the_runs_that_once_stopped_drill_on(tmp_path):
    # the two scenarios the fuzz found, as examples that always run
    for base, edits in (
        ("short", {("roadmap", 0, "wob"): "0.5 t"}),
        ("bent-motor", {("bit", "aggressiveness"): 2.6}),  # 1.2 x 2.6 x 1.6 = 4.99, under 5
    ):
        data = yaml.safe_load(scenario_yaml(base))
        for (*head, last), value in edits.items():
            node = data
            for part in head:
                node = node[part]
            node[last] = value
        with make_runner(load_scenario(data), tmp_path / base, driller="auto") as runner:
            runner.start()
            while runner.simulator.t < 1200.0:
                runner.step()
            assert runner.simulator.hole_depth > runner.simulator.start_md, base
