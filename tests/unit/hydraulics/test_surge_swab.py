import numpy as np
import pytest

from drillsim.hydraulics import (
    HerschelBulkley,
    newtonian_annulus_surge_gradient,
    safe_tripping_speed,
    surge_swab_pressure,
    tripping_check,
)

HB = HerschelBulkley(3.0, 0.3, 0.7)


def test_sign_and_rest():
    up = surge_swab_pressure(0.5, 0.2159, 0.127, 1000.0, 1200.0, 3.0, 0.3, 0.7)
    down = surge_swab_pressure(-0.5, 0.2159, 0.127, 1000.0, 1200.0, 3.0, 0.3, 0.7)
    assert up > 0 and down == pytest.approx(-up)
    assert surge_swab_pressure(0.0, 0.2159, 0.127, 1000.0, 1200.0, 3.0, 0.3, 0.7) == 0.0


def test_grows_with_speed_and_yield():
    v = np.linspace(0.05, 2.0, 20)
    p = surge_swab_pressure(v, 0.2159, 0.127, 1000.0, 1200.0, 3.0, 0.3, 0.7)
    assert np.all(np.diff(p) > 0)
    assert surge_swab_pressure(0.5, 0.2159, 0.127, 1000.0, 1200.0, 8.0, 0.3, 0.7) > p[4]


@pytest.mark.parametrize("ratio", [0.3, 0.5, 0.6, 0.7, 0.8, 0.9])
def test_newtonian_limit_against_slot_and_exact_annulus(ratio):
    dh, mu, v = 0.3, 0.05, 0.3
    dp = ratio * dh
    crespo = surge_swab_pressure(v, dh, dp, 1.0, 1000.0, 0.0, mu, 1.0)
    h = (dh - dp) / 2
    # Newtonian slot with a moving wall carrying the closed-end displacement
    slot = 12 * mu * v / h**3 * (ratio**2 * dh / (2 * (1 + ratio)) + h / 2)
    exact = newtonian_annulus_surge_gradient(v, dh, dp, mu)
    # the module's documented accuracy: 10 % of the slot; 25 % of the exact annulus for
    # K >= 0.5 (11 % for K >= 0.65); the slot picture over-predicts slim pipe (K = 0.3)
    assert crespo == pytest.approx(slot, rel=0.10)
    if ratio >= 0.65:
        assert crespo == pytest.approx(exact, rel=0.11)
    elif ratio >= 0.5:
        assert crespo == pytest.approx(exact, rel=0.25)
    else:
        assert crespo > exact


def test_exact_annulus_tends_to_slot_when_narrow():
    dh, mu, v = 0.3, 0.05, 0.3
    dp = 0.98 * dh
    h = (dh - dp) / 2
    slot = 12 * mu * v / h**3 * (0.98**2 * dh / (2 * 1.98) + h / 2)
    # thin gap: curvature effects of order h / r vanish (0.7 % here)
    assert newtonian_annulus_surge_gradient(v, dh, dp, mu) == pytest.approx(slot, rel=0.01)


def test_open_end_surges_less():
    closed = surge_swab_pressure(0.5, 0.2159, 0.127, 1000.0, 1200.0, 3.0, 0.3, 0.7)
    open_ = surge_swab_pressure(
        0.5,
        0.2159,
        0.127,
        1000.0,
        1200.0,
        3.0,
        0.3,
        0.7,
        closed_end=False,
        pipe_inner_diameter=0.1086,
    )
    assert 0 < open_ < closed


def test_safe_speed_is_the_window_edge():
    sections = [(1000.0, 0.2205, 0.127, 0.1086, True), (2000.0, 0.2159, 0.127, 0.1086, False)]
    args = dict(
        sections=sections,
        mud_density=1250.0,
        tvd_bit=2800.0,
        tvd_shoe=1000.0,
        pore_emw=1200.0,
        fracture_emw=1400.0,
        rheology=HB,
    )
    v_in = safe_tripping_speed("in", **args)
    v_out = safe_tripping_speed("out", **args)
    assert 0 < v_out < 5.0 and 0 < v_in < 5.0
    below = tripping_check(0.98 * v_in, **args)
    above = tripping_check(1.02 * v_in, **args)
    assert not below.loss_risk and above.loss_risk
    assert tripping_check(-1.02 * v_out, **args).kick_risk
    assert not tripping_check(-0.98 * v_out, **args).kick_risk


def test_bad_input():
    with pytest.raises(ValueError, match="pipe_outer_diameter"):
        surge_swab_pressure(0.5, 0.2, 0.21, 100.0, 1200.0, 3.0, 0.3, 0.7)
    with pytest.raises(ValueError, match="consistency_index"):
        surge_swab_pressure(0.5, 0.2159, 0.127, 100.0, 1200.0, 3.0, -0.3, 0.7)
    with pytest.raises(ValueError, match="pipe_inner_diameter"):
        surge_swab_pressure(0.5, 0.2159, 0.127, 100.0, 1200.0, 3.0, 0.3, 0.7, closed_end=False)
    with pytest.raises(ValueError, match="direction"):
        safe_tripping_speed("sideways", [], 1200.0, 1000.0, 500.0, 1100.0, 1500.0, HB)
