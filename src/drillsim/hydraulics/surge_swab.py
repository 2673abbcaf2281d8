"""Surge and swab pressures while tripping (seed 6; Crespo & Ahmed, 2013).

A pipe moving at ``V_p`` through a mud-filled hole pushes the displaced mud up (running in:
surge, a pressure rise) or draws it down (pulling out: swab, a pressure fall). Crespo & Ahmed
represent the concentric annulus as a slot of thickness ``H = (d_h - d_p) / 2`` and give the
friction of a Herschel-Bulkley mud in a dimensionless correlation::

    dP / L = 2 rho V_p^2 f / H,                    f  = 16 / Re
    Re     = 16 Re* / (-2.83 + 3.88 (1 - exp(-2.62 Phi)))
    Phi    = (H / d_h) (H / V_p)^n tau_0 / k + 1
    Re*    = rho V_p^2 / (tau_0 + k ((A + B / n) V_p / H)^n)
    A      = 0.42 exp(2.82 K) + 0.0024 exp(9.29 K)
    B      = 2.12 exp(1.7 K) + 1.85e-5 exp(14.5 K),   K = d_p / d_h

Note on ``Re*``: the seed prints the shear-rate term as ``k (A + B/n)^n V_p^n``, which is not
dimensionally consistent (``k V^n`` is not a stress); the nominal wall shear rate of the slot is
``V_p / H`` times the geometric factor, as in the yield-stress factor ``Phi``, and that is the
form used here.

The correlation is for closed-end pipe, where the whole pipe volume is displaced. An open-ended
pipe displaces only its steel: the displaced flow splits between the bore and the annulus so
that both see the same pressure gradient. For the split, both paths are taken as laminar
Newtonian (the slot with a moving wall, and Hagen-Poiseuille in the bore); the annular share
then scales the effective pipe velocity fed to the correlation. This is an approximation of
this implementation (Burkhardt's clinging-constant idea), documented as such.

Accuracy (tested): with ``n = 1`` and ``tau_0 = 0`` the correlation reproduces the Newtonian
slot solution within 10 % for diameter ratios ``K`` of 0.3-0.9 (the fit of ``A`` and ``B``).
Against the exact Newtonian solution for a concentric annulus with a moving inner wall
(:func:`newtonian_annulus_surge_gradient`) it is within 25 % for ``K >= 0.5`` and within 11 %
for ``K >= 0.65``; for slim pipe in a large hole (``K = 0.3``) the slot picture itself
over-predicts by about 45 %, and the result is conservative (too high) there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from drillsim._validate import as_array, as_scalar
from drillsim.drillstring import G

__all__ = [
    "TrippingCheck",
    "geometric_parameters",
    "newtonian_annulus_surge_gradient",
    "safe_tripping_speed",
    "surge_swab_pressure",
    "tripping_check",
]


def geometric_parameters(diameter_ratio):
    """Crespo & Ahmed's slot parameters ``A`` and ``B`` [-] for ``K = d_p / d_h``."""
    k = as_array("diameter_ratio", diameter_ratio, lo=0.0, hi=1.0, hi_open=True, ndim=None)
    a = 0.42 * np.exp(2.82 * k) + 0.0024 * np.exp(9.29 * k)
    b = 2.12 * np.exp(1.7 * k) + 1.85e-5 * np.exp(14.5 * k)
    return a, b


def _open_end_share(hole_diameter, pipe_od, pipe_id):
    """Share of the steel-displaced flow that goes up the annulus for open-ended pipe [-].

    Laminar Newtonian conductances: the annulus slot (gap H, width W = pi (D + d)/2, moving
    wall) and the bore (Hagen-Poiseuille) see the same pressure gradient ``G``::

        annulus:  q_a = W (H^3 G / (12 mu) - V H / 2)  (wall moving against the flow)
        bore:     q_b = pi d_i^4 G / (128 mu) - V pi d_i^2 / 4 (the bore moves with the pipe)
        q_a + q_b = V pi (d^2 - d_i^2) / 4  (steel displaced)

    Solved for G (linear), returning ``q_a / (V pi d^2 / 4)``: the annulus flow relative to a
    closed-end pipe's.
    """
    d, di, dh = pipe_od, pipe_id, hole_diameter
    h = 0.5 * (dh - d)
    w = math.pi * 0.5 * (dh + d)
    v = 1.0  # the split does not depend on the speed (linear)
    ca = w * h**3 / 12.0
    cb = math.pi * di**4 / 128.0
    # q_a + q_b = (ca + cb) G - v (w h / 2 + pi di^2 / 4) = v pi (d^2 - di^2) / 4
    g_ = v * (math.pi * (d * d - di * di) / 4.0 + w * h / 2.0 + math.pi * di * di / 4.0) / (ca + cb)
    qa = ca * g_ - v * w * h / 2.0
    # closed end: the same with cb = 0 and the whole pipe area displaced
    g_c = v * (math.pi * d * d / 4.0 + w * h / 2.0) / ca
    qa_c = ca * g_c - v * w * h / 2.0
    return qa / qa_c


