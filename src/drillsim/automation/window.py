"""The optimiser's search window (seed 7.3, figure 7.8, table 7.1).

The WOB-RPM space the optimiser may search at the current depth is the driller's roadmap box,
cut down by

- the buckling WOB limit of the string in the surveyed hole (helical buckling, by
  :meth:`drillsim.mechanics.StringModel.max_wob`), times a margin;
- the autodriller's other limiters: while ROP, torque or differential pressure holds the block,
  more WOB setpoint cannot be delivered, and the upper WOB bound comes down to the WOB that
  is (figure 7.8);
- the stick-slip safe window: for each WOB, the lowest RPM at which the severity stays below
  its threshold. It is predicted with the torsional model of the string
  (:mod:`drillsim.dynamics`) and the bit's friction estimated from the torque the rig reads,
  and tightened by what the mitigation system has seen -- a point where stick-slip was found
  excludes every point with at least its WOB and at most its RPM.
"""

from __future__ import annotations

import bisect
import math

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim.dynamics import BitRockFriction, lumped_model, severity_grid

__all__ = ["OperatingWindow", "floor_kernel", "predicted_rpm_floor", "project_kernel"]

#: The velocity weakening the controller assumes for the rock it has not seen stick-slip in:
#: static over kinetic bit friction 1.6 and a Stribeck speed of 30 rev/min (docs/dynamics.md).
NOMINAL_STATIC_RATIO = 1.6
NOMINAL_STRIBECK_RPM = 30.0


def predicted_rpm_floor(
    string,
    bit_depth: float,
    bit_diameter: float,
    mu: float,
    wob,
    rpm,
    threshold: float = 0.5,
    static_ratio: float = NOMINAL_STATIC_RATIO,
) -> np.ndarray:
    """The lowest safe RPM for each WOB, from the torsional model [rev/min].

    Severity is simulated for 30 s on the 12-element lumped string at every grid point
    (:func:`drillsim.dynamics.point_severity`: a stalled bit counts as severe; the points
    in threads through :func:`drillsim.dynamics.severity_grid`); for
    each WOB the floor is the lowest grid RPM from which every higher grid RPM is safe
    (``inf`` when none is).

    Parameters
    ----------
    string : DrillString
    bit_depth, bit_diameter : float
        [m].
    mu : float
        Kinetic bit-rock friction coefficient [-] (``3 TOB / (D WOB)``).
    wob : array_like
        WOB grid [N], increasing, >= 0 (at 0 every speed is safe: no bit torque).
    rpm : array_like
        RPM grid [rev/min], increasing.
    threshold : float
        Safe-window severity [-].
    static_ratio : float
        Static over kinetic friction [-].
    """
    model = lumped_model(string, bit_depth, 12)
    wob = np.asarray(wob, dtype=float)
    rpm = np.asarray(rpm, dtype=float)
    if not (wob >= 0.0).all():  # NaN fails too
        raise ValueError(f"wob must be a grid of WOBs >= 0 N, got {wob.tolist()}")
    # the grid's points are independent runs: in threads, each as a serial call computes it.
    # With no weight on the bit there is no bit torque to stick: severity 0 at every speed, as
    # the plant's (a window whose box reaches down to no WOB, under a light roadmap WOB)
    loaded = wob > 0.0
    laws = [
        BitRockFriction(w, bit_diameter, mu * static_ratio, mu, NOMINAL_STRIBECK_RPM)
        for w in wob[loaded]
    ]
    sss = np.zeros((wob.size, rpm.size))
    if laws:
        sss[loaded] = severity_grid(model, laws, rpm)
    floor = np.full(wob.size, np.inf)
    for i in range(wob.size):
        safe = sss[i] < threshold
        # the lowest RPM from which all higher grid speeds are safe
        for j in range(rpm.size - 1, -1, -1):
            if not safe[j]:
                break
            floor[i] = rpm[j]
    return floor


# -- compiled twins of OperatingWindow.rpm_floor and .project_pair ---------------------------
# for the optimiser's step (drillsim.automation.esc), which runs them every control period;
# the methods are their reference, and a test holds the two to the same bits.


@numba.njit(cache=CACHE, inline="always")
def py_max(a, b):
    """Python's ``max(a, b)`` of two floats: ``a`` unless ``b`` is larger (the first of
    equal values, NaN kept where Python keeps it)."""
    return b if b > a else a


@numba.njit(cache=CACHE, inline="always")
def py_min(a, b):
    """Python's ``min(a, b)`` of two floats: ``a`` unless ``b`` is smaller."""
    return b if b < a else a


