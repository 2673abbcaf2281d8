"""The run loop's arguments (a pace that would run unpaced without a word is refused) and a
run closed with its ``with`` block."""

import math
import sqlite3

import pytest

from drillsim.runner import make_runner
from drillsim.store import RunStore


@pytest.mark.parametrize("pace", [0.0, -1.0, math.nan, math.inf])
def test_a_pace_that_is_not_one_is_refused(tmp_path, pace):
    # before, 0 and below ran as fast as possible and NaN slept never, both silently
    with pytest.raises(ValueError, match=r"^realtime must be"):
        make_runner("short", tmp_path, realtime=pace)


def test_a_pace_is_kept_and_none_is_as_fast_as_possible(tmp_path):
    assert make_runner("short", tmp_path / "a", realtime=250).realtime == 250.0
    assert make_runner("short", tmp_path / "b").realtime is None


def _state_and_closed(runner, folder):
    """The run's state in its store, and whether the runner's own connection is closed."""
    try:
        runner.store.db.execute("SELECT 1")
        closed = False
    except sqlite3.ProgrammingError:  # "Cannot operate on a closed database"
        closed = True
    rs = RunStore(folder, create=False)
    try:
        return rs.runs()[0]["state"], closed
    finally:
        rs.close()


def test_a_run_left_in_a_with_block_is_closed_with_its_store(tmp_path):
    # a run stepped and left open kept its store's connection to the garbage collector (a
    # ResourceWarning under Python 3.13) and stayed "running" until its process ended
    with make_runner("short", tmp_path / "a") as runner:
        runner.start()
        for _ in range(20):
            runner.step()
    assert _state_and_closed(runner, tmp_path / "a") == ("stopped", True)
    # an exception inside: interrupted (resumable from its checkpoint), and raised
    with pytest.raises(RuntimeError, match="the driller's own fault"):
        with make_runner("short", tmp_path / "b") as runner:
            runner.start()
            runner.step()
            raise RuntimeError("the driller's own fault")
    assert _state_and_closed(runner, tmp_path / "b") == ("interrupted", True)
    # closed once: finished inside the block, the block's end leaves it so
    with make_runner("short", tmp_path / "c") as runner:
        runner.start()
        runner.step()
        runner.finish("stopped")
    assert _state_and_closed(runner, tmp_path / "c") == ("stopped", True)
    # never started: nothing was registered, nothing to close
    with make_runner("short", tmp_path / "d") as runner:
        pass
    assert runner.store is None
