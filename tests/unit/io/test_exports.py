"""The CSV export writes what pandas' ``to_csv`` writes, and the LAS export what lasio's
writer writes, a block of rows at a time."""

import copy
import math
from pathlib import Path

import lasio
import numpy as np
import pandas as pd
import pytest
import yaml

from drillsim.io import exports
from drillsim.io.exports import export_log, log_frame, write_csv, write_las
from drillsim.runner import run_scenario
from drillsim.scenario import scenario_yaml
from drillsim.store import RunStore


def _pandas(frame, path):
    frame.to_csv(path, index=False, float_format="%.6g")
    return path.read_bytes()


def test_floats_integers_and_strings_as_pandas_writes_them(tmp_path, rng):
    n = 500
    values = rng.normal(0.0, 1.0, n) * 10.0 ** rng.integers(-12, 12, n)
    values[::17] = np.nan
    values[1:4] = [math.inf, -math.inf, -0.0]
    frame = pd.DataFrame(
        {
            "Time [UTC]": [f"2026-01-01T00:00:{k % 60:02d}.000Z" for k in range(n)],
            "Elapsed [s]": np.arange(n, dtype=float) * 1.5,
            "Rig State Name": ["rotating", "sliding", "in slips"] * (n // 3) + ["off"] * (n % 3),
            "Value [kN]": values,
            "Count [-]": rng.integers(-5, 5, n),
            "Empty [m]": np.full(n, np.nan),
        }
    )
    got = write_csv(frame, tmp_path / "a.csv").read_bytes()
    assert got == _pandas(frame, tmp_path / "b.csv")
    # NaN is an empty field, inf as written by pandas
    lines = got.decode().splitlines()
    assert lines[1].split(",")[3] == "" and lines[2].split(",")[3] == "inf"
    # written a block of rows at a time: the same text whatever the block, one that divides
    # the rows and ones that do not, down to a row at a time
    for block in (1, 7, 100, 250, 499, 500, 501):
        assert write_csv(frame, tmp_path / "c.csv", block_rows=block).read_bytes() == got, block


@pytest.mark.parametrize("block", [0, -3, 2.5, None])
def test_a_block_that_is_not_a_whole_number_of_rows_is_refused(tmp_path, block):
    frame = pd.DataFrame({"A [m]": [1.0, 2.0]})
    with pytest.raises(ValueError, match="block_rows"):
        write_csv(frame, tmp_path / "a.csv", block_rows=block)


@pytest.mark.parametrize(
    "strings",
    [["a,b", "c"], ['say "hi"', "c"], ["", "c"], ["nan", "c"], ["line\nbreak", "c"], [None, "c"]],
)
def test_strings_the_row_format_does_not_cover_are_left_to_pandas(tmp_path, strings):
    frame = pd.DataFrame({"Name": strings, "Value [m]": [1.0, np.nan]})
    got = write_csv(frame, tmp_path / "a.csv").read_bytes()
    assert got == _pandas(frame, tmp_path / "b.csv")


def test_no_rows_and_no_columns(tmp_path):
    for frame in (pd.DataFrame({"A [m]": np.array([], dtype=float)}), pd.DataFrame()):
        got = write_csv(frame, tmp_path / "a.csv").read_bytes()
        assert got == _pandas(frame, tmp_path / "b.csv")


@pytest.fixture(scope="module")
def first_hour(tmp_path_factory):
    """The first hour of the short well with the roadmap driller, in a store of its own:
    every exported channel, NaN where a reading is not yet."""
    folder = tmp_path_factory.mktemp("first-hour")
    data = yaml.safe_load(scenario_yaml("short"))
    data.setdefault("simulation", {})["max_time"] = "1 h"
    res = run_scenario(data, folder, driller="roadmap")
    return folder, res.run_id


def test_a_runs_csv_export_is_pandas_text(tmp_path, first_hour):
    folder, run_id = first_hour
    store = RunStore(folder)
    try:
        got = export_log(store, run_id, "csv", tmp_path / "log.csv").read_bytes()
        frame = log_frame(store, run_id)
    finally:
        store.close()
    text = frame.copy()
    text["Time [UTC]"] = frame["Time [UTC]"].dt.strftime("%Y-%m-%dT%H:%M:%S.%f").str[:-3] + "Z"
    assert got == _pandas(text, tmp_path / "pandas.csv")
    assert len(got.decode().splitlines()) == len(frame) + 1 >= 3600  # the hour, 1 Hz


# -- LAS: the data section a row at a time, lasio's bytes -----------------------------------


def _lasio(las, path, fmt="%.6g"):
    """What lasio's own writer makes of ``las`` (a copy: lasio sets STRT/STOP/STEP on it)."""
    with open(path, "w") as fh:
        copy.deepcopy(las).write(fh, version=2.0, fmt=fmt)
    return Path(path).read_bytes()


def _las_file(columns: dict, null=None):
    las = lasio.LASFile()
    if null is not None:
        las.well["NULL"].value = null
    for mnem, values in columns.items():
        las.append_curve(mnem, np.asarray(values), unit="m", descr=mnem.lower())
    return las


_AWKWARD = [0.0, -0.0, math.nan, math.inf, -math.inf, 1e-300, -2.5e-7, 1.23456789e100, -999.25]


@pytest.mark.parametrize("block_rows", [1, 4, 10_000])
@pytest.mark.parametrize("fmt", ["%.6g", "%.3f", "%.10g", "%.4e"])
def test_las_rows_are_lasios_own_bytes(tmp_path, rng, fmt, block_rows):
    # awkward values in every column at shifted rows, and random ones of every magnitude
    n = 37
    index = np.arange(n) * 0.5 + 1200.0
    cols = {"DEPT": index}
    for k in range(5):
        v = rng.normal(0.0, 10.0 ** rng.integers(-6, 9), n)
        v[k : k + len(_AWKWARD)] = _AWKWARD
        cols[f"C{k}"] = v
    las = _las_file(cols)
    want = _lasio(las, tmp_path / "lasio.las", fmt)
    got = write_las(las, tmp_path / "ours.las", fmt=fmt, block_rows=block_rows).read_bytes()
    assert got == want
    # and lasio reads the file back, every curve
    back = lasio.read(str(tmp_path / "ours.las"))
    assert back.curves[0].mnemonic == "DEPT" and len(back.curves) == len(cols)


@pytest.mark.parametrize(
    "case",
    ["wrapped", "one row", "text curve", "width in the format", "null not as fmt prints it"],
)
def test_las_files_the_row_format_does_not_cover_are_left_to_lasio(tmp_path, case):
    cols = {"DEPT": np.array([1.0, 2.0, 3.0]), "X": np.array([0.5, math.nan, 2.0])}
    fmt, null = "%.6g", None
    if case == "wrapped":  # rows longer than a wrapped file's 79 characters
        cols.update({f"W{k}": np.array([1.0, 2.0, 3.0]) * k for k in range(9)})
    elif case == "one row":
        cols = {k: v[:1] for k, v in cols.items()}
    elif case == "text curve":
        cols["T"] = np.array(["a", "b", "c"], dtype=object)
    elif case == "width in the format":
        fmt = "%12.4f"
    elif case == "null not as fmt prints it":
        fmt = "%.1f"  # -999.25 printed as -999.2: lasio writes the null's own text
    las = _las_file(cols, null)
    if case == "wrapped":
        las.version["WRAP"].value = "YES"
    want = _lasio(las, tmp_path / "lasio.las", fmt)
    assert write_las(las, tmp_path / "ours.las", fmt=fmt).read_bytes() == want


@pytest.mark.parametrize("block", [0, -1, 1.5])
def test_las_block_that_is_not_a_whole_number_of_rows_is_refused(tmp_path, block):
    las = _las_file({"DEPT": np.array([1.0, 2.0])})
    with pytest.raises(ValueError, match="block_rows"):
        write_las(las, tmp_path / "x.las", block_rows=block)


@pytest.mark.parametrize("fmt", ["las", "las-depth"])
def test_a_runs_las_export_is_lasios_text(tmp_path, first_hour, monkeypatch, fmt):
    folder, run_id = first_hour
    store = RunStore(folder)
    try:
        got = export_log(store, run_id, fmt, tmp_path / "ours.las").read_bytes()

        # the same export with lasio writing the whole file itself
        def lasio_itself(las, path, fmt):
            _lasio(las, path, fmt)
            return Path(path)

        monkeypatch.setattr(exports, "write_las", lasio_itself)
        want = export_log(store, run_id, fmt, tmp_path / "lasio.las")
    finally:
        store.close()
    assert got == Path(want).read_bytes()
    assert len(got.decode().splitlines()) > (3600 if fmt == "las" else 10)
