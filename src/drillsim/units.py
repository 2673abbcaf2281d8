"""The one units layer of drillsim: oilfield and metric quantities in, SI out, and back.

Everything inside drillsim is SI, with the two conventions every drilling tool shares:
survey angles in degrees and rotary speed in rev/min (see ``docs/nomenclature.md``).
Quantities written by people -- ``"12.25 in"``, ``"10.5 ppg"``, ``"650 gpm"``,
``"25 klbf"``, ``"15 kft.lbf"`` -- are converted here and only here, at the edges
(scenario files, CLI, readers, writers, display).

The conversions are those of pint's registry (NIST SP 811 definitions); this module adds the
drilling units pint lacks (``ppg``, ``sg``, ``gpm``, ``bpm``, ``deg/30m`` and ``deg/100ft``)
and the oilfield's shorthands (``ppf``, ``fph``, ``pcf``, ``8.5"``),
accepts the drilling habit of writing products with a dot (``kft.lbf``, ``N.m``), and checks
that a quantity has the dimension its use calls for.

Examples
--------
>>> round(parse_quantity("12.25 in", "length"), 6)
0.31115
>>> round(parse_quantity("10.5 ppg", "density"), 2)
1258.18
>>> round(from_si(1258.17, "density", "sg"), 4)
1.2582
"""

from __future__ import annotations

import math
import re
import unicodedata
from functools import lru_cache
from numbers import Real

import numpy as np
import pint

__all__ = [
    "KINDS",
    "SYSTEMS",
    "UnitError",
    "assumed_unit",
    "convert",
    "convert_quantity",
    "from_si",
    "parse_quantity",
    "registry",
    "to_si",
    "unit_for",
]


class UnitError(ValueError):
    """A unit is unknown or has the wrong dimension for the quantity it is used for."""


def _build_registry() -> pint.UnitRegistry:
    try:
        # pint's parsed definitions, cached in the user's cache folder: a tenth of the time
        # of parsing them again (0.3 s of every start of a process that imports drillsim)
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # a cache that cannot be written or read is a cache not used
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # Specific gravity relative to fresh water at 4 degC (API RP 13D uses 1 sg = 1000 kg/m3;
    # the 0.03 % difference to water at 60 degF is below any mud balance's resolution).
    ureg.define("sg = 1000 * kilogram / meter ** 3 = SG")
    # Pounds per US gallon, the field unit of mud density.
    ureg.define("ppg = pound / gallon = lbm_per_gal")
    # Pound-mass per cubic foot is built by pint (lb/ft**3); US gallons and barrels per minute.
    ureg.define("gpm = gallon / minute")
    ureg.define("bpm = oil_barrel / minute")
    # "rev", as motor data sheets write revolutions ("0.16 rev/gal").
    ureg.define("@alias turn = rev")
    # Dogleg severity in the two customary normalisations.
    ureg.define("deg_per_30m = degree / (30 * meter)")
    ureg.define("deg_per_100ft = degree / (100 * foot)")
    # Fann-viscometer stress unit of yield points and gel strengths.
    ureg.define("lbf_per_100ft2 = pound_force / (100 * foot ** 2)")
    return ureg


registry = _build_registry()

#: The unit drillsim uses inside and at its public API for each kind of quantity.
KINDS: dict[str, str] = {
    "length": "m",
    "diameter": "m",
    "mass": "kg",
    "time": "s",
    "velocity": "m/s",
    "rop": "m/s",
    "acceleration": "m/s**2",
    "angle": "deg",
    "dls": "deg_per_30m",
    "rotary_speed": "rpm",
    "force": "N",
    "linear_weight": "N/m",
    "torque": "N*m",
    "pressure": "Pa",
    "stress": "Pa",
    "yield_stress": "Pa",
    "density": "kg/m**3",
    "flow_rate": "m**3/s",
    "volume": "m**3",
    "viscosity": "Pa*s",
    "power": "W",
    "energy": "J",
    "temperature": "K",
    "area": "m**2",
    "moment_of_inertia": "m**4",
    "mass_moment_of_inertia": "kg*m**2",
    "stiffness_torsional": "N*m/rad",
    "force_rate": "N/s",
    "rotary_acceleration": "rpm/s",
    # a positive-displacement motor's turns per volume pumped through it (its "rev/gal")
    "rev_per_volume": "rev/m**3",
    "dimensionless": "",
}

