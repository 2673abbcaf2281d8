"""drillsim calibrate and drillsim replay: outputs written, user mistakes a clear error."""

import re

import numpy as np
from typer.testing import CliRunner

from drillsim.cli import app


def _depth_log(path, n=60):
    # an on-bottom depth log of the short well below its shoe (1,200 m): what a mud logger
    # exports, field units
    md = np.linspace(1205.0, 1340.0, n)
    rows = ["DEPT,HKLD,SWOB,TQA,RPM,SPPA,TFLO,ROP", "m,kN,kN,kN.m,rpm,kPa,L/min,m/h"]
    for d in md:
        rows.append(f"{d:.2f},{500 + 0.05 * d:.2f},80,6.5,150,14000,2200,25")
    path.write_text("\n".join(rows) + "\n")
    return path


def test_calibrate_writes_scenario_page_and_estimates(tmp_path):
    log = _depth_log(tmp_path / "log.csv")
    out = tmp_path / "cal"
    res = CliRunner().invoke(app, ["calibrate", str(log), "--scenario", "short", "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert (out / "short-calibrated.yaml").is_file()
    assert "<svg" in (out / "calibration.html").read_text()
    text = (out / "estimates.csv").read_text()
    assert "hookload_offset" in text and "open_hole_friction" in text
    # the calibrated scenario is a valid scenario
    res = CliRunner().invoke(app, ["scenario", "validate", str(out / "short-calibrated.yaml")])
    assert res.exit_code == 0, res.output


def test_replay_writes_its_table(tmp_path):
    log = _depth_log(tmp_path / "log.csv", n=20)
    out = tmp_path / "rep"
    res = CliRunner().invoke(
        app, ["replay", str(log), "--scenario", "short", "-o", str(out), "--bin", "10"]
    )
    assert res.exit_code == 0, res.output
    table = (out / "replay.csv").read_text().splitlines()
    assert len(table) > 5 and "hookload measured [N]" in table[0]


def test_unknown_unit_is_a_clear_error(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("DEPT,HKLD\nm,furlong\n1300,500\n1301,501\n")
    res = CliRunner().invoke(app, ["calibrate", str(log), "--scenario", "short"])
    assert res.exit_code == 2
    assert "furlong" in res.output and "HKLD" in res.output


def test_bad_map_is_a_usage_error(tmp_path):
    log = _depth_log(tmp_path / "log.csv", n=5)
    res = CliRunner().invoke(
        app, ["calibrate", str(log), "--scenario", "short", "--map", "HKLD:hookload"]
    )
    assert res.exit_code == 2 and "COLUMN=channel" in res.output


def test_an_output_folder_where_a_file_stands_is_refused_before_the_work(tmp_path):
    # once the calibration ran, then failed making its folder with FileExistsError's traceback
    log = _depth_log(tmp_path / "log.csv")
    a_file = tmp_path / "results.txt"
    a_file.write_text("x")
    for command, out in (("calibrate", a_file), ("replay", a_file / "sub")):
        res = CliRunner().invoke(app, [command, str(log), "--scenario", "short", "-o", str(out)])
        words = " ".join(re.sub("[\u2500-\u257f]", " ", res.output).split())  # no box lines
        assert res.exit_code == 2, (command, res.output)
        assert "--output" in words and "is a file, not a folder" in words
        assert "Traceback" not in res.output
    assert a_file.read_text() == "x"  # left as it was
