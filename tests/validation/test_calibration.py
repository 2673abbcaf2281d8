"""Calibration, rig states and replay on a log drillsim drilled itself, then on real Volve data.

The simulated log is the ``deviated`` test scenario (50 deg through the casing, so drag shows),
exported to CSV by drillsim, then given what a rig's log has: an offset of 150 kN on the
hookload (the travelling equipment a channel includes), 3 kN of extra noise and 5 % of its rows
dropped (gaps). The calibration starts from other friction factors than the ones drilled with.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from drillsim.calibration import calibrate
from drillsim.io import read_survey_csv
from drillsim.io.drilling_log import read_drilling_log
from drillsim.io.exports import export_log
from drillsim.replay import replay
from drillsim.rig_states import ObservedState, classify_rig_states, simulated_states
from drillsim.runner import run_scenario
from drillsim.store import RunStore
from tests.conftest import shared_path

SCENARIO = Path(__file__).parents[1] / "data" / "deviated.yaml"
OFFSET = 150e3  # [N] added to the exported hookload
TRUE = {"cased_friction": 0.20, "open_hole_friction": 0.35, "hookload_offset": OFFSET}


@pytest.fixture(scope="module")
def drilled(tmp_path_factory):
    folder = tmp_path_factory.mktemp("deviated")
    res = run_scenario(str(SCENARIO), folder, driller="roadmap")
    store = RunStore(folder)
    csv = export_log(store, res.run_id, "csv", folder / "log.csv")
    las = export_log(store, res.run_id, "las", folder / "log.las")
    ref = store.log(res.run_id)
    store.close()
    frame = pd.read_csv(csv)
    rng = np.random.default_rng(7)
    frame["Hookload [kN]"] += OFFSET / 1e3 + rng.normal(0.0, 3.0, len(frame))
    frame = frame[rng.random(len(frame)) >= 0.05]
    noisy = folder / "noisy.csv"
    frame.to_csv(noisy, index=False)
    return {"csv": csv, "las": las, "noisy": noisy, "ref": ref}


@pytest.mark.parametrize("kind", ["csv", "las"])
def test_own_exports_read_back_unchanged(drilled, kind):
    log = read_drilling_log(drilled[kind])
    ref = drilled["ref"]
    assert log.index == "time"
    assert np.array_equal(log.position, ref.index.to_numpy())
    assert len(log.channels) >= 20
    for col in log.data.columns:
        # both exports write 6 significant digits: a relative 5e-6 is their rounding
        np.testing.assert_allclose(
            log.data[col].to_numpy(), ref[col].to_numpy(), rtol=5e-6, atol=1e-9, err_msg=col
        )


def test_rig_states_agree_with_the_simulator(drilled):
    log = read_drilling_log(drilled["noisy"])
    got = classify_rig_states(log)
    want = simulated_states(log.values("rig_state"))
    assert np.mean(got == want) >= 0.98  # the bar
    # and it sees the connections: slips, pick-ups, going back to bottom
    for s in (ObservedState.IN_SLIPS, ObservedState.TRIPPING_OUT, ObservedState.TRIPPING_IN):
        assert (got == s).sum() > 10


def test_calibration_recovers_what_it_was_drilled_with(drilled, tmp_path):
    sc = yaml.safe_load(SCENARIO.read_text())
    sc["hole"][0]["friction"] = 0.30  # start away from the truth
    sc["hole"][1]["friction"] = 0.20
    log = read_drilling_log(drilled["noisy"])
    cal = calibrate(log, sc)
    for name, truth in TRUE.items():
        e = cal.estimates[name]
        assert e.identifiable, e.verdict
        # within 3 stated standard errors (99.7 % for an unbiased, normal estimator)
        assert abs(e.value - truth) < 3.0 * e.std_error, (name, e.value, e.std_error)
    # the torque's friction factors are those of the same hole, to a tenth of each factor
    # drilled with (0.02 of 0.20, 0.03 of 0.35): the precision torque is calibrated to in
    # practice, where 0.05 separates one mud system from another
    assert abs(cal.estimates["torque_cased_friction"].value - 0.20) < 0.02
    assert abs(cal.estimates["torque_open_hole_friction"].value - 0.35) < 0.03
    out = cal.calibrated_scenario()
    assert out["hole"][0]["friction"] == pytest.approx(
        0.20, abs=3 * cal.estimates["cased_friction"].std_error
    )
    # the offset written as the sensor's bias: 3 % of 150 kN is 3.5 of its stated 1.3 kN errors
    assert out["sensors"]["hookload"]["bias"] == pytest.approx(OFFSET, rel=0.03)
    page = tmp_path / "cal.html"
    cal.write_html(page)
    assert "<svg" in page.read_text()


def test_replay_of_own_log_matches(drilled):
    log = read_drilling_log(drilled["csv"])
    res = replay(log, str(SCENARIO))
    s = res.summary().set_index("channel")
    # the same scenario replayed: the hookload, torque and SPP agree to 1 %, the sensor noise
    # and the depth bins' medians aside
    for ch in ("hookload", "surface_torque", "spp"):
        assert s.loc[ch, "mean |residual| / measured"] < 0.01, ch


# -- Volve ---------------------------------------------------------------------------------
EXAMPLES = Path(__file__).parents[2] / "examples"


def test_volve_f4_cased_friction_from_the_trips():
    folder = shared_path("volve-drilling", "15_9-F-4")
    log = read_drilling_log(folder / "trip_10s_CementData.csv")
    sv = read_survey_csv(folder / "trajectory.csv")
    # the one string (7 in tubing below 5 1/2 in drill pipe), run in and pulled out
    window = ("2016-10-05T00:30:00", "2016-10-05T15:00:00")
    cal = calibrate(log, str(EXAMPLES / "volve-f4-trip.yaml"), sv, window=window)
    mu = cal.estimates["cased_friction"]
    assert mu.identifiable
    # published cased-hole friction factors in water-based fluids: 0.15-0.35 (Aadnoy et al.,
    # SPE 118793; Johancsik et al., 1984)
    assert 0.15 < mu.value < 0.35
    # the offset is the travelling equipment; the hook's load in the slips measures it
    # directly (650-670 kN by the data's README). They differ by the weight the assumed
    # tubing and pipe weights miss: 5 % of the 1.4 MN string is 70 kN.
    off = cal.estimates["hookload_offset"]
    states = classify_rig_states(log)
    in_slips = np.median(log.values("hookload")[states == ObservedState.IN_SLIPS])
    assert abs(off.value - in_slips) < 0.1 * 1.4e6
    # no string below the shoe: the open hole's friction cannot be had from this log
    assert not cal.estimates["open_hole_friction"].identifiable
    # the logging company's own rig state, an outside reference: its "in slips" samples
    # (code 4, plus the circulating and rotating flags) are in slips by the classifier too.
    # Its other codes mark phases (a whole trip), not what the string does each 10 s.
    code = log.other["rig_activity_code"].to_numpy()
    theirs = (code % 100) % 10 == 4
    assert np.mean(states[theirs] == ObservedState.IN_SLIPS) > 0.9  # 94.6 % measured


def test_volve_f9a_calibrated_and_replayed():
    folder = shared_path("volve-drilling", "15_9-F-9A")
    log = read_drilling_log(folder / "drilling_depth_12.25in.csv")
    sv = read_survey_csv(folder / "trajectory.csv")
    cal = calibrate(log, str(EXAMPLES / "volve-f9a.yaml"), sv)
    # an on-bottom log has no pick-up: the offset is fitted, the friction factors are not
    assert cal.estimates["hookload_offset"].identifiable
    assert not cal.estimates["open_hole_friction"].identifiable
    assert len(cal.drillability) > 50
    assert (cal.drillability["ccs [Pa]"] > 0).all()
    res = replay(log, cal.calibrated_scenario(), sv)
    s = res.summary().set_index("channel")
    # the hookload with the fitted offset: within 1 % of the measurement on average
    assert s.loc["hookload", "mean |residual| / measured"] < 0.01
    # the SPP with assumed rheology and nozzles: within 10 %
    assert s.loc["spp", "mean |residual| / measured"] < 0.10


def test_volve_witsml_log_through_the_reader():
    # the WITSML 1.4.1.1 chunks of the F-9 real-time log, read as one time-indexed log
    folder = shared_path("volve", "15_9-F-9", "log", "GenTime")
    log = read_drilling_log(folder)
    assert log.index == "time" and log.start is not None
    for ch in ("bit_depth", "hookload", "surface_torque", "surface_rpm", "wob_surface", "flow_in"):
        assert log.has(ch), ch
    # SI through the units layer: a hookload in hundreds of kN, not tonnes or klbf
    assert 1e5 < np.nanmedian(log.values("hookload")) < 5e6
    states = classify_rig_states(log)
    code = np.nan_to_num(log.other["RigActivityCode"].to_numpy())
    theirs = (code % 100) % 10 == 4  # the logging company's "in slips"
    assert np.mean(states[theirs] == ObservedState.IN_SLIPS) > 0.85  # 89 % measured
