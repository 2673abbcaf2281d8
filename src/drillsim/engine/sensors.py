"""Sensors: what the rig and the MWD report of the downhole truth -- late, noisy, biased."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

import numpy as np

__all__ = ["Sensor", "SensorGroup", "draw_noise"]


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

    @property
    def noisy(self) -> int:
        """Standard normal draws a reading takes (1 or 0)."""
        return int(self.noise > 0.0)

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


class SensorGroup:
    """Channels read together through one delay line, each as a :class:`Sensor` of its own.

    The MWD's mud pulses carry its inclination, azimuth, toolface and bit speed together:
    one buffer of ``(t, truths)`` instead of one per channel, and the same readings, noise
    drawn in the channels' order (tested against separate sensors).

    Parameters
    ----------
    noise : sequence of float
        Standard deviation of each channel's white noise [channel unit].
    bias : sequence of float
        Each channel's constant offset [channel unit].
    delay : float
        The group's transport or processing delay [s].
    """

    __slots__ = ("_buf", "_channels", "delay")

    def __init__(self, noise, bias, delay: float):
        noise, bias = [float(x) for x in noise], [float(x) for x in bias]
        if len(noise) != len(bias):
            raise ValueError(f"noise and bias need one value per channel, got {noise}, {bias}")
        self._channels = tuple(zip(noise, bias, strict=True))
        self.delay = float(delay)
        self._buf: deque = deque()

    @property
    def noisy(self) -> int:
        """Standard normal draws a reading of the group takes."""
        return sum(noise > 0.0 for noise, _ in self._channels)

    def read(self, t: float, truths: tuple, draws: Iterator[float]) -> list[float]:
        """Feed the channels' truths at time ``t`` [s]; their readings at ``t``.

        ``draws``: the step's standard normal draws (:func:`draw_noise`), one taken by each
        noisy channel in order.
        """
        if self.delay > 0.0:
            buf = self._buf
            buf.append((t, truths))
            cut = t - self.delay
            while len(buf) > 1 and buf[1][0] <= cut:
                buf.popleft()
            truths = buf[0][1]
        out = []
        for value, (noise, bias) in zip(truths, self._channels, strict=True):
            if noise > 0.0:
                value = value + noise * next(draws)
            out.append(value + bias)
        return out


def draw_noise(rng: np.random.Generator, n: int) -> Iterator[float]:
    """``n`` standard normal draws of ``rng`` in one call, for :meth:`Sensor.read`.

    numpy's generator gives ``n`` draws at once as the same numbers, in the same order, as
    ``n`` draws one by one (tested); a step's eleven channels save ten calls.
    """
    return iter(rng.standard_normal(n).tolist())
