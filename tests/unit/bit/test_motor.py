import numpy as np
import pytest

from drillsim.bit import MudMotor

# 6 3/4 in 7/8-lobe motor: 0.16 rev/gal, 300-600 gpm, 750 psi rated, 8,000 ft.lbf
GAL = 3.785411784e-3
MOTOR = MudMotor(
    rev_per_volume=0.16 / GAL,
    max_flow=600 * GAL / 60,
    max_dp=750 * 6894.76,
    max_torque=8000 * 1.3558,
    stall_dp=1.8 * 750 * 6894.76,
    wear_per_hour=0.002,
)


def test_no_load_speed_is_rpm_factor_times_flow():
    q = 500 * GAL / 60
    assert MOTOR.speed(q, 0.0) == pytest.approx(0.16 * 500, rel=1e-12)


def test_speed_falls_with_load_and_stalls():
    q = MOTOR.max_flow
    dp = np.linspace(0.0, MOTOR.stall_dp * 1.1, 50)
    n = MOTOR.speed(q, dp)
    assert np.all(np.diff(n) <= 0)
    assert n[-1] == 0.0
    assert MOTOR.stalled(MOTOR.stall_dp) and not MOTOR.stalled(MOTOR.max_dp)


def test_torque_proportional_and_inverse():
    assert MOTOR.torque(MOTOR.max_dp) == pytest.approx(MOTOR.max_torque)
    assert MOTOR.torque(MOTOR.max_dp / 2) == pytest.approx(MOTOR.max_torque / 2)
    assert MOTOR.differential_pressure(MOTOR.torque(1.2e6)) == pytest.approx(1.2e6)


def test_stator_wear_lowers_rpm_factor_and_stall_pressure():
    new, worn = MOTOR.rpm_factor(0.0), MOTOR.rpm_factor(200.0)
    assert worn < new
    assert MOTOR.stalled(MOTOR.stall_dp / 1.3, hours=200.0)


def test_bad_motor():
    with pytest.raises(ValueError, match="stall_dp"):
        MudMotor(1e3, 0.04, 5e6, 1e4, 4e6)
    with pytest.raises(ValueError, match="flow_rate"):
        MOTOR.speed(1.0, 0.0)
