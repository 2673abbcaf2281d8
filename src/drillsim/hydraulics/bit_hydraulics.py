"""Bit hydraulics: hydraulic power, power per area, jet impact force, and nozzles chosen to
maximise one of them (Bourgoyne et al., *Applied Drilling Engineering*, 1986, 4.9; seed 5).

At the nozzles the mud leaves at ``v_n = C_d sqrt(2 dP_b / rho)``::

    HHP_b = dP_b Q                          hydraulic power at the bit [W]
    HSI   = HHP_b / (pi d_b^2 / 4)          per area of hole [W/m^2]
    F_j   = rho Q v_n = C_d Q sqrt(2 rho dP_b)   jet impact force [N]

In field units these are ``dP q / 1714`` [hp] and ``0.01823 C_d q sqrt(rho dP)`` [lbf] (psi,
gpm, ppg). With the pumps at their pressure ``p_max`` and the parasitic (string, annulus,
surface, motor) losses growing as ``Q^m``, the bit's share of ``p_max`` that maximises
the hydraulic power is ``m / (m + 1)`` and the one that maximises the impact force
``m / (m + 2)``, at the flow rate where the parasitic loss is the rest; ``m = 1.75`` is the
turbulent value.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from drillsim._validate import as_scalar

__all__ = [
    "NozzleChoice",
    "bit_hydraulic_power",
    "hydraulic_power_per_area",
    "jet_impact_force",
    "nozzle_sizes",
    "optimum_nozzles",
]

#: Jet nozzles are sized in whole 32nds of an inch, from 7/32 to 32/32 in as bit makers stock
#: them (IADC; Bourgoyne et al. 1986, 4.9)
NOZZLE_SIZES_32NDS = range(7, 33)


def bit_hydraulic_power(flow_rate: float, bit_pressure_drop: float) -> float:
    """Hydraulic power spent at the bit ``dP_b Q`` [W].

    Parameters
    ----------
    flow_rate : float
        [m^3/s], >= 0.
    bit_pressure_drop : float
        [Pa], >= 0.

    Examples
    --------
    500 gpm through a 1,000 psi bit: 1000 x 500 / 1714 = 291.7 hp

    >>> round(bit_hydraulic_power(500 * 3.785411784e-3 / 60, 1000 * 6894.757293168) / 745.69987, 1)
    291.7
    """
    q = as_scalar("flow_rate", flow_rate, lo=0.0, hi=1.0, unit="m^3/s")
    dp = as_scalar("bit_pressure_drop", bit_pressure_drop, lo=0.0, hi=1e8, unit="Pa")
    return q * dp


def hydraulic_power_per_area(power: float, bit_diameter: float) -> float:
    """Bit hydraulic power per area of hole, HSI [W/m^2] (``hp/in^2`` in the field)."""
    p = as_scalar("power", power, lo=0.0, unit="W")
    d = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, hi=2.0, unit="m")
    return p / (math.pi / 4.0 * d * d)


def jet_impact_force(
    flow_rate: float, density: float, bit_pressure_drop: float, discharge_coefficient=0.95
) -> float:
    """Force of the jets on the bottom of the hole ``C_d Q sqrt(2 rho dP_b)`` [N].

    Examples
    --------
    500 gpm of 10 ppg mud through a 1,000 psi bit, C_d 0.95: the field formula gives
    0.01823 x 0.95 x 500 x sqrt(10 x 1000) = 865.9 lbf, to its constant's four figures

    >>> round(jet_impact_force(500 * 3.785411784e-3 / 60, 1198.264, 1000 * 6894.757293168)
    ...       / 4.4482216152605, 1)
    866.0
    """
    q = as_scalar("flow_rate", flow_rate, lo=0.0, hi=1.0, unit="m^3/s")
    rho = as_scalar("density", density, lo=500.0, hi=3000.0, unit="kg/m^3")
    dp = as_scalar("bit_pressure_drop", bit_pressure_drop, lo=0.0, hi=1e8, unit="Pa")
    cd = as_scalar("discharge_coefficient", discharge_coefficient, lo=0.0, lo_open=True, hi=1.0)
    return cd * q * math.sqrt(2.0 * rho * dp)


class NozzleChoice(NamedTuple):
    """The nozzles :func:`optimum_nozzles` chooses, and the flow they are chosen for."""

    criterion: str  # "power" or "impact"
    flow_rate: float  # [m^3/s]
    bit_pressure_drop: float  # [Pa]
    total_flow_area: float  # [m^2]
    nozzle_diameter: float  # [m], each of n_nozzles


def optimum_nozzles(
    parasitic_loss,
    max_pressure: float,
    density: float,
    *,
    criterion: str = "power",
    exponent: float = 1.75,
    n_nozzles: int = 3,
    discharge_coefficient: float = 0.95,
    max_flow: float = 1.0,
) -> NozzleChoice:
    """Nozzles that maximise the bit's hydraulic power or its jet impact at the pumps' pressure.

    Parameters
    ----------
    parasitic_loss : callable
        ``parasitic_loss(Q) -> Pa``: every circulating loss but the bit's, at a flow [m^3/s]
        (e.g. :class:`~drillsim.hydraulics.CirculatingSystem` with no nozzles).
    max_pressure : float
        The pumps' pressure [Pa].
    density : float
        [kg/m^3].
    criterion : {"power", "impact"}
    exponent : float
        ``m`` of the parasitic loss ``~ Q^m`` [-] (1.75 turbulent).
    n_nozzles : int
        Nozzles of one size sharing the flow area.
    discharge_coefficient : float
    max_flow : float
        The pumps' flow rating [m^3/s]: the optimum flow is capped there.

    Returns
    -------
    NozzleChoice
        The flow, bit pressure drop, total flow area and nozzle diameter [SI].
    """
    if criterion not in ("power", "impact"):
        raise ValueError(f"criterion must be 'power' or 'impact'; got {criterion!r}")
    p_max = as_scalar("max_pressure", max_pressure, lo=0.0, lo_open=True, hi=2e8, unit="Pa")
    rho = as_scalar("density", density, lo=500.0, hi=3000.0, unit="kg/m^3")
    m = as_scalar("exponent", exponent, lo=1.0, hi=2.0)
    cd = as_scalar("discharge_coefficient", discharge_coefficient, lo=0.0, lo_open=True, hi=1.0)
    share = m / (m + 1.0) if criterion == "power" else m / (m + 2.0)
    target = (1.0 - share) * p_max  # the parasitic loss at the optimum flow
    lo, hi = 0.0, float(max_flow)
    if parasitic_loss(hi) <= target:
        q = hi  # the pumps' flow rating comes first
    else:
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if parasitic_loss(mid) < target else (lo, mid)
        q = 0.5 * (lo + hi)
    dp_bit = p_max - parasitic_loss(q)
    if dp_bit <= 0:
        raise ValueError("the parasitic losses alone exceed max_pressure: no flow for the bit")
    tfa = math.sqrt(rho * q * q / (2.0 * cd * cd * dp_bit))
    d = math.sqrt(4.0 * tfa / (math.pi * n_nozzles))
    return NozzleChoice(criterion, q, dp_bit, tfa, d)


def nozzle_sizes(total_flow_area: float, n_nozzles: int = 3) -> tuple[int, ...]:
    """The nozzles to put in a bit for a total flow area: ``n_nozzles`` sizes in whole 32nds
    of an inch, at most 1/32 in apart, whose flow area is the nearest to it.

    An optimum (:func:`optimum_nozzles`) is a flow area; a bit takes nozzles of whole 32nds
    (:data:`NOZZLE_SIZES_32NDS`), and a driller mixes two neighbouring sizes to come near the
    area (``2 x 10 + 1 x 9``), as the nozzle tables of Bourgoyne et al. (1986, 4.9) do.

    Parameters
    ----------
    total_flow_area : float
        [m^2], > 0.
    n_nozzles : int
        Nozzles in the bit, 1 to 12 (a roller-cone bit has 3, a PDC bit up to about 9).

    Returns
    -------
    tuple of int
        The sizes [1/32 in], smallest first.

    Raises
    ------
    ValueError
        The area is under that of ``n_nozzles`` 7/32 in nozzles or over that of 32/32 in
        ones by more than half a size: no set of stocked nozzles gives it.

    Examples
    --------
    Three 12/32 in nozzles have 0.3313 in^2; 0.218 in^2 is nearest 9-10-10 (0.2155 in^2)

    >>> nozzle_sizes(0.3313 * 0.0254**2), nozzle_sizes(0.218 * 0.0254**2)
    ((12, 12, 12), (9, 10, 10))
    """
    area = as_scalar("total_flow_area", total_flow_area, lo=0.0, lo_open=True, unit="m^2")
    if isinstance(n_nozzles, bool) or not isinstance(n_nozzles, int) or not 1 <= n_nozzles <= 12:
        raise ValueError(f"n_nozzles must be a whole number in [1, 12]; got {n_nozzles!r}")
    unit = math.pi / 4.0 * (0.0254 / 32.0) ** 2  # the area of a 1/32 in circle [m^2]
    smallest, largest = NOZZLE_SIZES_32NDS[0], NOZZLE_SIZES_32NDS[-1]
    each = math.sqrt(area / unit / n_nozzles)  # one size for all [1/32 in]
    if each < smallest - 0.5 or each > largest + 0.5:
        raise ValueError(
            f"total_flow_area {area / 0.0254**2:.4g} in^2 needs {n_nozzles} nozzles of "
            f"{each:.1f}/32 in each, outside the {smallest}/32 to {largest}/32 in stocked: "
            f"use {'fewer' if each < smallest else 'more'} nozzles"
        )
    best = None
    for k in range(max(math.floor(each) - 1, smallest), min(math.floor(each) + 1, largest) + 1):
        for j in range(n_nozzles + 1 if k < largest else 1):  # j of size k + 1, the rest k
            sizes = (k,) * (n_nozzles - j) + (k + 1,) * j
            miss = abs(sum(x * x for x in sizes) * unit - area)
            if best is None or miss < best[0]:
                best = (miss, sizes)
    return best[1]