#: Display units of the three unit systems drillsim speaks at its edges.
SYSTEMS: dict[str, dict[str, str]] = {
    "si": dict(KINDS),
    "field": {
        **KINDS,
        "length": "ft",
        "diameter": "in",
        "velocity": "ft/min",
        "rop": "ft/h",
        "dls": "deg_per_100ft",
        "force": "klbf",
        "linear_weight": "lbf/ft",
        "torque": "kft*lbf",
        "pressure": "psi",
        "stress": "psi",
        "yield_stress": "lbf_per_100ft2",
        "density": "ppg",
        "flow_rate": "gpm",
        "volume": "oil_barrel",
        "viscosity": "cP",
        "power": "hp",
        "temperature": "degF",
        "force_rate": "klbf/min",
        "rev_per_volume": "rev/gal",
    },
    "metric": {
        **KINDS,
        "diameter": "mm",
        "velocity": "m/min",
        "rop": "m/h",
        "force": "kN",
        "linear_weight": "kg/m",
        "torque": "kN*m",
        "pressure": "bar",
        "stress": "MPa",
        "density": "sg",
        "flow_rate": "L/min",
        "viscosity": "cP",
        "power": "kW",
        "temperature": "degC",
        "force_rate": "kN/min",
        "rev_per_volume": "rev/L",
    },
}

# Text aliases people write that pint does not parse on its own.
_ALIASES = {
    "deg/30m": "deg_per_30m",
    "deg/30 m": "deg_per_30m",
    "°/30m": "deg_per_30m",
    "deg/100ft": "deg_per_100ft",
    "deg/100 ft": "deg_per_100ft",
    "°/100ft": "deg_per_100ft",
    "rev/min": "rpm",
    "ft-lbf": "ft*lbf",
    "kft-lbf": "kft*lbf",
    "ft-lb": "ft*lbf",
    "kft-lb": "kft*lbf",
    "lbf-ft": "ft*lbf",
    "ft-lbs": "ft*lbf",
    "kft-lbs": "kft*lbf",
    "ft.lb": "ft*lbf",
    "kft.lb": "kft*lbf",
    "ft.lbs": "ft*lbf",
    "kft.lbs": "kft*lbf",
    # the metric torque as rig reports write it: "Nm" is the newton metre (not a unit of
    # length), the hyphen a product
    "Nm": "N*m",
    "kNm": "kN*m",
    "daNm": "daN*m",
    "N-m": "N*m",
    "kN-m": "kN*m",
    "daN-m": "daN*m",
    "lbm/gal": "ppg",
    # the mud report's viscosity in centipoise as it is written there (pint's "cp" is a cup,
    # its "cps" cycles a second) and its specific gravity with points
    "cp": "cP",
    "cps": "cP",
    "s.g.": "sg",
    # WITSML "c/s" is cycles (revolutions) per second; pint's Hz would be rad/s here.
    "c/s": "revolution/second",
    "m3": "m**3",
    "m3/s": "m**3/s",
    "m3/min": "m**3/min",
    "m3/h": "m**3/h",
    "kg/m3": "kg/m**3",
    "g/cm3": "g/cm**3",
    "lb/ft3": "lb/ft**3",
    "bbl": "oil_barrel",
    "bbl/min": "oil_barrel/minute",
    "lbf/100ft2": "lbf_per_100ft2",
    "lbf/100 ft2": "lbf_per_100ft2",
    "lbf/100ft^2": "lbf_per_100ft2",
    "lbf/100 ft^2": "lbf_per_100ft2",
    "lbf/100ft\u00b2": "lbf_per_100ft2",
    "lbf/100 ft\u00b2": "lbf_per_100ft2",
    "lbf/100 sq ft": "lbf_per_100ft2",
    # the mud report's yield point and gel strengths: "lb/100 ft2" is a force per area
    # (API RP 13B-1), the pound written for the pound-force
    "lb/100ft2": "lbf_per_100ft2",
    "lb/100 ft2": "lbf_per_100ft2",
    "lb/100ft^2": "lbf_per_100ft2",
    "lb/100 ft^2": "lbf_per_100ft2",
    "lb/100ft\u00b2": "lbf_per_100ft2",
    "lb/100 ft\u00b2": "lbf_per_100ft2",
    "lb/100 sq ft": "lbf_per_100ft2",
    "lbs/100ft2": "lbf_per_100ft2",
    "lbs/100 ft2": "lbf_per_100ft2",
    # WITSML 1.4.1.1 unit symbols.
    "dega": "degree",
    "dega/30m": "deg_per_30m",
    "dega/100ft": "deg_per_100ft",
    "unitless": "",
    "euc": "",
    # drilling-log spellings (LAS headers, mud-logging exports)
    "c/min": "rpm",
    "tonne-force": "tf",
    "tonne_force": "tf",
    "m/hr": "m/h",
    "ft/hr": "ft/h",
    "lpm": "L/min",
    # the oilfield's shorthands: pipe weight in pounds per foot ("5 in 19.5 ppf"), ROP in
    # feet per hour, density in pounds per cubic foot, and the inch mark of tubular sizes
    "ppf": "lb/ft",
    "fph": "ft/h",
    "pcf": "lb/ft**3",
    '"': "inch",
}

