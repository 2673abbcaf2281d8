"""The ``drillsim`` command line."""

from __future__ import annotations

import signal
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from drillsim import units
from drillsim._text import plot_text
from drillsim.units import STANDARD_GRAVITY as G

# the help texts are read as Markdown, not rich markup: a unit in brackets ("[rev/min]") is shown,
# not read as a style tag, and a paragraph's line breaks are the terminal's to make
app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode="markdown",
    help="drillsim: automated directional drilling -- well geometry, string loads, simulation.",
)
console = Console()


def _print_version(value: bool) -> None:
    """``--version``: drillsim's version and the interpreter's and kernels' beside it (what a
    bug report needs), then exit."""
    if not value:
        return
    import platform
    from importlib.metadata import PackageNotFoundError, version

    import drillsim

    def installed(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    console.print(
        f"drillsim {drillsim.__version__} (Python {platform.python_version()}; "
        f"numpy {installed('numpy')}, numba {installed('numba')})",
        markup=False,
        highlight=False,
    )
    raise typer.Exit()


@app.callback()
def _main(
    version: bool = typer.Option(
        False,
        "--version",
        callback=_print_version,
        is_eager=True,
        help="Show drillsim's version (and Python's, numpy's, numba's) and exit.",
    ),
) -> None:
    pass


def _output_file(path: Path, option: str) -> None:
    """A file a command is asked to write, checked before the work: its folder is made if
    missing (as the folder outputs are); a usage error naming the option where the path is a
    folder or its folder cannot be made."""
    if path.is_dir():
        raise typer.BadParameter(f"{str(path)!r} is a folder; give a file name", param_hint=option)
    _output_folder(path.parent, option, shown=path)  # a file on the way is named as such
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise typer.BadParameter(
            f"{str(path)!r}: its folder cannot be made ({exc.strerror or exc})", param_hint=option
        ) from None


def _output_folder(path: Path, option: str, shown: Path | None = None) -> None:
    """A folder a command is asked to write into, checked before the work (and made after
    it, so that a command refused for its input leaves none): a usage error naming the option
    where a file stands there, or stands on its way. ``shown``: the path the user gave, if
    not this folder (a file's)."""
    shown = path if shown is None else shown
    for part in (path, *path.parents):
        if part.exists():
            if not part.is_dir():
                where = "" if part == shown else f"{str(shown)!r}: "
                raise typer.BadParameter(
                    f"{where}{str(part)!r} is a file, not a folder", param_hint=option
                )
            break


@contextmanager
def _writing(path: Path):
    """Around a file's write: an OS error (a full disk, no permission) said on stderr with the
    path, exit code 1, no traceback."""
    try:
        yield
    except OSError as exc:
        _exit_with(f"could not write {path}: {exc.strerror or exc}", code=1)


def _say(text: str) -> None:
    """Print a line as it is: no rich markup read in it (a path or a name with ``[b]`` in it
    kept whole) and no wrapping at the console's width (a path or URL in a log or a pipe,
    where rich takes 80 columns, stays on one line)."""
    console.print(text, soft_wrap=True, markup=False)


def _show(table: Table) -> None:
    """Print a table with every number and word whole.

    Squeezed into a narrow console, rich cuts a cell with an ellipsis ("1,260..." for
    1,260.0 m). Each column is given at least the width of its longest word (a number is one),
    so cells wrap between words only, and a table that is still wider than the console is
    printed whole, for the terminal to wrap, rather than cropped at its edge.
    """
    for col in table.columns:
        # a cell's printed text, its markup ("[red]NO[/red]", an escaped "\\[m]") read
        cells = (
            Text.from_markup(c).plain if isinstance(c, str) else str(c)
            for c in (col.header, *col.cells)
        )
        words = [w for cell in cells for w in cell.split()]
        col.min_width = max([len(w) for w in words] + [col.min_width or 0])
    console.print(table, crop=False)


_SYSTEM_HELP = "Unit system of the output: si, field or metric."
_SCENARIO_HELP = "A built-in scenario (drillsim scenario list) or a scenario file (YAML/JSON)."


def _fmt(value, kind, system, digits=1):
    return f"{units.from_si(value, kind, units.unit_for(kind, system)):,.{digits}f}"


def _si_to(value, kind, system):
    return units.from_si(value, kind, units.unit_for(kind, system))


def _check_system(unit_system: str) -> None:
    """Refuse a ``--units`` that is not a unit system of drillsim.units, naming the three."""
    if unit_system not in units.SYSTEMS:
        raise typer.BadParameter(f"{unit_system!r}; use si, field or metric", param_hint="--units")


def _u(kind, system):
    return units.unit_label(units.unit_for(kind, system))


def _summary_table(run_id: int, name: str, summ: dict, system: str) -> Table:
    """A run's summary as the engineer reads it: each figure of the end-of-well report's
    summary with its unit, in ``system`` (the summary's JSON keeps SI, the unit in each
    key)."""
    from drillsim.report import summary_rows

    t = Table(title=escape(f"Run {run_id}: {name}"))
    t.add_column("figure")
    t.add_column("value", justify="right")
    for label, value, unit in summary_rows(summ, system):  # the end-of-well report's
        t.add_row(escape(f"{label} ({unit})" if unit else label), value)
    return t


_SURVEY_COLUMNS = (
    ("MD", "md", "length", 1),
    ("Inc", "inc", "angle", 2),
    ("Azi", "azi", "angle", 2),
    ("TVD", "tvd", "length", 1),
    ("North", "north", "length", 1),
    ("East", "east", "length", 1),
    ("DLS", "dls", "dls", 2),
)


def _survey_table(title, survey, system) -> Table:
    """A survey as a table in a unit system, units in the headers."""
    t = Table(title=title)
    for label, _, kind, _ in _SURVEY_COLUMNS:
        t.add_column(f"{label} ({_u(kind, system)})", justify="right")
    for i in range(len(survey)):
        t.add_row(
            *(
                _fmt(getattr(survey, attr)[i], kind, system, digits)
                for _, attr, kind, digits in _SURVEY_COLUMNS
            )
        )
    return t


@app.command()
def analyse(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    wob: str = typer.Option("150 kN", help="Weight on bit for the on-bottom cases."),
    tob: str = typer.Option("8 kN.m", help="Torque on bit while drilling."),
) -> None:
    """Engineering analysis of a scenario's well: plan, survey, torque & drag, buckling at TD."""
    from drillsim.mechanics import StringModel

    _check_system(unit_system)
    try:
        wob_n = units.parse_quantity(wob, "force")
        tob_nm = units.parse_quantity(tob, "torque")
    except units.UnitError as exc:
        raise typer.BadParameter(str(exc)) from None
    w = _well_or_exit(scenario)
    s = w.plan.survey
    sysu = unit_system
    console.rule(f"[bold]drillsim -- well '{escape(w.name)}'")
    console.print(
        f"{len(w.plan.targets)} targets, DLS limit {_fmt(w.dls_max, 'dls', sysu, 2)} "
        f"{_u('dls', sysu)}, TD "
        f"{_fmt(w.plan.total_depth, 'length', sysu)} {_u('length', sysu)} MD, "
        f"mud {_fmt(w.mud_density, 'density', sysu, 2)} {_u('density', sysu)}"
    )

    plan = Table(title="Plan sections")
    for c in (
        "section",
        f"MD from ({_u('length', sysu)})",
        f"MD to ({_u('length', sysu)})",
        f"DLS ({_u('dls', sysu)})",
        "toolface (deg)",
        "target",
    ):
        plan.add_column(c, justify="right")
    for sec in w.plan.sections:
        plan.add_row(
            sec.kind,
            _fmt(sec.md_start, "length", sysu),
            _fmt(sec.md_end, "length", sysu),
            _fmt(sec.dls, "dls", sysu, 2),
            f"{sec.toolface:.0f}" if sec.kind == "arc" else "",
            w.plan.targets[sec.target].name,
        )
    _show(plan)

    # every 300 m, or every 1,000 ft in field units: round numbers in the units shown
    shown = units.unit_for("length", sysu)
    step = units.to_si(1000.0 if shown == "ft" else 300.0, shown, "length")
    pts = s.interpolate(np.append(np.arange(0.0, s.md[-1], step), s.md[-1]))
    every = f"{_fmt(step, 'length', sysu, 0)} {_u('length', sysu)}"
    _show(_survey_table(f"Survey (every {every})", pts, sysu))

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
    _show(tdt)

    bk = Table(title="Buckling at TD")
    bk.add_column("mode")
    bk.add_column(f"max WOB before helical buckling ({_u('force', sysu)})", justify="right")
    for mode in ("drilling", "sliding"):
        bk.add_row(mode, _fmt(model.max_wob(td, mode), "force", sysu))
    _show(bk)


@app.command()
def loads(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    depth: str = typer.Option(None, help="Bit depth (default: the planned TD), e.g. '2500 m'."),
    mode: str = typer.Option("drilling", help="pickup, slackoff, rotating, drilling or sliding."),
    wob: str = typer.Option("150 kN", help="Weight on bit, on bottom."),
    tob: str = typer.Option("8 kN.m", help="Torque on bit, on bottom."),
    design_factor: float = typer.Option(1.3, min=1.0, max=3.0, help="Yield over allowed load."),
    rows: int = typer.Option(12, min=2, max=200, help="Rows of the table along the string."),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    plot: Path = typer.Option(None, help="Write the loads against their limits to this PNG."),
) -> None:
    """Loads along the string -- tension, torque, side force -- against the pipe's yield over a
    design factor, the tool joints' make-up torque and the helical-buckling limit."""
    from drillsim.analysis import string_loads
    from drillsim.mechanics import MODES

    if plot is not None:
        _output_file(plot, "--plot")
    _check_system(unit_system)
    if mode not in MODES:
        raise typer.BadParameter(f"{mode!r}; use {', '.join(MODES)}", param_hint="--mode")
    quantities = {}
    for hint, text, kind in (
        ("--wob", wob, "force"),
        ("--tob", tob, "torque"),
        ("--depth", depth, "length"),
    ):
        try:
            quantities[hint] = units.parse_quantity(text, kind) if text else None
        except units.UnitError as exc:
            raise typer.BadParameter(str(exc), param_hint=hint) from None
    wob_n, tob_nm, depth_m = quantities["--wob"], quantities["--tob"], quantities["--depth"]
    sc = _load_or_exit(scenario)
    w = _well_or_exit(sc)
    td = w.plan.total_depth
    if depth_m is not None and not 0.0 < depth_m <= td:
        # named here, as the option the user gave, not as the library's bit_depth argument
        raise typer.BadParameter(
            f"{depth!r} is outside (0, {_fmt(td, 'length', unit_system)} "
            f"{_u('length', unit_system)}], the bit's depths in the planned well",
            param_hint="--depth",
        )
    try:
        res = string_loads(sc, depth_m, mode, wob_n, tob_nm, design_factor, well=w)
    except ValueError as exc:
        raise typer.BadParameter(str(exc)) from None
    sysu = unit_system
    f, tq, ln = _u("force", sysu), _u("torque", sysu), _u("length", sysu)
    console.rule(
        f"[bold]String loads of '{escape(w.name)}', bit at "
        f"{_fmt(res.bit_depth, 'length', sysu)} {ln}, {mode}, design factor {design_factor:g}"
    )
    t = Table()
    for c in (
        f"MD ({ln})",
        "component",
        f"tension ({f})",
        f"allowed ({f})",
        f"torque ({tq})",
        f"allowed ({tq})",
        f"side force ({_u('force', sysu)}/{ln})",
        f"helical limit ({f})",
        "flag",
    ):
        t.add_column(c, justify="right")
    tab = res.table
    pick = np.unique(np.linspace(0, len(tab) - 1, rows).round().astype(int))
    per_len = units.from_si(1.0, "length", units.unit_for("length", sysu))

    def limit(value, kind, digits=1):
        return _fmt(value, kind, sysu, digits) if np.isfinite(value) else "--"

    def per_length(value):
        return f"{units.from_si(value, 'force', units.unit_for('force', sysu)) / per_len:,.2f}"

    for i in pick:
        r = tab.iloc[i]
        flags = []
        if r["tension_use [-]"] > 1.0:
            flags.append("TENSION")
        if r["torque_use [-]"] > 1.0:
            flags.append("TORQUE")
        if -r["tension [N]"] > r["helical_limit [N]"]:
            flags.append("HELICAL")
        t.add_row(
            _fmt(r["md_top [m]"], "length", sysu),
            escape(str(r["component"])),  # a name of the scenario's, not markup
            _fmt(r["tension [N]"], "force", sysu),
            limit(r["tensile_limit [N]"], "force"),
            _fmt(r["torque [N.m]"], "torque", sysu, 2),
            limit(r["torque_limit [N.m]"], "torque", 2),
            per_length(r["side_force [N/m]"]),
            limit(r["helical_limit [N]"], "force"),
            " ".join(flags) or "ok",
        )
    _show(t)
    console.print(
        f"hookload {_fmt(res.hookload, 'force', sysu)} {f} ({mode}); picking up "
        f"{_fmt(res.pickup_hookload, 'force', sysu)} {f}; overpull margin at surface "
        f"{_fmt(res.overpull_margin, 'force', sysu)} {f} (the top pipe's yield / "
        f"{design_factor:g} less the pick-up hookload)"
    )
    if res.hookload < 0.0:
        console.print(
            f"[red]the hookload is negative: the string's weight at this depth cannot give "
            f"{_fmt(wob_n, 'force', sysu)} {f} on the bit, the hook would have to push"
        )
    if plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 3, figsize=(11, 5.5), sharey=True)
        md = tab["md_top [m]"] * per_len
        k = units.from_si(1.0, "force", units.unit_for("force", sysu))
        kt = units.from_si(1.0, "torque", units.unit_for("torque", sysu))
        axes[0].plot(tab["tension [N]"] * k, md, label="effective tension")
        axes[0].plot(tab["tensile_limit [N]"] * k, md, "r--", label="yield / design factor")
        axes[0].plot(
            -tab["helical_limit [N]"] * k, md, "m:", label="helical buckling (compression)"
        )
        finite = tab["tensile_limit [N]"][np.isfinite(tab["tensile_limit [N]"])]
        top = float(finite.max() if len(finite) else tab["tension [N]"].abs().max())
        axes[0].set_xlim(min(float(tab["tension [N]"].min()), -0.3 * top) * k * 1.1, top * k * 1.1)
        axes[0].set_xlabel(f"tension ({f})")
        axes[1].plot(tab["torque [N.m]"] * kt, md, label="torque")
        axes[1].plot(tab["torque_limit [N.m]"] * kt, md, "r--", label="torsional limit")
        axes[1].set_xlabel(f"torque ({tq})")
        axes[2].plot(tab["side_force [N/m]"] * k / per_len, md, label="side force")
        axes[2].set_xlabel(f"side force ({f}/{ln})")
        axes[0].set_ylabel(f"MD ({ln})")
        axes[0].invert_yaxis()
        for ax in axes:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="lower left")
        fig.suptitle(
            f"{plot_text(w.name)}: string loads, bit at "
            f"{_fmt(res.bit_depth, 'length', sysu, 0)} {ln}, {mode}"
        )
        fig.tight_layout()
        with _writing(plot):
            fig.savefig(plot, dpi=110)
        plt.close(fig)
        _say(f"wrote {plot}")


