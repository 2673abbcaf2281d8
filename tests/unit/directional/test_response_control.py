import math

import numpy as np
import pytest

from drillsim.directional.control import PIAttitudeController, SteeringAreas, loop_margins
from drillsim.directional.response import advance_direction, tool_response_rates
from drillsim.directional.toolface import high_side_to_tool
from drillsim.trajectory import tangent


def inc_azi(t):
    return (math.degrees(math.acos(t[2])), math.degrees(math.atan2(t[1], t[0])) % 360.0)


def test_rates_follow_the_seed():
    rop, dls = 30 / 3600, 4.0
    dinc, dazi, dtf = tool_response_rates(30.0, 0.0, 40.0, 0.5, rop, dls, toolface_lag=20.0)
    assert dinc == pytest.approx(rop / 30 * 0.5 * dls)  # all the curvature builds at TF 0
    assert dazi == pytest.approx(0.0, abs=1e-15)
    assert dtf == pytest.approx(40.0 / 20.0)
    _, dazi, _ = tool_response_rates(30.0, 90.0, 90.0, 1.0, rop, dls)
    # azimuth rate is the curvature over sin(Inc): twice as fast at 30 deg
    assert dazi == pytest.approx(rop / 30 * dls / 0.5)
    with pytest.raises(ValueError, match="near vertical"):
        tool_response_rates(0.0, 0.0, 0.0, 1.0, rop, dls)


def test_vector_form_agrees_with_the_rates_and_is_smooth_through_vertical():
    # at 30 deg, 1 m at TF 90 (right) with SR 1 and DLS 3: azimuth grows by the rate x time
    t0 = tangent(30.0, 100.0)
    t1 = advance_direction(t0, 1.0, 1.0, 3.0, 90.0)
    inc1, azi1 = inc_azi(t1)
    assert azi1 - 100.0 == pytest.approx(3.0 / 30.0 / 0.5, rel=1e-3)
    assert inc1 == pytest.approx(30.0, abs=1e-3)
    # from vertical, magnetic toolface 90 (east) kicks off towards azimuth 90; past 5 deg the
    # toolface is gravity toolface, and 0 (high side) builds on in the same direction
    t = np.array([0.0, 0.0, 1.0])
    steps = 0
    while inc_azi(t)[0] < 5.0:
        t = advance_direction(t, 1.0, 1.0, 3.0, 90.0)
        steps += 1
    assert steps == pytest.approx(50, abs=1)  # 5 deg at 3 deg/30 m
    for _ in range(50):
        t = advance_direction(t, 1.0, 1.0, 3.0, 0.0)
    inc, azi = inc_azi(t)
    assert inc == pytest.approx(10.0, abs=0.15) and azi == pytest.approx(90.0, abs=0.5)


def test_walk_and_drop_act_per_length():
    t0 = tangent(60.0, 0.0)
    t1 = advance_direction(t0, 30.0, 0.0, 3.0, 0.0, walk=1.0)
    assert inc_azi(t1)[1] == pytest.approx(1.0, rel=1e-2)  # 1 deg/30 m of walk over 30 m
    t2 = advance_direction(t0, 30.0, 0.0, 3.0, 0.0, drop=1.0)
    assert inc_azi(t2)[0] == pytest.approx(60.0 - math.sin(math.radians(60.0)), rel=1e-3)


def _course(inc, azi, inc_t, azi_t):
    """The toolface [deg] of the great circle from (inc, azi) to (inc_t, azi_t), by the
    spherical trigonometry of an initial course: the directions as points of a sphere whose
    pole is vertical (latitude 90 - inc, longitude azi); its bearing from the pole is the
    toolface 180 (drop), towards a larger azimuth the toolface 90 (right)."""
    p1, p2 = math.radians(90.0 - inc), math.radians(90.0 - inc_t)
    dl = math.radians(azi_t - azi)
    bearing = math.atan2(
        math.sin(dl) * math.cos(p2),
        math.cos(p1) * math.sin(p2) - math.sin(p1) * math.cos(p2) * math.cos(dl),
    )
    return (180.0 - math.degrees(bearing)) % 360.0


