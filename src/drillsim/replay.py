"""Replay a real well: the simulator driven along a drilling log, model against measurement.

:func:`replay` puts the simulator's bit on bottom at each depth the log drilled (a depth bin
of its on-bottom samples), in a hole along the well's real survey
(:meth:`drillsim.engine.Simulator.place`), and drills with the log's measured WOB, RPM and
flow, the ROP capped at the measured one, until the rig's WOB control has settled
(``settle`` seconds, five drill-off time constants by default). The simulator's readings over
the last ``average`` seconds -- hookload, surface torque, standpipe pressure and ROP -- are
set beside the log's medians in the bin; the residuals are measured minus modelled.

The figures depend on what the scenario assumes and the log does not record: the string, the
mud's rheology, the nozzles and the BHA's pressure drops (the SPP), the bit and the rock (the
ROP), the friction factors (a calibrated scenario, :func:`drillsim.calibration.calibrate`,
brings its own).
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from drillsim.rig_states import ObservedState, RigStateThresholds, classify_rig_states

__all__ = ["Replay", "replay"]

#: Measured vs modelled channels of a replay: (channel, unit, figure factor, figure unit).
COMPARED = (
    ("hookload", "N", 1e-3, "kN"),
    ("surface_torque", "N.m", 1e-3, "kN.m"),
    ("spp", "Pa", 1e-6, "MPa"),
    ("rop", "m/s", 3600.0, "m/h"),
)


@dataclass
class Replay:
    """The result of :func:`replay`.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per depth bin: ``depth [m]``, the log's ``wob [N]``, ``rpm [rpm]``,
        ``flow_in [m3/s]``, then ``<channel> measured [unit]``, ``<channel> modelled
        [unit]`` and ``<channel> residual [unit]`` for each of :data:`COMPARED`.
    assumptions : list of str
    """

    table: pd.DataFrame
    assumptions: list = field(default_factory=list)

    def summary(self) -> pd.DataFrame:
        """Mean and standard deviation of each residual, and the mean measured value, per
        channel (in the channel's SI unit)."""
        rows = []
        for ch, unit, _, _ in COMPARED:
            r = self.table[f"{ch} residual [{unit}]"].dropna()
            m = self.table[f"{ch} measured [{unit}]"].dropna()
            if r.empty:
                continue
            rows.append(
                {
                    "channel": ch,
                    "unit": unit,
                    "points": int(r.size),
                    "mean measured": float(m.mean()),
                    "mean residual": float(r.mean()),
                    "residual std": float(r.std(ddof=1)) if r.size > 1 else float("nan"),
                    "mean |residual| / measured": float((r.abs() / m.loc[r.index].abs()).mean()),
                }
            )
        return pd.DataFrame(rows)

    def figure(self):
        """Measured and modelled channels against depth, and their residuals (matplotlib)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = self.table
        fig, axes = plt.subplots(1, len(COMPARED), figsize=(13, 6), sharey=True)
        for ax, (ch, unit, f, shown) in zip(axes, COMPARED, strict=True):
            ax.plot(t[f"{ch} measured [{unit}]"] * f, t["depth [m]"], ".", ms=3, label="measured")
            ax.plot(t[f"{ch} modelled [{unit}]"] * f, t["depth [m]"], "-", lw=1, label="modelled")
            ax.set_xlabel(f"{ch.replace('_', ' ')} [{shown}]")
            ax.legend(fontsize=8)
        axes[0].invert_yaxis()
        axes[0].set_ylabel("depth [m MD]")
        fig.tight_layout()
        return fig

    def write_html(self, path, title: str = "drillsim replay") -> None:
        """An HTML page with the summary table, the assumptions and the figure."""
        import html
        from pathlib import Path

        import matplotlib.pyplot as plt

        fig = self.figure()
        buf = io.StringIO()
        fig.savefig(buf, format="svg")
        plt.close(fig)
        notes = "".join(f"<li>{html.escape(a)}</li>" for a in self.assumptions)
        page = (
            f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
            "</title><style>body{font-family:sans-serif;margin:2em}td,th{padding:3px 8px;"
            f"border-bottom:1px solid #ddd}}</style></head><body><h1>{html.escape(title)}</h1>"
            + self.summary().to_html(index=False, float_format=lambda v: f"{v:.4g}")
            + f"<h2>Assumptions</h2><ul>{notes}</ul><div>{buf.getvalue()}</div></body></html>"
        )
        Path(path).write_text(page, encoding="utf-8")


def replay(
    log,
    scenario,
    survey=None,
    *,
    bin_size: float = 5.0,
    settle: float | None = None,
    average: float = 10.0,
    thresholds: RigStateThresholds | None = None,
) -> Replay:
    """Drive the simulator along a log's on-bottom samples and compare.

    Parameters
    ----------
    log : DrillingLog
        Time- or depth-indexed; its on-bottom samples (rig states rotary or slide drilling)
        are replayed. Needs WOB, RPM and flow; ROP caps the simulator's where given.
    scenario : Scenario, str, dict or path
    survey : Survey, optional
        The well's path; the scenario's plan if not given.
    bin_size : float
        Depth bins [m].
    settle : float, optional
        Simulated time drilled at each depth before the readings are taken [s]; five of the
        rig's drill-off time constants if not given.
    average : float
        Simulated time the readings are averaged over, at the end of ``settle`` [s].

    Returns
    -------
    Replay
    """
    from drillsim._validate import as_scalar
    from drillsim.engine import Simulator
    from drillsim.engine.simulator import DRILL_OFF_TIME
    from drillsim.interface import Setpoints

    bin_size = as_scalar("bin_size", bin_size, lo=0.0, hi=500.0, lo_open=True, unit="m")
    average = as_scalar("average", average, lo=0.0, hi=3600.0, lo_open=True, unit="s")
    settle = (
        5.0 * DRILL_OFF_TIME + average
        if settle is None
        else as_scalar("settle", settle, lo=average, hi=36000.0, unit="s")
    )
    sim = Simulator(scenario)
    path = survey if survey is not None else sim.plan.survey
    states = classify_rig_states(log, thresholds)
    on = np.isin(states, [ObservedState.ROTARY_DRILLING, ObservedState.SLIDE_DRILLING])
    on &= ~log.flags["repeat"].to_numpy()
    depth = log.position if log.index == "depth" else log.values("hole_depth")
    need = {"wob_surface": "WOB", "surface_rpm": "RPM", "flow_in": "flow"}
    for ch, what in need.items():
        if not log.has(ch):
            raise ValueError(f"{log.path}: a replay needs the {what} ({ch}); the log has none")
    frame = pd.DataFrame(
        {
            "depth": depth,
            "wob": log.values("wob_surface"),
            "rpm": log.values("surface_rpm"),
            "flow": log.values("flow_in"),
            **{
                ch: (log.values(ch) if log.has(ch) else np.full(len(depth), np.nan))
                for ch, *_ in COMPARED
            },
        }
    )[on]
    lo = max(sim.start_md + 1e-3, float(path.md[0]))
    hi = min(sim.total_depth, float(path.md[-1]))
    frame = frame[(frame["depth"] > lo) & (frame["depth"] <= hi)].dropna(
        subset=["wob", "rpm", "flow"]
    )
    if frame.empty:
        raise ValueError(
            f"{log.path}: no on-bottom samples between the scenario's shoe ({lo:.0f} m) and "
            f"the end of the survey or plan ({hi:.0f} m)"
        )
    frame["bin"] = np.floor(frame["depth"] / bin_size) * bin_size
    bins = frame.groupby("bin").median()
    dt = sim.dt
    n_settle = max(round(settle / dt), 1)
    n_avg = max(round(average / dt), 1)
    rows = []
    for _, b in bins.iterrows():
        sim.place(float(b["depth"]), path)
        sp = Setpoints(
            wob=float(np.clip(b["wob"], 0.0, 2e6)),
            rpm=float(np.clip(b["rpm"], 0.0, 1000.0)),
            flow_rate=float(np.clip(b["flow"], 0.0, 1.0)),
            rop_max=float(np.clip(b["rop"], 1e-5, 1.0)) if np.isfinite(b["rop"]) else 0.1,
            on_bottom=True,
        )
        got = {ch: [] for ch, *_ in COMPARED}
        for k in range(n_settle):
            m = sim.step(sp)
            if k >= n_settle - n_avg:
                for ch, *_ in COMPARED:
                    got[ch].append(getattr(m, ch))
        row = {
            "depth [m]": float(b["depth"]),
            "wob [N]": float(b["wob"]),
            "rpm [rpm]": float(b["rpm"]),
            "flow_in [m3/s]": float(b["flow"]),
        }
        for ch, unit, _, _ in COMPARED:
            meas = float(b[ch])
            mod = float(np.mean(got[ch]))
            row[f"{ch} measured [{unit}]"] = meas
            row[f"{ch} modelled [{unit}]"] = mod
            row[f"{ch} residual [{unit}]"] = meas - mod
        rows.append(row)
    sc = sim.scenario
    assumptions = [
        f"scenario {sc.name!r}: its string, bit ({sc.bit.diameter * 1000:.0f} mm, nozzles "
        f"{', '.join(f'{d * 1000 / 0.79375:.0f}/32 in' for d in sc.bit.nozzles)}), mud "
        f"({sc.mud.density:.0f} kg/m3, its Fann readings) and rock",
        f"hole friction factors {', '.join(f'{h.friction:g}' for h in sc.hole)}; hookload "
        f"sensor bias {sc.sensors.hookload.bias / 1e3:.0f} kN",
        f"{len(rows)} depth bins of {bin_size:g} m; {settle:g} s drilled at each, readings "
        f"averaged over the last {average:g} s",
    ]
    return Replay(pd.DataFrame(rows), assumptions)
