"""Sensors: what the rig and the MWD report of the downhole truth -- late, noisy, biased."""

from __future__ import annotations

from collections import deque

import numpy as np

__all__ = ["Sensor"]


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

    def read(self, t: float, truth: float, z: float | None = None) -> float:
        """Feed the truth at time ``t`` [s] and return the reading at ``t``.

        ``z`` is the standard normal draw of the noise, when the caller has drawn it from
        :attr:`rng` already (a step draws all its channels' at once: the same numbers, in
        the same order, as one draw per reading); None to draw it here. Unused without noise.
        """
        if self.delay > 0.0:
            buf = self._buf
            buf.append((t, truth))
            while len(buf) > 1 and buf[1][0] <= t - self.delay:
                buf.popleft()
            value = buf[0][1]
        else:
            value = truth
        if self.noise > 0.0:
            if z is None:
                z = float(self.rng.standard_normal())
            value = value + self.noise * z
        return value + self.bias
