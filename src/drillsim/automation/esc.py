"""Extremum-seeking control (seed 7.1-7.2, figures 7.4-7.6): the optimiser's outer loop.

Each input ``u_i`` (WOB, RPM) is the estimate ``u_hat_i`` plus a sinusoidal perturbation
``a_i sin(w_i t)``, at a frequency of its own. The objective ``J`` the plant returns is
high-passed (its mean removed), multiplied by each perturbation (demodulation), low-passed
(the mean of the product is the local slope times ``a_i / 2``), and integrated into the
estimate (Ariyur & Krstic 2003; Brunton & Kutz 2019, 10.3)::

    eta'      = w_h (J - eta)                     high-pass: J_hp = J - eta
    xi_i      = J_hp sin(w_i t - phi_i)           demodulation
    xi_bar_i' = w_l (xi_i - xi_bar_i)             low-pass
    g_i       = 2 xi_bar_i / a_i                  the slope dJ/du_i
    u_hat_i'  = k s_i^2 g_i / J_ref               gradient ascent

in discrete time at the control period. ``s_i`` is the span of the search box in input i, so
``k`` is the fraction of the box crossed per second at unit relative slope, the same for both
inputs whatever their units; ``J_ref`` is a slow mean of ``|J|`` that makes ``k`` independent of
the objective's scale. ``phi_i`` compensates the plant's lag at ``w_i`` (``atan(w_i tau_i)`` for
a first-order lag ``tau_i``). The low-pass cut-off sits below the difference of the two
perturbation frequencies, so the cross-products average out.

The estimate is kept inside the search window by projection, after every step: first into
the box ``[lo + a, hi - a]`` (so the perturbed inputs never leave ``[lo, hi]``), then through
an optional ``project(u)`` for constraints that are not a box (the stick-slip safe window).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim._validate import as_array, as_scalar
from drillsim.automation.window import project_kernel, py_max, py_min

__all__ = ["ExtremumSeeker"]


@numba.njit(cache=CACHE, nogil=True)
def seek_kernel(j, dt, lo0, lo1, hi0, hi1, eta, jref, t, x0, x1, e0, e1, inputs, omega_h,
                omega_l, gain, aw, ar, wob_lo, wob_hi, rpm_lo, rpm_hi, floor_wob, floor_rpm,
                learned, margin):  # fmt: skip
    """:meth:`ExtremumSeeker.step` of two inputs through an operating window's projection,
    compiled, the same operations in the same order: the objective ``j``, the period ``dt``
    [s], the box, the state (``eta``, ``jref``, ``t`` [s], the filters ``x0``, ``x1``, the
    estimate ``e0``, ``e1``), the inputs' (omega [rad/s], phase [rad], amplitude) as the
    rows of ``inputs``, the filters' cut-offs ``omega_h``, ``omega_l`` [rad/s] and the
    ``gain`` [1/s], the window's room (``aw`` [N], ``ar`` [rev/min]) and
    :meth:`OperatingWindow.kernel_args`. Returns the new state, the slopes
    and the inputs to apply: ``(eta, jref, t, x0, x1, g0, g1, e0, e1, u0, u1)``."""
    # pragma: no cover - compiled; the same code runs uncompiled as seek_kernel.py_func
    om0, ph0, a0 = inputs[0, 0], inputs[0, 1], inputs[0, 2]
    om1, ph1, a1 = inputs[1, 0], inputs[1, 1], inputs[1, 2]
    eta += py_min(omega_h * dt, 1.0) * (j - eta)
    jref += py_min(dt / 600.0, 1.0) * (py_max(abs(j), 1e-12) - jref)
    j_hp = j - eta
    a_l = py_min(omega_l * dt, 1.0)
    x0 = x0 + a_l * (j_hp * math.sin(om0 * t - ph0) - x0)
    g0 = 2.0 * x0 / a0
    span = py_max(hi0 - lo0, 1e-12)
    e0 = e0 + gain * (span * span) * g0 / jref * dt
    x1 = x1 + a_l * (j_hp * math.sin(om1 * t - ph1) - x1)
    g1 = 2.0 * x1 / a1
    span = py_max(hi1 - lo1, 1e-12)
    e1 = e1 + gain * (span * span) * g1 / jref * dt
    # the box less the amplitude (no further in than its middle), then the window
    mid = 0.5 * (lo0 + hi0)
    e0 = py_min(py_max(e0, py_min(lo0 + a0, mid)), py_max(hi0 - a0, mid))
    mid = 0.5 * (lo1 + hi1)
    e1 = py_min(py_max(e1, py_min(lo1 + a1, mid)), py_max(hi1 - a1, mid))
    e0, e1 = project_kernel(
        e0, e1, aw, ar, wob_lo, wob_hi, rpm_lo, rpm_hi, floor_wob, floor_rpm, learned, margin
    )
    t = t + dt
    u0 = py_min(py_max(e0 + a0 * math.sin(om0 * t), lo0), hi0)
    u1 = py_min(py_max(e1 + a1 * math.sin(om1 * t), lo1), hi1)
    return eta, jref, t, x0, x1, g0, g1, e0, e1, u0, u1


class ExtremumSeeker:
    """Perturbation-based extremum seeking over a box, for a maximum.

    Parameters
    ----------
    amplitudes : array_like
        Perturbation amplitude of each input, in its unit (e.g. [N, rev/min]), > 0.
    periods : array_like
        Perturbation period of each input [s], > 0 and different from each other.
    gain : float
        ``k`` [1/s], > 0: box fraction per second at unit relative slope.
    plant_lags : array_like, optional
        First-order lag of the plant's response to each input [s] (default 0).
    lpf_period : float, optional
        Period of the low-pass cut-off [s]; default: twice the beat period of the two fastest
        perturbations (one and a half times the slowest period for one input).
    hpf_period : float, optional
        Period of the high-pass cut-off [s]; default twice the slowest perturbation period.

    Examples
    --------
    A concave map with its top at (3, -1) inside the box [0, 5] x [-4, 4]:

    >>> esc = ExtremumSeeker([0.2, 0.2], [40.0, 27.0], gain=2e-3)
    >>> esc.reset([1.0, 1.0])
    >>> for _ in range(20000):
    ...     u = esc.current
    ...     j = 10.0 - (u[0] - 3.0) ** 2 - (u[1] + 1.0) ** 2
    ...     _ = esc.step(j, 1.0, [0.0, -4.0], [5.0, 4.0])
    >>> bool(np.allclose(esc.estimate, [3.0, -1.0], atol=0.1))
    True
    """

    def __init__(
        self, amplitudes, periods, gain, *, plant_lags=None, lpf_period=None, hpf_period=None
    ):
        self.amplitude = as_array("amplitudes", amplitudes, lo=0.0, lo_open=True, ndim=1)
        p = as_array("periods", periods, lo=0.0, lo_open=True, unit="s", ndim=1)
        if p.size != self.amplitude.size:
            raise ValueError(
                f"periods has {p.size} values, amplitudes {self.amplitude.size}: one per input"
            )
        if np.unique(p).size != p.size:
            raise ValueError(f"periods must differ from each other, got {p.tolist()}")
        self.omega = 2.0 * math.pi / p
        self.gain = as_scalar("gain", gain, lo=0.0, lo_open=True, unit="1/s")
        lags = (
            np.zeros_like(p)
            if plant_lags is None
            else as_array("plant_lags", plant_lags, lo=0.0, unit="s", ndim=1)
        )
        self.phase = np.arctan(self.omega * lags)
        if lpf_period is None:
            if p.size > 1:
                w = np.sort(self.omega)[::-1]
                beat = 2.0 * math.pi / abs(w[0] - w[1])
                lpf_period = 2.0 * beat
            else:
                lpf_period = 1.5 * float(p.max())
        self.omega_l = (
            2.0 * math.pi / as_scalar("lpf_period", lpf_period, lo=0.0, lo_open=True, unit="s")
        )
        if hpf_period is None:
            hpf_period = 2.0 * float(p.max())
        self.omega_h = (
            2.0 * math.pi / as_scalar("hpf_period", hpf_period, lo=0.0, lo_open=True, unit="s")
        )
        # the constants of each input as floats, for the step's arithmetic on floats: the
        # amplitudes, frequencies and phases are fixed once the seeker is built
        self._inputs = tuple(
            zip(self.omega.tolist(), self.phase.tolist(), self.amplitude.tolist(), strict=True)
        )
        self._n = p.size
        self._inputs_array = np.array(self._inputs)  # the same, as seek_kernel takes them
        self.reset(np.zeros_like(p))

    # the state is kept as lists of floats, what the step computes on; its users read arrays
    @property
    def estimate(self) -> np.ndarray:
        """``u_hat``: the inputs without their perturbation, in their units."""
        return np.array(self._est)

    @property
    def xi(self) -> np.ndarray:
        """The low-passed demodulated objective of each input, ``xi_bar_i``."""
        return np.array(self._xi)

    @property
    def gradient(self) -> np.ndarray:
        """The slope estimate ``g_i = dJ/du_i`` [objective unit per input unit]."""
        return np.array(self._grad)

    @property
    def n_inputs(self) -> int:
        return self._n

    def reset(self, estimate, *, keep_phase: bool = False) -> None:
        """Start (again) from ``estimate``, the filters empty."""
        u = np.array(estimate, dtype=float).reshape(-1)
        if u.size != self.n_inputs:
            raise ValueError(f"estimate needs {self.n_inputs} values, got {u.size}")
        self._est = u.tolist()
        if not keep_phase:
            self.t = 0.0
        self._eta = None
        self._jref = None
        self._xi = [0.0] * self._n
        self._grad = [0.0] * self._n
        self.objective = math.nan

    @property
    def perturbation(self) -> np.ndarray:
        """``a_i sin(w_i t)`` now."""
        return self.amplitude * np.sin(self.omega * self.t)

    @property
    def current(self) -> np.ndarray:
        """The inputs to apply now: estimate plus perturbation."""
        return self.estimate + self.perturbation

    def resync(self, objective: float) -> None:
        """After a pause: restart the high-pass filter at ``objective`` (no spurious step)."""
        self._eta = float(objective)

    def step(self, objective, dt, lo, hi, project=None) -> np.ndarray:
        """Take the objective measured with :attr:`current` applied; return the next inputs.

        Parameters
        ----------
        objective : float
            ``J`` (to maximise), finite.
        dt : float
            [s], > 0.
        lo, hi : array_like
            The search box now, per input (it may move from step to step).
        project : callable, optional
            ``project(u) -> u`` onto a non-box feasible set inside the box.
        """
        # one control period on floats, input by input: a handful of inputs, where array
        # arithmetic would spend its time building arrays of two values; every operation is
        # the IEEE operation the array form applies elementwise, in the same order
        j, lo, hi = self._begin(objective, lo, hi)
        self._eta += min(self.omega_h * dt, 1.0) * (j - self._eta)
        # J_ref: |J| low-passed over 600 s, slower than every perturbation period it scales
        self._jref += min(dt / 600.0, 1.0) * (max(abs(j), 1e-12) - self._jref)
        j_hp = j - self._eta
        a_l = min(self.omega_l * dt, 1.0)
        t, gain, jref = self.t, self.gain, self._jref
        xi, gradient, estimate = [], [], []
        for (om, ph, amp), x, e, lo_i, hi_i in zip(
            self._inputs, self._xi, self._est, lo, hi, strict=True
        ):
            demod = j_hp * math.sin(om * t - ph)
            x = x + a_l * (demod - x)
            g = 2.0 * x / amp
            span = max(hi_i - lo_i, 1e-12)
            xi.append(x)
            gradient.append(g)
            estimate.append(e + gain * (span * span) * g / jref * dt)
        self._xi = xi
        self._grad = gradient
        self._est = estimate = self._project(estimate, lo, hi, project)
        self.objective = j
        self.t = t = t + dt
        # the inputs to apply (:attr:`current`), clipped to the box
        return np.array(
            [
                min(max(e + amp * math.sin(om * t), lo_i), hi_i)
                for (om, _, amp), e, lo_i, hi_i in zip(self._inputs, estimate, lo, hi, strict=True)
            ]
        )

    def step_in_window(self, objective, dt, lo, hi, window, room) -> np.ndarray:
        """:meth:`step` of two inputs (WOB [N], RPM [rev/min]) with ``project`` the window's
        projection keeping ``room`` (:meth:`OperatingWindow.project_pair`'s ``aw``, ``ar``),
        compiled (:func:`seek_kernel`): the same numbers.

        Parameters
        ----------
        objective, dt, lo, hi
            As :meth:`step`.
        window : OperatingWindow
            Its box, predicted floor and learned points, read as they are now.
        room : tuple of float
            The perturbation's room the window keeps from its edges [N, rev/min].
        """
        if self._n != 2:
            raise ValueError(f"step_in_window takes a seeker of 2 inputs, this one has {self._n}")
        j, lo, hi = self._begin(objective, lo, hi)
        (x0, x1), (e0, e1) = self._xi, self._est
        eta, jref, t, x0, x1, g0, g1, e0, e1, u0, u1 = seek_kernel(
            j, float(dt), lo[0], lo[1], hi[0], hi[1], float(self._eta), float(self._jref),
            float(self.t), x0, x1, e0, e1, self._inputs_array, float(self.omega_h),
            float(self.omega_l), float(self.gain), float(room[0]), float(room[1]),
            *window.kernel_args(),
        )  # fmt: skip
        self._eta, self._jref, self.t = eta, jref, t
        self._xi, self._grad, self._est = [x0, x1], [g0, g1], [e0, e1]
        self.objective = j
        return np.array([u0, u1])

    def _begin(self, objective, lo, hi) -> tuple[float, list, list]:
        """A step's objective checked, its box as floats, and the filters started at the
        first objective: ``(J, lo, hi)``."""
        j = float(objective)
        if not math.isfinite(j):
            raise ValueError(f"objective must be finite, got {objective!r}")
        lo = self._bounds("lo", lo)
        hi = self._bounds("hi", hi)
        if self._eta is None:
            self._eta = j
        if self._jref is None:
            self._jref = max(abs(j), 1e-12)
        return j, lo, hi

    def _bounds(self, name: str, values) -> list:
        """A bound of the box as one float per input (a single value holds for all)."""
        try:
            out = [float(x) for x in values]
        except TypeError:  # one number for every input
            return [float(values)] * self._n
        if len(out) != self._n:
            raise ValueError(f"{name} needs {self._n} values, got {len(out)}")
        return out

    def _project(self, u, lo, hi, project) -> list:
        """``u`` into ``[lo + a, hi - a]`` (each bound no further in than the box's middle),
        then through ``project``; lo, hi are sequences of floats. A list of floats."""
        out = []
        for u_i, (_, _, amp), lo_i, hi_i in zip(u, self._inputs, lo, hi, strict=True):
            mid = 0.5 * (lo_i + hi_i)
            inner_lo = min(lo_i + amp, mid)
            inner_hi = max(hi_i - amp, mid)
            out.append(min(max(float(u_i), inner_lo), inner_hi))
        if project is not None:
            return [float(x) for x in project(out)]
        return out

    def constrain_in_window(self, lo, hi, window, room) -> None:
        """:meth:`constrain` with ``project`` the window's projection keeping ``room``, the
        projection compiled (:func:`~drillsim.automation.window.project_kernel`): the same
        numbers (see :meth:`step_in_window`)."""
        if self._n != 2:
            raise ValueError(
                f"constrain_in_window takes a seeker of 2 inputs, this one has {self._n}"
            )
        e0, e1 = self._project(self._est, self._bounds("lo", lo), self._bounds("hi", hi), None)
        self._est = list(
            project_kernel(e0, e1, float(room[0]), float(room[1]), *window.kernel_args())
        )

    def constrain(self, lo, hi, project=None) -> None:
        """Project the estimate into a new window without stepping (the window moved)."""
        self._est = self._project(
            self._est, self._bounds("lo", lo), self._bounds("hi", hi), project
        )
