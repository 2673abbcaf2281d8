"""WITSML 1.4.1.1 documents of a recorded run: well, wellbore, trajectory and time log.

The tree is shaped like the Volve export (``../shared/data/volve/<well>/``): one folder per
object type, ``well/1.xml``, ``wellbore/1.xml``, ``trajectory/1.xml`` (the definitive survey)
and ``log/1_00001.xml`` ... (the 1 Hz time log, in chunks of :data:`ROWS_PER_FILE` rows, as the
Volve logs are). Each document is the plural container (``wells``, ``wellbores``,
``trajectorys``, ``logs``) in the ``http://www.witsml.org/schemas/1series`` namespace with
``version="1.4.1.1"``. Units are WITSML's unit-of-measure symbols, SI as in Volve: ``m``,
``N``, ``N.m``, ``Pa``, ``m3/s``, ``m/s``, ``kg/m3``, ``rad`` for angles and ``rad/m`` for
the dogleg severity, ``rpm`` for rotary speed. Log mnemonics are the WITS0 ones where the
standard has one (``HKLA``, ``DBTM`` ...), the channel's name in capitals otherwise.
"""

from __future__ import annotations

import math
import uuid
import xml.etree.ElementTree as ET
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np

from drillsim.interface import CHANNELS

__all__ = ["ROWS_PER_FILE", "WITSML_UOM", "export_witsml"]

_NS = "http://www.witsml.org/schemas/1series"
#: Log rows per file (the Volve logs come in chunks of a few thousand rows).
ROWS_PER_FILE = 10_000
#: drillsim's log units and the WITSML symbol and the factor the value is written with.
WITSML_UOM = {
    "m": ("m", 1.0),
    "N": ("N", 1.0),
    "N.m": ("N.m", 1.0),
    "Pa": ("Pa", 1.0),
    "m3/s": ("m3/s", 1.0),
    "m/s": ("m/s", 1.0),
    "kg/m3": ("kg/m3", 1.0),
    "rpm": ("rpm", 1.0),
    "deg": ("rad", math.pi / 180.0),
    "-": ("unitless", 1.0),
}


def _el(parent, tag, text=None, **attrs):
    e = ET.SubElement(parent, f"{{{_NS}}}{tag}", {k: str(v) for k, v in attrs.items()})
    if text is not None:
        e.text = text if isinstance(text, str) else _num(text)
    return e


def _num(v) -> str:
    v = float(v)
    if not math.isfinite(v):
        return "-999.25"
    return repr(v)


def _root(plural: str):
    ET.register_namespace("", _NS)
    ET.register_namespace("xsi", "http://www.w3.org/2001/XMLSchema-instance")
    return ET.Element(f"{{{_NS}}}{plural}", {"version": "1.4.1.1"})


def _write(root, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)
    return path