# A dot between two letters (``kft.lbf``, ``N.m``) is multiplication in drilling notation.
_DOT_PRODUCT = re.compile(r"(?<=[A-Za-z])\.(?=[A-Za-z])")
# a power written after the unit's letters, as rig reports and LAS headers write areas and
# volumes ("in2", "ft2", "mm2", "ft3/min"): the digit ends the unit or comes before "/", "*"
# or ")" -- not a chemical formula's ("inH2O")
_POWER_SUFFIX = re.compile(r"(?<=[A-Za-z])([23])(?=$|[/*) ])")
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")
# a comma between digits: a thousands separator or a decimal comma, which the number stops at
_SEPARATOR = re.compile(r"^,\s*\d")
# digits grouped by thousands with a space (ISO 80000's style: "1 000 m", a no-break or thin
# space as word processors write it) or an apostrophe (Swiss, "1'000 m"): the unit read after
# the number then starts with the group's three digits
_GROUPED = re.compile(r"^(?:['\u2019]\d|\d{3}(?:\s|$|[.,]))")
# "8 1/2 in", "8-1/2 in", "13/32 in" (and "8½ in", read by _fraction): the fractions of tubular
# and nozzle sizes (the hyphen between the whole and the fraction is the usual US spelling:
# "12-1/4 in hole")
_MIXED_FRACTION = re.compile(
    r"^\s*(?:([-+]?\d+)(?:\s+|\s*-\s*))?(\d+)\s*/\s*(\d+)(?![\d.])\s*(.*?)\s*$"
)


def _fraction(text: str):
    """:data:`_MIXED_FRACTION`'s match of ``text``, with a Unicode vulgar fraction read as its
    digits ("8½ in", "12¼ in", "⅜ in": bit and nozzle sizes as documents print them) and the
    fraction slash as "/"."""
    if not text.isascii():
        out = []
        for ch in text:
            if unicodedata.name(ch, "").startswith("VULGAR FRACTION"):
                # "<fraction> 0031 2044 0032": the numerator's digits, FRACTION SLASH, ...
                codes = unicodedata.decomposition(ch).split()[1:]
                out.append(" " + "".join(chr(int(c, 16)) for c in codes))
            else:
                out.append(ch)
        text = "".join(out).replace("\u2044", "/")
    return _MIXED_FRACTION.match(text)


# Units written in capitals, as LAS headers and mud-logging exports write them ("KLBF", "PSI",
# "F/HR", "KFT.LBF", "M" for metres): read by their lower-case spelling, and only when the
# whole unit is in capitals, so that a unit whose case is its meaning keeps it ("mPa.s" is
# not "MPa.s", "M" alone in capitals is the log's metre, not pint's molar). The spellings of
# _ALIASES are found in capitals already, through their lower case
_CAPITALS = {
    "m": "m",
    "mm": "mm",
    "cm": "cm",
    "in": "inch",
    "ft": "ft",
    "f": "ft",
    "s": "s",
    "sec": "s",
    "min": "min",
    "h": "h",
    "hr": "h",
    "hrs": "h",
    "n": "N",
    "kn": "kN",
    "dan": "daN",
    "lbf": "lbf",
    "klbf": "klbf",
    "klb": "klb",
    "lb": "lb",
    "kg": "kg",
    "n.m": "N*m",
    "nm": "N*m",
    "knm": "kN*m",
    "danm": "daN*m",
    "kn.m": "kN*m",
    "dan.m": "daN*m",
    "ft.lbf": "ft*lbf",
    "kft.lbf": "kft*lbf",
    "pa": "Pa",
    "kpa": "kPa",
    "mpa": "MPa",
    "bar": "bar",
    "psi": "psi",
    "kpsi": "kpsi",
    "m/h": "m/h",
    "ft/h": "ft/h",
    "f/h": "ft/h",
    "f/hr": "ft/h",
    "m/min": "m/min",
    "ft/min": "ft/min",
    "m/s": "m/s",
    "rpm": "rpm",
    "gpm": "gpm",
    "bpm": "bpm",
    "l/min": "L/min",
    "ppg": "ppg",
    "lb/gal": "ppg",
    "sg": "sg",
    "g/cc": "g/cm**3",
    "mpa.s": "mPa*s",
    "kw": "kW",
    "hp": "hp",
    "deg": "degree",
    "degc": "degC",
    "degf": "degF",
}


