import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drillsim import units


# Exact conversion factors from NIST SP 811 (inch = 0.0254 m, lbf = 4.4482216152605 N,
# US gallon = 3.785411784e-3 m^3, pound = 0.45359237 kg, psi = 6894.757293168 Pa).
@pytest.mark.parametrize(
    ("text", "kind", "expected"),
    [
        ("12.25 in", "length", 12.25 * 0.0254),
        ("10.5 ppg", "density", 10.5 * 0.45359237 / 3.785411784e-3),
        ("650 gpm", "flow_rate", 650 * 3.785411784e-3 / 60.0),
        ("25 klbf", "force", 25e3 * 4.4482216152605),
        ("15 kft.lbf", "torque", 15e3 * 0.3048 * 4.4482216152605),
        ("3000 psi", "pressure", 3000 * 6894.757293168),
        ("1.25 sg", "density", 1250.0),
        ("2200 L/min", "flow_rate", 2.2 / 60.0),
        ("25 kN.m", "torque", 25e3),
        ("120 rpm", "rotary_speed", 120.0),
        ("2 c/s", "rotary_speed", 120.0),
        ("3 deg/100ft", "dls", 3.0 * 30.0 / 30.48),
        ("15 lbf/100ft2", "stress", 15 * 4.4482216152605 / (100 * 0.3048**2)),
        ("0.5 rad", "angle", np.degrees(0.5)),
        ("8 1/2 in", "diameter", 8.5 * 0.0254),
        ("13/32 in", "diameter", 13 / 32 * 0.0254),
        ("9 5/8 in", "diameter", 9.625 * 0.0254),
        # the torque as rig reports write it
        ("35 ft-lbs", "torque", 35 * 0.3048 * 4.4482216152605),
        ("35 kft-lbs", "torque", 35e3 * 0.3048 * 4.4482216152605),
        ("35 ft.lb", "torque", 35 * 0.3048 * 4.4482216152605),
        ("20 kNm", "torque", 20e3),
        ("20 Nm", "torque", 20.0),
        ("20 kN-m", "torque", 20e3),
        ("10 lbm/gal", "density", 10 * 0.45359237 / 3.785411784e-3),
        # units in capitals, as LAS headers write them; read by their lower-case spelling
        ("5 KLBF", "force", 5e3 * 4.4482216152605),
        ("3000 PSI", "pressure", 3000 * 6894.757293168),
        ("10 M", "length", 10.0),
        ("10 F", "length", 3.048),
        ("20 MPA", "pressure", 20e6),
        ("20 MPA.S", "viscosity", 0.02),
        ("20 KNM", "torque", 20e3),
        ("10 PPG", "density", 10 * 0.45359237 / 3.785411784e-3),
        # ... while a unit whose case is its meaning keeps it
        ("20 mPa.s", "viscosity", 0.02),
        ("20 MPa", "pressure", 20e6),
        # the hyphenated spelling of US tubular and hole sizes
        ("8-1/2 in", "diameter", 8.5 * 0.0254),
        ("12-1/4 in", "diameter", 12.25 * 0.0254),
        # sizes as documents print them: a Unicode vulgar fraction, or the fraction slash
        ("8\u00bd in", "diameter", 8.5 * 0.0254),
        ("12 \u00bc in", "diameter", 12.25 * 0.0254),
        ("\u215c in", "diameter", 3 / 8 * 0.0254),
        ('17\u00bd"', "diameter", 17.5 * 0.0254),
        ("9 5\u20448 in", "diameter", 9.625 * 0.0254),
        # the mud report's yield point, its pound a pound-force (API RP 13B-1)
        ("12 lb/100ft2", "stress", 12 * 4.4482216152605 / (100 * 0.3048**2)),
        ("12 lb/100 ft\u00b2", "stress", 12 * 4.4482216152605 / (100 * 0.3048**2)),
        ("12 lb/100 sq ft", "stress", 12 * 4.4482216152605 / (100 * 0.3048**2)),
        ("12 t", "force", 12e3 * 9.80665),
        # as mud reports and LAS headers write them: areas with a digit for the power, the
        # viscosity in "cp" (pint's cup) or "cps" (its cycles a second), "s.g."
        ("0.3313 in2", "area", 0.3313 * 0.0254**2),
        ("2 ft2", "area", 2 * 0.3048**2),
        ("3 ft3/min", "flow_rate", 3 * 0.3048**3 / 60.0),
        ("20 cp", "viscosity", 0.020),
        ("20 cps", "viscosity", 0.020),
        ("20 CPS", "viscosity", 0.020),
        ("1.2 s.g.", "density", 1200.0),
        # the unambiguous tons: the tonne-force, and the short and long tons by name
        ("12 tf", "force", 12e3 * 9.80665),
        ("12 short_ton", "force", 12 * 2000 * 0.45359237 * 9.80665),
        ("12 long_ton", "force", 12 * 2240 * 0.45359237 * 9.80665),
        # the oilfield's shorthands: pipe weight (a pound-mass per foot, weighed under g),
        # ROP, density, and the inch mark
        ("19.5 ppf", "linear_weight", 19.5 * 0.45359237 * 9.80665 / 0.3048),
        ("50 fph", "rop", 50 * 0.3048 / 3600.0),
        ("75 pcf", "density", 75 * 0.45359237 / 0.3048**3),
        ('8.5"', "diameter", 8.5 * 0.0254),
        ("19.5 PPF", "linear_weight", 19.5 * 0.45359237 * 9.80665 / 0.3048),
        ("29.8 kg/m", "linear_weight", 29.8 * 9.80665),
        # turns: a unit without an angle is a rotational frequency (ISO 80000-3: 1 Hz of a
        # shaft is a turn a second), not radians; one with an angle is read as written
        ("2 Hz", "rotary_speed", 120.0),
        ("3000 1/min", "rotary_speed", 3000.0),
        ("2 rev/s", "rotary_speed", 120.0),
        ("10 rad/s", "rotary_speed", 10.0 * 60.0 / (2.0 * math.pi)),
        ("1 Hz/s", "rotary_acceleration", 60.0),
        # a motor's data sheet: 0.16 rev/gal (US gallon, NIST)
        ("0.16 rev/gal", "rev_per_volume", 0.16 / 3.785411784e-3),
        ("0.16 rpm/gpm", "rev_per_volume", 0.16 / 3.785411784e-3),
        ("0.16 1/gal", "rev_per_volume", 0.16 / 3.785411784e-3),
        ("0.5 rev/L", "rev_per_volume", 500.0),
    ],
)
def test_parse_quantity_matches_nist_factors(text, kind, expected):
    # pint's definitions are exact to double precision; 1e-12 relative is rounding only.
    assert units.parse_quantity(text, kind) == pytest.approx(expected, rel=1e-12)