@pytest.mark.parametrize("kind", ["pi", "areas"])
def test_near_vertical_the_error_is_the_turn_the_hole_needs(kind):
    # 0.7 deg of inclination at azimuth 167 and a vertical target, whose azimuth means
    # nothing (0 or 200 alike): the one way back is to drop, toolface 180 from the high side,
    # by 0.7 deg. An error taken as (dInc, sin(Inc) dAz) asked for a turn beside the drop
    # (toolface 235 for a target azimuth of 0) and steered the hole away from vertical
    for azi_t in (0.0, 200.0):
        if kind == "pi":
            ctl = PIAttitudeController(1.0, 0.0, 4.0)
            tf, sr = ctl.command(0.7, 167.0, 0.0, azi_t, 0.0)
            assert sr == pytest.approx(0.7 / 4.0, abs=1e-12)  # kp x 0.7 deg; round-off
        else:
            tf, sr = SteeringAreas(0.2, 0.2, 2.0, 2.0).command(0.7, 167.0, 0.0, azi_t)
            assert sr == pytest.approx((0.7 - 0.2) / 1.8, abs=1e-12)  # round-off
        assert tf == pytest.approx(180.0, abs=1e-9)  # round-off
    # and from vertical exactly, to 3 deg at azimuth 40: build along that azimuth, whatever
    # azimuth the vertical hole is given (its high side is taken along it)
    ctl = PIAttitudeController(1.0, 0.0, 4.0)
    for azi in (0.0, 40.0, 300.0):
        tf, _ = ctl.command(0.0, azi, 3.0, 40.0, 0.0)
        assert high_side_to_tool(tf, 0.0, azi) == pytest.approx(40.0, abs=1e-9)  # round-off


@pytest.mark.parametrize("inc", [0.0, 0.5, 2.0, 4.9])
@pytest.mark.parametrize("azi", [0.0, 160.0, 271.0])
def test_a_high_side_toolface_steers_the_tool_that_way_near_vertical(inc, azi):
    # below 5 deg the tool's toolface is magnetic: the converted toolface, given to the tool
    # response the plant drills with, drops the hole for 180 and turns it right for 90
    from drillsim.trajectory import direction_angles, unit_tangent

    t = unit_tangent(inc, azi)
    if inc > 0.0:
        dropped = advance_direction(t, 1.0, 1.0, 3.0, high_side_to_tool(180.0, inc, azi))
        inc_d, azi_d = direction_angles(dropped)
        assert inc_d == pytest.approx(inc - 0.1, abs=1e-4)  # 3 deg/30 m over 1 m; 2nd order
        assert (azi_d - azi + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-6)
        # to the right: the change of direction along the hole's right, none along its high
        # side (both from the angles)
        i, a = math.radians(inc), math.radians(azi)
        high = np.array([math.cos(i) * math.cos(a), math.cos(i) * math.sin(a), -math.sin(i)])
        rightward = np.array([-math.sin(a), math.cos(a), 0.0])
        moved = advance_direction(t, 1.0, 1.0, 3.0, high_side_to_tool(90.0, inc, azi)) - t
        # 0.1 deg over the metre; the step's normalisation is second order (1e-6 relative)
        assert math.degrees(moved @ rightward) == pytest.approx(0.1, rel=1e-5)
        assert moved @ high == pytest.approx(0.0, abs=1e-12)  # round-off
    built = advance_direction(t, 1.0, 1.0, 3.0, high_side_to_tool(0.0, inc, azi))
    inc_b, azi_b = direction_angles(built)
    assert inc_b == pytest.approx(inc + 0.1, abs=1e-4)  # 3 deg/30 m over 1 m; 2nd order
    assert (azi_b - azi + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-6)
    # at and above the threshold, the frames are one
    assert high_side_to_tool(123.0, 5.0, azi) == 123.0


def test_steering_areas():
    areas = SteeringAreas(0.2, 0.2, 2.0, 2.0)
    assert areas.command(30.0, 50.0, 30.1, 50.0) == (0.0, 0.0)  # inside: hold
    tf, sr = areas.command(30.0, 50.0, 35.0, 50.0)  # well outside: full, towards the high side
    assert tf == pytest.approx(0.0) and sr == 1.0
    azi_t = 50.0 + 1.1 / math.sin(math.radians(30.0))
    tf, sr = areas.command(30.0, 50.0, 30.0, azi_t)
    # a turn at the same inclination: the great circle to it leaves a little below the
    # horizontal (0.95 deg towards the low side), as a fixed toolface would drill it
    assert tf == pytest.approx(_course(30.0, 50.0, 30.0, azi_t), abs=1e-9)  # round-off
    assert 90.5 < tf < 91.5
    assert sr == pytest.approx(0.5, abs=0.01)  # a 1.1 deg turn between the ellipses
    with pytest.raises(ValueError, match="inner < outer"):
        SteeringAreas(2.0, 2.0, 1.0, 1.0)


