import math

import numpy as np
import pytest

from drillsim.bit import akbari_mse, confined_compressive_strength


def test_ccs_is_mohr_coulomb_at_the_differential_pressure():
    # CCS = UCS + dP (1 + sin phi) / (1 - sin phi): the passive-stress ratio times dP
    ucs, phi, dp = 40e6, 35.0, 8e6
    kp = (1 + math.sin(math.radians(phi))) / (1 - math.sin(math.radians(phi)))
    assert confined_compressive_strength(ucs, phi, dp) == pytest.approx(ucs + kp * dp)


def test_ccs_underbalanced_is_clamped_to_ucs():
    assert confined_compressive_strength(40e6, 30.0, -2e6) == 40e6


def test_ccs_grows_with_pressure_and_angle():
    dp = np.linspace(0, 30e6, 10)
    assert np.all(np.diff(confined_compressive_strength(40e6, 30.0, dp)) > 0)
    ang = np.linspace(0, 50, 10)
    assert np.all(np.diff(confined_compressive_strength(40e6, ang, 5e6)) > 0)


def test_akbari_reduces_to_ucs_at_atmospheric():
    assert akbari_mse(50e6, 101_325.0, 0.0, 5e6, 1e6) == pytest.approx(50e6)
    assert akbari_mse(50e6, 30e6, 10e6, 5e6, 1e6) > 50e6


def test_bad_rock():
    with pytest.raises(ValueError, match="friction_angle"):
        confined_compressive_strength(40e6, 90.0, 1e6)
    with pytest.raises(ValueError, match="confining_pressure"):
        akbari_mse(50e6, 1e4, 0.0, 5e6, 1e6)


def test_the_unchecked_ccs_is_the_same_arithmetic():
    from drillsim.bit.rock import ccs_unchecked

    for args in [(50e6, 30.0, 5e6), (12e6, 20.0, 1.7e6), (80e6, 42.5, 0.0)]:
        assert ccs_unchecked(*args) == confined_compressive_strength(*args)
    # the float form against the array form to the last bit, over the whole valid range: the
    # simulator's golden runs rest on it
    rng = np.random.default_rng(7)
    ucs = rng.uniform(0.0, 300e6, 5000)
    phi = rng.uniform(0.0, 60.0, 5000)
    dp = rng.uniform(0.0, 80e6, 5000)
    arrays = confined_compressive_strength(ucs, phi, dp)
    floats = [
        ccs_unchecked(float(u), float(p), float(d)) for u, p, d in zip(ucs, phi, dp, strict=True)
    ]
    assert np.array_equal(arrays, floats)
