"""Minimum curvature against published and operator-computed positions."""

import glob

import numpy as np
import pytest

from drillsim.io import read_survey_csv, read_witsml_trajectory
from tests.conftest import shared_path


def iscwsa_files():
    folder = shared_path("reference", "iscwsa")
    files = sorted(glob.glob(str(folder / "*.csv")))
    assert files, f"no ISCWSA files in {folder}"
    return files


def test_iscwsa_wells_to_their_published_rounding():
    for f in iscwsa_files():
        s = read_survey_csv(f)
        ref = s.reference
        for key in ("tvd", "north", "east"):
            if key not in ref:
                continue
            # Published to 0.01 m: a correct result is within half a unit (0.005 m) of every
            # value; 1e-6 m more allows the double rounding of the spreadsheet.
            err = np.abs(getattr(s, key) - ref[key])
            assert np.nanmax(err) <= 0.005 + 1e-6, (f, key, np.nanmax(err))


@pytest.mark.parametrize("well", ["15_9-F-9", "15_9-F-7"])
def test_volve_trajectories_match_the_operator(well):
    s = read_witsml_trajectory(shared_path("volve", well, "trajectory", "1.xml"))
    ref = s.reference
    # The service company's positions are minimum curvature in double precision: 1e-6 m
    # and 1e-6 deg/30 m leave room only for the decimal export of the angles.
    for key in ("tvd", "north", "east"):
        np.testing.assert_allclose(getattr(s, key), ref[key], atol=1e-6, err_msg=key)
    np.testing.assert_allclose(s.dls, ref["dls"], atol=1e-6)


def test_build_arc_converges_to_the_exact_circle():
    # Stations on a circle of radius R, any spacing: minimum curvature is exact, so the error
    # stays at rounding for every course length rather than shrinking with it.
    from drillsim.trajectory import minimum_curvature

    r = 300.0
    for n in (2, 5, 50, 500):
        md = np.linspace(0.0, r * np.pi / 3, n)
        s = minimum_curvature(md, np.degrees(md / r), np.full(n, 77.0))
        assert s.tvd[-1] == pytest.approx(r * np.sin(np.pi / 3), abs=1e-9)
        assert np.hypot(s.north[-1], s.east[-1]) == pytest.approx(
            r * (1 - np.cos(np.pi / 3)), abs=1e-9
        )
