import numpy as np
import pytest
from scipy import linalg, optimize

from drillsim.hydraulics import (
    HerschelBulkley,
    newtonian_annulus_surge_gradient,
    open_end_flow_split,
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


DH, DP, DI = 8.5 * 0.0254, 5.0 * 0.0254, 4.276 * 0.0254  # 5 in x 4.276 in DP in 8 1/2 in hole


def _annulus_flow_numerical(g_over_mu, wall_velocity, ri, ro, n=4001):
    """Flow [m^3/s] of the annulus profile solved by finite differences, not by formula.

    (1/r) d/dr (r du/dr) = -G/mu, u(ri) = wall_velocity, u(ro) = 0; second-order central
    differences on a uniform grid, flow by the trapezoid rule.
    """
    r = np.linspace(ri, ro, n)
    h = r[1] - r[0]
    rp, rm = r[1:-1] + h / 2, r[1:-1] - h / 2
    # the tridiagonal system in banded form (upper, main, lower diagonals)
    bands = np.zeros((3, n - 2))
    bands[0, 1:] = rp[:-1] / h**2
    bands[1] = -(rp + rm) / h**2
    bands[2, :-1] = rm[1:] / h**2
    b = -g_over_mu * r[1:-1]
    b[0] -= rm[0] / h**2 * wall_velocity
    u = np.concatenate([[wall_velocity], linalg.solve_banded((1, 1), bands, b), [0.0]])
    return np.trapezoid(2 * np.pi * r * u, r)


def test_open_end_split_against_a_numerical_annulus():
    # The pipe runs in at 1 m/s; find the gradient at which the annulus (finite differences)
    # plus the bore (Hagen-Poiseuille relative to the moving bore) carry the steel
    # displacement, and compare with the closed forms. 4,000 cells: error ~1e-6 relative.
    v, ri, ro, rb = 1.0, DP / 2, DH / 2, DI / 2

    def balance(g):
        qa = _annulus_flow_numerical(g, -v, ri, ro)
        qb = np.pi * rb**4 / 8 * g - v * np.pi * rb**2
        return qa + qb - v * np.pi * (ri**2 - rb**2)

    g_open = optimize.brentq(balance, 0.0, 1e7)
    g_closed = optimize.brentq(
        lambda g: _annulus_flow_numerical(g, -v, ri, ro) - v * np.pi * ri**2, 0.0, 1e7
    )
    share_num = _annulus_flow_numerical(g_open, -v, ri, ro) / (v * np.pi * ri**2)
    share, factor = open_end_flow_split(DH, DP, DI)
    assert share == pytest.approx(share_num, rel=1e-4)
    assert factor == pytest.approx(g_open / g_closed, rel=1e-4)
    # the exact share of this case is 0.175 (the slot's drag term gave 0.097)
    assert share == pytest.approx(0.175, abs=0.001)  # the check's figure, to its 3 decimals
    mu = 0.03
    assert newtonian_annulus_surge_gradient(v, DH, DP, mu) == pytest.approx(mu * g_closed, rel=1e-4)
    assert newtonian_annulus_surge_gradient(v, DH, DP, mu, DI) == pytest.approx(
        mu * g_open, rel=1e-4
    )


def test_open_end_newtonian_against_the_exact_annulus():
    # Newtonian 30 cP, 0.5 m/s, 1,000 m: the correlation's open-ended surge is its closed-end
    # one times the exact open/closed ratio, so it carries the closed-end accuracy of the
    # correlation against the exact annulus: 25 % for K >= 0.5 (K = 0.59 here).
    mu, v, length = 0.03, 0.5, 1000.0
    exact = newtonian_annulus_surge_gradient(v, DH, DP, mu, DI) * length
    model = surge_swab_pressure(
        v, DH, DP, length, 1200.0, 0.0, mu, 1.0, closed_end=False, pipe_inner_diameter=DI
    )
    assert model == pytest.approx(exact, rel=0.25)
    closed = surge_swab_pressure(v, DH, DP, length, 1200.0, 0.0, mu, 1.0)
    exact_closed = newtonian_annulus_surge_gradient(v, DH, DP, mu) * length
    assert model / closed == pytest.approx(exact / exact_closed, rel=1e-9)


def test_open_end_herschel_bulkley_between_share_and_closed():
    # tau0 = 3 Pa, k = 0.25 Pa.s^n, n = 0.7, 0.5 m/s over 1,000 m. Feeding the correlation the
    # annular share of the speed (0.175 V) gives 0.243 MPa, but it also slows the wall, so it is
    # a lower bound; the closed-end pipe is the upper bound.
    args = (DH, DP, 1000.0, 1200.0, 3.0, 0.25, 0.7)
    share, _ = open_end_flow_split(DH, DP, DI)
    lower = surge_swab_pressure(0.5 * share, *args)
    closed = surge_swab_pressure(0.5, *args)
    open_ = surge_swab_pressure(0.5, *args, closed_end=False, pipe_inner_diameter=DI)
    assert lower == pytest.approx(0.243e6, rel=0.01)  # the independent check's figure
    assert lower < open_ < closed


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
    with pytest.raises(ValueError, match="pipe_inner_diameter"):
        open_end_flow_split(0.2159, 0.127, 0.13)
    with pytest.raises(ValueError, match="direction"):
        safe_tripping_speed("sideways", [], 1200.0, 1000.0, 500.0, 1100.0, 1500.0, HB)


def test_a_trip_case_gives_what_its_fields_give():
    from drillsim.hydraulics import TrippingCase

    sections = [(1000.0, 0.2205, 0.127, 0.1086, True), (2000.0, 0.2159, 0.127, 0.1086, False)]
    fields = (sections, 1250.0, 2800.0, 1000.0, 1200.0, 1400.0, HB)
    case = TrippingCase(*fields, margin=10.0)
    assert tripping_check(0.7, case) == tripping_check(0.7, *fields, margin=10.0)
    assert safe_tripping_speed("out", case) == safe_tripping_speed("out", *fields, margin=10.0)
    # a margin eats into the window: the safe speed out falls
    assert safe_tripping_speed("out", case) < safe_tripping_speed("out", *fields)
    with pytest.raises(ValueError, match="mud_density"):
        TrippingCase(sections, 12.0, 2800.0, 1000.0, 1200.0, 1400.0, HB)  # ppg, not kg/m^3
    with pytest.raises(TypeError, match="not both"):
        tripping_check(0.7, case, 1250.0)