@app.command()
def bit(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    formation: str = typer.Option(
        None, help="Formation of the scenario (default: the one at TD, 'Balder tuff' in default)."
    ),
) -> None:
    """ROP, TOB and MSE over a WOB x RPM grid for a scenario's bit in one of its rocks."""
    from drillsim.bit import confined_compressive_strength, drillbotics_bit_model
    from drillsim.indicators import mechanical_specific_energy

    _check_system(unit_system)
    w = _well_or_exit(scenario)
    names = [f.name for f in w.formations]
    if formation is None:
        formation = (
            "Balder tuff"
            if "Balder tuff" in names
            else w.formation_at(float(w.plan.survey.tvd[-1])).name
        )
    if formation not in names:
        raise typer.BadParameter(
            f"{formation!r}; the scenario's formations: {', '.join(names)}",
            param_hint="--formation",
        )
    rock = w.formations[names.index(formation)]
    tvd = rock.top_tvd + 100.0
    dp = (w.mud_density - rock.pore_gradient) * G * tvd
    ccs = confined_compressive_strength(rock.ucs, rock.friction_angle, dp)
    sysu = unit_system
    bit_in = units.from_si(w.bit_diameter, "diameter", "in")
    console.rule(f"[bold]{bit_in:g} in PDC bit in {escape(rock.name)} ({escape(w.name)})")
    console.print(
        f"UCS {_fmt(rock.ucs, 'stress', sysu)} {_u('stress', sysu)}, friction angle "
        f"{rock.friction_angle:g} deg, differential pressure {_fmt(dp, 'pressure', sysu)} "
        f"{_u('pressure', sysu)} at {_fmt(tvd, 'length', sysu, 0)} {_u('length', sysu)} TVD -> "
        f"CCS {_fmt(ccs, 'stress', sysu)} "
        f"{_u('stress', sysu)}; DSATS bit model with Teale's thrust term (as the simulator), "
        f"mu = {rock.aggressiveness:g} x "
        f"{w.bit_aggressiveness:g}, efficiency {w.bit_efficiency:g}"
    )
    wobs = np.array([5.0, 10.0, 15.0, 20.0, 25.0]) * 1e3 * G  # 5-25 t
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
        thrust_term=True,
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
        _show(t)