#: Units whose reading depends on who wrote them, refused rather than guessed: pint's "ton"
#: is the short ton (2,000 lb), a British "ton" the long ton (2,240 lb) and a rig's WOB in
#: "tons" most often tonnes -- 10 % apart; "mt" is pint's millitonne where a person means a
#: metric ton, and "T" and "MT" the tesla and megatesla (WITSML's and ISO's unit symbols would
#: read "t" for tonne)
_AMBIGUOUS = {
    "mt": "a millitonne (1 kg) by the symbols, a metric ton as people write it",
    "T": "the tesla by the symbols, a tonne as people write it",
    "MT": "the megatesla by the symbols, a metric ton as people write it",
}
#: "ton" and "tons" in any case
_TON = "a short ton (2,000 lb) in the US, a long ton (2,240 lb) in the UK, a tonne elsewhere"


def _normalise_unit(unit: str) -> str:
    text = unit.strip()
    alias = _ALIASES.get(text) if text in _ALIASES else _ALIASES.get(text.lower())
    if alias is not None:
        return alias
    if text.isupper() and text.lower() in _CAPITALS:
        return _CAPITALS[text.lower()]
    return _DOT_PRODUCT.sub("*", text).replace("^", "**")


@lru_cache(maxsize=512)
def _unit(unit: str) -> pint.Unit:
    name = unit.strip()
    meaning = _TON if name.lower() in ("ton", "tons") else _AMBIGUOUS.get(name)
    if meaning is not None:
        raise UnitError(
            f"unit {unit!r} is {meaning}: write t (tonne), short_ton or long_ton for a mass, "
            f"tf for a tonne-force, or klbf"
        )
    text = _normalise_unit(unit)
    if text == "":
        return registry.dimensionless
    powered = _POWER_SUFFIX.sub(r"**\1", text)
    if powered != text:  # "in2" is no unit of the registry's, and not a name it holds
        try:
            return registry.parse_units(text)
        except pint.UndefinedUnitError:
            text = powered
    try:
        return registry.parse_units(text)
    except (pint.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError) as exc:
        raise UnitError(f"unknown unit {unit!r}") from exc
    except Exception as exc:  # pint raises several parser errors for malformed text
        raise UnitError(f"cannot read unit {unit!r}: {exc}") from exc


def _check_kind(kind: str) -> str:
    if kind not in KINDS:
        raise UnitError(f"unknown quantity kind {kind!r}; known kinds: {', '.join(sorted(KINDS))}")
    return KINDS[kind]


#: Kinds counted in turns. A unit without an angle in it ("Hz", "1/min", "1/gal") is read
#: as turns per that unit -- the rotational frequency of ISO 80000-3 (a motor plate's
#: "3000 min^-1", a shaft's "2 Hz") -- not as radians, as pint would read it (a factor of 2 pi).
_TURN_KINDS = frozenset({"rotary_speed", "rotary_acceleration", "rev_per_volume"})


def _has_angle(unit) -> bool:
    """Whether a pint unit has an angle in it (degrees, radians, turns): pint's root units
    hold a radian (a pure number to its dimensions)."""
    root = registry.get_root_units(unit)[1]
    return "radian" in dict(registry.Quantity(1.0, root).unit_items())


@lru_cache(maxsize=256)
def _in_turns(unit: str, kind: str) -> str:
    """``unit`` as :func:`to_si` reads it for ``kind``: ``revolution * (unit)`` for a kind of
    :data:`_TURN_KINDS` and a unit of its dimension with no angle in it, else ``unit``."""
    if kind not in _TURN_KINDS:
        return unit
    src = _unit(unit)
    if src.dimensionality != _unit(KINDS[kind]).dimensionality:
        return unit  # the dimension's own error, said of the unit as written
    if _has_angle(src):
        return unit
    text = _normalise_unit(unit)
    return f"revolution * ({text})" if text else "revolution"


