import numpy as np
import pytest

from drillsim.dynamics import (
    BitRockFriction,
    ConstantSpeed,
    PISpeedControl,
    SoftTorque,
    lumped_model,
    point_severity,
    severity_grid,
    sss_map,
    stick_slip_severity,
    stick_slip_spectral_energy,
    two_dof_model,
)
from drillsim.wells import default_well


def test_severity_of_known_traces():
    t = np.linspace(0, 60, 6001)
    steady = np.full_like(t, 100.0)
    assert stick_slip_severity(steady, 100.0) == 0.0
    full = 100.0 * (1 - np.cos(2 * np.pi * 0.2 * t))  # 0 to 200: full stick-slip
    assert stick_slip_severity(full, 100.0) == pytest.approx(1.0, abs=1e-3)
    # the transient before `settle` is ignored
    spiky = steady.copy()
    spiky[10] = 900.0
    assert stick_slip_severity(spiky, 100.0) == 0.0


def test_spectral_energy_of_a_sinusoid():
    dt = 0.01
    t = np.arange(0, 200, dt)
    b = 120.0 + 30.0 * np.sin(2 * np.pi * 0.5 * t)
    # a sinusoid of amplitude A carries variance A^2 / 2 = 450 rpm^2; Welch leakage <= 2 %
    assert stick_slip_spectral_energy(b, dt) == pytest.approx(450.0, rel=0.02)
    # outside the band, nothing
    slow = 120.0 + 30.0 * np.sin(2 * np.pi * 0.02 * t)
    assert stick_slip_spectral_energy(slow, dt) < 0.05 * 450.0


def test_bad_severity_input():
    with pytest.raises(ValueError, match="surface_rpm"):
        stick_slip_severity([1.0, 2.0], 0.0)
    with pytest.raises(ValueError, match="band"):
        stick_slip_spectral_energy(np.ones(100), 0.01, band=(5.0, 1.0))


def well_model():
    w = default_well()
    return w, lumped_model(w.string, w.plan.total_depth, 19)


def test_sss_map_window_and_nearest_safe_point():
    w, model = well_model()
    wob = np.array([50e3, 150e3, 250e3])
    rpm = np.array([40.0, 120.0, 200.0])
    m = sss_map(
        model, wob, rpm, lambda x: BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0), duration=30.0
    )
    # stick-slip where the field finds it: low RPM and high WOB; smooth at high RPM, low WOB
    assert m.severity[2, 0] > 1.0 and m.severity[0, 2] < 0.1
    assert m.severity[2, 0] > m.severity[0, 0] and m.severity[2, 0] > m.severity[2, 2]
    sw, sr = m.nearest_safe(250e3, 40.0)
    assert m.safe[list(wob).index(sw), list(rpm).index(sr)]
    assert m.threshold == 0.5


def simulated_severity(model, law, rpm):
    """A point's severity by its definition (point_severity's docstring), simulated here: 30 s
    sampled every 0.05 s, the settled second half, at least 1 for a stalled bit."""
    res = model.simulate(ConstantSpeed(rpm), law, 30.0, sample_dt=0.05)
    sev = stick_slip_severity(res.bit_rpm, rpm, 0.5)
    settled = res.bit_rpm[res.bit_rpm.size // 2 :]
    return max(sev, 1.0) if settled.mean() < 0.5 * rpm else sev


def test_the_threaded_grid_is_the_serial_points_exactly():
    # threads change where each point runs, never its arithmetic: bit-for-bit equal
    w, model = well_model()
    laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in (60e3, 220e3)]
    rpm = np.array([50.0, 90.0, 160.0])
    grid = severity_grid(model, laws, rpm, workers=2)
    serial = [[simulated_severity(model, law, r) for r in rpm] for law in laws]
    assert grid.shape == (2, 3)
    assert np.array_equal(grid, np.array(serial))
    assert grid.max() > grid.min()  # a grid that spans smooth and stick-slip points


def test_grids_asked_from_several_threads_at_once_are_each_the_serial_points():
    # the pool is the process's, shared by whoever asks: four threads asking at once (a
    # sweep's runs in one worker) each get their own points, none lost or swapped
    import threading

    w, model = well_model()
    rpm = np.array([50.0, 160.0])
    wobs = [(61e3, 221e3), (62e3, 222e3), (63e3, 223e3), (64e3, 224e3)]  # new points each
    grids = {}

    def ask(k):
        laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in wobs[k]]
        grids[k] = severity_grid(model, laws, rpm, workers=2)

    threads = [threading.Thread(target=ask, args=(k,)) for k in range(len(wobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120.0)
    assert sorted(grids) == list(range(len(wobs)))
    for k, pair in enumerate(wobs):
        laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in pair]
        serial = [[simulated_severity(model, law, r) for r in rpm] for law in laws]
        assert np.array_equal(grids[k], np.array(serial))


def _grid_in_child(queue):
    w, model = well_model()
    laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in (71e3, 231e3)]
    queue.put(severity_grid(model, laws, np.array([50.0, 160.0]), workers=2).tolist())


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # 3.12+: fork of a threaded process
def test_a_forked_child_computes_its_grid_after_the_parent_made_its_pool():
    # threads do not survive a fork: a child that used the parent's pool would wait forever
    import multiprocessing

    w, model = well_model()
    laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in (70e3, 230e3)]
    severity_grid(model, laws, np.array([50.0, 160.0]), workers=2)  # the parent's pool
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_grid_in_child, args=(queue,))
    child.start()
    child.join(timeout=60.0)  # a point takes milliseconds; a hung child never returns
    if child.is_alive():
        child.kill()
    assert child.exitcode == 0
    laws = [BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0) for x in (71e3, 231e3)]
    serial = [[simulated_severity(model, law, r) for r in (50.0, 160.0)] for law in laws]
    assert queue.get(timeout=5.0) == serial