def test_round_trip_through_each_system():
    for system in units.SYSTEMS:
        kinds = ("length", "force", "torque", "pressure", "density", "flow_rate", "rop")
        for kind in (*kinds, "rotary_speed", "rev_per_volume"):
            unit = units.unit_for(kind, system)
            back = units.to_si(units.from_si(1234.5, kind, unit), unit, kind)
            assert back == pytest.approx(1234.5, rel=1e-12), (system, kind)


def test_a_rotary_speed_is_shown_in_turns_too():
    # the reverse of the reading above: 120 rev/min is 2 turns a second, 2 Hz of a shaft
    assert units.from_si(120.0, "rotary_speed", "Hz") == pytest.approx(2.0, rel=1e-12)
    assert units.to_si(2.0, "Hz", "rotary_speed") == pytest.approx(120.0, rel=1e-12)
    # an angle per time is an angular speed: 2 pi rad/s is a turn a second
    assert units.from_si(60.0, "rotary_speed", "rad/s") == pytest.approx(2 * math.pi, rel=1e-12)


def test_bare_number_takes_default_or_internal_unit():
    assert units.parse_quantity(3.0, "length") == 3.0
    assert units.parse_quantity("3", "length", default_unit="ft") == pytest.approx(0.9144)


def test_arrays_convert():
    out = units.convert(np.array([1.0, 2.0]), "ft", "m")
    np.testing.assert_allclose(out, [0.3048, 0.6096], rtol=1e-15)


def test_temperature_offset():
    assert units.parse_quantity("60 degF", "temperature") == pytest.approx(288.7055556, rel=1e-9)


