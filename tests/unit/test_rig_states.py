"""Rig-state rules on hand-made samples: one case per state."""

import numpy as np
import pandas as pd

from drillsim.rig_states import ObservedState as S
from drillsim.rig_states import RigStateThresholds, classify_rig_states


def _log(bit, hole, hook, rpm, flow, wob):
    n = len(bit)
    return pd.DataFrame(
        {
            "bit_depth [m]": bit,
            "hole_depth [m]": hole,
            "hookload [N]": hook,
            "surface_rpm [rpm]": rpm,
            "flow_in [m3/s]": flow,
            "wob_surface [N]": wob,
        },
        index=pd.Index(np.arange(n, dtype=float) * 10.0, name="time [s]"),
    )


def test_each_state():
    # 10 s samples; the bit moves 5 m in 10 s (0.5 m/s) when tripping
    log = _log(
        bit=[1000, 1000, 999, 999, 999, 999, 990, 985, 980, 985, 990],
        hole=1000.0,
        hook=[9e5, 9e5, 9.5e5, 9.5e5, 9.5e5, 2e5, 9.8e5, 9.8e5, 9.8e5, 8.5e5, 8.5e5],
        rpm=[120, 0, 120, 0, 0, 0, 0, 0, 0, 0, 0],
        flow=[0.04, 0.04, 0.04, 0.04, 0.0, 0.0, 0, 0, 0, 0, 0],
        wob=[8e4, 8e4, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    )
    # speed_min 0.1 m/s: the 1 m pick-up between samples 1 and 2 is not a trip
    got = classify_rig_states(log, RigStateThresholds(slips_hookload=4e5, speed_min=0.1))
    assert got[0] == S.ROTARY_DRILLING
    assert got[1] == S.SLIDE_DRILLING
    assert got[2] == S.ROTATING_OFF_BOTTOM
    assert got[3] == S.CIRCULATING
    assert got[4] == S.STATIONARY
    assert got[5] == S.IN_SLIPS
    assert got[7] == S.TRIPPING_OUT  # 990 -> 980 m around it: going up
    assert got[9] == S.TRIPPING_IN


def test_depth_log_without_bit_depth_is_on_bottom():
    log = pd.DataFrame(
        {"surface_rpm [rpm]": [100.0, 0.0], "wob_surface [N]": [5e4, 5e4]},
        index=pd.Index([500.0, 500.5], name="depth [m]"),
    )
    assert list(classify_rig_states(log)) == [S.ROTARY_DRILLING, S.SLIDE_DRILLING]


def test_missing_bit_depth_in_time_log_is_unknown():
    log = pd.DataFrame({"hookload [N]": [1e5, 1e5]}, index=pd.Index([0.0, 1.0], name="time [s]"))
    assert list(classify_rig_states(log)) == [S.UNKNOWN, S.UNKNOWN]
