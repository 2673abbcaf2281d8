"""Pipe-body strength against the API 5DP / RP 7G tables, and the string loads that use it."""

import pytest

from drillsim.analysis import string_loads
from drillsim.mechanics import GRADES, tensile_yield, torsional_yield

LBF = 4.4482216152605  # N (NIST SP 811, exact)
FT_LBF = 1.3558179483314  # N.m
IN = 0.0254


@pytest.mark.parametrize(
    ("grade", "tension_lbf", "torsion_ftlbf"),
    [
        # API 5DP / RP 7G, new pipe, 5 in 19.50 lb/ft (4.276 in ID): minimum tensile and
        # torsional yield of the pipe body. The tables round tension to 10 lbf and torsion to
        # 100 ft.lbf.
        ("E-75", 395_600, 41_200),
        ("G-105", 553_830, 57_700),
        ("S-135", 712_070, 74_100),
    ],
)
def test_pipe_body_yield_of_5in_19_5_drill_pipe(grade, tension_lbf, torsion_ftlbf):
    od, idd = 5.0 * IN, 4.276 * IN
    assert tensile_yield(od, idd, GRADES[grade]) / LBF == pytest.approx(tension_lbf, abs=10)
    assert torsional_yield(od, idd, GRADES[grade]) / FT_LBF == pytest.approx(torsion_ftlbf, abs=100)


def test_the_load_table_uses_the_yield_over_the_design_factor():
    loads = string_loads("default", mode="pickup", design_factor=1.3)
    surface = loads.table.iloc[0]
    expected = 712_070 * LBF / 1.3  # the built-in S-135 pipe at the top of the string
    # the table's 712,070 lbf is rounded to 10 lbf: 1.4e-5 relative at most
    assert surface["tensile_limit [N]"] == pytest.approx(expected, rel=1e-4)
    margin = surface["tensile_limit [N]"] - loads.pickup_hookload
    assert loads.overpull_margin == pytest.approx(margin, rel=1e-12)
    # the pick-up hookload at surface is the top course's tension
    assert surface["tension [N]"] == pytest.approx(loads.pickup_hookload, rel=1e-9)
    with pytest.raises(ValueError, match="design_factor"):
        string_loads("default", design_factor=0.8)
    # a WOB or TOB out of range is named, never a table of loads from it
    for kwargs, name in (({"wob": -50e3}, "wob"), ({"wob": 1e9}, "wob"), ({"tob": -1.0}, "tob")):
        with pytest.raises(ValueError, match=rf"^{name} must be in"):
            string_loads("default", **kwargs)


def test_the_make_up_torque_limit_is_the_rp7g_value_for_the_built_in_tool_joints():
    # API RP 7G (16th ed., Table 10; A.8 Farr equation, 120,000 psi tool-joint steel, 0.08
    # thread-compound friction): 5 in 19.50 lb/ft S-135 on NC50 6 5/8 x 3 1/4 in joints has a
    # joint torsional yield of 51,200 ft.lbf and a recommended make-up torque of 30,700 ft.lbf
    # (60 % of it), as the manufacturers' performance sheets for this assembly print them
    rp7g_makeup, rp7g_joint_yield = 30_700, 51_200
    assert rp7g_makeup / rp7g_joint_yield == pytest.approx(0.6, abs=0.001)  # RP 7G's 60 %
    loads = string_loads("default", mode="drilling", wob=100e3, tob=5e3)
    pipe = loads.table[loads.table["component"] == "5 in 19.5 ppf S-135"]
    # the body's torsional yield (74,100 ft.lbf) is above the joint's make-up: a string is
    # not turned past the torque its joints were made up to, so the make-up is the limit
    assert pipe["torque_limit [N.m]"].to_numpy() == pytest.approx(rp7g_makeup * FT_LBF, rel=1e-9)
    body = torsional_yield(5.0 * IN, 4.276 * IN, GRADES["S-135"]) / FT_LBF
    assert body == pytest.approx(74_100, abs=100)
    # a design factor on the body does not lift the limit above the make-up either
    strict = string_loads("default", mode="drilling", wob=100e3, tob=5e3, design_factor=3.0)
    top = strict.table.iloc[0]
    assert top["torque_limit [N.m]"] == pytest.approx(
        min(74_090 / 3.0, rp7g_makeup) * FT_LBF, rel=2e-3
    )