@pytest.mark.parametrize(
    ("text", "kind", "message"),
    [
        ("3 ppg", "length", "dimensions differ"),
        ("3 furlongz", "length", "unknown unit"),
        ("abc", "length", "cannot read"),
        ("nan m", "length", "cannot read"),
        ("3 m", "colour", "unknown quantity kind"),
        # a comma is a thousands separator in one country and a decimal comma in another:
        # neither is guessed (it had read as a unit with a "scaling factor")
        ("1,200 m", "length", "decimal point and no thousands separator"),
        ("1,5 m", "length", "decimal point and no thousands separator"),
        # digits grouped by a space (ISO 80000's style, a no-break or thin space as word
        # processors write it) or an apostrophe (Swiss): read as a unit "000 m" before
        ("1 000 m", "length", "decimal point and no thousands separator"),
        ("12\u202f500 ft", "length", "decimal point and no thousands separator"),
        ("2\u00a0000.5 ft", "length", "decimal point and no thousands separator"),
        ("1'000 m", "length", "decimal point and no thousands separator"),
        ("8 1/0 in", "diameter", "a fraction over zero"),
        # a "ton" is 2,000 lb, 2,240 lb or a tonne by who writes it (pint took the short ton:
        # 10 % under the tonne a rig's "10 tons" of WOB most often means); "mt" was pint's
        # millitonne (1 kg) where a metric ton is meant; "T" and "MT" the (mega)tesla
        ("10 tons", "force", "a short ton .* a long ton .* a tonne elsewhere"),
        ("10 TON", "force", "a short ton"),
        ("10 mt", "mass", "a millitonne"),
        ("10 MT", "force", "megatesla"),
        ("10 T", "force", "the tesla .* write t \\(tonne\\)"),
    ],
)
def test_bad_units_are_clear_errors(text, kind, message):
    with pytest.raises(units.UnitError, match=message):
        units.parse_quantity(text, kind)


def test_a_unit_that_starts_with_a_digit_is_not_read_as_grouped_digits():
    # "3000 1/min" is 3000 turns a minute, not 3,0001 of something: the grouping check above
    # takes three digits after the space, and a unit may start with one
    assert units.parse_quantity("3000 1/min", "rotary_speed") == pytest.approx(3000.0)


def test_unknown_system():
    with pytest.raises(units.UnitError, match="unknown unit system"):
        units.unit_for("length", "imperial-ish")


def test_metric_linear_weight_is_shown_as_mass_per_length():
    # 5 in 19.5 lb/ft drill pipe is listed as 29.02 kg/m in metric tables (API 5DP nominal
    # weights); the metric display unit of linear_weight is kg/m, a mass that weighs the value.
    n_per_m = units.parse_quantity("19.5 lbf/ft", "linear_weight")
    shown = units.from_si(n_per_m, "linear_weight", units.unit_for("linear_weight", "metric"))
    assert float(shown) == pytest.approx(29.02, abs=0.01)  # the table's rounding
    # back again: 29.02 is 29.0196 rounded to 0.01 kg/m, 1.4e-4 relative; 5e-4 covers it
    assert units.to_si(29.02, "kg/m", "linear_weight") == pytest.approx(n_per_m, rel=5e-4)
    with pytest.raises(units.UnitError, match="linear_weight"):
        units.from_si(100.0, "linear_weight", "kg")


# -- fuzz: what a person types gives a finite number or a UnitError (300 examples) --
QUANTITY_TEXT = st.one_of(
    st.text(max_size=20),
    st.builds(
        lambda n, u: f"{n} {u}",
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(), st.just("1/0")),
        st.sampled_from(
            [
                "m",
                "ft",
                "in",
                "MPa",
                "psi",
                "sg",
                "ppg",
                "kN",
                "klbf",
                "t",
                "rpm",
                "L/min",
                "gpm",
                "deg",
                "furlong",
                "parsec",
                "m/s**2",
                "",
                "%",
                "m m",
            ]
        ),
    ),
)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(text=QUANTITY_TEXT, kind=st.sampled_from(sorted(units.KINDS)))
def test_parse_quantity_gives_a_finite_number_or_a_unit_error(text, kind):
    try:
        value = units.parse_quantity(text, kind)
    except ValueError as exc:  # UnitError is a ValueError: it names the text and the kind
        assert str(exc)
        return
    assert isinstance(value, float) and math.isfinite(value), (text, kind, value)


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        # finite as written, more than a float holds once converted: 1.8e305 kN is 1.8e308 N,
        # over the largest double (1.7976931348623157e308); the mass is read as a weight
        ("1.797693134862316e+305 kN", "force"),
        ("1e308 klbf", "force"),
        ("1e305 t", "force"),
        ("1e308 km", "length"),
    ],
)
def test_a_quantity_that_overflows_in_the_internal_unit_is_an_error_not_inf(text, kind):
    with pytest.raises(units.UnitError, match=rf"{kind}: .*out of range"):
        units.parse_quantity(text, kind)


