"""Minimum-curvature survey calculation (seed section 2).

Two successive stations are joined by a circular arc in one plane (Miska 2011; ISCWSA
MWD error-model report, Williamson 2000). With unit tangents ``t1``, ``t2``, course
length ``ds`` and dogleg ``beta``::

    t(inc, azi) = (sin inc cos azi, sin inc sin azi, cos inc)      # (north, east, down)
    beta        = 2 atan2(|t2 - t1|, |t2 + t1|)                     # dogleg [rad]
    RF          = tan(beta / 2) / (beta / 2)                        # ratio factor
    d(N, E, V)  = ds / 2 * RF * (t1 + t2)
    DLS         = beta / ds                                         # [rad/m]

Deviation from the seed: the seed computes the dogleg with
``beta = 2 arcsin sqrt(sin^2(dI/2) + sin I1 sin I2 sin^2(dA/2))``, which is exact but whose
arcsin loses all precision as beta approaches 180 deg. The half-angle ``atan2`` of the chord of
the two unit tangents used here is the same angle, exact to rounding over the whole range, and
needs no clipping. The ratio factor uses its Taylor series ``1 + beta^2/12 + beta^4/120`` below
1e-4 rad so that a straight course gives RF = 1 exactly instead of 0/0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim._validate import as_array, as_scalar, require_increasing

__all__ = [
    "Survey",
    "direction_angles",
    "dogleg",
    "minimum_curvature",
    "minimum_curvature_reference",
    "tangent",
    "unit_tangent",
]

_DEG = math.pi / 180.0
#: Below this dogleg [rad] the ratio factor is taken from its series (error < 1e-17).
_RF_SERIES_BELOW = 1e-4


def tangent(inc, azi) -> np.ndarray:
    """Unit tangent of the well path, shape (..., 3) in (north, east, down).

    Parameters
    ----------
    inc : array_like
        Inclination from vertical [deg], in [0, 180].
    azi : array_like
        Azimuth from north, clockwise [deg], finite.

    Examples
    --------
    >>> [round(float(x), 6) for x in tangent(90.0, 0.0)]
    [1.0, 0.0, 0.0]
    """
    inc = as_array("inc", inc, lo=0.0, hi=180.0, unit="deg", ndim=None)
    azi = as_array("azi", azi, unit="deg", ndim=None)
    return _tangent(inc, azi)


def _tangent(inc, azi) -> np.ndarray:
    """:func:`tangent` of checked angles."""
    i = np.radians(inc)
    a = np.radians(azi)
    si = np.sin(i)
    return np.stack([si * np.cos(a), si * np.sin(a), np.cos(i)], axis=-1)


def unit_tangent(inc: float, azi: float) -> np.ndarray:
    """Unit tangent (north, east, down) of one direction, for per-step use.

    The scalar form of :func:`tangent` (``math`` on floats, no broadcasting).

    Parameters
    ----------
    inc, azi : float
        Inclination and azimuth [deg].

    Examples
    --------
    >>> [round(float(x), 6) for x in unit_tangent(90.0, 90.0)]
    [0.0, 1.0, 0.0]
    """
    # per step: only what would make the tangent NaN is refused (a direction from an
    # extrapolation may stand a little outside [0, 180] deg and is still a direction)
    if not (math.isfinite(inc) and math.isfinite(azi)):
        raise ValueError(f"inc and azi must be finite numbers [deg], got {inc!r}, {azi!r}")
    i, a = math.radians(inc), math.radians(azi)
    return np.array([math.sin(i) * math.cos(a), math.sin(i) * math.sin(a), math.cos(i)])


def direction_angles(t) -> tuple[float, float]:
    """Inclination and azimuth [deg] of a unit vector (north, east, down).

    The inverse of :func:`unit_tangent`: ``inc = acos(t_down)`` (clamped to [-1, 1] against
    round-off), ``azi = atan2(t_east, t_north)`` in [0, 360).

    Examples
    --------
    >>> direction_angles([0.0, 0.0, 1.0])
    (0.0, 0.0)
    """
    north, east, down = t[0], t[1], t[2]
    # a NaN would pass the clamp as 1 (min(1.0, nan) is 1.0) and read as vertical
    if not (math.isfinite(north) and math.isfinite(east) and math.isfinite(down)):
        raise ValueError(f"t must be a finite vector (north, east, down), got {list(t[:3])}")
    inc = math.degrees(math.acos(max(-1.0, min(1.0, down))))
    azi = math.degrees(math.atan2(east, north)) % 360.0
    return inc, azi


def dogleg(inc1, azi1, inc2, azi2) -> np.ndarray:
    """Dogleg angle between two survey directions [deg].

    ``beta = 2 atan2(|t2 - t1|, |t2 + t1|)`` with ``t`` the unit tangents; equal to the seed's
    arcsin form and exact up to 180 deg.

    Examples
    --------
    >>> round(float(dogleg(10.0, 0.0, 20.0, 0.0)), 12)
    10.0
    """
    t1 = _tangent(
        as_array("inc1", inc1, lo=0.0, hi=180.0, unit="deg", ndim=None),
        as_array("azi1", azi1, unit="deg", ndim=None),
    )
    t2 = _tangent(
        as_array("inc2", inc2, lo=0.0, hi=180.0, unit="deg", ndim=None),
        as_array("azi2", azi2, unit="deg", ndim=None),
    )
    return np.degrees(
        2.0 * np.arctan2(np.linalg.norm(t2 - t1, axis=-1), np.linalg.norm(t2 + t1, axis=-1))
    )


def _ratio_factor(beta: np.ndarray) -> np.ndarray:
    small = beta < _RF_SERIES_BELOW
    safe = np.where(small, 1.0, beta)
    rf = np.tan(safe / 2.0) / (safe / 2.0)
    b2 = beta * beta
    return np.where(small, 1.0 + b2 / 12.0 + b2 * b2 / 120.0, rf)


def minimum_curvature_reference(md, inc, azi):
    """Plain numpy minimum curvature: the readable reference for the compiled kernel.

    Parameters
    ----------
    md : numpy.ndarray
        Measured depth [m].
    inc, azi : numpy.ndarray
        Inclination and azimuth [deg].

    Returns
    -------
    dtvd, dnorth, deast, beta : numpy.ndarray
        Course increments of TVD, north and east [m], and the dogleg [rad], one per course.

    Raises
    ------
    ValueError
        As :func:`minimum_curvature`: stations of unequal length, a depth that does not
        increase, an inclination outside [0, 180] deg, a value that is not finite.
    """
    md, inc, _ = _check_stations(md, inc, azi)
    azi = np.asarray(azi, dtype=float).reshape(-1)  # as given: the tangent takes any azimuth
    t = tangent(inc, azi)
    t1, t2 = t[:-1], t[1:]
    beta = 2.0 * np.arctan2(np.linalg.norm(t2 - t1, axis=1), np.linalg.norm(t2 + t1, axis=1))
    half = 0.5 * np.diff(md) * _ratio_factor(beta)
    s = t1 + t2
    return half * s[:, 2], half * s[:, 0], half * s[:, 1], beta


@numba.njit(cache=CACHE, nogil=True, error_model="numpy", inline="always")
def _course_factors(nd2, ns2):  # pragma: no cover - compiled
    """Ratio factor and dogleg [rad] of a course from ``|t2 - t1|^2`` and ``|t2 + t1|^2``.

    With ``x = tan(beta/2)`` the ratio factor is ``RF = x / atan(x)``; below x = 1e-2 its
    series in x^2 is exact to rounding (next term x^10 / 11 < 1e-20), which spares the atan of
    every nearly straight course.
    """
    x2 = nd2 / ns2
    if x2 < 1e-4:
        # atan(x)/x = 1 - x^2/3 + x^4/5 - x^6/7 + x^8/9
        ratio = 1.0 + x2 * (-1.0 / 3.0 + x2 * (0.2 + x2 * (-1.0 / 7.0 + x2 / 9.0)))
        return 1.0 / ratio, 2.0 * math.sqrt(x2) * ratio
    x = math.sqrt(x2)
    beta = 2.0 * math.atan(x)
    return 2.0 * x / beta, beta


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def mincurve_kernel(md, inc, azi, tvd0, north0, east0):  # pragma: no cover - compiled
    """One pass: input checks, positions, DLS [deg/30 m] and wrapped azimuth.

    ``status`` is 0 when all is well, 1 when an input is out of range (the caller then runs
    the detailed numpy checks for the message), ``k + 2`` when stations k-1 and k point in
    opposite directions. ``|t2 + t1|^2 = 4 - |t2 - t1|^2`` for unit tangents.
    """
    n = md.shape[0]
    tvd = np.empty(n)
    north = np.empty(n)
    east = np.empty(n)
    dls = np.empty(n)
    azw = np.empty(n)
    status = 0
    d = math.pi / 180.0
    for k in range(n):
        if not (0.0 <= inc[k] <= 180.0) or not math.isfinite(md[k]) or not math.isfinite(azi[k]):
            return tvd, north, east, dls, azw, 1
        if k > 0 and not md[k] > md[k - 1]:
            return tvd, north, east, dls, azw, 1
    tvd[0] = tvd0
    north[0] = north0
    east[0] = east0
    dls[0] = 0.0
    a0 = azi[0]
    azw[0] = a0 if 0.0 <= a0 < 360.0 else a0 % 360.0
    si = math.sin(inc[0] * d)
    ax, ay, az = si * math.cos(a0 * d), si * math.sin(a0 * d), math.cos(inc[0] * d)
    for k in range(1, n):
        ak = azi[k]
        azw[k] = ak if 0.0 <= ak < 360.0 else ak % 360.0
        si = math.sin(inc[k] * d)
        bx = si * math.cos(ak * d)
        by = si * math.sin(ak * d)
        bz = math.cos(inc[k] * d)
        dx, dy, dz = bx - ax, by - ay, bz - az
        nd2 = dx * dx + dy * dy + dz * dz
        ns2 = 4.0 - nd2
        if ns2 < 1e-12:
            return tvd, north, east, dls, azw, k + 2
        rf, beta = _course_factors(nd2, ns2)
        ds = md[k] - md[k - 1]
        h = 0.5 * ds * rf
        tvd[k] = tvd[k - 1] + h * (bz + az)
        north[k] = north[k - 1] + h * (bx + ax)
        east[k] = east[k - 1] + h * (by + ay)
        dls[k] = beta / d / ds * 30.0
        ax, ay, az = bx, by, bz
    return tvd, north, east, dls, azw, status


#: From this many stations on, minimum curvature runs on all cores (threads start in ~50 us).
PARALLEL_FROM = 20_000


@numba.njit(cache=CACHE, nogil=True, parallel=True, error_model="numpy")
def mincurve_kernel_parallel(md, inc, azi, tvd0, north0, east0):  # pragma: no cover
    """The same computation as :func:`mincurve_kernel` in three passes for many stations.

    Tangents per station and increments per course are independent and run in parallel; the
    running sum of the increments is the only sequential pass. Returns the same tuple.
    """
    n = md.shape[0]
    d = math.pi / 180.0
    tx = np.empty(n)
    ty = np.empty(n)
    tz = np.empty(n)
    azw = np.empty(n)
    bad = 0
    for k in numba.prange(n):
        if not (0.0 <= inc[k] <= 180.0) or not math.isfinite(md[k]) or not math.isfinite(azi[k]):
            bad += 1
        elif k > 0 and not md[k] > md[k - 1]:
            bad += 1
        ak = azi[k]
        azw[k] = ak if 0.0 <= ak < 360.0 else ak % 360.0
        si = math.sin(inc[k] * d)
        tx[k] = si * math.cos(ak * d)
        ty[k] = si * math.sin(ak * d)
        tz[k] = math.cos(inc[k] * d)
    tvd = np.empty(n)
    north = np.empty(n)
    east = np.empty(n)
    dls = np.empty(n)
    if bad > 0:
        return tvd, north, east, dls, azw, 1
    opposite = n
    for k in numba.prange(1, n):
        ax, ay, az = tx[k - 1], ty[k - 1], tz[k - 1]
        bx, by, bz = tx[k], ty[k], tz[k]
        dx, dy, dz = bx - ax, by - ay, bz - az
        nd2 = dx * dx + dy * dy + dz * dz
        ns2 = 4.0 - nd2
        if ns2 < 1e-12:
            opposite = min(opposite, k)
            ns2 = 1e-12
        rf, beta = _course_factors(nd2, ns2)
        ds = md[k] - md[k - 1]
        h = 0.5 * ds * rf
        tvd[k] = h * (bz + az)
        north[k] = h * (bx + ax)
        east[k] = h * (by + ay)
        dls[k] = beta / d / ds * 30.0
    if opposite < n:
        return tvd, north, east, dls, azw, opposite + 2
    tvd[0] = tvd0
    north[0] = north0
    east[0] = east0
    dls[0] = 0.0
    for k in range(1, n):
        tvd[k] += tvd[k - 1]
        north[k] += north[k - 1]
        east[k] += east[k - 1]
    return tvd, north, east, dls, azw, 0


@dataclass(frozen=True, eq=False)
class Survey:
    """A well path: survey stations and their minimum-curvature positions.

    Attributes
    ----------
    md : numpy.ndarray
        Measured depth [m].
    inc : numpy.ndarray
        Inclination [deg].
    azi : numpy.ndarray
        Azimuth [deg], in [0, 360).
    tvd, north, east : numpy.ndarray
        True vertical depth and horizontal displacements [m].
    dls : numpy.ndarray
        Dogleg severity of the course ending at each station [deg/30 m]; 0 at the first.
    reference : dict
        Positions supplied with the data (e.g. the operator's own ``tvd``, ``north``, ``east``,
        ``dls`` in a WITSML file) kept for comparison, in the same units.
    name : str
        A label.
    """

    md: np.ndarray
    inc: np.ndarray
    azi: np.ndarray
    tvd: np.ndarray
    north: np.ndarray
    east: np.ndarray
    dls: np.ndarray
    reference: dict = field(default_factory=dict)
    name: str = ""

    def __len__(self) -> int:
        return int(self.md.size)

    def __repr__(self) -> str:
        return (
            f"Survey({self.name!r}, {len(self)} stations, md {self.md[0]:.1f}-{self.md[-1]:.1f} m, "
            f"max inc {self.inc.max():.1f} deg, max dls {self.dls.max():.2f} deg/30m)"
        )

    # -- derived quantities -------------------------------------------------------------------
    @property
    def course_length(self) -> np.ndarray:
        """Length of each course [m], one per course (``len - 1`` values)."""
        return np.diff(self.md)

    @property
    def dogleg(self) -> np.ndarray:
        """Dogleg of the course ending at each station [deg]; 0 at the first."""
        out = np.zeros_like(self.md)
        out[1:] = self.dls[1:] * self.course_length / 30.0
        return out

    @property
    def dls_100ft(self) -> np.ndarray:
        """Dogleg severity [deg/100 ft]."""
        return self.dls * (100.0 * 0.3048 / 30.0)

    @property
    def build_rate(self) -> np.ndarray:
        """Rate of inclination change of the course ending at each station [deg/30 m]."""
        out = np.zeros_like(self.md)
        out[1:] = np.diff(self.inc) / self.course_length * 30.0
        return out

    @property
    def turn_rate(self) -> np.ndarray:
        """Rate of azimuth change [deg/30 m], the change wrapped to (-180, 180] deg."""
        out = np.zeros_like(self.md)
        out[1:] = _wrap180(np.diff(self.azi)) / self.course_length * 30.0
        return out

    @property
    def closure_distance(self) -> np.ndarray:
        """Horizontal distance from the origin [m]."""
        return np.hypot(self.north, self.east)

    @property
    def closure_direction(self) -> np.ndarray:
        """Azimuth of the horizontal displacement [deg] in [0, 360)."""
        return np.mod(np.degrees(np.arctan2(self.east, self.north)), 360.0)

    def vertical_section(self, azimuth: float, north0: float = 0.0, east0: float = 0.0):
        """Horizontal displacement projected on the vertical-section azimuth [m].

        Parameters
        ----------
        azimuth : float
            Vertical-section azimuth [deg].
        north0, east0 : float
            Origin of the vertical section [m].
        """
        a = math.radians(as_scalar("azimuth", azimuth))
        return (self.north - north0) * math.cos(a) + (self.east - east0) * math.sin(a)

    @property
    def positions(self) -> np.ndarray:
        """Station positions, shape (n, 3), columns (north, east, tvd) [m]."""
        return np.column_stack([self.north, self.east, self.tvd])

    # -- interpolation on the arc -------------------------------------------------------------
    def interpolate(self, md) -> Survey:
        """Stations at any measured depths, on the circular arc of each course (not linear).

        Between stations ``k`` and ``k+1`` with dogleg ``beta``, the tangent at a fraction
        ``f`` of the course is the spherical interpolation
        ``t(f) = [sin((1-f) beta) t_k + sin(f beta) t_k+1] / sin beta``, and the position is
        the minimum-curvature step from station ``k`` with that tangent -- exactly the arc.

        Parameters
        ----------
        md : float or array_like
            Measured depths [m] within ``[md[0], md[-1]]``.

        Returns
        -------
        Survey
            The interpolated stations, ``dls`` being that of the course each lies on; a
            depth on a station keeps that station's own (the course that ends there, 0 at
            the first), so that the survey interpolated at its own stations is itself.
        """
        q = as_array("md", md, lo=float(self.md[0]), hi=float(self.md[-1]), unit="m")
        k = np.clip(np.searchsorted(self.md, q, side="right") - 1, 0, len(self) - 2)
        ds = self.md[k + 1] - self.md[k]
        f = np.where(ds > 0, (q - self.md[k]) / np.where(ds > 0, ds, 1.0), 0.0)
        # the tangents and doglegs of the courses asked for only, not of every station (a
        # growing hole's survey has thousands; elementwise, the same numbers as tangent() of
        # every station and the dogleg property, dls x course length / 30)
        t1 = tangent(self.inc[k], self.azi[k])
        t2 = tangent(self.inc[k + 1], self.azi[k + 1])
        beta = np.radians(self.dls[k + 1] * (self.md[k + 1] - self.md[k]) / 30.0)
        sb = np.sin(beta)
        straight = beta < 1e-9
        w1 = np.where(straight, 1.0 - f, np.sin((1.0 - f) * beta) / np.where(straight, 1.0, sb))
        w2 = np.where(straight, f, np.sin(f * beta) / np.where(straight, 1.0, sb))
        tq = w1[:, None] * t1 + w2[:, None] * t2
        tq /= np.linalg.norm(tq, axis=1)[:, None]
        sub = f * beta
        half = 0.5 * (q - self.md[k]) * _ratio_factor(sub)
        s = t1 + tq
        inc = np.degrees(np.arccos(np.clip(tq[:, 2], -1.0, 1.0)))
        azi = np.mod(np.degrees(np.arctan2(tq[:, 1], tq[:, 0])), 360.0)
        # A vertical tangent has no azimuth: keep the station's own.
        vertical = np.hypot(tq[:, 0], tq[:, 1]) < 1e-12
        azi = np.where(vertical, self.azi[k], azi)
        dls = self.dls[k + 1].copy()
        j = np.minimum(np.searchsorted(self.md, q, side="left"), len(self) - 1)
        on = self.md[j] == q
        dls[on] = self.dls[j[on]]
        return Survey(
            md=q,
            inc=inc,
            azi=azi,
            tvd=self.tvd[k] + half * s[:, 2],
            north=self.north[k] + half * s[:, 0],
            east=self.east[k] + half * s[:, 1],
            dls=dls,
            name=self.name,
        )

    def resample(self, step: float) -> Survey:
        """Stations every ``step`` metres of MD (plus the last), on the arcs [m]."""
        step = as_scalar("step", step, lo=0.0, lo_open=True, unit="m")
        md = np.arange(self.md[0], self.md[-1], step)
        md = np.append(md, self.md[-1]) if md[-1] < self.md[-1] else md
        return self.interpolate(md)

    def to_frame(self):
        """The stations as a :class:`pandas.DataFrame` with units in the column names."""
        import pandas as pd

        return pd.DataFrame(
            {
                "md [m]": self.md,
                "inc [deg]": self.inc,
                "azi [deg]": self.azi,
                "tvd [m]": self.tvd,
                "north [m]": self.north,
                "east [m]": self.east,
                "dls [deg/30m]": self.dls,
            }
        )


def _wrap180(angle):
    """Wrap an angle difference to (-180, 180] deg."""
    return 180.0 - np.mod(180.0 - angle, 360.0)


def _check_stations(md, inc, azi):
    md = as_array("md", md, unit="m", min_size=1)
    inc = as_array("inc", inc, lo=0.0, hi=180.0, unit="deg")
    azi = as_array("azi", azi, unit="deg")
    if not (md.size == inc.size == azi.size):
        raise ValueError(
            f"md, inc and azi must have the same length, got {md.size}, {inc.size}, {azi.size}"
        )
    require_increasing("md", md)
    return md, inc, np.mod(azi, 360.0)


def minimum_curvature(
    md, inc, azi, tvd0: float = 0.0, north0: float = 0.0, east0: float = 0.0, *, name: str = ""
) -> Survey:
    """Positions and dogleg severity of survey stations by the minimum-curvature method.

    Parameters
    ----------
    md : array_like
        Measured depth of each station [m], strictly increasing.
    inc : array_like
        Inclination [deg], in [0, 180].
    azi : array_like
        Azimuth [deg] (any value; wrapped to [0, 360)).
    tvd0, north0, east0 : float
        Position of the first station (tie-in) [m].
    name : str
        Label of the survey.

    Returns
    -------
    Survey
        With ``md, inc, azi, tvd, north, east`` and ``dls`` [deg/30 m] of the course ending at
        each station (0 at the first).

    Raises
    ------
    ValueError
        For non-increasing md, inclination outside [0, 180] deg, NaN, mismatched lengths, or
        two stations pointing in opposite directions (a 180 deg dogleg has no arc).

    Notes
    -----
    Seed section 2 (Miska 2011); see the module docstring for the equations. Exact for a zero
    dogleg (ratio factor 1), for inclinations above 90 deg and across the north azimuth (the
    tangent vectors know no wrap). Valid for any dogleg below 180 deg. From
    :data:`PARALLEL_FROM` stations on, the compiled kernel runs on all cores.

    Examples
    --------
    A quarter circle of radius 100 m built from vertical to horizontal:

    >>> s = minimum_curvature([0.0, 50.0 * math.pi], [0.0, 90.0], [0.0, 0.0])
    >>> round(float(s.tvd[-1]), 6), round(float(s.north[-1]), 6), round(float(s.dls[-1]), 4)
    (100.0, 100.0, 17.1887)
    """
    md = np.ascontiguousarray(md, dtype=float)
    inc = np.ascontiguousarray(inc, dtype=float)
    azi = np.ascontiguousarray(azi, dtype=float)
    if md.ndim != 1 or md.shape != inc.shape or md.shape != azi.shape or md.size == 0:
        _check_stations(md, inc, azi)  # raises with the reason
    tvd0 = as_scalar("tvd0", tvd0, unit="m")
    north0 = as_scalar("north0", north0, unit="m")
    east0 = as_scalar("east0", east0, unit="m")
    kernel = mincurve_kernel_parallel if md.size >= PARALLEL_FROM else mincurve_kernel
    tvd, north, east, dls, azi_wrapped, status = kernel(md, inc, azi, tvd0, north0, east0)
    if status == 1:
        _check_stations(md, inc, azi)  # raises with the argument, value and range
    if status >= 2:
        k = status - 2
        raise ValueError(
            f"inc/azi: stations {k - 1} and {k} point in opposite directions (dogleg "
            "180 deg); no circular arc joins them"
        )
    return Survey(md, inc, azi_wrapped, tvd, north, east, dls, name=name)
