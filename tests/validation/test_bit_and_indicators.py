"""The bit model and indicators reproduced in field units, and the classifier on real logs."""

import glob

import numpy as np
import pytest

from drillsim.bit import drillbotics_bit_model
from drillsim.diagnosis import DysfunctionClassifier
from drillsim.indicators import mechanical_specific_energy
from drillsim.io import read_witsml_log
from drillsim.units import from_si
from drillsim.units import parse_quantity as q
from tests.conftest import shared_path


@pytest.mark.parametrize(
    ("fa", "ba", "wob_lbf", "rpm", "eff", "d_in", "ccs_psi", "fs_lbf", "scf"),
    [
        (1.0, 0.5, 20_000.0, 120.0, 0.35, 8.5, 10_000.0, 0.0, 0.0),
        (1.3, 0.8, 35_000.0, 80.0, 0.25, 12.25, 18_000.0, 3_000.0, 0.4),
        (0.7, 1.1, 5_000.0, 200.0, 0.6, 6.0, 4_000.0, 800.0, 1.0),
    ],
)
def test_dsats_model_in_field_units(fa, ba, wob_lbf, rpm, eff, d_in, ccs_psi, fs_lbf, scf):
    # The published equations, evaluated here directly in their own units:
    mu = fa * ba
    rop_fph = 13.33 * rpm * mu * wob_lbf * eff / (d_in * ccs_psi)
    tob_ftlbf = d_in * mu * wob_lbf / 36.0
    lat_fph = scf * fs_lbf * rpm / (d_in * ccs_psi)
    r = drillbotics_bit_model(
        fa,
        ba,
        q(f"{wob_lbf} lbf", "force"),
        rpm,
        eff,
        q(f"{d_in} in", "diameter"),
        q(f"{ccs_psi} psi", "stress"),
        q(f"{fs_lbf} lbf", "force"),
        scf,
    )
    # through the units layer and back: exact up to floating-point rounding
    assert from_si(r.rop, "rop", "ft/h") == pytest.approx(rop_fph, rel=1e-12)
    assert from_si(r.tob, "torque", "ft*lbf") == pytest.approx(tob_ftlbf, rel=1e-12)
    assert from_si(r.rop_lateral, "rop", "ft/h") == pytest.approx(lat_fph, rel=1e-12, abs=1e-15)


def test_mse_worked_field_example():
    # Worked example in the style of Dupriest & Koederitz (SPE 92194, 2005): 12 1/4 in bit,
    # 30 klbf, 100 rpm, 15 kft.lbf, 50 ft/h. By hand in field units:
    #   thrust  = 4 * 30000 / (pi * 12.25^2)              =    254.6 psi
    #   torsion = 480 * 100 * 15000 / (12.25^2 * 50)      = 95,960.0 psi
    mse = mechanical_specific_energy(
        q("30 klbf", "force"),
        100.0,
        q("15 kft.lbf", "torque"),
        q("50 ft/h", "rop"),
        q("12.25 in", "diameter"),
    )
    # the hand figures are rounded to 0.1 psi
    assert from_si(mse, "stress", "psi") == pytest.approx(254.6 + 95_960.0, abs=0.2)


def test_classifier_on_volve_f9_trip_log():
    folder = shared_path("volve", "15_9-F-9", "log", "GenTime")
    log = read_witsml_log(sorted(glob.glob(str(folder / "*.xml"))))
    # The F-9 A logs here hold no drilling (no ROP, the MSE channel is 0): a trip and work in
    # the vertical top hole. The classifier must stay silent rather than invent a dysfunction.
    assert float(log["ROP_AVG [m/s]"].max()) == 0.0
    assert float(log["MSE [Pa]"].abs().max()) == 0.0
    clf = DysfunctionClassifier(0.2159)
    out = clf.classify(
        log["WOB_AVG [N]"].clip(lower=0).to_numpy(),
        log["BIT_RPM_AVG [rpm]"].to_numpy(),
        log["TORQUE_AVG [N.m]"].clip(lower=0).to_numpy(),
        log["ROP_AVG [m/s]"].to_numpy(),
    )
    assert {d.label for d in out} == {"normal"}
    assert np.all([d.evidence == {} for d in out])
