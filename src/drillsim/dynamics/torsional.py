"""Torsional drill-string dynamics: lumped n-DOF string, stick-slip at the bit (seed 3.3).

The string is a chain of ``n`` rotating inertias (node 0 just below the top drive, node n-1 the
BHA and bit) joined by torsional springs; spring 0 joins the top drive to node 0 and spring i
joins node i-1 to node i. For node i::

    J_i w_i' = T_i - T_(i+1) - C_i w_i - M_i tanh(w_i / w_eps) - [T_bit]        (last node)
    T_i      = k_i (th_(i-1) - th_i) + c_s,i (w_(i-1) - w_i)                   (spring torque)

with ``C_i`` the viscous mud damping to the hole, ``c_s,i`` the structural damping of spring
i, and ``M_i`` the Coulomb contact torque of the string on the wall (``mu N r`` from the
torque & drag normal forces), smoothed over ``w_eps`` so that the many along-string contacts
need no event handling. The bit's friction is exact Coulomb stick-slip (Karnopp): while the bit
is stuck its speed is exactly 0 and the friction balances the applied torque up to the static
torque; it breaks free when the applied torque exceeds it, and sticks again when its speed
crosses zero with an applied torque the static friction can hold.

Integration is the leapfrog (velocity Verlet) scheme: symplectic and second order for the
elastic part, so an undamped frictionless string keeps its energy to ``O((w dt)^2)`` over any
number of periods; speeds are held at half steps. The velocity-dependent torques of each node
(mud damping, smoothed contact friction, the bit's friction while sliding) are evaluated at
the integer step, the mean of the two half-step speeds, through their local linearisation: a
trapezoidal, unconditionally stable treatment of the stiff smoothed contacts that keeps the
scheme second order. Structural damping between nodes is explicit. With ``dt=None`` the step is
``min(0.1 / w_max, 0.02 / w_min)`` (``w_max``, ``w_min`` the highest and lowest natural
frequencies of the chain: the phase error of the fastest mode, and the timing of stick and slip
within the slowest cycle), limited further only by the negative slope of a velocity-weakening
bit (``dt <= J / (2 |dT/dw|)``).

The seed's 2-DOF model (Cesar & Andrade 2013) is the case ``n = 2`` with a rigid spring 0
(``stiffness[0] = inf``: the surface torque acts on the drill-pipe inertia directly), built by
:func:`drillsim.dynamics.string_model.two_dof_model`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numba
import numpy as np
from scipy import linalg

from drillsim._numba import CACHE
from drillsim._validate import as_array, as_scalar
from drillsim.dynamics.laws import RPM

__all__ = [
    "TorsionalResult",
    "bit_speed",
    "bit_speed_lanes",
    "checked_chain",
    "lanes_apply",
    "natural_frequencies",
    "simulate_torsional",
    "stable_time_step",
]


@dataclass(frozen=True, eq=False)
class TorsionalResult:
    """Output of :func:`simulate_torsional`, sampled every ``sample_dt``.

    Attributes
    ----------
    time : numpy.ndarray
        [s].
    bit_rpm : numpy.ndarray
        Speed of the last node [rev/min].
    surface_torque : numpy.ndarray
        Torque the top drive applies to the string (spring 0) [N.m].
    node_rpm : numpy.ndarray
        Speed of every node, shape (nodes, samples) [rev/min].
    node_angle : numpy.ndarray
        Angle of every node, shape (nodes, samples) [rad].
    top_drive_rpm : numpy.ndarray
        [rev/min].
    stuck_fraction : float
        Fraction of the samples in which the bit was stuck [-].
    dt : float
        Integration step used [s].
    """

    time: np.ndarray
    bit_rpm: np.ndarray
    surface_torque: np.ndarray
    node_rpm: np.ndarray
    node_angle: np.ndarray
    top_drive_rpm: np.ndarray
    stuck_fraction: float
    dt: float


@numba.njit(cache=CACHE, nogil=True, error_model="numpy", inline="always")
def bit_kick(wb, applied, c_lin, jb, kick, stuck, bmode, ts, tk, ws, w_smooth):
    """The bit node's kick under its friction law: ``(speed [rad/s], stuck)`` after it.

    ``applied`` [N.m] is the spring's torque on the bit less its linearised drag (``c_lin``
    [N.m.s/rad]), ``jb`` its inertia [kg.m^2], ``kick`` the step [s]; the law is the kernel
    code ``bmode`` (0 Coulomb, 1 Stribeck, 2 smooth Stribeck) with static and kinetic torques
    ``ts``, ``tk`` [N.m], decay speed ``ws`` and smoothing speed ``w_smooth`` [rad/s].
    Karnopp's stick: a stuck bit stays at rest while the applied torque is within the static
    torque; a sliding one sticks when its speed would cross zero with a torque it can hold.
    The friction's slope at the speed is taken implicitly (trapezoidal), as the damping's.
    Shared by :func:`simulate_kernel` and :func:`constant_speed_lanes_kernel`.
    """
    if bmode == 2:
        wa = abs(wb)
        tw = math.tanh(wb / w_smooth)
        ex = math.exp(-wa / ws)
        g = tk + (ts - tk) * ex
        f = tw * g
        df = (1.0 - tw * tw) / w_smooth * g - tw * (ts - tk) / ws * ex * (1.0 if wb >= 0 else -1.0)
        return wb + kick * (applied - f) / (jb + 0.5 * kick * (c_lin + df)), stuck
    if stuck:
        if abs(applied) <= ts:
            return 0.0, True
        s = 1.0 if applied > 0 else -1.0
        f0 = ts if bmode == 1 else tk
        return kick * (applied - s * f0) / (jb + 0.5 * kick * c_lin), False
    s = 1.0 if wb > 0 else -1.0
    wa = abs(wb)
    df = 0.0
    if bmode == 1:
        ex = math.exp(-wa / ws)
        f = tk + (ts - tk) * ex
        df = -(ts - tk) / ws * ex
    else:
        f = tk
    w_new = wb + kick * (applied - s * f) / (jb + 0.5 * kick * (c_lin + df))
    if w_new * wb <= 0.0 and abs(applied) <= ts:
        return 0.0, True
    return w_new, False


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def simulate_kernel(J, K, C, CS, M, eps, surf, bit, dt, n_steps, every, th0, w0):
    # pragma: no cover - compiled; the same code runs uncompiled as simulate_kernel.py_func
    n = J.shape[0]
    b = n - 1
    n_out = n_steps // every + 1
    t_out = np.empty(n_out)
    bit_out = np.empty(n_out)
    tq_out = np.empty(n_out)
    td_out = np.empty(n_out)
    w_out = np.empty((n, n_out))
    th_out = np.empty((n, n_out))
    stuck_count = 0
    mode = int(surf[0])
    w_set0 = surf[1]
    kp, ki, j_td, t_lim, imp, tau_f = surf[2], surf[3], surf[4], surf[5], surf[6], surf[7]
    bmode = int(bit[0])
    ts, tk, ws, w_smooth = bit[1], bit[2], bit[3], bit[4]
    rigid = not math.isfinite(K[0])
    th = th0.copy()
    w = w0.copy()
    th_td = 0.0
    w_td = w_set0 if mode == 0 else 0.0
    e_int = 0.0
    t_avg = 0.0
    stuck = w[b] == 0.0 and bmode != 2
    T = np.zeros(n + 1)  # spring torques; T[n] = 0 below the bit
    # effective inertia of the trapezoidal damping update, and its inverse where it is fixed
    jlin = J + 0.5 * dt * C
    if rigid and (mode == 1 or mode == 2):
        jlin[0] += j_td
    inv_lin = 1.0 / jlin
    k_out = 0
    surface_torque = 0.0
    # a rigidly driven node 0 turns at the set speed: its mud and contact drag are constants
    node0_drag = C[0] * w_set0
    node0_contact = M[0] * math.tanh(w_set0 / eps)
    countdown = 0  # steps to the next sample (a counter, not step % every, on every step)
    contact = False
    for i in range(n):
        if M[i] > 0.0:
            contact = True
    for step in range(n_steps + 1):
        t = step * dt
        # the speeds are at half steps: the first kick is half a step, from w0 at t = 0 to
        # w at dt / 2 (leapfrog's starting step), every later kick a full step
        kick = 0.5 * dt if step == 0 else dt
        # -- surface boundary ----------------------------------------------------------------
        if mode == 0:
            th_td = w_set0 * t
            w_td = w_set0
        # -- spring torques --------------------------------------------------------------------
        # without contact friction, after the first step and with a spring above node 0, the
        # springs below node 0 are computed in the node loop (below), each just ahead of the
        # node it drives, from the same angles and speeds: the same values, one pass
        fused = not contact and step > 0 and not rigid and b > 0
        if not fused:
            for i in range(1, n):
                T[i] = K[i] * (th[i - 1] - th[i]) + CS[i] * (w[i - 1] - w[i])
        if mode == 3:
            T[0] = 0.0
        elif not rigid:
            T[0] = K[0] * (th_td - th[0]) + CS[0] * (w_td - w[0])
        # -- motor torque of a controlled top drive --------------------------------------------
        tm = 0.0
        if mode == 1 or mode == 2:
            string_t = T[0] if not rigid else surface_torque
            w_set = w_set0
            if mode == 2:
                t_avg += dt / tau_f * (string_t - t_avg)
                w_set = w_set0 - (string_t - t_avg) / imp
            w_meas = w_td if not rigid else w[0]
            err = w_set - w_meas
            tm = kp * err + ki * e_int
            if tm > t_lim:
                tm = t_lim
            elif tm < -t_lim:
                tm = -t_lim
            else:
                e_int += dt * err  # anti-windup: integrate only when not saturated
        # -- record -----------------------------------------------------------------------------
        if rigid:
            if mode == 0:
                surface_torque = T[1] + node0_drag + node0_contact
            else:
                surface_torque = tm
        else:
            surface_torque = T[0]
        record = countdown == 0
        countdown = every - 1 if record else countdown - 1
        if record:
            # speeds live at half steps: the sample at t is the mean of the speeds before and
            # after it (completed below, after the update), angles are at t
            t_out[k_out] = t
            tq_out[k_out] = surface_torque
            half = 1.0 if step == 0 else 0.5  # at t = 0 the speeds are the initial ones
            for i in range(n):
                w_out[i, k_out] = half * w[i]
                th_out[i, k_out] = th[i]
            td_half = half * (w_td if not rigid else w[0])
            if stuck:
                stuck_count += 1
        # -- nodes ------------------------------------------------------------------------------
        start = 0
        if rigid:
            if mode == 0:
                th[0] = w_set0 * (t + dt)
                w[0] = w_set0
                start = 1
            elif mode == 3:
                start = 0
        lo = start
        if fused:
            # no node has contact and the kick is a full step: every inverse is the fixed
            # one, and the loop has no branch (the same operations, in the same order, as the
            # general loop below takes for these nodes)
            ti = T[0]
            for i in range(b):
                tn = K[i + 1] * (th[i] - th[i + 1]) + CS[i + 1] * (w[i] - w[i + 1])
                T[i + 1] = tn
                w[i] += kick * (ti - tn - C[i] * w[i]) * inv_lin[i]
                th[i] += dt * w[i]
                ti = tn
            lo = b
        elif not contact and step > 0:
            # the same, unfused, with a rigid spring 0: node 0 turns with the top drive at
            # its set speed (skipped), or the drive's motor torque drives it
            if start == 0 and b > 0:
                drive = T[0] if not rigid else tm
                w[0] += kick * (drive - T[1] - C[0] * w[0]) * inv_lin[0]
                th[0] += dt * w[0]
                lo = 1
            for i in range(lo, b):
                w[i] += kick * (T[i] - T[i + 1] - C[i] * w[i]) * inv_lin[i]
                th[i] += dt * w[i]
            lo = b
        for i in range(lo, b):
            if i == 0:
                drive = T[0] if not rigid else tm
            else:
                drive = T[i]
            f0 = C[i] * w[i]
            if M[i] > 0.0:  # contact friction only where the string touches the wall
                th_ = math.tanh(w[i] / eps)
                f0 += M[i] * th_
                inv = 1.0 / (
                    jlin[i] - 0.5 * (dt - kick) * C[i] + 0.5 * kick * M[i] / eps * (1.0 - th_ * th_)
                )
            elif step == 0:
                inv = 1.0 / (jlin[i] - 0.5 * (dt - kick) * C[i])
            else:
                inv = inv_lin[i]
            w[i] += kick * (drive - T[i + 1] - f0) * inv
            th[i] += dt * w[i]
        if b >= start:
            if b == 0:
                drive = tm if rigid else T[0]
                if rigid and mode == 0:
                    drive = 0.0
            else:
                drive = T[b]
            jb = J[b] + (j_td if (b == 0 and rigid and (mode == 1 or mode == 2)) else 0.0)
            applied = drive - C[b] * w[b]
            c_lin = C[b]
            if M[b] > 0.0:
                th_ = math.tanh(w[b] / eps)
                applied -= M[b] * th_
                c_lin += M[b] / eps * (1.0 - th_ * th_)
            w[b], stuck = bit_kick(
                w[b], applied, c_lin, jb, kick, stuck, bmode, ts, tk, ws, w_smooth
            )
            th[b] += dt * w[b]
        # -- top drive ----------------------------------------------------------------------------
        if (mode == 1 or mode == 2) and not rigid:
            w_td += kick * (tm - T[0]) / j_td
            th_td += dt * w_td
        if record:
            if step > 0:
                for i in range(n):
                    w_out[i, k_out] += 0.5 * w[i]
                td_half += 0.5 * (w_td if not rigid else w[0])
            bit_out[k_out] = w_out[b, k_out]
            td_out[k_out] = td_half
            k_out += 1
    return t_out, bit_out, tq_out, td_out, w_out, th_out, stuck_count / n_out


def _check_chain(inertia, stiffness, damping):
    J = as_array("inertia", inertia, lo=0.0, lo_open=True, unit="kg.m^2", min_size=1)
    k = np.asarray(stiffness, dtype=float)
    if k.ndim != 1 or k.size != J.size:
        raise ValueError(f"stiffness needs one value per spring ({J.size}), got {k.size}")
    if np.isnan(k).any():
        raise ValueError("stiffness must not be NaN")
    as_array("stiffness", k[1:], lo=0.0, lo_open=True, unit="N.m/rad")
    if not (np.isinf(k[0]) and k[0] > 0):
        as_scalar("stiffness[0]", k[0], lo=0.0, lo_open=True, unit="N.m/rad")
    c = as_array("damping", damping, lo=0.0, unit="N.m.s/rad", ndim=None)
    c = np.broadcast_to(c, J.shape).astype(float) if c.ndim == 0 else c
    if c.size != J.size:
        raise ValueError(f"damping needs one value per node ({J.size}), got {c.size}")
    return J, k, c


def natural_frequencies(inertia, stiffness) -> np.ndarray:
    """Natural frequencies of the chain with the top of spring 0 held fixed [Hz], ascending.

    Solves the generalised eigenproblem ``K v = w^2 J v``. A rigid spring 0 (``inf``) holds
    node 0 itself fixed.
    """
    J, k, _ = _check_chain(inertia, stiffness, 0.0)
    return _frequencies(J.tobytes(), k.tobytes()).copy()


@functools.lru_cache(maxsize=64)
def _frequencies(inertia: bytes, stiffness: bytes) -> np.ndarray:
    """:func:`natural_frequencies` of a checked chain by the bytes of its arrays [Hz]: the
    simulator asks for a new bucket's chain once for its stick-slip frequency and once more
    for the step of its severity points (read-only; callers get a copy)."""
    J, k = np.frombuffer(inertia), np.frombuffer(stiffness)
    n = J.size
    kk = np.zeros((n, n))
    for i in range(n):
        if i == 0:
            if np.isfinite(k[0]):
                kk[0, 0] += k[0]
        else:
            kk[i - 1, i - 1] += k[i]
            kk[i, i] += k[i]
            kk[i - 1, i] -= k[i]
            kk[i, i - 1] -= k[i]
    if not np.isfinite(k[0]):
        kk, J = kk[1:, 1:], J[1:]
        if J.size == 0:
            return np.array([])
    w2 = linalg.eigh(kk, np.diag(J), eigvals_only=True)
    return np.sqrt(np.maximum(w2, 0.0)) / (2.0 * math.pi)


@functools.lru_cache(maxsize=64)
def _elastic_step(inertia: bytes, stiffness: bytes) -> float:
    """The elastic chain's bound of the step [s], by the bytes of its inertias and
    stiffnesses: the simulator's severity cache and the stick-slip window simulate one chain
    tens to hundreds of times, and its eigenproblem is 7 % of a 30 s point on the 13-node
    string."""
    f = _frequencies(inertia, stiffness)
    w_max = 2.0 * math.pi * float(f[-1]) if f.size else 1.0
    w_min = 2.0 * math.pi * float(f[0]) if f.size else 1.0
    # 0.1 rad per step on the highest mode (leapfrog phase error ~ (w dt)^2 / 24), and at
    # least 300 steps per period of the lowest, so that the bit's stick and slip events --
    # located to within a step -- are timed to a fraction of a percent of the cycle
    return min(0.1 / w_max, 0.02 / w_min)


def stable_time_step(inertia, stiffness, damping=0.0, *, bit=None) -> float:
    """The step ``dt=None`` chooses [s] (module docstring).

    ``0.1 / w_max`` for the elastic chain; the viscous and contact damping are integrated
    implicitly (trapezoidal, linearised) and set no limit, but the negative slope of a
    velocity-weakening bit does: ``dt <= J_bit / (2 |dT/dw|)``.
    """
    J, k, _c = _check_chain(inertia, stiffness, damping)
    return _step_bound(J, k, bit)


def _step_bound(J, k, bit) -> float:
    """:func:`stable_time_step` of a checked chain [s]."""
    dt = _elastic_step(J.tobytes(), k.tobytes())
    if bit is not None and hasattr(bit, "decay_rpm"):
        slope = (bit.static_torque - bit.kinetic_torque) / (bit.decay_rpm * RPM)
        if slope > 0:
            dt = min(dt, 0.5 * J[-1] / slope)
    return dt


def simulate_torsional(
    inertia,
    stiffness,
    damping,
    surface,
    bit,
    duration,
    dt=None,
    *,
    structural_damping=0.0,
    contact_torque=0.0,
    contact_speed_rpm=1.0,
    initial_angles=None,
    initial_rpm=None,
    sample_dt: float | None = 0.01,
) -> TorsionalResult:
    """Simulate the torsional string from rest with the surface boundary switched on at t = 0.

    Parameters
    ----------
    inertia : array_like
        Node inertias from the top (node 0, just below the top drive) to the bottom (BHA and
        bit) [kg.m^2], > 0.
    stiffness : array_like
        One per spring [N.m/rad], > 0: spring 0 joins the top drive to node 0, spring i joins
        node i-1 to node i. ``stiffness[0] = inf`` attaches node 0 rigidly to the top drive.
    damping : float or array_like
        Viscous damping of each node to the hole (mud) [N.m.s/rad], >= 0.
    surface : ConstantSpeed, PISpeedControl, SoftTorque or FreeEnd
    bit : CoulombFriction or StribeckFriction (BitRockFriction makes one from the WOB)
    duration : float
        Simulated time [s], in (0, 1e5].
    dt : float, optional
        Integration step [s]; chosen from the chain and the friction laws when None.
    structural_damping : float or array_like
        Damping of each spring [N.m.s/rad] (the seed's ``C_s = 2 xi sqrt(k J)``).
    contact_torque : float or array_like
        Coulomb torque of the string on the wall at each node [N.m] (``mu N r``).
    contact_speed_rpm : float
        Smoothing speed of the contact friction [rev/min].
    initial_angles, initial_rpm : array_like, optional
        Initial node angles [rad] and speeds [rev/min]; zero (rest) by default, as the seed.
    sample_dt : float, optional
        Output interval [s] (rounded to a multiple of ``dt``); every step if None.

    Returns
    -------
    TorsionalResult
        ``time`` [s], ``bit_rpm`` [rev/min], ``surface_torque`` [N.m], ``node_rpm``
        (nodes x samples) [rev/min], and more.

    Examples
    --------
    A stiff top drive at 60 rpm, one spring, a BHA and a sticky bit:

    >>> from drillsim.dynamics import ConstantSpeed, CoulombFriction
    >>> r = simulate_torsional([1.0, 500.0], [1e4, 1e3], [0.0, 0.0], ConstantSpeed(60.0),
    ...                        CoulombFriction(8e3, 5e3), duration=20.0)
    >>> bool(r.bit_rpm.min() == 0.0), bool(r.bit_rpm.max() > 2 * 60)
    (True, True)
    """
    chain = checked_chain(
        inertia, stiffness, damping, structural_damping, contact_torque, contact_speed_rpm
    )
    J, k, c, cs, m, eps = chain
    n = J.size
    duration = as_scalar("duration", duration, lo=0.0, lo_open=True, hi=1e5, unit="s")
    sp = _surface_params(k, surface, bit)
    dt = _checked_step(J, k, bit, dt)
    n_steps, every = _sampling(duration, dt, sample_dt)
    th0 = (
        np.zeros(n)
        if initial_angles is None
        else as_array("initial_angles", initial_angles, unit="rad")
    )
    w0 = (
        np.zeros(n)
        if initial_rpm is None
        else as_array("initial_rpm", initial_rpm, unit="rev/min") * RPM
    )
    if th0.size != n or w0.size != n:
        raise ValueError(f"initial_angles and initial_rpm need {n} values")
    t, wb, tq, wtd, w, th, stuck = simulate_kernel(
        J, k, c, cs, m, eps, sp, bit.kernel_params(), dt, n_steps, every, th0, w0
    )
    return TorsionalResult(t, wb / RPM, tq, w / RPM, th, wtd / RPM, float(stuck), dt)


def checked_chain(
    inertia,
    stiffness,
    damping,
    structural_damping=0.0,
    contact_torque=0.0,
    contact_speed_rpm=1.0,
) -> tuple:
    """The chain's arguments of :func:`simulate_torsional`, checked and as the kernel takes
    them: ``(inertia, stiffness, damping, structural_damping, contact_torque, contact_speed)``
    as float arrays of one value per node or spring ([kg.m^2], [N.m/rad], [N.m.s/rad],
    [N.m.s/rad], [N.m]) and the smoothing speed [rad/s].

    For :func:`bit_speed`, which runs one checked chain many times (the severity points of a
    depth); the parameters and their ranges are :func:`simulate_torsional`'s.
    """
    J, k, c = _check_chain(inertia, stiffness, damping)
    cs = np.broadcast_to(
        as_array("structural_damping", structural_damping, lo=0.0, unit="N.m.s/rad", ndim=None),
        J.shape,
    ).astype(float)
    m = np.broadcast_to(
        as_array("contact_torque", contact_torque, lo=0.0, unit="N.m", ndim=None), J.shape
    ).astype(float)
    eps = (
        as_scalar("contact_speed_rpm", contact_speed_rpm, lo=0.0, lo_open=True, unit="rev/min")
        * RPM
    )
    return J, k, c, cs, m, eps


def _checked_step(J, k, bit, dt=None) -> float:
    """The integration step [s]: ``dt``, or the chain's and the bit's bound
    (:func:`stable_time_step`) if None, checked to be in (0, 1] s."""
    return as_scalar(
        "dt", _step_bound(J, k, bit) if dt is None else dt, lo=0.0, lo_open=True, hi=1.0, unit="s"
    )


def _sampling(duration: float, dt: float, sample_dt: float | None) -> tuple[int, int]:
    """The steps of a run of ``duration`` [s] at ``dt`` [s], and the steps between its
    samples, one every ``sample_dt`` [s] (rounded to a multiple of ``dt``; every step if
    None)."""
    every = 1 if sample_dt is None else max(1, round(sample_dt / dt))
    return max(1, math.ceil(duration / dt)), every


def _check_point(duration, sample_dt) -> None:
    """The run of a severity point: ``duration`` in (0, 1e5] s, ``sample_dt`` > 0 s."""
    if not 0.0 < duration <= 1e5 or not sample_dt > 0.0:
        raise ValueError(
            f"duration must be in (0, 1e5] s and sample_dt > 0 s, got {duration!r}, {sample_dt!r}"
        )


def _surface_params(k, surface, bit) -> tuple:
    """The surface boundary's kernel constants, once its laws are known to be laws."""
    if not hasattr(surface, "kernel_params") or not hasattr(bit, "kernel_params"):
        raise ValueError(
            "surface must be a surface boundary (ConstantSpeed, PISpeedControl, "
            "SoftTorque, FreeEnd) and bit a friction law (CoulombFriction, "
            "StribeckFriction)"
        )
    sp = surface.kernel_params()
    if np.isinf(k[0]) and sp[0] == 3.0:
        raise ValueError("a rigid spring 0 (inf) needs a top drive, not FreeEnd")
    return sp


def bit_speed(chain: tuple, surface, bit, duration: float, sample_dt: float) -> np.ndarray:
    """The bit speed of :func:`simulate_torsional` from rest on a :func:`checked_chain`, with
    the step it chooses [rev/min], sampled every ``sample_dt`` [s] for ``duration`` [s].

    The same numbers as ``simulate_torsional(...).bit_rpm`` (tested), without checking the
    chain again or converting the other outputs: the severity points' path.
    """
    J, k, c, cs, m, eps = chain
    _check_point(duration, sample_dt)
    sp = _surface_params(k, surface, bit)
    dt = _checked_step(J, k, bit)
    n_steps, every = _sampling(duration, dt, sample_dt)
    n = J.size
    wb = simulate_kernel(
        J, k, c, cs, m, eps, sp, bit.kernel_params(), dt, n_steps, every, np.zeros(n), np.zeros(n)
    )[1]
    return wb / RPM


# -- many surface speeds at once ------------------------------------------------------------
# The stick-slip window and the SSS map simulate one chain at a grid of bit laws and surface
# speeds. Where the grid's points share the step, they run side by side, one lane each: the
# lanes' loops are independent, so the compiler runs them in vector registers, about twice as
# fast a point as one at a time.


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def constant_speed_lanes_kernel(J, K, C, CS, w_set, bits, dt, n_steps, every):
    """Bit speeds of :func:`simulate_kernel` [rad/s] for a rigid spring 0 under constant
    speed without contact friction, one lane per (set speed ``w_set`` [rad/s], bit law row of
    ``bits``), shape ``(lanes, samples)``.

    The operations of :func:`simulate_kernel` in that case, in the same order, for each lane
    (tested bit for bit), from rest: node 0 turns at the set speed, the springs' torques, the
    inner nodes' leapfrog kicks (the first a half step), the bit's Karnopp friction; the sample at
    ``t`` is the mean of the half-step speeds about it. Needs two nodes or more.
    """
    # pragma: no cover - compiled; the same code runs uncompiled as its py_func
    n = J.shape[0]
    b = n - 1
    lanes = w_set.shape[0]
    n_out = n_steps // every + 1
    bit_out = np.empty((lanes, n_out))
    th = np.zeros((n, lanes))
    w = np.zeros((n, lanes))
    T = np.zeros((n + 1, lanes))  # spring torques; T[n] = 0 below the bit
    stuck = np.empty(lanes, dtype=np.bool_)
    for lane in range(lanes):
        stuck[lane] = int(bits[lane, 0]) != 2  # from rest, as simulate_kernel's w0 = 0
    jlin = J + 0.5 * dt * C
    inv_lin = 1.0 / jlin
    w_half = np.empty(lanes)
    k_out = 0
    countdown = 0
    for step in range(n_steps + 1):
        t = step * dt
        kick = 0.5 * dt if step == 0 else dt
        for i in range(1, n):
            k_i = K[i]
            cs_i = CS[i]
            for lane in range(lanes):
                T[i, lane] = k_i * (th[i - 1, lane] - th[i, lane]) + cs_i * (
                    w[i - 1, lane] - w[i, lane]
                )
        record = countdown == 0
        countdown = every - 1 if record else countdown - 1
        if record:
            half = 1.0 if step == 0 else 0.5  # at t = 0 the speeds are the initial ones
            for lane in range(lanes):
                w_half[lane] = half * w[b, lane]
        t_next = t + dt
        for lane in range(lanes):
            th[0, lane] = w_set[lane] * t_next
            w[0, lane] = w_set[lane]
        # (simulate_kernel's first step takes another inverse for these nodes; from rest their
        # torques are zero then and so is the kick, whatever it is multiplied by)
        for i in range(1, b):
            c_i = C[i]
            inv = inv_lin[i]
            for lane in range(lanes):
                w[i, lane] += kick * (T[i, lane] - T[i + 1, lane] - c_i * w[i, lane]) * inv
                th[i, lane] += dt * w[i, lane]
        jb = J[b]
        c_b = C[b]
        for lane in range(lanes):
            bmode = int(bits[lane, 0])
            ts, tk, ws, w_smooth = bits[lane, 1], bits[lane, 2], bits[lane, 3], bits[lane, 4]
            wb = w[b, lane]
            applied = T[b, lane] - c_b * wb
            c_lin = c_b
            wb, stuck[lane] = bit_kick(
                wb, applied, c_lin, jb, kick, stuck[lane], bmode, ts, tk, ws, w_smooth
            )
            w[b, lane] = wb
            th[b, lane] += dt * wb
        if record:
            for lane in range(lanes):
                v = w_half[lane]
                if step > 0:
                    v += 0.5 * w[b, lane]
                bit_out[lane, k_out] = v
            k_out += 1
    return bit_out


def lanes_apply(chain: tuple, surfaces, bits) -> bool:
    """Whether :func:`bit_speed_lanes` runs these points: a chain of two nodes or more with a
    rigid spring 0 and no contact friction, surfaces that hold a constant speed (the
    kernel's mode 0, :class:`~drillsim.dynamics.ConstantSpeed`)."""
    J, k, _c, _cs, m, _eps = chain
    return (
        J.size >= 2
        and math.isinf(k[0])
        and not m.any()
        and all(hasattr(s, "kernel_params") and s.kernel_params()[0] == 0.0 for s in surfaces)
        and all(hasattr(b, "kernel_params") for b in bits)
    )


def bit_speed_lanes(chain: tuple, surfaces, bits, duration: float, sample_dt: float) -> list:
    """:func:`bit_speed` of many (surface, bit law) points on one :func:`checked_chain`, the
    points that share a step side by side [rev/min], one array each, in order.

    For the points :func:`lanes_apply` accepts; the same numbers as :func:`bit_speed` point by
    point (tested).

    Parameters
    ----------
    chain : tuple
        :func:`checked_chain` of a rigidly driven chain without contact friction.
    surfaces : sequence of ConstantSpeed
        The top drive's speed of each point.
    bits : sequence of friction laws
        The bit's law of each point (CoulombFriction, StribeckFriction, ...).
    duration, sample_dt : float
        Simulated time from rest and sampling interval [s].

    Examples
    --------
    Three speeds on a rigidly driven two-node string with a sticky bit:

    >>> import numpy as np
    >>> from drillsim.dynamics import ConstantSpeed, CoulombFriction
    >>> chain = checked_chain([1.0, 500.0], [np.inf, 1e3], [0.0, 0.0])
    >>> points = [ConstantSpeed(r) for r in (30.0, 60.0, 90.0)]
    >>> law = CoulombFriction(8e3, 5e3)
    >>> fast = bit_speed_lanes(chain, points, [law] * 3, 20.0, 0.01)
    >>> all(np.array_equal(f, bit_speed(chain, p, law, 20.0, 0.01))
    ...     for f, p in zip(fast, points))
    True
    """
    J, k, c, cs, _m, _eps = chain
    _check_point(duration, sample_dt)
    if not lanes_apply(chain, surfaces, bits):
        raise ValueError("bit_speed_lanes needs the points lanes_apply accepts")
    steps = [_checked_step(J, k, b) for b in bits]
    out: list = [None] * len(bits)
    for dt in dict.fromkeys(steps):  # each step once, in the order first met
        idx = [i for i, s in enumerate(steps) if s == dt]
        w_set = np.array([surfaces[i].kernel_params()[1] for i in idx])
        params = np.array([bits[i].kernel_params() for i in idx])
        rows = constant_speed_lanes_kernel(
            J, k, c, cs, w_set, params, dt, *_sampling(duration, dt, sample_dt)
        )
        for lane, i in enumerate(idx):
            out[i] = rows[lane] / RPM
    return out
