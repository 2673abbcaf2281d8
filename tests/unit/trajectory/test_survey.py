import math

import numpy as np
import pytest

from drillsim.trajectory import dogleg, minimum_curvature, minimum_curvature_reference


def random_survey(rng, n=500):
    md = np.cumsum(rng.uniform(0.5, 40.0, n))
    md -= md[0]
    inc = rng.uniform(0.0, 180.0, n)
    azi = rng.uniform(-720.0, 720.0, n)
    return md, inc, azi


def test_compiled_kernel_agrees_with_numpy_reference(rng):
    md, inc, azi = random_survey(rng)
    s = minimum_curvature(md, inc, azi)
    dtvd, dn, de, beta = minimum_curvature_reference(md, inc, azi)
    # Both sum the same increments; 1e-9 m over 500 courses of up to 40 m is rounding.
    np.testing.assert_allclose(s.tvd, np.concatenate([[0], np.cumsum(dtvd)]), atol=1e-9)
    np.testing.assert_allclose(s.north, np.concatenate([[0], np.cumsum(dn)]), atol=1e-9)
    np.testing.assert_allclose(s.east, np.concatenate([[0], np.cumsum(de)]), atol=1e-9)
    np.testing.assert_allclose(s.dls[1:], np.degrees(beta) / np.diff(md) * 30.0, rtol=1e-10)


def test_quarter_circle_is_exact():
    r = 100.0
    s = minimum_curvature([0.0, r * math.pi / 2], [0.0, 90.0], [45.0, 45.0])
    # An arc of radius R from vertical to horizontal ends R down and R out: exact geometry.
    assert s.tvd[-1] == pytest.approx(r, abs=1e-9)
    assert math.hypot(s.north[-1], s.east[-1]) == pytest.approx(r, abs=1e-9)
    assert s.dls[-1] == pytest.approx(math.degrees(1.0 / r) * 30.0, rel=1e-12)


def test_straight_course_has_ratio_factor_one():
    s = minimum_curvature([0.0, 10.0, 1000.0], [30.0] * 3, [123.0] * 3)
    t = np.array(
        [
            math.sin(math.radians(30)) * math.cos(math.radians(123)),
            math.sin(math.radians(30)) * math.sin(math.radians(123)),
            math.cos(math.radians(30)),
        ]
    )
    np.testing.assert_allclose([s.north[-1], s.east[-1], s.tvd[-1]], 1000.0 * t, atol=1e-10)
    assert np.all(s.dls == 0.0)


def test_inclination_beyond_horizontal():
    # Arc from 80 to 100 deg in a vertical plane: symmetric about horizontal, so the TVD at the
    # end equals the TVD at the start and the horizontal reach is the chord 2 R sin(10 deg).
    r = 500.0
    s = minimum_curvature([0.0, r * math.radians(20.0)], [80.0, 100.0], [0.0, 0.0])
    assert s.tvd[-1] == pytest.approx(0.0, abs=1e-9)
    assert s.north[-1] == pytest.approx(2 * r * math.sin(math.radians(10.0)), rel=1e-12)


def test_azimuth_wrap_is_a_small_turn():
    a = minimum_curvature([0.0, 30.0], [45.0, 45.0], [359.0, 1.0])
    b = minimum_curvature([0.0, 30.0], [45.0, 45.0], [-1.0, 1.0])
    np.testing.assert_allclose(a.positions, b.positions, atol=1e-12)
    # turn of 2 deg at 45 deg inclination: dogleg ~ 2 sin(45) deg (exact spherical value below)
    exact = math.degrees(2 * math.asin(math.sin(math.radians(45)) * math.sin(math.radians(1))))
    assert a.dls[-1] == pytest.approx(exact, rel=1e-12)
    assert a.turn_rate[-1] == pytest.approx(2.0, rel=1e-12)
    assert a.azi[0] == 359.0


def test_dogleg_matches_seed_formula(rng):
    i1, i2 = rng.uniform(0, 170, 50), rng.uniform(0, 170, 50)
    a1, a2 = rng.uniform(0, 360, 50), rng.uniform(0, 360, 50)
    r = np.radians
    seed = 2 * np.arcsin(
        np.sqrt(
            np.sin((r(i2) - r(i1)) / 2) ** 2
            + np.sin(r(i1)) * np.sin(r(i2)) * np.sin((r(a2) - r(a1)) / 2) ** 2
        )
    )
    # Two exact expressions of one angle; arcsin loses digits near 90 deg, hence 1e-9 deg.
    np.testing.assert_allclose(dogleg(i1, a1, i2, a2), np.degrees(seed), atol=1e-9)


