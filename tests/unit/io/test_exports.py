"""The CSV export writes what pandas' ``to_csv`` writes, a row at a time."""

import math

import numpy as np
import pandas as pd
import pytest
import yaml

from drillsim.io.exports import export_log, log_frame, write_csv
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


def test_a_runs_csv_export_is_pandas_text(tmp_path):
    # the first hour of the short well: every exported channel, NaN where a reading is not yet
    data = yaml.safe_load(scenario_yaml("short"))
    data.setdefault("simulation", {})["max_time"] = "1 h"
    res = run_scenario(data, tmp_path, driller="roadmap")
    store = RunStore(tmp_path)
    try:
        got = export_log(store, res.run_id, "csv", tmp_path / "log.csv").read_bytes()
        frame = log_frame(store, res.run_id)
    finally:
        store.close()
    text = frame.copy()
    text["Time [UTC]"] = frame["Time [UTC]"].dt.strftime("%Y-%m-%dT%H:%M:%S.%f").str[:-3] + "Z"
    assert got == _pandas(text, tmp_path / "pandas.csv")
    assert len(got.decode().splitlines()) == len(frame) + 1 >= 3600  # the hour, 1 Hz
