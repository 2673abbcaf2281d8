"""Calibration of a scenario on a real drilling log: friction, hookload offset, drillability.

What a drilling engineer does with a day's data, on drillsim's own models:

- **Friction and hookload offset** from the broomstick: the hookloads measured picking up
  (tripping out without rotation), slacking off (tripping in without rotation), rotating off
  bottom and drilling, against the soft-string model
  (:class:`drillsim.mechanics.StringModel`) of the scenario's string in its hole along the
  survey. The model's hookload is read through the rig's deadline sensor and sheaves in the
  direction the block moves (:func:`drillsim.mechanics.sheaves.deadline_reading`, the
  scenario's ``rig.drawworks``), plus a constant offset (the travelling equipment and
  sensor zero a rig's channel may include). The cased-hole friction factor, the open-hole one
  and the offset are fitted by least squares (:func:`scipy.optimize.least_squares`) to the
  median hookload of each (movement, depth bin).
- **Torque**: the surface torque rotating off bottom and drilling against the same model's
  torque with a torque friction factor of each kind of hole, the bit's torque ``TOB = mu_b WOB
  D / 3`` (Pessier & Fear, SPE 24584, 1992, as in the DSATS bit model) and the viscous drag
  of the mud on the string (the torsional model's damping); fitted the same way.
- **Drillability** at each depth drilled: the confined rock strength that makes the DSATS
  bit model (with Teale's thrust term, as the simulator uses it; seed 9.3) give the measured
  ROP at the measured WOB and RPM, ``CCS = Eff (13.33 RPM mu WOB / (D ROP) + 4 WOB / (pi
  D^2))`` in the model's field units, with the scenario's bit efficiency and aggressiveness;
  and Teale's MSE and the drilling strength from the measured torque less the string's.

Every estimate has its standard error, from the fit's Jacobian ``J``: ``cov = s^2 (J^T
J)^-1`` with ``s^2`` the residual variance. A parameter whose standard error exceeds its
``limit`` (0.05 for a friction factor, 20 kN for the offset) cannot be identified from the
data -- a vertical casing shows no drag, a log without trips has no pick-up -- and is said so,
held at the scenario's value, and the rest fitted again.

What the data do not give (the string, the mud, the survey's between-station path, the rig's
sheaves) is taken from the scenario: the figures depend on it, and
:attr:`Calibration.assumptions` lists it.
"""

from __future__ import annotations

import html
import io
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import optimize

from drillsim.rig_states import ObservedState, RigStateThresholds, classify_rig_states
from drillsim.scenario.schema import MAX_UCS, MIN_UCS

__all__ = ["Calibration", "Estimate", "calibrate"]

#: Largest standard error of an identifiable estimate, by parameter kind: a friction factor
#: [-] known to +/-0.05 (a tenth of the 0.1-0.5 range field practice spans), an offset [N] to
#: 20 kN (2 t, the resolution a driller reads a weight indicator to).
LIMITS = {"friction": 0.05, "offset": 2.0e4, "bit_friction": 0.05}
_G = 9.80665


@dataclass(frozen=True)
class Estimate:
    """A fitted value with its standard error.

    Attributes
    ----------
    name : str
    value : float
        In ``unit``.
    std_error : float
        Standard error [``unit``]; inf where the data carry no information on it.
    unit : str
    identifiable : bool
        The standard error is below the parameter's limit (:data:`LIMITS`).
    verdict : str
        What the data say of it, in words.
    """

    name: str
    value: float
    std_error: float
    unit: str
    identifiable: bool
    verdict: str