@app.command()
def hydraulics(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
    flow: str = typer.Option(None, help="Flow rate (default: the well's, 2200 L/min)."),
    rop: str = typer.Option("20 m/h", help="ROP, for the cuttings load and hole cleaning."),
    rpm: float = typer.Option(
        None, help="Rotary speed [rev/min] for hole cleaning (default: the roadmap's at TD)."
    ),
    margin: str = typer.Option(
        "0.02 sg", help="Trip margin on both sides of the pore-fracture window, as an EMW."
    ),
) -> None:
    """SPP and ECD breakdown at TD, bit hydraulics, hole cleaning and surge/swab tripping
    speeds, for a scenario's well."""
    from drillsim.hydraulics import (
        CirculatingSystem,
        TrippingCase,
        safe_tripping_speed,
        total_flow_area,
        tripping_check,
    )
    from drillsim.hydraulics.circulation import MAX_FLOW_RATE

    _check_system(unit_system)
    sc_h = _load_or_exit(scenario)
    w = _well_or_exit(sc_h)
    try:
        q = units.parse_quantity(flow, "flow_rate") if flow else w.flow_rate
        rop_ms = units.parse_quantity(rop, "rop")
        margin_emw = units.parse_quantity(margin, "density")
    except units.UnitError as exc:
        raise typer.BadParameter(str(exc)) from None
    for name, text, value, lo, hi, unit, shown in (
        ("--flow", flow, q, 0.0, MAX_FLOW_RATE, "m^3/s", "12,000 L/min"),
        ("--rop", rop, rop_ms, 0.0, 0.1, "m/s", "360 m/h"),
        ("--margin", margin, margin_emw, 0.0, 500.0, "kg/m^3", "0.5 sg"),
    ):
        # the stated maximum itself is allowed: 12,000 L/min is 0.2 m^3/s to the last bit or so
        if not lo <= value <= hi * (1.0 + 1e-12) or (name == "--flow" and value <= 0.0):
            bracket = "(" if name == "--flow" else "["
            # what the user typed first, in the unit typed, then as the range is stated
            given = f"{text!r} ({value:.6g} {unit})" if text else f"{value:.6g} {unit}"
            raise typer.BadParameter(
                f"{given} is outside {bracket}{lo:g}, {hi:g}] {unit} (up to {shown})",
                param_hint=name,
            )
    q = min(q, MAX_FLOW_RATE)  # the maximum written in L/min converts a rounding over it
    sysu = unit_system
    td = w.plan.total_depth
    system = CirculatingSystem(
        w.plan.survey,
        w.string,
        w.wellbore,
        td,
        w.mud_density,
        w.bingham,
        total_flow_area(w.nozzle_diameters),
        drive_pressure_drop=w.drive_pressure_drop,
    )
    try:
        res = system.solve(q, rop=rop_ms, cuttings_density=w.cuttings_density)
    except ValueError as exc:  # a flow that cannot carry the ROP's cuttings
        raise typer.BadParameter(str(exc), param_hint="--flow") from None
    p_rated = sc_h.rig.pumps.max_pressure
    if res.standpipe_pressure > p_rated:
        p_unit = _u("pressure", unit_system)
        raise typer.BadParameter(
            f"at {_fmt(q, 'flow_rate', unit_system)} {_u('flow_rate', unit_system)} the "
            f"standpipe pressure would be {_fmt(res.standpipe_pressure, 'pressure', unit_system)}"
            f" {p_unit}, over the pumps' {_fmt(p_rated, 'pressure', unit_system)} {p_unit}: "
            "the rig cannot circulate it (rig.pumps.max_pressure in the scenario)",
            param_hint="--flow",
        )
    rh = w.bingham
    console.rule(f"[bold]Hydraulics of '{escape(w.name)}' at TD")
    console.print(
        f"flow {_fmt(q, 'flow_rate', sysu)} {_u('flow_rate', sysu)}, mud "
        f"{_fmt(w.mud_density, 'density', sysu, 2)} {_u('density', sysu)}, PV "
        f"{rh.plastic_viscosity * 1e3:.1f} cP, YP {_fmt(rh.yield_point, 'yield_stress', sysu, 1)} "
        f"{_u('yield_stress', sysu)}, ROP {_fmt(rop_ms, 'rop', sysu)} {_u('rop', sysu)}"
    )
    t = Table(title="Standpipe pressure, term by term")
    t.add_column("term")
    t.add_column(f"pressure ({_u('pressure', sysu)})", justify="right")
    for name, value in res.breakdown().items():
        t.add_row(name, _fmt(value, "pressure", sysu))
    _show(t)
    # the bit's hydraulics, and the nozzles that would maximise power or impact at the pumps'
    # pressure (Bourgoyne et al. 1986, 4.9)
    from drillsim.hydraulics import (
        bit_hydraulic_power,
        hydraulic_power_per_area,
        jet_impact_force,
        nozzle_sizes,
        optimum_nozzles,
    )

    hhp = bit_hydraulic_power(q, res.bit)
    hsi = hydraulic_power_per_area(hhp, w.bit_diameter)
    impact = jet_impact_force(q, w.mud_density, res.bit)
    console.print(
        f"bit: {_fmt(hhp, 'power', sysu)} {_u('power', sysu)} hydraulic power, "
        f"{hsi / (units.convert(1.0, 'hp', 'W') / 0.0254**2):.2f} hp/in^2 (HSI), jet impact "
        f"{_fmt(impact, 'force', sysu, 2)} {_u('force', sysu)}"
    )
    pumps = sc_h.rig.pumps
    opt = Table(
        title=f"Nozzles for the pumps' {_fmt(pumps.max_pressure, 'pressure', sysu)} "
        f"{_u('pressure', sysu)} (3 nozzles)"
    )
    for c in (
        "maximise",
        f"flow ({_u('flow_rate', sysu)})",
        f"bit drop ({_u('pressure', sysu)})",
        "TFA (in^2)",
        "nozzles (1/32 in)",
        "their TFA (in^2)",
    ):
        opt.add_column(c, justify="right")

    def parasitic(flow):
        r = system.solve(min(flow, 0.2), rop=rop_ms, cuttings_density=w.cuttings_density)
        return r.standpipe_pressure - r.bit

    for criterion in ("power", "impact"):
        try:
            n = optimum_nozzles(
                parasitic,
                pumps.max_pressure,
                w.mud_density,
                criterion=criterion,
                max_flow=min(pumps.max_flow, 0.2),
            )
        except ValueError as exc:
            opt.add_row(criterion, "--", "--", "--", "--", escape(str(exc)))
            continue
        try:  # the stocked sizes nearest the optimum's area, and the area they give
            sizes = nozzle_sizes(n.total_flow_area, 3)
            fit = "-".join(str(x) for x in sizes)
            fit_tfa = f"{total_flow_area([x / 32 * 0.0254 for x in sizes]) / 0.0254**2:.3f}"
        except ValueError as exc:
            fit, fit_tfa = escape(str(exc)), "--"
        opt.add_row(
            f"hydraulic {criterion}" if criterion == "power" else "jet impact",
            _fmt(n.flow_rate, "flow_rate", sysu),
            _fmt(n.bit_pressure_drop, "pressure", sysu),
            f"{n.total_flow_area / 0.0254**2:.3f}",
            fit,
            fit_tfa,
        )
    _show(opt)
    sec = Table(title="Annulus by section")
    for c in (
        f"MD from ({_u('length', sysu)})",
        f"MD to ({_u('length', sysu)})",
        f"velocity ({_u('velocity', sysu)})",
        "regime",
        f"loss ({_u('pressure', sysu)})",
    ):
        sec.add_column(c, justify="right")
    for i in range(len(res.md_top)):
        if system.length[i] <= 0:
            continue
        sec.add_row(
            _fmt(res.md_top[i], "length", sysu),
            _fmt(res.md_bottom[i], "length", sysu),
            _fmt(res.annular_velocity[i], "velocity", sysu, 2),
            str(res.annulus_regime[i]),
            _fmt(res.annulus_loss[i], "pressure", sysu, 2),
        )
    _show(sec)
    # hole cleaning: Guo & Liu (2011) minimum velocity with Rubiandini's inclination factor
    from drillsim.analysis import hole_cleaning

    if rpm is not None and not 0.0 < rpm <= 1000.0:
        raise typer.BadParameter(
            f"{rpm!r}; allowed over 0 to 1000 rev/min (the hole-cleaning check sizes the "
            "cuttings by the bit's depth of cut per revolution)",
            param_hint="--rpm",
        )
    try:
        clean = hole_cleaning(sc_h, rop_ms, q, rpm, well=w)
    except ValueError as exc:
        raise typer.BadParameter(str(exc), param_hint="--rop/--rpm") from None
    hc = Table(
        title="Hole cleaning (Guo & Liu 2011, Rubiandini 1999 inclination factor; "
        "5 % cuttings in the annulus)"
    )
    for c in (
        f"MD from ({_u('length', sysu)})",
        f"MD to ({_u('length', sysu)})",
        "inc (deg)",
        f"velocity ({_u('velocity', sysu)})",
        f"minimum ({_u('velocity', sysu)})",
        f"minimum flow ({_u('flow_rate', sysu)})",
        "cleans",
    ):
        hc.add_column(c, justify="right")
    for _, row in clean.iterrows():
        hc.add_row(
            _fmt(row["md_top [m]"], "length", sysu),
            _fmt(row["md_bottom [m]"], "length", sysu),
            f"{row['inclination [deg]']:.1f}",
            _fmt(row["annular_velocity [m/s]"], "velocity", sysu, 2),
            _fmt(row["minimum_velocity [m/s]"], "velocity", sysu, 2),
            _fmt(row["minimum_flow_rate [m^3/s]"], "flow_rate", sysu),
            "yes" if row["cleans"] else "[red]NO[/red]",
        )
    _show(hc)
    shoe = w.wellbore.shoe_md
    ecd = res.ecd([shoe, td])
    console.print(
        f"ECD at the shoe ({_fmt(shoe, 'length', sysu)} {_u('length', sysu)} MD): "
        f"{_fmt(ecd[0], 'density', sysu, 3)} {_u('density', sysu)};  at TD: "
        f"{_fmt(ecd[1], 'density', sysu, 3)} {_u('density', sysu)}"
    )

    hb = w.herschel_bulkley
    tvd_bit = float(system.tvd_edges[-1])
    tvd_shoe = float(w.plan.survey.interpolate([shoe]).tvd[0])
    rock = w.formation_at(tvd_bit)
    shoe_rock = w.formation_at(tvd_shoe)
    case = TrippingCase(
        system.tripping_sections(shoe),
        w.mud_density,
        tvd_bit,
        tvd_shoe,
        rock.pore_gradient,
        shoe_rock.fracture_gradient,
        hb,
        margin=margin_emw,
    )
    trip = Table(
        title=f"Tripping at TD: pore {_fmt(rock.pore_gradient, 'density', sysu, 2)}, "
        f"fracture at shoe {_fmt(shoe_rock.fracture_gradient, 'density', sysu, 2)} "
        f"{_u('density', sysu)}, margin {_fmt(margin_emw, 'density', sysu, 3)} "
        f"{_u('density', sysu)}"
    )
    for c in (
        f"speed ({_u('velocity', sysu)})",
        f"surge/swab at bit ({_u('pressure', sysu)})",
        f"EMW bit ({_u('density', sysu)})",
        f"EMW shoe ({_u('density', sysu)})",
        "flag",
    ):
        trip.add_column(c, justify="right")
    # round speeds in the units shown: 0.25-1.5 m/s, or 50-300 ft/min in field units
    if units.unit_for("velocity", sysu) == "ft/min":
        field = (-200.0, -100.0, -50.0, 50.0, 100.0, 200.0, 300.0)
        trip_speeds = [units.to_si(x, "ft/min", "velocity") for x in field]
    else:
        trip_speeds = [-1.0, -0.5, -0.25, 0.25, 0.5, 1.0, 1.5]
    for v in trip_speeds:
        c = tripping_check(v, case)
        flag = "kick risk" if c.kick_risk else ("loss risk" if c.loss_risk else "ok")
        trip.add_row(
            _fmt(v, "velocity", sysu, 1),
            _fmt(c.surge_bit, "pressure", sysu, 1),
            _fmt(c.emw_bit, "density", sysu, 3),
            _fmt(c.emw_shoe, "density", sysu, 3),
            flag,
        )
    _show(trip)
    for direction in ("out", "in"):
        v = safe_tripping_speed(direction, case, max_speed=5.0)
        limit = "swab: pore pressure" if direction == "out" else "surge: fracture pressure"
        text = (
            f"not limiting up to {_fmt(5.0, 'velocity', sysu, 1)}"
            if v >= 5.0
            else _fmt(v, "velocity", sysu, 1)
        )
        console.print(
            f"safe tripping speed {direction} ({limit}): {text} {_u('velocity', sysu)} (closed end)"
        )