@numba.njit(cache=CACHE, nogil=True)
def floor_kernel(wob, rpm_lo, floor_wob, floor_rpm, learned, margin):
    """:meth:`OperatingWindow.rpm_floor` compiled [rev/min]: ``wob`` [N], the box's
    ``rpm_lo`` [rev/min], the predicted floor's grid ``floor_wob`` [N] and ``floor_rpm``
    [rev/min] (empty: none), the ``learned`` stick-slip points as rows (WOB [N], RPM
    [rev/min]), and their ``margin`` [rev/min]."""
    # pragma: no cover - compiled; the same code runs uncompiled as floor_kernel.py_func
    floor = rpm_lo
    n = floor_wob.shape[0]
    if n > 0:
        lo, hi = 0, n  # bisect.bisect_left, step for step
        while lo < hi:
            mid = (lo + hi) // 2
            if floor_wob[mid] < wob:
                lo = mid + 1
            else:
                hi = mid
        k = lo
        if k <= 0:
            f = floor_rpm[0]
        elif k >= n:
            f = floor_rpm[n - 1]
        else:
            f0, f1 = floor_rpm[k - 1], floor_rpm[k]
            if math.isinf(f0) or math.isinf(f1):
                f = py_max(f0, f1)
            else:
                f = f0 + (f1 - f0) * (wob - floor_wob[k - 1]) / (floor_wob[k] - floor_wob[k - 1])
        floor = py_max(floor, f)
    for i in range(learned.shape[0]):
        if wob >= learned[i, 0] - 1.0:
            floor = py_max(floor, learned[i, 1] + margin)
    return floor


@numba.njit(cache=CACHE, nogil=True)
def project_kernel(
    wob, rpm, aw, ar, wob_lo, wob_hi, rpm_lo, rpm_hi, floor_wob, floor_rpm, learned, margin
):
    """:meth:`OperatingWindow.project_pair` compiled: the box (``wob_lo``, ``wob_hi`` [N],
    ``rpm_lo``, ``rpm_hi`` [rev/min]) and the floor's arguments as :func:`floor_kernel`'s;
    the projected (WOB [N], RPM [rev/min])."""
    # pragma: no cover - compiled; the same code runs uncompiled as project_kernel.py_func
    lo_w, hi_w = wob_lo + aw, py_max(wob_hi - aw, wob_lo + aw)
    lo_r, hi_r = rpm_lo + ar, py_max(rpm_hi - ar, rpm_lo + ar)
    w = py_min(py_max(wob, lo_w), hi_w)
    r = py_min(py_max(rpm, lo_r), hi_r)
    need = floor_kernel(w + aw, rpm_lo, floor_wob, floor_rpm, learned, margin) + ar
    if r >= need:
        return w, r
    if need <= hi_r:
        return w, need
    a, b = lo_w, w
    if floor_kernel(a + aw, rpm_lo, floor_wob, floor_rpm, learned, margin) + ar > hi_r:
        return lo_w, hi_r
    for _ in range(40):
        mid = 0.5 * (a + b)
        if floor_kernel(mid + aw, rpm_lo, floor_wob, floor_rpm, learned, margin) + ar <= hi_r:
            a = mid
        else:
            b = mid
    return a, py_max(r, floor_kernel(a + aw, rpm_lo, floor_wob, floor_rpm, learned, margin) + ar)


