"""Rock strength under downhole conditions (seed 7.6)."""

from __future__ import annotations

import math

import numpy as np

from drillsim._validate import as_array, as_scalar

__all__ = ["akbari_mse", "confined_compressive_strength"]

ATMOSPHERIC_PRESSURE = 101_325.0  # [Pa]


def confined_compressive_strength(ucs, friction_angle, differential_pressure):
    """Confined compressive strength [Pa] (seed 7.6; Hector / Caicedo et al., 2005).

    ``CCS = UCS + dP + 2 dP sin(phi) / (1 - sin(phi))``, the Mohr-Coulomb strength at a
    confining stress equal to the differential pressure ``dP`` (mud minus pore pressure).

    Parameters
    ----------
    ucs : array_like
        Unconfined compressive strength [Pa], >= 0.
    friction_angle : array_like
        Internal friction angle [deg], in [0, 60).
    differential_pressure : array_like
        Bottomhole mud pressure minus pore pressure [Pa], >= 0 (overbalanced). Under
        balance gives no confinement: negative values are clamped to 0 (documented clamp).

    Returns
    -------
    float or numpy.ndarray
        [Pa].

    Examples
    --------
    >>> round(confined_compressive_strength(50e6, 30.0, 5e6) / 1e6, 3)
    65.0
    """
    u = as_array("ucs", ucs, lo=0.0, unit="Pa", ndim=None)
    phi = as_array(
        "friction_angle", friction_angle, lo=0.0, hi=60.0, hi_open=True, unit="deg", ndim=None
    )
    dp = np.maximum(
        as_array("differential_pressure", differential_pressure, unit="Pa", ndim=None), 0.0
    )
    out = _ccs(u, phi, dp)
    return float(out) if out.ndim == 0 else out


def _ccs(ucs, friction_angle, differential_pressure):
    """:func:`confined_compressive_strength` without the checks (arrays or numpy floats in)."""
    return _mohr_coulomb(ucs, np.sin(np.radians(friction_angle)), differential_pressure)


def _mohr_coulomb(ucs, sin_phi, dp):
    """``UCS + dP + 2 dP sin(phi) / (1 - sin(phi))`` [Pa], floats or arrays."""
    return ucs + dp + 2.0 * dp * sin_phi / (1.0 - sin_phi)


def ccs_unchecked(ucs: float, friction_angle: float, differential_pressure: float) -> float:
    """:func:`confined_compressive_strength` for a caller that has checked its arguments (the
    simulator's per-step call): floats in [Pa, deg, Pa], ``differential_pressure >= 0``."""
    # on floats: numpy's radians and sin of a float64 are the C library's, as math's are
    # (tested bit for bit against the array form)
    return _mohr_coulomb(ucs, math.sin(math.radians(friction_angle)), differential_pressure)


def akbari_mse(
    ucs,
    confining_pressure,
    differential_pressure,
    a,
    b,
    atmospheric_pressure: float = ATMOSPHERIC_PRESSURE,
):
    """MSE at elevated pressure, Akbari et al. (2014) correlation [Pa] (seed 7.6).

    ``MSE = UCS + (a + b dP / P_c) ln(P_c / P_atm)``.

    Parameters
    ----------
    ucs : array_like
        [Pa].
    confining_pressure : array_like
        Bottomhole (confining) pressure ``P_c`` [Pa], >= ``atmospheric_pressure``.
    differential_pressure : array_like
        ``dP`` [Pa]. The seed writes ``dP = P_c - P_atm`` for the laboratory cell, where the
        pore pressure is atmospheric; downhole the correlation's own definition applies,
        ``dP = P_c - P_pore``, which is what this argument takes.
    a, b : float
        Rock constants [Pa]: ``a`` grows with the friction angle, ``b`` with permeability and
        drainage (fitted to laboratory tests).
    atmospheric_pressure : float
        [Pa].
    """
    u = as_array("ucs", ucs, lo=0.0, unit="Pa", ndim=None)
    p_atm = as_scalar("atmospheric_pressure", atmospheric_pressure, lo=0.0, lo_open=True, unit="Pa")
    pc = as_array("confining_pressure", confining_pressure, lo=p_atm, unit="Pa", ndim=None)
    dp = as_array("differential_pressure", differential_pressure, unit="Pa", ndim=None)
    out = u + (float(a) + float(b) * dp / pc) * np.log(pc / p_atm)
    return float(out) if out.ndim == 0 else out