def test_a_point_asked_again_is_the_point_simulated_before(monkeypatch):
    # once per process: the same chain, laws and speed give the severity simulated the first
    # time, without simulating again; a chain or a law that differs in any value is its own
    import drillsim.dynamics.torsional as torsional

    w, model = well_model()
    law = BitRockFriction(140e3, w.bit_diameter, 1.0, 0.6, 30.0)
    calls = []
    kernel = torsional.simulate_kernel

    def counting(*args):  # every simulation runs the integrator's kernel once
        calls.append(1)
        return kernel(*args)

    monkeypatch.setattr(torsional, "simulate_kernel", counting)

    def chain(stiffness):
        return type(model)(
            model.inertia, stiffness, model.damping, model.structural_damping, model.depth
        )

    def point(stiffness, bit):
        """point_severity, and how many simulations it ran."""
        n = len(calls)
        sev = point_severity(chain(stiffness), ConstantSpeed(70.0), bit, 70.0)
        return sev, len(calls) - n

    def by_definition(stiffness, bit):
        return simulated_severity(chain(stiffness), bit, 70.0)

    stiff = model.stiffness * 1.000123  # a chain no other test asks for
    first, ran = point(stiff, law)
    assert (first, ran) == (by_definition(stiff, law), 1)
    assert point(stiff.copy(), law) == (first, 0)  # not simulated again
    soft = stiff * 0.5  # another chain: simulated, its own severity
    assert point(soft, law) == (by_definition(soft, law), 1)
    harder = BitRockFriction(140e3, w.bit_diameter, 1.3, 0.6, 30.0)  # another law
    assert point(stiff, harder) == (by_definition(stiff, harder), 1)