@lru_cache(maxsize=1024)
def _factor(from_unit: str, to_unit: str) -> tuple[float, float]:
    """Return (scale, offset) so that ``to = scale * from + offset``."""
    src, dst = _unit(from_unit), _unit(to_unit)
    if src.dimensionality != dst.dimensionality:
        raise UnitError(
            f"cannot convert {from_unit!r} ({src.dimensionality}) to {to_unit!r} "
            f"({dst.dimensionality}): dimensions differ"
        )
    zero = registry.Quantity(0.0, src).to(dst).magnitude
    one = registry.Quantity(1.0, src).to(dst).magnitude
    return one - zero, zero


def convert(value, from_unit: str, to_unit: str):
    """Convert a number or array from one unit to another.

    Parameters
    ----------
    value : float or array_like
        Magnitude in ``from_unit``.
    from_unit, to_unit : str
        Unit names as pint reads them, plus the drilling aliases (``ppg``, ``sg``, ``gpm``,
        ``klbf``, ``kft.lbf``, ``deg/30m``, ``deg/100ft`` ...). As pint reads them: a unit
        without an angle is radians here (``Hz`` to ``rpm`` is 9.55 rpm a hertz). The readers
        that know the kind of quantity -- :func:`to_si`, :func:`from_si`,
        :func:`parse_quantity`, :func:`convert_quantity` -- count a rotary speed in turns.

    Returns
    -------
    float or numpy.ndarray
        Magnitude in ``to_unit``.

    Raises
    ------
    UnitError
        If either unit is unknown or their dimensions differ.

    Examples
    --------
    >>> round(convert(650, "gpm", "L/min"), 1)
    2460.5
    """
    scale, offset = _factor(from_unit, to_unit)
    if isinstance(value, Real):
        return float(value) * scale + offset
    return np.asarray(value, dtype=float) * scale + offset


def to_si(value, unit: str, kind: str):
    """Convert a magnitude given in ``unit`` to drillsim's internal unit for ``kind``.

    Parameters
    ----------
    value : float or array_like
        Magnitude in ``unit``.
    unit : str
        The unit of ``value``.
    kind : str
        The kind of quantity (a key of :data:`KINDS`), which fixes the internal unit and the
        dimension ``unit`` must have.

    Examples
    --------
    >>> round(to_si(25, "klbf", "force"), 1)
    111205.5
    """
    target = _check_kind(kind)
    try:
        return convert(value, _in_turns(unit, kind), target)
    except UnitError as exc:
        mass_unit = _WEIGHT_KINDS.get(kind)
        if mass_unit is not None and _is_unit_of(unit, mass_unit):
            return np.asarray(convert(value, unit, mass_unit)) * STANDARD_GRAVITY
        raise UnitError(f"{kind}: {exc}") from None


def from_si(value, kind: str, unit: str):
    """Convert a magnitude in drillsim's internal unit for ``kind`` to ``unit``.

    Examples
    --------
    >>> round(from_si(20337.0, "torque", "kft.lbf"), 3)
    15.0

    A weight shown in mass units (metric ``kg/m`` for a pipe, ``t`` for a WOB) is the mass
    that weighs that much under standard gravity:

    >>> round(float(from_si(292.2, "linear_weight", "kg/m")), 2)
    29.8
    """
    source = _check_kind(kind)
    try:
        return convert(value, source, _in_turns(unit, kind))
    except UnitError as exc:
        mass_unit = _WEIGHT_KINDS.get(kind)
        if mass_unit is not None and _is_unit_of(unit, mass_unit):
            return np.asarray(value, dtype=float) / STANDARD_GRAVITY * convert(1.0, mass_unit, unit)
        raise UnitError(f"{kind}: {exc}") from None


def _is_unit_of(unit: str, like: str) -> bool:
    """Whether ``unit`` has the dimension of ``like``."""
    try:
        convert(1.0, unit, like)
    except UnitError:
        return False
    return True