@app.command("sss-map")
def sss_map_command(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    output: Path = typer.Option(Path("sss_map.png"), "--output", "-o", help="PNG to write."),
    points: int = typer.Option(15, min=3, max=60, help="Grid points per axis."),
    duration: float = typer.Option(30.0, min=5.0, max=600.0, help="Simulated s per point."),
    threshold: float = typer.Option(0.5, min=0.05, max=5.0, help="Safe-window SSS."),
) -> None:
    """Stick-slip severity map (WOB x RPM) of a scenario's well at TD, with its safe window."""
    import time

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drillsim.dynamics import BitRockFriction, lumped_model, sss_map

    _output_file(output, "--output")
    w = _well_or_exit(scenario)
    model = lumped_model(w.string, w.plan.total_depth, 19)
    wob = np.linspace(25e3, 250e3, points)
    rpm = np.linspace(30.0, 210.0, points)
    t0 = time.perf_counter()
    m = sss_map(
        model,
        wob,
        rpm,
        lambda x: BitRockFriction(x, w.bit_diameter, 1.0, 0.6, 30.0),
        duration=duration,
        threshold=threshold,
    )
    wall = time.perf_counter() - t0
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    m.plot(ax)
    ax.set_title(
        f"{plot_text(w.name)} at {w.plan.total_depth:,.0f} m: stick-slip severity\n"
        f"(safe window SSS < {threshold:g}: below and right of the black line)",
        fontsize=10,
    )
    fig.tight_layout()
    with _writing(output):
        fig.savefig(output, dpi=110)
    plt.close(fig)
    console.print(
        f"{points} x {points} map, {duration:g} s per point, in {wall:.2f} s "
        f"({points * points * duration / wall:,.0f}x real time); safe fraction "
        f"{m.safe.mean():.2f}; wrote {output}"
    )
    sw, sr = m.nearest_safe(200e3, 60.0)
    console.print(f"nearest safe point to 200 kN / 60 rpm: {sw / 1e3:.0f} kN / {sr:.0f} rpm")


@app.command("drill-off")
def drill_off_command(
    scenario: str = typer.Argument("default", help=_SCENARIO_HELP),
    output: Path = typer.Option(Path("drill_off.png"), "--output", "-o", help="PNG to write."),
    rpm: float = typer.Option(150.0, min=10.0, max=400.0, help="Rotary speed [rev/min]."),
    flow: list[str] = typer.Option(
        None, help="Flow rates, repeatable (default: 0.7, 1 and 1.25 x the roadmap's)."
    ),
    steps: int = typer.Option(11, min=3, max=40, help="WOB steps up to the roadmap's wob_max."),
    unit_system: str = typer.Option("metric", "--units", help=_SYSTEM_HELP),
) -> None:
    """Simulated drill-off tests in each formation the well drills: ROP and MSE against WOB at
    constant RPM, for several flow rates, with the founder point of each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drillsim.analysis import drill_off, formation_intervals, founder_wob

    _output_file(output, "--output")
    _check_system(unit_system)
    sc = _load_or_exit(scenario)
    w = _well_or_exit(sc)
    sysu = unit_system
    intervals = formation_intervals(sc, well=w)
    try:
        flows = [units.parse_quantity(f, "flow_rate") for f in flow] if flow else None
    except units.UnitError as exc:
        raise typer.BadParameter(str(exc), param_hint="--flow") from None
    fig, axes = plt.subplots(2, len(intervals), figsize=(4.2 * len(intervals), 6.4), squeeze=False)
    t = Table(title=f"Founder WOB ({_u('force', sysu)}) at {rpm:g} rev/min")
    t.add_column("formation")
    t.add_column(f"MD ({_u('length', sysu)})", justify="right")
    for j, (name, top, bottom) in enumerate(intervals):
        md = 0.5 * (top + bottom)
        road = sc.roadmap_at(md)
        qs = flows or [min(k * road.flow_rate, sc.rig.pumps.max_flow) for k in (0.7, 1.0, 1.25)]
        if j == 0:
            for q in qs:
                t.add_column(
                    f"{_fmt(q, 'flow_rate', sysu)} {_u('flow_rate', sysu)}", justify="right"
                )
        wob_max = road.wob_max or 2.0 * road.wob
        wobs = np.linspace(0.1 * wob_max, wob_max, steps)
        row = [escape(name), _fmt(md, "length", sysu)]  # the formation's name, not markup
        for q in qs:
            try:
                d = drill_off(sc, md, rpm, wobs, q, well=w)
            except ValueError as exc:
                raise typer.BadParameter(str(exc)) from None
            fw = founder_wob(d)
            row.append(_fmt(fw, "force", sysu) if np.isfinite(fw) else "beyond")
            x = _si_to(d["wob [N]"].to_numpy(), "force", sysu)
            label = f"{_fmt(q, 'flow_rate', sysu)} {_u('flow_rate', sysu)}"
            axes[0][j].plot(x, _si_to(d["rop [m/s]"].to_numpy(), "rop", sysu), "o-", label=label)
            axes[1][j].plot(x, _si_to(d["mse [Pa]"].to_numpy(), "stress", sysu), "o-")
            if np.isfinite(fw):
                axes[1][j].axvline(
                    _si_to(fw, "force", sysu), ls=":", color=axes[1][j].lines[-1].get_color()
                )
        t.add_row(*row)
        axes[0][j].set_title(
            f"{plot_text(name)}, {_fmt(md, 'length', sysu, 0)} {_u('length', sysu)} MD",
            fontsize=10,
        )
        axes[0][j].set_ylabel(f"ROP ({_u('rop', sysu)})")
        axes[1][j].set_ylabel(f"MSE ({_u('stress', sysu)})")
        axes[1][j].set_xlabel(f"WOB ({_u('force', sysu)})")
        axes[0][j].legend(fontsize=8)
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
    fig.suptitle(
        f"Drill-off tests, {plot_text(w.name)}, {rpm:g} rev/min "
        "(dotted: founder point, MSE 10 % over its floor)",
        fontsize=10,
    )
    fig.tight_layout()
    with _writing(output):
        fig.savefig(output, dpi=110)
    plt.close(fig)
    _show(t)
    _say(f"wrote {output}")


@app.command()
def sweep(
    target: str = typer.Argument(
        ..., help="A sweep spec (YAML) to run, or 'report' to report on a sweep's folder."
    ),
    folder: Path = typer.Argument(None, help="With 'report': the sweep's output folder."),
    out: Path = typer.Option(None, "--out", "-o", help="The sweep's output folder."),
    scheduler: str = typer.Option(
        None, help="An existing Dask scheduler (tcp://HOST:PORT); a local cluster if not given."
    ),
    workers: int = typer.Option(2, min=1, max=1024, help="Worker processes of the local cluster."),
) -> None:
    """Run a parameter sweep on Dask (SPEC -o OUT), or report on one (report OUT)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from drillsim.sweep import SweepError, read_results, run_sweep, sweep_report

    if target == "report":
        if folder is None:
            raise typer.BadParameter("give the sweep's folder: drillsim sweep report OUT")
        try:
            page = sweep_report(folder)
        except SweepError as exc:
            raise typer.BadParameter(str(exc)) from None
        _say(f"wrote {page}")
        return
    if out is None:
        raise typer.BadParameter("give the output folder with -o OUT", param_hint="--out")
    _output_folder(out, "--out")
    try:
        with Progress(
            "[bold]sweep", BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), console=console
        ) as bar:
            task = bar.add_task("runs", total=None)

            def progress(done, total):
                bar.update(task, completed=done, total=total)

            run_sweep(Path(target), out, scheduler=scheduler, workers=workers, progress=progress)
    except SweepError as exc:
        raise typer.BadParameter(str(exc)) from None
    df = read_results(out)
    failed = int((df["error"] != "").sum()) if "error" in df else 0
    rop = df["average_rop_m_per_h"] if "average_rop_m_per_h" in df else None
    console.print(
        f"{len(df)} runs in {out / 'results'} ({failed} failed)"
        + (
            f"; ROP {rop.min():.1f}-{rop.max():.1f} m/h"
            if rop is not None and rop.notna().any()
            else ""
        )
        + f"; drillsim sweep report {out}"
    )


@app.command()
def survey(
    path: Path = typer.Argument(..., exists=True, dir_okay=False, help="CSV or WITSML file."),
    unit_system: str = typer.Option("si", "--units", help=_SYSTEM_HELP),
    md_unit: str = typer.Option(None, help="Depth unit of a CSV without units in its header."),
) -> None:
    """Compute a survey file by minimum curvature and print it."""
    from drillsim.io import read_survey_csv, read_witsml_trajectory

    _check_system(unit_system)
    try:
        sv = (
            read_witsml_trajectory(path)
            if path.suffix.lower() == ".xml"
            else read_survey_csv(path, md_unit=md_unit)
        )
    except ValueError as exc:
        console.print(f"[red]error:[/red] {escape(str(exc))}", soft_wrap=True)
        raise typer.Exit(2) from None
    _show(_survey_table(sv.name, sv, unit_system))


def _log_and_survey(log_path, survey_path, mapping):
    """A drilling log and an optional survey, or a clear error and exit code 2."""
    from drillsim.io import read_survey_csv, read_witsml_trajectory
    from drillsim.io.drilling_log import read_drilling_log

    maps = {}
    for item in mapping or []:
        col, sep, ch = item.partition("=")
        if not sep:
            raise typer.BadParameter(f"{item!r}; write COLUMN=channel", param_hint="--map")
        maps[col.strip()] = ch.strip()
    try:
        log = read_drilling_log(log_path, mapping=maps)
        sv = None
        if survey_path is not None:
            sv = (
                read_witsml_trajectory(survey_path)
                if survey_path.suffix.lower() == ".xml"
                else read_survey_csv(survey_path)
            )
    except ValueError as exc:
        _exit_with(exc)
    return log, sv


_LOG_ARG = typer.Argument(..., exists=True, help="Drilling log: CSV, LAS or WITSML.")
_LOG_SCENARIO = typer.Option(..., "--scenario", help=_SCENARIO_HELP)
_LOG_SURVEY = typer.Option(
    None, "--survey", exists=True, dir_okay=False, help="The well's survey (CSV or WITSML)."
)
_LOG_MAP = typer.Option(None, "--map", help="COLUMN=channel, over the mnemonics.")