def test_pi_linearisation_and_anti_windup():
    pi = PIAttitudeController(1.0, 0.01, 4.0)
    tf, sr = pi.command(30.0, 0.0, 31.0, 0.0, 0.0)
    assert tf == pytest.approx(0.0) and sr == pytest.approx(0.25)  # U_DLS = kp * 1 deg
    tf, _ = pi.command(30.0, 0.0, 30.0, -2.0, 0.0)
    assert tf == pytest.approx(_course(30.0, 0.0, 30.0, -2.0), abs=1e-9)  # round-off
    assert 269.0 < tf < 270.0  # turn left, along the great circle
    pi.reset()
    for _ in range(1000):  # a huge error saturates the tool: the integral must not wind up
        pi.command(30.0, 0.0, 60.0, 0.0, 1.0)
    assert pi.i_inc == 0.0


def test_loop_margins_of_the_default_gains():
    m = loop_margins(1.0, 0.005, 30 / 3600, 20.0, 60.0, 12.0)
    # the driller's default gains: robust with the lag and both delays (docs/directional.md)
    assert m["phase_margin"] > 45.0 and m["gain_margin"] > 3.0
    # the spatial loop barely depends on ROP: margins within 10 % from 10 to 60 m/h
    slow = loop_margins(1.0, 0.005, 10 / 3600, 20.0, 60.0, 12.0)
    fast = loop_margins(1.0, 0.005, 60 / 3600, 20.0, 60.0, 12.0)
    assert slow["phase_margin"] == pytest.approx(fast["phase_margin"], rel=0.1)
    aggressive = loop_margins(4.0, 0.05, 30 / 3600, 20.0, 60.0, 12.0)
    assert aggressive["phase_margin"] < m["phase_margin"]


@pytest.mark.parametrize("inc", [0.0, 3.0, 5.01, 45.0, 90.0, 135.0])
@pytest.mark.parametrize(
    ("tf", "sr", "walk", "drop"), [(30.0, 0.6, 0.0, 0.0), (250.0, 1.0, 0.4, 0.2)]
)
def test_the_compiled_turn_is_the_vector_response(inc, tf, sr, walk, drop):
    from drillsim.directional.response import turn_kernel
    from drillsim.trajectory import unit_tangent

    t = unit_tangent(inc, 200.0)
    want = advance_direction(t, 9.5, sr, 6.0, tf, walk=walk, drop=drop)
    got = turn_kernel(*t.tolist(), 9.5, sr, 6.0, tf, walk, drop)
    # the kernel sums squares in order where numpy's dot may fuse them: round-off, a few ulp
    assert np.allclose(got, want, rtol=0.0, atol=1e-15)
    assert turn_kernel.py_func(*t.tolist(), 9.5, sr, 6.0, tf, walk, drop) == pytest.approx(
        got, rel=0.0, abs=1e-15
    )
    assert not np.allclose(got, t, atol=1e-4)  # 9.5 m of a 6 deg/30 m tool turns it


def test_high_side_to_tool_is_toolface_frame_in_floats_bit_for_bit():
    # the conversion near vertical is toolface_frame's arithmetic written out in floats (for
    # speed); against the arrays' own computation, the same bits on every case drawn
    from drillsim.directional.toolface import toolface_frame

    rng = np.random.default_rng(7)
    for tf, inc, azi in rng.uniform((0.0, 0.0, 0.0), (360.0, 5.0, 360.0), (5000, 3)).tolist():
        # the angles' trigonometry by math, as the conversion takes it (numpy's own sin and
        # cos may differ from the C library's in the last bit)
        i, a, f = math.radians(inc), math.radians(azi), math.radians(tf)
        si, ci, sa, ca = math.sin(i), math.cos(i), math.sin(a), math.cos(a)
        cf, sf = math.cos(f), math.sin(f)
        v = np.array([cf * ci * ca - sf * sa, cf * ci * sa + sf * ca, -cf * si])
        t = np.array([si * ca, si * sa, ci])
        ref, right = toolface_frame(t)
        want = math.degrees(math.atan2(float(v @ right), float(v @ ref))) % 360.0
        assert high_side_to_tool(tf, inc, azi) == want
