"""Exports of a recorded run: CSV, Parquet and LAS 2.0 logs, and the definitive survey."""

from __future__ import annotations

import io
import os
import re
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd

from drillsim import units
from drillsim.interface import CHANNELS, RIG_STATES
from drillsim.trajectory import minimum_curvature

__all__ = [
    "FORMATS",
    "NAMES",
    "UNIT_SETS",
    "definitive_survey",
    "depth_frame",
    "export_log",
    "log_frame",
    "write_csv",
    "write_las",
]

#: Exported columns: (channel, log column), from the one channel table
#: (:data:`drillsim.interface.CHANNELS`).
_EXPORTED = tuple((c, c.column) for c in CHANNELS if c.export_name is not None)
#: The unit sets of an export: ``"default"`` the rig-floor units of the channel table (kN,
#: kPa, L/min, m/h ...), or a unit system of :data:`drillsim.units.SYSTEMS`.
UNIT_SETS = ("default", "si", "metric", "field")
#: The formats of :func:`export_log`.
FORMATS = ("csv", "parquet", "las", "las-depth")
#: Column names of an export: the channel table's (``Hookload``), or the WITS0 mnemonics
#: (``HKLA``) where the standard has one (:mod:`drillsim.io.wits`).
NAMES = ("export", "wits")


def _columns(unit_set: str, names: str = "export"):
    """(log column, export column, SI -> export factor) of each exported channel."""
    from drillsim.io.wits import mnemonic

    if unit_set not in UNIT_SETS:
        raise ValueError(f"units must be one of {', '.join(UNIT_SETS)}; got {unit_set!r}")
    if names not in NAMES:
        raise ValueError(f"names must be one of {', '.join(NAMES)}; got {names!r}")
    out = []
    for c, col in _EXPORTED:
        name = (mnemonic(c.name) or c.export_name) if names == "wits" else c.export_name
        if unit_set == "default" or c.kind == "dimensionless":
            out.append((col, f"{name} [{c.export_unit}]", c.export_factor))
            continue
        unit = units.unit_for(c.kind, unit_set)
        factor = float(units.from_si(1.0, c.kind, unit))
        shown = units.unit_label(unit)
        out.append((col, f"{name} [{shown}]", factor))
    return out


def log_frame(store, run_id: int, unit_set: str = "default", names: str = "export") -> pd.DataFrame:
    """The run's log with UTC timestamps, display units in the column names and the rig state
    named.

    Parameters
    ----------
    store : RunStore
    run_id : int
    unit_set : {"default", "si", "metric", "field"}
        The rig-floor units of the channel table, or a unit system.
    names : {"export", "wits"}
        The channel table's column names, or the WITS0 mnemonics where the standard has one.

    Returns
    -------
    pandas.DataFrame
        ``Time [UTC]`` (timezone-aware timestamps), ``Elapsed [s]``, ``Rig State Name``, then
        one column per exported channel.
    """
    cols = _columns(unit_set, names)
    df = store.log(run_id)
    start = datetime.fromisoformat(store.run(run_id)["started_utc"].replace("Z", "+00:00"))
    out = pd.DataFrame(index=df.index)
    out.insert(
        0,
        "Time [UTC]",
        pd.to_datetime(start, utc=True) + pd.to_timedelta(df.index.to_numpy(), unit="s"),
    )
    out.insert(1, "Elapsed [s]", df.index.to_numpy())
    if "rig_state [-]" in df.columns:
        out.insert(
            2,
            "Rig State Name",
            [RIG_STATES.get(int(code), "unknown") for code in df["rig_state [-]"].to_numpy()],
        )
    for col, name, factor in cols:
        if col in df.columns:
            out[name] = df[col].to_numpy() * factor
    return out.reset_index(drop=True)