@app.command()
def calibrate(
    log_path: Path = _LOG_ARG,
    scenario: str = _LOG_SCENARIO,
    survey_path: Path = _LOG_SURVEY,
    output: Path = typer.Option(
        Path("calibration"), "--output", "-o", help="Folder for the page and the scenario."
    ),
    start: str = typer.Option(None, "--from", help="Start of the part to use: UTC time or depth."),
    end: str = typer.Option(None, "--to", help="End of the part to use: UTC time or depth."),
    mapping: list[str] = _LOG_MAP,
) -> None:
    """Fit friction factors, the hookload offset, torque friction and drillability to a log;
    write the calibrated scenario and an HTML page."""
    import yaml

    from drillsim.calibration import calibrate as run_calibration

    _output_folder(output, "--output")
    log, sv = _log_and_survey(log_path, survey_path, mapping)
    sc = _load_or_exit(scenario)

    def _bound(v):
        if v is None:
            return None
        try:
            return float(v)
        except ValueError:
            return v

    window = None if start is None and end is None else (_bound(start), _bound(end))
    try:
        cal = run_calibration(log, sc, sv, window=window)
    except ValueError as exc:
        _exit_with(exc)
    with _writing(output):
        output.mkdir(parents=True, exist_ok=True)
    table = Table(title=escape(f"Calibration of {sc.name} on {log_path.name}"))
    for col in ("estimate", "value", "std. error", "unit", "verdict"):
        table.add_column(col, overflow="fold")
    for e in cal.estimates.values():
        table.add_row(e.name, f"{e.value:.4g}", f"{e.std_error:.3g}", e.unit, e.verdict)
    _show(table)
    for a in cal.assumptions:
        _say(f"- {a}")
    page = output / "calibration.html"
    cal.write_html(page)
    scen = output / f"{sc.name}-calibrated.yaml"
    scen.write_text(yaml.safe_dump(cal.calibrated_scenario(), sort_keys=False))
    cal.table().to_csv(output / "estimates.csv", index=False)
    _say(f"page {page}, scenario {scen}")


@app.command()
def replay(
    log_path: Path = _LOG_ARG,
    scenario: str = _LOG_SCENARIO,
    survey_path: Path = _LOG_SURVEY,
    output: Path = typer.Option(Path("replay"), "--output", "-o", help="Folder for the results."),
    bin_size: float = typer.Option(5.0, "--bin", help="Depth bins [m]."),
    mapping: list[str] = _LOG_MAP,
) -> None:
    """Drive the simulator along a log's measured WOB, RPM, flow and ROP; compare the
    modelled hookload, torque and SPP with the measured."""
    from drillsim.replay import replay as run_replay

    _output_folder(output, "--output")
    log, sv = _log_and_survey(log_path, survey_path, mapping)
    sc = _load_or_exit(scenario)
    try:
        res = run_replay(log, sc, sv, bin_size=bin_size)
    except ValueError as exc:
        _exit_with(exc)
    with _writing(output):
        output.mkdir(parents=True, exist_ok=True)
    summary = res.summary()
    table = Table(title=escape(f"Replay of {log_path.name} on {sc.name}: measured - modelled"))
    for col in ("channel", "points", "mean measured", "mean residual", "residual std"):
        table.add_column(col, justify="right" if col != "channel" else "left")
    for _, r in summary.iterrows():
        table.add_row(
            f"{r['channel']} [{r['unit']}]",
            str(r["points"]),
            f"{r['mean measured']:.4g}",
            f"{r['mean residual']:.4g}",
            f"{r['residual std']:.3g}",
        )
    _show(table)
    res.table.to_csv(output / "replay.csv", index=False)
    res.write_html(output / "replay.html", title=f"Replay of {log_path.name} on {sc.name}")
    _say(f"results in {output}")


@app.command(context_settings={"ignore_unknown_options": True})
def convert(
    quantity: str = typer.Argument(..., help='A quantity with its unit, e.g. "10.5 ppg".'),
    to: str = typer.Argument(..., help='Target unit, e.g. "sg".'),
) -> None:
    """Convert a quantity between units, read as a scenario file reads it (the units layer):
    mixed fractions ("8 1/2 in", "8-1/2 in", "8½ in"), weights in mass units ("12 t" to klbf),
    gradients and densities into each other ("0.5 psi/ft" to sg)."""
    try:
        out = units.convert_quantity(quantity, to)
        assumed = units.assumed_unit(quantity, to)
    except units.UnitError as exc:
        _exit_with(exc)
    if assumed is None:
        console.print(f"{quantity} = {out:.6g} {to}")
    else:
        # a number without its unit is read as a scenario file reads it: say in which unit
        console.print(
            f"{quantity} {assumed} = {out:.6g} {to}  (no unit given: read in {assumed}, "
            "as a scenario file reads a bare number)"
        )


scenario_app = typer.Typer(
    help="Scenarios: list, show, validate, schema.",
    no_args_is_help=True,
    rich_markup_mode="markdown",
)
app.add_typer(scenario_app, name="scenario")


@scenario_app.command("list")
def scenario_list() -> None:
    """The built-in scenarios."""
    from drillsim.scenario import builtin_names, load_scenario

    t = Table(title="Built-in scenarios")
    t.add_column("name")
    t.add_column("description")
    for name in builtin_names():
        t.add_row(name, escape(load_scenario(name).description))
    _show(t)


@scenario_app.command("show")
def scenario_show(name: str = typer.Argument(..., help="A built-in scenario.")) -> None:
    """Print a built-in scenario as YAML, to copy and edit."""
    from drillsim.scenario import ScenarioError, scenario_yaml

    try:
        typer.echo(scenario_yaml(name), nl=False)
    except ScenarioError as exc:
        console.print(f"[red]error:[/red] {escape(str(exc))}", soft_wrap=True)
        raise typer.Exit(2) from None


@scenario_app.command("schema")
def scenario_schema() -> None:
    """Print the JSON Schema of the scenario format."""
    import json

    from drillsim.scenario import scenario_json_schema

    typer.echo(json.dumps(scenario_json_schema(), indent=2))


@scenario_app.command("from-witsml")
def scenario_from_witsml_command(
    folder: Path = typer.Argument(..., help="A well's WITSML 1.4.1.1 tree (trajectory/ ...)."),
    output: Path = typer.Option(
        None, "-o", "--output", help="Write the scenario here (default: print it)."
    ),
    name: str = typer.Option(None, help="The scenario's name (default: the folder's)."),
) -> None:
    """A scenario from a real well's WITSML tree: trajectory, casings and hole, drill pipe, rig;
    what the tree lacks comes from the defaults and is listed."""
    import yaml

    from drillsim.io.witsml_scenario import scenario_from_witsml
    from drillsim.scenario import ScenarioError, assemble, load_scenario

    if not folder.is_dir():
        raise typer.BadParameter(f"{folder} is not a folder", param_hint="FOLDER")
    if output is not None:
        _output_file(output, "--output")
    try:
        data, notes = scenario_from_witsml(folder, name)
    except ValueError as exc:
        raise typer.BadParameter(str(exc), param_hint="FOLDER") from None
    try:
        sc = load_scenario(data)
        assemble(sc)
    except (ScenarioError, ValueError) as exc:
        console.print(
            f"[red]the scenario from {escape(str(folder))} does not validate: {escape(str(exc))}"
        )
        raise typer.Exit(1) from None
    text = yaml.safe_dump(sc.model_dump(mode="json"), sort_keys=False)
    header = "".join(f"# {n}\n" for n in [f"from WITSML: {folder}", *notes])
    if output is None:
        typer.echo(header + text)
    else:
        with _writing(output):
            output.write_text(header + text)
        _say(f"wrote {output}")
    console.print("taken from the defaults or adjusted:")
    for n in notes:
        console.print(f"  {n}", highlight=False)


def _well_or_exit(source):
    """The well of a scenario (built-in name, file or loaded scenario), or a clear error and
    exit code 2."""
    from drillsim.scenario import assemble

    sc = _load_or_exit(source)
    label = source if isinstance(source, str) else sc.name
    try:
        return assemble(sc)
    except ValueError as exc:
        Console(stderr=True).print(f"{label}: {exc}", style="red", soft_wrap=True, markup=False)
        raise typer.Exit(2) from None


def _exit_with(exc: Exception | str, code: int = 2) -> None:
    """A user's mistake (exit code 2) or a failure the command met (1) said on stderr, in
    red, without a traceback."""
    Console(stderr=True).print(f"error: {exc}", style="red", soft_wrap=True, markup=False)
    raise typer.Exit(code) from None


def _load_or_exit(source: str):
    from drillsim.scenario import ScenarioError, load_scenario

    try:
        return load_scenario(source)
    except ScenarioError as exc:
        err = Console(stderr=True)
        err.print(
            f"[red]{len(exc.errors)} error(s) in {escape(str(exc.source))}:[/red]", soft_wrap=True
        )
        for path, msg in exc.errors:
            err.print(f"  {path}: {msg}", soft_wrap=True, markup=False)
        raise typer.Exit(2) from None


@scenario_app.command("validate")
def scenario_validate(source: str = typer.Argument(..., help="A scenario file or name.")) -> None:
    """Check a scenario; list every error with its path, allowed range and unit."""
    sc = _load_or_exit(source)
    _well_or_exit(sc)  # and that its well can be planned and drilled
    _say(f"{source}: valid scenario '{sc.name}' (schema version {sc.version})")


_STORE = typer.Option(Path("drillsim-runs"), "--store", help="Folder of the run store.")