def test_interpolation_lies_on_the_arc():
    r = 200.0
    s = minimum_curvature([0.0, r * math.pi / 2], [0.0, 90.0], [0.0, 0.0])
    q = s.interpolate(np.linspace(0.0, r * math.pi / 2, 17))
    # Points of a circle centred at (north = R, tvd = 0): distance R, inclination = md / R.
    np.testing.assert_allclose(np.hypot(q.north - r, q.tvd), r, atol=1e-9)
    np.testing.assert_allclose(q.inc, np.degrees(q.md / r), atol=1e-9)
    # A linear interpolation of positions would be off the circle by up to R (1 - cos 45).
    mid = s.interpolate([r * math.pi / 4])
    assert mid.tvd[0] == pytest.approx(r * math.sin(math.pi / 4), abs=1e-9)


def test_interpolation_reproduces_stations(rng):
    md, inc, azi = random_survey(rng, 50)
    s = minimum_curvature(md, np.clip(inc, 0, 170), azi)
    q = s.interpolate(s.md)
    np.testing.assert_allclose(q.positions, s.positions, atol=1e-8)


def test_interpolation_outside_survey_is_an_error():
    s = minimum_curvature([0.0, 100.0], [0.0, 10.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="md must be in"):
        s.interpolate([150.0])


def test_vertical_section_and_closure():
    s = minimum_curvature([0.0, 100.0, 1100.0], [0.0, 0.0, 90.0], [0.0, 0.0, 30.0])
    assert s.closure_direction[-1] == pytest.approx(30.0, abs=1e-9)
    np.testing.assert_allclose(s.vertical_section(30.0), s.closure_distance, atol=1e-9)
    np.testing.assert_allclose(s.vertical_section(120.0), 0.0, atol=1e-9)


def test_rates_and_units():
    s = minimum_curvature([0.0, 30.0, 60.0], [10.0, 13.0, 13.0], [50.0, 50.0, 56.0])
    assert s.build_rate[1] == pytest.approx(3.0)
    assert s.turn_rate[2] == pytest.approx(6.0)
    np.testing.assert_allclose(s.dls_100ft, s.dls * 30.48 / 30.0)
    df = s.to_frame()
    assert "dls [deg/30m]" in df.columns


@pytest.mark.parametrize(
    ("md", "inc", "azi", "message"),
    [
        ([0.0, 10.0, 10.0], [0.0, 1.0, 2.0], [0, 0, 0], "md must be strictly increasing"),
        ([0.0, 10.0], [0.0, 181.0], [0, 0], "inc must be in"),
        ([0.0, 10.0], [-1.0, 10.0], [0, 0], "inc must be in"),
        ([0.0, np.nan], [0.0, 1.0], [0, 0], "md must be finite"),
        ([0.0, 10.0], [0.0, 1.0], [0, np.inf], "azi must be finite"),
        ([0.0, 10.0], [0.0, 1.0, 2.0], [0, 0, 0], "same length"),
        ([0.0, 10.0], [0.0, 180.0], [0, 0], "opposite directions"),
    ],
)
def test_bad_input_is_a_clear_error(md, inc, azi, message):
    with pytest.raises(ValueError, match=message):
        minimum_curvature(md, inc, azi)


def test_parallel_kernel_agrees_with_serial(rng):
    from drillsim.trajectory.survey import mincurve_kernel, mincurve_kernel_parallel

    md, inc, azi = random_survey(rng, 3000)
    a = mincurve_kernel(md, inc, azi, 1.0, 2.0, 3.0)
    b = mincurve_kernel_parallel(md, inc, azi, 1.0, 2.0, 3.0)
    for x, y in zip(a[:5], b[:5], strict=True):
        # identical per-course arithmetic; the running sums differ only in rounding order
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-9)
    assert a[5] == b[5] == 0
    bad_inc = inc.copy()
    bad_inc[100] = 200.0
    assert mincurve_kernel_parallel(md, bad_inc, azi, 0.0, 0.0, 0.0)[5] == 1
    opposite = np.array([0.0, 10.0, 20.0]), np.array([0.0, 0.0, 180.0]), np.zeros(3)
    assert mincurve_kernel_parallel(*opposite, 0.0, 0.0, 0.0)[5] == 4
    assert mincurve_kernel(*opposite, 0.0, 0.0, 0.0)[5] == 4


