import math

import numpy as np
import pytest

from drillsim.dynamics import (
    ConstantSpeed,
    CoulombFriction,
    FreeEnd,
    PISpeedControl,
    SmoothStribeckFriction,
    SoftTorque,
    StribeckFriction,
    natural_frequencies,
    simulate_torsional,
)
from drillsim.dynamics.laws import RPM
from drillsim.dynamics.torsional import simulate_kernel

NO_BIT = CoulombFriction(0.0, 0.0)


def test_compiled_kernel_agrees_with_plain_python(rng):
    n = 6
    J = rng.uniform(1.0, 50.0, n)
    K = np.concatenate([[np.inf], rng.uniform(1e3, 1e4, n - 1)])
    C = rng.uniform(0.0, 5.0, n)
    CS = rng.uniform(0.0, 2.0, n)
    M = np.where(rng.random(n) > 0.5, 300.0, 0.0)
    surf = PISpeedControl(80.0, 500.0, 200.0, 20.0, 2e4).kernel_params()
    bit = StribeckFriction(3e3, 2e3, 20.0).kernel_params()
    args = (J, K, C, CS, M, 0.1, surf, bit, 1e-3, 3000, 10, np.zeros(n), np.zeros(n))
    fast = simulate_kernel(*args)
    slow = simulate_kernel.py_func(*args)
    for a, b in zip(fast[:6], slow[:6], strict=True):
        # same arithmetic in the same order: agreement to rounding
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("top", [5e4, np.inf], ids=["spring-0", "rigid-spring-0"])
@pytest.mark.parametrize("mode", ["constant", "pi", "soft"])
def test_no_contact_loop_agrees_with_the_general_loop(rng, top, mode):
    # Without contact friction the kernel takes a branch-free node loop. A contact torque of
    # 1e-300 N.m on one node sends it down the general loop instead, and there that torque
    # is below the rounding of every term it is added to (C w, the inertia), so both loops
    # must give the same bits.
    n = 7
    J = rng.uniform(1.0, 50.0, n)
    K = np.concatenate([[top], rng.uniform(1e3, 1e4, n - 1)])
    C = rng.uniform(0.5, 5.0, n)
    CS = rng.uniform(0.0, 2.0, n)
    surf = {
        "constant": ConstantSpeed(80.0),
        "pi": PISpeedControl(80.0, 500.0, 200.0, 20.0, 2e4),
        "soft": SoftTorque(80.0, 500.0, 200.0, 20.0, 2e4, 3e3, 2.0),
    }[mode].kernel_params()
    bit = StribeckFriction(3e3, 2e3, 20.0).kernel_params()
    tiny = np.zeros(n)
    tiny[3] = 1e-300
    common = (0.1, surf, bit, 1e-3, 4000, 7, np.zeros(n), np.zeros(n))
    fast = simulate_kernel(J, K, C, CS, np.zeros(n), *common)
    general = simulate_kernel(J, K, C, CS, tiny, *common)
    assert fast[1].std() > 0.0  # the bit moves: the comparison is not of two rests
    for a, b in zip(fast, general, strict=True):
        np.testing.assert_array_equal(a, b)


def test_coulomb_limit_cycle_matches_the_textbook():
    # one inertia on a spring, rigid top drive at W, Coulomb bit: the bit sticks, winds up to
    # T_s, then slides as an undamped oscillator about the kinetic balance, so its peak speed is
    # W + sqrt(W^2 + (T_s - T_k)^2 / (k J)) -- twice W or more
    J, k, ts, tk, rpm = 500.0, 1e3, 8e3, 5e3, 60.0
    r = simulate_torsional(
        [1.0, J],
        [np.inf, k],
        [0.0, 0.0],
        ConstantSpeed(rpm),
        CoulombFriction(ts, tk),
        duration=40.0,
        dt=2e-4,
    )
    w = rpm * RPM
    peak = (w + math.sqrt(w * w + (ts - tk) ** 2 / (k * J))) / RPM
    # dt = 2e-4 s locates the stick and slip events to ~0.01 % of the 4.4 s cycle
    assert r.bit_rpm.max() == pytest.approx(peak, rel=1e-3)
    assert r.bit_rpm.min() == 0.0  # the stuck phase is exact
    assert 0.1 < r.stuck_fraction < 0.5
    assert r.bit_rpm.max() > 2 * rpm


