import math
import subprocess
import sys

import numpy as np

from drillsim.store import RunStore


def test_write_read_and_states(tmp_path):
    st = RunStore(tmp_path)
    w = st.new_run("demo", "name: demo\n", [("a", "m"), ("b", "N")])
    for t in range(10):
        w.sample(float(t), (t, 2 * t))
    w.event(3.0, "note", "something")
    w.survey(4.0, 100.0, 1.0, 45.0, True)
    w.finish("finished", {"ok": True})
    log = st.log(w.run_id)
    assert list(log.columns) == ["a [m]", "b [N]"]
    np.testing.assert_allclose(log["b [N]"], 2 * np.arange(10))
    assert st.runs()[0]["state"] == "finished" and st.runs()[0]["summary"] == {"ok": True}
    assert st.events(w.run_id)[0][1] == "note"
    assert st.integrity_ok()
    assert st.runs()[0]["seed"] is None  # the scenario text gives no simulation seed
    w2 = st.new_run("seeded", "name: s\nsimulation: {seed: 42}\n", [("a", "m")])
    w2.finish("finished", {})
    assert st.runs()[1]["seed"] == 42
    st.close()


def test_a_dead_writer_leaves_an_interrupted_run(tmp_path):
    code = (
        "import os, sys; from drillsim.store import RunStore\n"
        f"st = RunStore({str(tmp_path)!r})\n"
        "w = st.new_run('demo', 'x', [('a', 'm')])\n"
        "[w.sample(float(t), (t,)) for t in range(5)]\n"
        "w.commit()\n"
        "os._exit(0)\n"  # gone without finishing, as after a kill
    )
    subprocess.run([sys.executable, "-c", code], check=True)
    st = RunStore(tmp_path)
    run = st.runs()[0]
    assert run["state"] == "interrupted" and run["samples"] == 5
    st.close()


def test_optimiser_results_round_trip_and_errors(tmp_path):
    import pytest

    st = RunStore(tmp_path)
    w = st.new_run("demo", "x", [("a", "m")], extra={"driller": "auto"})
    w.optimiser({"Shale": {"wob": 1e5, "rpm": 150.0, "objective": 60.0}})
    w.optimiser({"Shale": {"wob": 1.1e5, "rpm": 155.0, "objective": 62.0}})  # replaces
    w.finish("finished", {})
    assert st.optimiser_results(w.run_id) == {
        "Shale": {"wob": 1.1e5, "rpm": 155.0, "objective": 62.0}
    }
    assert st.run(w.run_id)["extra"] == {"driller": "auto"}
    other = st.new_run("demo", "x", [("a", "m")])
    other.finish("finished", {})
    with pytest.raises(ValueError, match="recorded no optimiser results"):
        st.optimiser_results(other.run_id)
    with pytest.raises(ValueError, match="no run 99"):
        st.optimiser_results(99)
    st.close()


def test_commits_are_grouped_by_wall_time(tmp_path):
    # a writer commits at least every commit_every seconds of wall clock, however many samples
    # come in between: a second connection (a reader, or what is left after a kill) sees the
    # rows once that much wall time has passed, and not before
    import sqlite3
    import time

    st = RunStore(tmp_path)
    w = st.new_run("demo", "x", [("a", "m")])
    w.commit_every = 0.2
    w.commit()
    reader = sqlite3.connect(tmp_path / RunStore.FILE)

    def seen():
        return reader.execute("SELECT COUNT(*) FROM log").fetchone()[0]

    for t in range(100):
        w.sample(float(t), (t,))
    assert seen() == 0  # 100 samples in well under 0.2 s: grouped, not committed one by one
    time.sleep(0.25)
    w.sample(100.0, (100,))
    assert seen() == 101
    reader.close()
    w.finish("finished", {})
    st.close()


def test_a_row_is_stored_as_numpy_casts_it_to_float32(tmp_path):
    # every kind of value a log row carries -- floats at the edge of float32 and past its precision,
    # numpy floats, ints, bools, an enum, inf, NaN and None for an absent value -- reads back
    # as numpy's own float32 cast of it, to the bit
    from drillsim.interface import RigState

    row = (
        RigState.ROTATING,
        3.3e38,
        -1e-50,
        0.1,
        np.float64(2.0 / 3.0),
        7,
        True,
        math.inf,
        math.nan,
    )
    channels = [(f"c{i}", "-") for i in range(len(row))]
    st = RunStore(tmp_path)
    w = st.new_run("demo", "x", channels)
    w.sample(0.0, row)
    w.sample(1.0, (None, *row[1:]))
    w.finish("finished", {})
    log = st.log(w.run_id).to_numpy()
    expected = np.asarray(row, dtype=np.float32)
    assert log[0].astype(np.float32).tobytes() == expected.tobytes()
    assert np.isnan(log[1][0]) and log[1][1:].astype(np.float32).tobytes() == expected[1:].tobytes()
    st.close()


def test_the_log_is_read_a_block_of_rows_at_a_time_the_same_and_in_less_memory(
    tmp_path, monkeypatch
):
    import tracemalloc

    import drillsim.store.sqlite as sqlite_store

    st = RunStore(tmp_path)
    n_rows, n_chans = 30_000, 40
    w = st.new_run("long", "name: long\n", [(f"c{k}", "m") for k in range(n_chans)])
    rng = np.random.default_rng(3)
    values = rng.normal(size=(n_rows, n_chans))
    values[::7, 3] = np.nan  # an absent reading
    for t, row in enumerate(values.tolist()):
        w.sample(float(t), row)
    w.finish("finished", {})
    whole = st.log(w.run_id)
    np.testing.assert_array_equal(whole.to_numpy(), values.astype(np.float32).astype(float))
    assert whole.index.name == "time [s]" and whole.index[-1] == n_rows - 1
    # each column contiguous, as pandas lays out a frame it copies (column work stays fast)
    assert whole["c5 [m]"].to_numpy().strides == (8,)
    # blocks that do not divide the rows: the same frame to the last bit
    for block in (1_000, 7_777, n_rows, 10 * n_rows):
        monkeypatch.setattr(sqlite_store, "LOG_READ_ROWS", block)
        assert st.log(w.run_id).equals(whole), block
    # the peak of the read: the float64 frame (1), its float32 rows (0.5) and one block of
    # rows as Python objects (0.09 at 2,000 rows) -- measured 1.59 frames; not every row as
    # Python objects at once, nor a second float64 copy (read whole: 6.5 frames)
    monkeypatch.setattr(sqlite_store, "LOG_READ_ROWS", 2_000)
    tracemalloc.start()
    try:
        st.log(w.run_id)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    frame_bytes = n_rows * n_chans * 8
    assert peak < 1.9 * frame_bytes, peak / frame_bytes
    st.close()
