import numpy as np
import pytest

from drillsim.hydraulics import BinghamPlastic, HerschelBulkley
from drillsim.hydraulics.rheology import FANN_SHEAR_RATE, FANN_STRESS


def test_bingham_from_fann_is_api_pv_yp():
    b = BinghamPlastic.from_fann(55.0, 35.0)
    # the mud-report numbers: PV = 20 cP, YP = 15 lbf/100 ft^2
    assert b.plastic_viscosity == pytest.approx(0.020, rel=1e-12)
    assert b.yield_point == pytest.approx(15 * 0.47880259, rel=1e-12)
    tau = b.stress(np.array([0.0, 511.0]))
    np.testing.assert_allclose(tau, [b.yield_point, b.yield_point + 511 * 0.020])


def test_herschel_bulkley_fit_recovers_parameters():
    tau0, k, n = 4.0, 0.25, 0.72
    rpms = [600.0, 300.0, 200.0, 100.0, 6.0, 3.0]
    # readings made from the model, tau0 chosen so that 2 R3 - R6 returns it exactly enough:
    dial = {r: (tau0 + k * (r * FANN_SHEAR_RATE) ** n) / FANN_STRESS for r in rpms}
    hb = HerschelBulkley.from_fann(dial)
    # exact readings of a Herschel-Bulkley fluid: the least-squares fit recovers it to the
    # solver's tolerance (1e-6 relative leaves room for the bound handling)
    assert hb.yield_stress == pytest.approx(tau0, rel=1e-6)
    assert hb.consistency_index == pytest.approx(k, rel=1e-6)
    assert hb.flow_index == pytest.approx(n, rel=1e-6)


@pytest.mark.parametrize(
    ("args", "message"),
    [((30.0, 35.0), "must exceed"), ((80.0, 35.0), "negative yield point"), ((-1.0, 3.0), "r600")],
)
def test_bad_fann(args, message):
    with pytest.raises(ValueError, match=message):
        BinghamPlastic.from_fann(*args)


def test_bad_models():
    with pytest.raises(ValueError, match="plastic_viscosity"):
        BinghamPlastic(0.0, 5.0)
    with pytest.raises(ValueError, match="flow_index"):
        HerschelBulkley(2.0, 0.3, 0.0)
    with pytest.raises(ValueError, match="must not fall"):
        HerschelBulkley.from_fann({600.0: 50.0, 300.0: 60.0, 3.0: 5.0})
