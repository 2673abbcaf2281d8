"""The ``drillsim`` command line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from drillsim import units

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="drillsim: automated directional drilling -- well geometry, string loads, simulation.",
)
console = Console()

_SYSTEM_HELP = "Unit system of the output: si, field or metric."


def _fmt(value, kind, system, digits=1):
    return f"{units.from_si(value, kind, units.unit_for(kind, system)):,.{digits}f}"


def _u(kind, system):
    return (
        units.unit_for(kind, system)
        .replace("**", "^")
        .replace("*", ".")
        .replace("_per_", "/")
        .replace("deg/30m", "deg/30 m")
    )


@app.command()
def run(
    well: str = typer.Argument("default", help="Built-in well name."),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    wob: str = typer.Option("150 kN", help="Weight on bit for the on-bottom cases."),
    tob: str = typer.Option("8 kN.m", help="Torque on bit while drilling."),
) -> None:
    """Analyse a built-in well: plan, survey, torque & drag and buckling at TD."""
    from drillsim.mechanics import StringModel
    from drillsim.wells import default_well

    if well != "default":
        raise typer.BadParameter(
            f"unknown well {well!r}; built-in wells: default", param_hint="WELL"
        )
    if unit_system not in units.SYSTEMS:
        raise typer.BadParameter(f"{unit_system!r}; use si, field or metric", param_hint="--units")
    try:
        wob_n = units.parse_quantity(wob, "force")
        tob_nm = units.parse_quantity(tob, "torque")
    except units.UnitError as exc:
        raise typer.BadParameter(str(exc)) from None
    w = default_well()
    s = w.plan.survey
    sysu = unit_system
    console.rule(f"[bold]drillsim -- built-in well '{w.name}'")
    console.print(
        f"{len(w.plan.targets)} targets, DLS limit {w.dls_max:g} deg/30 m, TD "
        f"{_fmt(w.plan.total_depth, 'length', sysu)} {_u('length', sysu)} MD, "
        f"mud {_fmt(w.mud_density, 'density', sysu, 2)} {_u('density', sysu)}"
    )

    plan = Table(title="Plan sections")
    for c in (
        "section",
        f"MD from ({_u('length', sysu)})",
        f"MD to ({_u('length', sysu)})",
        "DLS (deg/30 m)",
        "toolface (deg)",
        "target",
    ):
        plan.add_column(c, justify="right")
    for sec in w.plan.sections:
        plan.add_row(
            sec.kind,
            _fmt(sec.md_start, "length", sysu),
            _fmt(sec.md_end, "length", sysu),
            f"{sec.dls:.2f}",
            f"{sec.toolface:.0f}" if sec.kind == "arc" else "",
            w.plan.targets[sec.target].name,
        )
    console.print(plan)

    st = Table(title="Survey (every 300 m)")
    for c, k in (
        ("MD", "length"),
        ("Inc", "angle"),
        ("Azi", "angle"),
        ("TVD", "length"),
        ("North", "length"),
        ("East", "length"),
        ("DLS", "dls"),
    ):
        st.add_column(f"{c} ({_u(k, sysu)})", justify="right")
    pts = s.interpolate(np.append(np.arange(0.0, s.md[-1], 300.0), s.md[-1]))
    for i in range(len(pts)):
        st.add_row(
            *(
                _fmt(v, k, sysu, d)
                for v, k, d in (
                    (pts.md[i], "length", 1),
                    (pts.inc[i], "angle", 2),
                    (pts.azi[i], "angle", 2),
                    (pts.tvd[i], "length", 1),
                    (pts.north[i], "length", 1),
                    (pts.east[i], "length", 1),
                    (pts.dls[i], "dls", 2),
                )
            )
        )
    console.print(st)

    model = StringModel(s, w.string, w.wellbore, w.mud_density)
    td = w.plan.total_depth
    tdt = Table(
        title=f"Torque & drag at TD (friction cased {w.wellbore.sections[0].friction:g}, "
        f"open hole {w.wellbore.sections[-1].friction:g})"
    )
    for c in (
        "mode",
        f"hookload ({_u('force', sysu)})",
        f"surface torque ({_u('torque', sysu)})",
        f"neutral point ({_u('length', sysu)})",
    ):
        tdt.add_column(c, justify="right")
    for mode in ("pickup", "slackoff", "rotating", "drilling", "sliding"):
        on = mode in ("drilling", "sliding")
        r = model.loads(
            td, mode, wob=wob_n if on else 0.0, tob=tob_nm if mode == "drilling" else 0.0
        )
        npt = r.neutral_point
        tdt.add_row(
            mode,
            _fmt(r.hookload, "force", sysu),
            _fmt(r.surface_torque, "torque", sysu, 2),
            "--" if np.isnan(npt) else _fmt(npt, "length", sysu),
        )
    console.print(tdt)

    bk = Table(title="Buckling at TD")
    bk.add_column("mode")
    bk.add_column(f"max WOB before helical buckling ({_u('force', sysu)})", justify="right")
    for mode in ("drilling", "sliding"):
        bk.add_row(mode, _fmt(model.max_wob(td, mode), "force", sysu))
    console.print(bk)


@app.command()
def bit(
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    formation: str = typer.Option("Balder tuff", help="Formation of the built-in well."),
) -> None:
    """ROP, TOB and MSE over a WOB x RPM grid for the built-in bit and a built-in rock."""
    from drillsim.bit import confined_compressive_strength, drillbotics_bit_model
    from drillsim.indicators import mechanical_specific_energy
    from drillsim.wells import default_well

    if unit_system not in units.SYSTEMS:
        raise typer.BadParameter(f"{unit_system!r}; use si, field or metric", param_hint="--units")
    w = default_well()
    names = [f.name for f in w.formations]
    if formation not in names:
        raise typer.BadParameter(f"{formation!r}; built-in: {', '.join(names)}")
    rock = w.formations[names.index(formation)]
    tvd = rock.top_tvd + 100.0
    dp = (w.mud_density - rock.pore_gradient) * 9.80665 * tvd
    ccs = confined_compressive_strength(rock.ucs, rock.friction_angle, dp)
    sysu = unit_system
    console.rule(f"[bold]8 1/2 in PDC bit in {rock.name}")
    console.print(
        f"UCS {_fmt(rock.ucs, 'stress', sysu)} {_u('stress', sysu)}, friction angle "
        f"{rock.friction_angle:g} deg, differential pressure {_fmt(dp, 'pressure', sysu)} "
        f"{_u('pressure', sysu)} at {tvd:,.0f} m TVD -> CCS {_fmt(ccs, 'stress', sysu)} "
        f"{_u('stress', sysu)}; DSATS bit model, mu = {rock.aggressiveness:g} x "
        f"{w.bit_aggressiveness:g}, efficiency {w.bit_efficiency:g}"
    )
    wobs = np.array([5.0, 10.0, 15.0, 20.0, 25.0]) * 1e3 * 9.80665  # 5-25 t
    rpms = np.array([60.0, 90.0, 120.0, 150.0, 180.0])
    grid_w, grid_n = np.meshgrid(wobs, rpms, indexing="ij")
    r = drillbotics_bit_model(
        rock.aggressiveness,
        w.bit_aggressiveness,
        grid_w,
        grid_n,
        w.bit_efficiency,
        w.bit_diameter,
        ccs,
    )
    mse = mechanical_specific_energy(grid_w, grid_n, r.tob, r.rop, w.bit_diameter)
    for title, values, kind, digits in (
        ("ROP", r.rop, "rop", 1),
        ("TOB", r.tob, "torque", 2),
        ("MSE", mse, "stress", 0),
    ):
        t = Table(title=f"{title} ({_u(kind, sysu)})")
        t.add_column(f"WOB ({_u('force', sysu)})", justify="right")
        for n in rpms:
            t.add_column(f"{n:.0f} rpm", justify="right")
        for i, wob_n in enumerate(wobs):
            t.add_row(_fmt(wob_n, "force", sysu), *(_fmt(v, kind, sysu, digits) for v in values[i]))
        console.print(t)


@app.command()
def survey(
    path: Path = typer.Argument(..., exists=True, dir_okay=False, help="CSV or WITSML file."),
    unit_system: str = typer.Option("si", "--units", help=_SYSTEM_HELP),
    md_unit: str = typer.Option(None, help="Depth unit of a CSV without units in its header."),
) -> None:
    """Compute a survey file by minimum curvature and print it."""
    from drillsim.io import read_survey_csv, read_witsml_trajectory

    try:
        sv = (
            read_witsml_trajectory(path)
            if path.suffix.lower() == ".xml"
            else read_survey_csv(path, md_unit=md_unit)
        )
    except ValueError as exc:
        console.print(f"[red]error:[/red] {exc}", soft_wrap=True)
        raise typer.Exit(2) from None
    t = Table(title=sv.name)
    for c, k in (
        ("MD", "length"),
        ("Inc", "angle"),
        ("Azi", "angle"),
        ("TVD", "length"),
        ("North", "length"),
        ("East", "length"),
        ("DLS", "dls"),
    ):
        t.add_column(f"{c} ({_u(k, unit_system)})", justify="right")
    for i in range(len(sv)):
        t.add_row(
            *(
                _fmt(v, k, unit_system, 2)
                for v, k in (
                    (sv.md[i], "length"),
                    (sv.inc[i], "angle"),
                    (sv.azi[i], "angle"),
                    (sv.tvd[i], "length"),
                    (sv.north[i], "length"),
                    (sv.east[i], "length"),
                    (sv.dls[i], "dls"),
                )
            )
        )
    console.print(t)


@app.command()
def convert(
    quantity: str = typer.Argument(..., help='A quantity with its unit, e.g. "10.5 ppg".'),
    to: str = typer.Argument(..., help='Target unit, e.g. "sg".'),
) -> None:
    """Convert a quantity between units (the drillsim units layer)."""
    try:
        value, unit = units._NUMBER_UNIT.match(quantity).groups()
        out = units.convert(float(value), unit, to)
    except (AttributeError, units.UnitError) as exc:
        console.print(f"[red]error:[/red] {exc}", soft_wrap=True)
        raise typer.Exit(2) from None
    console.print(f"{quantity} = {out:.6g} {to}")


if __name__ == "__main__":  # pragma: no cover
    app()