@app.command()
def run(
    scenario: str = typer.Argument("default", help="A built-in scenario or a scenario file."),
    store: Path = _STORE,
    realtime: float = typer.Option(
        None, "--realtime", min=0.01, help="Run at X times the wall clock (1 = live)."
    ),
    summary_json: Path = typer.Option(None, "--summary-json", help="Write the summary here."),
    exports: bool = typer.Option(True, help="Write CSV log, survey and HTML report after."),
    steering: str = typer.Option(
        "auto",
        help="Driller's steering: auto (PI for an RSS, pursuit for a motor), pursuit, pi or areas.",
    ),
    driller: str = typer.Option(
        None,
        "--driller",
        help="auto: autodriller + optimiser + mitigation; roadmap: the roadmap's fixed "
        "parameters. Default: the scenario's controller.driller (auto).",
    ),
    mitigation: bool = typer.Option(
        None,
        "--mitigation/--no-mitigation",
        help="Run the dysfunction mitigation protocols (auto driller). Default: on.",
    ),
    warm_start: int = typer.Option(
        None,
        "--warm-start",
        metavar="RUN",
        help="Start the optimiser in each formation from the best setpoints run RUN found.",
    ),
    resume: int = typer.Option(
        None,
        "--resume",
        metavar="RUN",
        help="Continue interrupted run RUN (killed, crashed, stopped) from its last "
        "checkpoint, with its own scenario and driller; it ends as the uninterrupted run would.",
    ),
    unit_system: str = typer.Option(
        "metric",
        "--units",
        help=_SYSTEM_HELP + " The printed summary's; --summary-json and the store keep SI.",
    ),
) -> None:
    """Drill a scenario to TD in simulated time, recording everything in the run store."""
    import json
    import sqlite3

    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from drillsim.runner import resume_run, run_scenario
    from drillsim.store import RunStore, StoreError
    from drillsim.warmup import cold_kernels, warm_up

    if summary_json is not None:  # said before the run, not after hours of it
        _output_file(summary_json, "--summary-json")
    _check_system(unit_system)
    if resume is not None:
        try:
            rs = RunStore(store, create=False)
            stored = rs.run(resume)["scenario_yaml"]
            rs.close()
        except (FileNotFoundError, ValueError, StoreError) as exc:
            Console(stderr=True).print(f"--resume: {exc}", style="red", markup=False)
            raise typer.Exit(2) from None
        import yaml

        sc = _load_or_exit(yaml.safe_load(stored))
    else:
        sc = _load_or_exit(scenario)
        _well_or_exit(sc)  # a well that cannot be drilled is refused before anything is written
    try:
        rs = RunStore(store)  # a store that cannot be opened or written is said before the run
        rs.close()
        rs.require_writable()
    except StoreError as exc:
        console.print(f"[red]{escape(str(exc))}")
        raise typer.Exit(2) from None
    if steering not in ("auto", "pursuit", "pi", "areas"):
        raise typer.BadParameter(
            f"{steering!r}; use auto, pursuit, pi or areas", param_hint="--steering"
        )
    if driller is not None and driller not in ("auto", "roadmap"):
        raise typer.BadParameter(f"{driller!r}; use auto or roadmap", param_hint="--driller")
    if warm_start is not None:
        rs = RunStore(store)
        try:
            rs.optimiser_results(warm_start)
        except ValueError as exc:
            raise typer.BadParameter(str(exc), param_hint="--warm-start") from None
        finally:
            rs.close()
        if (driller or sc.controller.driller) != "auto":
            raise typer.BadParameter(
                "needs the auto driller (--driller auto)", param_hint="--warm-start"
            )
    if cold_kernels():
        # the first run on this machine (or of this version): the kernels compiled on both
        # cores before the run rather than one after the other in it (drillsim.warmup)
        with console.status("compiling drillsim's kernels for this machine (once) ..."):
            warm = warm_up()
        console.print(
            f"compiled {len(warm.cold)} kernels in {warm.wall_time:.1f} s"
            + (" on two cores" if warm.helper else "")
            + "; they are kept in numba's cache for the next runs"
        )
    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn(
            f"{{task.fields[depth]:>7.1f}} {_u('length', unit_system)}  ROP "
            f"{{task.fields[rop]:5.1f}} {_u('rop', unit_system)}  t {{task.fields[simt]}}"
        ),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    ) as bar:
        task = None

        def progress(sim, m):
            nonlocal task
            if stop_requested["now"]:
                raise KeyboardInterrupt  # here, between steps, not inside a compiled kernel
            if task is None:
                task = bar.add_task(
                    escape(sc.name),
                    total=sim.total_depth - sim.start_md,
                    depth=0.0,
                    rop=0.0,
                    simt="0 h",
                )
            bar.update(
                task,
                completed=m.hole_depth - sim.start_md,
                depth=_si_to(m.hole_depth, "length", unit_system),
                rop=_si_to(m.rop, "rop", unit_system),
                simt=f"{m.time / 3600:.1f} h",
            )

        # Ctrl-C asks the run to stop at the next progress call, between two steps (a
        # KeyboardInterrupt inside a compiled kernel would surface as a SystemError); a
        # second Ctrl-C stops at once
        stop_requested = {"now": False}

        def on_sigint(signum, frame):
            if stop_requested["now"]:
                raise KeyboardInterrupt
            stop_requested["now"] = True

        previous = signal.signal(signal.SIGINT, on_sigint)
        try:
            if resume is not None:
                try:
                    result = resume_run(store, resume, realtime=realtime, progress=progress)
                except ValueError as exc:
                    bar.stop()
                    Console(stderr=True).print(f"--resume: {exc}", style="red", markup=False)
                    raise typer.Exit(2) from None
            else:
                result = run_scenario(
                    sc if scenario != sc.name else scenario,
                    store,
                    realtime=realtime,
                    progress=progress,
                    steering=steering,
                    driller=driller,
                    mitigation=mitigation,
                    warm_start=warm_start,
                )
        except KeyboardInterrupt:
            bar.stop()
            _interrupted(store, "the run")
        except (StoreError, sqlite3.Error) as exc:
            bar.stop()
            console.print(
                f"[red]the run store in {escape(str(store))} failed: {escape(str(exc))}. What was "
                "committed before it is kept ('drillsim runs' lists the run)."
            )
            raise typer.Exit(1) from None
        finally:
            signal.signal(signal.SIGINT, previous)
    summ = result.summary
    if exports:
        from drillsim.io.exports import definitive_survey, export_log
        from drillsim.report import write_report
        from drillsim.store import RunStore

        rs = RunStore(store)
        out = _run_folder(store, result.run_id)
        try:
            export_log(rs, result.run_id, "csv", out / "log.csv")
            definitive_survey(rs, result.run_id).to_csv(
                out / "survey.csv", index=False, float_format="%.3f"
            )
            write_report(rs, result.run_id, out / "report.html")
        except KeyboardInterrupt:
            rs.close()
            _interrupted(store, f"the exports of run {result.run_id} (the run itself finished)")
        rs.close()
        summ["outputs"] = str(out)
    _show(_summary_table(result.run_id, sc.name, summ, unit_system))
    if not summ["td_reached"]:
        # why the run ended short of TD: the time limit, or a rig that drilled no more hole
        from drillsim.store import RunStore

        rs = RunStore(store, create=False)
        try:
            ends = [e for e in rs.events(result.run_id) if e[1] in ("stalled", "timeout")]
        finally:
            rs.close()
        if ends:
            t_end, kind, message = ends[-1]
            console.print(
                f"[yellow]TD not reached -- {kind} at {t_end / 3600:.1f} h: {escape(message)}"
            )
    if exports:
        _say(f"log, survey and report in {summ['outputs']}")
    if summary_json is not None:
        with _writing(summary_json):  # the run is in the store whatever happens here
            summary_json.write_text(json.dumps(summ, indent=2))


_LOOPBACK = ("127.0.0.1", "localhost", "::1")


def _certificate_pair(cert, key, cert_option, key_option, *, client):
    """An OPC UA certificate and key given on the command line, made (self-signed) where
    neither file is there; the two paths."""
    if cert is None or key is None:
        raise typer.BadParameter(
            f"{cert_option} and {key_option} go together", param_hint=cert_option
        )
    from drillsim.control import CLIENT_URI
    from drillsim.opcua import self_signed_certificate

    try:
        made = self_signed_certificate(cert, key, CLIENT_URI if client else None, client=client)
    except (ValueError, OSError) as exc:
        raise typer.BadParameter(str(exc), param_hint=cert_option) from None
    if made:
        _say(f"made a self-signed certificate {cert} (key {key}), valid for a year")
    return cert, key


