"""Speed of the torsional simulator, side by side with scipy's solve_ivp, and of the SSS map.

    python benchmarks/bench_torsional.py

1. A 20-node string (the built-in well's, 19 pipe elements + BHA) for 60 s of simulated time at
   60 rev/min with a smooth velocity-weakening bit (``SmoothStribeckFriction``, so that a
   general ODE solver can integrate the same right-hand side). Reference: solve_ivp DOP853 at
   rtol = atol = 1e-10. Accuracy measure: the largest absolute error of the bit speed over the
   run, sampled every 10 ms [rev/min]. drillsim runs with its automatic step; solve_ivp (RK45,
   the default) is given the loosest rtol of 1e-2, 3e-3, 1e-3, ... 1e-9 that is at least as
   accurate, and both are timed.
2. A 15 x 15 SSS map (WOB x RPM) with 30 s per point: wall time and real-time factor.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from drillsim.dynamics import (
    BitRockFriction,
    ConstantSpeed,
    SmoothStribeckFriction,
    lumped_model,
    sss_map,
)
from drillsim.dynamics.laws import RPM
from drillsim.wells import default_well


def make_rhs(model, rpm, bit):
    """Plain numpy right-hand side of the same chain (node 0 driven at constant speed)."""
    J, k, c, cs = model.inertia, model.stiffness, model.damping, model.structural_damping
    n = J.size
    W = rpm * RPM
    ts, tk = bit.static_torque, bit.kinetic_torque
    ws, we = bit.decay_rpm * RPM, bit.smoothing_rpm * RPM

    def rhs(t, x):
        th = x[:n].copy()
        w = x[n:].copy()
        th[0], w[0] = W * t, W
        T = np.zeros(n + 1)
        T[1:n] = k[1:] * (th[:-1] - th[1:]) + cs[1:] * (w[:-1] - w[1:])
        net = T[:n] - T[1:] - c * w
        net[-1] -= math.tanh(w[-1] / we) * (tk + (ts - tk) * math.exp(-abs(w[-1]) / ws))
        dw = net / J
        dw[0] = 0.0
        dth = w.copy()
        dth[0] = W
        return np.concatenate([dth, dw])

    return rhs, n


def bench_vs_solve_ivp(duration=60.0, rpm=60.0):
    w = default_well()
    model = lumped_model(w.string, w.plan.total_depth, 19)
    bit = SmoothStribeckFriction(7.2e3, 4.3e3, 30.0, 1.0)
    assert model.n_nodes == 20
    rhs, n = make_rhs(model, rpm, bit)
    x0 = np.zeros(2 * n)
    ours = model.simulate(ConstantSpeed(rpm), bit, duration, sample_dt=0.01)
    t_eval = ours.time
    ref = solve_ivp(
        rhs, (0.0, duration), x0, method="DOP853", rtol=1e-10, atol=1e-10, t_eval=t_eval
    )
    ref_bit = ref.y[2 * n - 1] / RPM
    err_ours = float(np.max(np.abs(ours.bit_rpm - ref_bit)))
    t_ours = float("inf")
    for _ in range(20):  # best of 20 runs
        t0 = time.perf_counter()
        model.simulate(ConstantSpeed(rpm), bit, duration, sample_dt=0.01)
        t_ours = min(t_ours, time.perf_counter() - t0)
    chosen = None
    for rtol in (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        sol = solve_ivp(
            rhs, (0.0, duration), x0, method="RK45", rtol=rtol, atol=rtol * 1e-2, t_eval=t_eval
        )
        err = float(np.max(np.abs(sol.y[2 * n - 1] / RPM - ref_bit)))
        if err <= err_ours:
            chosen = (rtol, err)
            break
    if chosen is None:
        raise RuntimeError("solve_ivp did not reach drillsim's accuracy down to rtol 1e-9")
    t_ivp = float("inf")
    for _ in range(3):  # best of 3 runs
        t0 = time.perf_counter()
        solve_ivp(
            rhs,
            (0.0, duration),
            x0,
            method="RK45",
            rtol=chosen[0],
            atol=chosen[0] * 1e-2,
            t_eval=t_eval,
        )
        t_ivp = min(t_ivp, time.perf_counter() - t0)
    print(f"torsional string, {model.n_nodes} nodes, {duration:.0f} s simulated, {rpm:.0f} rpm")
    print(
        f"  drillsim      {t_ours * 1e3:9.2f} ms  max |bit rpm error| {err_ours:.3g} rpm "
        f"(dt {ours.dt * 1e3:.2f} ms)"
    )
    print(
        f"  solve_ivp     {t_ivp * 1e3:9.2f} ms  RK45 rtol {chosen[0]:g}, error {chosen[1]:.3g} rpm"
    )
    print(f"  ratio         {t_ivp / t_ours:9.0f}x   (goal >= 50x)")
    print(f"  real-time     {duration / t_ours:9.0f}x   (goal >= 1,000x on one core)")
    return t_ivp / t_ours, duration / t_ours


def bench_map(n=15, duration=30.0):
    w = default_well()
    model = lumped_model(w.string, w.plan.total_depth, 19)
    wob = np.linspace(25e3, 250e3, n)
    rpm = np.linspace(30.0, 210.0, n)

    def law(x):
        return BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0)

    sss_map(model, wob[:2], rpm[:2], law, duration=1.0)  # compile and warm up
    t0 = time.perf_counter()
    m = sss_map(model, wob, rpm, law, duration=duration)
    wall = time.perf_counter() - t0
    sim = n * n * duration
    print(
        f"SSS map {n} x {n}, {duration:.0f} s per point: {wall:.2f} s wall, "
        f"{sim / wall:,.0f}x real time over the map, safe fraction {m.safe.mean():.2f}"
    )
    return wall, sim / wall


if __name__ == "__main__":
    r, rt = bench_vs_solve_ivp()
    wall, rtf = bench_map()
    print()
    print(
        f"SUMMARY torsional {r:.0f}x solve_ivp, {rt:,.0f}x real time; SSS map {wall:.2f} s "
        f"({rtf:,.0f}x real time)"
    )
