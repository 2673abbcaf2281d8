import dataclasses
import math

import pytest

from drillsim.runner import make_runner


def test_the_bits_tvd_on_floats_is_the_projection_to_the_bit(tmp_path):
    # the formation is looked up by the bit's TVD every 0.2 m of hole: the float form of the
    # projection (bit_tvd) and the vector form (project_to_bit) at the readings of a run, as
    # drilled and with the MWD reading other directions, before and after the first surveys
    runner = make_runner("short", tmp_path, driller="auto")
    runner.start()
    directional = runner.controller.directional
    stations = len(directional.s_md)
    compared, after = 0, 0
    for k in range(20000):  # the first survey comes at 28.5 m below the shoe, about an hour
        frame = runner.step()
        if len(directional.s_md) > stations:
            after += 1
            if after > 2000:
                break
        if k % 50:
            continue
        m = frame.measurements
        for inc, azi in ((m.mwd_inc, m.mwd_azi), (3.0, 10.0), (60.0, 300.0), (math.nan, math.nan)):
            probe = dataclasses.replace(m, mwd_inc=inc, mwd_azi=azi)
            want = float(directional.project_to_bit(probe)[0][2])
            # round-off of the turn's norm over a sensor offset of metres: 1e-9 m of TVD
            assert directional.bit_tvd(probe) == pytest.approx(want, rel=0.0, abs=1e-9)
            compared += 1
    runner.finish()
    assert after > 2000  # surveys came in: the last station moved on, and was projected from
    assert compared > 200