@pytest.mark.parametrize(
    ("text", "to"),
    [("1e306 kN", "lbf"), ("1e307 sg", "psi/ft"), ("1e305 psi/ft", "sg"), ("1e300 m", "nm")],
)
def test_convert_quantity_refuses_a_result_over_a_float(text, to):
    # the four ways convert_quantity reads: a kind, a gradient from a density, a density
    # from a gradient, a unit of no kind (nanometres)
    with pytest.raises(units.UnitError, match="out of range"):
        units.convert_quantity(text, to)


@pytest.mark.parametrize("cache", ["writable", "unusable"])
def test_the_registry_is_the_same_with_its_cache_or_without(tmp_path, cache):
    # pint's parsed definitions are cached in the user's cache folder; a folder that cannot
    # be made (here under a file) leaves the registry parsed as before, with no error
    import os
    import subprocess
    import sys

    blocker = tmp_path / "a-file"
    blocker.write_text("")
    folder = tmp_path / "cache" if cache == "writable" else blocker / "below-a-file"
    code = (
        "from drillsim.units import parse_quantity as q; "
        "print(q('12.25 in', 'length'), q('10.5 ppg', 'density'), q('650 gpm', 'flow_rate'))"
    )
    env = {**os.environ, "XDG_CACHE_HOME": str(folder)}
    outs = [
        subprocess.run(
            [sys.executable, "-W", "error", "-c", code],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
        for _ in range(2)  # the first fills the cache, the second reads it
    ]
    # by hand: 12.25 x 0.0254 m; 10.5 x 0.45359237 kg / 3.785411784e-3 m^3; 650 x
    # 3.785411784e-3 m^3 / 60 s (exact definitions of the inch, pound and US gallon)
    expected = [12.25 * 0.0254, 10.5 * 0.45359237 / 3.785411784e-3, 650 * 3.785411784e-3 / 60]
    for out in outs:
        # 1e-12: the registry's factors against the hand's, both exact definitions
        assert [float(x) for x in out] == pytest.approx(expected, rel=1e-12)
    if cache == "writable":
        assert any((folder / "pint").iterdir())  # the cache was used


@pytest.mark.parametrize(
    ("text", "to", "unit"),
    [
        ("12", "psi", "Pa"),  # a bare number is read in drillsim's unit of the target's kind
        ("8 1/2", "mm", "m"),  # a bare fraction too
        ("12", "psi/ft", "kg/m**3"),  # a gradient is converted from a density
        ("12", "rad", "deg"),  # survey angles are degrees inside drillsim
        ("12 bar", "psi", None),  # a quantity with its unit is read in that unit
        ("8 1/2 in", "mm", None),
        ("0.5", "percent", None),  # a pure number needs no unit
    ],
)
def test_the_unit_a_bare_number_is_read_in(text, to, unit):
    assert units.assumed_unit(text, to) == unit


def test_a_bare_number_to_percent_is_a_pure_number_not_degrees():
    # pint holds degrees and percent both dimensionless, and the first kind of that
    # dimension was the angle: "0.5" to percent came out as 0.5 deg = 0.873 percent. A
    # fraction of one is 50 percent by the definition of percent (1 % = 0.01)
    assert units.convert_quantity("0.5", "percent") == pytest.approx(50.0, rel=1e-12)
    # an angle written as one still converts as an angle: 90 deg = pi/2 rad = 157.08 %
    assert units.convert_quantity("90 deg", "percent") == pytest.approx(
        math.pi / 2 * 100.0, rel=1e-12
    )
    assert units.convert_quantity("12", "rad") == pytest.approx(math.radians(12.0), rel=1e-12)
