"""Loading scenarios: built-in names or YAML/JSON files, with errors a person can act on."""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from drillsim._text import DuplicateKeyError, load_json, load_yaml, read_text
from drillsim.scenario.schema import Scenario

__all__ = [
    "ScenarioError",
    "builtin_names",
    "format_errors",
    "load_scenario",
    "scenario_json_schema",
    "scenario_yaml",
]


class ScenarioError(ValueError):
    """A scenario that cannot be used; ``errors`` lists ``(path, message)`` pairs."""

    def __init__(self, source: str, errors: list[tuple[str, str]]):
        self.source = source
        self.errors = errors
        lines = "\n".join(f"  {p}: {m}" for p, m in errors)
        super().__init__(f"{source}: {len(errors)} error(s)\n{lines}")


def _path(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(scenario)"


def _unit_of(loc, model=Scenario) -> str:
    """The unit of the field at ``loc`` of ``model`` from its schema description, '' if none."""
    field = None
    for part in loc:
        if isinstance(part, int) or model is None:
            continue
        field = model.model_fields.get(str(part))
        if field is None:
            return ""
        ann = field.annotation
        model = None
        for cand in (*getattr(ann, "__args__", ()), ann):
            inner = getattr(cand, "__args__", ())
            for c in (cand, *inner):
                if isinstance(c, type) and issubclass(c, BaseModel):
                    model = c
    if field is None:
        return ""
    # an optional quantity (``Rop | None``) keeps its unit in the union's annotated member
    metadata = [*field.metadata]
    for cand in getattr(field.annotation, "__args__", ()):
        metadata.extend(getattr(cand, "__metadata__", ()))
    for meta in metadata:
        desc = getattr(meta, "json_schema", None)
        if isinstance(desc, dict) and "[" in desc.get("description", ""):
            return desc["description"].split("[", 1)[1].split(",", 1)[0]
    return ""


_RANGE = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")


def _is_nan(value) -> bool:
    """Whether a field's input reads as NaN (``nan``, ``.nan``, ``float("nan")``)."""
    try:
        return math.isnan(float(value))
    except (TypeError, ValueError):
        return False


_ABSENT = object()


def _raw_at(data, loc):
    """The value at ``loc`` in the data as given (before validation), or ``_ABSENT``."""
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return _ABSENT
    return data


def format_errors(exc: ValidationError, data=None, model=Scenario) -> list[tuple[str, str]]:
    """``(path, message)`` for every error of a pydantic validation, paths in dotted form.

    Range errors carry the field's unit: ``mud.density: Input should be less than or equal to
    2600 kg/m^3 (got 5000.0 kg/m^3)``. With the ``data`` as given, a quantity written with
    its unit is quoted as written beside its SI value: ``well.kickoff_md: Input should be
    less than or equal to 15000 m (got '1200 furlong', 241402.1 m)``. ``model`` is the
    pydantic model that was validated (the scenario's, or one of its parts), whose fields'
    units are read.
    """
    out = []
    for e in exc.errors():
        loc = [p for p in e["loc"] if not (isinstance(p, str) and p in ("rss", "bent_motor"))]
        msg = e["msg"].removeprefix("Value error, ")
        unit = ""
        if e["type"] in _RANGE:
            unit = _unit_of(loc, model)
            if unit:
                msg += f" {unit}"
            if _is_nan(e.get("input")):
                # a NaN fails every bound: say what it is, not only the bound it "exceeds"
                msg = f"not a number; {msg[:1].lower()}{msg[1:]}"
        if "input" in e and e["type"] not in ("missing",) and not isinstance(e["input"], dict):
            value = e["input"]
            raw = _raw_at(data, loc) if data is not None else _ABSENT
            numeric = isinstance(value, int | float) and not isinstance(value, bool)
            if unit and numeric and isinstance(raw, str):
                # the text converted to SI before the bound was checked: both, so that a
                # unit misread ("1200 furlong") or mistyped is seen in the user's own terms
                msg += f" (got {raw!r}, {value:.7g} {unit})"
            elif unit and numeric and not _is_nan(value):
                msg += f" (got {value!r} {unit})"
            else:
                msg += f" (got {value!r})"
        out.append((_path(loc), msg))
    return out


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with drillsim."""
    folder = resources.files("drillsim.scenario") / "builtin"
    return sorted(
        p.name.removesuffix(".yaml") for p in folder.iterdir() if p.name.endswith(".yaml")
    )


def _builtin_text(name: str) -> str:
    return (resources.files("drillsim.scenario") / "builtin" / f"{name}.yaml").read_text()


def load_scenario(source) -> Scenario:
    """A validated scenario from a built-in name, a YAML/JSON file, or a mapping.

    Raises
    ------
    ScenarioError
        Listing every problem with its path, e.g. ``drill_string.components[3].id: id (...)
        must be smaller than od (...)``.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, dict):
        data, label = source, "scenario"
    else:
        text_source = str(source)
        if text_source in builtin_names():
            data, label = yaml.safe_load(_builtin_text(text_source)), text_source
        else:
            path = Path(text_source)
            if not path.exists():
                raise ScenarioError(
                    text_source,
                    [
                        (
                            "(file)",
                            "no such file, and not a built-in "
                            f"scenario ({', '.join(builtin_names())})",
                        )
                    ],
                )
            if path.is_dir():
                raise ScenarioError(
                    str(path), [("(file)", "is a folder, not a scenario file (YAML or JSON)")]
                )
            try:
                text = read_text(path)  # UTF-8, or as its byte-order mark says (UTF-16)
                # a key given twice is refused, not the last one kept
                data = load_json(text) if path.suffix.lower() == ".json" else load_yaml(text)
            except UnicodeDecodeError as exc:
                raise ScenarioError(
                    str(path),
                    [("(file)", f"cannot be read: {exc}; save it as UTF-8 (or UTF-16 with a BOM)")],
                ) from None
            except (yaml.YAMLError, json.JSONDecodeError, DuplicateKeyError) as exc:
                raise ScenarioError(str(path), [("(file)", f"cannot be read: {exc}")]) from None
            except OSError as exc:  # no permission, a device, a file gone since
                raise ScenarioError(
                    str(path), [("(file)", f"cannot be read: {exc.strerror or exc}")]
                ) from None
            label = str(path)
        if not isinstance(data, dict):
            raise ScenarioError(label, [("(file)", "must hold a mapping of scenario fields")])
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(label, format_errors(exc, data)) from None


def scenario_yaml(name: str) -> str:
    """The YAML text of a built-in scenario, to copy and edit."""
    if name not in builtin_names():
        known = ", ".join(builtin_names())
        raise ScenarioError(name, [("(name)", f"not a built-in scenario ({known})")])
    return _builtin_text(name)


def scenario_json_schema() -> dict:
    """The JSON Schema of the scenario format."""
    return Scenario.model_json_schema()
