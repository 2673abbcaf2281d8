"""Bingham-plastic circulating pressure losses (seed 5; Leonov & Isaev / Leonov & Simonyants).

For a flow channel of hydraulic diameter ``d_h`` (the bore ``d`` inside pipe, ``D - d`` in an
annulus), mean velocity ``V``, mud density ``rho``, plastic viscosity ``eta`` and yield point
``tau_0``::

    Re    = rho V d_h / eta                     He = rho d_h^2 tau_0 / eta^2
    Re_cr = 2100 + 7.3 He^0.58                  Se = tau_0 d_h / (eta V)

Turbulent (``Re > Re_cr``), Darcy-Weisbach with the seed's (Altshul-type) friction factors and
wall roughness ``K`` (3e-4 m inside pipe and in cased hole, 3e-3 m in open hole)::

    lambda_in  = 0.1   (1.46 K / d_h + 100 / Re)^0.25
    lambda_out = 0.107 (1.46 K / d_h + 100 / Re)^0.25
    dP         = lambda rho V^2 L / (2 d_h)

Laminar: ``dP = 4 tau_0 L / (beta d_h) = 4 tau_w L / d_h`` with ``beta = tau_0 / tau_w`` the
ratio of yield point to wall shear stress (the plug fraction).

- Annulus, the seed's slot solution: ``beta = Se / (12 + 1.3 Se)`` for ``Se < 10`` and
  ``beta = 1 - (4 / Se)(sqrt(1.2 + 0.5 Se) - 1)`` above. As ``tau_0 -> 0`` it gives
  ``dP = 48 eta V L / (D - d)^2``, the Newtonian slot (parallel-plate) law; against the exact
  Bingham slot solution ``12 beta / Se = 1 - 1.5 beta + 0.5 beta^3`` it errs by at most 5 %
  (at ``Se = 10``).
- Pipe -- deviation from the seed: the seed applies the same ``beta`` inside pipes, which
  gives ``48 eta V L / d^2`` as the yield point vanishes, 1.5 times Hagen-Poiseuille. Inside
  pipes the exact Buckingham-Reiner solution is used instead::

      8 eta V / d = tau_w (1 - 4/3 beta + 1/3 beta^4)

  solved for ``tau_w`` by Newton's method to 1e-12 relative; ``tau_0 = 0`` gives
  ``32 eta V L / d^2`` exactly.

The switch between regimes is a jump in this model (the laminar and turbulent laws do not meet
at ``Re_cr``); :func:`bingham_pipe_flow` and :func:`bingham_annulus_flow` report the regime,
Reynolds numbers, velocity and ``beta`` used so a user can see which side of it a case is on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_array, scalar_or_array

__all__ = [
    "BinghamFlow",
    "bingham_annulus_flow",
    "bingham_annulus_pressure_loss",
    "bingham_pipe_flow",
    "bingham_pipe_pressure_loss",
    "buckingham_reiner_wall_stress",
    "slot_wall_stress",
]

LAMINAR, TURBULENT, STATIC = "laminar", "turbulent", "static"


@dataclass(frozen=True, eq=False)
class BinghamFlow:
    """Everything behind one Bingham pressure-loss result (arrays broadcast together).

    Attributes
    ----------
    pressure_loss : numpy.ndarray
        [Pa].
    regime : numpy.ndarray of str
        ``"laminar"``, ``"turbulent"`` or ``"static"`` (no flow).
    velocity : numpy.ndarray
        Mean velocity [m/s].
    reynolds, critical_reynolds, hedstrom, saint_venant : numpy.ndarray
        Dimensionless numbers [-] (``saint_venant`` is inf at zero flow).
    beta : numpy.ndarray
        ``tau_0 / tau_w`` used in the laminar law [-] (NaN where turbulent).
    friction_factor : numpy.ndarray
        Darcy friction factor ``lambda`` [-]: the turbulent one, or the laminar equivalent
        ``8 tau_w / (rho V^2)``.
    wall_shear_stress : numpy.ndarray
        [Pa].
    hydraulic_diameter : numpy.ndarray
        [m].
    """

    pressure_loss: np.ndarray
    regime: np.ndarray
    velocity: np.ndarray
    reynolds: np.ndarray
    critical_reynolds: np.ndarray
    hedstrom: np.ndarray
    saint_venant: np.ndarray
    beta: np.ndarray
    friction_factor: np.ndarray
    wall_shear_stress: np.ndarray
    hydraulic_diameter: np.ndarray


def buckingham_reiner_wall_stress(
    velocity, diameter, plastic_viscosity, yield_point, *, exact=True
):
    """Laminar wall shear stress of a Bingham fluid in a pipe [Pa] (Buckingham-Reiner).

    Solves ``tau_w - 4/3 tau_0 + tau_0^4 / (3 tau_w^3) = 8 eta V / d`` by Newton's method from
    the classic approximation ``tau_w = 4/3 tau_0 + 8 eta V / d`` (an upper bound: the iteration
    descends monotonically onto the root, which lies above ``tau_0``).

    With ``exact=False`` the approximation itself is returned: the field formula of the
    textbooks, ``dp/dL = mu_p v / (1500 d^2) + tau_y / (225 d)`` [psi/ft] (Bourgoyne et al.
    1986, eq. 4.57), which over-predicts by the neglected ``tau_0^4 / (3 tau_w^3)``.

    Parameters
    ----------
    velocity : array_like
        Mean velocity [m/s], >= 0.
    diameter : array_like
        Pipe inner diameter [m], in (0, 2].
    plastic_viscosity : array_like
        [Pa.s], in (0, 1].
    yield_point : array_like
        [Pa], in [0, 200].

    Examples
    --------
    A Newtonian fluid (no yield point) is exact, ``8 eta V / d``: 0.02 Pa.s at 2 m/s in a
    0.1 m pipe gives 3.2 Pa

    >>> round(float(buckingham_reiner_wall_stress(2.0, 0.1, 0.02, 0.0)), 12)
    3.2
    """
    v, d, eta, tau0 = _wall_args(velocity, diameter, plastic_viscosity, yield_point, "diameter")
    return _buckingham_reiner(v, d, eta, tau0, exact=exact)


def _wall_args(velocity, diameter, plastic_viscosity, yield_point, diameter_name):
    v = as_array("velocity", velocity, lo=0.0, unit="m/s", ndim=None)
    d = as_array(diameter_name, diameter, lo=0.0, lo_open=True, hi=2.0, unit="m", ndim=None)
    return (v, d, *_mud_args(plastic_viscosity, yield_point))


def _mud_args(plastic_viscosity, yield_point):
    """The mud's plastic viscosity [Pa.s], in (0, 1], and yield point [Pa], in [0, 200]."""
    eta = as_array(
        "plastic_viscosity", plastic_viscosity, lo=0.0, lo_open=True, hi=1.0, unit="Pa.s", ndim=None
    )
    tau0 = as_array("yield_point", yield_point, lo=0.0, hi=200.0, unit="Pa", ndim=None)
    return eta, tau0


