"""Dysfunction classification from drilling-performance indicator trends (seed 7.7, table 7.4).

The classifier compares a recent window of MSE, drilling strength (DS), MSE/DS and depth of cut
(DOC) with a baseline window of normal drilling, and reads the direction of each change as the
seed's table 7.4 (adapted from Menand 2017) does:

=====================  =====  =====  =======  =====  ==========================================
class                  MSE    DS     MSE/DS   DOC    what else
=====================  =====  =====  =======  =====  ==========================================
formation harder       up     up     steady   down   gradual change
formation softer       down   down   steady   up     gradual change
wear or balling        up     up     down     down   the bit cuts less for the same torque
vibration or shocks    up     up     up       down   erratic: large scatter of MSE in the window
normal                 --     --     --       --     none of the above
=====================  =====  =====  =======  =====  ==========================================

"Up" and "down" are relative changes of the window median against the baseline median
beyond ``change_threshold``; "steady" is a change within ``steady_threshold``; the scatter is
the robust coefficient of variation ``1.4826 MAD / median`` of MSE in the window. A verdict only
replaces the current one after it has been the raw verdict for ``dwell`` consecutive updates,
so the class does not flicker near a threshold. A formation change is an event: once it is
confirmed the baseline moves to the new rock, drilling in it is judged normal again (after the
same dwell time), and the next change is judged against it. Wear, balling and vibration persist
as long as their cause.

Samples off bottom (ROP or RPM or WOB zero) carry no information on the bit and are skipped.

A formation change also needs the ROP to move the other way from the MSE, beyond
``change_threshold``: the new rock drills at another rate for the same effort. Past the
founder point (drillsim.bit.dysfunction) the optimiser can move the MSE on a plateau of ROP
by its own change of WOB or RPM -- more energy per volume at the same rate is the driller's
doing, not a new rock (MSE trends are read against what the bit drills; Dupriest &
Koederitz, SPE 92194, 2005).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from drillsim._validate import as_scalar
from drillsim.indicators import (
    depth_of_cut,
    doc_unchecked,
    drilling_strength,
    ds_unchecked,
    mechanical_specific_energy,
    mse_unchecked,
)

__all__ = ["CLASSES", "Diagnosis", "DysfunctionClassifier"]


def _median(values) -> float:
    """:func:`numpy.median` of a few floats, on floats: the middle value of the sorted
    values, or the mean of the two middle ones ``(a + b) / 2`` (numpy's own arithmetic);
    NaN if any value is NaN, as numpy's."""
    s = sorted(values)
    # a NaN makes the sum NaN (checked one by one only then: so do an inf and a -inf)
    if not s or (math.isnan(sum(s)) and any(v != v for v in s)):
        return math.nan
    h = len(s) // 2
    return s[h] if len(s) % 2 else (s[h - 1] + s[h]) / 2.0


def _column_medians(rows) -> tuple:
    """The median of each column of a sequence of equal-length tuples (``np.median(...,
    axis=0)``), as floats."""
    return tuple([_median(col) for col in zip(*rows, strict=True)])


CLASSES = ("normal", "formation_harder", "formation_softer", "wear_or_balling", "vibration")


@dataclass(frozen=True)
class Diagnosis:
    """A verdict with the evidence it rests on.

    Attributes
    ----------
    label : str
        One of :data:`CLASSES`.
    raw_label : str
        The verdict of the latest window alone, before the dwell time.
    evidence : dict
        Relative changes of ``mse``, ``ds``, ``mse_ds``, ``doc`` and ``rop`` against the
        baseline [-], the window's MSE scatter ``mse_cv`` [-], and the baseline medians
        (``*_base``, SI).
    """

    label: str
    raw_label: str
    evidence: dict = field(default_factory=dict)


class DysfunctionClassifier:
    """Streaming classifier of drilling dysfunctions; feed it one sample at a time.

    Parameters
    ----------
    bit_diameter : float
        [m].
    window : int
        Samples in the recent window (at 1 Hz, seconds).
    baseline : int
        Samples of normal drilling that form the baseline.
    change_threshold : float
        Relative change counted as up or down [-] (default 0.15: beyond the few-percent noise
        of surface-estimated MSE, and below the 20-40 % changes of a formation or a dull bit).
    steady_threshold : float
        Largest relative change of MSE/DS still called steady [-].
    vibration_cv : float
        Robust coefficient of variation of MSE in the window above which drilling is erratic [-].
    dwell : int
        Consecutive updates a new raw verdict needs before it becomes the label.
    """

    def __init__(
        self,
        bit_diameter: float,
        *,
        window: int = 60,
        baseline: int = 120,
        change_threshold: float = 0.15,
        steady_threshold: float = 0.08,
        vibration_cv: float = 0.3,
        dwell: int = 20,
    ):
        self.bit_diameter = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m")
        self.window = int(as_scalar("window", window, lo=5))
        self.baseline_size = int(as_scalar("baseline", baseline, lo=5))
        self.change_threshold = as_scalar(
            "change_threshold", change_threshold, lo=0.0, lo_open=True
        )
        self.steady_threshold = as_scalar(
            "steady_threshold", steady_threshold, lo=0.0, lo_open=True
        )
        self.vibration_cv = as_scalar("vibration_cv", vibration_cv, lo=0.0, lo_open=True)
        self.dwell = int(as_scalar("dwell", dwell, lo=1))
        self.reset()

    def reset(self) -> None:
        """Forget the baseline and the history."""
        self._recent: deque = deque(maxlen=self.window)
        self._base: list = []
        self._base_med: tuple | None = None
        self._label = "normal"
        self._candidate = "normal"
        self._count = 0
        self._last = Diagnosis("normal", "normal", {})

    @property
    def last(self) -> Diagnosis:
        """The latest diagnosis, with its evidence."""
        return self._last

    @property
    def label(self) -> str:
        """The current (dwell-confirmed) class."""
        return self._label

    def update(self, wob: float, rpm: float, tob: float, rop: float) -> Diagnosis:
        """Take one sample (WOB [N], bit RPM [rev/min], TOB [N.m], ROP [m/s]) and classify."""
        if not (wob > 0 and rpm > 0 and rop > 0 and tob >= 0):
            return self._last  # off bottom or not rotating: nothing to learn
        d = self.bit_diameter
        if math.isfinite(wob + rpm + tob + rop):
            # the indicators' own arithmetic on floats, without their checks, which the test
            # above and the finite sum have made (tested bit for bit against the functions)
            mse = mse_unchecked(wob, rpm, tob, rop, d)
            doc = doc_unchecked(rop, rpm)
            ds = ds_unchecked(wob, doc, d)
        else:  # an infinite reading: the documented functions say which
            mse = mechanical_specific_energy(wob, rpm, tob, rop, d)
            doc = depth_of_cut(rop, rpm)
            ds = drilling_strength(wob, doc, d)
        sample = (mse, ds, mse / ds, doc, rop)
        if self._base_med is None:
            self._base.append(sample)
            if len(self._base) >= self.baseline_size:
                self._base_med = _column_medians(self._base)
            return self._last
        self._recent.append(sample)
        if len(self._recent) < self.window:
            return self._last
        # every 10 s of drilling, on 30 samples: the medians on floats, not arrays
        med = _column_medians(self._recent)
        # on floats, element by element: numpy's arithmetic on the 5 medians without arrays
        # (a zero baseline, from infinite readings, divided as numpy divides: inf or NaN)
        rel = tuple(
            [
                m / b - 1.0 if b != 0.0 else float(np.float64(m) / b - 1.0)
                for m, b in zip(med, self._base_med, strict=True)
            ]
        )
        m0 = med[0]
        mad = _median([abs(row[0] - m0) for row in self._recent])
        cv = 1.4826 * mad / m0
        raw = self._raw_label(rel, cv)
        if raw == self._candidate:
            self._count += 1
        else:
            self._candidate, self._count = raw, 1
        if self._count >= self.dwell and raw != self._label:
            self._label = raw
            if raw in ("formation_harder", "formation_softer"):
                # the new rock is the new normal: re-baseline on the current window
                self._base_med = med
        evidence = {
            "mse": float(rel[0]),
            "ds": float(rel[1]),
            "mse_ds": float(rel[2]),
            "doc": float(rel[3]),
            "rop": float(rel[4]),
            "mse_cv": float(cv),
            "mse_base": float(self._base_med[0]),
            "ds_base": float(self._base_med[1]),
            "mse_ds_base": float(self._base_med[2]),
            "doc_base": float(self._base_med[3]),
            "rop_base": float(self._base_med[4]),
        }
        self._last = Diagnosis(self._label, raw, evidence)
        return self._last

    def _raw_label(self, rel: tuple, cv: float) -> str:
        up, down = self.change_threshold, -self.change_threshold
        mse, ds, ratio, doc, rop = rel
        if cv > self.vibration_cv and mse > up and ratio > self.steady_threshold:
            return "vibration"
        if mse > up and ds > up and doc < down:
            if ratio < -self.steady_threshold:
                return "wear_or_balling"
            if abs(ratio) <= self.steady_threshold and rop < down:
                return "formation_harder"
            if ratio > self.steady_threshold and cv > self.vibration_cv / 2:
                return "vibration"
        if (
            mse < down
            and ds < down
            and doc > up
            and abs(ratio) <= self.steady_threshold
            and rop > up
        ):
            return "formation_softer"
        return "normal"

    def classify(self, wob, rpm, tob, rop) -> list[Diagnosis]:
        """Classify whole series (equal-length arrays, SI); one :class:`Diagnosis` per sample."""
        w, n, t, r = (np.asarray(x, dtype=float) for x in (wob, rpm, tob, rop))
        if not (w.shape == n.shape == t.shape == r.shape):
            raise ValueError("wob, rpm, tob and rop must have the same length")
        return [self.update(*s) for s in zip(w, n, t, r, strict=True)]
