"""The Gymnasium environment: the checker, determinism by seed, a vector env."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import drillsim.gym  # registers drillsim/Drilling-v0
from drillsim.gym import OBSERVATION, DrillingEnv
from drillsim.scenario import load_scenario


def test_registered_and_passes_the_env_checker():
    env = gymnasium.make("drillsim/Drilling-v0", scenario="short", control_interval=30.0)
    assert isinstance(env.unwrapped, DrillingEnv)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (len(OBSERVATION),)
    assert drillsim.gym.register_envs() is None  # registering twice is harmless


def _episode(scenario, seed, actions, steps=10_000):
    env = DrillingEnv(scenario, control_interval=60.0)
    obs, info = env.reset(seed=seed)
    seen = [obs]
    for k in range(steps):
        obs, reward, term, trunc, info = env.step(actions[k % len(actions)])
        seen.append(obs)
        seen.append(np.array([reward], dtype=np.float32))
        if term or trunc:
            break
    return np.concatenate(seen), info


def test_one_seed_gives_the_same_episode_bit_for_bit(short_55m):
    well = load_scenario(short_55m)  # a whole episode to TD, on the 55 m well
    actions = np.random.default_rng(0).uniform(-1, 1, size=(50, 2)).astype(np.float32)
    a, info_a = _episode(well, 7, actions)
    b, _ = _episode(well, 7, actions)
    assert info_a["td_reached"]  # a whole episode: the well drilled to TD
    assert a.tobytes() == b.tobytes()
    # another seed, another episode (the sensors' noise)
    c, _ = _episode(well, 8, actions, steps=20)
    assert a[: c.size].tobytes() != c.tobytes()


def test_actions_map_onto_the_roadmap_window_and_reward_terms_are_reported():
    env = DrillingEnv("short")
    env.reset(seed=1)
    road = env.scenario.roadmap_at(env.scenario.simulation.dt)
    # the short well's roadmap gives no window: a quarter of its WOB to ..., and 1.5 x its RPM
    wob, rpm, flow = env.action_to_setpoints([-1.0, 1.0])
    assert wob == pytest.approx(0.25 * road.wob) and rpm == pytest.approx(1.5 * road.rpm)
    assert flow is None
    _, reward, _, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    assert set(info["reward_terms"]) == {"rop", "stick_slip", "violations", "off_plan"}
    with pytest.raises(ValueError, match="action"):
        env.step([np.nan, 0.0])


@pytest.mark.parametrize("bad", ["x", [None, 0.0], [0.0, "fast"], [np.inf, 0.0], [0.0] * 3])
def test_an_action_that_is_not_two_finite_numbers_is_refused_by_name(bad):
    # numpy's own "could not convert string to float" named neither the action nor its shape
    env = DrillingEnv("short")
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"action must be 2 finite numbers"):
        env.action_to_setpoints(bad)


def test_an_action_outside_the_box_is_clipped_to_its_edge():
    # a Gaussian policy's sample steps over [-1, 1]: the edge of the window, as documented
    env = DrillingEnv("short")
    env.reset(seed=1)
    assert env.action_to_setpoints([5.0, -3.0]) == env.action_to_setpoints([1.0, -1.0])


def test_randomisation_draws_from_the_episode_seed():
    env = DrillingEnv("short", randomize={"ucs_scale": (0.8, 1.2), "friction": (0.2, 0.4)})
    _, i1 = env.reset(seed=3)
    ucs1 = env.scenario.formations[0].ucs
    _, i2 = env.reset(seed=3)
    assert i1["randomized"] == i2["randomized"] and env.scenario.formations[0].ucs == ucs1
    assert 0.2 <= env.scenario.hole[0].friction <= 0.4
    with pytest.raises(ValueError, match="randomisation"):
        env.reset(seed=1, options={"randomize": {"gravity": (1, 2)}})
    with pytest.raises(ValueError, match="control_interval"):
        DrillingEnv("short", control_interval=0.0)


def test_runs_in_an_async_vector_env():
    envs = gymnasium.vector.AsyncVectorEnv(
        [lambda: DrillingEnv("short", control_interval=10.0) for _ in range(2)]
    )
    try:
        obs, _ = envs.reset(seed=[1, 2])
        assert obs.shape == (2, len(OBSERVATION))
        for _ in range(2):
            obs, rewards, _, _, _ = envs.step(envs.action_space.sample())
        assert obs.shape == (2, len(OBSERVATION)) and np.all(np.isfinite(rewards))
    finally:
        envs.close()


def test_a_stalled_rig_truncates_the_episode_rather_than_ending_it_at_a_goal():
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["rig"] = {"pumps": {"max_pressure": "0.2 MPa"}}  # no flow through the RSS: no hole
    data["simulation"] = {"stall_time": "1 h"}
    env = DrillingEnv(load_scenario(data), control_interval=600.0)
    env.reset(seed=1)
    for _ in range(20):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        if terminated or truncated:
            break
    assert truncated and not terminated  # no hole for an hour: not TD
    assert not info["td_reached"]


def _one_kNm_make_up(data):
    data["drill_string"]["components"][-1]["tool_joint_makeup_torque"] = "1 kN.m"


def _one_kNm_roadmap_torque_max(data):
    for entry in data["roadmap"]:
        entry["torque_max"] = "1 kN.m"


@pytest.mark.parametrize("limit", [_one_kNm_make_up, _one_kNm_roadmap_torque_max])
def test_a_torque_over_a_hard_limit_is_a_violation(limit):
    # the string of the short well takes about 2 kN.m to turn off bottom and 5-6 kN.m to
    # drill: pipe made up to 1 kN.m is turned past its make-up whenever it turns (the
    # driller's torque limiter cannot help off bottom), and a roadmap's torque_max of 1 kN.m
    # is passed the same way -- the run counts both (limit_violations), so the env does; the
    # rated pipe without a torque_max is never over
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    limit(data)
    counts = []
    for sc in (load_scenario(data), "short"):
        env = DrillingEnv(sc, control_interval=60.0)
        env.reset(seed=3)
        steps = 0
        for _ in range(30):  # half an hour at the window's middle
            _, _, _, _, info = env.step(np.zeros(2, dtype=np.float32))
            steps += info["violation_steps"]
        counts.append((steps, info["reward_terms"]["violations"]))
    (weak, weak_term), (rated, rated_term) = counts
    assert weak > 600 and weak_term < 0.0  # well over a third of the half hour
    assert rated == 0 and rated_term == 0.0