def depth_frame(
    store, run_id: int, unit_set: str = "default", step: float = 0.5, names: str = "export"
):
    """The drilled log indexed by hole depth: the last on-bottom sample in each ``step`` [m]
    of new hole (the depth-based log of a mud-logging unit).

    Returns a DataFrame indexed by ``Depth [m]`` (or ft in the field system) with the
    exported channels.
    """
    frame = log_frame(store, run_id, unit_set, names)
    depth_col = next(c for c in frame.columns if c.startswith(("Hole Depth [", "DMEA [")))
    drilling = frame["Rig State Name"].isin(["rotating", "sliding"])
    on = frame[drilling]
    factor = (float(depth_col.endswith("[ft]")) and units.convert(1.0, "m", "ft")) or 1.0
    bins = np.floor(on[depth_col].to_numpy() / (step * factor)).astype(np.int64)
    last = on.groupby(bins).tail(1)
    unit = "ft" if depth_col.endswith("[ft]") else "m"
    out = last.drop(columns=["Rig State Name"]).set_index(depth_col)
    out.index.name = f"Depth [{unit}]"
    return out


_CSV_SPECIAL = re.compile(r'[,"\r\n]')


def _plain_strings(values: list) -> bool:
    """Every value a string the CSV writes as it is: not empty, not ``nan``, with no
    separator, quote or line break."""
    if not all(type(v) is str for v in values):
        return False
    distinct = set(values)
    return not ({"", "nan"} & distinct or _CSV_SPECIAL.search("\x00".join(distinct)))


def _cells(values, how: str, a: int, b: int, float_format: str) -> list:
    """Rows ``[a, b)`` of a column as the row format takes them: floats and integers as
    Python numbers, a float column with NaN as its text (NaN empty), strings as they are."""
    part = values[a:b]
    if how == "list":
        return part
    if how == "nan":
        return [float_format % x if x == x else "" for x in part.tolist()]
    return part.tolist()


def _check_block_rows(block_rows) -> None:
    """The rows a writer formats at a time: a whole number, 1 or more."""
    if not (isinstance(block_rows, int) and block_rows >= 1):
        raise ValueError(
            f"block_rows must be a whole number of rows, 1 or more; got {block_rows!r}"
        )


def write_csv(
    frame: pd.DataFrame, path, float_format: str = "%.6g", block_rows: int = 20_000
) -> Path:
    """Write ``frame`` to ``path`` as ``frame.to_csv(path, index=False,
    float_format=float_format)`` writes it, a whole row at a time.

    pandas formats a float column one value at a time in Python (about 1.5 s a million
    values); one ``%`` of a row's format string formats its values in one call, four times
    faster, and gives the same text: NaN as an empty field, ``inf`` as ``inf``, integers and
    strings as they are, pandas' line terminator (``os.linesep``). A frame this does not
    cover -- a column of another type, a string that is empty, ``nan`` or holds a separator,
    a quote or a line break, or such a column name -- is written by pandas itself.

    Parameters
    ----------
    frame : pandas.DataFrame
    path : str or Path
    float_format : str
        The ``%`` format of the float columns.
    block_rows : int
        Rows formatted and written at a time (at least 1): a long log's text and its
        values as Python objects are never all in memory at once.
    """
    path = Path(path)
    _check_block_rows(block_rows)
    # each column's format, and its values with how they become cells (_cells): the rows
    # are made a block at a time, so that a whole log's text and its values as Python
    # objects are never in memory at once (the default well's log: 270 MB more at the peak)
    specs, sources = [], []
    for name in frame.columns:
        col = frame[name]
        if _CSV_SPECIAL.search(str(name)):
            break
        if col.dtype.kind == "f":
            values = col.to_numpy(dtype=float)
            nan = bool(np.isnan(values).any())  # a NaN is an empty field (pandas' na_rep)
            specs.append("%s" if nan else float_format)
            sources.append((values, "nan" if nan else "array"))
        elif col.dtype.kind in "iu":
            specs.append("%d")
            sources.append((col.to_numpy(), "array"))
        elif pd.api.types.is_string_dtype(col.dtype) and _plain_strings(values := col.tolist()):
            specs.append("%s")
            sources.append((values, "list"))
        else:
            break
    else:
        if not specs:  # no columns at all: pandas writes its own
            frame.to_csv(path, index=False, float_format=float_format)
            return path
        fmt = ",".join(specs)
        sep = os.linesep
        header = ",".join(str(c) for c in frame.columns)
        with path.open("w", newline="") as fh:
            fh.write(header + sep)
            for a in range(0, len(frame), block_rows):
                columns = [_cells(v, how, a, a + block_rows, float_format) for v, how in sources]
                fh.write(sep.join([fmt % row for row in zip(*columns, strict=True)]) + sep)
        return path
    frame.to_csv(path, index=False, float_format=float_format)
    return path


