import math

import numpy as np
import pytest

from drillsim.bit import (
    aggressivity_rop,
    bit_wear_increment,
    drillbotics_bit_model,
    motor_bit_torque,
    mse_rop,
    pessier_torque,
    wear_function,
    worn_bit_torque,
)
from drillsim.indicators import mechanical_specific_energy


def test_drillbotics_is_vectorised_and_linear():
    wob = np.array([5e4, 1e5, 2e5])
    r = drillbotics_bit_model(1.0, 0.6, wob, 100.0, 0.4, 0.2159, 40e6, 2e3, 0.5)
    np.testing.assert_allclose(r.rop / r.rop[0], wob / wob[0], rtol=1e-12)
    np.testing.assert_allclose(r.tob / r.tob[0], wob / wob[0], rtol=1e-12)
    assert np.all(r.rop_lateral == r.rop_lateral[0]) and r.rop_lateral[0] > 0


def test_drillbotics_rop_is_teale_without_thrust_term():
    # the published ROP equals Teale's MSE = CCS / Eff with the WOB/A term dropped, to the
    # rounding of the 13.33 constant (8/3 * 5 = 13.333...), i.e. 2.5e-4 relative
    wob, rpm, d, ccs, eff = 1.2e5, 140.0, 0.2159, 60e6, 0.3
    r = drillbotics_bit_model(0.9, 0.7, wob, rpm, eff, d, ccs)
    area = math.pi * d * d / 4
    teale = 2 * math.pi * rpm / 60 * r.tob / (area * ccs / eff)
    assert r.rop == pytest.approx(teale, rel=3e-4)


def test_drillbotics_with_thrust_term_makes_teale_mse_equal_ccs_over_eff():
    # Teale (1965): MSE = WOB / A + 2 pi N TOB / (A ROP). With the thrust term kept, the
    # model's own output must give MSE = CCS / Eff, to the rounding of 13.33 (2.5e-4).
    wob, rpm, d, ccs, eff = 1.2e5, 140.0, 0.2159, 60e6, 0.3
    r = drillbotics_bit_model(0.9, 0.7, wob, rpm, eff, d, ccs, thrust_term=True)
    area = math.pi * d * d / 4
    mse = wob / area + 2 * math.pi * rpm / 60 * r.tob / (area * r.rop)
    assert mse == pytest.approx(ccs / eff, rel=3e-4)
    # and it agrees with mse_rop fed the same torque (both invert the full Teale equation)
    assert r.rop == pytest.approx(mse_rop(wob, rpm, r.tob, ccs, d, eff), rel=3e-4)
    # the published form is low by the thrust share WOB / (A CCS / Eff): 1.7 % here
    published = drillbotics_bit_model(0.9, 0.7, wob, rpm, eff, d, ccs).rop
    assert published / r.rop == pytest.approx(1 - wob / (area * ccs / eff), rel=1e-9)


def test_drillbotics_published_by_hand_in_field_units():
    # 22,480.9 lbf (100 kN), 120 rpm, mu = 0.5, Eff 0.35, 8.5 in, 7,251.9 psi (50 MPa):
    # ROP = 13.33 * 120 * 0.5 * 22480.9 * 0.35 / (8.5 * 7251.9) = 102.1 ft/h = 31.12 m/h;
    # TOB = 8.5 * 0.5 * 22480.9 / 36 = 2,654 ft.lbf = 3,598 N.m. Tolerance: hand rounding.
    r = drillbotics_bit_model(1.0, 0.5, 1e5, 120.0, 0.35, 0.2159, 50e6)
    assert r.rop * 3600 == pytest.approx(31.12, abs=0.01)
    assert r.tob == pytest.approx(3598.0, abs=1.0)


def test_drillbotics_thrust_term_refuses_a_crushing_wob():
    with pytest.raises(ValueError, match="wob"):
        drillbotics_bit_model(1.0, 0.5, 6e6, 120.0, 0.35, 0.2159, 50e6, thrust_term=True)


def test_pessier_torque_terms():
    assert pessier_torque(1e5, 120.0, 50e6, 0.2, 1.2) == pytest.approx(0.2 / 3 * 1.2 * 1e5)
    with_cut = pessier_torque(1e5, 120.0, 50e6, 0.2, 1.2, k=1e-5)
    assert with_cut - pessier_torque(1e5, 120.0, 50e6, 0.2, 1.2) == pytest.approx(
        1e-5 * 50e6 / 120.0
    )


