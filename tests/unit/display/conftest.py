import time

import pytest


def _until(cond, timeout=60.0):
    """Wait for ``cond()`` (the run drills in its own thread), failing after ``timeout`` [s]."""
    t0 = time.perf_counter()
    while not cond():
        if time.perf_counter() - t0 > timeout:
            raise AssertionError("condition not met in time")
        time.sleep(0.02)


@pytest.fixture(scope="session")
def until():
    return _until