#: A numeric format :func:`write_las` formats rows with: ``%.Ng`` and the like, no flags.
_LAS_FLOAT_FORMAT = re.compile(r"%\.\d+[eEfFgG]")


def write_las(las, path, fmt: str = "%.6g", block_rows: int = 20_000) -> Path:
    """Write the LAS file ``las`` to ``path`` as ``las.write(fh, version=2.0, fmt=fmt)``
    writes it, its data section a whole row at a time.

    lasio formats the data section one value at a time in Python: 1.6 s for the ``short``
    well's log (29,552 rows of 27 curves), about 11 s for the default well's. Here the header
    sections are lasio's own, written from the file with its first two rows and the stop it
    computes from the whole index (the start and step come from those two rows, as lasio
    takes them); each data row is one ``%`` of a row's format string, lasio's columns: a
    space, then each value right-aligned in lasio's field width, NaN as the file's null
    value. The same bytes (tested against lasio on a run's log and on NaN, inf, -0, large
    and small exponents). A file this does not cover -- wrapped, under two rows, a curve
    that is not float, a format with flags or a width, a null value that ``fmt`` does not
    print as lasio does -- is written by lasio itself.

    Parameters
    ----------
    las : lasio.LASFile
        Its header and curves; lasio sets its STRT, STOP and STEP as it writes.
    path : str or Path
    fmt : str
        The ``%`` format of the data [-].
    block_rows : int
        Rows formatted and written at a time (at least 1).
    """
    path = Path(path)
    _check_block_rows(block_rows)
    curves = list(las.curves)
    nrows = len(curves[0].data) if curves else 0
    null = las.well["NULL"].value if "NULL" in las.well else None
    fast = (
        nrows >= 2
        and str(las.version["WRAP"].value).upper() != "YES"
        and all(np.asarray(c.data).dtype.kind == "f" for c in curves)
        and _LAS_FLOAT_FORMAT.fullmatch(fmt) is not None
        and isinstance(null, int | float)
        and (np.isnan(null) or fmt % null == str(null))
    )
    if not fast:
        with path.open("w") as fh:
            las.write(fh, version=2.0, fmt=fmt)
        return path
    # lasio's field width: 10, or wider until its format of pi fits with a character to spare
    width = 10
    while len(fmt % np.pi) > width - 1:
        width += 1
    row_fmt = f" %{width}{fmt[1:]}" * len(curves)
    data = [np.asarray(c.data, dtype=float) for c in curves]
    stop = f"{data[0][-1]:.5f}"  # lasio's STOP from the whole index (update_start_stop_step)
    head = io.StringIO()
    try:
        for c, d in zip(curves, data, strict=True):
            c.data = d[:2]
        las.write(head, version=2.0, fmt=fmt, STOP=stop)
    finally:
        for c, d in zip(curves, data, strict=True):
            c.data = d
    text = head.getvalue()
    start = text.index("\n~A") + 1
    text = text[: text.index("\n", start) + 1]  # up to the data section's own line
    with path.open("w") as fh:
        fh.write(text)
        for a in range(0, nrows, block_rows):
            block = np.column_stack([d[a : a + block_rows] for d in data])
            block[np.isnan(block)] = null
            fh.write("".join([row_fmt % row + "\n" for row in map(tuple, block.tolist())]))
    return path


def _las_curves(las, frame, skip):
    for col in frame.columns:
        if col in skip:
            continue
        name, unit = col.rsplit(" [", 1)
        mnem = name.upper().replace(" ", "_").replace("-", "_")
        las.append_curve(mnem, frame[col].to_numpy(dtype=float), unit=unit.rstrip("]"), descr=name)


