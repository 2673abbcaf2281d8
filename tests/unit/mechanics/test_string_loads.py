import math

import numpy as np
import pytest

from drillsim.drillstring import Component, DrillString
from drillsim.mechanics import StringModel, vertical_survey
from drillsim.mechanics.string_loads import FrictionTrials
from drillsim.trajectory import Target, TieIn, plan_trajectory
from drillsim.wellbore import Wellbore
from drillsim.wells import default_well

G = 9.80665


def simple_string(length=3000.0):
    return DrillString(
        (
            Component("collar", 0.1651, 0.0714, 100.0),
            Component(
                "drill_pipe", 0.127, 0.1086, length, tool_joint_od=0.1683, tool_joint_length=0.8
            ),
        )
    )


def test_vertical_hookload_is_buoyed_weight_in_every_off_bottom_mode():
    string = simple_string()
    wb = Wellbore.simple(500.0, 0.2205, 0.2159)
    model = StringModel(vertical_survey(2000.0), string, wb, 1200.0)
    s = string.to_depth(2000.0)
    expected = sum(
        c.weight_in_air * c.length * (1 - 1200.0 / c.material.density) for c in s.components
    )
    for mode in ("pickup", "slackoff", "rotating"):
        # same mud inside and out: Archimedes gives w_air (1 - rho_m / rho_s) exactly
        assert model.loads(2000.0, mode).hookload == pytest.approx(expected, rel=1e-12)


def test_geometry_splits_at_component_and_casing_boundaries():
    model = StringModel(
        vertical_survey(1500.0, 100.0),
        simple_string(),
        Wellbore.simple(1234.5, 0.2205, 0.2159),
        1100.0,
    )
    g = model.geometry(1500.0)
    assert 1234.5 in g.md and 1400.0 in g.md
    assert np.diff(g.md).max() <= 30.0 + 1e-9
    assert g.friction[g.md[:-1] < 1234.5].max() == pytest.approx(0.25)
    assert g.friction[g.md[:-1] >= 1234.5].min() == pytest.approx(0.35)


def test_bit_below_last_station_extends_straight():
    model = StringModel(
        vertical_survey(1000.0), simple_string(), Wellbore.simple(500.0, 0.2205, 0.2159), 1100.0
    )
    assert model.geometry(1100.0).md[-1] == pytest.approx(1100.0)


def test_max_wob_is_the_helical_onset():
    w = default_well()
    model = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density)
    td = w.plan.total_depth
    wob = model.max_wob(td, "sliding")
    assert 0.0 < wob < 2e6
    assert not model.buckling(td, "sliding", wob * 0.99).helical.any()
    assert model.buckling(td, "sliding", wob * 1.01).helical.any()


@pytest.mark.parametrize(("mode", "tob"), [("drilling", 0.0), ("drilling", 8e3), ("sliding", 4e3)])
def test_max_wob_is_the_helical_onset_to_two_newtons(mode, tob):
    # the search runs the kernel alone at each trial: the onset it finds is the one
    # buckling() -- the whole torque & drag and the limits, checked -- gives, to the 1 N the
    # search is asked for (2 N either side: its tolerance and round-off)
    w = default_well()
    model = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density)
    for depth in (1500.0, w.plan.total_depth):
        wob = model.max_wob(depth, mode, tob=tob)
        assert 0.0 < wob < 2e6
        assert not model.buckling(depth, mode, wob - 2.0, tob).helical.any()
        assert model.buckling(depth, mode, wob + 2.0, tob).helical.any()
    with pytest.raises(ValueError, match="tob"):
        model.max_wob(depth, mode, tob=math.nan)


def test_max_wob_on_a_geometry_given_is_the_geometry_it_would_build():
    # the simulator passes the geometry it built for the bucket: the same limit as when
    # max_wob builds it; a geometry of another depth is what it computes on
    w = default_well()
    model = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density)
    td = w.plan.total_depth
    assert model.max_wob(td, "sliding", geometry=model.geometry(td)) == model.max_wob(td, "sliding")
    shallower = model.max_wob(td, "sliding", geometry=model.geometry(1500.0))
    assert shallower == model.max_wob(1500.0, "sliding") != model.max_wob(td, "sliding")


def test_broomstick_is_ordered():
    w = default_well()
    model = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density)
    depths = np.array([1000.0, 2000.0, 3000.0])
    b = model.broomstick(depths, [0.1, 0.3])
    assert np.all(b["pickup"][1] > b["pickup"][0])
    assert np.all(b["slackoff"][1] < b["slackoff"][0])
    np.testing.assert_allclose(b["rotating"][0], b["rotating"][1], rtol=1e-12)


def test_calibration_recovers_a_known_friction(rng):
    plan = plan_trajectory(TieIn(), [Target(1800.0, 1200.0, 0.0)], 3.0, hold_before=400.0)
    wb = Wellbore.simple(800.0, 0.2205, 0.2159, 0.3, 0.3)
    model = StringModel(plan.survey, simple_string(), wb, 1200.0)
    depths = np.linspace(1000.0, plan.total_depth, 12)
    true = np.array([model.loads(d, "pickup", friction=0.27).hookload for d in depths])
    noisy = true + rng.normal(0.0, 2e3, depths.size) + 2.5e5  # sensor noise + block weight
    cal = model.calibrate_friction(depths, noisy, "pickup", fit_offset=True)
    # 2 kN noise on ~1 MN readings moves the fit by well under 0.01 in friction factor
    assert cal.friction == pytest.approx(0.27, abs=0.01)
    assert cal.offset == pytest.approx(2.5e5, rel=0.02)
    assert cal.rms_error < 3e3


