"""Drilling-performance indicators (seed 7.6-7.7).

``MSE`` (Teale 1965), drilling strength ``DS``, depth of cut ``DOC``, the ratio ``MSE/DS`` and
the mechanical efficiency ``CCS/MSE``. Pure, vectorised functions of what the sensors (or the
downhole truth) give: WOB [N], rotary speed [rev/min], torque [N.m], ROP [m/s], bit diameter [m].
"""

from __future__ import annotations

import math

from drillsim._validate import as_array, scalar_or_array

__all__ = [
    "depth_of_cut",
    "drilling_strength",
    "mechanical_efficiency",
    "mechanical_specific_energy",
    "mse_ds_ratio",
]


def _bit_area(bit_diameter):
    d = as_array("bit_diameter", bit_diameter, lo=0.0, lo_open=True, hi=2.0, unit="m", ndim=None)
    return math.pi / 4.0 * d * d, d


def mechanical_specific_energy(wob, rpm, tob, rop, bit_diameter):
    """Mechanical specific energy: the energy spent per volume of rock removed [Pa].

    ``MSE = WOB / A + 2 pi N TOB / (A ROP)`` with ``A = pi d_b^2 / 4`` and ``N`` in rev/s
    (seed 7.6; Teale, 1965).

    Parameters
    ----------
    wob : array_like
        Weight on bit [N], >= 0.
    rpm : array_like
        Bit rotary speed [rev/min], >= 0.
    tob : array_like
        Torque on bit [N.m], >= 0.
    rop : array_like
        Rate of penetration [m/s], > 0 (MSE is undefined off bottom).
    bit_diameter : float or array_like
        [m], in (0, 2].

    Returns
    -------
    float or numpy.ndarray
        [Pa].

    Examples
    --------
    25 klbf, 120 rpm, 8 kft.lbf at 60 ft/h with an 8.5 in bit -- in psi, as the field formula
    ``4 W / (pi d^2) + 480 N T / (d^2 ROP)`` [lbf, rpm, ft.lbf, in, ft/h] gives it:

    >>> from drillsim.units import parse_quantity as q
    >>> mse = mechanical_specific_energy(q("25 klbf", "force"), 120.0, q("8 kft.lbf", "torque"),
    ...                                  q("60 ft/h", "rop"), q("8.5 in", "diameter"))
    >>> round(mse / 6894.757)
    106738
    """
    _, d = _bit_area(bit_diameter)
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None)
    n = as_array("rpm", rpm, lo=0.0, unit="rev/min", ndim=None)
    t = as_array("tob", tob, lo=0.0, unit="N.m", ndim=None)
    r = as_array("rop", rop, lo=0.0, lo_open=True, unit="m/s", ndim=None)
    return scalar_or_array(mse_unchecked(w, n, t, r, d))


def mse_unchecked(wob: float, rpm: float, tob: float, rop: float, bit_diameter: float) -> float:
    """:func:`mechanical_specific_energy` without the checks, for a caller that has made them
    (the per-step log and the automated driller); floats or arrays [Pa]."""
    area = math.pi / 4.0 * bit_diameter * bit_diameter
    return wob / area + 2.0 * math.pi * (rpm / 60.0) * tob / (area * rop)


def depth_of_cut(rop, rpm):
    """Depth of cut per bit revolution [m/rev]: ``DOC = ROP / N`` (seed 7.7, in m not mm).

    Parameters
    ----------
    rop : array_like
        [m/s], >= 0.
    rpm : array_like
        [rev/min], > 0.
    """
    r = as_array("rop", rop, lo=0.0, unit="m/s", ndim=None)
    n = as_array("rpm", rpm, lo=0.0, lo_open=True, unit="rev/min", ndim=None)
    return scalar_or_array(doc_unchecked(r, n))


def doc_unchecked(rop, rpm):
    """:func:`depth_of_cut` without the checks, for a caller that has made them (the
    classifier's per-sample call); floats or arrays [m/rev]."""
    return rop / (rpm / 60.0)


def drilling_strength(wob, doc, bit_diameter):
    """Drilling strength ``DS = WOB / (DOC r_b)`` [Pa], ``r_b = d_b / 2`` (Detournay et al. 2008).

    Detournay, Richard & Shepherd (2008, "Drilling response of drag bits: theory and
    experiment", IJRMMS 45) define the drilling strength ``S = W / (a delta)`` and the specific
    energy ``E = 2 T / (a^2 delta)`` with ``a`` the bit *radius* and ``delta`` the depth of cut
    per revolution. Deviation from the seed (7.7), which writes ``WOB / (DOC d_b)`` with the
    diameter -- half of Detournay's value: the radius is used so that ``DS`` is the quantity of
    the paper it cites, of the order of the rock's intrinsic specific energy (a sharp bit has
    ``S = zeta epsilon``, ``E = epsilon``), and so that ``E / S = 2 T / (a W)`` is Detournay's
    bit friction number, the same for any bit size.

    Parameters
    ----------
    wob : array_like
        [N].
    doc : array_like
        Depth of cut [m/rev], > 0.
    bit_diameter : float
        [m].

    Returns
    -------
    float or numpy.ndarray
        [Pa].

    Examples
    --------
    100 kN at 4 mm/rev with an 8 1/2 in bit (radius 0.10795 m): 100e3 / (0.004 * 0.10795)

    >>> round(drilling_strength(1e5, 0.004, 0.2159) / 1e6, 1)
    231.6
    """
    _, d = _bit_area(bit_diameter)
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None)
    c = as_array("doc", doc, lo=0.0, lo_open=True, unit="m/rev", ndim=None)
    return scalar_or_array(ds_unchecked(w, c, d))


def ds_unchecked(wob, doc, bit_diameter):
    """:func:`drilling_strength` without the checks, for a caller that has made them (the
    classifier's per-sample call); floats or arrays [Pa]."""
    return wob / (doc * 0.5 * bit_diameter)


def mse_ds_ratio(mse, ds):
    """``MSE / DS`` [-]: an apparent bit friction (seed 7.7).

    With :func:`drilling_strength` on the bit radius, ``MSE / DS = 2 TOB / (r_b WOB) +
    DOC / (pi r_b)``: Detournay et al.'s (2008) ``E / S = 2 T / (a W)`` plus the small thrust
    share of Teale's MSE.
    """
    m = as_array("mse", mse, lo=0.0, unit="Pa", ndim=None)
    s = as_array("ds", ds, lo=0.0, lo_open=True, unit="Pa", ndim=None)
    return scalar_or_array(m / s)


def mechanical_efficiency(ccs, mse):
    """Mechanical efficiency ``eta = CCS / MSE`` [-] (seed 7.7): 1 means no energy wasted."""
    c = as_array("ccs", ccs, lo=0.0, unit="Pa", ndim=None)
    m = as_array("mse", mse, lo=0.0, lo_open=True, unit="Pa", ndim=None)
    return scalar_or_array(c / m)
