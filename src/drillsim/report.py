"""End-of-well report: one self-contained HTML file (figures embedded as PNG)."""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path

import numpy as np

from drillsim._text import plot_text
from drillsim.interface import RigState

__all__ = ["summary_rows", "write_report"]


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _table(rows, header) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


#: Summary entries as people read them: (label, unit, format). A unit that is a kind of
#: drillsim.units is shown in the unit system asked for, the value converted from SI; any other
#: is a fixed label.
_SUMMARY = {
    "scenario": ("scenario", "", "{}"),
    "driller": ("driller", "", "{}"),
    "td_reached": ("TD reached", "", "{}"),
    "final_md_m": ("final hole depth, MD", "length", "{:,.1f}"),
    "planned_td_m": ("planned TD, MD", "length", "{:,.1f}"),
    "simulated_time_s": ("simulated time to the end", "h", "{:,.2f}"),
    "wall_time_s": ("wall time", "s", "{:,.1f}"),
    "realtime_factor": ("speed", "x real time", "{:,.0f}"),
    "average_rop_m_per_h": ("average on-bottom ROP", "rop", "{:.4g}"),
    "tortuosity_deg_per_30m": ("tortuosity over the plan", "dls", "{:.3f}"),
    "limit_violations": ("hard-limit violations", "steps", "{:,}"),
    "stick_slip_time_fraction": ("rotating time in stick-slip", "%", "{:.2f}"),
    "mitigation_events": ("mitigation protocols run", "", "{}"),
    "bit_dull_grade": ("bit dull grade at the end, IADC", "0-8", "{:.2f}"),
    "events": ("events recorded", "", "{:,}"),
    "surveys": ("survey stations", "", "{}"),
}

#: A summary value times these is SI (the ROP's key is in m/h) ...
_TO_SI = {"average_rop_m_per_h": 1.0 / 3600.0}
#: ... or in the fixed unit it is shown in (hours, per cent)
_SHOWN_AS = {"simulated_time_s": 1.0 / 3600.0, "stick_slip_time_fraction": 100.0}


def summary_rows(summary: dict, system: str = "metric", keys=None) -> list[tuple[str, str, str]]:
    """A run's summary as people read it: ``(label, value, unit)`` rows, lengths, ROP and
    tortuosity in the unit ``system`` (``"si"``, ``"metric"``, ``"field"``) gives them.

    Parameters
    ----------
    summary : dict
        :attr:`drillsim.runner.RunResult.summary` (SI, the unit in each key).
    system : str
        The unit system of the lengths, ROP and tortuosity shown.
    keys : iterable of str, optional
        The entries to show, in the table's order; all it has if None. The targets' miss
        distances come last either way.
    """
    from drillsim import units

    if system not in units.SYSTEMS:
        raise ValueError(f"system must be one of {sorted(units.SYSTEMS)}; got {system!r}")
    rows = []
    for key in _SUMMARY if keys is None else keys:
        label, unit, fmt = _SUMMARY[key]
        if key not in summary:
            continue
        v = summary[key]
        if key == "td_reached":
            v = "yes" if v else "no"
        elif unit in units.KINDS:
            target = units.unit_for(unit, system)
            v = float(units.from_si(v * _TO_SI.get(key, 1.0), unit, target))
            unit = units.unit_label(target)
        elif key in _SHOWN_AS:
            v = v * _SHOWN_AS[key]
        rows.append((label, fmt.format(v), unit))
    length = units.unit_for("length", system)
    for t in summary.get("targets", []):
        miss = float(units.from_si(t["miss_distance_m"], "length", length))
        rows.append((f"miss distance, target {t['name']}", f"{miss:.2f}", units.unit_label(length)))
    return rows


def _summary_rows(summary: dict) -> list[tuple[str, str, str]]:
    rows = summary_rows(summary)
    for name, v in (summary.get("optimiser") or {}).items():
        rows.append(
            (f"optimiser's best in {name}", f"{v['wob_N'] / 1e3:.1f} kN, {v['rpm']:.0f} rpm", "")
        )
    return rows