def parse_quantity(text, kind: str, default_unit: str | None = None) -> float:
    """Read a quantity written by a person and return it in drillsim's internal unit.

    Parameters
    ----------
    text : str or float
        ``"12.25 in"``, ``"10.5 ppg"``, ``"15 kft.lbf"`` ... A bare number is taken in
        ``default_unit`` if given, otherwise in the internal unit of ``kind``. A rotary
        speed, its rate of change and a motor's turns per volume count turns: a unit without
        an angle (``"2 Hz"``, ``"3000 1/min"``) is turns per that unit, not radians.
    kind : str
        The kind of quantity (a key of :data:`KINDS`).
    default_unit : str, optional
        Unit of a bare number.

    Returns
    -------
    float
        The magnitude in the internal unit of ``kind`` (``KINDS[kind]``).

    Raises
    ------
    UnitError
        If the text is not a number with a unit, the unit is unknown, or its dimension does not
        fit ``kind``.
    """
    target = _check_kind(kind)
    if isinstance(text, bool):
        raise UnitError(f"{kind}: expected a number with a unit, got {text!r}")
    if isinstance(text, Real):
        value = float(text)
        unit = default_unit if default_unit is not None else target
    else:
        frac = _fraction(str(text))
        if frac is not None and int(frac.group(3)) == 0:
            raise UnitError(f"{kind}: {text!r} is a fraction over zero")
        if frac is not None:
            whole = int(frac.group(1)) if frac.group(1) else 0
            part = int(frac.group(2)) / int(frac.group(3))
            value = whole - part if whole < 0 else whole + part
            unit = frac.group(4) or (default_unit if default_unit is not None else target)
        else:
            match = _NUMBER_UNIT.match(str(text))
            if match is None:
                raise UnitError(f"{kind}: cannot read {text!r} as a number followed by a unit")
            value = float(match.group(1))
            unit = match.group(2) or (default_unit if default_unit is not None else target)
            if _SEPARATOR.match(unit) or _GROUPED.match(unit):
                # "1,200 m" is 1200 m in one country and 1.2 m in another: neither is guessed
                raise UnitError(
                    f"{kind}: {text!r}: write the number with a decimal point and no thousands "
                    f"separator (1200 m, 1.2 m)"
                )
    if not math.isfinite(value):
        raise UnitError(f"{kind}: {text!r} is not a finite number")
    try:
        out = float(convert(value, _in_turns(unit, kind), target))
    except UnitError as exc:
        out = _as_weight(value, unit, kind)
        if out is None:
            raise UnitError(f"{kind} {text!r}: {exc}") from None
    return _finite(out, text, target, kind)


def _finite(out: float, text, unit: str, kind: str | None = None) -> float:
    """``out``, the value of ``text`` in ``unit``, unless converting it overflowed a float
    (``"1.8e305 kN"`` is more newtons than a float holds): then UnitError, not ``inf``."""
    if not math.isfinite(out):
        where = f"{kind}: " if kind else ""
        raise UnitError(
            f"{where}{text!r} is out of range: in {unit or 'the internal unit'} it is more "
            "than a float holds (about 1.8e308)"
        )
    return out


#: Standard gravity [m/s^2]: a weight given in mass units (the rig's "12 t" of WOB, a pipe's
#: "29.8 kg/m") is the force of that mass under it.
STANDARD_GRAVITY = 9.80665
_WEIGHT_KINDS = {"force": "kg", "linear_weight": "kg/m"}


def _as_weight(value: float, unit: str, kind: str) -> float | None:
    mass_unit = _WEIGHT_KINDS.get(kind)
    if mass_unit is None:
        return None
    try:
        return float(convert(value, unit, mass_unit)) * STANDARD_GRAVITY
    except UnitError:
        return None


def unit_for(kind: str, system: str = "si") -> str:
    """The display unit of ``kind`` in a unit system (``"si"``, ``"field"`` or ``"metric"``)."""
    _check_kind(kind)
    if system not in SYSTEMS:
        raise UnitError(f"unknown unit system {system!r}; use one of {', '.join(SYSTEMS)}")
    return SYSTEMS[system][kind]


def convert_quantity(text: str, to_unit: str) -> float:
    """Read a quantity as a scenario file does and give it in ``to_unit``.

    The same reader as the scenarios': mixed fractions (``"8 1/2 in"``, ``"8-1/2 in"``,
    ``"13/32 in"``, ``"8½ in"``), a weight in mass units for a force (``"12 t"`` to
    ``klbf``), the drilling aliases (``"35 kft-lbf"``). A pressure gradient and a density
    convert into each other under standard gravity (``"0.5 psi/ft"`` to ``sg``; ``"1.2 sg"``
    to ``kPa/m``), as mud weights and pore gradients are written both ways.

    Examples
    --------
    >>> round(convert_quantity("8 1/2 in", "mm"), 1)
    215.9
    >>> round(convert_quantity("12 t", "klbf"), 3)
    26.455
    >>> round(convert_quantity("0.5 psi/ft", "sg"), 4)
    1.1533
    """
    return _finite(_converted(text, to_unit), text, to_unit)


