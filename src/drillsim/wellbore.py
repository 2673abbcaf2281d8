"""Hole description: cased and open-hole sections by measured depth.

Shared by torque & drag (friction factors, cased vs open), buckling (radial clearance) and
hydraulics (annulus diameter and wall roughness).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_array, as_scalar

__all__ = ["HoleSection", "Wellbore"]


@dataclass(frozen=True)
class HoleSection:
    """One section of hole, from ``top`` to ``bottom`` measured depth [m].

    Attributes
    ----------
    top, bottom : float
        Measured depths [m].
    diameter : float
        Inner diameter of the casing, or the open-hole (bit) diameter [m].
    cased : bool
        True for casing or liner, False for open hole.
    friction : float
        Sliding friction factor between string and wall [-], in [0, 1].
    name : str
    """

    top: float
    bottom: float
    diameter: float
    cased: bool
    friction: float
    name: str = ""

    def __post_init__(self):
        label = self.name or ("casing" if self.cased else "open hole")
        as_scalar(f"{label}.top", self.top, lo=0.0, unit="m")
        as_scalar(f"{label}.bottom", self.bottom, lo=self.top, lo_open=True, unit="m")
        as_scalar(f"{label}.diameter", self.diameter, lo=0.0, lo_open=True, unit="m")
        as_scalar(f"{label}.friction", self.friction, lo=0.0, hi=1.0)


@dataclass(frozen=True)
class Wellbore:
    """Hole sections from the surface down, contiguous, without gaps.

    The deepest section is taken to extend to any depth drilled below its bottom (the open
    hole grows as the well is drilled).
    """

    sections: tuple[HoleSection, ...]

    def __post_init__(self):
        secs = tuple(sorted(self.sections, key=lambda s: s.top))
        if not secs:
            raise ValueError("wellbore needs at least one section")
        if secs[0].top > 0:
            raise ValueError(f"wellbore sections must start at md 0, first starts at {secs[0].top}")
        for a, b in itertools.pairwise(secs):
            if abs(a.bottom - b.top) > 1e-6:
                raise ValueError(
                    f"wellbore sections must be contiguous: {a.name or 'section'} ends at "
                    f"{a.bottom} m, the next starts at {b.top} m"
                )
        object.__setattr__(self, "sections", secs)

    @classmethod
    def simple(
        cls,
        shoe_md: float,
        casing_id: float,
        hole_diameter: float,
        cased_friction: float = 0.25,
        open_friction: float = 0.35,
        total_depth: float = 10_000.0,
    ) -> Wellbore:
        """Casing to ``shoe_md`` then open hole [m]; friction factors [-]."""
        return cls(
            (
                HoleSection(0.0, shoe_md, casing_id, True, cased_friction, "casing"),
                HoleSection(
                    shoe_md,
                    max(total_depth, shoe_md + 1.0),
                    hole_diameter,
                    False,
                    open_friction,
                    "open hole",
                ),
            )
        )

    @property
    def shoe_md(self) -> float:
        """Measured depth of the deepest casing shoe [m] (0 if none)."""
        cased = [s.bottom for s in self.sections if s.cased]
        return max(cased) if cased else 0.0

    def _index(self, md) -> np.ndarray:
        md = as_array("md", md, lo=0.0, unit="m", ndim=None)
        tops = np.array([s.top for s in self.sections])
        return np.clip(np.searchsorted(tops, md, side="right") - 1, 0, len(self.sections) - 1)

    def friction_at(self, md) -> np.ndarray:
        """Friction factor at measured depths [-]."""
        return np.array([s.friction for s in self.sections])[self._index(md)]

    def diameter_at(self, md) -> np.ndarray:
        """Hole (or casing inner) diameter at measured depths [m]."""
        return np.array([s.diameter for s in self.sections])[self._index(md)]

    def cased_at(self, md) -> np.ndarray:
        """True where the depth is inside casing."""
        return np.array([s.cased for s in self.sections])[self._index(md)]

    def with_friction(self, cased: float | None = None, open_hole: float | None = None):
        """A copy with the cased and/or open-hole friction factors replaced."""
        from dataclasses import replace

        return Wellbore(
            tuple(
                replace(
                    s,
                    friction=(cased if s.cased else open_hole)
                    if (cased if s.cased else open_hole) is not None
                    else s.friction,
                )
                for s in self.sections
            )
        )
