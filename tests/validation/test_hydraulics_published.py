"""Hydraulics against a published field-unit example and exact solutions."""

import math

import pytest

from drillsim.hydraulics import bingham_pipe_flow, buckingham_reiner_wall_stress
from drillsim.units import from_si
from drillsim.units import parse_quantity as q


def test_textbook_laminar_example_in_field_units():
    # Published exercise (Bingham plastic, laminar, in pipe): 5 in 19.5 lb/ft drill pipe
    # (ID 4.276 in), 150 gpm, PV 20 cP, YP 15 lbf/100 ft^2, 10 ppg. By the field formula
    # dp/dL = mu_p v / (1500 d^2) + tau_y / (225 d): v = 3.35 ft/s, 0.018 psi/ft.
    d = q("4.276 in", "diameter")
    flow = q("150 gpm", "flow_rate")
    pv = q("20 cP", "viscosity")
    yp = q("15 lbf/100ft2", "stress")
    f = bingham_pipe_flow(flow, d, q("1 ft", "length"), q("10 ppg", "density"), pv, yp)
    assert f.regime == "laminar"
    assert from_si(float(f.velocity), "velocity", "ft/s") == pytest.approx(3.35, abs=0.005)
    textbook = 4 * buckingham_reiner_wall_stress(f.velocity, d, pv, yp, exact=False) / d
    # the published 0.018 psi/ft, to its two significant figures
    assert from_si(float(textbook) * 0.3048, "pressure", "psi") == pytest.approx(0.018, abs=0.0005)
    # drillsim solves Buckingham-Reiner exactly, lower than the field formula by the neglected
    # tau_0^4 / (3 tau_w^3): tau_exact / tau_textbook = 1 / (1 + xi^4 / 3) with xi = tau_0 /
    # tau_exact -- an identity of the two equations, 7 % at this plug-dominated point.
    xi = yp / float(f.wall_shear_stress)
    assert 0.6 < xi < 0.8
    assert float(f.pressure_loss) / 0.3048 / float(textbook) == pytest.approx(
        1 / (1 + xi**4 / 3), rel=1e-9
    )


def test_hagen_poiseuille_limit_in_field_units():
    # Newtonian laminar: dp/dL = mu v / (1500 d^2) psi/ft [cP, ft/s, in] -- exact in the limit
    mu_cp, v_fts, d_in = 30.0, 2.0, 3.0
    flow = q(f"{v_fts} ft/s", "velocity") * math.pi / 4 * q(f"{d_in} in", "diameter") ** 2
    f = bingham_pipe_flow(
        flow,
        q(f"{d_in} in", "diameter"),
        q("1 ft", "length"),
        q("8.34 ppg", "density"),
        q(f"{mu_cp} cP", "viscosity"),
        0.0,
    )
    # the constant 1500 is 1496.2 unrounded (32 x 2.0885e-5 lbf.s/ft^2 per cP): 0.25 %
    assert from_si(float(f.pressure_loss), "pressure", "psi") == pytest.approx(
        mu_cp * v_fts / (1500 * d_in**2), rel=3e-3
    )
