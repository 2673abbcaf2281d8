"""Friction-factor calibration on the real Volve 15/9-F-9 A logs."""

import glob

import numpy as np

from drillsim.drillstring import Component, DrillString
from drillsim.io import read_witsml_log, read_witsml_trajectory
from drillsim.mechanics import StringModel
from drillsim.wellbore import HoleSection, Wellbore
from tests.conftest import shared_path

# Rig activity codes of the F-9 log header: 17 = tripping out (7) while circulating flag (10).
TRIPPING_OUT = 17.0


def test_f9_trip_out_hookloads():
    folder = shared_path("volve", "15_9-F-9")
    log = read_witsml_log(sorted(glob.glob(str(folder / "log" / "GenTime" / "*.xml"))))
    survey = read_witsml_trajectory(folder / "trajectory" / "1.xml")
    sel = log[(log["RigActivityCode [unitless]"] == TRIPPING_OUT) & (log["BITDEP [m]"] > 50.0)]
    assert len(sel) > 500
    # the string in hole: 5 1/2 in drill pipe of the F-9 A tubular (tubular/1.xml)
    string = DrillString(
        (
            Component(
                "drill_pipe", 0.1397, 0.123825, 886.0, tool_joint_od=0.18415, tool_joint_length=0.9
            ),
        )
    )
    wb = Wellbore(
        (
            HoleSection(0.0, 397.0, 0.31496, True, 0.2),
            HoleSection(397.0, 941.0, 0.216789, True, 0.2),
            HoleSection(941.0, 1206.0, 0.2159, False, 0.3),
        )
    )
    rho = float(np.nanmedian(log["MWIN [kg/m3]"]))
    model = StringModel(survey, string, wb, rho, max_course=50.0)
    depths = np.round(sel["BITDEP [m]"].to_numpy(), 0)  # 1 m bins: the geometry is cached
    hook = sel["HKLD_AVG [N]"].to_numpy()
    cal = model.calibrate_friction(depths, hook, "pickup", fit_offset=True)
    # Above 360 m the F-9 A hole is vertical (inclination < 0.5 deg): drag cannot show in the
    # hookload, and the calibration must say the friction factor is not identifiable rather
    # than report a number.
    assert survey.inc[survey.md <= 360.0].max() < 0.5
    assert not cal.identifiable
    assert cal.friction_std_error > 0.5
    # The offset is the block, top drive and whatever hangs below the string that the
    # channel includes: hundreds of kN on this rig, positive.
    assert 1e5 < cal.offset < 1e6