def _inputs_rows(sc) -> list[tuple[str, str]]:
    rows = []
    for i, c in enumerate(sc.drill_string.components):
        grade = f", {c.grade}" if c.grade else ""
        rows.append(
            (
                f"string [{i}] {c.name or c.kind}",
                f"{c.kind}, OD {c.od / 0.0254:.3f} in, ID {c.id / 0.0254:.3f} in, "
                f"{c.length:,.1f} m{grade}",
            )
        )
    bha = sc.drill_string.bha
    rows.append(("BHA", bha.type.replace("_", " ")))
    rows.append(
        (
            "bit",
            f"{sc.bit.diameter / 0.0254:.3f} in, {len(sc.bit.nozzles)} nozzles, "
            f"aggressiveness {sc.bit.aggressiveness:g}, efficiency {sc.bit.efficiency:g}",
        )
    )
    rows.append(("mud", f"{sc.mud.density / 1000:.3f} sg, Fann {dict(sc.mud.fann)}"))
    r = sc.rig
    rows.append(
        (
            "rig",
            f"top drive {r.top_drive.max_rpm:g} rpm / {r.top_drive.max_torque / 1e3:g} kN.m, "
            f"pumps {r.pumps.max_flow * 60e3:,.0f} L/min / {r.pumps.max_pressure / 1e5:,.0f} bar, "
            f"drawworks {r.drawworks.max_hookload / 1e3:,.0f} kN, {r.drawworks.lines} lines",
        )
    )
    for h in sc.hole:
        rows.append(
            (
                f"hole {h.name}",
                f"{h.top:,.0f}-{h.bottom:,.0f} m, {h.diameter / 0.0254:.3f} in, "
                f"{'cased' if h.cased else 'open'}, friction {h.friction:g}",
            )
        )
    return rows