def _buckingham_reiner(velocity, diameter, plastic_viscosity, yield_point, *, exact=True):
    """:func:`buckingham_reiner_wall_stress` of checked arguments."""
    v = np.asarray(velocity, dtype=float)
    nom = 8.0 * plastic_viscosity * v / diameter
    tau0 = np.asarray(yield_point, dtype=float) + 0.0 * nom
    x = 4.0 / 3.0 * tau0 + nom
    if not exact:
        return x
    pos = tau0 > 0
    if np.any(pos):
        for _ in range(60):
            t3 = tau0**3
            xs = np.where(x > 0, x, 1.0)
            g = x - 4.0 / 3.0 * tau0 + tau0 * t3 / (3.0 * xs**3) - nom
            dg = 1.0 - tau0 * t3 / xs**4
            step = np.where(pos & (np.abs(dg) > 1e-300), g / np.where(dg == 0, 1.0, dg), 0.0)
            x = np.maximum(x - step, tau0)
            if np.all(np.abs(step) <= 1e-12 * np.maximum(np.abs(x), 1e-300)):
                break
    return x


def slot_wall_stress(velocity, gap_diameter, plastic_viscosity, yield_point):
    """Laminar wall shear stress in an annulus by the seed's slot ``beta(Se)`` [Pa].

    ``tau_w = tau_0 / beta``, written without dividing by ``tau_0`` on the small-Se branch
    (``tau_w = 12 eta V / (D - d) + 1.3 tau_0``) so that a Newtonian fluid is exact.

    Parameters
    ----------
    velocity : array_like
        Mean annular velocity [m/s], >= 0 (at rest, the yield point).
    gap_diameter : array_like
        Hydraulic diameter ``D - d`` [m], in (0, 2].
    plastic_viscosity : array_like
        [Pa.s], in (0, 1].
    yield_point : array_like
        [Pa], in [0, 200].

    Examples
    --------
    A Newtonian fluid, ``12 eta V / (D - d)``: 0.02 Pa.s at 1 m/s in a 0.05 m gap gives 4.8 Pa

    >>> round(float(slot_wall_stress(1.0, 0.05, 0.02, 0.0)), 12)
    4.8
    """
    v, d, eta, tau0 = _wall_args(
        velocity, gap_diameter, plastic_viscosity, yield_point, "gap_diameter"
    )
    # at rest the slot's beta tends to 1 as Se grows without bound: the wall holds tau_0
    return np.where(v > 0.0, _slot(v, d, eta, tau0), tau0 + 0.0 * v)