@dataclass
class Calibration:
    """The result of :func:`calibrate`.

    Attributes
    ----------
    estimates : dict
        Name -> :class:`Estimate`: ``cased_friction``, ``open_hole_friction``,
        ``hookload_offset`` [N], ``torque_cased_friction``, ``torque_open_hole_friction``,
        ``bit_friction`` [-] (those the log has data for).
    hookload_points : pandas.DataFrame
        One row per (movement, depth bin): ``bit_depth [m]``, ``mode``, ``wob [N]``,
        ``samples``, ``measured [N]``, ``modelled [N]``, ``residual [N]``.
    torque_points : pandas.DataFrame
        The same for the surface torque [N.m].
    drillability : pandas.DataFrame
        Per depth bin drilled: ``depth [m]``, ``wob [N]``, ``rpm [rpm]``, ``rop [m/s]``,
        ``ccs [Pa]`` (the DSATS inversion), ``tob [N.m]`` (surface less string torque),
        ``mse [Pa]``, ``ds [Pa]``.
    states : numpy.ndarray
        The rig state of each sample (:class:`drillsim.rig_states.ObservedState`).
    scenario : Scenario
        The scenario calibrated.
    assumptions : list of str
    broomstick : dict
        ``{"depth [m]": array, mode: {friction: hookload array [N]}}``: the model's curves at
        the fitted offset, for the plot.
    """

    estimates: dict
    hookload_points: pd.DataFrame
    torque_points: pd.DataFrame
    drillability: pd.DataFrame
    states: np.ndarray
    scenario: object
    assumptions: list = field(default_factory=list)
    broomstick: dict = field(default_factory=dict)

    def calibrated_scenario(self) -> dict:
        """The scenario as a mapping with the identifiable estimates written in: the hole
        sections' friction factors, the offset as the hookload sensor's bias, and the
        drillability as formations of ``ucs`` by TVD (see :func:`calibrate`)."""
        sc = self.scenario.model_dump(mode="json")
        est = self.estimates
        for h in sc["hole"]:
            key = "cased_friction" if h["cased"] else "open_hole_friction"
            if key in est and est[key].identifiable:
                h["friction"] = round(est[key].value, 4)
        off = est.get("hookload_offset")
        if off is not None and off.identifiable:
            sc.setdefault("sensors", {}).setdefault("hookload", {})["bias"] = round(off.value, 1)
        rock = self._formations()
        if rock:
            sc["formations"] = rock
        sc["description"] = (sc.get("description") or "") + " Calibrated on a drilling log."
        return sc

    def _formations(self) -> list:
        dr = self.drillability
        if dr.empty or "ucs [Pa]" not in dr:
            return []
        base = self.scenario.formations
        out = []
        for _, row in dr.dropna(subset=["ucs [Pa]"]).iterrows():
            tvd = float(row["tvd [m]"])
            f = next((f for f in reversed(base) if f.top_tvd <= tvd + 1e-9), base[0])
            spec = f.model_dump(mode="json")
            spec["name"] = f"{f.name} at {row['depth [m]']:.0f} m MD"
            spec["top_tvd"] = round(float(row["top_tvd [m]"]), 2)
            spec["ucs"] = round(float(min(max(row["ucs [Pa]"], MIN_UCS), MAX_UCS)), -3)
            out.append(spec)
        if out:
            out[0]["top_tvd"] = 0.0
        return out

    def table(self) -> pd.DataFrame:
        """The estimates as a table: value, standard error, unit, identifiable, verdict."""
        return pd.DataFrame(
            [
                {
                    "estimate": e.name,
                    "value": e.value,
                    "std_error": e.std_error,
                    "unit": e.unit,
                    "identifiable": e.identifiable,
                    "verdict": e.verdict,
                }
                for e in self.estimates.values()
            ]
        )

    def write_html(self, path) -> None:
        """An HTML page: the estimates, the broomstick (measured points on modelled curves),
        the residuals and the drillability log, as inline SVG figures."""
        from pathlib import Path

        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        figs = []
        hp = self.hookload_points
        if len(hp):
            fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
            ax = axes[0]
            bs = self.broomstick
            depth = bs.get("depth [m]")
            colours = {"pickup": "tab:red", "slackoff": "tab:blue", "rotating": "tab:green"}
            for mode, curves in bs.items():
                if mode == "depth [m]":
                    continue
                for _mu, hook in curves.items():
                    ax.plot(hook / 1e3, depth, color=colours.get(mode, "k"), lw=0.8, alpha=0.5)
            _by_mode(ax, hp, "measured [N]", colours, " (measured)")
            ax.invert_yaxis()
            ax.set_xlabel("hookload [kN]")
            ax.set_ylabel("bit depth [m MD]")
            ax.set_title("Broomstick: curves at friction 0.1 ... 0.5 and the fit")
            ax.legend(fontsize=8)
            ax = axes[1]
            _by_mode(ax, hp, "residual [N]", colours, "")
            ax.axvline(0.0, color="k", lw=0.8)
            ax.invert_yaxis()
            ax.set_xlabel("measured - modelled hookload [kN]")
            ax.set_title("Residuals of the fit")
            ax.legend(fontsize=8)
            figs.append(fig)
        dr = self.drillability
        if len(dr):
            fig, axes = plt.subplots(1, 4, figsize=(12, 6), sharey=True)
            axes[0].plot(dr["rop [m/s]"] * 3600.0, dr["depth [m]"], lw=0.8)
            axes[0].set_xlabel("ROP [m/h]")
            axes[1].plot(dr["wob [N]"] / 1e3, dr["depth [m]"], lw=0.8)
            axes[1].set_xlabel("WOB [kN]")
            axes[2].plot(dr["ccs [Pa]"] / 1e6, dr["depth [m]"], lw=0.8, label="CCS (DSATS)")
            if "ucs [Pa]" in dr:
                axes[2].plot(dr["ucs [Pa]"] / 1e6, dr["depth [m]"], lw=0.8, label="UCS")
            axes[2].set_xlabel("rock strength [MPa]")
            axes[2].legend(fontsize=8)
            axes[3].plot(dr["mse [Pa]"] / 1e6, dr["depth [m]"], lw=0.8, label="MSE")
            axes[3].plot(dr["ds [Pa]"] / 1e6, dr["depth [m]"], lw=0.8, label="DS")
            axes[3].set_xlabel("[MPa]")
            axes[3].legend(fontsize=8)
            axes[0].invert_yaxis()
            axes[0].set_ylabel("depth [m MD]")
            fig.suptitle("Drillability log")
            figs.append(fig)
        svgs = []
        for fig in figs:
            buf = io.StringIO()
            fig.tight_layout()
            fig.savefig(buf, format="svg")
            plt.close(fig)
            svgs.append(buf.getvalue())
        rows = "".join(
            f"<tr><td>{html.escape(e.name)}</td><td>{e.value:.4g}</td><td>"
            f"{e.std_error:.3g}</td><td>{html.escape(e.unit)}</td><td>"
            f"{html.escape(e.verdict)}</td></tr>"
            for e in self.estimates.values()
        )
        notes = "".join(f"<li>{html.escape(a)}</li>" for a in self.assumptions)
        page = (
            "<!doctype html><html><head><meta charset='utf-8'><title>drillsim calibration"
            "</title><style>body{font-family:sans-serif;margin:2em;max-width:1100px}"
            "td,th{padding:3px 8px;border-bottom:1px solid #ddd;text-align:left}</style>"
            f"</head><body><h1>Calibration: {html.escape(self.scenario.name)}</h1>"
            "<table><tr><th>estimate</th><th>value</th><th>std. error</th><th>unit</th>"
            f"<th>verdict</th></tr>{rows}</table><h2>Assumptions</h2><ul>{notes}</ul>"
            + "".join(f"<div>{s}</div>" for s in svgs)
            + "</body></html>"
        )
        Path(path).write_text(page, encoding="utf-8")


