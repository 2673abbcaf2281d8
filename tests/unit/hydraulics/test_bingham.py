import math

import numpy as np
import pytest

from drillsim.hydraulics import (
    bingham_annulus_flow,
    bingham_annulus_pressure_loss,
    bingham_pipe_flow,
    bingham_pipe_pressure_loss,
    buckingham_reiner_wall_stress,
)


def test_newtonian_laminar_pipe_is_hagen_poiseuille():
    d, eta, v, L = 0.1, 0.05, 0.05, 100.0
    q = v * math.pi / 4 * d * d
    # 32 eta V L / d^2, exact for YP = 0 (the seed's slot beta would give 1.5 times this)
    assert bingham_pipe_pressure_loss(q, d, L, 1000.0, eta, 0.0) == pytest.approx(
        32 * eta * v * L / d**2, rel=1e-12
    )


def test_newtonian_laminar_annulus_is_the_slot_law():
    dh, dp, eta, v, L = 0.2159, 0.127, 0.05, 0.1, 100.0
    q = v * math.pi / 4 * (dh**2 - dp**2)
    assert bingham_annulus_pressure_loss(q, dh, dp, L, 1000.0, eta, 0.0) == pytest.approx(
        48 * eta * v * L / (dh - dp) ** 2, rel=1e-12
    )


def test_newtonian_turbulent_is_darcy_weisbach_with_the_seed_factor():
    d, q, rho, eta, L, k = 0.1086, 0.04, 1100.0, 0.004, 1000.0, 3e-4
    v = q / (math.pi / 4 * d * d)
    re = rho * v * d / eta
    lam = 0.1 * (1.46 * k / d + 100 / re) ** 0.25
    f = bingham_pipe_flow(q, d, L, rho, eta, 0.0, k)
    assert f.regime == "turbulent"
    assert f.pressure_loss == pytest.approx(lam * rho * v * v / (2 * d) * L, rel=1e-12)


def test_buckingham_reiner_solution_satisfies_the_equation():
    tau0 = 8.0
    for xi in (0.05, 0.3, 0.6, 0.9):
        tw = tau0 / xi
        # the velocity for which tau_w is exactly tau0 / xi
        d, eta = 0.1, 0.02
        v = tw * (1 - 4 * xi / 3 + xi**4 / 3) * d / (8 * eta)
        assert buckingham_reiner_wall_stress(v, d, eta, tau0) == pytest.approx(tw, rel=1e-10)


def test_seed_slot_beta_is_within_five_percent_of_exact_slot():
    # exact Bingham slot: 12 beta / Se = 1 - 1.5 beta + 0.5 beta^3
    from scipy.optimize import brentq

    dh, dp, eta, tau0 = 0.2159, 0.127, 0.02, 10.0
    for v in np.geomspace(0.01, 3.0, 25):
        f = bingham_annulus_flow(v * math.pi / 4 * (dh**2 - dp**2), dh, dp, 1.0, 1000.0, eta, tau0)
        if f.regime != "laminar":
            continue
        se = float(f.saint_venant)
        exact = brentq(lambda b, se=se: 12 * b / se - 1 + 1.5 * b - 0.5 * b**3, 1e-12, 1 - 1e-12)
        assert float(f.beta) == pytest.approx(exact, rel=0.05)


def test_losses_rise_with_flow_density_and_viscosity():
    q = np.linspace(0.001, 0.06, 60)
    f = bingham_pipe_flow(q, 0.1086, 1000.0, 1200.0, 0.02, 7.0)
    for regime in ("laminar", "turbulent"):
        m = f.regime == regime
        assert m.sum() > 3 and np.all(np.diff(f.pressure_loss[m]) > 0)
    base = bingham_annulus_pressure_loss(0.03, 0.2159, 0.127, 1000.0, 1200.0, 0.02, 7.0, 3e-3)
    assert (
        bingham_annulus_pressure_loss(0.03, 0.2159, 0.127, 1000.0, 1200.0, 0.03, 7.0, 3e-3) > base
    )
    turb = bingham_pipe_pressure_loss(0.05, 0.1086, 1000.0, 1200.0, 0.02, 7.0)
    assert bingham_pipe_pressure_loss(0.05, 0.1086, 1000.0, 1400.0, 0.02, 7.0) > turb