def surge_swab_pressure(
    pipe_velocity,
    hole_diameter,
    pipe_outer_diameter,
    length,
    density,
    yield_stress,
    consistency_index,
    flow_index,
    closed_end=True,
    pipe_inner_diameter=None,
):
    """Surge (running in) or swab (pulling out) pressure over a length of annulus [Pa].

    Parameters
    ----------
    pipe_velocity : array_like
        Tripping speed [m/s]: positive running in, negative pulling out. Magnitude <= 10 m/s.
    hole_diameter : array_like
        Hole or casing inner diameter [m].
    pipe_outer_diameter : array_like
        [m], < hole diameter.
    length : array_like
        Length of pipe in the hole over this geometry [m].
    density : array_like
        Mud density [kg/m^3].
    yield_stress : array_like
        Herschel-Bulkley ``tau_0`` [Pa].
    consistency_index : array_like
        ``k`` [Pa.s^n], > 0.
    flow_index : array_like
        ``n`` [-], in (0, 1.5].
    closed_end : bool
        Closed-end pipe (float valve, bit plugged) or open-ended.
    pipe_inner_diameter : array_like, optional
        Bore [m], needed for ``closed_end=False``.

    Returns
    -------
    float or numpy.ndarray
        Positive for surge (running in), negative for swab (pulling out) [Pa]; 0 at rest.

    Examples
    --------
    5 in pipe run at 0.5 m/s through 1,000 m of 8 1/2 in hole in a 1.2 sg mud:

    >>> round(surge_swab_pressure(0.5, 0.2159, 0.127, 1000.0, 1200.0, 5.0, 0.3, 0.7) / 1e5, 2)
    6.19
    """
    vp = as_array("pipe_velocity", pipe_velocity, lo=-10.0, hi=10.0, unit="m/s", ndim=None)
    dh = as_array("hole_diameter", hole_diameter, lo=0.0, lo_open=True, hi=2.0, unit="m", ndim=None)
    dp = as_array(
        "pipe_outer_diameter", pipe_outer_diameter, lo=0.0, lo_open=True, unit="m", ndim=None
    )
    if np.any(dp >= dh):
        raise ValueError(
            f"pipe_outer_diameter ({np.max(dp)} m) must be smaller than "
            f"hole_diameter ({np.min(dh)} m)"
        )
    L = as_array("length", length, lo=0.0, unit="m", ndim=None)
    rho = as_array("density", density, lo=500.0, hi=3000.0, unit="kg/m^3", ndim=None)
    tau0 = as_array("yield_stress", yield_stress, lo=0.0, hi=200.0, unit="Pa", ndim=None)
    k = as_array(
        "consistency_index",
        consistency_index,
        lo=0.0,
        lo_open=True,
        hi=100.0,
        unit="Pa.s^n",
        ndim=None,
    )
    n = as_array("flow_index", flow_index, lo=0.0, lo_open=True, hi=1.5, ndim=None)
    v = np.abs(vp)
    if not closed_end:
        if pipe_inner_diameter is None:
            raise ValueError("pipe_inner_diameter is needed for open-ended pipe")
        di = as_array("pipe_inner_diameter", pipe_inner_diameter, lo=0.0, unit="m", ndim=None)
        if np.any(di >= dp):
            raise ValueError("pipe_inner_diameter must be smaller than pipe_outer_diameter")
        share = np.vectorize(_open_end_share)(dh, dp, di)
        v = v * share
    h = 0.5 * (dh - dp)
    a, b = geometric_parameters(dp / dh)
    vs = np.where(v > 0, v, 1.0)
    phi = (h / dh) * (h / vs) ** n * tau0 / k + 1.0
    re_star = rho * vs**2 / (tau0 + k * ((a + b / n) * vs / h) ** n)
    re = 16.0 * re_star / (-2.83 + 3.88 * (1.0 - np.exp(-2.62 * phi)))
    f = 16.0 / re
    grad = 2.0 * rho * vs**2 * f / h
    out = np.where(v > 0, np.sign(vp) * grad * L, 0.0)
    return float(out) if out.ndim == 0 else out


def newtonian_annulus_surge_gradient(pipe_velocity, hole_diameter, pipe_outer_diameter, viscosity):
    """Exact laminar surge gradient [Pa/m] of a Newtonian fluid, concentric annulus, closed end.

    Axial flow between cylinders ``r_i = d_p/2`` (moving at ``-V``, i.e. into the hole when
    ``V > 0``) and ``r_o = d_h/2`` (fixed), carrying up the displaced flow
    ``Q = V pi r_i^2``. With ``u(r) = -G/(4 mu) (r^2 - r_o^2) + C ln(r / r_o)`` (up positive)
    the boundary condition at the pipe fixes ``C`` for each ``G``, and the flow condition gives
    ``G`` in closed form. The reference for the slot correlation.
    """
    v = float(pipe_velocity)
    ri, ro = 0.5 * float(pipe_outer_diameter), 0.5 * float(hole_diameter)
    mu = float(viscosity)
    lnk = math.log(ri / ro)

    # u(ri) = -V:  -G/(4mu)(ri^2 - ro^2) + C lnk = -V  -> C = (-V + G/(4mu)(ri^2 - ro^2)) / lnk
    # Q = int 2 pi r u dr from ri to ro, linear in G: Q = G a1 + a0
    def flow(g):
        c = (-v + g / (4 * mu) * (ri * ri - ro * ro)) / lnk
        # int r (r^2 - ro^2) dr = [r^4/4 - ro^2 r^2/2]; int r ln(r/ro) dr = [r^2/2 ln(r/ro) - r^2/4]
        i1 = (ro**4 / 4 - ro**4 / 2) - (ri**4 / 4 - ro * ro * ri * ri / 2)
        i2 = (0.0 - ro * ro / 4) - (ri * ri / 2 * lnk - ri * ri / 4)
        return 2 * math.pi * (-g / (4 * mu) * i1 + c * i2)

    q = v * math.pi * ri * ri
    a0 = flow(0.0)
    a1 = flow(1.0) - a0
    return (q - a0) / a1


