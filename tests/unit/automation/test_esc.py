"""Extremum seeking on static maps with a known optimum (seed 7.1-7.2, figures 7.5-7.6)."""

import numpy as np
import pytest

from drillsim.automation import ExtremumSeeker, OperatingWindow

LO = np.array([60e3, 80.0])  # WOB [N], RPM [rev/min]: the search box
HI = np.array([200e3, 200.0])


def seeker(**kw):
    # the scenario defaults: 8 kN and 8 rev/min at 300 s and 200 s periods
    return ExtremumSeeker([8e3, 8.0], [300.0, 200.0], kw.pop("gain", 6e-4), **kw)


def drive(esc, objective, steps, lo=LO, hi=HI, project=None, start=0):
    """Run the loop at 1 Hz; return the estimate after every step."""
    out = np.empty((steps, 2))
    for k in range(steps):
        u = esc.current
        esc.step(objective(u, start + k), 1.0, lo, hi, project)
        out[k] = esc.estimate
    return out


def concave(top):
    """A concave ROP-like map [m/h] with its maximum at ``top`` (WOB [N], RPM)."""
    w0, r0 = top

    def j(u, _k):
        return 60.0 - 40.0 * ((u[0] - w0) / 70e3) ** 2 - 40.0 * ((u[1] - r0) / 60.0) ** 2

    return j


def test_converges_to_an_interior_maximum():
    esc = seeker()
    esc.reset([100e3, 120.0])
    est = drive(esc, concave((150e3, 150.0)), 8000)
    # tolerance: a quarter of the perturbation amplitude, the estimate's residual wander
    assert np.allclose(est[-1], [150e3, 150.0], atol=[2e3, 2.0])
    # and it stays there: the last 2000 s do not drift
    assert np.ptp(est[-2000:, 0]) < 2e3 and np.ptp(est[-2000:, 1]) < 2.0


def test_a_maximum_on_a_limit_is_held_one_amplitude_inside():
    # ROP grows with WOB and RPM (the bit model is bilinear): the optimum is the top corner
    esc = seeker()
    esc.reset([100e3, 120.0])
    est = drive(esc, lambda u, _k: 1e-7 * u[0] * u[1], 6000)
    # the perturbation keeps its room: the estimate sits one amplitude inside the box
    assert est[-1] == pytest.approx(HI - [8e3, 8.0], abs=1e-6)


def test_reconverges_after_a_formation_change():
    esc = seeker()
    esc.reset([100e3, 120.0])
    soft, hard = concave((150e3, 150.0)), concave((110e3, 175.0))

    def j(u, k):
        return soft(u, k) if k < 8000 else 0.7 * hard(u, k)  # the rock changes at 8000 s

    est = drive(esc, j, 16000)
    assert np.allclose(est[7999], [150e3, 150.0], atol=[2e3, 2.0])
    assert np.allclose(est[-1], [110e3, 175.0], atol=[2e3, 2.0])


def first_within(est, target, tol):
    ok = np.all(np.abs(est - target) <= tol, axis=1)
    return int(np.argmax(ok)) if ok.any() else len(est)


def test_warm_start_reaches_the_optimum_sooner():
    top = np.array([150e3, 150.0])
    tol = np.array([3e3, 3.0])
    cold = seeker()
    cold.reset([90e3, 100.0])
    t_cold = first_within(drive(cold, concave(top), 8000), top, tol)
    warm = seeker()
    warm.reset(top + np.array([5e3, -5.0]))  # last run's best, the rock a little different
    t_warm = first_within(drive(warm, concave(top), 8000), top, tol)
    assert t_warm < 0.5 * t_cold < 4000


def test_non_box_constraint_is_respected():
    # stick-slip window: below 120 rev/min no WOB above 100 kN
    w = OperatingWindow()
    w.set_box(*LO, *HI)
    w.set_predicted_floor([60e3, 100e3, 101e3, 200e3], [80.0, 80.0, 160.0, 160.0])
    esc = seeker()
    esc.reset([90e3, 100.0])
    # the unconstrained top (180 kN, 100 rev/min) lies in the forbidden corner
    est = drive(esc, concave((180e3, 100.0)), 8000, project=lambda u: w.project(u, [8e3, 8.0]))
    for u in est[::50]:
        assert u[1] - 8.0 >= w.rpm_floor(u[0] + 8e3) - 1e-6
    assert est[-1][0] < 100e3  # it settled below the WOB where the floor jumps


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(amplitudes=[1.0, 1.0], periods=[100.0, 100.0], gain=1e-3), "differ"),
        (dict(amplitudes=[1.0], periods=[100.0, 50.0], gain=1e-3), "one per input"),
        (dict(amplitudes=[1.0, -1.0], periods=[100.0, 50.0], gain=1e-3), "amplitudes"),
        (dict(amplitudes=[1.0, 1.0], periods=[100.0, 50.0], gain=0.0), "gain"),
    ],
)
def test_bad_configuration_is_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ExtremumSeeker(**kwargs)


