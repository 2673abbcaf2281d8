"""The drilled hole: its path grown from the bit, and the survey of it (the truth).

The hole is extended from the bit each step: the direction bends as the tool, the bit and the
rock make it (seed 8's tool response in vector form), and the position follows the arc of
minimum curvature from the old tangent to the new one. A station is kept every metre.
"""

from __future__ import annotations

import bisect
import math

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim.directional.response import turn_kernel
from drillsim.trajectory import (
    Survey,
    direction_angles,
    minimum_curvature,
    unit_tangent,
)

__all__ = ["STATION_SPACING", "Hole", "extend_kernel"]

#: A station of the drilled path is kept every this much new hole [m].
STATION_SPACING = 1.0


@numba.njit(cache=CACHE, error_model="numpy")
def extend_kernel(tx, ty, tz, px, py, pz, length, steering_ratio, tool_dls, toolface, walk, drop):
    """One step of hole growth over plain floats: the new unit tangent and position.

    The tangent turns as :func:`drillsim.directional.response.advance_direction` turns it (the
    toolface frame of :func:`drillsim.directional.toolface.toolface_frame`, the walk to the
    right and the drop to the low side, both scaled by ``sin(Inc)``), and the position follows
    the arc of minimum curvature from the old tangent to the new one::

        p_new = p + (L / 2) RF (t + t_new),    RF = tan(beta / 2) / (beta / 2)

    with ``beta`` the angle between the tangents (the turn is
    :func:`drillsim.directional.response.turn_kernel`'s). The same arithmetic as those vector
    functions in scalars, compiled, for the step's hot path; it agrees with them to round-off
    (tested; the sums of squares are taken in order, where numpy's dot may fuse them).

    Parameters
    ----------
    tx, ty, tz : float
        Unit tangent (north, east, down) [-].
    px, py, pz : float
        Position of the bit (north, east, TVD) [m].
    length : float
        Drilled length [m], >= 0.
    steering_ratio : float
        [-], in [0, 1].
    tool_dls, walk, drop : float
        [deg/30 m].
    toolface : float
        [deg].

    Returns
    -------
    tuple of float
        The new tangent (north, east, down) [-] and position (north, east, TVD) [m].
    """
    ux, uy, uz = turn_kernel(tx, ty, tz, length, steering_ratio, tool_dls, toolface, walk, drop)
    # minimum-curvature step for the course from the old to the new tangent
    dot = max(-1.0, min(1.0, tx * ux + ty * uy + tz * uz))
    beta = math.acos(dot)
    rf = 1.0 if beta < 1e-8 else math.tan(beta / 2) / (beta / 2)
    f = 0.5 * length * rf
    return ux, uy, uz, px + f * (tx + ux), py + f * (ty + uy), pz + f * (tz + uz)


class Hole:
    """The hole as drilled, from the stations above the casing shoe to the bit.

    Parameters
    ----------
    above : Survey
        The hole above the start (the plan's stations to the casing shoe).
    total_depth : float
        The planned TD [m]: a station is kept there too.

    Attributes
    ----------
    md, inc, azi : list of float
        The stations, every metre [m, deg, deg].
    depth : float
        Measured depth of the bit [m].
    xyz : tuple of float
        The bit's position (north, east, TVD) [m].
    """

    def __init__(self, above: Survey, total_depth: float):
        self.total_depth = total_depth
        self.md = list(above.md)
        self.inc = list(above.inc)
        self.azi = list(above.azi)
        # the bit's position and the hole's tangent there, as floats: the compiled step takes
        # and gives floats, and the step's readings read them every step
        self.xyz = (float(above.north[-1]), float(above.east[-1]), float(above.tvd[-1]))
        self._tangent = tuple(float(x) for x in unit_tangent(above.inc[-1], above.azi[-1]))
        self.depth = float(above.md[-1])

    @property
    def position(self) -> np.ndarray:
        """The bit's position (north, east, TVD) [m] (a new array: :attr:`xyz` as floats)."""
        return np.array(self.xyz)

    @property
    def tangent(self) -> np.ndarray:
        """The hole's unit tangent at the bit (north, east, down) [-] (a new array)."""
        return np.array(self._tangent)

    def extend(
        self,
        length: float,
        steering_ratio: float,
        tool_dls: float,
        toolface: float,
        walk: float,
        drop: float,
    ) -> None:
        """Grow the hole by ``length`` [m] from the bit.

        Parameters
        ----------
        length : float
            [m], > 0.
        steering_ratio : float
            [-], in [0, 1].
        tool_dls : float
            The tool's dogleg capacity [deg/30 m].
        toolface : float
            [deg].
        walk, drop : float
            The formation's walk rate and the BHA's drop tendency [deg/30 m].
        """
        ux, uy, uz, px, py, pz = extend_kernel(
            *self._tangent, *self.xyz,
            float(length), float(steering_ratio), float(tool_dls), float(toolface),
            float(walk), float(drop),
        )  # fmt: skip
        self._tangent = (ux, uy, uz)
        self.xyz = (px, py, pz)
        self.depth += length
        if self.depth - self.md[-1] >= STATION_SPACING or self.depth >= self.total_depth:
            inc, azi = direction_angles(self._tangent)
            self.md.append(self.depth)
            self.inc.append(inc)
            self.azi.append(azi)

    def inc_azi_at(self, md: float) -> tuple[float, float]:
        """The hole's true inclination and azimuth at a measured depth [deg]."""
        # bisect on the list itself: converting the growing list to an array every step made
        # the step's cost grow with the hole (same index as numpy's searchsorted, side left)
        k = bisect.bisect_left(self.md, md)
        k = min(max(k, 0), len(self.md) - 1)
        return self.inc[k], self.azi[k]

    @property
    def inc_azi(self) -> tuple[float, float]:
        """Inclination and azimuth at the bit [deg]."""
        return direction_angles(self._tangent)

    def survey(self, name: str = "drilled") -> Survey:
        """The hole's stations (every metre) by minimum curvature."""
        return minimum_curvature(
            np.array(self.md), np.array(self.inc), np.array(self.azi), name=name
        )
