"""Survey readers for delimited text files (CSV and the like)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from drillsim import units
from drillsim._text import decimal_point, read_text, sniff_delimiter
from drillsim.trajectory.survey import Survey, minimum_curvature

__all__ = ["read_survey_csv"]

_ROLES = {
    "md": ("md", "measured depth", "measured_depth", "depth", "dmea", "mdepth"),
    "inc": ("inc", "incl", "inclination", "dev", "deviation"),
    "azi": ("azi", "az", "azimuth", "azim", "direction"),
    "tvd": ("tvd", "true vertical depth"),
    "north": ("north", "n", "ns", "dispns", "northing", "+n/-s", "n/s"),
    "east": ("east", "e", "ew", "dispew", "easting", "+e/-w", "e/w"),
    "dls": ("dls", "dogleg severity", "dogleg"),
}
_KIND = {
    "md": "length",
    "tvd": "length",
    "north": "length",
    "east": "length",
    "inc": "angle",
    "azi": "angle",
    "dls": "dls",
}
_BRACKET = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*)\s*[\])]\s*$")
_SUFFIX_UNITS = ("m", "ft", "deg", "rad", "usft")


def _split_header(name: str) -> tuple[str, str | None, str]:
    """(role key, unit or None, qualifier) from a column header such as ``MD [ft]``."""
    text = name.strip()
    unit = None
    m = _BRACKET.match(text)
    if m:
        text, unit = m.group(1), m.group(2)
    parts = re.split(r"[_\s]+", text.lower())
    qualifier = ""
    # "TVD_m_published" -> base "tvd", unit "m", qualifier "published"
    base = [parts[0]]
    for p in parts[1:]:
        if unit is None and p in _SUFFIX_UNITS:
            unit = p
        elif unit is None:
            base.append(p)
        else:
            qualifier = p
    return " ".join(base), unit, qualifier


def _role_of(base: str) -> str | None:
    for role, names in _ROLES.items():
        if base in names:
            return role
    return None


def read_survey_csv(
    path,
    *,
    md_unit: str | None = None,
    angle_unit: str | None = None,
    delimiter: str | None = None,
    tvd0: float | None = None,
    north0: float | None = None,
    east0: float | None = None,
    name: str | None = None,
) -> Survey:
    """Read a survey (md, inc, azi) from a delimited text file and compute it.

    Column roles are found from the header, case-insensitively: ``md`` / ``measured depth``,
    ``inc`` / ``incl`` / ``inclination``, ``azi`` / ``azimuth``; optional ``tvd``, ``north``,
    ``east``, ``dls`` are kept as the file's own positions in ``Survey.reference`` (SI). Units
    come from the header (``MD [ft]``, ``Inc (deg)``, ``MD_m``) or from ``md_unit`` /
    ``angle_unit``; without either, metres and degrees are assumed.

    Parameters
    ----------
    path : str or Path
        The file.
    md_unit : str, optional
        Unit of all depth columns (overrides the header).
    angle_unit : str, optional
        Unit of the inclination and azimuth columns (overrides the header).
    delimiter : str, optional
        Field separator; sniffed from the header line if not given (comma, semicolon, tab,
        whitespace). With any but the comma, a number's comma is its decimal mark
        (``500,5``), as a spreadsheet in such a locale writes it.
    tvd0, north0, east0 : float, optional
        Tie-in position [m]; by default the file's first tvd/north/east if present, else 0.
    name : str, optional
        Label; the file name by default.

    Returns
    -------
    Survey
        Computed by :func:`drillsim.trajectory.minimum_curvature` from md, inc, azi.

    Raises
    ------
    ValueError
        If a required column is missing, a value is not a number, a unit is unknown, or the
        file is not text (UTF-8, or UTF-16 with a byte-order mark).
    """
    path = Path(path)
    try:
        text = read_text(path)  # UTF-8, or UTF-16 as its byte-order mark says
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"{path}: cannot be read as text: {exc}; save it as UTF-8 (or UTF-16 with a BOM)"
        ) from None
    lines = [
        ln
        for ln in text.splitlines(keepends=True)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(f"{path}: no header line")
    header = lines[0]
    if delimiter is None:
        delimiter = sniff_delimiter(header, None)  # None: fields between blanks
    cols = [c.strip() for c in (header.split(delimiter) if delimiter else header.split())]
    found: dict[str, tuple[int, str | None]] = {}
    for j, col in enumerate(cols):
        base, unit, _ = _split_header(col)
        role = _role_of(base)
        if role is not None and role not in found:
            found[role] = (j, unit)
    missing = [r for r in ("md", "inc", "azi") if r not in found]
    if missing:
        raise ValueError(f"{path}: no column for {', '.join(missing)} in header {cols}")
    body = lines[1:]
    if delimiter != ",":
        # separated by semicolons, tabs or blanks: a number's comma is its decimal mark, as a
        # spreadsheet in a locale whose decimal mark is the comma writes it
        body = [
            (delimiter or " ").join(decimal_point(c) for c in ln.split(delimiter)) for ln in body
        ]
    first = body[0].split(delimiter) if body and delimiter else (body[0].split() if body else [])

    def _numeric(text):
        try:
            float(text)
        except ValueError:
            return False
        return True

    # a units row under the header ("m,deg,deg (true north),...") gives the columns' units
    if first and not any(_numeric(first[j]) for j, _ in found.values() if j < len(first)):
        for role, (j, unit) in list(found.items()):
            if unit is None and j < len(first) and first[j].strip():
                found[role] = (j, re.sub(r"\s*\(.*\)\s*$", "", first[j].strip()))
        body = body[1:]
        offset = 3
    else:
        offset = 2
    used = sorted(j for j, _ in found.values())
    rows = []
    for lineno, line in enumerate(body, start=offset):
        fields = line.split(delimiter) if delimiter else line.split()
        try:
            rows.append(
                [
                    (float(fields[j]) if fields[j].strip() else np.nan)
                    if j in used and j < len(fields)
                    else np.nan
                    for j in range(len(fields))
                ]
            )
        except ValueError:
            raise ValueError(f"{path}:{lineno}: not a number in {line.strip()!r}") from None
    width = len(cols)
    data = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        data[i, : min(width, len(r))] = r[:width]
    values = {}
    for role, (j, unit) in found.items():
        kind = _KIND[role]
        if kind == "length" and md_unit is not None:
            unit = md_unit
        if kind == "angle" and angle_unit is not None:
            unit = angle_unit
        unit = unit or units.KINDS[kind]
        try:
            values[role] = units.to_si(data[:, j], unit, kind)
        except units.UnitError as exc:
            raise ValueError(f"{path}: column {cols[j]!r}: {exc}") from None
    for role in ("md", "inc", "azi"):
        if np.isnan(values[role]).any():
            row = int(np.flatnonzero(np.isnan(values[role]))[0]) + 2
            raise ValueError(f"{path}:{row}: missing {role} value")
    ref = {k: v for k, v in values.items() if k in ("tvd", "north", "east", "dls")}

    def _start(key, given):
        if given is not None:
            return float(given)
        if key in ref and np.isfinite(ref[key][0]):
            return float(ref[key][0])
        return 0.0

    survey = minimum_curvature(
        values["md"],
        values["inc"],
        values["azi"],
        _start("tvd", tvd0),
        _start("north", north0),
        _start("east", east0),
        name=name or path.stem,
    )
    survey.reference.update(ref)
    return survey