class OperatingWindow:
    """WOB x RPM search window at the current depth.

    Attributes
    ----------
    wob_lo, wob_hi : float
        [N].
    rpm_lo, rpm_hi : float
        [rev/min].
    """

    def __init__(self):
        self.wob_lo, self.wob_hi = 0.0, math.inf
        self.rpm_lo, self.rpm_hi = 0.0, math.inf
        # the predicted floor's grid as floats, for bisect (the index numpy's searchsorted gave)
        self._floor_wob: list[float] = []  # [N]
        self._floor_rpm: list[float] = []  # [rev/min]
        self._floor_arrays = (np.empty(0), np.empty(0))  # the same, for the kernels
        self.learned: list[tuple[float, float]] = []
        self._learned_array = (None, np.empty((0, 2)))  # (learned as a tuple, as an array)
        self.margin = 10.0  # [rev/min] above a learned stick-slip point

    # -- the parts ---------------------------------------------------------------------------
    def set_box(self, wob_lo, wob_hi, rpm_lo, rpm_hi) -> None:
        """The box from roadmap, buckling and the autodriller's limiters."""
        self.wob_lo, self.wob_hi = float(wob_lo), max(float(wob_hi), float(wob_lo) + 1.0)
        self.rpm_lo, self.rpm_hi = float(rpm_lo), max(float(rpm_hi), float(rpm_lo) + 1.0)

    def set_predicted_floor(self, wob, floor) -> None:
        """The model's RPM floor on a WOB grid (see :func:`predicted_rpm_floor`)."""
        self._floor_wob = np.asarray(wob, dtype=float).tolist()
        self._floor_rpm = np.asarray(floor, dtype=float).tolist()
        self._floor_arrays = (np.array(self._floor_wob), np.array(self._floor_rpm))

    def learn(self, wob: float, rpm: float) -> None:
        """Stick-slip was found at (``wob`` [N], ``rpm`` [rev/min]): exclude its quadrant."""
        self.learned.append((float(wob), float(rpm)))

    def forget(self) -> None:
        """A new formation: the learned points and the prediction no longer hold."""
        self.learned.clear()
        self._floor_wob = []
        self._floor_rpm = []
        self._floor_arrays = (np.empty(0), np.empty(0))

    def kernel_args(self) -> tuple:
        """The window as :func:`project_kernel` takes it after the pair and the room: the box
        (``wob_lo``, ``wob_hi`` [N], ``rpm_lo``, ``rpm_hi`` [rev/min]), the predicted floor's
        grid as arrays (WOB [N], RPM [rev/min]), the learned points as rows (WOB [N], RPM
        [rev/min]) and the margin [rev/min]."""
        learned = tuple(self.learned)
        if learned != self._learned_array[0]:  # learn() appends; a caller may edit the list
            self._learned_array = (learned, np.array(learned, dtype=float).reshape(-1, 2))
        fw, fr = self._floor_arrays
        return (
            self.wob_lo, self.wob_hi, self.rpm_lo, self.rpm_hi,
            fw, fr, self._learned_array[1], float(self.margin),
        )  # fmt: skip

    # -- the window --------------------------------------------------------------------------
    def rpm_floor(self, wob: float) -> float:
        """The lowest RPM allowed at ``wob`` [rev/min] by the stick-slip window."""
        floor = self.rpm_lo
        if self._floor_wob:
            w, rpm = self._floor_wob, self._floor_rpm
            k = bisect.bisect_left(w, wob)
            if k <= 0:
                f = rpm[0]
            elif k >= len(w):
                f = rpm[-1]
            else:
                f0, f1 = rpm[k - 1], rpm[k]
                if math.isinf(f0) or math.isinf(f1):
                    f = max(f0, f1)
                else:
                    f = f0 + (f1 - f0) * (wob - w[k - 1]) / (w[k] - w[k - 1])
            floor = max(floor, f)
        for w_ss, r_ss in self.learned:
            if wob >= w_ss - 1.0:
                floor = max(floor, r_ss + self.margin)
        return floor

    def feasible(self, wob: float, rpm: float) -> bool:
        return (
            self.wob_lo - 1e-6 <= wob <= self.wob_hi + 1e-6
            and self.rpm_lo - 1e-9 <= rpm <= self.rpm_hi + 1e-9
            and rpm >= self.rpm_floor(wob) - 1e-9
        )

    def project(self, u, amplitude=(0.0, 0.0)) -> np.ndarray:
        """The nearest allowed (WOB, RPM) to ``u``: RPM is raised to the floor where the top
        drive allows it, else WOB is lowered until the floor comes within reach.

        ``amplitude`` keeps a perturbation's room from the edges.
        """
        return np.array(
            self.project_pair(float(u[0]), float(u[1]), float(amplitude[0]), float(amplitude[1]))
        )

    def project_pair(self, wob: float, rpm: float, aw: float, ar: float) -> tuple[float, float]:
        """:meth:`project` on floats: ``wob`` [N] and ``rpm`` [rev/min] with the
        perturbation's room ``aw`` [N] and ``ar`` [rev/min]; the projected pair."""
        lo_w, hi_w = self.wob_lo + aw, max(self.wob_hi - aw, self.wob_lo + aw)
        lo_r, hi_r = self.rpm_lo + ar, max(self.rpm_hi - ar, self.rpm_lo + ar)
        w = min(max(wob, lo_w), hi_w)
        r = min(max(rpm, lo_r), hi_r)
        need = self.rpm_floor(w + aw) + ar
        if r >= need:
            return w, r
        if need <= hi_r:
            return w, need
        # lower WOB until the floor is reachable (bisection on the monotone floor)
        a, b = lo_w, w
        if self.rpm_floor(a + aw) + ar > hi_r:
            return lo_w, hi_r  # nothing is safe: the gentlest corner
        for _ in range(40):
            mid = 0.5 * (a + b)
            if self.rpm_floor(mid + aw) + ar <= hi_r:
                a = mid
            else:
                b = mid
        return a, max(r, self.rpm_floor(a + aw) + ar)