def _serve_opcua(scenario, store, url, clock, user, password, options):
    """`drillsim serve --opcua`: the run behind an OPC UA server (and the display beside it,
    on the wall clock). On the wall clock it stops at the run's end or Ctrl-C; in lock-step
    it serves the ended run's readings and summary to its clients until Ctrl-C."""
    import asyncio
    import secrets
    from urllib.parse import urlparse

    display, realtime, token, host, port = (
        options["display"],
        options["realtime"],
        options["token"],
        options["host"],
        options["port"],
    )
    if clock not in ("external", "wall"):
        raise typer.BadParameter(f"{clock!r}; use external or wall", param_hint="--clock")
    if display and clock != "wall":
        raise typer.BadParameter(
            "beside the display the run keeps the display's pace: use --clock wall (or "
            "--no-display for the lock-step clock)",
            param_hint="--clock",
        )
    parsed = urlparse(url)
    if parsed.scheme != "opc.tcp" or not parsed.hostname:
        raise typer.BadParameter(f"{url!r}: give opc.tcp://HOST:PORT", param_hint="--opcua")
    if parsed.hostname not in _LOOPBACK and not password:
        raise typer.BadParameter(
            f"{parsed.hostname!r} is not a loopback address: give --opcua-password",
            param_hint="--opcua",
        )
    try:
        from drillsim.opcua import RigServer
    except ImportError as exc:
        console.print(
            f"[red]the OPC UA server needs: pip install 'drillsim\\[opcua]' "
            f"({escape(str(exc.name))})"
        )
        raise typer.Exit(2) from None
    sc = _load_or_exit(scenario)
    _well_or_exit(sc)
    cert, key = options.get("certificate"), options.get("private_key")
    if cert is not None or key is not None:
        cert, key = _certificate_pair(cert, key, "--opcua-cert", "--opcua-key", client=False)
    password = password or secrets.token_urlsafe(12)
    rig = RigServer.for_scenario(
        sc if scenario != sc.name else scenario,
        store,
        url=url,
        user=user,
        password=password,
        clock=clock,
        realtime=realtime,
        certificate=cert,
        private_key=key,
    )
    web = None
    if display:
        import socket

        import uvicorn

        from drillsim.display.app import MAX_MESSAGE, create_app
        from drillsim.display.session import LiveSession

        session = LiveSession(rig.runner, speed=realtime)
        session.paused = options.get("paused", False)
        rig.session = session
        write_token = token or secrets.token_urlsafe(16)
        sock = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind((host, port))
            sock.listen(2048)
        except OSError as exc:
            sock.close()
            console.print(f"[red]cannot listen on {host}:{port}: {exc.strerror}; try --port")
            raise typer.Exit(2) from None
        web = uvicorn.Server(
            uvicorn.Config(
                create_app(session, write_token),
                log_level="warning",
                ws_max_size=16 * MAX_MESSAGE,
            )
        )

    async def main():
        if web is not None:
            rig.session.start()
        await rig.start()
        _say(f"run {rig.runner.writer.run_id} of '{rig.runner.scenario.name}' in {store}")
        # the password whole on its line, whatever the terminal's width, and as it is
        _say(f"OPC UA: {url} ({clock} clock); writes: user {user!r}, password {password}")
        try:
            if web is not None:
                shown = f"[{host}]" if ":" in host else host
                p = sock.getsockname()[1]
                _say(f"viewers:  http://{shown}:{p}/")
                _say(f"driller:  http://{shown}:{p}/?token={write_token}")
                await web.serve(sockets=[sock])
            else:
                told = False
                while True:
                    await asyncio.sleep(0.5)
                    summary = rig.runner.summary
                    if summary is None:
                        continue
                    if clock == "wall":
                        break
                    if not told:
                        # lock-step: the clients read the summary after the last step, so
                        # the server stays up; it says so rather than sit silent
                        told = True
                        ended = "at TD" if summary.get("td_reached") else "short of TD"
                        md = summary.get("final_md_m")
                        where = "" if md is None else f", {md:,.1f} m MD"
                        _say(
                            f"run {summary.get('run_id')} ended {ended}{where}: its readings "
                            "and summary stay served until Ctrl-C"
                        )
        finally:
            await rig.stop()
            if web is not None:
                rig.session.close()

    try:
        asyncio.run(main())
    except KeyboardInterrupt:
        pass
    except OSError as exc:
        console.print(f"[red]{escape(f'cannot serve OPC UA on {url}: {exc.strerror or exc}')}")
        raise typer.Exit(2) from None
    console.print(
        f"run {rig.runner.writer.run_id}: {(rig.runner.summary or {}).get('final_md_m')} m"
    )


@app.command()
def control(
    url: str = typer.Argument(..., help="The rig's OPC UA server, opc.tcp://HOST:PORT."),
    driller: str = typer.Option("auto", "--driller", help="auto or roadmap."),
    user: str = typer.Option("driller", "--user", help="The server's write user."),
    password: str = typer.Option(
        ..., "--password", envvar="DRILLSIM_OPCUA_PASSWORD", help="The server's write password."
    ),
    steering: str = typer.Option("auto", help="auto, pursuit, pi or areas."),
    unit_system: str = typer.Option(
        "metric",
        "--units",
        help=_SYSTEM_HELP + " The printed progress and summary's; the server's store keeps SI.",
    ),
    cert: Path = typer.Option(
        None,
        "--cert",
        metavar="FILE.der",
        help="This client's certificate, with --key, for a server that encrypts "
        "(serve --opcua-cert). Made, self-signed, if neither file is there.",
    ),
    key: Path = typer.Option(None, "--key", metavar="FILE.pem", help="The key of --cert."),
    server_cert: Path = typer.Option(
        None,
        "--server-cert",
        metavar="FILE.der",
        help="Accept this server certificate only (default: the one the server offers).",
    ),
) -> None:
    """Drill a served well with a built-in driller as an outside OPC UA client (lock-step)."""
    import asyncio

    if driller not in ("auto", "roadmap"):
        raise typer.BadParameter(f"{driller!r}; use auto or roadmap", param_hint="--driller")
    _check_system(unit_system)
    if cert is not None or key is not None:
        cert, key = _certificate_pair(cert, key, "--cert", "--key", client=True)
    elif server_cert is not None:
        raise typer.BadParameter("needs --cert and --key", param_hint="--server-cert")
    if server_cert is not None and not server_cert.is_file():
        raise typer.BadParameter(f"no such file, {server_cert}", param_hint="--server-cert")
    from asyncua import ua

    from drillsim.control import drive

    last = {"md": 0.0}
    length = _u("length", unit_system)

    def progress(m):
        # a line every 50 m of new hole (about 164 ft), whatever the units shown
        if m.hole_depth >= last["md"] + 50.0:
            last["md"] = m.hole_depth
            depth = _si_to(m.hole_depth, "length", unit_system)
            console.print(f"{depth:8.1f} {length}  t {m.time / 3600:6.2f} h")

    try:
        summary = asyncio.run(
            drive(
                url,
                driller,
                user=user,
                password=password,
                steering=steering,
                progress=progress,
                certificate=cert,
                private_key=key,
                server_certificate=server_cert,
            )
        )
    except (OSError, LookupError, TimeoutError, ua.UaError) as exc:
        # ua.UaError: the server refused the session (its security policy, the password)
        said = f"{url}: {exc}"
        if "No matching endpoints" in str(exc):
            said += (
                "; the server encrypts: give --cert and --key (made if neither is there)"
                if cert is None
                else "; the server offers no encrypted session: leave out --cert and --key"
            )
        console.print(f"[red]{escape(said)}")
        raise typer.Exit(2) from None
    if not summary:
        console.print("[yellow]the server gave no summary: its run did not finish")
        raise typer.Exit(1)
    # the server's run summary (its store's run), shown as `drillsim run` shows its own; its
    # wall time and real-time factor are the server's
    _show(_summary_table(summary.get("run_id"), summary.get("scenario", url), summary, unit_system))


@app.command()
def serve(
    scenario: str = typer.Argument("default", help="A built-in scenario or a scenario file."),
    host: str = typer.Option("127.0.0.1", help="Address to bind (loopback by default)."),
    port: int = typer.Option(8000, min=0, max=65535, help="Port to listen on."),
    realtime: float = typer.Option(
        60.0,
        "--realtime",
        min=0.1,
        max=1e6,
        help="Start at X times the wall clock (changeable from the page; 0 there = max).",
    ),
    max_speed: bool = typer.Option(False, "--max-speed", help="Start as fast as it goes."),
    driller: str = typer.Option(None, "--driller", help="auto or roadmap (the scenario's)."),
    steering: str = typer.Option("auto", help="auto, pursuit, pi or areas."),
    mitigation: bool = typer.Option(
        None, "--mitigation/--no-mitigation", help="Mitigation protocols (auto driller)."
    ),
    store: Path = _STORE,
    token: str = typer.Option(
        None, "--token", help="The write token (default: a new one, printed at start)."
    ),
    replay: int = typer.Option(
        None, "--replay", metavar="RUN", help="Play stored run RUN back, read-only."
    ),
    paused: bool = typer.Option(False, "--paused", help="Start paused."),
    wits: str = typer.Option(
        None,
        "--wits",
        metavar="tcp://HOST:PORT",
        help="Also stream WITS0 records over TCP (record 1 every logged second, 7 and 9 as "
        "surveys and MWD readings arrive); e.g. tcp://127.0.0.1:5000.",
    ),
    display: bool = typer.Option(
        True, "--display/--no-display", help="Serve the web display (off: only --wits)."
    ),
    opcua: str = typer.Option(
        None,
        "--opcua",
        metavar="opc.tcp://HOST:PORT",
        help="Serve the rig over OPC UA for an outside controller, e.g. "
        "opc.tcp://127.0.0.1:4840 (beside the display with --clock wall).",
    ),
    clock: str = typer.Option(
        "external",
        "--clock",
        help="OPC UA clock: external (lock-step, the client calls Advance) or wall "
        "(--realtime, or --max-speed).",
    ),
    opcua_user: str = typer.Option("driller", "--opcua-user", help="OPC UA user for writes."),
    opcua_password: str = typer.Option(
        None,
        "--opcua-password",
        envvar="DRILLSIM_OPCUA_PASSWORD",
        help="OPC UA password for writes (default: a new one, printed at start).",
    ),
    opcua_cert: Path = typer.Option(
        None,
        "--opcua-cert",
        metavar="FILE.der",
        help="The OPC UA server's certificate, with --opcua-key: messages and the password "
        "signed and encrypted (Basic256Sha256) instead of in clear. Made, self-signed, if "
        "neither file is there.",
    ),
    opcua_key: Path = typer.Option(
        None, "--opcua-key", metavar="FILE.pem", help="The private key of --opcua-cert."
    ),
) -> None:
    """The rig display in a web browser: the run drilling live (recorded in the store as
    `drillsim run` records it) or a stored run played back; a WITS0 stream beside it."""
    import secrets

    try:
        import uvicorn

        from drillsim.display.app import MAX_MESSAGE, create_app
        from drillsim.display.session import LiveSession, ReplaySession
    except ImportError as exc:
        console.print(
            f"[red]the display needs its extra: pip install 'drillsim\\[display]' "
            f"({escape(str(exc.name))})"
        )
        raise typer.Exit(2) from None
    if host not in _LOOPBACK and not token:
        raise typer.BadParameter(
            f"{host!r} is not a loopback address: give the write token with --token so that "
            "only the driller can change the run",
            param_hint="--host",
        )
    if token is not None and len(token) < 8:
        raise typer.BadParameter("at least 8 characters", param_hint="--token")
    if opcua is not None:
        _serve_opcua(
            scenario,
            store,
            opcua,
            clock,
            opcua_user,
            opcua_password,
            {
                "display": display,
                "realtime": None if max_speed else realtime,
                "token": token,
                "host": host,
                "port": port,
                "paused": paused,
                "certificate": opcua_cert,
                "private_key": opcua_key,
            },
        )
        return
    wits_at = None
    if wits is not None:
        from drillsim.io.wits import parse_address

        try:
            wits_at = parse_address(wits, 5000)
        except ValueError as exc:
            raise typer.BadParameter(str(exc), param_hint="--wits") from None
        if wits_at[0] not in _LOOPBACK and not token:
            raise typer.BadParameter(
                f"{wits_at[0]!r} is not a loopback address: give --token to stream beyond "
                "this machine",
                param_hint="--wits",
            )
        if replay is not None:
            raise typer.BadParameter("a replay streams no WITS0", param_hint="--wits")
    if not display and wits_at is None:
        raise typer.BadParameter("--no-display needs --wits (nothing would be served)")
    if replay is not None:
        try:
            session = ReplaySession(store, replay)
        except (ValueError, FileNotFoundError) as exc:
            raise typer.BadParameter(str(exc), param_hint="--replay") from None
        write_token = None
    else:
        from drillsim.runner import make_runner

        if steering not in ("auto", "pursuit", "pi", "areas"):
            raise typer.BadParameter(
                f"{steering!r}; use auto, pursuit, pi or areas", param_hint="--steering"
            )
        if driller is not None and driller not in ("auto", "roadmap"):
            raise typer.BadParameter(f"{driller!r}; use auto or roadmap", param_hint="--driller")
        sc = _load_or_exit(scenario)
        _well_or_exit(sc)
        runner = make_runner(
            sc if scenario != sc.name else scenario,
            store,
            steering=steering,
            driller=driller,
            mitigation=mitigation,
        )
        session = LiveSession(runner, speed=None if max_speed else realtime)
        session.paused = paused
        write_token = token or secrets.token_urlsafe(16)
    stream = None
    if wits_at is not None:
        from drillsim.io.wits import WitsStream

        try:
            stream = WitsStream(*wits_at)
        except OSError as exc:
            console.print(f"[red]cannot stream WITS0 on {wits}: {exc.strerror}")
            raise typer.Exit(2) from None
        stream.attach(session.runner)
    if not display:
        session.start()
        session.wait_started()
        _say(f"run {session.run_id} of '{session.runner.scenario.name}' in {store}")
        _say(f"WITS0: tcp://{stream.host}:{stream.port}")
        try:
            session.join()
        except KeyboardInterrupt:
            pass
        finally:
            session.close()
            stream.close()
            console.print(f"run {session.run_id}: {session.state}")
        return
    import socket

    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))  # before the run starts: a busy port records nothing
        sock.listen(2048)  # from the printed URL on, a client waits in the backlog
    except OSError as exc:
        sock.close()
        console.print(f"[red]cannot listen on {host}:{port}: {exc.strerror}; try --port")
        raise typer.Exit(2) from None
    port = sock.getsockname()[1]
    app_ = create_app(session, write_token)
    config = uvicorn.Config(
        app_, host=host, port=port, log_level="warning", ws_max_size=16 * MAX_MESSAGE
    )
    server = uvicorn.Server(config)
    shown = f"[{host}]" if ":" in host else host
    url = f"http://{shown}:{port}/"
    if replay is not None:
        _say(f"replaying run {replay} of {store} (read-only): {url}")
    else:
        session.start()
        session.wait_started()
        _say(f"run {session.run_id} of '{session.runner.scenario.name}' in {store}")
        _say(f"viewers:  {url}")
        _say(f"driller:  {url}?token={write_token}")
        _say(f"write token: {write_token}")
        if stream is not None:
            _say(f"WITS0:    tcp://{stream.host}:{stream.port}")
    try:
        server.run(sockets=[sock])
    finally:
        if stream is not None:
            stream.close()
        if replay is None:
            session.close()
            console.print(f"run {session.run_id}: {session.state}")


