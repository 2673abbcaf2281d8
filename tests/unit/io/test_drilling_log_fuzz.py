"""Fuzz: a mutated drilling log (CSV text, a LAS file) gives a LogError that says what is
wrong, or a log whose values are finite numbers or flagged as missing -- never another
exception, an inf, or a hang."""

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from drillsim.io.drilling_log import LogError, read_drilling_log

GOOD = (
    "DEPT,HKLD,SWOB,TQA,RPM,SPPA,TFLO,ROP\n"
    "m,kN,kN,kN.m,rpm,kPa,L/min,m/h\n"
    "1000,800,80,6.5,150,14000,2200,25\n"
    "1000.5,801,81,6.4,151,14010,2210,26\n"
    "1001,802,79,6.6,149,13990,2190,24\n"
)
TOKENS = ["nan", "inf", "-inf", "1e999", "", "abc", "-999.25", ",", "\n", "klbf", "furlong"]

SETTINGS = settings(
    max_examples=150,  # a few seconds; the suite's other fuzz tests take as many
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


def _check(path):
    try:
        log = read_drilling_log(path)
    except LogError as exc:
        assert str(exc)
        return
    values = log.data.to_numpy(dtype=float)
    assert not np.isinf(values).any()
    # a missing value is flagged, not hidden
    assert (np.isnan(values).sum(axis=1) == log.flags["missing"].to_numpy()).all()
    assert np.isfinite(log.position).all()


@SETTINGS
@given(
    cut=st.integers(min_value=0, max_value=len(GOOD)),
    at=st.integers(min_value=0, max_value=len(GOOD)),
    token=st.sampled_from(TOKENS),
    junk=st.binary(max_size=8),
    encoding=st.sampled_from(["utf-8", "utf-16", "latin-1"]),
)
# found by this test: "nan" in the units row hid it, and the index's text became a bare
# ValueError instead of a LogError naming the column and the row
@example(cut=64, at=64, token="nan", junk=b"", encoding="utf-8")
def test_mutated_csv(tmp_path, cut, at, token, junk, encoding):
    text = GOOD[:at] + token + GOOD[at:]
    raw = text.encode(encoding)
    raw = raw[: max(cut, 0)] + junk if cut < len(raw) else raw + junk
    path = tmp_path / "log.csv"
    path.write_bytes(raw)
    _check(path)


@SETTINGS
@given(cut=st.integers(min_value=0, max_value=600), junk=st.binary(max_size=16))
def test_truncated_las(tmp_path, cut, junk):
    import lasio

    las = lasio.LASFile()
    las.append_curve("DEPT", np.array([1000.0, 1000.5, 1001.0]), unit="m")
    las.append_curve("HKLD", np.array([800.0, 801.0, 802.0]), unit="kN")
    las.append_curve("ROP", np.array([25.0, 26.0, 24.0]), unit="m/h")
    full = tmp_path / "full.las"
    with full.open("w") as fh:
        las.write(fh, version=2.0)
    raw = full.read_bytes()
    path = tmp_path / "x.las"
    path.write_bytes(raw[:cut] + junk)
    _check(path)
