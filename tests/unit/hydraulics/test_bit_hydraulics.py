"""Bit hydraulics against the field formulas and the optimum-share rule."""

import math

import numpy as np
import pytest

from drillsim.hydraulics import (
    bit_hydraulic_power,
    hydraulic_power_per_area,
    jet_impact_force,
    nozzle_sizes,
    optimum_nozzles,
)

GPM = 3.785411784e-3 / 60.0  # m^3/s (NIST SP 811, exact)
PSI = 6894.757293168  # Pa
PPG = 119.826427  # kg/m^3
HP = 745.69987158  # W
LBF = 4.4482216152605  # N
IN = 0.0254


def test_power_hsi_and_impact_are_the_field_formulas():
    # Bourgoyne et al. (1986) 4.9: HHP = dP q / 1714; F = 0.01823 Cd q sqrt(rho dP)
    q, dp, rho, d = 650.0, 1800.0, 11.5, 8.5
    hhp = bit_hydraulic_power(q * GPM, dp * PSI) / HP
    assert hhp == pytest.approx(dp * q / 1714.0, rel=2e-4)  # 1714 is printed to 4 figures
    hsi = hydraulic_power_per_area(hhp * HP, d * IN) / (HP / IN**2)
    assert hsi == pytest.approx(hhp / (math.pi / 4 * d * d), rel=1e-9)
    f = jet_impact_force(q * GPM, rho * PPG, dp * PSI) / LBF
    assert f == pytest.approx(0.01823 * 0.95 * q * math.sqrt(rho * dp), rel=2e-4)


@pytest.mark.parametrize(("criterion", "m"), [("power", 1.75), ("impact", 1.75), ("power", 1.5)])
def test_the_optimum_is_the_maximum_of_a_scan(criterion, m):
    # parasitic loss c Q^m with the pumps at p_max: the chosen flow must beat every other one
    p_max, rho, c = 30e6, 1300.0, 8e9

    def parasitic(q):
        return c * q**m

    best = optimum_nozzles(parasitic, p_max, rho, criterion=criterion, exponent=m)
    flows = np.linspace(0.005, 0.08, 2000)
    dp_bit = p_max - parasitic(flows)
    ok = dp_bit > 0
    if criterion == "power":
        value = flows[ok] * dp_bit[ok]
        chosen = best.flow_rate * best.bit_pressure_drop
    else:
        value = flows[ok] * np.sqrt(dp_bit[ok])
        chosen = best.flow_rate * math.sqrt(best.bit_pressure_drop)
    assert chosen >= value.max() * (1 - 1e-5)  # the scan's grid: 4e-5 m^3/s apart
    share = m / (m + 1) if criterion == "power" else m / (m + 2)
    assert best.bit_pressure_drop / p_max == pytest.approx(share, rel=1e-6)
    # the nozzles give that drop at that flow (bit_nozzle_pressure_drop's formula)
    assert rho * best.flow_rate**2 / (2 * 0.95**2 * best.total_flow_area**2) == pytest.approx(
        best.bit_pressure_drop, rel=1e-9
    )


def test_bad_criterion():
    with pytest.raises(ValueError, match="criterion"):
        optimum_nozzles(lambda q: q, 1e6, 1200.0, criterion="speed")


IN2 = 0.0254**2  # [m^2]


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_nozzle_sizes_are_the_nearest_stocked_set(n):
    # every set of n whole-32nd sizes from 7 to 32, at most 1/32 apart, searched through: the
    # one chosen is as near the area as any of them (a search of its own, not the function's)
    from itertools import combinations_with_replacement

    sets = [c for c in combinations_with_replacement(range(7, 33), n) if c[-1] - c[0] <= 1]
    area = {c: math.pi / 4 * sum((x / 32 * 0.0254) ** 2 for x in c) for c in sets}
    rng = np.random.default_rng(n)
    lo, hi = min(area.values()), max(area.values())
    for target in rng.uniform(lo, hi, 60):
        got = nozzle_sizes(float(target), n)
        assert len(got) == n and list(got) == sorted(got) and got[-1] - got[0] <= 1
        best = min(abs(a - target) for a in area.values())
        # the same set or one as near: 1e-15 m^2 is rounding in the sum of squares
        assert abs(area[got] - target) <= best + 1e-15


def test_nozzle_sizes_of_the_textbooks_sets():
    # three 12/32 in nozzles: 0.3313 in^2 (Bourgoyne et al. 1986, table of nozzle areas);
    # 2 x 11 + 1 x 12: 0.2960 in^2; five 16/32 in of a PDC bit: 0.9817 in^2
    assert nozzle_sizes(0.3313 * IN2) == (12, 12, 12)
    assert nozzle_sizes(0.2960 * IN2) == (11, 11, 12)
    assert nozzle_sizes(0.9817 * IN2, 5) == (16, 16, 16, 16, 16)


@pytest.mark.parametrize(
    ("area_in2", "n", "match"),
    [
        (0.05, 3, "outside the 7/32 to 32/32 in stocked: use fewer nozzles"),
        (3.0, 3, "use more nozzles"),
        (0.3, 0, "n_nozzles must be a whole number in"),
        (0.3, 2.5, "n_nozzles must be a whole number in"),
        (-0.3, 3, "total_flow_area"),
    ],
)
def test_nozzle_sizes_refuses_what_no_stocked_set_gives(area_in2, n, match):
    with pytest.raises(ValueError, match=match):
        nozzle_sizes(area_in2 * IN2, n)
