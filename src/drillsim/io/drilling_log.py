"""Real drilling logs in: CSV, LAS 2.0 and WITSML 1.4.1.1, time- or depth-indexed.

:func:`read_drilling_log` turns a rig's or a mud logger's file into drillsim's channels
(:data:`drillsim.interface.CHANNELS`, plus the mud density in), in SI (rotary speed in rev/min),
through the one units layer (:mod:`drillsim.units`).

Channels are found by their mnemonics, compared upper-case with everything but letters and
digits removed (``Bit Depth``, ``BIT_DEPTH`` and ``bitdepth`` are one name):

- drillsim's own channel and export names (``hookload``, ``Hookload``, ``HOOKLOAD``), so the
  CSV and LAS files :func:`drillsim.io.exports.export_log` writes read back unchanged;
- the WITS level 0 mnemonics of :mod:`drillsim.io.wits` (``HKLA``, ``TQA``, ``SPPA`` ...);
- the Volve real-time export's (``BITDEP``, ``HKLD_AVG``, ``TORQUE_AVG``, ``SURF_RPM``,
  ``WOB_AVG``, ``FLOWIN``, ``MWIN`` ...) and the Volve drilling CSVs' (``md``, ``wob``,
  ``torque``, ``block_pos``);
- aliases common in service-company exports (:data:`ALIASES`).

An explicit ``mapping`` (source column -> channel) overrides the table. A mapped channel whose
unit is missing or unknown is an error that names the column and the unit; columns that map
to nothing are kept, untouched, in :attr:`DrillingLog.other`.

Nothing is interpolated. A gap in the index (a step over ``gap_factor`` times the median step),
a sample with a channel missing, and a fill-duplicate (a row whose every mapped channel
equals the previous row's, the mark of forward-filling or resampling) are flagged in
:attr:`DrillingLog.flags`; :meth:`DrillingLog.distinct` drops the duplicates.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from drillsim import units
from drillsim._text import decimal_point, read_text, sniff_delimiter
from drillsim.interface import CHANNELS

__all__ = ["ALIASES", "LOG_CHANNELS", "DrillingLog", "LogError", "read_drilling_log"]


class LogError(ValueError):
    """A drilling log that cannot be read as asked: the message names the file, the column
    and the value."""


#: The channels a log can fill: (name, SI unit, kind of quantity) -- the sensor readings of
#: the channel table, the truths a log may carry, and the mud density pumped in.
LOG_CHANNELS: dict[str, tuple[str, str]] = {
    **{c.name: (c.unit, c.kind) for c in CHANNELS if c.source != "controller"},
    "mud_density_in": ("kg/m3", "density"),
}

#: Mnemonics of other tools and companies, by channel (compared without case or punctuation).
ALIASES: dict[str, tuple[str, ...]] = {
    "bit_depth": ("BITDEP", "BDEP", "DBTM", "BDTI", "DEPTBITM", "BITMD", "BITDEPTH_MD"),
    "hole_depth": ("DMEA", "HDTH", "HOLEDEPTH", "DEPTMEAS", "TDEP", "HOLE_MD", "MD"),
    "block_position": ("BPOS", "BLKPOS", "BLOCKPOS", "BLOCK_POS", "HKHT", "BLKH"),
    "hookload": ("HKLA", "HKLD", "HKLD_AVG", "HKL", "HKLX", "HOOK_LOAD", "HKLDAV"),
    "surface_torque": ("TQA", "STOR", "TQ", "TORQ", "TRQ", "TORQUE", "TORQUE_AVG", "TQ_AVG"),
    "surface_rpm": ("RPMA", "RPM", "SRPM", "TRPM", "SURF_RPM", "RPM_AVG", "ROTSPD", "TDRPM"),
    "spp": ("SPPA", "SPP", "STPPRES", "SPPA_AVG", "SPP_AVG", "STANDPIPE"),
    "flow_in": ("TFLO", "MFIA", "FLOWIN", "FLOW_IN", "MFI", "FLOW", "FLOWIN_AVG"),
    "flow_out": ("MFOA", "FLOWOUT", "FLOW_OUT", "MFO"),
    "rop": ("ROPA", "ROP", "ROP_AVG", "ROPI", "ROP5"),
    "wob_surface": ("WOBA", "WOB", "SWOB", "WOB_AVG", "WOBAVG"),
    "mud_density_in": ("MDIA", "MWIN", "MUD_DENSITY_IN", "MDI", "MW", "MUDWEIGHT", "DENSITY_IN"),
    "rig_state": ("RIGSTATE", "RIG_STATE"),
}

#: The channels a rig measures: a fill-duplicate repeats all of them.
_MEASURED = {c.name for c in CHANNELS if c.source == "reading"} | {"mud_density_in"}

_TIME_NAMES = ("ELAPSED", "TIME", "ETIM", "TIMES", "ELAPSEDTIME")
_STAMP_NAMES = ("TIMEUTC", "TIME", "DATETIME", "TIMESTAMP", "DATE")
_DEPTH_INDEX = ("DEPT", "DEPTH", "MD", "DMEA", "HOLEDEPTH")


def _key(name: str) -> str:
    return re.sub(r"[^A-Z0-9]", "", str(name).upper())


@lru_cache(maxsize=1)
def _table() -> dict[str, str]:
    """Normalised mnemonic -> channel (built once)."""
    from drillsim.io.wits import mnemonic

    out: dict[str, str] = {}
    for c in CHANNELS:
        if c.name not in LOG_CHANNELS:
            continue
        for n in (c.name, c.export_name, mnemonic(c.name)):
            if n:
                out.setdefault(_key(n), c.name)
    for ch, names in ALIASES.items():
        for n in names:
            out.setdefault(_key(n), ch)
    out.setdefault(_key("Mud Density In"), "mud_density_in")
    return out


_HEADER_UNIT = re.compile(r"^\s*(.*?)\s*[\[(]\s*(.*?)\s*[\])]\s*$")
_PAREN = re.compile(r"\s*\(.*\)\s*$")


def _split_header(name: str) -> tuple[str, str | None]:
    """``"Hookload [kN]"`` -> ("Hookload", "kN"); a name without a unit -> (name, None)."""
    m = _HEADER_UNIT.match(name)
    if m and m.group(1):
        return m.group(1), m.group(2)
    return name.strip(), None


def _clean_unit(unit: str | None) -> str | None:
    """A log's unit text for the units layer: a trailing remark in parentheses is dropped
    (``"kkgf (tonne-force)"`` -> ``"kkgf"``), ``"-"``, ``"none"`` and ``""`` are dimensionless."""
    if unit is None:
        return None
    text = _PAREN.sub("", str(unit)).strip()
    if text.lower() in ("-", "none", "unitless", "dimensionless", "", "euc", "1"):
        return ""
    return text


@dataclass
class DrillingLog:
    """A drilling log in drillsim's channels.

    Attributes
    ----------
    data : pandas.DataFrame
        One column per channel found, named as the run store names them (``"hookload [N]"``,
        ``"surface_rpm [rpm]"``), SI except rev/min; indexed by ``"time [s]"`` (seconds since
        the first sample) or ``"depth [m]"`` (measured depth), in the file's order.
    index : {"time", "depth"}
    start : pandas.Timestamp or None
        UTC time of the first sample, when the file gives timestamps.
    flags : pandas.DataFrame
        Same index: ``gap`` (a gap in the index comes before this sample), ``repeat`` (every
        channel equals the previous sample's: a fill-duplicate), ``missing`` (how many
        channels are missing in this sample).
    sources : dict
        Channel -> (source column, source unit).
    other : pandas.DataFrame
        The columns that map to no channel, as read.
    ignored : dict
        Source column -> why it was not used (a second column for a channel already found).
    path : str
    """

    data: pd.DataFrame
    index: str
    start: pd.Timestamp | None = None
    flags: pd.DataFrame = field(default_factory=pd.DataFrame)
    sources: dict = field(default_factory=dict)
    other: pd.DataFrame = field(default_factory=pd.DataFrame)
    ignored: dict = field(default_factory=dict)
    path: str = ""

    @property
    def channels(self) -> list[str]:
        """The channels found."""
        return [c.rsplit(" [", 1)[0] for c in self.data.columns]

    def has(self, channel: str) -> bool:
        """True if the log has the channel."""
        return channel in self.channels

    def values(self, channel: str) -> np.ndarray:
        """A channel's values [SI]; raises :class:`LogError` naming it if the log has none."""
        for col in self.data.columns:
            if col.rsplit(" [", 1)[0] == channel:
                return self.data[col].to_numpy(dtype=float)
        raise LogError(
            f"{self.path or 'log'}: no {channel!r} channel (found: {', '.join(self.channels)}); "
            "map a column to it with mapping={'COLUMN': " + repr(channel) + "}"
        )

    @property
    def position(self) -> np.ndarray:
        """The index as numbers: seconds or metres."""
        return self.data.index.to_numpy(dtype=float)

    def distinct(self) -> DrillingLog:
        """The log without its fill-duplicates (rows flagged ``repeat``)."""
        keep = ~self.flags["repeat"].to_numpy()
        return DrillingLog(
            self.data[keep],
            self.index,
            self.start,
            self.flags[keep],
            self.sources,
            self.other[keep] if len(self.other) else self.other,
            self.ignored,
            self.path,
        )


