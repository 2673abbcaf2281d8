"""A Gymnasium environment: a policy drills a well, the rig runs underneath.

``gymnasium.make("drillsim/Drilling-v0", scenario="short")`` (registered through the
package's ``gymnasium.envs`` entry point, or by importing this module). Each step of the
environment is a control interval (``control_interval``, 10 s of simulated time by default):
the policy's WOB and RPM (and, optionally, flow) are held while the automated driller's lower
layers -- the autodriller's block control and limiters, the rate limits, the hard WOB limit,
steering to the plan, the rig crew's connections and surveys -- run the simulator at its own
step (:meth:`drillsim.automation.AutoDriller.command`). The optimiser is replaced by the policy;
the mitigation protocols are off unless ``mitigation=True``.

Observation (``Box``, float32, in this order; SI, rev/min):

======  ==========================  ======================  ====================
index   name                        unit                    bounds
======  ==========================  ======================  ====================
0       hole_depth                  m                       [0, 20000]
1       bit_depth                   m                       [-100, 20000]
2       wob (surface reading)       N                       [-1e6, 1e7]
3       surface_rpm                 rev/min                 [-100, 1000]
4       surface_torque              N.m                     [-1e5, 1e6]
5       spp                         Pa                      [-1e7, 1e9]
6       flow_in                     m^3/s                   [-1, 1]
7       rop                         m/s                     [0, 1]
8       hookload                    N                       [-1e7, 1e8]
9       mwd_bit_rpm (0 if none)     rev/min                 [-100, 3000]
10      rig_state                   code (RigState)         [0, 20]
11      depth_to_td                 m                       [-100, 20000]
12      wob_lo, 13 wob_hi           N (the window now)      [0, 1e7]
14      rpm_lo, 15 rpm_hi           rev/min                 [0, 1000]
======  ==========================  ======================  ====================

Action (``Box(-1, 1)``): ``a[0]`` maps the roadmap window's WOB at the hole depth linearly,
``wob = wob_lo + (a + 1) / 2 (wob_hi - wob_lo)`` (``wob_min``/``wob_max``, the buckling WOB of
the planned hole capping the top); ``a[1]`` the RPM the same way over ``rpm_min``/``rpm_max``;
with ``control_flow`` ``a[2]`` the flow over 60-100 % of the roadmap's, capped at the pumps.
A value outside [-1, 1] is clipped to it (a policy's exploration noise can step over the box);
a NaN, an infinity, a wrong length or something that is not a number is refused.

Reward: ``rop_weight ROP / ROP_ref`` (``ROP_ref`` 30 m/h) or, with ``objective="rop_mse"``, the
ROP over the MSE relative to the episode's first reading, less ``sss_weight`` times the mean
stick-slip severity of the interval (truth), less ``violation_weight`` per second over a hard
limit, the run's own check of ``limit_violations``
(:meth:`drillsim.engine.Simulator.over_limit`: the WOB over the buckling WOB or the
roadmap's ``wob_max``, the torque over the drive's rating, the tool joints' make-up torque or
the roadmap's ``torque_max``), less ``plan_weight`` times the distance of the bit from the
plan [per 10 m]. Each term is reported in ``info``. ``terminated`` at TD (or the hole or
string end); ``truncated`` when the simulated time passes ``max_episode_time``, or when under
0.5 m of new hole is drilled in the scenario's ``simulation.stall_time``.

``reset(seed=...)`` gives the same episode for the same seed, bit for bit: the seed is the
simulation's random seed. Scenario randomisation through ``options`` (or ``randomize`` at make
time): ``{"ucs_scale": (lo, hi), "friction": (lo, hi), "walk_scale": (lo, hi),
"noise_scale": (lo, hi)}`` draws a factor from each range with the episode's seed.
"""

from __future__ import annotations

import math
from typing import ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces

from drillsim.automation import AutoDriller
from drillsim.engine import Simulator
from drillsim.indicators import mse_unchecked
from drillsim.interface import RigState
from drillsim.scenario import assemble, load_scenario

__all__ = ["OBSERVATION", "DrillingEnv", "register_envs"]