def test_large_survey_errors_name_the_argument(rng):
    md, inc, azi = random_survey(rng, 25_000)
    inc[20_000] = np.nan
    with pytest.raises(ValueError, match="inc must be finite"):
        minimum_curvature(md, inc, azi)


def test_direction_functions_refuse_what_would_make_them_nan():
    from drillsim.trajectory.survey import dogleg, tangent, unit_tangent

    with pytest.raises(ValueError, match=r"^inc must be"):
        tangent(float("nan"), 10.0)
    with pytest.raises(ValueError, match=r"^inc must be"):
        tangent(190.0, 10.0)  # an inclination is at most 180 deg
    with pytest.raises(ValueError, match=r"^azi2 must be"):
        dogleg(10.0, 0.0, 20.0, float("inf"))
    with pytest.raises(ValueError, match="inc and azi must be finite"):
        unit_tangent(float("nan"), 0.0)
    # a NaN component once passed the clamp as 1 and read as a vertical hole
    from drillsim.trajectory import direction_angles

    with pytest.raises(ValueError, match="finite vector"):
        direction_angles([0.0, 0.0, float("nan")])
    assert direction_angles([0.0, 1.0, 0.0]) == pytest.approx((90.0, 90.0), abs=1e-12)
    # the dogleg between two directions 90 deg apart in azimuth, both horizontal, is 90 deg
    assert float(dogleg(90.0, 0.0, 90.0, 90.0)) == pytest.approx(90.0, abs=1e-12)


@pytest.mark.parametrize(
    ("md", "inc", "says"),
    [
        (
            [0.0, 100.0, 50.0],
            [0.0, 10.0, 20.0],
            "element 2 (50.0) does not exceed element 1 (100.0)",
        ),
        ([0.0, 100.0, 200.0], [0.0, math.nan, 20.0], "inc must be finite; element 1 is nan"),
        (
            [0.0, 100.0, 200.0],
            [0.0, 200.0, 20.0],
            "inc must be in [0, 180] deg; element 1 is 200.0",
        ),
    ],
)
def test_a_bad_station_is_named_with_its_value_as_a_number(md, inc, says):
    # the value as the user wrote it, not numpy 2's repr of a scalar ("np.float64(50.0)")
    with pytest.raises(ValueError) as err:
        minimum_curvature(np.array(md), np.array(inc), np.zeros(3))
    assert says in str(err.value) and "np." not in str(err.value)


def test_the_reference_refuses_the_stations_minimum_curvature_refuses():
    # the plain reference took a depth going back (a negative course) without a word
    with pytest.raises(ValueError, match="md must be strictly increasing"):
        minimum_curvature_reference([0.0, 100.0, 50.0], [0.0, 10.0, 5.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="same length"):
        minimum_curvature_reference([0.0, 100.0], [0.0, 10.0], [0.0, 0.0, 0.0])
    # one station has no course: nothing to add, rather than numpy's axis error
    assert all(x.size == 0 for x in minimum_curvature_reference(1.0, 1.0, 1.0))


def test_a_survey_interpolated_at_its_own_stations_keeps_their_dls():
    # a station's DLS is that of the course ending at it (0 at the first); interpolated
    # there it took the next course's, so the KOP of a build showed the build's DLS and the
    # end of the build none. The positions and angles were right all along
    s = minimum_curvature(
        [0.0, 100.0, 200.0, 300.0, 400.0], [0.0, 0.0, 10.0, 20.0, 20.0], [0.0] * 5
    )
    np.testing.assert_array_equal(s.interpolate(s.md).dls, s.dls)
    # between stations: the course the depth lies on (10 deg in 100 m is 3 deg/30 m)
    np.testing.assert_allclose(
        s.interpolate([150.0, 250.0, 350.0]).dls, [3.0, 3.0, 0.0], rtol=1e-12
    )