def _converted(text: str, to_unit: str) -> float:
    """:func:`convert_quantity` before its overflow check: the four ways it reads ``text``."""
    kind = _target_kind(to_unit)
    if kind == _GRADIENT:
        # a gradient from a density (mud weight, EMW)
        rho = parse_quantity(text, "density")
        return float(convert(rho * STANDARD_GRAVITY, "Pa/m", to_unit))
    if kind == "density":
        try:
            grad = _gradient(text)
        except UnitError:
            grad = None
        if grad is not None:
            return float(from_si(grad / STANDARD_GRAVITY, "density", to_unit))
    if kind is None:
        match = _NUMBER_UNIT.match(str(text))
        if match is None:
            raise UnitError(f"cannot read {text!r} as a number followed by a unit")
        value = float(match.group(1))
        if not math.isfinite(value):
            raise UnitError(f"{text!r} is not a finite number")
        return float(convert(value, match.group(2), to_unit))
    return float(from_si(parse_quantity(text, kind), kind, to_unit))


#: :func:`_target_kind` of a pressure gradient: no kind of :data:`KINDS`, read from a density
_GRADIENT = "gradient"


def _target_kind(to_unit: str) -> str | None:
    """The kind :func:`convert_quantity` reads a quantity as to give it in ``to_unit``: the
    first kind of :data:`KINDS` of its dimension, :data:`_GRADIENT` for a pressure gradient
    (read from a density), None if none."""
    dst = _unit(to_unit)
    if dst.dimensionality == registry.dimensionless.dimensionality:
        # degrees and percent are both pure numbers to pint: an angle only if it is one
        return "angle" if _has_angle(dst) else "dimensionless"
    kind = next(
        (k for k, u in KINDS.items() if u and _unit(u).dimensionality == dst.dimensionality),
        None,
    )
    if kind is None and dst.dimensionality == _unit("Pa/m").dimensionality:
        kind = _GRADIENT
    return kind


def assumed_unit(text: str, to_unit: str) -> str | None:
    """The unit :func:`convert_quantity` reads ``text`` in when it is written without one.

    A bare number (``"12"``, ``"8 1/2"``) is read as a scenario file reads it: in drillsim's
    internal unit of the kind ``to_unit`` measures (a density for a pressure gradient).

    Parameters
    ----------
    text : str
        The quantity as written.
    to_unit : str
        The unit it is converted to.

    Returns
    -------
    str or None
        That internal unit, or None when ``text`` carries its own unit (or the target is a
        pure number such as ``percent``, which a bare number is read as).

    Examples
    --------
    >>> assumed_unit("12", "psi")
    'Pa'
    >>> assumed_unit("12 bar", "psi") is None
    True
    """
    s = str(text)
    frac = _fraction(s)
    if frac is not None:
        if frac.group(4):
            return None
    else:
        match = _NUMBER_UNIT.match(s)
        if match is None or match.group(2):
            return None
    kind = _target_kind(to_unit)
    if kind is None:
        return None
    return KINDS["density" if kind == _GRADIENT else kind] or None


def _gradient(text: str) -> float | None:
    """A pressure gradient [Pa/m] written as text, or None if it is not one."""
    match = _NUMBER_UNIT.match(str(text))
    if match is None or not match.group(2):
        return None
    unit = _unit(match.group(2))
    if unit.dimensionality != _unit("Pa/m").dimensionality:
        return None
    return float(convert(float(match.group(1)), match.group(2), "Pa/m"))


def unit_label(unit: str) -> str:
    """A unit as people write it in a table or a column name: ``kft.lbf``, ``m^3/s``,
    ``deg/30 m``, ``lbf/100ft2``.

    Examples
    --------
    >>> unit_label(unit_for("torque", "field")), unit_label(unit_for("dls", "si"))
    ('kft.lbf', 'deg/30 m')
    """
    return (
        unit.replace("**", "^")
        .replace("*", ".")
        .replace("_per_", "/")
        .replace("deg/30m", "deg/30 m")
    )