def test_calibration_models_each_bit_depth_once_however_many_readings_it_has(rng, monkeypatch):
    # a trip log reads the hookload many times at one depth; ten copies of each reading give
    # the same mean squared residual at every trial friction, so the same fit, and the string
    # is modelled as often as for one copy (before, ten times as often)
    plan = plan_trajectory(TieIn(), [Target(1800.0, 1200.0, 0.0)], 3.0, hold_before=400.0)
    wb = Wellbore.simple(800.0, 0.2205, 0.2159, 0.3, 0.3)
    model = StringModel(plan.survey, simple_string(), wb, 1200.0)
    depths = np.linspace(1000.0, plan.total_depth, 6)
    hook = np.array([model.loads(d, "pickup", friction=0.25).hookload for d in depths])
    hook = hook + rng.normal(0.0, 2e3, depths.size)
    calls = []
    surface = FrictionTrials.surface
    monkeypatch.setattr(
        FrictionTrials, "surface", lambda *a, **k: calls.append(1) or surface(*a, **k)
    )
    once = model.calibrate_friction(depths, hook, "pickup")
    n_once = len(calls)
    calls.clear()
    tenfold = model.calibrate_friction(np.repeat(depths, 10), np.repeat(hook, 10), "pickup")
    assert len(calls) == n_once > 0
    # the same fit: only the mean's rounding over ten copies differs (1e-9 of the friction)
    assert tenfold.friction == pytest.approx(once.friction, rel=1e-9)
    assert tenfold.n_points == 60 and once.n_points == 6


def test_friction_trials_are_the_string_models_loads_to_the_bit():
    # a fit's path (the geometry checked once, the kernel alone per trial) against loads()
    plan = plan_trajectory(TieIn(), [Target(1800.0, 1200.0, 0.0)], 3.0, hold_before=400.0)
    wb = Wellbore.simple(800.0, 0.2205, 0.2159, 0.3, 0.3)
    model = StringModel(plan.survey, simple_string(), wb, 1200.0)
    d = 0.9 * plan.total_depth
    g = model.geometry(d)
    per_course = np.where(g.cased, 0.18, 0.33)
    for mode, wob, tob in (("pickup", 0.0, 0.0), ("rotating", 0.0, 0.0), ("drilling", 8e4, 4e3)):
        trials = model.friction_trials(d, mode, geometry=g)
        for fr in (0.0, 0.21, 1.0, per_course):
            want = model.loads(d, mode, wob, tob, friction=fr)
            assert trials.surface(fr, wob, tob) == (want.hookload, want.surface_torque)
    assert model.friction_trials(d, "slackoff").surface(0.3) == (
        model.loads(d, "slackoff", friction=0.3).hookload,
        model.loads(d, "slackoff", friction=0.3).surface_torque,
    )
    # bad input named as loads() names it
    with pytest.raises(ValueError, match="friction"):
        trials.surface(1.2)
    with pytest.raises(ValueError, match="friction"):
        trials.surface(np.full(3, 0.2))  # not one per course
    with pytest.raises(ValueError, match="wob"):
        trials.surface(0.2, math.nan)
    with pytest.raises(ValueError, match="mode must be one of"):
        model.friction_trials(d, "hovering")


def test_string_that_does_not_fit_is_an_error():
    fat = DrillString(
        (Component("collar", 0.25, 0.07, 100.0), Component("drill_pipe", 0.127, 0.1086, 1000.0))
    )
    model = StringModel(vertical_survey(800.0), fat, Wellbore.simple(300.0, 0.2205, 0.2159), 1100.0)
    with pytest.raises(ValueError, match="does not fit"):
        model.geometry(800.0)


def test_floating_string_is_an_error():
    alu = DrillString((Component("drill_pipe", 0.127, 0.1086, 1000.0, linear_weight=30.0),))
    model = StringModel(vertical_survey(800.0), alu, Wellbore.simple(300.0, 0.2205, 0.2159), 2500.0)
    with pytest.raises(ValueError, match="floats"):
        model.geometry(800.0)


def test_calibrate_needs_a_moving_mode():
    model = StringModel(
        vertical_survey(800.0), simple_string(), Wellbore.simple(300.0, 0.2205, 0.2159), 1100.0
    )
    with pytest.raises(ValueError, match="pickup"):
        model.calibrate_friction([500.0], [1e5], "rotating")
    assert math.isfinite(model.loads(500.0, "rotating").hookload)


@pytest.mark.parametrize(
    ("depth", "step", "says"),
    [
        (-1.0, 30.0, "depth must be in"),
        (0.0, 30.0, "depth"),
        (np.nan, 30.0, "depth"),
        (100.0, 0.0, "step"),
    ],
)
def test_a_vertical_survey_to_no_depth_or_at_no_step_is_refused(depth, step, says):
    # -1 m gave a one-station "well" at -1 m, a NaN numpy's arange error, a zero step its
    # division by zero
    with pytest.raises(ValueError, match=says):
        vertical_survey(depth, step)