def write_report(store, run_id: int, path) -> Path:
    """Write the end-of-well report of a run to ``path`` (HTML) and return the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drillsim.io.exports import definitive_survey
    from drillsim.mechanics import StringModel
    from drillsim.scenario import assemble, load_scenario

    info = store.run(run_id)
    import yaml

    sc = load_scenario(yaml.safe_load(info["scenario_yaml"]))
    well = assemble(sc)
    plan = well.plan.survey
    log = store.log(run_id)
    step = max(1, len(log) // 4000)
    lg = log.iloc[::step]
    surv = definitive_survey(store, run_id, plan_above=plan)
    targets = well.plan.targets
    last = targets[-1]
    vs_az = float(np.degrees(np.arctan2(last.east, last.north)))
    figs = []

    # plan vs actual: vertical section and plan view
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.6))
    vs_plan = plan.vertical_section(vs_az)
    c, s = np.cos(np.radians(vs_az)), np.sin(np.radians(vs_az))
    a1.plot(vs_plan, plan.tvd, "k--", label="plan")
    a1.plot(log["north [m]"] * c + log["east [m]"] * s, log["tvd [m]"], "C0", label="drilled")
    a1.plot(surv["N [m]"] * c + surv["E [m]"] * s, surv["TVD [m]"], "C1.", ms=4, label="surveys")
    for t in targets:
        a1.plot(t.north * c + t.east * s, t.tvd, "rx", ms=9)
        a2.add_patch(plt.Circle((t.east, t.north), t.radius, fill=False, color="r"))
    a1.invert_yaxis()
    a1.set_xlabel(f"vertical section at {vs_az:.1f} deg [m]")
    a1.set_ylabel("TVD [m]")
    a1.legend()
    a2.plot(plan.east, plan.north, "k--", label="plan")
    a2.plot(log["east [m]"], log["north [m]"], "C0", label="drilled")
    a2.set_xlabel("east [m]")
    a2.set_ylabel("north [m]")
    a2.set_aspect("equal", adjustable="datalim")
    a2.legend()
    fig.tight_layout()
    figs.append(("Plan vs actual", _png(fig)))

    # time and depth logs
    chans = [
        ("wob [N]", 1e-3, "WOB [kN]"),
        ("surface_rpm [rpm]", 1.0, "RPM [rev/min]"),
        ("surface_torque [N.m]", 1e-3, "torque [kN.m]"),
        ("hookload [N]", 1e-3, "hookload [kN]"),
        ("spp [Pa]", 1e-5, "SPP [bar]"),
        ("flow_in [m3/s]", 6e4, "flow [L/min]"),
        ("rop [m/s]", 3600.0, "ROP [m/h]"),
        ("mse [Pa]", 1e-6, "MSE [MPa]"),
    ]
    for xname, xcol, xlabel in (
        ("time", None, "time [h]"),
        ("depth", "hole_depth [m]", "hole depth [m]"),
    ):
        fig, axes = plt.subplots(len(chans), 1, figsize=(11, 12), sharex=True)
        x = lg.index.to_numpy() / 3600.0 if xcol is None else lg[xcol].to_numpy()
        for ax, (col, f, label) in zip(axes, chans, strict=True):
            ax.plot(x, lg[col].to_numpy() * f, lw=0.6)
            ax.set_ylabel(label, fontsize=8)
        axes[-1].set_xlabel(xlabel)
        fig.tight_layout()
        figs.append((f"{xname.capitalize()} logs", _png(fig)))

    # the engineer's pages: time-depth, depth tracks (depth down), ECD in its window, the
    # hole's direction against the plan, bit wear -- tops and the casing shoe marked
    tops_md = {}
    for f in well.formations:
        if f.top_tvd <= 0.0 or f.top_tvd > float(plan.tvd[-1]):
            continue
        k = int(np.searchsorted(plan.tvd, f.top_tvd))
        tops_md[f.name] = float(plan.md[min(k, len(plan.md) - 1)])
    shoe = well.start_md

    def marks(ax, vertical=True):
        line = ax.axhline if vertical else ax.axvline
        for name, md_top in tops_md.items():
            line(md_top, color="0.6", lw=0.6, ls="--")
            if vertical:
                ax.text(
                    ax.get_xlim()[1],
                    md_top,
                    f" {plot_text(name)}",
                    fontsize=6,
                    va="bottom",
                    ha="right",
                )
        line(shoe, color="k", lw=0.9)

    hd = log["hole_depth [m]"].to_numpy()
    t_days = log.index.to_numpy() / 86400.0
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(t_days, hd, lw=1.0)
    ax.set_xlabel("time [days]")
    ax.set_ylabel("hole depth [m MD]")
    ax.invert_yaxis()
    ax.grid(alpha=0.3)
    marks(ax)
    ax.set_title("time-depth curve (casing shoe solid, formation tops dashed)", fontsize=9)
    fig.tight_layout()
    figs.append(("Time-depth", _png(fig)))

    on = log[log["rig_state [-]"].isin([RigState.ROTATING, RigState.SLIDING])].iloc[::step]
    tracks = (
        ("rop [m/s]", 3600.0, "ROP [m/h]"),
        ("wob_surface [N]", 1e-3, "WOB [kN]"),
        ("surface_rpm [rpm]", 1.0, "RPM [rev/min]"),
        ("surface_torque [N.m]", 1e-3, "torque [kN.m]"),
        ("spp [Pa]", 1e-5, "SPP [bar]"),
        ("mse [Pa]", 1e-6, "MSE [MPa]"),
    )
    fig, axes = plt.subplots(1, len(tracks), figsize=(12, 7), sharey=True)
    y = on["hole_depth [m]"].to_numpy()
    for ax, (col, f, label) in zip(axes, tracks, strict=True):
        ax.plot(on[col].to_numpy() * f, y, lw=0.5)
        ax.set_xlabel(label, fontsize=8)
        ax.grid(alpha=0.3)
        marks(ax)
    axes[0].set_ylabel("hole depth [m MD]")
    axes[0].invert_yaxis()
    fig.suptitle("drilling parameters by depth (on bottom)", fontsize=10)
    fig.tight_layout()
    figs.append(("Depth tracks", _png(fig)))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 6), sharey=True)
    circ = log[log["flow_in [m3/s]"] > 0.01].iloc[::step]
    a1.plot(
        circ["ecd [kg/m3]"].to_numpy() / 1000.0,
        circ["hole_depth [m]"],
        ".",
        ms=1,
        label="ECD at the bit (circulating)",
    )
    md_f, pore, frac = [], [], []
    for f in well.formations:
        top = tops_md.get(f.name, shoe if f.top_tvd <= float(plan.tvd[-1]) else None)
        if top is None:
            continue
        md_f.append(max(top, shoe))
        pore.append(f.pore_gradient / 1000.0)
        frac.append(f.fracture_gradient / 1000.0)
    md_f.append(float(hd.max()))
    pore.append(pore[-1] if pore else np.nan)
    frac.append(frac[-1] if frac else np.nan)
    a1.step(pore, md_f, where="post", color="C3", label="pore pressure")
    a1.step(frac, md_f, where="post", color="C2", label="fracture pressure")
    a1.axvline(sc.mud.density / 1000.0, color="k", lw=0.6, ls=":", label="mud weight")
    a1.set_xlabel("equivalent density [sg]")
    a1.set_ylabel("hole depth [m MD]")
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3)
    a1.invert_yaxis()
    a2.plot(log["dull_grade [-]"].iloc[::step].to_numpy(), log["hole_depth [m]"].iloc[::step])
    a2.set_xlabel("bit dull grade (IADC, 0-8)")
    a2.grid(alpha=0.3)
    for ax in (a1, a2):
        marks(ax)
    fig.suptitle("ECD against the pore-fracture window, and bit wear", fontsize=10)
    fig.tight_layout()
    figs.append(("ECD window and bit wear", _png(fig)))

    fig, axes = plt.subplots(1, 3, figsize=(11, 6), sharey=True)
    for ax, (col, pcol, label) in zip(
        axes,
        (
            ("Inc [deg]", "inc", "inclination [deg]"),
            ("Azi [deg]", "azi", "azimuth [deg]"),
            ("DLS [deg/30m]", "dls", "DLS [deg/30 m]"),
        ),
        strict=True,
    ):
        ax.plot(getattr(plan, pcol), plan.md, "C0", lw=1.0, label="plan")
        ax.plot(surv[col], surv["MD [m]"], "C1.-", ms=3, lw=0.8, label="definitive survey")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        marks(ax)
    axes[0].set_ylabel("MD [m]")
    axes[0].invert_yaxis()
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    figs.append(("Direction against the plan", _png(fig)))

    # the automated driller: setpoints against readings, the limiter in control, stick-slip
    if "active_limiter [-]" in lg.columns and lg["active_limiter [-]"].max() > 0:
        x = lg["hole_depth [m]"].to_numpy()
        fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True)
        axes[0].plot(x, lg["wob_surface [N]"].to_numpy() * 1e-3, lw=0.5, label="surface WOB")
        axes[0].plot(x, lg["wob_setpoint [N]"].to_numpy() * 1e-3, lw=0.8, label="setpoint")
        axes[0].set_ylabel("WOB [kN]", fontsize=8)
        axes[1].plot(x, lg["surface_rpm [rpm]"].to_numpy(), lw=0.5, label="surface RPM")
        axes[1].plot(x, lg["rpm_setpoint [rpm]"].to_numpy(), lw=0.8, label="setpoint")
        axes[1].set_ylabel("RPM [rev/min]", fontsize=8)
        axes[2].plot(x, lg["active_limiter [-]"].to_numpy(), ".", ms=1)
        axes[2].set_yticks([0, 1, 2, 3, 4], ["none", "WOB", "ROP", "torque", "dP"])
        axes[2].set_ylabel("active limiter", fontsize=8)
        axes[3].plot(x, lg["sss [-]"].to_numpy(), lw=0.5, label="SSS (truth)")
        axes[3].plot(x, lg["mitigation [-]"].to_numpy(), lw=0.8, label="mitigation code")
        axes[3].set_ylabel("SSS, mitigation", fontsize=8)
        for ax in (axes[0], axes[1], axes[3]):
            ax.legend(fontsize=7, loc="upper right")
        axes[-1].set_xlabel("hole depth [m]")
        fig.tight_layout()
        figs.append(("Automated driller", _png(fig)))

    # broomstick on the definitive survey, with the simulated hookloads
    from drillsim.trajectory import minimum_curvature

    sv = minimum_curvature(
        surv["MD [m]"].to_numpy(), surv["Inc [deg]"].to_numpy(), surv["Azi [deg]"].to_numpy()
    )
    model = StringModel(sv, well.string, well.wellbore, sc.mud.density)
    depths = np.linspace(max(well.start_md, 100.0), float(sv.md[-1]), 12)
    fr = [0.1, 0.2, 0.3, 0.4]
    bs = model.broomstick(depths, fr)
    fig, ax = plt.subplots(figsize=(7, 6))
    for i in range(len(fr)):
        ax.plot(bs["pickup"][i] / 1e3, depths, "C3", lw=0.8, alpha=0.4 + 0.15 * i)
        ax.plot(bs["slackoff"][i] / 1e3, depths, "C0", lw=0.8, alpha=0.4 + 0.15 * i)
        for mode, color in (("pickup", "C3"), ("slackoff", "C0")):
            ax.annotate(
                f"mu {fr[i]:g}",
                (bs[mode][i][-1] / 1e3, depths[-1]),
                fontsize=6,
                color=color,
                ha="center",
                va="bottom",
            )
    ax.plot(bs["rotating"][0] / 1e3, depths, "k", lw=1.2, label="rotating off bottom")
    rot = (log["rig_state [-]"] == RigState.ROTATING) & (log["wob [N]"] < 1e3)
    ax.plot(
        log.loc[rot, "hookload [N]"] / 1e3,
        log.loc[rot, "bit_depth [m]"],
        "g.",
        ms=2,
        label="simulated (deadline) hookload, off bottom",
    )
    drl = log["rig_state [-]"].isin([RigState.ROTATING, RigState.SLIDING])
    ax.plot(
        log.loc[drl, "hookload [N]"].iloc[::20] / 1e3,
        log.loc[drl, "bit_depth [m]"].iloc[::20],
        "m.",
        ms=1.5,
        label="simulated hookload, drilling",
    )
    ax.invert_yaxis()
    ax.set_xlabel("hookload [kN] (pick-up red, slack-off blue; friction 0.1-0.4)")
    ax.set_ylabel("bit depth [m]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("Broomstick", _png(fig)))

    summary = info.get("summary") or {}
    srows = _summary_rows(summary)
    survey_rows = [
        tuple(f"{v:.2f}" if isinstance(v, float) else v for v in r)
        for r in surv.itertuples(index=False)
    ]
    events = [(f"{t / 3600:.2f}", k, m) for t, k, m in store.events(run_id)]
    # what the driller changed on the rig display (time, MD, what, old -> new)
    operator = [(t, m) for t, k, m in events if k == "operator"]
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>drillsim end-of-well report: run {run_id} ({html.escape(sc.name)})</title>",
        "<style>body{font-family:sans-serif;max-width:1150px;margin:auto}"
        "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;"
        "padding:2px 6px}img{max-width:100%}</style></head><body>",
        f"<h1>End-of-well report: run {run_id}, scenario {html.escape(sc.name)}</h1>",
        f"<p>{html.escape(sc.description)}</p>",
        "<h2>Summary</h2>",
        _table(srows, ("figure", "value", "unit")),
        "<h2>Inputs</h2>",
        _table(_inputs_rows(sc), ("item", "value")),
    ]
    for title, src in figs:
        parts += [f"<h2>{title}</h2>", f"<img src='{src}' alt='{title}'>"]
    parts += [
        "<h2>Operator changes</h2>",
        _table(operator, ("time [h]", "change (at MD)"))
        if operator
        else "<p>None: the automation drilled within the limits it started with.</p>",
        "<h2>Definitive survey</h2>",
        _table(survey_rows, tuple(surv.columns)),
        "<h2>Events</h2>",
        _table(events, ("time [h]", "kind", "message")),
        "</body></html>",
    ]
    path = Path(path)
    path.write_text("\n".join(parts), encoding="utf-8")
    return path
