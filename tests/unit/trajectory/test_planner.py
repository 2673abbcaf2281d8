import math

import numpy as np
import pytest

from drillsim.trajectory import (
    Target,
    TieIn,
    UnreachableTargetError,
    minimum_curvature,
    plan_trajectory,
)

TARGETS = [
    Target(1500.0, 500.0, 200.0),
    Target(2050.0, 1250.0, 650.0),
    Target(2500.0, 1500.0, 800.0),
]


def at_md(plan, md):
    return plan.survey.interpolate([md]).positions[0]


def test_plan_passes_through_every_target_within_dls():
    plan = plan_trajectory(TieIn(), TARGETS, 3.0, hold_before=600.0, hold_after=50.0)
    for tgt, md in zip(plan.targets, plan.target_md, strict=True):
        # the construction is exact; 1e-6 m allows the rounding of ~100 arc stations
        np.testing.assert_allclose(at_md(plan, md), tgt.position, atol=1e-6)
    # never above the limit (1e-9 deg/30 m is the rounding of the DLS computation)
    assert plan.survey.dls.max() <= 3.0 + 1e-9
    kinds = [s.kind for s in plan.sections]
    assert kinds[0] == "tangent" and kinds.count("arc") == 3


def test_plan_from_an_inclined_tie_in():
    tie = TieIn(md=1000.0, tvd=950.0, north=150.0, east=-20.0, inc=25.0, azi=350.0)
    plan = plan_trajectory(tie, [Target(1800.0, 600.0, 300.0)], 4.0)
    assert plan.survey.inc[0] == pytest.approx(25.0)
    np.testing.assert_allclose(at_md(plan, plan.target_md[0]), [600.0, 300.0, 1800.0], atol=1e-6)


def test_survey_of_plan_agrees_with_independent_minimum_curvature():
    plan = plan_trajectory(TieIn(), TARGETS[:1], 2.5, hold_before=300.0)
    again = minimum_curvature(plan.survey.md, plan.survey.inc, plan.survey.azi)
    np.testing.assert_allclose(again.positions, plan.survey.positions, atol=1e-9)


def test_target_straight_ahead_needs_no_arc():
    plan = plan_trajectory(TieIn(inc=30.0, azi=90.0), [Target(866.0254037844386, 0.0, 500.0)], 3.0)
    assert [s.kind for s in plan.sections] == ["tangent"]
    assert plan.target_md[0] == pytest.approx(1000.0, rel=1e-9)


def test_unreachable_target_reports_required_dls():
    target = Target(200.0, 400.0, 0.0)
    with pytest.raises(UnreachableTargetError) as info:
        plan_trajectory(TieIn(), [target], 3.0)
    need = info.value.required_dls
    assert need > 3.0
    assert info.value.closest_approach > 0.0
    assert "cannot be reached" in str(info.value)
    # The reported DLS is the boundary: just above it plans, just below it does not.
    plan_trajectory(TieIn(), [target], need * 1.001)
    with pytest.raises(UnreachableTargetError):
        plan_trajectory(TieIn(), [target], need * 0.999)


def test_required_dls_matches_geometry():
    # Target at horizontal offset b and depth a from a vertical start: the arc through it
    # tangent to vertical at the origin has R = (a^2 + b^2) / (2 b).
    a, b = 300.0, 400.0
    with pytest.raises(UnreachableTargetError) as info:
        plan_trajectory(TieIn(), [Target(a, b, 0.0)], 1.0)
    r = (a * a + b * b) / (2 * b)
    assert info.value.required_dls == pytest.approx(math.degrees(30.0 / r), rel=1e-9)


@pytest.mark.parametrize("dls", [0.0, -1.0, 61.0, math.nan])
def test_bad_dls(dls):
    with pytest.raises(ValueError, match="dls_max"):
        plan_trajectory(TieIn(), TARGETS, dls)


def test_no_targets():
    with pytest.raises(ValueError, match="at least one target"):
        plan_trajectory(TieIn(), [], 3.0)


def test_targets_and_tie_ins_name_a_bad_coordinate():
    # a NaN target once read as "cannot be reached within dls_max", and a NaN radius passed
    with pytest.raises(ValueError, match=r"^tvd must be finite"):
        Target(float("nan"), 0.0, 0.0)
    with pytest.raises(ValueError, match=r"^radius must be"):
        Target(1000.0, 0.0, 0.0, radius=-5.0)
    with pytest.raises(ValueError, match=r"^inc must be in"):
        TieIn(inc=200.0)
