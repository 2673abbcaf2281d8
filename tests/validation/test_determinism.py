"""One scenario and one seed give the same log on every run, bit for bit; another seed does not.

The ``short`` well with the automated driller, twice in fresh stores: every simulated channel
of the 1 Hz log is compared through a SHA-256 of its raw float64 bytes (the store keeps no
wall-clock column in the log), and the events exactly. The seed is recorded with the run.
"""

import hashlib

import numpy as np

from drillsim.runner import run_scenario
from drillsim.scenario import load_scenario
from drillsim.store import RunStore


def _digest(values: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(values, dtype=np.float64)).hexdigest()


def _run(folder, seed, max_time=None):
    sc = load_scenario("short")
    data = sc.model_dump()
    data["simulation"]["seed"] = seed
    if max_time is not None:
        data["simulation"]["max_time"] = max_time
    res = run_scenario(load_scenario(data), folder, driller="auto")
    store = RunStore(folder)
    try:
        log = store.log(res.run_id)
        values = log.to_numpy(dtype=np.float64)
        events = store.events(res.run_id)
        recorded_seed = store.runs()[-1]["seed"]
    finally:
        store.close()
    return _digest(values), list(log.columns), events, recorded_seed, values


def test_same_seed_same_log_bit_for_bit(tmp_path):
    a = _run(tmp_path / "a", 5)
    b = _run(tmp_path / "b", 5)
    assert a[1] == b[1]
    assert a[0] == b[0]  # every channel, every sample, to the last bit
    assert a[2] == b[2]  # the same events at the same times
    assert a[3] == b[3] == 5  # the seed is recorded with the run
    # another seed: its first hour (the whole well is not needed to tell the noise apart)
    # against the same hour of the first run
    c = _run(tmp_path / "c", 6, max_time=3600.0)
    n = len(c[4])
    assert 0 < n < len(a[4])
    assert _digest(a[4][:n]) == _digest(b[4][:n])
    assert c[0] != _digest(a[4][:n])  # the sensors' noise follows the seed
