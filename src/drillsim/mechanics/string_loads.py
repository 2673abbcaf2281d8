"""Loads on a described drill string in a described hole: the engineer's view of T&D.

:class:`StringModel` joins a survey, a :class:`~drillsim.drillstring.DrillString`, a
:class:`~drillsim.wellbore.Wellbore` and the mud, and feeds the pure functions
:func:`~drillsim.mechanics.torque_drag.torque_drag` and the buckling criteria with per-course
properties. Around them: buckling along the string, the largest WOB before helical buckling,
broomstick data and friction-factor calibration from measured hookloads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import optimize

from drillsim._validate import as_array, as_scalar, per_course
from drillsim.drillstring import DrillString, buoyed_weight
from drillsim.mechanics.buckling import helical_buckling_load, sinusoidal_buckling_load
from drillsim.mechanics.torque_drag import (
    MODES,
    TorqueDragResult,
    _course_inputs,
    td_kernel,
    td_surface_kernel,
    torque_drag,
)
from drillsim.trajectory.survey import Survey, minimum_curvature
from drillsim.wellbore import Wellbore

__all__ = [
    "FULL_GAUGE_CLEARANCE",
    "BucklingResult",
    "CalibrationResult",
    "FrictionTrials",
    "StringGeometry",
    "StringModel",
]


#: The radial clearance [m] a full-gauge component (bit, stabiliser: the hole's size) is
#: given in the buckling loads, whose formulas divide by it; such a course cannot buckle
FULL_GAUGE_CLEARANCE = 1e-4


@dataclass(frozen=True, eq=False)
class StringGeometry:
    """Stations from the surface to the bit and the string's properties per course.

    ``md, inc, azi`` per station [m, deg, deg]; per course: ``buoyed_weight`` [N/m],
    ``radius`` (contact) [m], ``friction`` [-], ``youngs_modulus`` [Pa],
    ``moment_of_inertia`` [m^4], ``radial_clearance`` [m], ``inc_mean`` [deg].
    """

    md: np.ndarray
    inc: np.ndarray
    azi: np.ndarray
    buoyed_weight: np.ndarray
    radius: np.ndarray
    friction: np.ndarray
    youngs_modulus: np.ndarray
    moment_of_inertia: np.ndarray
    radial_clearance: np.ndarray
    inc_mean: np.ndarray
    cased: np.ndarray

    @property
    def bit_depth(self) -> float:
        """[m]"""
        return float(self.md[-1])


@dataclass(frozen=True, eq=False)
class BucklingResult:
    """Effective compression against the critical loads, per course.

    Attributes
    ----------
    md_top, md_bottom : numpy.ndarray
        Course limits [m].
    compression : numpy.ndarray
        Largest effective compression in the course [N] (0 where in tension).
    sinusoidal_limit, helical_limit : numpy.ndarray
        Critical loads [N]; the helical one inf for a full-gauge course (bit, stabiliser).
    """

    md_top: np.ndarray
    md_bottom: np.ndarray
    compression: np.ndarray
    sinusoidal_limit: np.ndarray
    helical_limit: np.ndarray

    @property
    def sinusoidal(self) -> np.ndarray:
        """True where the course is sinusoidally (or worse) buckled."""
        return self.compression > self.sinusoidal_limit

    @property
    def helical(self) -> np.ndarray:
        """True where the course is helically buckled."""
        return self.compression > self.helical_limit

    @property
    def first_helical_md(self) -> float:
        """Shallowest depth of a helically buckled course [m]; NaN if none."""
        idx = np.flatnonzero(self.helical)
        return float(self.md_top[idx[0]]) if idx.size else math.nan

    @property
    def first_sinusoidal_md(self) -> float:
        """Shallowest depth of a sinusoidally buckled course [m]; NaN if none."""
        idx = np.flatnonzero(self.sinusoidal)
        return float(self.md_top[idx[0]]) if idx.size else math.nan


@dataclass(frozen=True)
class CalibrationResult:
    """Friction factor fitted to measured hookloads.

    Attributes
    ----------
    friction : float
        Best-fit friction factor [-].
    offset : float
        Fitted constant added to the model hookload [N] (travelling-equipment weight and
        sensor zero), 0 unless fitted.
    rms_error : float
        Root-mean-square residual of the fit [N].
    n_points : int
    friction_std_error : float
        Standard error of the fitted friction factor [-] from the linearised least-squares
        problem, ``rms_error / sqrt(sum(s_i^2))`` with ``s_i`` the sensitivity of each model
        hookload to the friction factor [N] (centred when the offset is fitted). Large where
        the hole is too straight or vertical for drag to show in the hookload.
    """

    friction: float
    offset: float
    rms_error: float
    n_points: int
    friction_std_error: float

    @property
    def identifiable(self) -> bool:
        """True if the data pin the friction factor down to better than +/-0.05."""
        return self.friction_std_error < 0.05


class FrictionTrials:
    """Torque & drag of one string with its bit at one depth, in one mode, for many friction
    factors: the path of a friction fit, which models the same string thousands of times.

    The stations, weights and radii are checked and the course geometry computed once, as
    :func:`~drillsim.mechanics.torque_drag.torque_drag` checks and computes them; each trial
    checks its friction factors and runs the soft-string kernel to the surface alone
    (``td_surface_kernel``, the simulator's per-step path). The numbers are those
    of ``StringModel.loads(bit_depth, mode, wob, tob, friction=...)`` to the last bit
    (tested): the same kernel on the same arrays (Johancsik et al., 1984, as
    :func:`~drillsim.mechanics.torque_drag.torque_drag`).

    Parameters
    ----------
    model : StringModel
    bit_depth : float
        [m].
    mode : str
        One of :data:`~drillsim.mechanics.torque_drag.MODES`.
    geometry : StringGeometry, optional
        ``model.geometry(bit_depth)``, when the caller has it.

    Examples
    --------
    >>> from drillsim.scenario import assemble
    >>> w = assemble("short")
    >>> sm = StringModel(w.plan.survey, w.string, w.wellbore, 1200.0)
    >>> trials = sm.friction_trials(1200.0, "pickup")
    >>> h, t = trials.surface(0.25)
    >>> h == sm.loads(1200.0, "pickup", friction=0.25).hookload
    True
    """

    def __init__(
        self, model: StringModel, bit_depth: float, mode: str, geometry: StringGeometry | None
    ):
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}; got {mode!r}")
        g = geometry if geometry is not None else model.geometry(bit_depth)
        self.geometry = g
        self._courses = _course_inputs(
            g.md, g.inc, g.azi, g.buoyed_weight, g.radius, g.friction, model.correction
        )
        self._mode = MODES[mode]

    def surface(self, friction, wob: float = 0.0, tob: float = 0.0) -> tuple[float, float]:
        """Hookload [N] and surface torque [N.m] at friction factors ``friction`` [-] (one, or
        one per course of :attr:`geometry`, in [0, 1]), weight on bit ``wob`` [N] and torque
        on bit ``tob`` [N.m]."""
        md, aa, ag, gg, cos_m, w, _, r, corr = self._courses
        mu = per_course("friction", friction, md.size - 1, lo=0.0, hi=1.0)
        sign, rotating = self._mode
        # the surface values alone: td_kernel's recursion without the along-string arrays
        hookload, torque = td_surface_kernel(
            md,
            aa,
            ag,
            gg,
            cos_m,
            w,
            mu,
            r,
            corr,
            sign,
            rotating,
            -as_scalar("wob", wob, unit="N"),
            as_scalar("tob", tob, unit="N.m"),
        )
        return float(hookload), float(torque)


class StringModel:
    """A drill string in a hole with mud: geometry once, loads for any bit depth and mode.

    Parameters
    ----------
    survey : Survey
        The well path (it is extended straight below its last station if the bit is deeper).
    string : DrillString
        Components from the bit up; the top component is sized to reach the surface.
    wellbore : Wellbore
        Hole sections with their friction factors.
    mud_density : float
        Annulus mud density [kg/m^3].
    mud_density_in : float, optional
        Mud density inside the string [kg/m^3]; the annulus mud if not given.
    correction : float
        The seed's soft-string correction coefficient on the contact force [-].
    max_course : float
        Longest course used in the calculation [m]; survey courses are split on their arcs.
    """

    def __init__(
        self,
        survey: Survey,
        string: DrillString,
        wellbore: Wellbore,
        mud_density: float,
        mud_density_in: float | None = None,
        *,
        correction: float = 1.0,
        max_course: float = 30.0,
    ):
        self.survey = survey
        self.string = string
        self.wellbore = wellbore
        self.mud_density = as_scalar("mud_density", mud_density, lo=0.0, hi=3000.0, unit="kg/m^3")
        self.mud_density_in = (
            self.mud_density
            if mud_density_in is None
            else as_scalar("mud_density_in", mud_density_in, lo=0.0, hi=3000.0, unit="kg/m^3")
        )
        self.correction = as_scalar("correction", correction, lo=0.0, hi=2.0, lo_open=True)
        self.max_course = as_scalar("max_course", max_course, lo=0.0, lo_open=True, unit="m")

    @cached_property
    def _fine_survey(self) -> Survey:
        return self.survey.resample(self.max_course)

    def geometry(self, bit_depth: float) -> StringGeometry:
        """Stations and per-course properties with the bit at ``bit_depth`` [m]."""
        bit_depth = as_scalar("bit_depth", bit_depth, lo=0.0, lo_open=True, unit="m")
        sv = self._fine_survey
        string = self.string.to_depth(bit_depth)
        cuts = [bit_depth - b for b in string.boundaries[:-1]]
        cuts += [s.bottom for s in self.wellbore.sections]
        md_end = float(sv.md[-1])
        inner = sv.md[(sv.md > sv.md[0]) & (sv.md < min(bit_depth, md_end))]
        cuts = [c for c in cuts if 0.0 < c < min(bit_depth, md_end)]
        md = np.unique(np.concatenate([[sv.md[0]], inner, cuts, [min(bit_depth, md_end)]]))
        pts = sv.interpolate(md)
        inc, azi = pts.inc, pts.azi
        if bit_depth > md_end:  # drilled past the last station: straight extension
            extra = np.arange(md_end + self.max_course, bit_depth, self.max_course)
            md = np.concatenate([md, extra, [bit_depth]])
            inc = np.concatenate([inc, np.full(extra.size + 1, inc[-1])])
            azi = np.concatenate([azi, np.full(extra.size + 1, azi[-1])])
        if md[0] > 0.0:
            raise ValueError(f"survey starts at md {md[0]} m; it must start at the surface (0)")
        mid = 0.5 * (md[1:] + md[:-1])
        props = string.sample(bit_depth - mid)
        wb = buoyed_weight(
            props.weight_in_air,
            props.steel_area,
            props.inner_area,
            self.mud_density,
            self.mud_density_in,
        )
        if (wb <= 0).any():
            raise ValueError(
                "the string floats: buoyed weight <= 0 somewhere (mud_density "
                f"{self.mud_density} kg/m^3 is heavier than the pipe)"
            )
        hole = self.wellbore.diameter_at(mid)
        clearance = 0.5 * (hole - props.od)
        if (clearance < -1e-9).any():
            k = int(np.flatnonzero(clearance < -1e-9)[0])
            raise ValueError(
                f"string component {int(props.component[k])} (od {props.od[k]} m) does not fit "
                f"the hole ({hole[k]} m) at md {mid[k]:.1f} m"
            )
        # Full-gauge components (bit, stabilisers) touch the wall all round and cannot buckle:
        # a clearance of 0.1 mm makes their critical loads effectively infinite.
        clearance = np.maximum(clearance, FULL_GAUGE_CLEARANCE)
        return StringGeometry(
            md=md,
            inc=inc,
            azi=azi,
            buoyed_weight=wb,
            radius=props.contact_radius,
            friction=self.wellbore.friction_at(mid),
            youngs_modulus=props.youngs_modulus,
            moment_of_inertia=props.moment_of_inertia,
            radial_clearance=clearance,
            inc_mean=0.5 * (inc[1:] + inc[:-1]),
            cased=self.wellbore.cased_at(mid),
        )

    def loads(
        self,
        bit_depth: float,
        mode: str,
        wob: float = 0.0,
        tob: float = 0.0,
        *,
        friction=None,
        geometry: StringGeometry | None = None,
    ) -> TorqueDragResult:
        """Torque & drag with the bit at ``bit_depth`` [m].

        Parameters
        ----------
        mode : str
            One of :data:`~drillsim.mechanics.torque_drag.MODES`.
        wob : float
            Weight on bit [N] (on-bottom modes).
        tob : float
            Torque on bit [N.m].
        friction : float or array_like, optional
            Override the wellbore's friction factors [-].
        """
        g = geometry if geometry is not None else self.geometry(bit_depth)
        mu = g.friction if friction is None else friction
        return torque_drag(
            g.md,
            g.inc,
            g.azi,
            g.buoyed_weight,
            g.radius,
            mu,
            mode,
            bit_force=wob,
            bit_torque=tob,
            correction=self.correction,
        )

    def friction_trials(
        self, bit_depth: float, mode: str, *, geometry: StringGeometry | None = None
    ) -> FrictionTrials:
        """The surface loads with the bit at ``bit_depth`` [m] in ``mode``, for trial after
        trial of the friction factors (:class:`FrictionTrials`): a fit's path.

        ``geometry``: this model's :meth:`geometry` at ``bit_depth`` when the caller has it.
        """
        return FrictionTrials(self, bit_depth, mode, geometry)

    def buckling(
        self, bit_depth: float, mode: str = "drilling", wob: float = 0.0, tob: float = 0.0
    ) -> BucklingResult:
        """Effective compression per course against the Dawson-Paslay limits."""
        g = self.geometry(bit_depth)
        res = self.loads(bit_depth, mode, wob, tob, geometry=g)
        return _buckling(g, res)

    def max_wob(
        self,
        bit_depth: float,
        mode: str = "drilling",
        *,
        tob: float = 0.0,
        wob_cap: float = 2.0e6,
        geometry: StringGeometry | None = None,
    ) -> float:
        """Largest WOB that keeps every course out of helical buckling [N].

        Compression anywhere grows monotonically with WOB, so the limit is found by
        bisection to 1 N. Returns ``wob_cap`` [N] if even that does not buckle the string.
        ``tob`` is the torque on bit [N.m]; ``geometry``, this model's :meth:`geometry` at
        ``bit_depth`` [m] when the caller has it already (as :meth:`loads` takes it).
        """
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}; got {mode!r}")
        g = geometry if geometry is not None else self.geometry(bit_depth)
        # what the WOB does not change, once: the kernel's inputs (checked as torque_drag
        # checks them) and each course's helical limit; the search's trials then run the
        # kernel alone -- the same numbers :meth:`buckling` gives at each trial (tested)
        courses = _course_inputs(
            g.md, g.inc, g.azi, g.buoyed_weight, g.radius, g.friction, self.correction
        )
        helical = _helical_limit(g)
        sign, rotating = MODES[mode]
        m_bit = as_scalar("tob", tob, unit="N.m")

        def margin(wob):
            tension = td_kernel(*courses, sign, rotating, -float(wob), m_bit)[0]
            return float(np.min(helical - _compression(tension)))

        if margin(wob_cap) > 0:
            return float(wob_cap)
        if margin(0.0) <= 0:
            return 0.0
        return float(optimize.brentq(margin, 0.0, wob_cap, xtol=1.0))

    def max_wob_modes(
        self,
        bit_depth: float,
        slides: bool,
        *,
        wob_cap: float = 2.0e6,
        geometry: StringGeometry | None = None,
    ) -> tuple[float, float]:
        """The helical-buckling WOB [N] of the string rotating and sliding, ``(drilling,
        sliding)`` (:meth:`max_wob` in each mode).

        A bent motor's string slides or rotates, and without rotation the friction acts along
        it, so it buckles under less WOB; a string that does not slide (``slides`` False, an
        RSS) has the rotating limit for both.
        """
        g = geometry if geometry is not None else self.geometry(bit_depth)
        drilling = self.max_wob(bit_depth, "drilling", wob_cap=wob_cap, geometry=g)
        if not slides:
            return drilling, drilling
        return drilling, self.max_wob(bit_depth, "sliding", wob_cap=wob_cap, geometry=g)

    def broomstick(self, bit_depths, frictions, modes=("pickup", "slackoff", "rotating")):
        """Hookload against bit depth for a range of friction factors.

        Parameters
        ----------
        bit_depths : array_like
            [m].
        frictions : array_like
            Friction factors [-] applied to the whole hole.
        modes : sequence of str

        Returns
        -------
        dict
            ``{mode: array (len(frictions), len(bit_depths))}`` of hookloads [N].
        """
        depths = as_array("bit_depths", bit_depths, lo=0.0, lo_open=True, unit="m")
        mus = as_array("frictions", frictions, lo=0.0, hi=1.0)
        out = {m: np.empty((mus.size, depths.size)) for m in modes}
        for j, d in enumerate(depths):
            g = self.geometry(d)
            for i, mu in enumerate(mus):
                for m in modes:
                    out[m][i, j] = self.loads(d, m, friction=mu, geometry=g).hookload
        return out

    def calibrate_friction(
        self,
        bit_depths,
        hookloads,
        mode: str,
        *,
        fit_offset: bool = False,
        cased_friction: float | None = None,
        bounds: tuple[float, float] = (0.0, 1.0),
    ) -> CalibrationResult:
        """Friction factor that best reproduces measured hookloads (least squares).

        Parameters
        ----------
        bit_depths : array_like
            Bit depth of each measurement [m].
        hookloads : array_like
            Measured hookloads [N] -- string only, unless ``fit_offset``.
        mode : {"pickup", "slackoff"}
            The movement the measurements were taken in.
        fit_offset : bool
            Also fit a constant offset [N] (the travelling equipment's weight and sensor zero
            that a rig's hookload channel includes); it enters linearly and is solved exactly
            for each trial friction factor.
        cased_friction : float, optional
            Keep the cased-hole friction fixed at this value and fit the open-hole one only.
        bounds : (float, float)
            Search interval of the friction factor [-].
        """
        if mode not in ("pickup", "slackoff"):
            raise ValueError(f"mode must be 'pickup' or 'slackoff' to calibrate; got {mode!r}")
        d = as_array("bit_depths", bit_depths, lo=0.0, lo_open=True, unit="m")
        h = as_array("hookloads", hookloads, unit="N")
        if d.size != h.size or d.size == 0:
            raise ValueError(
                f"bit_depths and hookloads must have the same non-zero length, got "
                f"{d.size} and {h.size}"
            )
        # a log holds many readings at one bit depth (a trip's stands, 1 m bins): the string
        # at each depth is modelled once per trial friction and its hookload repeated
        depths, reading_depth = np.unique(d, return_inverse=True)
        trials = [self.friction_trials(float(x), mode) for x in depths]

        def model(mu):
            out = np.empty(depths.size)
            for k, tr in enumerate(trials):
                g = tr.geometry
                fr = mu if cased_friction is None else np.where(g.cased, cased_friction, mu)
                out[k] = tr.surface(fr)[0]
            return out[reading_depth]

        def cost(mu):
            r = h - model(mu)
            if fit_offset:
                r = r - r.mean()
            return float(np.mean(r * r))

        # coarse scan first: the cost can be flat near 0 and is not guaranteed unimodal
        grid = np.linspace(bounds[0], bounds[1], 21)
        costs = [cost(m) for m in grid]
        k = int(np.argmin(costs))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        best = optimize.minimize_scalar(
            cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-4}
        )
        mu = float(best.x)
        resid = h - model(mu)
        offset = float(resid.mean()) if fit_offset else 0.0
        rms = float(np.sqrt(np.mean((resid - offset) ** 2)))
        step = 0.02
        sens = (model(min(mu + step, 1.0)) - model(max(mu - step, 0.0))) / (
            min(mu + step, 1.0) - max(mu - step, 0.0)
        )
        if fit_offset:
            sens = sens - sens.mean()
        ss = float(np.sqrt(np.sum(sens * sens)))
        std = rms / ss if ss > 0 else math.inf
        return CalibrationResult(mu, offset, rms, int(d.size), std)


def _compression(tension):
    """Effective compression per course: the larger of its two ends' [N], 0 in tension."""
    return np.maximum(-np.minimum(tension[:-1], tension[1:]), 0.0)


def _buckling(g: StringGeometry, res: TorqueDragResult) -> BucklingResult:
    comp = _compression(res.tension)
    sin_lim = sinusoidal_buckling_load(
        g.youngs_modulus, g.moment_of_inertia, g.buoyed_weight, g.inc_mean, g.radial_clearance
    )
    return BucklingResult(g.md[:-1], g.md[1:], comp, np.atleast_1d(sin_lim), _helical_limit(g))


def _helical_limit(g: StringGeometry) -> np.ndarray:
    """Each course's helical-buckling load [N] (:func:`helical_buckling_load`); inf for a
    full-gauge course (the bit, a stabiliser), which touches the wall all round and cannot
    buckle -- the formula's number for its floored clearance has no meaning."""
    limit = helical_buckling_load(
        g.youngs_modulus, g.moment_of_inertia, g.buoyed_weight, g.inc_mean, g.radial_clearance
    )
    return np.where(g.radial_clearance <= FULL_GAUGE_CLEARANCE, np.inf, np.atleast_1d(limit))


def vertical_survey(depth: float, step: float = 30.0) -> Survey:
    """A vertical well to ``depth`` [m], > 0, with stations every ``step`` [m], > 0 (for tests,
    examples)."""
    # 20 km: above the deepest wells drilled (about 12-15 km of measured depth)
    depth = as_scalar("depth", depth, lo=0.0, lo_open=True, hi=20_000.0, unit="m")
    step = as_scalar("step", step, lo=0.0, lo_open=True, unit="m")
    md = np.append(np.arange(0.0, depth, step), depth)
    return minimum_curvature(md, np.zeros_like(md), np.zeros_like(md), name="vertical")