def _slot(velocity, gap_diameter, plastic_viscosity, yield_point):
    """:func:`slot_wall_stress` of checked arguments."""
    v = np.asarray(velocity, dtype=float)
    eta = plastic_viscosity
    tau0 = np.asarray(yield_point, dtype=float) + 0.0 * v
    small = 12.0 * eta * v / gap_diameter + 1.3 * tau0
    with np.errstate(divide="ignore", invalid="ignore"):
        se = tau0 * gap_diameter / (eta * v)
        beta_big = 1.0 - 4.0 / se * (np.sqrt(1.2 + 0.5 * se) - 1.0)
        big = tau0 / beta_big
    return np.where(se >= 10.0, big, small)


def _flow(geometry, flow_rate, area, dh, length, density, pv, yp, roughness):
    q = as_array("flow_rate", flow_rate, lo=0.0, unit="m^3/s", ndim=None)
    L = as_array("length", length, lo=0.0, unit="m", ndim=None)
    rho = as_array("density", density, lo=500.0, hi=3000.0, unit="kg/m^3", ndim=None)
    eta, tau0 = _mud_args(pv, yp)
    k = as_array("roughness", roughness, lo=0.0, hi=0.05, unit="m", ndim=None)
    q, area, dh, L, rho, eta, tau0, k = np.broadcast_arrays(q, area, dh, L, rho, eta, tau0, k)
    v = q / area
    re = rho * v * dh / eta
    he = rho * dh**2 * tau0 / eta**2
    re_cr = 2100.0 + 7.3 * he**0.58
    with np.errstate(divide="ignore"):
        se = np.where(v > 0, tau0 * dh / (eta * np.where(v > 0, v, 1.0)), np.inf)
    turb = re > re_cr
    c = 0.1 if geometry == "pipe" else 0.107
    with np.errstate(divide="ignore"):
        lam_t = c * (1.46 * k / dh + 100.0 / np.where(re > 0, re, 1.0)) ** 0.25
    if geometry == "pipe":
        tw_l = _buckingham_reiner(v, dh, eta, tau0)
    else:
        tw_l = _slot(v, dh, eta, tau0)
    tw_t = lam_t * rho * v**2 / 8.0
    tw = np.where(turb, tw_t, tw_l)
    static = v <= 0
    tw = np.where(static, 0.0, tw)
    dp = 4.0 * tw * L / dh
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = np.where(turb | static, np.nan, np.where(tw_l > 0, tau0 / tw_l, 0.0))
        lam = np.where(static, np.nan, 8.0 * tw / (rho * v**2))
    regime = np.where(static, STATIC, np.where(turb, TURBULENT, LAMINAR))
    return BinghamFlow(dp, regime, v, re, re_cr, he, se, beta, lam, tw, dh)


def bingham_pipe_flow(
    flow_rate, inner_diameter, length, density, plastic_viscosity, yield_point, roughness=3e-4
) -> BinghamFlow:
    """Flow of a Bingham mud inside pipe: regime, Reynolds numbers, ``beta`` and loss.

    Same parameters as :func:`bingham_pipe_pressure_loss`.
    """
    d = as_array(
        "inner_diameter", inner_diameter, lo=0.0, lo_open=True, hi=1.0, unit="m", ndim=None
    )
    return _flow(
        "pipe",
        flow_rate,
        math.pi / 4.0 * d * d,
        d,
        length,
        density,
        plastic_viscosity,
        yield_point,
        roughness,
    )


