"""Sensors: what the rig and the MWD report of the downhole truth -- late, noisy, biased."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

import numpy as np

__all__ = ["Sensor", "draw_noise"]


class Sensor:
    """One channel: ``reading(t) = truth(t - delay) + bias + N(0, noise)``.

    Parameters
    ----------
    noise : float
        Standard deviation of the white measurement noise [channel unit].
    bias : float
        Constant offset [channel unit].
    delay : float
        Transport or processing delay [s].
    rng : numpy.random.Generator
        The run's seeded generator (runs are reproducible).
    """

    __slots__ = ("_buf", "bias", "delay", "noise", "rng")

    def __init__(self, noise: float, bias: float, delay: float, rng: np.random.Generator):
        self.noise = float(noise)
        self.bias = float(bias)
        self.delay = float(delay)
        self.rng = rng
        self._buf: deque = deque()

    def read(self, t: float, truth: float, draws=None) -> float:
        """Feed the truth at time ``t`` [s] and return the reading at ``t``.

        ``draws``: an iterator of standard normal draws of the sensor's generator, made at
        once for several readings (:func:`draw_noise`), that a noisy sensor takes its next
        from; the sensor draws its own if None. The same numbers either way.
        """
        if self.delay > 0.0:
            self._buf.append((t, truth))
            while len(self._buf) > 1 and self._buf[1][0] <= t - self.delay:
                self._buf.popleft()
            value = self._buf[0][1]
        else:
            value = truth
        if self.noise > 0.0:
            z = float(self.rng.standard_normal()) if draws is None else next(draws)
            value = value + self.noise * z
        return value + self.bias


def draw_noise(rng: np.random.Generator, n: int) -> Iterator[float]:
    """``n`` standard normal draws of ``rng`` in one call, for :meth:`Sensor.read`.

    numpy's generator gives ``n`` draws at once as the same numbers, in the same order, as
    ``n`` draws one by one (tested); a step's eleven channels save ten calls.
    """
    return iter(rng.standard_normal(n).tolist())