def test_a_non_finite_objective_is_refused():
    esc = seeker()
    esc.reset([100e3, 120.0])
    with pytest.raises(ValueError, match="objective must be finite"):
        esc.step(float("nan"), 1.0, LO, HI)


def test_a_box_is_one_bound_per_input_or_one_for_all():
    # a single number bounds every input alike; a list of the wrong length is named
    one = ExtremumSeeker([0.2], [40.0], gain=2e-3)
    one.reset([1.0])
    both = ExtremumSeeker([0.2], [40.0], gain=2e-3)
    both.reset([1.0])
    for _ in range(50):
        assert np.array_equal(one.step(1.0, 1.0, 0.0, 5.0), both.step(1.0, 1.0, [0.0], [5.0]))
    esc = seeker()
    esc.reset([100e3, 120.0])
    with pytest.raises(ValueError, match="lo needs 2 values, got 3"):
        esc.step(1.0, 1.0, [0.0, 0.0, 0.0], HI)


def test_the_compiled_step_in_a_window_is_the_step_through_its_projection(rng):
    # two seekers and two windows alike, one stepped through the window's projection in
    # Python, the other by the compiled step: a moving box, a floor that is predicted
    # again, learned points, and an objective with noise whose top moves
    room = (8e3, 8.0)
    # a fast seeker (five times the scenario's gain), so that it reaches the box's edges
    seekers = [seeker(gain=3e-3), seeker(gain=3e-3)]
    windows = [OperatingWindow(), OperatingWindow()]
    for esc in seekers:
        esc.reset([100e3, 120.0])
    lo, hi = LO.copy(), HI.copy()
    # the top inside the box, then beyond its upper and its lower corner: every clamp acts
    tops = [concave((150e3, 150.0)), concave((260e3, 260.0)), concave((20e3, 40.0))]
    raised = 0
    for k in range(6000):
        top = tops[(k // 1500) % 3]
        if k % 500 == 0:  # the box and the predicted floor move
            lo = LO + rng.uniform(0.0, [20e3, 20.0])
            hi = HI - rng.uniform(0.0, [20e3, 20.0])
            floor = np.sort(rng.uniform(60.0, 220.0, 7))
            floor[-1] = np.inf if rng.random() < 0.5 else floor[-1]
            if k % 1000 == 500:  # and every other time a floor under every speed
                floor = np.full(7, 10.0)
            # the window's box a little wider or narrower than the seeker's: the seeker's
            # own clamps and the window's act in turn
            w_lo = lo + rng.uniform(-15.0, 15.0, 2) * [1e3, 1.0]
            w_hi = hi + rng.uniform(-15.0, 15.0, 2) * [1e3, 1.0]
            for w in windows:
                w.set_box(w_lo[0], w_hi[0], w_lo[1], w_hi[1])
                w.set_predicted_floor(np.linspace(w_lo[0], w_hi[0], 7), floor)
        if k % 1700 == 1299:
            learned = (rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]))
            for w in windows:
                w.learn(*learned)
        j = top(seekers[0].current, k) + rng.normal(0.0, 0.5)
        w0 = windows[0]

        def project(u, w0=w0):
            return w0.project_pair(u[0], u[1], *room)

        if k % 7 == 3:  # the optimiser paused: the estimate is held in the window
            seekers[0].constrain(lo, hi, project)
            seekers[1].constrain_in_window(lo, hi, windows[1], room)
        else:
            py = seekers[0].step(j, 1.0, lo, hi, project)
            compiled = seekers[1].step_in_window(j, 1.0, lo, hi, windows[1], room)
            assert np.array_equal(py, compiled), k
        for name in ("estimate", "xi", "gradient"):
            assert np.array_equal(getattr(seekers[0], name), getattr(seekers[1], name)), k
        assert seekers[0].t == seekers[1].t
        est = seekers[1].estimate
        raised += bool(est[1] == windows[1].rpm_floor(est[0] + room[0]) + room[1])
    # the floor binds: at many steps the projection raised the RPM onto it
    assert raised > 100


def test_the_compiled_step_refuses_what_the_step_refuses():
    esc = seeker()
    esc.reset([100e3, 120.0])
    window = OperatingWindow()
    with pytest.raises(ValueError, match="objective must be finite"):
        esc.step_in_window(float("inf"), 1.0, LO, HI, window, (8e3, 8.0))
    one = ExtremumSeeker([0.2], [40.0], gain=2e-3)
    with pytest.raises(ValueError, match="2 inputs, this one has 1"):
        one.step_in_window(1.0, 1.0, 0.0, 5.0, window, (0.2, 0.0))
    with pytest.raises(ValueError, match="2 inputs, this one has 1"):
        one.constrain_in_window(0.0, 5.0, window, (0.2, 0.0))