@dataclass(frozen=True)
class TrippingCheck:
    """Bottomhole and shoe equivalent mud weights while tripping one speed.

    ``emw_bit``, ``emw_shoe`` [kg/m^3]; ``pressure_bit``, ``pressure_shoe`` [Pa] (surge or swab
    included); ``kick_risk`` (EMW at the bit below pore pressure plus margin) and
    ``loss_risk`` (EMW at the shoe or bit above fracture pressure less margin).
    """

    pipe_velocity: float
    surge_bit: float
    surge_shoe: float
    emw_bit: float
    emw_shoe: float
    kick_risk: bool
    loss_risk: bool


def tripping_check(
    pipe_velocity,
    sections,
    mud_density,
    tvd_bit,
    tvd_shoe,
    pore_emw,
    fracture_emw,
    rheology,
    *,
    closed_end=True,
    margin=0.0,
) -> TrippingCheck:
    """EMW at the bit and at the shoe for one tripping speed, against the pressure window.

    Parameters
    ----------
    pipe_velocity : float
        [m/s], positive running in.
    sections : sequence of (length, hole_diameter, pipe_od, pipe_id, above_shoe)
        The annulus above the bit, surface down [m, m, m, m, bool].
    mud_density : float
        [kg/m^3].
    tvd_bit, tvd_shoe : float
        [m].
    pore_emw, fracture_emw : float
        Pore pressure at the bit and fracture pressure at the weakest point (the shoe) as
        equivalent densities [kg/m^3].
    rheology : HerschelBulkley
    margin : float
        Safety margin on both sides of the window [kg/m^3].
    """
    surge_bit = 0.0
    surge_shoe = 0.0
    for length, hole, od, idd, above_shoe in sections:
        dp = surge_swab_pressure(
            pipe_velocity,
            hole,
            od,
            length,
            mud_density,
            rheology.yield_stress,
            rheology.consistency_index,
            rheology.flow_index,
            closed_end=closed_end,
            pipe_inner_diameter=idd,
        )
        surge_bit += dp
        if above_shoe:
            surge_shoe += dp
    emw_bit = mud_density + surge_bit / (G * tvd_bit)
    emw_shoe = mud_density + surge_shoe / (G * tvd_shoe) if tvd_shoe > 0 else mud_density
    kick = emw_bit < pore_emw + margin
    loss = max(emw_bit, emw_shoe) > fracture_emw - margin
    return TrippingCheck(
        float(pipe_velocity),
        float(surge_bit),
        float(surge_shoe),
        float(emw_bit),
        float(emw_shoe),
        bool(kick),
        bool(loss),
    )


def safe_tripping_speed(
    direction,
    sections,
    mud_density,
    tvd_bit,
    tvd_shoe,
    pore_emw,
    fracture_emw,
    rheology,
    *,
    closed_end=True,
    margin=0.0,
    max_speed=5.0,
) -> float:
    """Largest tripping speed [m/s] that keeps the EMW inside the pore-fracture window.

    ``direction`` is ``"in"`` (surge: limited by fracture) or ``"out"`` (swab: limited by pore
    pressure). The EMW is monotonic in speed, so the limit is found by bisection to 1 mm/s.
    Returns 0 if even a standing pipe is outside the window, ``max_speed`` if the window is
    never left.
    """
    if direction not in ("in", "out"):
        raise ValueError(f"direction must be 'in' or 'out'; got {direction!r}")
    sign = 1.0 if direction == "in" else -1.0
    max_speed = as_scalar("max_speed", max_speed, lo=0.0, lo_open=True, hi=10.0, unit="m/s")

    def bad(v):
        c = tripping_check(
            sign * v,
            sections,
            mud_density,
            tvd_bit,
            tvd_shoe,
            pore_emw,
            fracture_emw,
            rheology,
            closed_end=closed_end,
            margin=margin,
        )
        return c.loss_risk if direction == "in" else c.kick_risk

    if bad(0.0):
        return 0.0
    if not bad(max_speed):
        return max_speed
    return float(optimize.bisect(lambda v: 0.5 - bad(v), 0.0, max_speed, xtol=1e-3))
