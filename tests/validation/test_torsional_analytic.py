"""Torsional natural frequencies of a uniform string against the continuum solution."""

import math

import numpy as np

from drillsim.drillstring import STEEL, Component, DrillString
from drillsim.dynamics import lumped_model, natural_frequencies


def test_fixed_free_string_converges_to_wave_solution_at_second_order():
    # fixed at the top, free at the bottom: f_n = (2n - 1) c / (4 L), c = sqrt(G / rho)
    L = 3000.0
    string = DrillString((Component("drill_pipe", 0.127, 0.1086, L),))
    c = math.sqrt(STEEL.shear_modulus / STEEL.density)
    exact = np.array([(2 * n - 1) * c / (4 * L) for n in (1, 2, 3)])
    errors = []
    for n in (10, 20, 40, 80):
        m = lumped_model(string, L, n, mud_damping=0.0)
        f = natural_frequencies(m.inertia, m.stiffness)[:3]
        errors.append(np.abs(f - exact) / exact)
    errors = np.array(errors)
    order = np.log2(errors[:-1] / errors[1:])
    # lumped masses are second-order accurate: measured orders 2.00 +/- 0.02
    np.testing.assert_allclose(order, 2.0, atol=0.05)
    assert errors[-1].max() < 1e-3