def bingham_pipe_pressure_loss(
    flow_rate, inner_diameter, length, density, plastic_viscosity, yield_point, roughness=3e-4
):
    """Frictional pressure loss of a Bingham-plastic mud flowing inside pipe [Pa] (seed 5).

    Parameters
    ----------
    flow_rate : array_like
        [m^3/s], >= 0.
    inner_diameter : array_like
        [m], in (0, 1].
    length : array_like
        [m], >= 0.
    density : array_like
        [kg/m^3], in [500, 3000].
    plastic_viscosity : array_like
        [Pa.s], in (0, 1].
    yield_point : array_like
        [Pa], in [0, 200].
    roughness : array_like
        Wall roughness ``K`` [m] (seed: 3e-4 inside pipe).

    Returns
    -------
    float or numpy.ndarray
        [Pa]. See the module docstring for the equations; laminar flow uses the exact
        Buckingham-Reiner solution (a documented deviation from the seed).

    Examples
    --------
    650 gpm of 12 ppg mud (PV 20 cP, YP 15 lbf/100 ft^2) through 10,000 ft of 4.276 in bore:

    >>> from drillsim.units import parse_quantity as q
    >>> dp = bingham_pipe_pressure_loss(q("650 gpm", "flow_rate"), q("4.276 in", "diameter"),
    ...     q("10000 ft", "length"), q("12 ppg", "density"), 0.020, q("15 lbf/100ft2", "stress"))
    >>> round(dp / 6894.757)
    1654
    """
    return scalar_or_array(
        bingham_pipe_flow(
            flow_rate, inner_diameter, length, density, plastic_viscosity, yield_point, roughness
        ).pressure_loss
    )


def bingham_annulus_flow(
    flow_rate,
    hole_diameter,
    pipe_outer_diameter,
    length,
    density,
    plastic_viscosity,
    yield_point,
    roughness=3e-4,
) -> BinghamFlow:
    """Flow of a Bingham mud in a concentric annulus: regime, numbers, ``beta`` and loss.

    Same parameters as :func:`bingham_annulus_pressure_loss`.
    """
    dh = as_array("hole_diameter", hole_diameter, lo=0.0, lo_open=True, hi=2.0, unit="m", ndim=None)
    dp = as_array("pipe_outer_diameter", pipe_outer_diameter, lo=0.0, unit="m", ndim=None)
    if np.any(dp >= dh):
        raise ValueError(
            f"pipe_outer_diameter ({np.max(dp)} m) must be smaller than hole_diameter "
            f"({np.min(dh)} m)"
        )
    return _flow(
        "annulus",
        flow_rate,
        math.pi / 4.0 * (dh * dh - dp * dp),
        dh - dp,
        length,
        density,
        plastic_viscosity,
        yield_point,
        roughness,
    )


def bingham_annulus_pressure_loss(
    flow_rate,
    hole_diameter,
    pipe_outer_diameter,
    length,
    density,
    plastic_viscosity,
    yield_point,
    roughness=3e-4,
):
    """Frictional pressure loss of a Bingham-plastic mud in a concentric annulus [Pa] (seed 5).

    Parameters
    ----------
    flow_rate : array_like
        [m^3/s], >= 0.
    hole_diameter : array_like
        Hole or casing inner diameter ``D`` [m].
    pipe_outer_diameter : array_like
        ``d`` [m], < ``D``.
    length : array_like
        [m].
    density, plastic_viscosity, yield_point : array_like
        [kg/m^3], [Pa.s], [Pa].
    roughness : array_like
        ``K`` [m] (seed: 3e-4 cased, 3e-3 open hole).

    Returns
    -------
    float or numpy.ndarray
        [Pa]; the seed's equations (module docstring), unchanged.
    """
    return scalar_or_array(
        bingham_annulus_flow(
            flow_rate,
            hole_diameter,
            pipe_outer_diameter,
            length,
            density,
            plastic_viscosity,
            yield_point,
            roughness,
        ).pressure_loss
    )