#: Observation channels: (name, unit, low, high).
OBSERVATION = (
    ("hole_depth", "m", 0.0, 20000.0),
    ("bit_depth", "m", -100.0, 20000.0),
    ("wob", "N", -1e6, 1e7),
    ("surface_rpm", "rev/min", -100.0, 1000.0),
    ("surface_torque", "N.m", -1e5, 1e6),
    ("spp", "Pa", -1e7, 1e9),
    ("flow_in", "m^3/s", -1.0, 1.0),
    ("rop", "m/s", 0.0, 1.0),
    ("hookload", "N", -1e7, 1e8),
    ("mwd_bit_rpm", "rev/min", -100.0, 3000.0),
    ("rig_state", "code", 0.0, 20.0),
    ("depth_to_td", "m", -100.0, 20000.0),
    ("wob_lo", "N", 0.0, 1e7),
    ("wob_hi", "N", 0.0, 1e7),
    ("rpm_lo", "rev/min", 0.0, 1000.0),
    ("rpm_hi", "rev/min", 0.0, 1000.0),
)
_ROP_REF = 30.0 / 3600.0  # [m/s]
_RANDOM_KEYS = ("ucs_scale", "friction", "walk_scale", "noise_scale")


class DrillingEnv(gymnasium.Env):
    """Drill a scenario's well with a policy's WOB and RPM (see the module).

    Parameters
    ----------
    scenario : str or Scenario
        A built-in name, a file or a validated scenario (default ``"short"``).
    control_interval : float
        Simulated seconds per environment step, >= the simulator's step.
    objective : {"rop", "rop_mse"}
    rop_weight, sss_weight, violation_weight, plan_weight : float
        Reward weights (see the module), >= 0.
    max_episode_time : float, optional
        Simulated seconds to truncation (default: the scenario's ``max_time``).
    control_flow : bool
        A third action for the flow rate.
    mitigation : bool
        Let the automated driller's mitigation protocols act under the policy.
    randomize : dict, optional
        Default randomisation ranges (see the module), overridden by ``reset``'s options.
    """

    metadata: ClassVar[dict] = {"render_modes": []}

    def __init__(
        self,
        scenario="short",
        control_interval: float = 10.0,
        objective: str = "rop",
        rop_weight: float = 1.0,
        sss_weight: float = 0.5,
        violation_weight: float = 0.1,
        plan_weight: float = 0.1,
        max_episode_time: float | None = None,
        control_flow: bool = False,
        mitigation: bool = False,
        randomize: dict | None = None,
    ):
        self.base = load_scenario(scenario)
        if objective not in ("rop", "rop_mse"):
            raise ValueError(f"objective must be 'rop' or 'rop_mse', got {objective!r}")
        dt = self.base.simulation.dt
        if not (math.isfinite(control_interval) and dt <= control_interval <= 3600.0):
            raise ValueError(
                f"control_interval must be in [{dt:g}, 3600] s (the simulator's step up to an "
                f"hour), got {control_interval!r}"
            )
        for name, w in (
            ("rop_weight", rop_weight),
            ("sss_weight", sss_weight),
            ("violation_weight", violation_weight),
            ("plan_weight", plan_weight),
        ):
            if not (math.isfinite(w) and w >= 0.0):
                raise ValueError(f"{name} must be >= 0, got {w!r}")
        self.control_interval = float(control_interval)
        self.objective = objective
        self.weights = (rop_weight, sss_weight, violation_weight, plan_weight)
        self.max_episode_time = (
            float(max_episode_time)
            if max_episode_time is not None
            else float(self.base.simulation.max_time)
        )
        self.control_flow = bool(control_flow)
        self.mitigation = bool(mitigation)
        self.randomize = self._check_ranges(randomize or {})
        lo = np.array([c[2] for c in OBSERVATION], dtype=np.float32)
        hi = np.array([c[3] for c in OBSERVATION], dtype=np.float32)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float32)
        n = 3 if self.control_flow else 2
        self.action_space = spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float32)
        self._sim = None

    # -- set-up ----------------------------------------------------------------------------------
    @staticmethod
    def _check_ranges(ranges: dict) -> dict:
        out = {}
        for key, r in ranges.items():
            if key not in _RANDOM_KEYS:
                raise ValueError(f"unknown randomisation {key!r}; known: {', '.join(_RANDOM_KEYS)}")
            lo, hi = (float(x) for x in r)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo <= hi):
                raise ValueError(
                    f"randomize[{key!r}] must be (lo, hi) with 0 < lo <= hi, got {r!r}"
                )
            out[key] = (lo, hi)
        return out

    def _episode_scenario(self, seed: int, ranges: dict):
        sc = self.base
        rng = np.random.default_rng(seed)
        draw = {k: float(rng.uniform(*r)) for k, r in sorted(ranges.items())}
        data = sc.model_dump()
        data["simulation"]["seed"] = int(seed)
        if "ucs_scale" in draw:
            for f in data["formations"]:
                f["ucs"] = min(f["ucs"] * draw["ucs_scale"], 400e6)
        if "walk_scale" in draw:
            for f in data["formations"]:
                f["walk_rate"] = max(min(f["walk_rate"] * draw["walk_scale"], 5.0), -5.0)
        if "friction" in draw:
            for h in data["hole"]:
                h["friction"] = draw["friction"]
        if "noise_scale" in draw:
            for spec in data["sensors"].values():
                if isinstance(spec, dict) and "noise" in spec:
                    spec["noise"] = spec["noise"] * draw["noise_scale"]
            for key in ("inc_noise", "azi_noise"):
                if key in data["sensors"]:
                    data["sensors"][key] *= draw["noise_scale"]
        return load_scenario(data), draw

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at the casing shoe; ``(observation, info)``."""
        super().reset(seed=seed)
        ranges = dict(self.randomize)
        ranges.update(self._check_ranges((options or {}).get("randomize", {})))
        if seed is None:
            seed = int(self.np_random.integers(0, 2**31 - 1))
        sc, draw = self._episode_scenario(int(seed), ranges)
        self.scenario = sc
        well = assemble(sc)
        self._sim = Simulator(sc, well=well)
        self._ctl = AutoDriller(sc, mitigation=self.mitigation, optimise=False, well=well)
        self._m = self._sim.reset()
        self._ctl.reset(self._m)
        self._mse_ref = None
        self._plan = well.plan.survey
        self._bit_diameter = well.bit_diameter
        info = {"seed": int(seed), "randomized": draw, "simulated_time_s": 0.0}
        return self._observe(), info

    # -- the step --------------------------------------------------------------------------------
    def _window(self, md: float):
        road = self.scenario.roadmap_at(md)
        wob_hi = road.wob_max if road.wob_max is not None else 2.0 * road.wob
        wob_lo = road.wob_min if road.wob_min is not None else 0.25 * road.wob
        rpm_hi = road.rpm_max if road.rpm_max is not None else 1.5 * road.rpm
        rpm_lo = road.rpm_min if road.rpm_min is not None else 0.5 * road.rpm
        if self._sim is not None:
            wob_hi = min(wob_hi, max(self._sim.max_wob, wob_lo))
        return wob_lo, wob_hi, rpm_lo, rpm_hi, road.flow_rate

    def action_to_setpoints(self, action) -> tuple[float, float, float | None]:
        """The WOB [N], RPM [rev/min] and flow [m^3/s] (None: the roadmap's) an action means now."""
        n = self.action_space.shape[0]
        why = f"action must be {n} finite numbers (outside [-1, 1] clipped to it), got {action!r}"
        try:
            a = np.asarray(action, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(why) from None
        if a.size != n or not np.all(np.isfinite(a)):
            raise ValueError(why)
        a = np.clip(a, -1.0, 1.0)
        wob_lo, wob_hi, rpm_lo, rpm_hi, q = self._window(self._m.hole_depth)
        wob = wob_lo + 0.5 * (a[0] + 1.0) * (wob_hi - wob_lo)
        rpm = rpm_lo + 0.5 * (a[1] + 1.0) * (rpm_hi - rpm_lo)
        flow = None
        if self.control_flow:
            flow = min((0.6 + 0.2 * (a[2] + 1.0)) * q, self.scenario.rig.pumps.max_flow)
        return float(wob), float(rpm), flow

    def step(self, action):
        """Hold the action for one control interval; ``(obs, reward, terminated, truncated,
        info)``."""
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        wob, rpm, flow = self.action_to_setpoints(action)
        self._ctl.command(wob, rpm, flow)
        sim, ctl = self._sim, self._ctl
        m = self._m
        t_end = m.time + self.control_interval
        depth0 = m.hole_depth
        sss_sum, n, violations, mse_sum, mse_n = 0.0, 0, 0, 0.0, 0
        while m.time < t_end - 1e-9 and not m.done:
            m = sim.step(ctl.step(m))
            tr = sim.truth
            n += 1
            sss_sum += tr["sss"]
            if sim.over_limit():  # the run's own check (limit_violations)
                violations += 1
            if m.rig_state == RigState.ROTATING and sim.rop > 0 and tr["bit_rpm_mean"] > 0:
                mse_sum += mse_unchecked(
                    tr["wob"], tr["bit_rpm_mean"], tr["tob"], sim.rop, self._bit_diameter
                )
                mse_n += 1
        self._m = m
        elapsed = max(n * sim.dt, 1e-9)
        rop = (m.hole_depth - depth0) / elapsed
        w_rop, w_sss, w_vio, w_plan = self.weights
        if self.objective == "rop":
            perf = rop / _ROP_REF
        else:
            mse = mse_sum / mse_n if mse_n else math.nan
            if self._mse_ref is None and math.isfinite(mse) and mse > 0:
                self._mse_ref = mse
            perf = (rop / _ROP_REF) / (mse / self._mse_ref) if (mse_n and self._mse_ref) else 0.0
        off_plan = self._off_plan(m)
        terms = {
            "rop": w_rop * perf,
            "stick_slip": -w_sss * (sss_sum / max(n, 1)),
            "violations": -w_vio * violations * sim.dt,
            "off_plan": -w_plan * off_plan / 10.0,
        }
        reward = float(sum(terms.values()))
        # a stalled run (simulation.stall_time) ends for want of progress, not at a goal
        terminated = bool(m.done and not sim.stalled and m.time < self.max_episode_time)
        truncated = bool(not terminated and (m.time >= self.max_episode_time or sim.stalled))
        info = {
            "reward_terms": terms,
            "rop_m_per_s": rop,
            "wob_setpoint_N": wob,
            "rpm_setpoint": rpm,
            "flow_setpoint_m3_per_s": flow,
            "off_plan_m": off_plan,
            "violation_steps": violations,
            "simulated_time_s": m.time,
            "td_reached": bool(m.hole_depth >= sim.total_depth - 1e-6),
        }
        return self._observe(), reward, terminated, truncated, info

    def _off_plan(self, m) -> float:
        """Distance of the bit from the planned path at its depth [m] (truth)."""
        sim = self._sim
        md = min(max(sim.hole_depth, float(self._plan.md[0])), float(self._plan.md[-1]))
        p = self._plan.interpolate([md])
        plan = np.array([p.north[0], p.east[0], p.tvd[0]])
        return float(np.linalg.norm(sim.hole.position - plan))

    def _observe(self) -> np.ndarray:
        m = self._m
        wob_lo, wob_hi, rpm_lo, rpm_hi, _ = self._window(m.hole_depth)
        bit_rpm = m.mwd_bit_rpm if math.isfinite(m.mwd_bit_rpm) else 0.0
        values = [
            m.hole_depth,
            m.bit_depth,
            m.wob,
            m.surface_rpm,
            m.surface_torque,
            m.spp,
            m.flow_in,
            m.rop,
            m.hookload,
            bit_rpm,
            float(int(m.rig_state)),
            self._sim.total_depth - m.hole_depth,
            wob_lo,
            wob_hi,
            rpm_lo,
            rpm_hi,
        ]
        obs = np.nan_to_num(np.array(values, dtype=np.float64), nan=0.0)
        return np.clip(obs, self.observation_space.low, self.observation_space.high).astype(
            np.float32
        )


def register_envs() -> None:
    """Register ``drillsim/Drilling-v0`` with Gymnasium (the package's entry point)."""
    if "drillsim/Drilling-v0" not in gymnasium.registry:
        gymnasium.register(id="drillsim/Drilling-v0", entry_point="drillsim.gym:DrillingEnv")


register_envs()
