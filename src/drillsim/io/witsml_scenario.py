"""A scenario from a real well's WITSML 1.4.1.1 tree (``drillsim scenario from-witsml DIR``).

What the tree gives is taken; what it lacks comes from the built-in ``default`` scenario and is
listed in the result's ``notes``:

- ``trajectory/*.xml``: the well's path. The plan goes through the real well: its targets are
  the survey's positions at the last casing shoe, at TD, and every 300 m of MD between the
  kick-off and the shoe; the kick-off is the last station under 3 deg; ``dls_max`` is the
  survey's largest DLS with a quarter more (the planner's arcs are smoother than a drilled
  hole) and at least 2 deg/30 m.
- ``wbGeometry/*.xml``: the hole -- riser and casing sections (cased, their inner diameter)
  and the open hole (the bit's diameter) to TD.
- ``tubular/*.xml``: the drill pipe (od, id, length; its grade when given). A BHA the tree
  does not describe is the default's, its diameters brought inside the hole.
- ``rig/*.xml``: the top drive's torque rating and the drawworks' hookload rating where they
  are real numbers (Volve writes -9999 for unknown).
- Formations, mud, bit nozzles and the roadmap: the default's (the roadmap's WOB and flow
  scaled to the bit's area and the annulus).

XML is parsed with :mod:`xml.etree.ElementTree` (expat: no external entities are fetched and
entity expansion is bounded).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

__all__ = ["scenario_from_witsml"]

_NS = "{http://www.witsml.org/schemas/1series}"


def _files(folder: Path, kind: str) -> list[Path]:
    d = folder / kind
    return sorted(d.glob("*.xml")) if d.is_dir() else []


def _value(el, tag):
    """A measure's value in SI, by its ``uom`` through the units layer (the units the WITSML
    log reader knows), or None for a missing, unknown (-9999) or unconvertible one."""
    child = el.find(_NS + tag)
    if child is None or child.text is None or not child.text.strip():
        return None
    try:
        v = float(child.text)
    except ValueError:
        return None
    if v <= -9999.0 + 1e-6 or not math.isfinite(v):  # Volve's "unknown"
        return None
    uom = (child.get("uom") or "").strip()
    if uom in ("", "W"):  # W: power, already SI (the log reader's table has no power)
        return v
    from drillsim import units
    from drillsim.io.witsml import _LOG_KIND_BY_UNIT

    kind = _LOG_KIND_BY_UNIT.get(uom)  # the units the WITSML log reader knows
    return float(units.to_si(v, uom, kind)) if kind else None


def _text(el, tag) -> str:
    child = el.find(_NS + tag)
    return (child.text or "").strip() if child is not None else ""


def _parse(path: Path):
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{path}: not a readable XML file: {exc}") from None


def scenario_from_witsml(folder, name: str | None = None) -> tuple[dict, list[str]]:
    """A scenario (a mapping for :func:`drillsim.scenario.load_scenario`) from a WITSML tree.

    Parameters
    ----------
    folder : str or Path
        A well's folder with ``trajectory/``, ``wbGeometry/`` and optionally ``tubular/``,
        ``rig/`` (the layout of the Volve export).
    name : str, optional
        The scenario's name (default: the folder's).

    Returns
    -------
    (dict, list of str)
        The scenario, and what was taken from the defaults (or adjusted), one line each.

    Raises
    ------
    ValueError
        No trajectory or no wellbore geometry, or one that cannot be read.
    """
    from drillsim.io.witsml import read_witsml_trajectory
    from drillsim.scenario import load_scenario

    folder = Path(folder)
    notes: list[str] = []
    base = load_scenario("default").model_dump(mode="json")
    traj = _files(folder, "trajectory")
    if not traj:
        raise ValueError(f"{folder}: no trajectory/*.xml (a WITSML tree needs the well's path)")
    survey = read_witsml_trajectory(traj[0])
    geometry = _files(folder, "wbGeometry")
    if not geometry:
        raise ValueError(f"{folder}: no wbGeometry/*.xml (the casing and hole sizes)")

    # -- the hole: riser and casings cased, the open hole to TD ---------------------------------
    sections = []
    for sec in _parse(geometry[0]).iter(_NS + "wbGeometrySection"):
        kind = _text(sec, "typeHoleCasing").lower()
        top, bottom = _value(sec, "mdTop"), _value(sec, "mdBottom")
        diameter = _value(sec, "idSection")
        if top is None or bottom is None or diameter is None or bottom <= top:
            continue
        sections.append((top, bottom, diameter, kind))
    sections.sort()
    td = float(survey.md[-1])
    cased = [s for s in sections if s[3] != "open hole"]
    open_ = [s for s in sections if s[3] == "open hole"]
    if not cased:
        raise ValueError(f"{geometry[0]}: no casing section")
    hole, top = [], 0.0
    for _top, s_bottom, dia, kind in cased:
        if s_bottom <= top:
            continue
        hole.append(
            {
                "name": f"{kind} {dia / 0.0254:.3f} in ID",
                "top": top,
                "bottom": s_bottom,
                "diameter": dia,
                "cased": True,
                "friction": 0.22,
            }
        )
        top = s_bottom
    shoe = top
    bit = open_[-1][2] if open_ else None
    if bit is None:
        bit = hole[-1]["diameter"] * 0.96
        notes.append(
            f"open hole: none in wbGeometry; the bit is 96 % of the last casing's ID ({bit:.4f} m)"
        )
    if td <= shoe + 30.0:
        raise ValueError(
            f"{folder}: the trajectory ends at {td:.0f} m MD, at the last casing shoe "
            f"({shoe:.0f} m): nothing left to drill"
        )
    hole.append(
        {
            "name": f"{bit / 0.0254:.3f} in open hole",
            "top": shoe,
            "bottom": td + 50.0,
            "diameter": bit,
            "cased": False,
            "friction": 0.30,
        }
    )

    # -- the well: through the real stations ---------------------------------------------------
    kick = survey.md[np.flatnonzero(survey.inc < 3.0)]
    kickoff = float(kick[-1]) if kick.size else 0.0
    kickoff = min(kickoff, shoe - 30.0)
    mds = [*np.arange(kickoff + 300.0, shoe - 100.0, 300.0), shoe, td]
    pts = survey.interpolate(np.array(mds))
    targets = [
        {
            "name": f"{'TD' if i == len(mds) - 1 else ('shoe' if md == shoe else f'T{i + 1}')} "
            f"({md:.0f} m MD)",
            "tvd": float(pts.tvd[i]),
            "north": float(pts.north[i]),
            "east": float(pts.east[i]),
            "radius": 10.0,
        }
        for i, md in enumerate(mds)
    ]
    dls_max = max(2.0, 1.25 * float(np.nanmax(survey.dls)))
    well = {
        "kickoff_md": kickoff,
        "dls_max": round(dls_max, 2),
        "hold_after": 10.0,
        "targets": targets,
    }

    # -- the string: the drill pipe of the tubular, the BHA the default's inside the hole -------
    comps = [dict(c) for c in base["drill_string"]["components"] if c["kind"] != "drill_pipe"]
    scale = min(1.0, 0.80 * bit / max(c["od"] for c in comps if c["kind"] != "bit"))
    for c in comps:
        if c["kind"] == "bit":
            c["od"] = bit
            c["id"] = min(c["id"], 0.5 * bit)
            continue
        for key in ("od", "id", "tool_joint_od", "tool_joint_id"):
            if c.get(key) is not None:
                c[key] = c[key] * scale
        if c.get("linear_weight") is not None:
            c["linear_weight"] = c["linear_weight"] * scale**2
    if scale < 1.0:
        notes.append(
            f"BHA: not in the tree; the default's, its diameters and weights scaled by "
            f"{scale:.2f} to fit the {bit / 0.0254:.3f} in hole"
        )
    else:
        notes.append("BHA: not in the tree; the default's")
    dp = next(c for c in base["drill_string"]["components"] if c["kind"] == "drill_pipe")
    dp = dict(dp)
    tubular = _files(folder, "tubular")
    found = None
    for path in tubular:
        for comp in _parse(path).iter(_NS + "tubularComponent"):
            if _text(comp, "typeTubularComp").lower() == "drill pipe":
                found = comp
                break
        if found is not None:
            break
    if found is not None:
        od, id_ = _value(found, "od"), _value(found, "id")
        if od and id_ and id_ < od < bit:
            ratio = od / dp["od"]
            dp.update(od=od, id=id_, name=f"drill pipe {od / 0.0254:.3f} in (WITSML tubular)")
            dp["linear_weight"] = dp["linear_weight"] * ratio**2
            dp["tool_joint_od"] = max(dp["tool_joint_od"] * ratio, od)
            dp["tool_joint_id"] = min(dp["tool_joint_id"] * ratio, id_ * 0.95)
            dp.pop("tool_joint_makeup_torque", None)
            notes.append(
                "drill pipe: od and id from the tubular; weight, joints and grade scaled from "
                "the default's"
            )
    else:
        notes.append("drill pipe: not in the tree; the default's")
    bha_len = sum(c["length"] for c in comps)
    dp["length"] = td + 50.0 - bha_len + 100.0
    comps.append(dp)

    # -- the rig --------------------------------------------------------------------------------
    rig = base["rig"]
    rigs = _files(folder, "rig")
    if rigs:
        r = _parse(rigs[0]).find(_NS + "rig")
        if r is not None:
            torque = _value(r, "ratingTqRotSys")
            if torque:
                rig["top_drive"]["max_torque"] = torque
            else:
                notes.append("rig: the top drive's torque rating unknown (-9999); the default's")
            hook = _value(r, "ratingDerrick")
            if hook:
                rig["drawworks"]["max_hookload"] = hook
            else:
                notes.append("rig: the derrick's rating unknown (-9999); the default's")
    else:
        notes.append("rig: not in the tree; the default's")

    area = (bit / base["bit"]["diameter"]) ** 2
    roadmap = []
    for step in base["roadmap"]:
        s = dict(step)
        for key in ("wob", "wob_min", "wob_max"):
            if s.get(key) is not None:
                s[key] = s[key] * area
        s["flow_rate"] = s["flow_rate"] * area
        roadmap.append(s)
    notes.append(f"roadmap: the default's, WOB and flow scaled by the bit's area ({area:.2f})")
    notes.append("formations: not in the tree; the default's")
    notes.append("mud: no fluids object; the default's")
    notes.append(f"bit: {bit / 0.0254:.3f} in (the open hole's diameter); nozzles the default's")
    formations = base["formations"]
    out = {
        **base,
        "name": name or folder.name,
        "description": f"from the WITSML tree of {folder.name}: its trajectory ({len(survey.md)} "
        f"stations to {td:.0f} m MD), casings and hole; drilled from the {shoe:.0f} m shoe",
        "well": well,
        "hole": hole,
        "formations": formations,
        "drill_string": {"bha": base["drill_string"]["bha"], "components": comps},
        "bit": {**base["bit"], "diameter": bit},
        "rig": rig,
        "roadmap": roadmap,
    }
    return out, notes