def test_points_on_one_chain_are_the_chains_own_simulations():
    # the points of a depth share one checked chain; each is still the severity its own
    # simulate_torsional gives: a contact torque given per call, a compliant top drive under
    # soft torque (the case of test_soft_torque_mitigates_stick_slip)
    w, model = well_model()
    pipe = w.string.components[-1]
    z = pipe.polar_moment * np.sqrt(pipe.material.shear_modulus * pipe.material.density)
    compliant = type(model)(
        np.concatenate([[model.inertia[0] + 1.0], model.inertia[1:]]),
        np.concatenate([[5e5], model.stiffness[1:]]),
        model.damping,
        model.structural_damping,
        model.depth,
    )
    contact = np.linspace(0.0, 400.0, model.n_nodes)
    law = BitRockFriction(200e3, w.bit_diameter, 1.0, 0.6, 30.0)
    cases = [
        (model, ConstantSpeed(60.0), {}),
        (model, ConstantSpeed(60.0), {"contact_torque": contact}),  # the same chain's bytes
        (compliant, PISpeedControl(80.0, 5e4, 5e4, 200.0, 6e4), {}),
        (compliant, SoftTorque(80.0, 5e4, 5e4, 200.0, 6e4, z), {}),
    ]
    got = []
    for chain, surface, extra in cases:
        rpm = surface.rpm
        res = chain.simulate(surface, law, 30.0, sample_dt=0.05, **extra)
        sev = stick_slip_severity(res.bit_rpm, rpm, 0.5)
        if res.bit_rpm[res.bit_rpm.size // 2 :].mean() < 0.5 * rpm:
            sev = max(sev, 1.0)
        got.append(point_severity(chain, surface, law, rpm, **extra))
        assert got[-1] == sev
    assert len(set(got)) == len(got)  # four points that differ: each case was its own


def test_soft_torque_mitigates_stick_slip():
    w, model = well_model()
    bit = BitRockFriction(200e3, w.bit_diameter, 1.0, 0.6, 30.0)
    # the same string with a compliant top drive (spring 0) under PI, then soft torque
    stiff_td = dict(
        inertia=np.concatenate([[model.inertia[0] + 1.0], model.inertia[1:]]),
        stiffness=np.concatenate([[5e5], model.stiffness[1:]]),
    )
    from drillsim.dynamics import simulate_torsional

    pipe = w.string.components[-1]
    # the drill pipe's characteristic torsional impedance I_p sqrt(G rho), ~300 N.m.s/rad
    z = pipe.polar_moment * np.sqrt(pipe.material.shear_modulus * pipe.material.density)
    pi = simulate_torsional(
        stiff_td["inertia"],
        stiff_td["stiffness"],
        model.damping,
        PISpeedControl(80.0, 5e4, 5e4, 200.0, 6e4),
        bit,
        90.0,
        structural_damping=model.structural_damping,
    )
    soft = simulate_torsional(
        stiff_td["inertia"],
        stiff_td["stiffness"],
        model.damping,
        SoftTorque(80.0, 5e4, 5e4, 200.0, 6e4, z),
        bit,
        90.0,
        structural_damping=model.structural_damping,
    )
    s_pi = stick_slip_severity(pi.bit_rpm, 80.0)
    s_soft = stick_slip_severity(soft.bit_rpm, 80.0)
    assert s_pi > 0.8
    # an impedance-matched top drive absorbs the torsional wave: stick-slip is gone
    assert s_soft < 0.1


def test_seed_two_dof_gives_stick_slip_like_figure_3_5():
    w = default_well()
    m = two_dof_model(w.string, w.plan.total_depth)
    # the seed's structure: rigid surface connection, k = G I / L, Cs = 2 xi sqrt(k J1)
    assert np.isinf(m.stiffness[0])
    assert m.structural_damping[1] == pytest.approx(
        2 * 0.02 * np.sqrt(m.stiffness[1] * m.inertia[0])
    )
    r = m.simulate(
        ConstantSpeed(60.0), BitRockFriction(100e3, w.bit_diameter, 1.0, 0.6, 30.0), 60.0
    )
    # figure 3.5: the bit stops, then overshoots to well above the surface speed, periodically
    late = r.bit_rpm[r.time > 20.0]
    assert late.min() == 0.0 and late.max() > 1.5 * 60.0
    assert r.surface_torque.max() > 0


def test_models_need_a_positive_element_count():
    w = default_well()
    with pytest.raises(ValueError, match="n_elements"):
        lumped_model(w.string, 3000.0, 0)
    assert ConstantSpeed(60.0).rpm == 60.0


def test_contact_torque_from_torque_and_drag():
    from drillsim.mechanics import StringModel

    w, model = well_model()
    td = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density).loads(
        w.plan.total_depth, "rotating"
    )
    m = model.with_contact(td)
    # the nodes carry, in sum, the soft-string off-bottom torque
    assert m.contact_torque.sum() == pytest.approx(td.surface_torque, rel=1e-9)
    # rotating against the wall at constant speed, the surface torque carries that friction
    r = m.simulate(ConstantSpeed(100.0), BitRockFriction(1.0, w.bit_diameter, 0.0, 0.0, 1.0), 30.0)
    viscous = float(np.sum(model.damping)) * 100.0 * 2 * np.pi / 60
    # settled: contact + mud damping, within the smoothing of the contacts (1 rpm of 100)
    assert np.mean(r.surface_torque[-200:]) == pytest.approx(td.surface_torque + viscous, rel=0.02)


def test_a_stalled_bit_is_severe_though_it_does_not_oscillate():
    # a bit held by its static friction never turns: its speed is a flat zero, whose
    # (max - min) / 2 W is 0, yet nothing is drilled smoothly -- the point counts as severe
    from drillsim.dynamics import CoulombFriction, lumped_model, point_severity

    model = lumped_model(default_well().string, 2000.0, 6)
    stuck = point_severity(model, ConstantSpeed(5.0), CoulombFriction(1e6, 1e6), 5.0)
    free = point_severity(model, ConstantSpeed(60.0), CoulombFriction(0.0, 0.0), 60.0)
    assert stuck >= 1.0
    # a frictionless bit turns steadily: only the start-up transient's tail, far under the
    # 0.5 threshold of a safe point
    assert free < 0.05


def test_a_chain_changed_in_place_is_a_chain_of_its_own():
    # the checked chains are kept by the bytes of the model's arrays: a model whose arrays
    # are changed in place after a point gives the changed chain's severity, and the first
    # chain's points stay the first chain's
    w, model = well_model()
    law = BitRockFriction(150e3, w.bit_diameter, 1.0, 0.6, 30.0)
    inertia = model.inertia * 1.000321  # a chain no other test asks for
    chain = type(model)(
        inertia, model.stiffness, model.damping, model.structural_damping, model.depth
    )
    before = point_severity(chain, ConstantSpeed(70.0), law, 70.0)
    first = type(model)(
        inertia.copy(), model.stiffness, model.damping, model.structural_damping, model.depth
    )
    inertia *= 1.5  # in place
    after = point_severity(chain, ConstantSpeed(75.0), law, 75.0)
    assert after == simulated_severity(chain, law, 75.0)
    assert point_severity(first, ConstantSpeed(75.0), law, 75.0) == simulated_severity(
        first, law, 75.0
    )
    assert before == simulated_severity(first, law, 70.0)