def _time(t: datetime) -> str:
    return t.astimezone(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _common(parent, created: datetime):
    c = _el(parent, "commonData")
    _el(c, "sourceName", "drillsim")
    _el(c, "dTimCreation", _time(created))
    _el(c, "dTimLastChange", _time(created))
    _el(c, "itemState", "actual")
    _el(c, "comments", "simulated by drillsim: a physics-based digital twin, not a real well")
    return c


def _mnemonic(channel: str) -> str:
    from drillsim.io.wits import mnemonic

    return mnemonic(channel) or channel.upper()


def export_witsml(store, run_id: int, folder) -> list[Path]:
    """Write a run as WITSML 1.4.1.1: well, wellbore, trajectory and log documents.

    Parameters
    ----------
    store : RunStore
    run_id : int
    folder : str or Path
        Created if missing; gets ``well/``, ``wellbore/``, ``trajectory/`` and ``log/``.

    Returns
    -------
    list of Path
        The files written.
    """
    from drillsim.io.exports import definitive_survey

    folder = Path(folder)
    info = store.run(run_id)
    started = datetime.fromisoformat(info["started_utc"].replace("Z", "+00:00"))
    ended = (
        datetime.fromisoformat(info["ended_utc"].replace("Z", "+00:00"))
        if info.get("ended_utc")
        else started
    )
    name = f"drillsim {info['scenario']} run {run_id}"
    ns = uuid.NAMESPACE_URL
    uid_well = str(uuid.uuid5(ns, f"drillsim:{store.path}:{run_id}:well"))
    uid_wb = str(uuid.uuid5(ns, f"drillsim:{store.path}:{run_id}:wellbore"))
    out = []

    root = _root("wells")
    w = _el(root, "well", uid=uid_well)
    _el(w, "name", name)
    _el(w, "timeZone", "Z")
    _el(w, "statusWell", "drilling" if info["state"] == "running" else "active")
    _common(w, ended)
    out.append(_write(root, folder / "well" / "1.xml"))

    log = store.log(run_id)
    survey = definitive_survey(store, run_id)
    root = _root("wellbores")
    wb = _el(root, "wellbore", uidWell=uid_well, uid=uid_wb)
    _el(wb, "nameWell", name)
    _el(wb, "name", f"{name} wellbore")
    _el(wb, "statusWellbore", "active")
    _el(wb, "isActive", "false")
    _el(wb, "md", float(survey["MD [m]"].iloc[-1]), uom="m")
    _el(wb, "tvd", float(survey["TVD [m]"].iloc[-1]), uom="m")
    _common(wb, ended)
    out.append(_write(root, folder / "wellbore" / "1.xml"))

    root = _root("trajectorys")
    tr = _el(root, "trajectory", uidWell=uid_well, uidWellbore=uid_wb, uid=f"{uid_wb}-traj")
    _el(tr, "nameWell", name)
    _el(tr, "nameWellbore", f"{name} wellbore")
    _el(tr, "name", "definitive survey")
    _el(tr, "objectGrowing", "false")
    _el(tr, "dTimTrajStart", _time(started))
    _el(tr, "dTimTrajEnd", _time(ended))
    _el(tr, "mdMn", float(survey["MD [m]"].iloc[0]), uom="m")
    _el(tr, "mdMx", float(survey["MD [m]"].iloc[-1]), uom="m")
    _el(tr, "magDeclUsed", 0.0, uom="rad")
    _el(tr, "gridCorUsed", 0.0, uom="rad")
    _el(tr, "aziVertSect", 0.0, uom="rad")
    _el(tr, "dispNsVertSectOrig", 0.0, uom="m")
    _el(tr, "dispEwVertSectOrig", 0.0, uom="m")
    _el(tr, "aziRef", "true north")
    d2r = math.pi / 180.0
    for i, row in enumerate(survey.itertuples(index=False)):
        md, inc, azi, tvd, north, east, dls, kind = row
        st = _el(tr, "trajectoryStation", uid=f"stn-{i}")
        _el(
            st,
            "typeTrajStation",
            "tie in point" if i == 0 else ("projected" if kind != "survey" else "MWD"),
        )
        _el(st, "md", md, uom="m")
        _el(st, "tvd", tvd, uom="m")
        _el(st, "incl", inc * d2r, uom="rad")
        _el(st, "azi", azi * d2r, uom="rad")
        _el(st, "dispNs", north, uom="m")
        _el(st, "dispEw", east, uom="m")
        _el(st, "vertSect", north, uom="m")  # the section along north (aziVertSect 0)
        _el(st, "dls", dls * d2r / 30.0, uom="rad/m")
    _common(tr, ended)
    out.append(_write(root, folder / "trajectory" / "1.xml"))

    cols = [(c, c.column) for c in CHANNELS if c.column in log.columns]
    data = log[[col for _, col in cols]].to_numpy(dtype=float)
    uoms = [WITSML_UOM.get(c.unit, (c.unit, 1.0)) for c, _ in cols]
    factors = np.array([f for _, f in uoms])
    t = log.index.to_numpy(dtype=float)
    stamps = [_time(started + timedelta(seconds=float(s))) for s in t]
    mnems = ["Time", *(_mnemonic(c.name) for c, _ in cols)]
    units_ = ["unitless", *(u for u, _ in uoms)]
    n_files = max(math.ceil(len(t) / ROWS_PER_FILE), 1)
    for k in range(n_files):
        lo, hi = k * ROWS_PER_FILE, min((k + 1) * ROWS_PER_FILE, len(t))
        root = _root("logs")
        lg = _el(root, "log", uidWell=uid_well, uidWellbore=uid_wb, uid=f"{uid_wb}-time")
        _el(lg, "nameWell", name)
        _el(lg, "nameWellbore", f"{name} wellbore")
        _el(lg, "name", "GenTime")
        _el(lg, "objectGrowing", "false")
        _el(lg, "serviceCompany", "drillsim")
        _el(lg, "creationDate", _time(ended))
        _el(lg, "description", "1 Hz time log of a simulated run")
        _el(lg, "indexType", "date time")
        if hi > lo:
            _el(lg, "startDateTimeIndex", stamps[lo])
            _el(lg, "endDateTimeIndex", stamps[hi - 1])
        _el(lg, "direction", "increasing")
        _el(lg, "indexCurve", "Time")
        _el(lg, "nullValue", "-999.25")
        info_el = _el(lg, "logCurveInfo", uid="Time")
        _el(info_el, "mnemonic", "Time")
        _el(info_el, "unit", "unitless")
        _el(info_el, "curveDescription", "time (UTC)")
        _el(info_el, "typeLogData", "date time")
        for (c, _), mnem, (uom, _f) in zip(cols, mnems[1:], uoms, strict=True):
            ci = _el(lg, "logCurveInfo", uid=mnem)
            _el(ci, "mnemonic", mnem)
            _el(ci, "unit", uom)
            _el(ci, "mnemAlias", c.name)
            _el(ci, "curveDescription", c.description)
            _el(ci, "typeLogData", "double")
        ld = _el(lg, "logData")
        _el(ld, "mnemonicList", ",".join(mnems))
        _el(ld, "unitList", ",".join(units_))
        block = data[lo:hi] * factors
        for i in range(lo, hi):
            values = ",".join(_num(v) for v in block[i - lo])
            _el(ld, "data", f"{stamps[i]},{values}")
        _common(lg, ended)
        out.append(_write(root, folder / "log" / f"1_{k + 1:05d}.xml"))
    return out