def _by_mode(ax, points, column, colours, suffix):
    """One hookload column of the points against bit depth, in kN, a colour per movement."""
    for mode, grp in points.groupby("mode"):
        ax.plot(
            grp[column] / 1e3,
            grp["bit_depth [m]"],
            "o",
            ms=3,
            color=colours.get(mode, "k"),
            label=f"{mode}{suffix}",
        )


def _fit(
    names,
    kinds,
    x0,
    lower,
    upper,
    residual,
    units_of,
    why_not,
    robust_scale=1.0,
    hold=(),
    groups=None,
):
    """Least squares with identifiability: fit all, hold the unidentifiable at x0, refit."""
    held: set[int] = {names.index(n) for n in hold}
    free = [i for i in range(len(names)) if i not in held]
    for _ in range(len(names)):
        x = np.array(x0, dtype=float)

        def res(z, free=free, x=x):
            x[free] = z
            return residual(x)

        z0 = np.clip(np.array(x0, dtype=float)[free], np.array(lower)[free], np.array(upper)[free])
        weight = np.ones(1)
        for _pass in range(2):
            # second pass: each group (movement) weighted by its own scatter, so that the
            # standard errors hold for points of unequal noise (a pick-up scatters more
            # than a rotating weight)
            sol = optimize.least_squares(
                lambda z, w=weight: res(z) / w,
                z0,
                bounds=(np.array(lower)[free], np.array(upper)[free]),
                x_scale=np.array([1e5 if kinds[i] == "offset" else 0.1 for i in free]),
                method="trf",
                loss="soft_l1",  # a transient at a change of movement is not a friction
                f_scale=robust_scale / float(np.median(weight)),
            )
            z0 = sol.x
            if groups is None:
                break
            raw = res(sol.x)
            weight = np.ones(raw.size)
            for gname in set(groups):
                m = np.asarray(groups) == gname
                rg = raw[m]
                sc_ = 1.4826 * float(np.median(np.abs(rg - np.median(rg)))) if rg.size > 2 else 0.0
                weight[m] = max(sc_, float(np.sqrt(np.mean(rg * rg))) / 3.0, 1e-3)
        x[free] = sol.x
        r = sol.fun
        dof = max(r.size - len(free), 1)
        # the residuals' scale, robustly (1.4826 MAD: the standard deviation of the bulk, not
        # of the few transients the robust loss set aside), with the degrees of freedom
        mad = 1.4826 * float(np.median(np.abs(r - np.median(r))))
        s2 = mad * mad * r.size / dof
        jac = sol.jac
        # a column of zeros (no sensitivity) means no information at all: held first
        col = np.sqrt((jac * jac).sum(axis=0))
        dead = [free[k] for k in range(len(free)) if col[k] <= 1e-9 * max(col.max(), 1e-300)]
        if dead and len(dead) < len(free):
            held.update(dead)
            free = [i for i in free if i not in dead]
            continue
        jtj = jac.T @ jac
        try:
            cov = s2 * np.linalg.inv(jtj)
            se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        except np.linalg.LinAlgError:
            se = np.full(len(free), np.inf)
        se = np.where(np.isfinite(se), se, np.inf)
        bad = [free[k] for k in range(len(free)) if not se[k] < LIMITS[kinds[free[k]]]]
        if not bad or len(free) == len(bad):
            break
        worst = max(bad, key=lambda i: se[free.index(i)] / LIMITS[kinds[i]])
        held.add(worst)
        free = [i for i in free if i != worst]
        x0 = list(x0)
    out = {}
    ses = dict(zip(free, se, strict=True))
    for i, n in enumerate(names):
        if i in held or i not in ses:
            out[n] = Estimate(
                n, float(x0[i]), math.inf, units_of[i], False, f"not identifiable: {why_not[i]}"
            )
            continue
        e = float(ses[i])
        ok = e < LIMITS[kinds[i]]
        verdict = (
            f"identified ({x[i]:.4g} +/- {e:.2g} {units_of[i]})".replace(" -)", ")")
            if ok
            else f"poorly identified (std. error {e:.2g} over the limit {LIMITS[kinds[i]]:g}): "
            + why_not[i]
        )
        out[n] = Estimate(n, float(x[i]), e, units_of[i], ok, verdict)
    rms = float(np.sqrt(np.mean(residual(np.array([out[n].value for n in names])) ** 2)))
    return out, rms