def test_automatic_step_keeps_the_limit_cycle():
    r = simulate_torsional(
        [1.0, 500.0],
        [np.inf, 1e3],
        [0.0, 0.0],
        ConstantSpeed(60.0),
        CoulombFriction(8e3, 5e3),
        duration=40.0,
    )
    peak = (2 * math.pi + math.sqrt((2 * math.pi) ** 2 + 9e6 / 5e5)) / RPM
    # dt = 0.02 / w_min: the events are located within a step, 0.3 % of the cycle
    assert r.bit_rpm.max() == pytest.approx(peak, rel=5e-3)


def stribeck_case(rpm, *, from_rest=False, duration=120.0):
    bit = StribeckFriction(6e3, 4e3, 15.0)
    c, k = 60.0, 2e3
    if from_rest:
        init = {}
    else:
        # steady sliding at the surface speed, disturbed by 1 % in bit speed
        twist = (float(bit.torque(rpm)) + c * rpm * RPM) / k
        init = dict(initial_angles=[0.0, -twist], initial_rpm=[rpm, 1.01 * rpm])
    r = simulate_torsional(
        [1.0, 300.0], [np.inf, k], [0.0, c], ConstantSpeed(rpm), bit, duration=duration, **init
    )
    return r, bit, c


def test_stribeck_threshold_matches_linear_stability():
    from drillsim.dynamics import stick_slip_severity, stribeck_critical_rpm

    bit, c = StribeckFriction(6e3, 4e3, 15.0), 60.0
    wc = stribeck_critical_rpm(bit, c)
    # derived in docs/dynamics.md: W_c = w_s ln((T_s - T_k) / (c w_s)), 45.8 rpm here
    ws = 15.0 * RPM
    assert wc == pytest.approx(ws * math.log(2e3 / (c * ws)) / RPM, rel=1e-12)
    below, _, _ = stribeck_case(0.8 * wc)
    above, _, _ = stribeck_case(1.2 * wc)
    assert stick_slip_severity(below.bit_rpm, 0.8 * wc) > 0.9  # the disturbance grows
    assert stick_slip_severity(above.bit_rpm, 1.2 * wc) < 0.01  # it dies out
    # the bifurcation is subcritical: from rest, the stick-slip cycle still catches the bit
    # somewhat above W_c, and steady rotation is reached from rest only well above it
    rest, _, _ = stribeck_case(1.2 * wc, from_rest=True)
    fast, _, _ = stribeck_case(4.0 * wc, from_rest=True)
    assert stick_slip_severity(rest.bit_rpm, 1.2 * wc) > 0.9
    assert stick_slip_severity(fast.bit_rpm, 4.0 * wc) < 0.01


def test_energy_is_conserved_without_damping():
    rng = np.random.default_rng(5)
    n = 8
    J = rng.uniform(5.0, 20.0, n)
    K = np.concatenate([[np.inf], rng.uniform(2e3, 8e3, n - 1)])
    th0 = np.concatenate([[0.0], rng.normal(0, 0.5, n - 1)])
    r = simulate_torsional(
        J, K, 0.0, ConstantSpeed(0.0), NO_BIT, duration=200.0, initial_angles=th0, sample_dt=None
    )
    w = r.node_rpm * RPM
    th = r.node_angle
    kin = 0.5 * np.sum(J[:, None] * w**2, axis=0)
    pot = 0.5 * np.sum(K[1:, None] * (th[:-1] - th[1:]) ** 2, axis=0)
    e = kin + pot
    periods = 200.0 * natural_frequencies(J, K)[0]
    assert periods > 50
    # leapfrog: bounded energy error of order (w_max dt)^2 / 8 ~ 1e-3, no drift
    assert np.max(np.abs(e / e[0] - 1.0)) < 2e-3
    assert abs(np.mean(e[-100:]) / e[0] - 1.0) < 1e-3


def test_viscous_decay_matches_the_damped_oscillator():
    J, k, c = 10.0, 4e3, 20.0
    r = simulate_torsional(
        [1.0, J],
        [np.inf, k],
        [0.0, c],
        ConstantSpeed(0.0),
        NO_BIT,
        duration=10.0,
        dt=1e-4,
        initial_angles=[0.0, 1.0],
    )
    wn = math.sqrt(k / J)
    z = c / (2 * math.sqrt(k * J))
    wd = wn * math.sqrt(1 - z * z)
    t = r.time
    exact = np.exp(-z * wn * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z) * np.sin(wd * t))
    # second-order scheme at wn dt = 0.002: errors ~1e-5 of the amplitude
    np.testing.assert_allclose(r.node_angle[1], exact, atol=2e-4)