def _flags(index: np.ndarray, data: pd.DataFrame, gap_factor: float) -> pd.DataFrame:
    n = len(index)
    gap = np.zeros(n, dtype=bool)
    if n > 2:
        step = np.diff(index)
        pos = step[step > 0]
        if pos.size:
            med = float(np.median(pos))
            gap[1:] = step > gap_factor * med
    vals = data.to_numpy(dtype=float)
    same = np.zeros(n, dtype=bool)
    # a fill-duplicate repeats the measured channels (a derived one such as TVD may not)
    measured = [i for i, c in enumerate(data.columns) if c.rsplit(" [", 1)[0] in _MEASURED]
    if n > 1 and measured:
        a, b = vals[1:, measured], vals[:-1, measured]
        eq = (a == b) | (np.isnan(a) & np.isnan(b))
        same[1:] = eq.all(axis=1)
    missing = np.isnan(vals).sum(axis=1) if vals.shape[1] else np.zeros(n, dtype=int)
    return pd.DataFrame({"gap": gap, "repeat": same, "missing": missing}, index=data.index)


def _assemble(
    columns: list[tuple[str, str | None, np.ndarray]],
    *,
    path: str,
    index: str | None,
    mapping: dict | None,
    units_map: dict | None,
    gap_factor: float,
    si_units: bool = False,
    index_column: tuple[str, str] | None = None,
) -> DrillingLog:
    """Build the log from (source name, unit or None, values) columns."""
    table = _table()
    mapping = dict(mapping or {})
    units_map = dict(units_map or {})
    for col, ch in mapping.items():
        if ch not in LOG_CHANNELS and ch not in ("time", "depth", "timestamp"):
            raise LogError(
                f"{path}: mapping[{col!r}] = {ch!r} is not a log channel; "
                f"allowed: {', '.join(sorted(LOG_CHANNELS))}, or 'time', 'depth', 'timestamp'"
            )
    names = [c[0] for c in columns]
    src = {c[0]: (c[1], c[2]) for c in columns}  # name -> (unit, values)
    for col in list(mapping) + list(units_map):
        if col not in names:
            raise LogError(f"{path}: no column {col!r} (columns: {', '.join(names)})")

    # -- the index -------------------------------------------------------------------------
    role = {c: r for c, r in mapping.items() if r in ("time", "depth", "timestamp")}
    if not role and index_column is not None:  # a LAS file's index is its first curve
        role = {index_column[0]: index_column[1]}
    idx_col = next(iter(role), None)
    kind = role.get(idx_col) if idx_col else None
    if idx_col is None:
        keys = {_key(n): n for n in names}
        first = names[0]
        if index in (None, "time"):
            for k in _TIME_NAMES:
                n = keys.get(k)
                if n is None:
                    continue
                unit = units_map.get(n, src[n][0])
                vals = src[n][1]
                if vals.dtype.kind in "fiu" and unit not in (None, "", "ISO8601"):
                    idx_col, kind = n, "time"
                    break
            if idx_col is None:
                for k in _STAMP_NAMES:
                    n = keys.get(k)
                    if n is not None and src[n][1].dtype.kind == "O":
                        idx_col, kind = n, "timestamp"
                        break
        if idx_col is None and index in (None, "depth"):
            if _key(first) in _DEPTH_INDEX:
                idx_col, kind = first, "depth"
            else:
                for k in _DEPTH_INDEX:
                    if k in keys:
                        idx_col, kind = keys[k], "depth"
                        break
        if idx_col is None:
            raise LogError(
                f"{path}: no index found -- no time column ({', '.join(_TIME_NAMES)}, or UTC "
                f"timestamps) and no depth column ({', '.join(_DEPTH_INDEX)}); name one with "
                "mapping={'COLUMN': 'time'} or {'COLUMN': 'depth'}"
            )
    if index is not None and index not in ("time", "depth"):
        raise LogError(f"index must be 'time' or 'depth'; got {index!r}")
    unit, vals = src[idx_col]
    unit = units_map.get(idx_col, unit)
    start = None
    if kind == "timestamp":
        stamps = pd.to_datetime(pd.Series(vals), utc=True, errors="coerce")
        if stamps.isna().any():
            k = int(np.flatnonzero(stamps.isna().to_numpy())[0])
            raise LogError(f"{path}: column {idx_col!r} row {k + 1}: {vals[k]!r} is not a time")
        start = stamps.iloc[0]
        position = (stamps - start).dt.total_seconds().to_numpy()
        kind = "time"
    else:
        position = _to_si(path, idx_col, vals, unit, "time" if kind == "time" else "length")
    if index is not None and index != kind:
        raise LogError(f"{path}: asked for a {index}-indexed log, but its index is {kind}")

    # -- the channels ----------------------------------------------------------------------
    data: dict[str, np.ndarray] = {}
    sources: dict[str, tuple[str, str]] = {}
    ignored: dict[str, str] = {}
    other: dict[str, np.ndarray] = {}
    for name, col_unit, values in columns:
        if name == idx_col:
            continue
        ch = mapping.get(name)
        if ch is None:
            ch = table.get(_key(name))
        if ch is None or ch in ("time", "depth", "timestamp"):
            other[name] = values
            continue
        if ch in data:
            ignored[name] = f"a second column for {ch} (kept {sources[ch][0]!r})"
            continue
        u = units_map.get(name, col_unit)
        si_unit, qkind = LOG_CHANNELS[ch]
        if u is None:
            if si_units:
                u = si_unit
            else:
                raise LogError(
                    f"{path}: column {name!r} ({ch}) has no unit; give it in the file (a units "
                    f"row, or '{name} [unit]') or with units={{{name!r}: '...'}}"
                )
        data[f"{ch} [{si_unit}]"] = _to_si(path, name, values, u, qkind)
        sources[ch] = (name, u)
    label = "time [s]" if kind == "time" else "depth [m]"
    frame = pd.DataFrame(data, index=pd.Index(position, name=label))
    if not data:
        raise LogError(
            f"{path}: no column maps to a drillsim channel (columns: {', '.join(names)}); "
            "name them with mapping={'COLUMN': 'hookload', ...}"
        )
    bad = ~np.isfinite(position)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise LogError(f"{path}: index column {idx_col!r} row {k + 1} is not a number")
    return DrillingLog(
        frame,
        kind,
        start,
        _flags(position, frame, gap_factor),
        sources,
        pd.DataFrame(other, index=frame.index),
        ignored,
        path,
    )


