"""Soft-string torque & drag against closed-form solutions of the same model."""

import math

import numpy as np
import pytest

from drillsim.mechanics import torque_drag


def test_vertical_string_weighs_its_weight_in_every_mode():
    md = np.linspace(0.0, 2500.0, 84)
    z = np.zeros_like(md)
    w = 320.0
    for mode in ("pickup", "slackoff", "rotating"):
        r = torque_drag(md, z, z, w, 0.08, 0.35, mode)
        # no contact force in a straight vertical hole: exact up to summation rounding
        assert r.hookload == pytest.approx(w * 2500.0, rel=1e-12)
        assert r.surface_torque == pytest.approx(0.0, abs=1e-6)
    for mode in ("drilling", "sliding"):
        r = torque_drag(md, z, z, w, 0.08, 0.35, mode, bit_force=1e5, bit_torque=5e3)
        assert r.hookload == pytest.approx(w * 2500.0 - 1e5, rel=1e-12)
        assert r.surface_torque == pytest.approx(5e3, rel=1e-12)


@pytest.mark.parametrize("inc", [10.0, 45.0, 80.0])
def test_straight_inclined_string(inc):
    L, w, mu, rad = 1800.0, 300.0, 0.3, 0.085
    md = np.linspace(0.0, L, 61)
    i = np.full_like(md, inc)
    a = np.zeros_like(md)
    c, s = math.cos(math.radians(inc)), math.sin(math.radians(inc))
    # Straight hole: normal force w L sin(inc), drag mu w L sin(inc), torque mu w L sin r.
    assert torque_drag(md, i, a, w, rad, mu, "pickup").hookload == pytest.approx(
        w * L * (c + mu * s), rel=1e-12
    )
    assert torque_drag(md, i, a, w, rad, mu, "slackoff").hookload == pytest.approx(
        w * L * (c - mu * s), rel=1e-12
    )
    rot = torque_drag(md, i, a, w, rad, mu, "rotating")
    assert rot.hookload == pytest.approx(w * L * c, rel=1e-12)
    assert rot.surface_torque == pytest.approx(mu * w * L * s * rad, rel=1e-12)


def capstan_error(n):
    # a (nearly) weightless string pulled over a 90 deg bend: T_top = T_bit exp(mu beta)
    md = np.linspace(0.0, 200.0 * math.pi / 2, n + 1)
    inc = np.linspace(0.0, 90.0, n + 1)
    r = torque_drag(md, inc, np.full_like(md, 40.0), 1e-9, 0.08, 0.3, "pickup", bit_force=-1e5)
    return abs(r.hookload / 1e5 - math.exp(0.3 * math.pi / 2))


def test_capstan_over_a_bend_converges():
    errs = [capstan_error(n) for n in (10, 20, 40, 80, 160, 320)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    # The bottom-up explicit Johancsik update is first order in the course dogleg (measured
    # orders 1.0 +/- 0.1, error about 0.18 / n here), so 320 courses are within 1e-3.
    assert np.all(orders[-2:] > 0.9), orders
    assert errs[-1] < 1e-3


def build_arc_exact(theta0, theta1, radius, w, mu, f_bottom):
    """Tension at the top of a 2D build arc, soft string, pick-up, tension-dominated contact.

    Going down the arc (theta increasing, s = R theta), with F > R w sin(theta) so that the
    pipe lies on the high side, N' = F / R - w sin(theta) and
        dF/dtheta = -R w cos(theta) - mu (F - R w sin(theta)),
    a linear ODE with solution F = C exp(-mu theta) + A cos(theta) + B sin(theta),
    A = -2 mu R w / (1 + mu^2), B = R w (mu^2 - 1) / (1 + mu^2).
    """
    a = -2.0 * mu * radius * w / (1 + mu * mu)
    b = radius * w * (mu * mu - 1) / (1 + mu * mu)

    def particular(t):
        return a * math.cos(t) + b * math.sin(t)

    c = (f_bottom - particular(theta1)) * math.exp(mu * theta1)
    return c * math.exp(-mu * theta0) + particular(theta0)


def test_build_arc_converges_to_the_analytic_solution():
    r, w, mu = 400.0, 350.0, 0.25
    t0, t1 = math.radians(20.0), math.radians(85.0)
    f_bottom = 3.0 * r * w  # keeps F > R w sin(theta) everywhere (checked below)
    exact = build_arc_exact(t0, t1, r, w, mu, f_bottom)
    errs = []
    for n in (16, 32, 64, 128, 256):
        th = np.linspace(t0, t1, n + 1)
        md = r * (th - t0)
        res = torque_drag(
            md, np.degrees(th), np.zeros_like(md), w, 0.08, mu, "pickup", bit_force=-f_bottom
        )
        assert np.all(res.tension[:-1] > r * w * np.sin(th[:-1]))
        errs.append(abs(res.hookload - exact) / exact)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    # first-order scheme: observed orders 1.0 +/- 0.1; 256 courses of 1.8 m are within 0.1 %
    assert np.all(orders > 0.9), orders
    assert errs[-1] < 1e-3


def test_tension_in_a_build_lifts_the_pipe_off_the_low_side():
    # The sign that Johancsik's di carries: in a build, tension and gravity oppose.
    th = np.radians(np.linspace(30.0, 60.0, 301))
    md = 500.0 * (th - th[0])
    light = torque_drag(
        md, np.degrees(th), np.zeros_like(md), 300.0, 0.08, 0.3, "rotating", bit_force=-1e4
    )
    heavy = torque_drag(
        md, np.degrees(th), np.zeros_like(md), 300.0, 0.08, 0.3, "rotating", bit_force=-1.2e5
    )
    # 120 kN at the bit is about 0.8 R w sin: the pipe is lifted and presses less on the wall
    assert heavy.normal_force.sum() < light.normal_force.sum()
    drop = torque_drag(
        md[::-1].max() - md[::-1],
        np.degrees(th[::-1]),
        np.zeros_like(md),
        300.0,
        0.08,
        0.3,
        "rotating",
        bit_force=-1.2e5,
    )
    # the same arc drilled as a drop: tension adds to gravity
    assert drop.normal_force.sum() > heavy.normal_force.sum()
