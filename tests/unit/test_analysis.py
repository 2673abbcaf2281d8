"""drillsim.analysis: the engineering tables' checks of their arguments, and what the hole
cleaning table says of each annulus section."""

import numpy as np
import pytest

from drillsim.analysis import hole_cleaning, string_loads


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"rop": -1e-3}, "rop"),
        ({"rop": float("nan")}, "rop"),
        ({"rop": 5e-3, "flow_rate": -0.01}, "flow_rate"),
        ({"rop": 5e-3, "flow_rate": float("nan")}, "flow_rate"),
        ({"rop": 5e-3, "flow_rate": 10.0}, "flow_rate"),  # 600,000 L/min
        ({"rop": 5e-3, "rpm": -10.0}, "rpm"),
        ({"rop": 5e-3, "rpm": 0.0}, "rpm"),  # the cuttings' size is 60 ROP / RPM
        ({"rop": 5e-3, "bit_depth": -5.0}, "bit_depth"),
        ({"rop": 5e-3, "cuttings_concentration": 0.0}, "cuttings_concentration"),
    ],
)
def test_hole_cleaning_names_a_bad_argument(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} must be"):
        hole_cleaning("short", **kwargs)


def test_hole_cleaning_cleans_where_the_mud_rises_faster_than_it_must():
    # 20 m/h at the roadmap's flow and speed in the short well: each section's verdict is
    # its annular velocity against its minimum, and a quarter of the flow cleans less
    rop = 20.0 / 3600.0
    full = hole_cleaning("short", rop)
    assert len(full) >= 2
    v, v_min = full["annular_velocity [m/s]"], full["minimum_velocity [m/s]"]
    np.testing.assert_array_equal(full["cleans"], v >= v_min)
    q = float(full["minimum_flow_rate [m^3/s]"].max())
    starved = hole_cleaning("short", rop, flow_rate=0.5 * q)
    assert not starved["cleans"].all()
    # the minimum flow is the section's minimum velocity over its annulus: it does not move
    # with the flow asked for, only the verdict does (the viscosity is taken at v_min; the
    # same arithmetic both times, so 1e-9 is rounding)
    np.testing.assert_allclose(
        starved["minimum_flow_rate [m^3/s]"], full["minimum_flow_rate [m^3/s]"], rtol=1e-9
    )


def test_string_loads_names_a_bad_wob_or_tob():
    for kwargs, name in (({"wob": -1.0}, "wob"), ({"tob": 3e5}, "tob")):
        with pytest.raises(ValueError, match=rf"^{name} must be in"):
            string_loads("short", **kwargs)


def test_a_full_gauge_course_has_no_helical_limit():
    # the bit is the hole's size: no clearance to buckle into, and the formula's number for
    # it (22,980 kN on the built-in well) is none; the pipe above keeps its finite limit
    tab = string_loads("default", mode="drilling", wob=100e3).table
    bit = tab.iloc[-1]  # the course at the bottom
    assert "PDC bit" in bit["component"] and np.isinf(bit["helical_limit [N]"])
    assert np.isfinite(tab.iloc[-2]["helical_limit [N]"])  # the RSS above it has clearance
    pipe = tab[tab["component"].str.contains("S-135")]
    assert np.isfinite(pipe["helical_limit [N]"]).all()
    assert (pipe["helical_limit [N]"] > 1e4).all()  # over 10 kN: the 5 in pipe's order
