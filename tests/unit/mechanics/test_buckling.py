import math

import numpy as np
import pytest

from drillsim.mechanics import (
    HELICAL_COEFFICIENT,
    SINUSOIDAL_COEFFICIENT,
    helical_buckling_load,
    sinusoidal_buckling_load,
    vertical_buckling_loads,
)

E, MOI, W, R = 207e9, 4.9e-6, 260.0, 0.0445  # 5 in drill pipe in 8 1/2 in hole


def test_dawson_paslay_by_hand():
    # 2 sqrt(E MOI w sin(inc) / r) at 60 deg, computed independently here
    expected = 2.0 * math.sqrt(E * MOI * W * math.sin(math.radians(60.0)) / R)
    assert sinusoidal_buckling_load(E, MOI, W, 60.0, R) == pytest.approx(expected, rel=1e-12)


def test_helical_onset_by_hand_from_the_seed_formula():
    # Seed 3.2: F_hel = 2 sqrt(2) sqrt(E I W_e sin(theta) / r). Worked by hand for 5 in drill pipe
    # in 8 1/2 in hole at 60 deg: E I = 207e9 * 4.9e-6 = 1.0143e6 N.m^2; times 260 N/m and
    # sin 60 = 0.86603 gives 2.28386e8; over 0.0445 m, 5.13227e9 N^2; sqrt = 71,640 N; times
    # 2.82843 = 202.63 kN. The tolerance is the rounding of that hand calculation.
    assert helical_buckling_load(E, MOI, W, 60.0, R) == pytest.approx(202.63e3, abs=0.05e3)


def test_helical_to_sinusoidal_ratio_is_chens_sqrt2():
    # Chen, Lin & Cheatham (1990): helical onset 2 sqrt(2) sqrt(EIw/r), sinusoidal (Dawson &
    # Paslay) 2 sqrt(EIw/r), so the ratio is sqrt(2) at any inclination where the inclined
    # criterion governs (above ~1 deg for this pipe).
    inc = np.array([5.0, 20.0, 45.0, 90.0, 120.0])
    ratio = helical_buckling_load(E, MOI, W, inc, R) / sinusoidal_buckling_load(E, MOI, W, inc, R)
    np.testing.assert_allclose(ratio, math.sqrt(2.0), rtol=1e-12)
    assert HELICAL_COEFFICIENT / SINUSOIDAL_COEFFICIENT == pytest.approx(math.sqrt(2.0))


def test_helical_is_under_the_most_lenient_published_criterion():
    # Wu & Juvkam-Wold (1993, SPE 25503) put a fully developed helix at 2 (2 sqrt(2) - 1)
    # sqrt(EIw/r), about 1.8 times the sinusoidal load: the most lenient published form. The
    # seed's (Chen's) limit must be conservative against it, and above the sinusoidal onset.
    inc = np.linspace(2.0, 90.0, 45)
    sin = sinusoidal_buckling_load(E, MOI, W, inc, R)
    wu = 2.0 * (2.0 * math.sqrt(2.0) - 1.0) * np.sqrt(E * MOI * W * np.sin(np.radians(inc)) / R)
    hel = helical_buckling_load(E, MOI, W, inc, R)
    assert np.all(hel < wu)
    assert np.all(hel > sin)


def test_vertical_hole_limit_is_not_zero():
    sin_v, hel_v = vertical_buckling_loads(E, MOI, W)
    assert sinusoidal_buckling_load(E, MOI, W, 0.0, R) == pytest.approx(sin_v)
    assert helical_buckling_load(E, MOI, W, 0.0, R) == pytest.approx(hel_v)
    # Wu & Juvkam-Wold: 2.55 (E MOI w^2)^(1/3) -- about 11 kN for this pipe
    assert sin_v == pytest.approx(2.55 * (E * MOI * W**2) ** (1 / 3), rel=1e-12)
    assert sin_v > 5e3


def test_limit_is_continuous_and_grows_with_inclination():
    inc = np.linspace(0.0, 90.0, 901)
    lim = sinusoidal_buckling_load(E, MOI, W, inc, R)
    assert np.all(np.diff(lim) >= 0)
    assert np.max(np.abs(np.diff(lim))) < 0.05 * lim[-1]


@pytest.mark.parametrize(
    ("args", "name"),
    [
        ((0.0, MOI, W, 30.0, R), "youngs_modulus"),
        ((E, -1.0, W, 30.0, R), "moment_of_inertia"),
        ((E, MOI, 0.0, 30.0, R), "buoyed_weight"),
        ((E, MOI, W, 190.0, R), "inclination"),
        ((E, MOI, W, 30.0, 0.0), "radial_clearance"),
        ((E, MOI, math.nan, 30.0, R), "buoyed_weight"),
    ],
)
def test_bad_input(args, name):
    with pytest.raises(ValueError, match=name):
        sinusoidal_buckling_load(*args)
    with pytest.raises(ValueError, match=name):
        helical_buckling_load(*args)


def test_vertical_loads_by_hand_and_their_arguments_named():
    from drillsim.mechanics import vertical_buckling_loads

    # Wu & Juvkam-Wold (1993): 2.55 and 5.55 (E I w^2)^(1/3); E I = 1.0143e6 N.m^2, w = 260
    # N/m: (E I w^2)^(1/3) = 4,093.6 N
    base = (207e9 * 4.9e-6 * 260.0**2) ** (1.0 / 3.0)
    sin, hel = vertical_buckling_loads(207e9, 4.9e-6, 260.0)
    assert float(sin) == pytest.approx(2.55 * base, rel=1e-12)  # 1e-12: rounding only
    assert float(hel) == pytest.approx(5.55 * base, rel=1e-12)
    with pytest.raises(ValueError, match=r"^buoyed_weight must be"):
        vertical_buckling_loads(207e9, 4.9e-6, float("nan"))
    with pytest.raises(ValueError, match=r"^youngs_modulus must be"):
        vertical_buckling_loads(0.0, 4.9e-6, 260.0)