def test_regime_switch_is_a_reported_jump():
    # just below and just above Re_cr the two laws disagree: the model jumps, and the
    # companion function says on which side each case is
    d, rho, eta, tau0 = 0.1086, 1200.0, 0.02, 7.0
    he = rho * d * d * tau0 / eta**2
    re_cr = 2100 + 7.3 * he**0.58
    v_cr = re_cr * eta / (rho * d)
    q = np.array([0.999, 1.001]) * v_cr * math.pi / 4 * d * d
    f = bingham_pipe_flow(q, d, 1000.0, rho, eta, tau0)
    assert list(f.regime) == ["laminar", "turbulent"]
    jump = f.pressure_loss[1] / f.pressure_loss[0]
    # measured at this point: the turbulent law is 1.6x higher than the laminar one
    assert 1.2 < jump < 2.5


def test_zero_flow_is_static():
    f = bingham_annulus_flow(0.0, 0.2159, 0.127, 100.0, 1200.0, 0.02, 7.0)
    assert f.regime == "static" and f.pressure_loss == 0.0


@pytest.mark.parametrize(
    ("fn", "kwargs", "name"),
    [
        (bingham_pipe_pressure_loss, {"inner_diameter": 0.0}, "inner_diameter"),
        (bingham_pipe_pressure_loss, {"plastic_viscosity": -0.01}, "plastic_viscosity"),
        (bingham_pipe_pressure_loss, {"flow_rate": math.nan}, "flow_rate"),
        (bingham_pipe_pressure_loss, {"density": 0.0}, "density"),
    ],
)
def test_bad_pipe_input(fn, kwargs, name):
    args = {
        "flow_rate": 0.03,
        "inner_diameter": 0.1,
        "length": 100.0,
        "density": 1200.0,
        "plastic_viscosity": 0.02,
        "yield_point": 7.0,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        fn(**args)


def test_bad_annulus_input():
    with pytest.raises(ValueError, match="pipe_outer_diameter"):
        bingham_annulus_pressure_loss(0.03, 0.2, 0.2, 100.0, 1200.0, 0.02, 7.0)
    with pytest.raises(ValueError, match="hole_diameter"):
        bingham_annulus_pressure_loss(0.03, -0.2, 0.1, 100.0, 1200.0, 0.02, 7.0)


def test_wall_stresses_name_a_bad_argument_and_hold_the_yield_point_at_rest():
    from drillsim.hydraulics import buckingham_reiner_wall_stress, slot_wall_stress

    for f in (buckingham_reiner_wall_stress, slot_wall_stress):
        with pytest.raises(ValueError, match=r"^velocity must be finite"):
            f(float("nan"), 0.1, 0.02, 5.0)
        with pytest.raises(ValueError, match=r"^plastic_viscosity must be in"):
            f(1.0, 0.1, 0.0, 5.0)
        with pytest.raises(ValueError, match=r"^yield_point must be in"):
            f(1.0, 0.1, 0.02, -1.0)
        # at rest a Bingham fluid's wall holds its yield point: the limit of both laws as
        # the velocity goes to zero (slot: beta -> 1 as Se -> inf; pipe: the Newton root)
        assert float(f(0.0, 0.1, 0.02, 5.0)) == pytest.approx(5.0, rel=1e-12)  # rounding
        # at 1e-7 m/s Se is 2.5e8, and the slot law is tau_0 (1 + 4 sqrt(1 / (2 Se))), 2e-4 above
        # it; the pipe's Newton root is closer still: 1e-3 bounds both
        assert float(f(1e-7, 0.1, 0.02, 5.0)) == pytest.approx(5.0, rel=1e-3)
    # Newtonian (no yield point): the pipe's 8 eta V / d and the slot's 12 eta V / (D - d)
    assert float(buckingham_reiner_wall_stress(2.0, 0.1, 0.02, 0.0)) == pytest.approx(3.2)
    assert float(slot_wall_stress(1.0, 0.05, 0.02, 0.0)) == pytest.approx(4.8)