def test_pi_top_drive_reaches_its_setpoint():
    r = simulate_torsional(
        [5.0, 200.0],
        [5e4, 3e3],
        [1.0, 10.0],
        PISpeedControl(90.0, 2e3, 4e3, 50.0, 3e4),
        CoulombFriction(2e3, 2e3),
        duration=60.0,
    )
    # Coulomb with T_s = T_k: no velocity weakening, the loop settles
    assert np.mean(r.top_drive_rpm[-500:]) == pytest.approx(90.0, abs=0.1)
    assert np.mean(r.bit_rpm[-500:]) == pytest.approx(90.0, abs=0.5)


@pytest.mark.parametrize("top", [5e4, np.inf], ids=["spring-0", "rigid-spring-0"])
def test_steady_surface_torque_is_the_sum_of_the_drags(top):
    # A string turning steadily at the set speed W with a free bit: no spring winds any more,
    # and the top drive carries every node's mud drag C_i W and wall contact
    # M_i tanh(W / eps), node 0's included.
    J = np.array([5.0, 20.0, 20.0, 80.0])
    C = np.array([3.0, 6.0, 6.0, 12.0])
    M = np.array([400.0, 150.0, 0.0, 250.0])
    r = simulate_torsional(
        J,
        [top, 2e4, 2e4, 2e4],
        C,
        ConstantSpeed(60.0),
        NO_BIT,
        duration=300.0,
        contact_torque=M,
        contact_speed_rpm=6.0,
    )
    w = 60.0 * RPM
    expected = C.sum() * w + (M * np.tanh(w / (6.0 * RPM))).sum()
    # 300 s is 40 times the slowest decay time J_i / C_i (about 7 s): settled to 1e-6
    assert r.surface_torque[-1] == pytest.approx(expected, rel=1e-6)