def _to_si(path, name, values, unit, kind) -> np.ndarray:
    values = np.asarray(values)
    if values.dtype.kind not in "fiu":
        nums = pd.to_numeric(pd.Series(values), errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(np.isnan(nums) & pd.notna(pd.Series(values)).to_numpy())
        if bad.size:
            k = int(bad[0])
            raise LogError(f"{path}: column {name!r} row {k + 1}: {values[k]!r} is not a number")
        values = nums
    # an infinite reading is no reading: missing (NaN, counted in the flags), never a number
    values = np.where(np.isinf(values), np.nan, values.astype(float))
    u = _clean_unit(unit)
    if u is None:
        raise LogError(f"{path}: column {name!r} has no unit")
    if kind == "dimensionless":
        if u != "":
            raise LogError(f"{path}: column {name!r}: unit {unit!r} for a dimensionless channel")
        return values
    try:
        out = units.to_si(values, u, kind)
    except (units.UnitError, ValueError) as exc:
        raise LogError(
            f"{path}: column {name!r}: unknown unit {unit!r} for a {kind.replace('_', ' ')} "
            f"({exc}); give the right one with units={{{name!r}: '...'}}"
        ) from None
    return np.asarray(out, dtype=float)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_csv(path: Path, text: str):
    sep = sniff_delimiter(next((line for line in text.splitlines() if line.strip()), ""))
    rows = list(csv.reader(io.StringIO(text), delimiter=sep))
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if sep != "," and rows:
        # with another separator, the comma in a number is its decimal mark
        rows = [rows[0]] + [[decimal_point(c) for c in r] for r in rows[1:]]
    if len(rows) < 2:
        raise LogError(f"{path}: a CSV log needs a header row and at least one data row")
    header = rows[0]
    width = len(header)
    second = rows[1]
    # a units row: the second line has text where the data below it have numbers
    units_row = None
    if len(second) == width and len(rows) > 2:
        third = rows[2]
        texty = [
            c.strip() != "" and not _is_number(c) and _is_number(third[i]) if i < len(third) else 0
            for i, c in enumerate(second)
        ]
        if sum(texty) >= max(1, (width - 1) // 2):
            units_row = second
    body = rows[2:] if units_row is not None else rows[1:]
    for k, r in enumerate(body):
        if len(r) != width:
            line = k + (3 if units_row is not None else 2)
            raise LogError(f"{path}: line {line} has {len(r)} fields, the header {width}")
    cols = []
    for i, h in enumerate(header):
        name, unit = _split_header(h)
        if units_row is not None and units_row[i].strip():
            unit = units_row[i].strip()
        raw = [r[i].strip() for r in body]
        nums = pd.to_numeric(pd.Series(raw), errors="coerce")  # an empty field is NaN
        if nums.notna().sum() == sum(1 for x in raw if x != ""):
            vals = nums.to_numpy(dtype=float)
        else:
            vals = np.array(raw, dtype=object)
        cols.append((name, unit, vals))
    return cols


def _read_las(path: Path):
    import lasio

    try:
        las = lasio.read(str(path), ignore_header_errors=False)
    except Exception as exc:  # lasio raises many kinds on a malformed file
        raise LogError(f"{path}: not a readable LAS file ({type(exc).__name__}: {exc})") from None
    if not las.curves:
        raise LogError(f"{path}: the LAS file has no curves")
    first = las.curves[0]
    try:
        is_time = first.unit.strip() != "" and units.convert(1.0, _clean_unit(first.unit), "s") > 0
    except (units.UnitError, ValueError):
        is_time = False
    cols = []
    for c in las.curves:
        # the mnemonic, or the description where only that names a channel
        known = _table()
        name = (
            c.descr
            if _key(c.mnemonic) not in known and _key(c.descr or "") in known
            else c.mnemonic
        )
        cols.append((name, c.unit, np.asarray(c.data, dtype=float)))
    return cols, (cols[0][0], "time" if is_time else "depth")


def _read_witsml(paths: list[Path]):
    from drillsim.io.witsml import read_witsml_log

    try:
        frame = read_witsml_log([str(p) for p in paths])
    except Exception as exc:
        raise LogError(f"{paths[0]}: not a readable WITSML log ({exc})") from None
    cols = [("TIME", None, np.array([t.isoformat() for t in frame.index], dtype=object))]
    for col in frame.columns:
        name, unit = _split_header(col)
        cols.append((name, unit, frame[col].to_numpy()))
    return cols


def read_drilling_log(
    path,
    *,
    format: str | None = None,
    index: str | None = None,
    mapping: dict | None = None,
    units: dict | None = None,
    gap_factor: float = 3.0,
) -> DrillingLog:
    """Read a drilling log into drillsim's channels.

    Parameters
    ----------
    path : str or Path or list
        A ``.csv``, ``.las`` or WITSML ``.xml`` file (several WITSML chunks of one log: a list
        of files, or a folder of them). A CSV is separated by commas, semicolons or tabs (the
        header's most common); with semicolons or tabs a number's comma is its decimal mark
        (``1000,5``), as a spreadsheet in such a locale writes it. UTF-8, or UTF-16 with a
        byte-order mark; Latin-1 where neither reads.
    format : {"csv", "las", "witsml"}, optional
        The file's format; by its suffix if not given.
    index : {"time", "depth"}, optional
        The index expected; found from the columns if not given (a time or UTC timestamp
        column, else a depth column: ``DEPT``, ``MD`` ...).
    mapping : dict, optional
        Source column -> channel name of :data:`LOG_CHANNELS` (or ``"time"``, ``"depth"``,
        ``"timestamp"`` for the index), over the mnemonic table.
    units : dict, optional
        Source column -> unit, over the file's (or where it gives none).
    gap_factor : float
        A step of the index more than this many times its median is flagged as a gap [-].

    Returns
    -------
    DrillingLog

    Raises
    ------
    LogError
        The file cannot be read, has no index, a mapped channel has no unit or one the units
        layer does not know (the message names the column and the unit), or a value is not a
        number.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "log.csv"
    >>> _ = p.write_text("DEPT,HKLD,WOB\\nm,kN,klbf\\n1000,800,20\\n1001,801,22\\n")
    >>> log = read_drilling_log(p)
    >>> log.index, log.channels, round(log.values("wob_surface")[0])
    ('depth', ['hookload', 'wob_surface'], 88964)
    """
    if not (isinstance(gap_factor, (int, float)) and gap_factor > 1.0):
        raise LogError(f"gap_factor must be a number > 1; got {gap_factor!r}")
    if isinstance(path, (list, tuple)):
        paths = [Path(p) for p in path]
    else:
        p = Path(path)
        paths = sorted(p.glob("*.xml")) if p.is_dir() else [p]
    if not paths:
        raise LogError(f"{path}: no files")
    for p in paths:
        if not p.is_file():
            raise LogError(f"{p}: no such file")
    first = paths[0]
    fmt = format or {".csv": "csv", ".txt": "csv", ".las": "las", ".xml": "witsml"}.get(
        first.suffix.lower()
    )
    if fmt not in ("csv", "las", "witsml"):
        raise LogError(
            f"{first}: format must be 'csv', 'las' or 'witsml' (from the suffix .csv, .las, "
            f".xml); got {format or first.suffix!r}"
        )
    if fmt == "csv":
        # UTF-8 or UTF-16 as the byte-order mark says; older rig software writes Latin-1
        try:
            text = read_text(first, fallback="latin-1")
        except UnicodeDecodeError as exc:  # a mark, and bytes the mark's codec cannot read
            raise LogError(f"{first}: cannot be read as text: {exc}") from None
        cols = _read_csv(first, text)
    index_column = None
    if fmt == "las":
        cols, index_column = _read_las(first)
    elif fmt == "witsml":
        cols = _read_witsml(paths)
    return _assemble(
        cols,
        path=str(first),
        index=index,
        mapping=mapping,
        units_map=units,
        gap_factor=gap_factor,
        si_units=fmt == "witsml",
        index_column=index_column,
    )
