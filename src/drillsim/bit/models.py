"""Bit-rock interaction: rate of penetration, bit torque and bit wear (seed 9.3, 7.6).

Every function takes SI at its interface (N, rev/min, N.m, m, Pa, m/s). Models that were
published in field units (the DSATS Drillbotics bit model, the aggressivity ROP model) convert
through :mod:`drillsim.units` inside, and say so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillsim import units
from drillsim._validate import as_array, as_scalar, scalar_or_array

__all__ = [
    "DrillboticsBitResult",
    "aggressivity_rop",
    "bit_wear_increment",
    "drillbotics_bit_model",
    "motor_bit_torque",
    "mse_rop",
    "pessier_torque",
    "wear_function",
    "worn_bit_torque",
]

_LBF = units.convert(1.0, "lbf", "N")
_IN = 0.0254
_PSI = units.convert(1.0, "psi", "Pa")
_FT_PER_H = 0.3048 / 3600.0  # [m/s]
_FT_LBF = units.convert(1.0, "ft*lbf", "N*m")


@dataclass(frozen=True)
class DrillboticsBitResult:
    """Output of :func:`drillbotics_bit_model`: ``rop`` and ``rop_lateral`` [m/s], ``tob`` [N.m]."""

    rop: float | np.ndarray
    rop_lateral: float | np.ndarray
    tob: float | np.ndarray


def _drillbotics_field(mu, wob_lbf, rpm, eff, d_in, ccs_psi, thrust_term=False):
    """The DSATS equations in their field units; ROP returned in m/s, TOB in N.m.

    With ``thrust_term`` the specific energy the rock needs, ``CCS / Eff``, is reduced by the
    thrust share of Teale's MSE, ``4 WOB / (pi D^2)``, before it is inverted for ROP.
    """
    energy = ccs_psi / eff
    if thrust_term:
        energy = energy - 4.0 * wob_lbf / (math.pi * d_in * d_in)
    rop = 13.33 * rpm * mu * wob_lbf / (d_in * energy) * _FT_PER_H
    tob = d_in * mu * wob_lbf / 36.0 * _FT_LBF
    return rop, tob


def drillbotics_si(mu, wob, rpm, efficiency, bit_diameter, ccs, thrust_term=False):
    """:func:`drillbotics_bit_model` without argument checks, for a caller that has checked
    them (the simulator's per-step call): ``mu`` [-], SI in, (ROP [m/s], TOB [N.m]) out.

    The caller must keep ``wob`` below ``A ccs / efficiency`` when ``thrust_term`` is set.
    """
    return _drillbotics_field(
        mu, wob / _LBF, rpm, efficiency, bit_diameter / _IN, ccs / _PSI, thrust_term
    )


def drillbotics_bit_model(
    formation_aggressiveness,
    bit_aggressiveness,
    wob,
    rpm,
    efficiency,
    bit_diameter,
    ccs,
    side_force=0.0,
    side_cutting_factor=0.0,
    *,
    thrust_term=False,
) -> DrillboticsBitResult:
    """The DSATS Drillbotics virtual-rig bit model, as published, or with Teale's thrust term.

    In its own field units (WOB and side force [lbf], D [in], CCS [psi]), as the DSATS
    virtual-rig guidelines publish it (their ``rop_tob_drillbotics``)::

        mu          = formation_aggressiveness * bit_aggressiveness
        ROP         = 13.33 RPM mu WOB Eff / (D CCS)                   [ft/h]
        TOB         = D mu WOB / 36                                     [ft.lbf]
        ROP_lateral = side_cutting_factor side_force RPM / (D CCS)      [ft/h]

    ``TOB`` is Pessier & Fear's (SPE 24584, 1992) friction torque ``mu WOB D / 3`` and ``ROP``
    comes from Teale's (1965) MSE, ``MSE = 4 WOB / (pi D^2) + 480 RPM TOB / (D^2 ROP)`` [psi],
    set equal to ``CCS / Eff``. The published form drops Teale's thrust term ``4 WOB /
    (pi D^2)``: its ROP is 2-5 % low for the built-in rocks, and the MSE of its own output is
    ``CCS / Eff + 4 WOB / (pi D^2)``, not ``CCS / Eff``. With ``thrust_term=True`` the
    inversion keeps the term, consistent with :func:`mse_rop` and with the MSE indicator::

        ROP         = 13.33 RPM mu WOB / (D (CCS / Eff - 4 WOB / (pi D^2)))   [ft/h]

    The simulator uses ``thrust_term=True`` (the rock it drills then has exactly the specific
    energy ``CCS / Eff``); the default stays the published form, for comparison with the
    DSATS reference.

    Parameters
    ----------
    formation_aggressiveness, bit_aggressiveness : array_like
        Dimensionless factors [-], > 0; their product is the bit friction ``mu``.
    wob : array_like
        Weight on bit [N], >= 0.
    rpm : array_like
        Bit rotary speed [rev/min], >= 0.
    efficiency : array_like
        Mechanical efficiency [-], in (0, 1].
    bit_diameter : float
        [m], > 0.
    ccs : array_like
        Confined compressive strength [Pa], > 0.
    side_force : array_like
        Lateral force on the bit [N], >= 0.
    side_cutting_factor : array_like
        Lateral cutting factor [-], >= 0.
    thrust_term : bool
        Keep Teale's thrust term in the inversion (see above). ``wob`` must then be below
        ``A ccs / efficiency``, the thrust that alone would crush the rock.

    Returns
    -------
    DrillboticsBitResult
        ``rop`` [m/s], ``rop_lateral`` [m/s] and ``tob`` [N.m].

    Examples
    --------
    >>> r = drillbotics_bit_model(1.0, 0.5, 1e5, 120.0, 0.35, 0.2159, 50e6)
    >>> round(r.rop * 3600, 2), round(r.tob)
    (31.12, 3598)
    >>> round(drillbotics_bit_model(1.0, 0.5, 1e5, 120.0, 0.35, 0.2159, 50e6,
    ...                             thrust_term=True).rop * 3600, 2)
    31.72
    """
    fa = as_array(
        "formation_aggressiveness", formation_aggressiveness, lo=0.0, lo_open=True, ndim=None
    )
    ba = as_array("bit_aggressiveness", bit_aggressiveness, lo=0.0, lo_open=True, ndim=None)
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None) / _LBF
    n = as_array("rpm", rpm, lo=0.0, unit="rev/min", ndim=None)
    eff = as_array("efficiency", efficiency, lo=0.0, hi=1.0, lo_open=True, ndim=None)
    d = as_array("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m", ndim=None) / _IN
    c = as_array("ccs", ccs, lo=0.0, lo_open=True, unit="Pa", ndim=None) / _PSI
    fs = as_array("side_force", side_force, lo=0.0, unit="N", ndim=None) / _LBF
    scf = as_array("side_cutting_factor", side_cutting_factor, lo=0.0, ndim=None)
    if thrust_term and np.any(4.0 * w / (math.pi * d * d) >= c / eff):
        raise ValueError(
            "wob must be below A ccs / efficiency (the thrust that alone would crush the rock) "
            f"with thrust_term; got wob up to {np.max(w) * _LBF:.4g} N against "
            f"{np.min(math.pi / 4 * (d * _IN) ** 2 * c * _PSI / eff):.4g} N"
        )
    rop, tob = _drillbotics_field(fa * ba, w, n, eff, d, c, thrust_term)
    lateral = scf * fs * n / (d * c) * _FT_PER_H
    rop, lateral, tob = np.broadcast_arrays(rop, lateral, tob)
    return DrillboticsBitResult(
        scalar_or_array(rop), scalar_or_array(lateral), scalar_or_array(tob)
    )


def pessier_torque(wob, rpm, ucs, bit_diameter, friction, k=0.0):
    """Bit torque from WOB and rock strength (seed 7.6; Pessier & Fear, SPE 24584, 1992).

    ``TOB = (d_b / 3) mu WOB + k UCS / N``: the sliding-friction torque of a flat-bottomed bit,
    plus a cutting term that grows with rock strength and falls with speed.

    Parameters
    ----------
    wob : array_like
        [N], >= 0.
    rpm : array_like
        [rev/min], > 0 when ``k`` is not 0.
    ucs : array_like
        [Pa], >= 0.
    bit_diameter : float
        [m].
    friction : array_like
        Bit sliding friction coefficient ``mu`` [-], typically 0.6-2.0 for PDC bits (seed);
        in (0, 5].
    k : float
        Cutting-torque coefficient [N.m.(rev/min)/Pa], >= 0.

    Returns
    -------
    float or numpy.ndarray
        [N.m].
    """
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None)
    d = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m")
    mu = as_array("friction", friction, lo=0.0, hi=5.0, lo_open=True, ndim=None)
    k = as_scalar("k", k, lo=0.0)
    u = as_array("ucs", ucs, lo=0.0, unit="Pa", ndim=None)
    # the speed is checked even where the cutting term does not read it: a NaN is a mistake
    n = as_array("rpm", rpm, lo=0.0, lo_open=k > 0.0, unit="rev/min", ndim=None)
    if k > 0.0:
        cut = k * u / n
    else:
        cut = 0.0 * u
    return scalar_or_array(d / 3.0 * mu * w + cut)


def motor_bit_torque(differential_pressure, max_torque, max_differential_pressure):
    """Bit torque of a positive-displacement motor from its differential pressure [N.m].

    ``TOB = T_max / dP_max * dP`` (seed 7.6): motor torque is proportional to the pressure
    drop across the power section up to its rated point.

    Parameters
    ----------
    differential_pressure : array_like
        Motor differential pressure [Pa], >= 0.
    max_torque : float
        Rated torque [N.m], > 0.
    max_differential_pressure : float
        Rated differential pressure [Pa], > 0.
    """
    dp = as_array("differential_pressure", differential_pressure, lo=0.0, unit="Pa", ndim=None)
    t = as_scalar("max_torque", max_torque, lo=0.0, lo_open=True, unit="N.m")
    p = as_scalar(
        "max_differential_pressure", max_differential_pressure, lo=0.0, lo_open=True, unit="Pa"
    )
    return scalar_or_array(t / p * dp)


def mse_rop(
    wob,
    rpm,
    tob,
    ccs,
    bit_diameter,
    efficiency,
    wear=1.0,
    bit_pressure_drop=0.0,
    flow_rate=0.0,
    hydraulic_factor=0.0,
):
    """ROP from the MSE concept with a wear function (seed 9.3).

    Setting the specific energy spent equal to ``CCS / eta`` and solving Teale's equation for
    ROP::

        ROP = Wf (2 pi N TOB + beta dP_b Q) / (A CCS / eta - WOB)

    Deviation from the seed: the seed subtracts the hydraulic term ``beta dP_b Q``. Jet energy
    at the bit helps remove rock (Mohan et al. 2009, hydro-mechanical specific energy), so it
    adds to the mechanical energy here; with ``hydraulic_factor = 0`` (default) both agree.

    Parameters
    ----------
    wob : array_like
        [N], >= 0 and below ``A CCS / eta`` (the thrust alone would otherwise drill at any
        speed: a clear error).
    rpm : array_like
        [rev/min], >= 0.
    tob : array_like
        [N.m], >= 0.
    ccs : array_like
        [Pa], > 0.
    bit_diameter : float
        [m].
    efficiency : array_like
        Mechanical efficiency ``eta`` [-], in (0, 1].
    wear : array_like
        Wear function ``Wf`` [-] in [0, 1] (:func:`wear_function`).
    bit_pressure_drop : array_like
        Pressure drop across the nozzles [Pa].
    flow_rate : array_like
        [m^3/s].
    hydraulic_factor : float
        ``beta`` [-], the fraction of the jet power that helps cut.

    Returns
    -------
    float or numpy.ndarray
        [m/s].
    """
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None)
    n = as_array("rpm", rpm, lo=0.0, unit="rev/min", ndim=None)
    t = as_array("tob", tob, lo=0.0, unit="N.m", ndim=None)
    c = as_array("ccs", ccs, lo=0.0, lo_open=True, unit="Pa", ndim=None)
    d = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m")
    eta = as_array("efficiency", efficiency, lo=0.0, hi=1.0, lo_open=True, ndim=None)
    wf = as_array("wear", wear, lo=0.0, hi=1.0, ndim=None)
    dp = as_array("bit_pressure_drop", bit_pressure_drop, lo=0.0, unit="Pa", ndim=None)
    q = as_array("flow_rate", flow_rate, lo=0.0, unit="m^3/s", ndim=None)
    beta = as_scalar("hydraulic_factor", hydraulic_factor, lo=0.0, hi=1.0)
    area = math.pi / 4.0 * d * d
    denom = area * c / eta - w
    if np.any(denom <= 0):
        raise ValueError(
            "wob must be below A CCS / efficiency (the thrust that alone would crush the rock); "
            f"got wob up to {np.max(w):.4g} N against {np.min(area * c / eta):.4g} N"
        )
    return scalar_or_array(wf * (2.0 * math.pi * n / 60.0 * t + beta * dp * q) / denom)


def aggressivity_rop(
    wob, rpm, ucs, bit_diameter, tooth_length, aggressivity=0.35, c=1.0, curv=1.5, flow_factor=1.0
):
    """ROP of the aggressivity model the seed takes from Kelessidis (seed 9.3).

    ``ROP = flow_factor C aggressivity RPM tooth_length G`` with
    ``G = 1 - exp[-(WOB / UCS)^curv * 12 / (D^2.5 (0.4 tooth_length))]``.

    The model is empirical and not dimensionally homogeneous; it is evaluated in the field
    units it was written in -- WOB [lbf], UCS [psi], D and tooth length [in], RPM [rev/min],
    ``C`` [ft/h per (rev/min in)] -- and returned in m/s. ``G`` rises from 0 to 1 with WOB:
    the bit's teeth bury until the depth of cut saturates.

    Parameters
    ----------
    wob : array_like
        [N], >= 0.
    rpm : array_like
        [rev/min], >= 0.
    ucs : array_like
        [Pa], > 0.
    bit_diameter : float
        [m].
    tooth_length : float
        Average tooth (cutter exposure) length [m], > 0.
    aggressivity : array_like
        Formation-bit aggressivity [-], in [0.2, 1] (seed: normally 0.35).
    c : float
        Constant [ft/h per (rev/min in)], > 0.
    curv : float
        Formation-bit interaction exponent [-], (0, 5] (seed: usually 1.5).
    flow_factor : array_like
        Bottom-hole cleaning factor [-], in [0.5, 1].

    Returns
    -------
    float or numpy.ndarray
        [m/s].
    """
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None) / _LBF
    n = as_array("rpm", rpm, lo=0.0, unit="rev/min", ndim=None)
    u = as_array("ucs", ucs, lo=0.0, lo_open=True, unit="Pa", ndim=None) / _PSI
    d = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m") / _IN
    tl = as_scalar("tooth_length", tooth_length, lo=0.0, lo_open=True, unit="m") / _IN
    ag = as_array("aggressivity", aggressivity, lo=0.2, hi=1.0, ndim=None)
    c = as_scalar("c", c, lo=0.0, lo_open=True)
    curv = as_scalar("curv", curv, lo=0.0, hi=5.0, lo_open=True)
    ff = as_array("flow_factor", flow_factor, lo=0.5, hi=1.0, ndim=None)
    g = 1.0 - np.exp(-((w / u) ** curv) * 12.0 / (d**2.5 * 0.4 * tl))
    return scalar_or_array(ff * c * ag * n * tl * g * _FT_PER_H)


def bit_wear_increment(rpm, wob, ucs, footage, wear_coefficient, c1=1.0, c2=1.0):
    """Growth of the IADC dull grade over drilled footage (seed 9.3; Motahhari et al. 2010).

    ``dBG = Ca * sum(RPM^C1 WOB^C2 UCS h_i)`` over the intervals ``h_i`` drilled at each
    set of conditions. Every term is >= 0, so wear never decreases.

    Parameters
    ----------
    rpm : array_like
        [rev/min], >= 0, per interval.
    wob : array_like
        [N], >= 0, per interval.
    ucs : array_like
        [Pa], >= 0, per interval.
    footage : array_like
        Length drilled in each interval [m], >= 0.
    wear_coefficient : float
        ``Ca`` [1 / (rev/min^C1 N^C2 Pa m)], >= 0: a property of the bit, fitted to dull grades.
    c1, c2 : float
        Exponents [-], >= 0.

    Returns
    -------
    float
        The increment of dull grade [eighths of the IADC 0-8 scale].
    """
    n = as_array("rpm", rpm, lo=0.0, unit="rev/min", ndim=None)
    w = as_array("wob", wob, lo=0.0, unit="N", ndim=None)
    u = as_array("ucs", ucs, lo=0.0, unit="Pa", ndim=None)
    h = as_array("footage", footage, lo=0.0, unit="m", ndim=None)
    ca = as_scalar("wear_coefficient", wear_coefficient, lo=0.0)
    c1 = as_scalar("c1", c1, lo=0.0)
    c2 = as_scalar("c2", c2, lo=0.0)
    return float(ca * np.sum(n**c1 * w**c2 * u * h))


def wear_function(dull_grade, m=1.0):
    """ROP wear function ``Wf = 1 - (dBG / 8)^m`` [-] (seed 9.3; Motahhari et al. 2010).

    Parameters
    ----------
    dull_grade : array_like
        IADC dull grade ``dBG`` [eighths], in [0, 8] (8 = worn out: ``Wf = 0``).
    m : float
        Exponent [-], > 0.
    """
    g = as_array("dull_grade", dull_grade, lo=0.0, hi=8.0, ndim=None)
    m = as_scalar("m", m, lo=0.0, lo_open=True)
    return scalar_or_array(1.0 - (g / 8.0) ** m)


def worn_bit_torque(tob, dull_grade, rt, rp):
    """Torque of a worn bit ``TOB_w = TOB (1 + Rt (dBG / 8)^Rp)`` [N.m] (seed 9.3).

    Parameters
    ----------
    tob : array_like
        Sharp-bit torque [N.m].
    dull_grade : array_like
        [eighths], in [0, 8].
    rt : float
        Torque wear coefficient [-], in [-1, 1] (the seed: usually negative -- a worn PDC
        cuts less and so needs less torque at the same WOB).
    rp : float
        Exponent [-], > 0 (the seed: usually 0.8-1.0).
    """
    t = as_array("tob", tob, lo=0.0, unit="N.m", ndim=None)
    g = as_array("dull_grade", dull_grade, lo=0.0, hi=8.0, ndim=None)
    rt = as_scalar("rt", rt, lo=-1.0, hi=1.0)
    rp = as_scalar("rp", rp, lo=0.0, lo_open=True)
    return scalar_or_array(t * (1.0 + rt * (g / 8.0) ** rp))
