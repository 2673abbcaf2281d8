"""Soft-string torque & drag (seed 3.1; Johancsik, Friesen & Dawson, SPE 11380, 1984).

Each course between two survey stations is one element, in continuous contact with the wall.
Working from the bit to the surface, with ``F`` the axial (effective) tension at the lower end
of the element, ``W = w_b ds`` its buoyed weight, ``mu`` the friction factor::

    Fn  = [(F da sin(inc_m))^2 + (F di + W sin(inc_m))^2]^(1/2)      # normal force [N]
    F  += W cos(inc_m) +/- mu c Fn                                    # tension increment
    M  += mu c Fn r                                                   # torque increment

``+`` picking up, ``-`` slacking off; when rotating, all the friction goes into torque and none
into drag. ``c`` is the seed's correction coefficient (default 1) for the soft-string model's
known over-estimate of contact forces.

On the sign of ``di``: Johancsik's ``di`` and ``da`` are the changes of inclination and azimuth
from the lower end of the element (where ``F`` acts) to its upper end, as the calculation runs
bottom-up. Read as the increase with depth the sign of ``F di`` would be reversed, and a build
section in tension would press harder on the low side instead of being lifted off it. This
implementation uses the same equation in vector form, which has no sign to misread and which
also stays exact where the azimuth is undefined (vertical hole)::

    Fn = | F (t_low - t_up) + W (e_z - (e_z . t_m) t_m) |

with ``t`` the unit tangents and ``e_z`` pointing down; its magnitude equals Johancsik's to
first order in the dogleg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim._validate import as_scalar, per_course
from drillsim.trajectory.survey import _check_stations, _tangent

__all__ = [
    "MODES",
    "TorqueDragResult",
    "course_geometry",
    "torque_drag",
    "torque_drag_modes",
    "torque_drag_reference",
]

#: Axial friction sign and whether the string rotates, per mode.
MODES: dict[str, tuple[float, bool]] = {
    "pickup": (1.0, False),
    "slackoff": (-1.0, False),
    "rotating": (0.0, True),
    "drilling": (0.0, True),
    "sliding": (-1.0, False),
}


@dataclass(frozen=True, eq=False)
class TorqueDragResult:
    """Loads along the string for one operating mode.

    Attributes
    ----------
    md : numpy.ndarray
        Measured depth of each station [m], index 0 at the surface.
    tension : numpy.ndarray
        Effective axial tension at each station [N] (negative = compression).
    torque : numpy.ndarray
        Torque at each station [N.m].
    normal_force : numpy.ndarray
        Contact force of each course [N] (one per course).
    hookload : float
        Tension at the surface [N].
    surface_torque : float
        Torque at the surface [N.m].
    mode : str
    """

    md: np.ndarray
    tension: np.ndarray
    torque: np.ndarray
    normal_force: np.ndarray
    hookload: float
    surface_torque: float
    mode: str

    @property
    def neutral_point(self) -> float:
        """Shallowest measured depth where the effective tension crosses zero [m].

        NaN if the whole string is in tension (no compression anywhere).
        """
        t = self.tension
        neg = np.flatnonzero(t < 0.0)
        if neg.size == 0:
            return math.nan
        k = int(neg[0])
        if k == 0:
            return float(self.md[0])
        # linear between the last station in tension and the first in compression
        f = t[k - 1] / (t[k - 1] - t[k])
        return float(self.md[k - 1] + f * (self.md[k] - self.md[k - 1]))

    def to_frame(self):
        """Stations as a :class:`pandas.DataFrame` with units in the column names."""
        import pandas as pd

        return pd.DataFrame(
            {"md [m]": self.md, "tension [N]": self.tension, "torque [N.m]": self.torque}
        )


def course_geometry(inc, azi):
    """Per-course geometry the soft-string recursion needs.

    Parameters
    ----------
    inc, azi : numpy.ndarray
        Station inclination and azimuth [deg].

    Returns
    -------
    aa, ag, gg, cos_m : numpy.ndarray
        With ``a = t_low - t_up`` and ``g = e_z - (e_z . t_m) t_m`` per course: ``a.a``,
        ``a.g``, ``g.g`` (so that ``Fn^2 = F^2 aa + 2 F W ag + W^2 gg``) and ``cos(inc_m)``, the
        axial component of gravity along the mean tangent ``t_m``.
    """
    t = _tangent(inc, azi)
    t_up, t_low = t[:-1], t[1:]
    a = t_low - t_up
    tm = t_up + t_low
    norm = np.linalg.norm(tm, axis=1)
    tm = tm / np.where(norm > 0, norm, 1.0)[:, None]
    cos_m = tm[:, 2]
    g = np.array([0.0, 0.0, 1.0]) - cos_m[:, None] * tm
    return (a * a).sum(1), (a * g).sum(1), (g * g).sum(1), cos_m


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def geometry_kernel(inc, azi):  # pragma: no cover - compiled twin of course_geometry
    nc = inc.shape[0] - 1
    aa = np.empty(nc)
    ag = np.empty(nc)
    gg = np.empty(nc)
    cz = np.empty(nc)
    d = math.pi / 180.0
    s = math.sin(inc[0] * d)
    ux, uy, uz = s * math.cos(azi[0] * d), s * math.sin(azi[0] * d), math.cos(inc[0] * d)
    for k in range(nc):
        s = math.sin(inc[k + 1] * d)
        lx = s * math.cos(azi[k + 1] * d)
        ly = s * math.sin(azi[k + 1] * d)
        lz = math.cos(inc[k + 1] * d)
        ax, ay, az = lx - ux, ly - uy, lz - uz
        mx, my, mz = lx + ux, ly + uy, lz + uz
        nm = math.sqrt(mx * mx + my * my + mz * mz)
        if nm > 0.0:
            mx, my, mz = mx / nm, my / nm, mz / nm
        gx, gy, gz = -mz * mx, -mz * my, 1.0 - mz * mz  # e_z - (e_z . t_m) t_m
        aa[k] = ax * ax + ay * ay + az * az
        ag[k] = ax * gx + ay * gy + az * gz
        gg[k] = gx * gx + gy * gy + gz * gz
        cz[k] = mz
        ux, uy, uz = lx, ly, lz
    return aa, ag, gg, cz


@numba.njit(cache=CACHE, nogil=True, error_model="numpy", inline="always")
def _course(f, m, k, md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating):
    # pragma: no cover - compiled; one course of the bottom-up recursion, shared by the kernels
    wk = w[k] * (md[k + 1] - md[k])
    q = f * f * aa[k] + 2.0 * f * wk * ag[k] + wk * wk * gg[k]
    fn = corr * math.sqrt(q if q > 0.0 else 0.0)
    f = f + wk * cos_m[k] + sign * mu[k] * fn
    if rotating:
        m = m + mu[k] * fn * r[k]
    return f, m, fn


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def td_kernel(md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating, f_bit, m_bit):
    # pragma: no cover - compiled; torque_drag_reference is the readable twin
    nc = md.shape[0] - 1
    tension = np.empty(nc + 1)
    torque = np.empty(nc + 1)
    normal = np.empty(nc)
    tension[nc] = f_bit
    torque[nc] = m_bit
    f = f_bit
    m = m_bit
    for k in range(nc - 1, -1, -1):
        f, m, normal[k] = _course(f, m, k, md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating)
        tension[k] = f
        torque[k] = m
    return tension, torque, normal


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def td_surface_kernel(md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating, f_bit, m_bit):
    """``td_kernel``'s tension and torque at the surface alone [N, N.m], the same recursion
    without the three arrays it fills and returns (the simulator's per-step hookload and
    surface torque: a third of the call's cost was building and returning them)."""
    # pragma: no cover - compiled
    f = f_bit
    m = m_bit
    for k in range(md.shape[0] - 2, -1, -1):
        f, m, _ = _course(f, m, k, md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating)
    return f, m


def torque_drag_reference(md, inc, azi, w, mu, r, corr, sign, rotating, f_bit, m_bit):
    """Plain numpy/Python twin of the compiled kernel (same arguments, same results).

    Geometry from :func:`course_geometry`, then the bottom-up recursion of the module
    docstring; returns ``(tension, torque, normal_force)``.
    """
    aa, ag, gg, cos_m = course_geometry(inc, azi)
    ds = np.diff(md)
    nc = len(ds)
    tension = np.empty(nc + 1)
    torque = np.empty(nc + 1)
    normal = np.empty(nc)
    f, m = f_bit, m_bit
    tension[nc], torque[nc] = f, m
    for k in reversed(range(nc)):
        wk = w[k] * ds[k]
        fn = corr * math.sqrt(max(f * f * aa[k] + 2.0 * f * wk * ag[k] + wk * wk * gg[k], 0.0))
        normal[k] = fn
        f += wk * cos_m[k] + sign * mu[k] * fn
        if rotating:
            m += mu[k] * fn * r[k]
        tension[k], torque[k] = f, m
    return tension, torque, normal


def torque_drag(
    md,
    inc,
    azi,
    buoyed_weight,
    radius,
    friction,
    mode: str,
    bit_force: float = 0.0,
    bit_torque: float = 0.0,
    *,
    correction: float = 1.0,
) -> TorqueDragResult:
    """Johancsik soft-string tension and torque along a string from the bit to the surface.

    Parameters
    ----------
    md : array_like
        Station measured depths [m], the first at the surface, the last at the bit.
    inc, azi : array_like
        Station inclination and azimuth [deg].
    buoyed_weight : float or array_like
        Buoyed weight per length [N/m], scalar or one per course; must be > 0.
    radius : float or array_like
        Contact radius for torque [m] (tool-joint radius), scalar or one per course.
    friction : float or array_like
        Sliding friction factor [-] in [0, 1], scalar or one per course.
    mode : {"pickup", "slackoff", "rotating", "drilling", "sliding"}
        ``pickup`` / ``slackoff``: moving up / down, not rotating; ``rotating``: off bottom;
        ``drilling``: rotating on bottom; ``sliding``: on bottom, moving down, not rotating.
    bit_force : float
        Compression applied at the bit [N] (WOB; negative for an overpull). Used in every
        mode; it is the WOB in ``drilling`` and ``sliding``.
    bit_torque : float
        Torque at the bit [N.m] (TOB when drilling, the motor's reactive torque when sliding).
    correction : float
        The seed's correction coefficient on the contact force [-], in (0, 2].

    Returns
    -------
    TorqueDragResult
        ``tension`` [N] and ``torque`` [N.m] per station (index 0 = surface), ``normal_force``
        [N] per course, ``hookload`` [N] and ``surface_torque`` [N.m].

    Notes
    -----
    Seed section 3.1; Johancsik et al. (1984). In ``sliding`` the string does not turn, so
    Coulomb friction acts along the axis only and the bit's reactive torque reaches the surface
    undiminished. The model is valid for any trajectory; its accuracy in a course grows as the
    course shortens (first order in the course dogleg).

    Examples
    --------
    A vertical 1,000 m string weighs its buoyed weight in every mode:

    >>> r = torque_drag([0.0, 500.0, 1000.0], [0.0] * 3, [0.0] * 3, 250.0, 0.08, 0.3, "pickup")
    >>> round(r.hookload)
    250000
    """
    return torque_drag_modes(
        md,
        inc,
        azi,
        buoyed_weight,
        radius,
        friction,
        (mode,),
        bit_force,
        bit_torque,
        correction=correction,
    )[mode]


def _course_inputs(md, inc, azi, buoyed_weight, radius, friction, correction):
    """The kernels' inputs, checked: stations, course geometry, per-course weight, friction
    and radius, and the correction (``(md, aa, ag, gg, cos_m, w, mu, r, corr)``)."""
    md, inc, azi = _check_stations(md, inc, azi)
    if md.size < 2:
        raise ValueError("md needs at least two stations (the surface and the bit)")
    nc = md.size - 1
    w = per_course("buoyed_weight", buoyed_weight, nc, lo=0.0, lo_open=True, unit="N/m")
    r = per_course("radius", radius, nc, lo=0.0, lo_open=True, unit="m")
    mu = per_course("friction", friction, nc, lo=0.0, hi=1.0)
    corr = as_scalar("correction", correction, lo=0.0, hi=2.0, lo_open=True)
    aa, ag, gg, cos_m = geometry_kernel(inc, azi)
    return md, aa, ag, gg, cos_m, w, mu, r, corr


def torque_drag_modes(
    md,
    inc,
    azi,
    buoyed_weight,
    radius,
    friction,
    modes=("pickup", "slackoff", "rotating"),
    bit_force: float = 0.0,
    bit_torque: float = 0.0,
    *,
    correction: float = 1.0,
) -> dict[str, TorqueDragResult]:
    """:func:`torque_drag` for several modes at once, the well geometry computed once.

    Same parameters and units as :func:`torque_drag`, with ``modes`` a sequence of mode
    names; returns ``{mode: TorqueDragResult}``. Broomstick plots and the rig-site check of
    pick-up, slack-off and rotating weights call this.
    """
    modes = tuple(modes)
    for mode in modes:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}; got {mode!r}")
    md, aa, ag, gg, cos_m, w, mu, r, corr = _course_inputs(
        md, inc, azi, buoyed_weight, radius, friction, correction
    )
    f_bit = -as_scalar("bit_force", bit_force, unit="N")
    m_bit = as_scalar("bit_torque", bit_torque, unit="N.m")
    out = {}
    for mode in modes:
        sign, rotating = MODES[mode]
        tension, torque, normal = td_kernel(
            md, aa, ag, gg, cos_m, w, mu, r, corr, sign, rotating, f_bit, m_bit
        )
        out[mode] = TorqueDragResult(
            md, tension, torque, normal, float(tension[0]), float(torque[0]), mode
        )
    return out
