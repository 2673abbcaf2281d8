"""Formations: the rock the well drills through, by depth."""

from __future__ import annotations

from dataclasses import dataclass

from drillsim._validate import as_scalar

__all__ = ["Formation", "formation_at"]


@dataclass(frozen=True)
class Formation:
    """One formation.

    Attributes
    ----------
    name : str
    top_tvd : float
        True vertical depth of the top [m].
    ucs : float
        Unconfined compressive strength [Pa].
    friction_angle : float
        Internal friction angle [deg].
    pore_gradient : float
        Pore pressure as an equivalent density [kg/m^3].
    fracture_gradient : float
        Fracture pressure as an equivalent density [kg/m^3].
    aggressiveness : float
        Formation aggressiveness of the Drillbotics bit model [-].
    abrasiveness : float
        Relative abrasiveness scaling the bit wear coefficient [-].
    walk_rate : float
        Formation walk tendency [deg/30 m] (positive: to the right).
    """

    name: str
    top_tvd: float
    ucs: float
    friction_angle: float
    pore_gradient: float = 1030.0
    fracture_gradient: float = 1800.0
    aggressiveness: float = 1.0
    abrasiveness: float = 1.0
    walk_rate: float = 0.0

    def __post_init__(self):
        label = f"formation {self.name!r}"
        as_scalar(f"{label}.top_tvd", self.top_tvd, lo=0.0, unit="m")
        as_scalar(f"{label}.ucs", self.ucs, lo=0.0, lo_open=True, hi=400e6, unit="Pa")
        as_scalar(
            f"{label}.friction_angle",
            self.friction_angle,
            lo=0.0,
            hi=60.0,
            hi_open=True,
            unit="deg",
        )
        as_scalar(f"{label}.pore_gradient", self.pore_gradient, lo=800.0, hi=2600.0, unit="kg/m^3")
        as_scalar(
            f"{label}.fracture_gradient",
            self.fracture_gradient,
            lo=self.pore_gradient,
            lo_open=True,
            hi=3000.0,
            unit="kg/m^3",
        )
        as_scalar(f"{label}.aggressiveness", self.aggressiveness, lo=0.0, lo_open=True, hi=5.0)
        as_scalar(f"{label}.abrasiveness", self.abrasiveness, lo=0.0, hi=10.0)
        as_scalar(f"{label}.walk_rate", self.walk_rate, lo=-5.0, hi=5.0, unit="deg/30m")


def formation_at(formations, tvd: float):
    """The formation at a true vertical depth [m]: the deepest whose ``top_tvd`` is above it.

    ``formations`` are listed from the top down (any objects with a ``top_tvd`` [m]); above the
    first top the first formation is returned.

    Examples
    --------
    >>> rocks = [Formation("shale", 0.0, 20e6, 22.0), Formation("sand", 1500.0, 40e6, 32.0)]
    >>> formation_at(rocks, 1499.9).name, formation_at(rocks, 1500.0).name
    ('shale', 'sand')
    """
    current = formations[0]
    for f in formations:
        if f.top_tvd <= tvd:
            current = f
    return current
