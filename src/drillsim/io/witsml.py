"""WITSML 1.4.1.1 readers (trajectory objects; logs follow the same pattern)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from drillsim import units
from drillsim.trajectory.survey import Survey, minimum_curvature

__all__ = ["read_witsml_log", "read_witsml_trajectory"]

_NS = "{http://www.witsml.org/schemas/1series}"


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _measure(station: ET.Element, tag: str, kind: str) -> float:
    el = None
    for child in station:
        if _local(child.tag) == tag:
            el = child
            break
    if el is None or el.text is None or not el.text.strip():
        return float("nan")
    uom = el.get("uom") or units.KINDS[kind]
    if kind == "dls" and uom in ("rad/m", "dega/m", "deg/m"):
        per_m = units.convert(float(el.text), uom.replace("dega", "deg").split("/")[0], "deg")
        return per_m * 30.0
    return float(units.to_si(float(el.text), uom, kind))


def read_witsml_trajectory(path, *, index: int = 0) -> Survey:
    """Read a WITSML 1.4.1.1 ``trajectory`` object and compute it by minimum curvature.

    The survey is computed from each station's ``md``, ``incl`` and ``azi`` (units from their
    ``uom`` attributes), tied in at the first station's ``tvd``/``dispNs``/``dispEw`` when
    present. The file's own ``tvd``, ``dispNs`` (north), ``dispEw`` (east) and ``dls``
    [deg/30 m] are kept in ``Survey.reference`` for comparison.

    Parameters
    ----------
    path : str or Path
        A WITSML file holding a ``trajectorys`` element (or a single ``trajectory``).
    index : int
        Which trajectory of the file to read.

    Returns
    -------
    Survey
        Named after the file's ``nameWellbore`` (or ``name``).

    Raises
    ------
    ValueError
        If the file has no trajectory or a station lacks md, incl or azi.
    """
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{path}: not a readable XML file: {exc}") from None
    trajs = (
        [root]
        if _local(root.tag) == "trajectory"
        else [el for el in root if _local(el.tag) == "trajectory"]
    )
    if len(trajs) <= index:
        raise ValueError(f"{path}: holds {len(trajs)} trajectory objects, asked for #{index}")
    traj = trajs[index]
    name = ""
    for tag in ("nameWellbore", "name"):
        el = traj.find(_NS + tag)
        if el is not None and el.text:
            name = el.text.strip()
            break
    stations = [el for el in traj if _local(el.tag) == "trajectoryStation"]
    if not stations:
        raise ValueError(f"{path}: trajectory {name!r} has no trajectoryStation")
    cols = {
        "md": ("md", "length"),
        "inc": ("incl", "angle"),
        "azi": ("azi", "angle"),
        "tvd": ("tvd", "length"),
        "north": ("dispNs", "length"),
        "east": ("dispEw", "length"),
        "dls": ("dls", "dls"),
    }
    data = {
        k: np.array([_measure(s, tag, kind) for s in stations]) for k, (tag, kind) in cols.items()
    }
    order = np.argsort(data["md"], kind="stable")
    data = {k: v[order] for k, v in data.items()}
    for key in ("md", "inc", "azi"):
        if np.isnan(data[key]).any():
            i = int(np.flatnonzero(np.isnan(data[key]))[0])
            raise ValueError(f"{path}: station {i} has no {cols[key][0]}")

    def _tie(key):
        v = data[key][0]
        return float(v) if np.isfinite(v) else 0.0

    survey = minimum_curvature(
        data["md"],
        data["inc"],
        data["azi"],
        _tie("tvd"),
        _tie("north"),
        _tie("east"),
        name=name or path.stem,
    )
    survey.reference.update({k: data[k] for k in ("tvd", "north", "east", "dls")})
    return survey


_LOG_KIND_BY_UNIT = {
    "m": "length",
    "ft": "length",
    "N": "force",
    "kN": "force",
    "klbf": "force",
    "N.m": "torque",
    "kN.m": "torque",
    "Pa": "pressure",
    "kPa": "pressure",
    "bar": "pressure",
    "psi": "pressure",
    "kg/m3": "density",
    "m3/s": "flow_rate",
    "m/s": "rop",
    "c/s": "rotary_speed",
    "rpm": "rotary_speed",
    "s": "time",
    "K": "temperature",
    "m3": "volume",
    "rad": "angle",
}


def read_witsml_log(paths):
    """Read WITSML 1.4.1.1 ``log`` objects (one file or several chunks) into one table.

    The log's ``nullValue`` (-999.25 in Volve's) becomes NaN. Each curve is converted
    through the units layer to drillsim's internal unit of its kind
    (rotary speed in rev/min, everything else SI) where the unit is known, and the column is
    named ``"<mnemonic> [<unit>]"``; unknown units are kept as given. The time index becomes a
    UTC ``DatetimeIndex``; rows from several chunks are concatenated in time order with exact
    duplicates removed.

    Parameters
    ----------
    paths : str, Path or sequence of them

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    if isinstance(paths, (str, Path)):
        paths = [paths]
    frames = []
    for path in paths:
        path = Path(path)
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as exc:
            raise ValueError(f"{path}: not a readable XML file: {exc}") from None
        for log in root.iter(_NS + "log"):
            data = log.find(_NS + "logData")
            if data is None:
                continue
            null = log.findtext(_NS + "nullValue")
            try:
                null_value = float(null) if null is not None else None
            except ValueError:
                null_value = None
            mnemonics = data.findtext(_NS + "mnemonicList", "").split(",")
            uoms = data.findtext(_NS + "unitList", "").split(",")
            rows = [el.text.split(",") for el in data.findall(_NS + "data") if el.text]
            if not rows:
                continue
            table = pd.DataFrame(rows, columns=mnemonics)
            index_col = mnemonics[0]
            out = {}
            for name, uom in zip(mnemonics[1:], uoms[1:], strict=False):
                values = pd.to_numeric(table[name], errors="coerce").to_numpy(
                    dtype=float, copy=True
                )
                if null_value is not None:  # the log's null value is no reading
                    values[values == null_value] = np.nan
                kind = _LOG_KIND_BY_UNIT.get(uom)
                if kind is not None:
                    values = units.to_si(values, uom, kind)
                    label = units.KINDS[kind].replace("**", "").replace("*", ".")
                else:
                    label = uom
                out[f"{name} [{label}]"] = values
            frame = pd.DataFrame(out, index=pd.to_datetime(table[index_col], utc=True))
            frame.index.name = "time"
            frames.append(frame)
    if not frames:
        raise ValueError(f"no log data in {', '.join(str(p) for p in paths)}")
    full = pd.concat(frames).sort_index()
    return full[~full.index.duplicated(keep="first")]