def test_smooth_friction_has_no_stuck_phase():
    r = simulate_torsional(
        [1.0, 100.0],
        [np.inf, 1e3],
        [0.0, 5.0],
        ConstantSpeed(60.0),
        SmoothStribeckFriction(3e3, 2e3, 20.0, 1.0),
        duration=10.0,
    )
    assert r.stuck_fraction == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"inertia": [1.0, -2.0]}, "inertia must be in"),
        ({"inertia": [1.0, 0.0]}, "inertia must be in"),
        ({"stiffness": [1e3]}, "one value per spring"),
        ({"stiffness": [1e3, -5.0]}, "stiffness must be in"),
        ({"stiffness": [1e3, np.nan]}, "NaN"),
        ({"damping": [0.0, 1.0, 2.0]}, "one value per node"),
        ({"duration": 0.0}, "duration"),
        ({"surface": "fast"}, "surface must be"),
    ],
)
def test_bad_input(kwargs, message):
    args = {
        "inertia": [1.0, 100.0],
        "stiffness": [1e4, 1e3],
        "damping": [0.0, 0.0],
        "surface": ConstantSpeed(60.0),
        "bit": CoulombFriction(1e3, 8e2),
        "duration": 1.0,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        simulate_torsional(**args)


def test_free_end_needs_a_spring():
    with pytest.raises(ValueError, match="FreeEnd"):
        simulate_torsional([1.0], [np.inf], 0.0, FreeEnd(), NO_BIT, 1.0)


def test_the_step_follows_the_chain_it_is_asked_for():
    # one node on one spring: w = sqrt(k / J); the step is the tighter of 0.1 / w (the
    # highest mode) and 0.02 / w (300 steps a period of the lowest), 2e-4 s at w = 100 rad/s.
    # Asked again, for another chain, and for the first array changed in place, each
    # answer is its own chain's (the bound is kept per chain, never handed to another).
    # rel=1e-12: the round-off of the eigensolver and the square root
    from drillsim.dynamics import stable_time_step

    j, k = np.array([1.0]), np.array([1e4])
    assert stable_time_step(j, k) == pytest.approx(0.02 / 100.0, rel=1e-12)
    assert stable_time_step(j, np.array([4e4])) == pytest.approx(0.02 / 200.0, rel=1e-12)
    k[0] = 1e6
    assert stable_time_step(j, k) == pytest.approx(0.02 / 1000.0, rel=1e-12)
    k[0] = 1e4
    assert stable_time_step(j, k) == pytest.approx(0.02 / 100.0, rel=1e-12)


def _rigid_chain(rng, n=5):
    J = rng.uniform(2.0, 40.0, n)
    K = np.concatenate([[np.inf], rng.uniform(2e3, 2e4, n - 1)])
    return J, K, rng.uniform(0.1, 3.0, n), rng.uniform(0.0, 2.0, n)


def test_points_side_by_side_are_each_the_points_own_run(rng):
    # the grid's lanes: every point's bit speed is bit_speed's, bit for bit, whatever its law
    # (Coulomb, Stribeck, smooth Stribeck) and its step (a steep velocity weakening sets a
    # shorter one, and its points run as a group of their own)
    from drillsim.dynamics import stable_time_step
    from drillsim.dynamics.torsional import bit_speed, bit_speed_lanes, checked_chain

    for n in (2, 5):
        J, K, C, CS = _rigid_chain(rng, n)
        chain = checked_chain(J, K, C, CS)
        laws = [
            CoulombFriction(6e3, 4e3),
            StribeckFriction(9e3, 5e3, 30.0),
            StribeckFriction(9e3, 1e3, 0.5),  # steep: its own, shorter step
            SmoothStribeckFriction(9e3, 5e3, 30.0, 1.0),
        ]
        steps = {stable_time_step(J, K, C, bit=law) for law in laws}
        assert len(steps) >= 2  # the points run in more than one group
        points = [(ConstantSpeed(rpm), law) for law in laws for rpm in (20.0, 60.0, 140.0)]
        got = bit_speed_lanes(chain, [p[0] for p in points], [p[1] for p in points], 6.0, 0.05)
        for (surface, law), speeds in zip(points, got, strict=True):
            assert np.array_equal(speeds, bit_speed(chain, surface, law, 6.0, 0.05))
        assert len({s.tobytes() for s in got}) == len(points)  # each lane a run of its own


def test_the_lanes_take_only_rigidly_driven_chains_at_constant_speed(rng):
    from drillsim.dynamics.torsional import bit_speed_lanes, checked_chain, lanes_apply

    J, K, C, CS = _rigid_chain(rng)
    law = [StribeckFriction(9e3, 5e3, 30.0)]
    assert lanes_apply(checked_chain(J, K, C, CS), [ConstantSpeed(60.0)], law)
    spring = np.concatenate([[5e4], K[1:]])
    others = [
        (checked_chain(J, K, C, CS, contact_torque=50.0), ConstantSpeed(60.0)),  # contact
        (checked_chain(J, spring, C, CS), ConstantSpeed(60.0)),  # a spring above node 0
        (checked_chain(J, K, C, CS), PISpeedControl(60.0, 500.0, 200.0, 20.0, 2e4)),
        (checked_chain(J[:1], K[:1], C[:1], CS[:1]), ConstantSpeed(60.0)),  # one node
    ]
    for chain, surface in others:
        assert not lanes_apply(chain, [surface], law)
        with pytest.raises(ValueError, match="lanes_apply"):
            bit_speed_lanes(chain, [surface], law, 5.0, 0.05)
    with pytest.raises(ValueError, match="duration"):
        bit_speed_lanes(checked_chain(J, K, C, CS), [ConstantSpeed(60.0)], law, 0.0, 0.05)


def test_compiled_lanes_agree_with_plain_python(rng):
    from drillsim.dynamics.torsional import constant_speed_lanes_kernel as kernel

    J, K, C, CS = _rigid_chain(rng, 4)
    w_set = np.array([30.0, 90.0]) * RPM
    bits = np.array([StribeckFriction(9e3, 5e3, 30.0).kernel_params()] * 2)
    args = (J, K, C, CS, w_set, bits, 2e-3, 1500, 10)
    assert np.array_equal(kernel(*args), kernel.py_func(*args))


def test_natural_frequencies_of_two_masses_and_a_copy_each_time():
    # two inertias under two springs, the top one to a fixed end: w^2 are the roots of
    # J1 J2 l^2 - (J1 k2 + J2 (k1 + k2)) l + k1 k2 = 0; the chain asked again (as the
    # simulator and its severity points do) gives the same, whatever was done to the first
    j1, j2, k1, k2 = 3.0, 7.0, 2e4, 5e3
    a, b, c = j1 * j2, -(j1 * k2 + j2 * (k1 + k2)), k1 * k2
    roots = sorted((-b + sg * math.sqrt(b * b - 4 * a * c)) / (2 * a) for sg in (-1, 1))
    expected = np.sqrt(roots) / (2 * math.pi)
    f = natural_frequencies([j1, j2], [k1, k2])
    assert f == pytest.approx(expected, rel=1e-12)  # the eigen-solver's round-off
    f[:] = 0.0
    assert natural_frequencies([j1, j2], [k1, k2]) == pytest.approx(expected, rel=1e-12)
