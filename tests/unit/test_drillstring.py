import math

import pytest

from drillsim.drillstring import STEEL, Component, DrillString, buoyed_weight


def test_weight_from_material_and_tool_joints():
    c = Component(
        "drill_pipe",
        0.127,
        0.1086,
        100.0,
        tool_joint_od=0.1683,
        tool_joint_length=0.9,
        joint_length=9.0,
    )
    body = math.pi / 4 * (0.127**2 - 0.1086**2)
    tj = math.pi / 4 * (0.1683**2 - 0.1086**2)
    assert c.steel_area == pytest.approx(0.9 * body + 0.1 * tj)
    assert c.weight_in_air == pytest.approx(STEEL.density * 9.80665 * c.steel_area)
    assert c.contact_radius == pytest.approx(0.1683 / 2)


def test_buoyancy_factor_form():
    a_s, a_i = 0.004, 0.009
    w = STEEL.density * 9.80665 * a_s
    assert buoyed_weight(w, a_s, a_i, 1200.0) == pytest.approx(w * (1 - 1200.0 / 7850.0))
    # lighter mud inside than outside: the pipe is lighter still by (rho_o - rho_i) g A_i
    assert buoyed_weight(w, a_s, a_i, 1200.0, 1000.0) == pytest.approx(
        w * (1 - 1200.0 / 7850.0) - 200.0 * 9.80665 * a_i
    )


def test_to_depth_sizes_the_top_component():
    s = DrillString(
        (Component("collar", 0.16, 0.07, 100.0), Component("drill_pipe", 0.127, 0.1086, 10.0))
    )
    assert s.to_depth(2500.0).length == pytest.approx(2500.0)
    short = s.to_depth(60.0)
    assert short.length == pytest.approx(60.0) and len(short.components) == 1


def test_sample_along_string():
    s = DrillString(
        (Component("collar", 0.16, 0.07, 100.0), Component("drill_pipe", 0.127, 0.1086, 900.0))
    )
    p = s.sample([10.0, 99.0, 101.0, 5000.0])
    assert list(p.component) == [0, 0, 1, 1]
    assert p.od[0] == 0.16 and p.od[3] == 0.127


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"od": 0.1, "id": 0.12}, "must be smaller than od"),
        ({"od": -0.1}, "od must be in"),
        ({"length": 0.0}, "length must be in"),
        ({"tool_joint_od": 0.1}, "tool_joint_od"),
        ({"linear_weight": -5.0}, "linear_weight"),
    ],
)
def test_bad_component(kwargs, message):
    args = {"kind": "drill_pipe", "od": 0.127, "id": 0.1086, "length": 10.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Component(**args)


def test_empty_string():
    with pytest.raises(ValueError, match="at least one component"):
        DrillString(())


def test_axial_stiffness_is_springs_in_series():
    from drillsim.drillstring import STEEL, Component, DrillString, axial_stiffness

    pipe = Component("drill_pipe", 0.127, 0.1086, 2000.0)
    collar = Component("collar", 0.165, 0.0714, 100.0)
    s = DrillString((collar, pipe))
    e = STEEL.youngs_modulus
    expected = 1.0 / (100.0 / (e * collar.steel_area) + 1900.0 / (e * pipe.steel_area))
    assert axial_stiffness(s, 2000.0) == pytest.approx(expected, rel=1e-12)
    # a longer string is softer, in proportion to the pipe's share
    assert axial_stiffness(s, 3000.0) < axial_stiffness(s, 2000.0)


def test_a_material_names_a_bad_property():
    from drillsim.drillstring import Material

    with pytest.raises(ValueError, match=r"^youngs_modulus must be finite"):
        Material(7850.0, float("nan"), 0.3)
    with pytest.raises(ValueError, match=r"^poisson_ratio must be in"):
        Material(7850.0, 207e9, 0.5)  # incompressible: no shear modulus to speak of


def test_a_tool_joint_names_a_bad_size():
    base = {"kind": "drill_pipe", "od": 0.127, "id": 0.1086, "length": 100.0}
    with pytest.raises(ValueError, match=r"tool_joint_od must be finite"):
        Component(**base, tool_joint_od=float("nan"))
    with pytest.raises(ValueError, match=r"tool_joint_length must be finite"):
        Component(**base, tool_joint_od=0.168, tool_joint_length=float("nan"))
    with pytest.raises(ValueError, match=r"tool_joint_id .* must be smaller than tool_joint_od"):
        Component(**base, tool_joint_od=0.168, tool_joint_id=0.2)