@app.command()
def runs(
    store: Path = _STORE,
    as_json: bool = typer.Option(False, "--json", help="Machine-readable output."),
) -> None:
    """The runs in a store with their state (finished / interrupted / running)."""
    import json

    rs = _open_store(store)
    rows = rs.runs()
    rs.close()
    if as_json:
        typer.echo(
            json.dumps(
                [
                    {
                        k: r[k]
                        for k in (
                            "run_id",
                            "scenario",
                            "state",
                            "started_utc",
                            "ended_utc",
                            "samples",
                            "simulated_time_s",
                            "seed",
                        )
                    }
                    for r in rows
                ],
                indent=2,
            )
        )
        return
    t = Table(title=escape(f"Runs in {store}"))
    # "(h)", not "[h]": the table reads its text as rich markup. The start to the minute and
    # a short header for the simulated time keep the seven columns whole in 80 columns
    for c in ("id", "scenario", "state", "started (UTC)", "sim. (h)", "samples", "seed"):
        t.add_column(c, no_wrap=c == "started (UTC)")
    for r in rows:
        t.add_row(
            str(r["run_id"]),
            escape(r["scenario"]),
            r["state"],
            r["started_utc"][:16].replace("T", " "),  # --json gives it whole
            f"{r['simulated_time_s'] / 3600:.2f}",
            f"{r['samples']:,}",
            "--" if r["seed"] is None else str(r["seed"]),
        )
    _show(t)


def _interrupted(store, what: str):
    """One Ctrl-C: say what was kept and how to get the rest, exit 130 (no traceback)."""
    from drillsim.store import RunStore

    rs = RunStore(store)
    last = rs.runs()[-1] if rs.runs() else None
    rs.close()
    err = Console(stderr=True)
    if last is None:
        err.print(f"interrupted: {what}; nothing was recorded", markup=False)
    else:
        rid = last["run_id"]
        err.print(
            f"interrupted: {what}. Run {rid} is kept as '{last['state']}' to its last commit; "
            f"'drillsim report {rid} --store {store}' writes its report, "
            f"'drillsim export {rid} --store {store}' its log.",
            soft_wrap=True,
            markup=False,
        )
    raise typer.Exit(130)


def _open_store(store):
    """An existing run store, or a clear error and exit code 2 (never a new, empty one)."""
    from drillsim.store import RunStore, StoreError

    try:
        return RunStore(store, create=False)
    except (FileNotFoundError, StoreError) as exc:
        _exit_with(exc)


def _open_run(store, run_id):
    rs = _open_store(store)
    try:
        rs.run(run_id)
    except ValueError as exc:
        rs.close()
        _exit_with(exc)
    return rs


def _run_folder(store, run_id) -> Path:
    """Where a run's outputs go by default: beside it in the store."""
    out = Path(store) / f"run-{run_id}"
    out.mkdir(parents=True, exist_ok=True)
    return out


@app.command()
def export(
    run_id: int = typer.Argument(..., metavar="RUN"),
    store: Path = _STORE,
    fmt: str = typer.Option(
        "csv",
        "--format",
        help="csv, parquet, las (time-indexed), las-depth, survey, or witsml (a folder of "
        "WITSML 1.4.1.1 documents: well, wellbore, trajectory, log).",
    ),
    output: Path = typer.Option(
        None, "-o", "--output", help="File to write (default: beside the run in the store)."
    ),
    unit_set: str = typer.Option(
        "default",
        "--units",
        help="default (rig-floor units: kN, kPa, L/min, m/h), si, metric or field.",
    ),
    names: str = typer.Option(
        "export",
        "--names",
        help="Column names: export (Hookload, SPP ...) or wits (the WITS0 mnemonics HKLA, "
        "SPPA, DBTM ... where the standard has one).",
    ),
) -> None:
    """Export a run's log (CSV, Parquet, LAS 2.0 by time or by depth) or its definitive survey."""
    from drillsim.io.exports import NAMES, UNIT_SETS, definitive_survey, export_log

    if names not in NAMES:
        raise typer.BadParameter(f"{names!r}; use {', '.join(NAMES)}", param_hint="--names")
    if fmt not in ("csv", "parquet", "las", "las-depth", "survey", "witsml"):
        raise typer.BadParameter(
            f"{fmt!r}; use csv, parquet, las, las-depth, survey or witsml", param_hint="--format"
        )
    if unit_set not in UNIT_SETS:
        raise typer.BadParameter(f"{unit_set!r}; use {', '.join(UNIT_SETS)}", param_hint="--units")
    if output is not None and fmt != "witsml":  # witsml's output is a folder, made by it
        _output_file(output, "--output")
    rs = _open_run(store, run_id)
    suffix = {"csv": "csv", "parquet": "parquet", "las": "las", "las-depth": "las"}.get(fmt, "csv")
    name = {"survey": "survey", "las-depth": "log-depth"}.get(fmt, "log") + f".{suffix}"
    out = output or _run_folder(store, run_id) / name
    if fmt == "witsml":
        from drillsim.io.witsml_export import export_witsml

        out = output or _run_folder(store, run_id) / "witsml"
        try:
            with _writing(out):
                files = export_witsml(rs, run_id, out)
        finally:
            rs.close()
        _say(f"wrote {len(files)} WITSML 1.4.1.1 documents in {out}")
        return
    try:
        with _writing(out):
            if fmt == "survey":
                df = definitive_survey(rs, run_id)
                with out.open("w") as fh:
                    info = rs.run(run_id)
                    fh.write(
                        f"# definitive survey, run {run_id} ({info['scenario']}), minimum "
                        "curvature, extrapolated to the bit\n"
                    )
                    df.to_csv(fh, index=False, float_format="%.3f")
            else:
                export_log(rs, run_id, fmt, out, unit_set, names)
    finally:
        rs.close()
    _say(f"wrote {out}")


@app.command()
def report(
    run_id: int = typer.Argument(..., metavar="RUN"),
    store: Path = _STORE,
    output: Path = typer.Option(
        None, "-o", "--output", help="HTML file to write (default: beside the run in the store)."
    ),
) -> None:
    """Write the self-contained HTML end-of-well report of a run."""
    from drillsim.report import write_report
    from drillsim.scenario import ScenarioError

    if output is not None:
        _output_file(output, "--output")
    rs = _open_run(store, run_id)
    out = output or _run_folder(store, run_id) / "report.html"
    try:
        with _writing(out):
            out = write_report(rs, run_id, out)
    except ScenarioError as exc:
        # a run an earlier drillsim recorded, whose scenario today's checks refuse: its log
        # and survey are still there (drillsim export)
        _exit_with(
            f"run {run_id}'s stored scenario does not validate under this drillsim, so its "
            f"report cannot be drawn (drillsim export still reads the run): {exc}"
        )
    finally:
        rs.close()
    _say(f"wrote {out}")


if __name__ == "__main__":  # pragma: no cover
    app()
