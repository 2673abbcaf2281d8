import math

import numpy as np
import pytest

from drillsim.mechanics import (
    HELICAL_FACTOR,
    helical_buckling_load,
    sinusoidal_buckling_load,
    vertical_buckling_loads,
)

E, MOI, W, R = 207e9, 4.9e-6, 260.0, 0.0445  # 5 in drill pipe in 8 1/2 in hole


def test_dawson_paslay_by_hand():
    # 2 sqrt(E MOI w sin(inc) / r) at 60 deg, computed independently here
    expected = 2.0 * math.sqrt(E * MOI * W * math.sin(math.radians(60.0)) / R)
    assert sinusoidal_buckling_load(E, MOI, W, 60.0, R) == pytest.approx(expected, rel=1e-12)


def test_helical_is_seed_factor_times_sinusoidal_when_inclined():
    inc = np.array([20.0, 45.0, 90.0])
    ratio = helical_buckling_load(E, MOI, W, inc, R) / sinusoidal_buckling_load(E, MOI, W, inc, R)
    np.testing.assert_allclose(ratio, 2 * math.sqrt(2), rtol=1e-12)
    assert HELICAL_FACTOR == pytest.approx(2.828427, rel=1e-6)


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