def _window(log, window):
    if window is None:
        return np.ones(len(log.data), dtype=bool)
    lo, hi = window
    pos = log.position
    if isinstance(lo, str) or isinstance(hi, str):
        if log.start is None:
            raise ValueError("window: times given, but the log has no timestamps")

        def to_s(v):
            if not isinstance(v, str):
                return float(v)  # seconds already
            try:
                stamp = pd.Timestamp(v)
            except ValueError:
                raise ValueError(f"window: {v!r} is not a time") from None
            stamp = stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC")
            return (stamp - log.start).total_seconds()

        lo = -math.inf if lo is None else to_s(lo)
        hi = math.inf if hi is None else to_s(hi)
    lo = -math.inf if lo is None else float(lo)
    hi = math.inf if hi is None else float(hi)
    if not lo < hi:
        raise ValueError(f"window: start {lo} must be before end {hi}")
    return (pos >= lo) & (pos <= hi)


def calibrate(
    log,
    scenario,
    survey=None,
    *,
    window=None,
    thresholds: RigStateThresholds | None = None,
    bin_size: float = 5.0,
    mud_density: float | None = None,
) -> Calibration:
    """Fit friction factors, the hookload offset, torque friction and drillability to a log.

    Parameters
    ----------
    log : DrillingLog
        From :func:`drillsim.io.read_drilling_log`, time- or depth-indexed.
    scenario : Scenario, str, dict or path
        The string, hole, mud, bit and rig (what the log does not record).
    survey : Survey, optional
        The well's path; the scenario's plan if not given.
    window : (start, end), optional
        Part of the log to use: seconds (or metres for a depth log), or UTC times as text.
    thresholds : RigStateThresholds, optional
        Of the rig-state classifier.
    bin_size : float
        Depth bins the measurements are grouped in [m].
    mud_density : float, optional
        [kg/m^3]; the log's median ``mud_density_in``, else the scenario's.

    Returns
    -------
    Calibration
    """
    from drillsim._validate import as_scalar
    from drillsim.bit.models import drillbotics_si
    from drillsim.bit.rock import ccs_unchecked
    from drillsim.dynamics.string_model import MUD_DAMPING
    from drillsim.indicators import drilling_strength, mechanical_specific_energy
    from drillsim.mechanics import StringModel
    from drillsim.mechanics.sheaves import deadline_reading, line_sums
    from drillsim.scenario import assemble, load_scenario

    bin_size = as_scalar("bin_size", bin_size, lo=0.0, hi=500.0, lo_open=True, unit="m")
    sc = load_scenario(scenario)
    well = assemble(sc)
    sv = survey if survey is not None else well.plan.survey
    if mud_density is None:
        rho = (
            float(np.nanmedian(log.values("mud_density_in")))
            if log.has("mud_density_in")
            else sc.mud.density
        )
    else:
        rho = as_scalar("mud_density", mud_density, lo=800.0, hi=2600.0, unit="kg/m^3")
    model = StringModel(sv, well.string, well.wellbore, rho, max_course=30.0)
    dw = sc.rig.drawworks
    sums = {
        d: line_sums(dw.lines, dw.sheave_efficiency, d)[0]
        for d in ("hoisting", "lowering", "static")
    }
    states = classify_rig_states(log, thresholds)
    keep = _window(log, window) & ~log.flags["repeat"].to_numpy()
    depth_log = log.index == "depth"
    bit = log.position if depth_log and not log.has("bit_depth") else log.values("bit_depth")
    nan = np.full(len(bit), np.nan)
    hook = log.values("hookload") if log.has("hookload") else nan
    torque = log.values("surface_torque") if log.has("surface_torque") else nan
    rpm = log.values("surface_rpm") if log.has("surface_rpm") else np.zeros(len(bit))
    wob = log.values("wob_surface") if log.has("wob_surface") else np.zeros(len(bit))
    rop = log.values("rop") if log.has("rop") else nan
    rotating = rpm > (thresholds or RigStateThresholds()).rpm_min
    S = ObservedState
    mode = np.full(len(bit), "", dtype=object)
    direction = np.full(len(bit), "static", dtype=object)
    mode[(states == S.TRIPPING_OUT) & ~rotating] = "pickup"
    direction[states == S.TRIPPING_OUT] = "hoisting"
    mode[(states == S.TRIPPING_IN) & ~rotating] = "slackoff"
    direction[states == S.TRIPPING_IN] = "lowering"
    mode[np.isin(states, [S.TRIPPING_IN, S.TRIPPING_OUT, S.ROTATING_OFF_BOTTOM]) & rotating] = (
        "rotating"
    )
    mode[states == S.ROTARY_DRILLING] = "drilling"
    mode[states == S.SLIDE_DRILLING] = "sliding"
    direction[np.isin(states, [S.ROTARY_DRILLING, S.SLIDE_DRILLING])] = "lowering"
    use = keep & (mode != "") & np.isfinite(bit) & (bit > 0)
    frame = pd.DataFrame(
        {
            "bit": bit,
            "bin": np.round(bit / bin_size) * bin_size,
            "mode": mode,
            "dir": direction,
            "hook": hook,
            "torque": torque,
            "rpm": rpm,
            "wob": np.where(np.isin(mode, ["drilling", "sliding"]), np.nan_to_num(wob), 0.0),
            "rop": rop,
        }
    )[use]
    frame = frame[frame["bin"] > 0]
    geoms: dict = {}

    def geom(d):
        g = geoms.get(d)
        if g is None:
            g = geoms[d] = model.geometry(d)
        return g

    assumptions = [
        f"string: the scenario's ({len(well.string.components)} components from the bit up, "
        f"the top one lengthened to the surface)",
        f"mud density {rho:.0f} kg/m3 in and outside the string",
        f"hole: {', '.join(f'{h.name or h.top} to {h.bottom:.0f} m' for h in sc.hole)}",
        f"survey: {'given' if survey is not None else 'the scenario plan'} "
        f"({len(sv.md)} stations to {sv.md[-1]:.0f} m)",
        f"hookload read through a deadline sensor, {dw.lines} lines, sheave efficiency "
        f"{dw.sheave_efficiency:g}, travelling equipment {dw.travelling_weight / 1e3:.0f} kN",
    ]

    # -- hookload: friction and offset --------------------------------------------------------
    estimates: dict = {}
    hp = (
        frame.dropna(subset=["hook"])
        .groupby(["mode", "dir", "bin"], as_index=False)
        .agg(
            bit=("bit", "median"),
            hook=("hook", "median"),
            wob=("wob", "median"),
            n=("hook", "size"),
        )
    )
    hp = hp[hp["mode"] != "sliding"].reset_index(drop=True)
    # a rig's surface WOB is the off-bottom weight less the hookload: a drilling point adds
    # nothing the off-bottom points do not already say, and brings the WOB channel's error.
    # It is used only where the log has no off-bottom points (an on-bottom depth log), where
    # it gives the rotating weight and so the offset.
    drilling_only = not (hp["mode"] != "drilling").any()
    if not drilling_only:
        hp = hp[hp["mode"] != "drilling"].reset_index(drop=True)
    has_cased = any(geom(float(d)).cased.any() for d in hp["bin"].unique()) if len(hp) else False

    trials: dict = {}

    def trial(d, m):
        # the string at a depth in a mode, its geometry checked once for all the fit's trials
        # (the numbers of model.loads, to the bit)
        t = trials.get((d, m))
        if t is None:
            t = trials[d, m] = model.friction_trials(d, m, geometry=geom(d))
        return t

    def hook_model(x, rows):
        mu_c, mu_o, off = x
        out = np.empty(len(rows))
        for k, (d, m, di, w) in enumerate(rows):
            tr = trial(d, m)
            h = tr.surface(np.where(tr.geometry.cased, mu_c, mu_o), w)[0]
            out[k] = deadline_reading(max(h, 0.0), dw.lines, sums[di], dw.travelling_weight)
        return out + off

    rows = list(zip(hp["bin"].astype(float), hp["mode"], hp["dir"], hp["wob"], strict=True))
    start = [_section_friction(sc, True), _section_friction(sc, False), 0.0]
    if len(hp) >= 3:
        why = [
            "no drag of the cased hole shows in these hookloads (a vertical casing, or no "
            "string in it)"
            if has_cased
            else "the string is never in cased hole here",
            "no drag of the open hole shows in these hookloads (no string in open hole, or "
            "too little of it)",
            "too few points",
        ]
        est, rms = _fit(
            ["cased_friction", "open_hole_friction", "hookload_offset"],
            ["friction", "friction", "offset"],
            start,
            [0.0, 0.0, -5e6],
            [1.0, 1.0, 5e6],
            lambda x: (hook_model(x, rows) - hp["hook"].to_numpy()) / 1e3,
            ["-", "-", "N"],
            why,
            groups=list(hp["mode"]),
        )
        estimates.update(est)
        xfit = [est[n].value for n in ("cased_friction", "open_hole_friction", "hookload_offset")]
        hp["modelled"] = hook_model(xfit, rows)
        assumptions.append(
            f"hookload fit: {len(hp)} points (median of each movement and {bin_size:g} m depth "
            f"bin) from {int(hp['n'].sum())} samples; rms residual {rms:.1f} kN"
        )
    else:
        hp["modelled"] = np.nan
        assumptions.append(
            "hookload: fewer than 3 points with the string moving or rotating off bottom -- "
            "no friction fit"
        )
    hookload_points = pd.DataFrame(
        {
            "bit_depth [m]": hp["bit"],
            "mode": hp["mode"],
            "wob [N]": hp["wob"],
            "samples": hp["n"],
            "measured [N]": hp["hook"],
            "modelled [N]": hp["modelled"],
            "residual [N]": hp["hook"] - hp["modelled"],
        }
    )

    # broomstick curves at the fitted offset, for the plot
    broom: dict = {}
    if len(hp) and "hookload_offset" in estimates:
        lo, hi = float(hp["bit"].min()), float(hp["bit"].max())
        depths = np.linspace(max(lo - 50.0, bin_size), hi + 50.0, 25)
        broom["depth [m]"] = depths
        off = estimates["hookload_offset"].value
        for m, di in (("pickup", "hoisting"), ("slackoff", "lowering"), ("rotating", "static")):
            broom[m] = {}
            for mu in (0.1, 0.2, 0.3, 0.4, 0.5):
                vals = []
                for d in depths:
                    h = trial(float(d), m).surface(mu)[0]
                    vals.append(
                        deadline_reading(max(h, 0.0), dw.lines, sums[di], dw.travelling_weight)
                        + off
                    )
                broom[m][mu] = np.array(vals)

    # -- torque -----------------------------------------------------------------------------
    diameter = sc.bit.diameter
    tq = frame[(frame["rpm"] > 0) & np.isin(frame["mode"], ["rotating", "drilling"])]
    tp = (
        tq.dropna(subset=["torque"])
        .groupby(["mode", "bin"], as_index=False)
        .agg(
            bit=("bit", "median"),
            torque=("torque", "median"),
            wob=("wob", "median"),
            rpm=("rpm", "median"),
            n=("torque", "size"),
        )
    )
    trows = list(zip(tp["bin"].astype(float), tp["mode"], tp["wob"], tp["rpm"], strict=True))

    def torque_model(x, rows):
        mu_c, mu_o, mu_b = x
        out = np.empty(len(rows))
        for k, (d, m, w, n) in enumerate(rows):
            tr = trial(d, m)
            tob = mu_b * w * diameter / 3.0 if m == "drilling" else 0.0
            t = tr.surface(np.where(tr.geometry.cased, mu_c, mu_o), w, tob)[1]
            out[k] = t + MUD_DAMPING * d * n * 2.0 * math.pi / 60.0
        return out

    has_drilling = bool((tp["mode"] == "drilling").any()) if len(tp) else False
    has_off_bottom = bool((tp["mode"] == "rotating").any()) if len(tp) else False
    if len(tp) >= 3:
        tstart = [
            estimates["cased_friction"].value if "cased_friction" in estimates else start[0],
            estimates["open_hole_friction"].value
            if "open_hole_friction" in estimates
            else start[1],
            _bit_mu(sc, well),
        ]
        test, trms = _fit(
            ["torque_cased_friction", "torque_open_hole_friction", "bit_friction"],
            ["friction", "friction", "bit_friction"],
            tstart,
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 3.0],
            lambda x: (torque_model(x, trows) - tp["torque"].to_numpy()) / 1e3,
            ["-", "-", "-"],
            [
                "the torque shows no contact with the cased hole"
                if has_off_bottom
                else "no rotation off bottom: the string's and the bit's torque cannot be told "
                "apart, the string's is held at the hookload fit's (or the scenario's) friction",
                "the torque shows no contact with the open hole"
                if has_off_bottom
                else "no rotation off bottom: the string's and the bit's torque cannot be told "
                "apart, the string's is held at the hookload fit's (or the scenario's) friction",
                "no on-bottom torque" if not has_drilling else "the WOB does not vary enough",
            ],
            hold=() if has_off_bottom else ("torque_cased_friction", "torque_open_hole_friction"),
            groups=list(tp["mode"]),
        )
        estimates.update(test)
        tp["modelled"] = torque_model([test[n].value for n in test], trows)
        assumptions.append(
            f"torque fit: {len(tp)} points from {int(tp['n'].sum())} samples rotating; rms "
            f"residual {trms:.2f} kN.m; the mud's viscous drag on the string "
            f"{MUD_DAMPING:g} N.m.s per m of string"
        )
    else:
        tp["modelled"] = np.nan
    torque_points = pd.DataFrame(
        {
            "bit_depth [m]": tp["bit"],
            "mode": tp["mode"],
            "wob [N]": tp["wob"],
            "samples": tp["n"],
            "measured [N.m]": tp["torque"],
            "modelled [N.m]": tp["modelled"],
            "residual [N.m]": tp["torque"] - tp["modelled"],
        }
    )

    # -- drillability -------------------------------------------------------------------------
    dr = frame[
        (frame["mode"] == "drilling") & (frame["rop"] > 0) & (frame["wob"] > 0) & (frame["rpm"] > 0)
    ]
    drill = pd.DataFrame()
    if len(dr):
        g = (
            dr.groupby("bin", as_index=False)
            .agg(
                depth=("bit", "median"),
                wob=("wob", "median"),
                rpm=("rpm", "median"),
                rop=("rop", "median"),
                torque=("torque", "median"),
            )
            .sort_values("depth")
        )
        tvd = sv.interpolate(np.minimum(g["depth"].to_numpy(), sv.md[-1])).tvd
        rocks = [well.formation_at(float(t)) for t in tvd]
        # the DSATS bit friction at each depth: the bit's aggressiveness times the rock's there
        mu_bit = sc.bit.aggressiveness * np.array([f.aggressiveness for f in rocks])
        eff = sc.bit.efficiency
        # DSATS with the thrust term, inverted for the rock's CCS: ROP is linear in 1/(CCS/Eff
        # - 4 W / (pi D^2)), so the inversion is closed-form (drillbotics_si at CCS = 1 Pa,
        # no thrust term, gives 13.33 RPM mu WOB Eff / D per pascal)
        rop_unit = np.array(
            [
                drillbotics_si(mu, w, n, 1.0, diameter, 1.0)[0]
                for mu, w, n in zip(mu_bit, g["wob"], g["rpm"], strict=True)
            ]
        )
        area = math.pi / 4.0 * diameter**2
        ccs = eff * (rop_unit / g["rop"].to_numpy() + g["wob"].to_numpy() / area)
        tob = np.full(len(g), np.nan)
        if np.isfinite(g["torque"]).any():
            # the string's share of the surface torque: the torque fit's model, off bottom
            # (no bit torque), at the fitted torque friction or the scenario's
            fr = [
                estimates[n].value if n in estimates else start[i]
                for i, n in enumerate(("torque_cased_friction", "torque_open_hole_friction"))
            ]
            rows_off = [
                (float(b), "rotating", 0.0, n) for b, n in zip(g["bin"], g["rpm"], strict=True)
            ]
            string_t = torque_model([fr[0], fr[1], 0.0], rows_off)
            tob = np.maximum(g["torque"].to_numpy() - string_t, 0.0)
        doc = g["rop"].to_numpy() / (g["rpm"].to_numpy() / 60.0)
        mse = np.where(
            np.isfinite(tob),
            mechanical_specific_energy(
                g["wob"].to_numpy(),
                g["rpm"].to_numpy(),
                np.nan_to_num(tob),
                g["rop"].to_numpy(),
                diameter,
            ),
            np.nan,
        )
        ds = drilling_strength(g["wob"].to_numpy(), doc, diameter)
        # the UCS under the scenario's formation's friction angle and the overbalance of the
        # mud's hydrostatic head over the pore pressure (annular friction left out)
        # (CCS is linear in UCS: UCS = CCS less the confinement, the CCS of a UCS of 0)
        ucs = np.array(
            [
                c - ccs_unchecked(0.0, f.friction_angle, max((rho - f.pore_gradient) * _G * t, 0.0))
                for c, f, t in zip(ccs, rocks, tvd, strict=True)
            ]
        )
        edges = np.concatenate([[tvd[0]], 0.5 * (tvd[1:] + tvd[:-1])]) if len(tvd) else tvd
        drill = pd.DataFrame(
            {
                "depth [m]": g["depth"].to_numpy(),
                "tvd [m]": tvd,
                "top_tvd [m]": edges,
                "wob [N]": g["wob"].to_numpy(),
                "rpm [rpm]": g["rpm"].to_numpy(),
                "rop [m/s]": g["rop"].to_numpy(),
                "ccs [Pa]": ccs,
                "ucs [Pa]": ucs,
                "tob [N.m]": tob,
                "mse [Pa]": mse,
                "ds [Pa]": ds,
            }
        )
        assumptions.append(
            f"drillability: DSATS bit model with the scenario's bit efficiency {eff:g} and "
            f"aggressiveness {mu_bit.min():.3g}-{mu_bit.max():.3g} (bit x formation); UCS "
            "from CCS with the "
            "formation's friction angle and the mud's hydrostatic overbalance"
        )
    return Calibration(
        estimates, hookload_points, torque_points, drill, states, sc, assumptions, broom
    )


def _section_friction(sc, cased: bool) -> float:
    vals = [h.friction for h in sc.hole if h.cased == cased]
    return float(vals[-1]) if vals else 0.25


def _bit_mu(sc, well) -> float:
    """The torque fit's starting bit friction: the bit's aggressiveness times a middle rock's."""
    f = well.formations[len(well.formations) // 2] if well.formations else None
    return sc.bit.aggressiveness * (f.aggressiveness if f is not None else 1.0)
