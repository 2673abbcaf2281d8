import math

import numpy as np
import pytest

from drillsim.directional.response import advance_direction
from drillsim.engine.hole import extend_kernel
from drillsim.trajectory import unit_tangent

# from vertical through the magnetic-toolface band to horizontal and beyond, every toolface
CASES = [
    (inc, azi, tf, sr, walk, drop)
    for inc in (0.0, 2.0, 4.99, 5.01, 30.0, 90.0, 120.0)
    for azi in (0.0, 359.0)
    for tf in (95.0, 270.0)
    for sr, walk, drop in ((0.0, 0.0, 0.0), (0.7, 0.5, 0.1), (1.0, -1.0, 0.3))
]


def reference(t, p, length, sr, dls, tf, walk, drop):
    """The vector functions the kernel restates: the tool response, then minimum curvature."""
    t_new = advance_direction(t, length, sr, dls, tf, walk=walk, drop=drop)
    beta = math.acos(max(-1.0, min(1.0, float(t @ t_new))))
    rf = 1.0 if beta < 1e-8 else math.tan(beta / 2) / (beta / 2)
    return t_new, p + 0.5 * length * rf * (t + t_new)


@pytest.mark.parametrize(("inc", "azi", "tf", "sr", "walk", "drop"), CASES)
def test_the_compiled_step_agrees_with_the_vector_functions(inc, azi, tf, sr, walk, drop):
    t = unit_tangent(inc, azi)
    p = np.array([120.0, -45.0, 900.0])
    want_t, want_p = reference(t, p, 0.8, sr, 6.0, tf, walk, drop)
    got = extend_kernel(*t, *p, 0.8, sr, 6.0, tf, walk, drop)
    # the kernel sums squares in order where numpy's dot may fuse them: round-off, a few ulp
    assert np.allclose(got[:3], want_t, rtol=0.0, atol=1e-15)
    assert np.allclose(got[3:], want_p, rtol=1e-15, atol=1e-12)
    assert math.isclose(math.hypot(*got[:3]), 1.0, abs_tol=1e-15)
    # the plain-Python form of the compiled kernel computes the same numbers
    assert extend_kernel.py_func(*t, *p, 0.8, sr, 6.0, tf, walk, drop) == pytest.approx(
        got, rel=0.0, abs=1e-15
    )


def test_a_full_bend_builds_the_tools_dogleg():
    # 30 m of hole at full steering ratio turns the tangent by the tool's 6 deg/30 m, whatever
    # the step: the kernel is the tool response, not a new law
    t, p = unit_tangent(40.0, 80.0), np.zeros(3)
    x = (*t, *p)
    for _ in range(100):
        x = extend_kernel(*x, 0.3, 1.0, 6.0, 90.0, 0.0, 0.0)
    turned = math.degrees(math.acos(float(np.dot(t, x[:3]))))
    assert turned == pytest.approx(6.0, rel=1e-3)  # first-order steps of 0.3 m: < 0.1 %
    # and the bit moved 30 m along the arc: its chord is 30 m less the arc's sagitta
    chord = float(np.linalg.norm(x[3:]))
    beta = math.radians(6.0)
    assert chord == pytest.approx(30.0 * math.sin(beta / 2) / (beta / 2), rel=1e-4)


def test_the_hole_grows_by_the_kernel_and_hands_out_copies():
    # the hole's bit position and tangent are the compiled step's, and what it hands out is
    # a copy: writing to it does not move the bit
    from drillsim.engine.hole import Hole
    from drillsim.trajectory import minimum_curvature

    above = minimum_curvature([0.0, 500.0, 800.0], [0.0, 0.0, 12.0], [0.0, 0.0, 75.0])
    hole = Hole(above, 2000.0)
    x = (*unit_tangent(12.0, 75.0), above.north[-1], above.east[-1], above.tvd[-1])
    for _ in range(7):
        hole.extend(0.37, 0.6, 5.0, 130.0, 0.4, 0.1)
        x = extend_kernel(*x, 0.37, 0.6, 5.0, 130.0, 0.4, 0.1)
    assert tuple(hole.tangent) == x[:3] and hole.xyz == x[3:]
    assert tuple(hole.position) == x[3:]
    # a station once a metre or more is drilled past the last: every third step of 0.37 m
    assert hole.md[-3:] == pytest.approx([800.0, 801.11, 802.22])
    hole.position[2] += 100.0
    hole.tangent[0] = 0.0
    assert hole.xyz == x[3:] and tuple(hole.tangent) == x[:3]