def _las_header(las, store, run_id):
    info = store.run(run_id)
    las.well["WELL"].value = info["scenario"]
    las.well["DATE"].value = info["started_utc"]
    las.well["COMP"].value = "drillsim simulated run"
    codes = ", ".join(f"{k} {v}" for k, v in RIG_STATES.items())
    las.other = f"Rig state codes: {codes}"


def export_log(
    store, run_id: int, fmt: str, path, unit_set: str = "default", names: str = "export"
) -> Path:
    """Write the log to ``path`` as ``csv``, ``parquet``, ``las`` (time-indexed) or
    ``las-depth`` (indexed by hole depth), in a unit set of :data:`UNIT_SETS`, its columns
    named by the channel table or by WITS0 mnemonics (:data:`NAMES`)."""
    path = Path(path)
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}; got {fmt!r}")
    if fmt == "las-depth":
        import lasio

        frame = depth_frame(store, run_id, unit_set, names=names)
        las = lasio.LASFile()
        _las_header(las, store, run_id)
        unit = frame.index.name.rsplit(" [", 1)[1].rstrip("]")
        las.append_curve("DEPT", frame.index.to_numpy(dtype=float), unit=unit, descr="hole depth")
        _las_curves(las, frame.drop(columns=["Time [UTC]"]), skip=())
        return write_las(las, path, fmt="%.6g")
    df = log_frame(store, run_id, unit_set, names)
    if fmt == "csv":
        # the frame is this call's own: its clock column replaced by text in place (a copy of
        # the default well's log for one column was 64 MB at the run's memory peak)
        df["Time [UTC]"] = df["Time [UTC]"].dt.strftime("%Y-%m-%dT%H:%M:%S.%f").str[:-3] + "Z"
        write_csv(df, path, float_format="%.6g")
    elif fmt == "parquet":
        df.to_parquet(path, index=False)
    else:
        import lasio

        las = lasio.LASFile()
        _las_header(las, store, run_id)
        las.append_curve(
            "TIME",
            df["Elapsed [s]"].to_numpy(),
            unit="s",
            descr="elapsed time since the start of the run",
        )
        _las_curves(las, df, skip=("Time [UTC]", "Elapsed [s]", "Rig State Name"))
        write_las(las, path, fmt="%.6g")
    return path


def definitive_survey(store, run_id: int, plan_above=None):
    """The accepted survey stations, computed by minimum curvature and extrapolated to the bit.

    Above the run's first station (the hole drilled before it, to the casing shoe) the
    stations are the plan's, which the run starts from. Returns a DataFrame with MD, Inc,
    Azi, TVD, N, E, DLS per station (units in the column names), the last row the bit:
    projected straight from the last station along its direction (the tool's own projection
    is the subject of directional control).
    """
    if plan_above is None:
        import yaml

        from drillsim.scenario import assemble

        sc = yaml.safe_load(store.run(run_id)["scenario_yaml"])
        plan_above = assemble(sc).plan.survey  # the hole above the shoe is the plan's
    rows = [r for r in store.surveys(run_id) if r[4]]
    log = store.log(run_id)
    bit_md = float(log["hole_depth [m]"].max()) if len(log) else 0.0
    md = [0.0] + [r[1] for r in rows]
    inc = [0.0] + [r[2] for r in rows]
    azi = [0.0] + [r[3] for r in rows]
    if plan_above is not None:
        first = rows[0][1] if rows else bit_md
        keep = plan_above.md < first - 1.0
        md = list(plan_above.md[keep]) + md[1:]
        inc = list(plan_above.inc[keep]) + inc[1:]
        azi = list(plan_above.azi[keep]) + azi[1:]
    if bit_md > md[-1] + 0.01:
        md.append(bit_md)
        inc.append(inc[-1])
        azi.append(azi[-1])
    sv = minimum_curvature(np.array(md), np.array(inc), np.array(azi))
    return pd.DataFrame(
        {
            "MD [m]": sv.md,
            "Inc [deg]": sv.inc,
            "Azi [deg]": sv.azi,
            "TVD [m]": sv.tvd,
            "N [m]": sv.north,
            "E [m]": sv.east,
            "DLS [deg/30m]": sv.dls,
            "Station": ["survey"] * (len(sv) - 1) + ["bit (projected)"],
        }
    )
