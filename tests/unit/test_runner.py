"""The run loop's arguments: a pace that would run unpaced without a word is refused."""

import math

import pytest

from drillsim.runner import make_runner


@pytest.mark.parametrize("pace", [0.0, -1.0, math.nan, math.inf])
def test_a_pace_that_is_not_one_is_refused(tmp_path, pace):
    # before, 0 and below ran as fast as possible and NaN slept never, both silently
    with pytest.raises(ValueError, match=r"^realtime must be"):
        make_runner("short", tmp_path, realtime=pace)


def test_a_pace_is_kept_and_none_is_as_fast_as_possible(tmp_path):
    assert make_runner("short", tmp_path / "a", realtime=250).realtime == 250.0
    assert make_runner("short", tmp_path / "b").realtime is None
