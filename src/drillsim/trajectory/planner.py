"""Well planning through targets: arc + tangent ("curve-hold") sections in 3D.

From a point ``P`` with unit direction ``t0``, a target ``T`` is reached by one circular arc of
radius ``R`` (the radius of the largest dogleg severity allowed) followed by a straight tangent
that ends on ``T``. Arc and tangent lie in the plane spanned by ``t0`` and ``T - P``. In that
plane, with ``x`` along ``t0`` and ``y`` towards the target (``T = (a, b)``, ``b >= 0``) and
the centre of the arc at ``C = (0, R)``::

    d   = |T - C|,  L = sqrt(d^2 - R^2)                    # tangent length
    phi = atan2(b - R, a) + pi/2 - atan2(L, R)             # arc (dogleg) angle

The target is reachable with this construction only if ``d >= R``: a target inside the turning
circle would need a tighter curve than the dogleg limit allows. The arc has the largest DLS
allowed -- the shortest build -- which is what a directional planner does for a "build and hold";
its toolface is constant along the arc. Positions are exact: stations placed on each arc are
joined by minimum curvature, which reproduces the arc.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from drillsim._validate import as_scalar
from drillsim.trajectory.survey import Survey, _tangent, minimum_curvature

__all__ = [
    "PlanSection",
    "Target",
    "TieIn",
    "UnreachableTargetError",
    "WellPlan",
    "curve_hold",
    "plan_trajectory",
]


class UnreachableTargetError(ValueError):
    """A target cannot be reached within the dogleg-severity limit.

    Attributes
    ----------
    target_index : int
        Index of the target in the list given to the planner.
    detail : str
        The message after the target's number (``"(T2: tvd ...) cannot be reached ..."``),
        for a caller that numbers the targets otherwise.
    required_dls : float
        The smallest DLS that reaches it from the given start [deg/30 m] (inf if none does).
    closest_approach : float
        Closest distance to the target of the best path within the limit [m].
    """

    def __init__(self, detail: str, target_index: int, required_dls: float, closest: float):
        super().__init__(f"target {target_index} {detail}")
        self.detail = detail
        self.target_index = target_index
        self.required_dls = required_dls
        self.closest_approach = closest


@dataclass(frozen=True)
class Target:
    """A geological target: centre (TVD, north, east) [m] and radius [m]."""

    tvd: float
    north: float
    east: float
    radius: float = 0.0
    name: str = ""

    def __post_init__(self):
        for field_name in ("tvd", "north", "east"):
            as_scalar(field_name, getattr(self, field_name), unit="m")
        as_scalar("radius", self.radius, lo=0.0, unit="m")

    @property
    def position(self) -> np.ndarray:
        """Centre as (north, east, tvd) [m]."""
        return np.array([self.north, self.east, self.tvd], dtype=float)


@dataclass(frozen=True)
class TieIn:
    """Start of a plan: measured depth [m], position [m] and direction [deg]."""

    md: float = 0.0
    tvd: float = 0.0
    north: float = 0.0
    east: float = 0.0
    inc: float = 0.0
    azi: float = 0.0

    def __post_init__(self):
        for field_name in ("md", "tvd", "north", "east"):
            as_scalar(field_name, getattr(self, field_name), unit="m")
        as_scalar("inc", self.inc, lo=0.0, hi=180.0, unit="deg")
        as_scalar("azi", self.azi, unit="deg")


@dataclass(frozen=True)
class PlanSection:
    """One section of a plan.

    Attributes
    ----------
    kind : str
        ``"arc"`` or ``"tangent"``.
    md_start, md_end : float
        Measured depth at the start and end of the section [m].
    dls : float
        Dogleg severity [deg/30 m] (0 for a tangent).
    toolface : float
        Toolface of the arc from the high side at its start [deg] (0 for a tangent).
    target : int
        Index of the target the section leads to.
    """

    kind: str
    md_start: float
    md_end: float
    dls: float
    toolface: float
    target: int

    @property
    def length(self) -> float:
        """Course length [m]."""
        return self.md_end - self.md_start


@dataclass(frozen=True, eq=False)
class WellPlan:
    """A planned well: its sections, the targets and the stations along it."""

    tie_in: TieIn
    targets: tuple[Target, ...]
    sections: tuple[PlanSection, ...]
    survey: Survey
    target_md: tuple[float, ...] = field(default=())

    @property
    def total_depth(self) -> float:
        """Measured depth at the end of the plan [m]."""
        return float(self.survey.md[-1])


def _highside_right(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """High-side and right-hand unit vectors perpendicular to direction t (north, east, down)."""
    horiz = math.hypot(t[0], t[1])
    if horiz < 1e-12:  # vertical: high side is taken towards north, as toolface is then magnetic
        return np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    h = np.array([t[0] * t[2] / horiz, t[1] * t[2] / horiz, -horiz])
    r = np.cross(t, h)
    return h, r


def curve_hold(start: np.ndarray, direction: np.ndarray, target: np.ndarray, radius: float):
    """Arc angle, unit normal of the turn and tangent length from ``start`` to ``target``.

    Parameters
    ----------
    start, target : numpy.ndarray
        Points (north, east, tvd) [m].
    direction : numpy.ndarray
        Unit direction at ``start``.
    radius : float
        Arc radius [m].

    Returns
    -------
    phi : float
        Dogleg of the arc [rad].
    normal : numpy.ndarray
        Unit vector, perpendicular to ``direction``, towards which the arc turns.
    tangent_length : float
        Length of the straight section after the arc [m]; NaN if unreachable.
    required_radius : float
        The largest radius that reaches the target [m] (the radius for which ``d = R``).
    """
    v = target - start
    a = float(v @ direction)
    perp = v - a * direction
    b = float(np.linalg.norm(perp))
    if b < 1e-9 * max(1.0, abs(a)):
        normal = _highside_right(direction)[0]
        if a > 0:
            return 0.0, normal, a, math.inf
        return math.nan, normal, math.nan, 0.0
    normal = perp / b
    # Largest radius that still reaches: d = R  <=>  a^2 + (b - R)^2 = R^2  <=>  R = (a^2+b^2)/2b
    r_max = (a * a + b * b) / (2.0 * b)
    d2 = a * a + (b - radius) ** 2
    if d2 < radius * radius * (1.0 - 1e-12):
        return math.nan, normal, math.nan, r_max
    tl = math.sqrt(max(d2 - radius * radius, 0.0))
    phi = math.atan2(b - radius, a) + 0.5 * math.pi - math.atan2(tl, radius)
    phi = math.fmod(phi + 4.0 * math.pi, 2.0 * math.pi)
    return phi, normal, tl, r_max


def _direction(inc: float, azi: float) -> np.ndarray:
    return _tangent(np.array([inc]), np.array([azi]))[0]


def _inc_azi(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    inc = np.degrees(np.arccos(np.clip(t[..., 2], -1.0, 1.0)))
    azi = np.mod(np.degrees(np.arctan2(t[..., 1], t[..., 0])), 360.0)
    return inc, azi


def plan_trajectory(
    tie_in: TieIn,
    targets,
    dls_max: float,
    *,
    step: float = 30.0,
    hold_before: float = 0.0,
    hold_after: float = 0.0,
    name: str = "plan",
) -> WellPlan:
    """A smooth 3D well path through ordered targets that never exceeds a dogleg severity.

    Parameters
    ----------
    tie_in : TieIn
        Start: measured depth, position [m] and inclination/azimuth [deg].
    targets : sequence of Target or (tvd, north, east)
        Targets in the order they are drilled; positions [m].
    dls_max : float
        Largest dogleg severity allowed [deg/30 m], in (0, 60].
    step : float
        Station spacing of the returned survey [m].
    hold_before : float
        Length of straight hole from the tie-in before the first arc [m] (a vertical well's
        kick-off point below the tie-in).
    hold_after : float
        Length of straight hole drilled beyond the last target [m].
    name : str
        Label of the plan.

    Returns
    -------
    WellPlan
        Sections (one arc and one tangent per target), stations, and the MD at each target.

    Raises
    ------
    UnreachableTargetError
        If a target lies inside the turning circle allowed by ``dls_max`` (the message gives
        the DLS that would reach it), or behind a start pointing straight away from it.

    Examples
    --------
    >>> plan = plan_trajectory(TieIn(), [Target(1000.0, 300.0, 0.0)], dls_max=3.0)
    >>> [s.kind for s in plan.sections]
    ['arc', 'tangent']
    """
    dls_max = as_scalar("dls_max", dls_max, lo=0.0, hi=60.0, lo_open=True, unit="deg/30m")
    step = as_scalar("step", step, lo=0.0, lo_open=True, unit="m")
    hold_before = as_scalar("hold_before", hold_before, lo=0.0, unit="m")
    hold_after = as_scalar("hold_after", hold_after, lo=0.0, unit="m")
    tgts = tuple(t if isinstance(t, Target) else Target(*map(float, t)) for t in targets)
    if not tgts:
        raise ValueError("targets must hold at least one target")
    radius = 30.0 / math.radians(dls_max)

    pos = np.array([tie_in.north, tie_in.east, tie_in.tvd], dtype=float)
    t = _direction(tie_in.inc, tie_in.azi)
    md = float(tie_in.md)
    sections: list[PlanSection] = []
    # Stations as (md, direction); positions follow from minimum curvature at the end.
    st_md = [md]
    st_dir = [t]
    target_md = []
    if hold_before > 0:
        n_sub = max(1, math.ceil(hold_before / step))
        s = np.linspace(0.0, hold_before, n_sub + 1)[1:]
        st_md.extend((md + s).tolist())
        st_dir.extend([t] * n_sub)
        sections.append(PlanSection("tangent", md, md + hold_before, 0.0, 0.0, 0))
        md += hold_before
        pos = pos + hold_before * t
    for i, tgt in enumerate(tgts):
        phi, normal, tl, r_max = curve_hold(pos, t, tgt.position, radius)
        if not math.isfinite(phi):
            need = 30.0 / r_max * 180.0 / math.pi if r_max > 0 else math.inf
            closest = _closest_approach(pos, t, tgt.position, radius)
            raise UnreachableTargetError(
                f"({tgt.name or 'unnamed'}: tvd {tgt.tvd:.1f} m, north "
                f"{tgt.north:.1f} m, east {tgt.east:.1f} m) cannot be reached within "
                f"dls_max = {dls_max:g} deg/30m; it needs at least {need:.2f} deg/30m from "
                f"md {md:.1f} m (closest approach within the limit {closest:.1f} m)",
                i,
                need,
                closest,
            )
        h, r = _highside_right(t)
        toolface = math.degrees(math.atan2(float(normal @ r), float(normal @ h))) % 360.0
        arc_len = phi * radius
        if arc_len > 1e-9:
            n_sub = max(1, math.ceil(arc_len / step))
            s = np.linspace(0.0, arc_len, n_sub + 1)[1:]
            ang = s / radius
            dirs = np.cos(ang)[:, None] * t + np.sin(ang)[:, None] * normal
            st_md.extend((md + s).tolist())
            st_dir.extend(list(dirs))
            sections.append(PlanSection("arc", md, md + arc_len, dls_max, toolface, i))
            t_end = math.cos(phi) * t + math.sin(phi) * normal
            centre = pos + radius * normal
            pos = centre + radius * (math.sin(phi) * t - math.cos(phi) * normal)
            t = t_end / np.linalg.norm(t_end)
            md += arc_len
        if tl > 1e-9:
            n_sub = max(1, math.ceil(tl / step))
            s = np.linspace(0.0, tl, n_sub + 1)[1:]
            st_md.extend((md + s).tolist())
            st_dir.extend([t] * n_sub)
            sections.append(PlanSection("tangent", md, md + tl, 0.0, 0.0, i))
            md += tl
        pos = tgt.position.copy()
        target_md.append(md)
    if hold_after > 0:
        n_sub = max(1, math.ceil(hold_after / step))
        s = np.linspace(0.0, hold_after, n_sub + 1)[1:]
        st_md.extend((md + s).tolist())
        st_dir.extend([t] * n_sub)
        sections.append(PlanSection("tangent", md, md + hold_after, 0.0, 0.0, len(tgts) - 1))
    inc, azi = _inc_azi(np.array(st_dir))
    # A vertical station's azimuth is arbitrary (atan2(0, 0) = 0); minimum curvature works on
    # the tangent vectors, so the positions do not depend on it.
    survey = minimum_curvature(
        np.array(st_md), inc, azi, tie_in.tvd, tie_in.north, tie_in.east, name=name
    )
    return WellPlan(tie_in, tgts, tuple(sections), survey, tuple(target_md))


def _closest_approach(start, direction, target, radius) -> float:
    """Closest distance [m] to ``target`` of any arc of ``radius`` then tangent from ``start``.

    Within the limit the best is the tightest turn towards the target; the closest point of
    that circle (continued by its tangent) to the target is at ``R - d`` from it.
    """
    v = target - start
    a = float(v @ direction)
    b = float(np.linalg.norm(v - a * direction))
    d = math.hypot(a, b - radius)
    return max(radius - d, 0.0)
