"""read_drilling_log: mnemonics, units, flags and clear errors."""

import numpy as np
import pytest

from drillsim.io.drilling_log import LogError, read_drilling_log


def _write(tmp_path, text, name="log.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_units_row_and_aliases(tmp_path):
    p = _write(
        tmp_path,
        "DEPT,HKLD,SWOB,TQA,RPM,SPPA\nft,klbf,klbf,kft.lbf,rpm,psi\n"
        "1000,200,20,10,120,3000\n1001,201,21,11,121,3010\n",
    )
    log = read_drilling_log(p)
    assert log.index == "depth"
    # 1000 ft = 304.8 m exactly; 200 klbf = 889.64 kN; 3000 psi = 20.684 MPa (unit definitions)
    assert log.position[0] == pytest.approx(304.8)
    assert log.values("hookload")[0] == pytest.approx(200 * 4448.2216, rel=1e-6)
    assert log.values("spp")[0] == pytest.approx(3000 * 6894.757, rel=1e-6)
    assert log.values("surface_torque")[0] == pytest.approx(10 * 1355.818, rel=1e-6)


def test_header_units_time_stamps_and_mapping(tmp_path):
    p = _write(
        tmp_path,
        "time_utc,Weight [t],Block (m)\n2020-01-01T00:00:00Z,100,10\n"
        "2020-01-01T00:00:10Z,101,9\n2020-01-01T00:00:20Z,101,9\n"
        "2020-01-01T00:01:20Z,102,8\n",
    )
    log = read_drilling_log(p, mapping={"Weight": "hookload", "Block": "block_position"})
    assert log.index == "time"
    assert list(log.position) == [0.0, 10.0, 20.0, 80.0]
    # a tonne on the hook is 9.80665 kN (standard gravity)
    assert log.values("hookload")[0] == pytest.approx(980665.0)
    # the 60 s step after two of 10 s is a gap (over 3 x the median step)
    assert list(log.flags["gap"]) == [False, False, False, True]


def test_fill_duplicates_flagged_not_dropped(tmp_path):
    p = _write(tmp_path, "MD,HKLD,RPM\nm,kN,rpm\n1,10,5\n2,10,5\n3,11,5\n")
    log = read_drilling_log(p)
    assert list(log.flags["repeat"]) == [False, True, False]
    assert len(log.data) == 3 and len(log.distinct().data) == 2


def test_unknown_unit_names_the_column(tmp_path):
    p = _write(tmp_path, "MD,HKLD\nm,furlongs\n1,10\n2,11\n")
    with pytest.raises(LogError, match=r"HKLD.*furlongs"):
        read_drilling_log(p)


def test_missing_unit_is_an_error_with_the_fix(tmp_path):
    p = _write(tmp_path, "MD [m],HKLD\n1,10\n2,11\n")
    with pytest.raises(LogError, match=r"HKLD.*no unit"):
        read_drilling_log(p)
    log = read_drilling_log(p, units={"HKLD": "kN"})
    assert log.values("hookload")[1] == pytest.approx(11e3)


def test_text_in_a_number_column_names_row(tmp_path):
    p = _write(tmp_path, "MD,HKLD\nm,kN\n1,10\n2,abc\n")
    with pytest.raises(LogError, match=r"row 2.*abc"):
        read_drilling_log(p)


def test_bad_mapping_lists_the_channels(tmp_path):
    p = _write(tmp_path, "MD,HKLD\nm,kN\n1,10\n")
    with pytest.raises(LogError, match="not a log channel"):
        read_drilling_log(p, mapping={"HKLD": "hook"})


def test_las_written_by_lasio(tmp_path):
    # a LAS file written by lasio itself (not by drillsim's exporter)
    import lasio

    las = lasio.LASFile()
    las.append_curve("DEPT", np.array([1500.0, 1500.5, 1501.0]), unit="m")
    las.append_curve("ROP", np.array([20.0, 21.0, 22.0]), unit="m/h")
    las.append_curve("WOB", np.array([10.0, 11.0, 12.0]), unit="t")
    p = tmp_path / "x.las"
    with p.open("w") as fh:
        las.write(fh, version=2.0)
    log = read_drilling_log(p)
    assert log.index == "depth"
    assert log.values("rop")[2] == pytest.approx(22.0 / 3600.0)
    assert log.values("wob_surface")[0] == pytest.approx(98066.5)


def test_las_with_its_units_in_capitals(tmp_path):
    # LAS files from logging units often write units in capitals: "F" for feet, "KLBF",
    # "KFT.LBF", "PSI", "F/HR", "GPM". Each is the same quantity as in lower case (the NIST
    # factors: ft = 0.3048 m, lbf = 4.4482216152605 N, psi = 6894.757293168 Pa, gal =
    # 3.785411784e-3 m^3); 1e-12 relative is the conversion's rounding only
    import lasio

    las = lasio.LASFile()
    las.append_curve("DEPT", np.array([5000.0, 5001.0]), unit="F")
    las.append_curve("HKLD", np.array([200.0, 201.0]), unit="KLBF")
    las.append_curve("TQA", np.array([10.0, 11.0]), unit="KFT.LBF")
    las.append_curve("SPPA", np.array([3000.0, 3010.0]), unit="PSI")
    las.append_curve("ROP", np.array([60.0, 61.0]), unit="F/HR")
    las.append_curve("TFLO", np.array([600.0, 601.0]), unit="GPM")
    las.append_curve("RPM", np.array([120.0, 121.0]), unit="RPM")
    p = tmp_path / "caps.las"
    with p.open("w") as fh:
        las.write(fh, version=2.0)
    log = read_drilling_log(p)
    assert log.position[0] == pytest.approx(5000 * 0.3048, rel=1e-12)
    assert log.values("hookload")[0] == pytest.approx(200e3 * 4.4482216152605, rel=1e-12)
    assert log.values("surface_torque")[0] == pytest.approx(
        10e3 * 0.3048 * 4.4482216152605, rel=1e-12
    )
    assert log.values("spp")[0] == pytest.approx(3000 * 6894.757293168, rel=1e-12)
    assert log.values("rop")[0] == pytest.approx(60 * 0.3048 / 3600.0, rel=1e-12)
    assert log.values("flow_in")[0] == pytest.approx(600 * 3.785411784e-3 / 60.0, rel=1e-12)
    assert log.values("surface_rpm")[1] == pytest.approx(121.0)


def test_not_a_file(tmp_path):
    with pytest.raises(LogError, match="no such file"):
        read_drilling_log(tmp_path / "nope.csv")