def test_motor_torque_proportional():
    assert motor_bit_torque(2e6, 10e3, 4e6) == pytest.approx(5e3)


def test_mse_rop_inverts_teale():
    wob, rpm, tob, d, ccs, eff = 1e5, 120.0, 6e3, 0.2159, 50e6, 0.4
    rop = mse_rop(wob, rpm, tob, ccs, d, eff)
    # the MSE at that ROP is CCS / efficiency, by construction of the model
    assert mechanical_specific_energy(wob, rpm, tob, rop, d) == pytest.approx(ccs / eff, rel=1e-12)
    assert mse_rop(wob, rpm, tob, ccs, d, eff, wear=0.5) == pytest.approx(rop / 2)
    assert (
        mse_rop(
            wob, rpm, tob, ccs, d, eff, bit_pressure_drop=3e6, flow_rate=0.03, hydraulic_factor=0.01
        )
        > rop
    )
    with pytest.raises(ValueError, match="below A CCS"):
        mse_rop(1e9, rpm, tob, ccs, d, eff)


def test_rop_models_monotonic_in_wob_and_rpm():
    wob = np.linspace(1e4, 3e5, 40)
    for rpm in (40.0, 120.0, 200.0):
        agg = aggressivity_rop(wob, rpm, 50e6, 0.2159, 0.013)
        assert np.all(np.diff(agg) > 0)
        dsats = drillbotics_bit_model(1.0, 0.8, wob, rpm, 0.35, 0.2159, 50e6).rop
        assert np.all(np.diff(dsats) > 0)
    rpm = np.linspace(20.0, 250.0, 30)
    assert np.all(np.diff(aggressivity_rop(1e5, rpm, 50e6, 0.2159, 0.013)) > 0)


def test_aggressivity_rop_saturates():
    # G -> 1: beyond founder, more WOB adds almost nothing
    hi = aggressivity_rop([1e6, 2e6], 120.0, 5e6, 0.2159, 0.013)
    assert hi[1] / hi[0] == pytest.approx(1.0, abs=1e-6)


def test_wear_only_grows_and_limits():
    rng = np.random.default_rng(3)
    total = 0.0
    for _ in range(50):
        inc = bit_wear_increment(
            rng.uniform(60, 180, 5),
            rng.uniform(5e4, 2e5, 5),
            rng.uniform(1e7, 1e8, 5),
            rng.uniform(0, 10, 5),
            1e-20,
        )
        assert inc >= 0.0
        total += inc
    assert wear_function(0.0) == 1.0 and wear_function(8.0) == 0.0
    assert np.all(np.diff(wear_function(np.linspace(0, 8, 20), 1.5)) < 0)
    assert worn_bit_torque(5e3, 4.0, -0.5, 1.0) == pytest.approx(5e3 * 0.75)


@pytest.mark.parametrize(
    ("fn", "kwargs", "name"),
    [
        (drillbotics_bit_model, {"efficiency": 1.5}, "efficiency"),
        (drillbotics_bit_model, {"wob": -1.0}, "wob"),
        (drillbotics_bit_model, {"ccs": 0.0}, "ccs"),
        (drillbotics_bit_model, {"rpm": math.nan}, "rpm"),
    ],
)
def test_drillbotics_bad_input(fn, kwargs, name):
    args = {
        "formation_aggressiveness": 1.0,
        "bit_aggressiveness": 0.5,
        "wob": 1e5,
        "rpm": 120.0,
        "efficiency": 0.35,
        "bit_diameter": 0.2159,
        "ccs": 50e6,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        fn(**args)


def test_wear_bad_grade():
    with pytest.raises(ValueError, match="dull_grade"):
        wear_function(9.0)


def test_pessier_torque_checks_the_speed_even_without_a_cutting_term():
    from drillsim.bit import pessier_torque

    with pytest.raises(ValueError, match=r"^rpm must be finite"):
        pessier_torque(100e3, float("nan"), 50e6, 0.2159, 0.8)
    # k = 0: the sliding-friction torque (d / 3) mu WOB alone, whatever the speed (1e-12:
    # rounding only)
    assert float(pessier_torque(100e3, 120.0, 50e6, 0.2159, 0.8)) == pytest.approx(
        0.2159 / 3.0 * 0.8 * 100e3, rel=1e-12
    )
