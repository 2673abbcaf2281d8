"""Stick-slip severity, its spectral measure, and the SSS map with its safe window (seed 3.3).

``SSS = (max bit RPM - min bit RPM) / (2 surface RPM)`` over the settled part of a run
(seed 3.3; Cesar & Andrade 2013): 0 for steady rotation, 1 when the bit stops and peaks at twice
the surface speed (full stick-slip), more when it peaks higher.

The default safe-window threshold is 0.5: halfway to full stick-slip, the bit never stops
(its speed stays within +/-50 % of the surface speed), which is where operators' severity scales
put the line between mild torsional oscillation, acceptable for drilling, and stick-slip
proper (e.g. the 0-0.5 / 0.5-1 / >1 classes of MWD stick-slip indicators). Users set it.

Linear stability of steady rotation with a velocity-weakening bit (see docs/dynamics.md): for a
bit on a spring driven at constant speed ``W``, a small disturbance grows when the friction's
negative slope outweighs the damping, ``dT/dw (W) + c < 0``. With the exponential Stribeck law
``T = T_k + (T_s - T_k) exp(-w / w_s)`` the critical speed is

    W_c = w_s ln((T_s - T_k) / (c w_s))

steady rotation is unstable (stick-slip grows from rest) below ``W_c`` and stable above it.
"""

from __future__ import annotations

import math
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_array, as_scalar
from drillsim.dynamics.laws import RPM, ConstantSpeed, StribeckFriction
from drillsim.dynamics.torsional import bit_speed, bit_speed_lanes, checked_chain, lanes_apply

__all__ = [
    "SSSMap",
    "point_severity",
    "severity_grid",
    "sss_map",
    "stick_slip_severity",
    "stick_slip_spectral_energy",
    "stribeck_critical_rpm",
]

#: Default safe-window threshold of the stick-slip severity [-] (module docstring).
DEFAULT_THRESHOLD = 0.5


def stick_slip_severity(bit_rpm, surface_rpm, settle: float = 0.5) -> float:
    """Stick-slip severity ``(max - min) / (2 surface)`` of the settled part of a run [-].

    Parameters
    ----------
    bit_rpm : array_like
        Bit speed samples [rev/min].
    surface_rpm : float or array_like
        Surface speed [rev/min] (its mean over the settled part if an array), != 0.
    settle : float
        Fraction of the samples, from the start, discarded as transient [-], in [0, 1).
    """
    b = as_array("bit_rpm", bit_rpm, unit="rev/min", min_size=2)
    settle = as_scalar("settle", settle, lo=0.0, hi=1.0, hi_open=True)
    start = int(settle * b.size)
    part = b[start:]
    srf = np.asarray(surface_rpm, dtype=float)
    s = float(np.mean(srf[start:] if srf.ndim and srf.size == b.size else srf))
    if not math.isfinite(s) or s == 0.0:
        raise ValueError(f"surface_rpm must be finite and non-zero, got {s!r}")
    return float((part.max() - part.min()) / (2.0 * abs(s)))


#: Simulated time of one severity point [s], and the sampling of its bit speed [s]: 30 s holds
#: several stick-slip cycles of any drill string (periods of 2-20 s); 0.05 s resolves them.
POINT_DURATION = 30.0
POINT_SAMPLE_DT = 0.05
#: A bit whose settled mean speed is under this share of the surface speed is stalled: no
#: smooth drilling, whatever the amplitude of its (small) oscillation says.
STALLED_SHARE = 0.5

#: Severities already simulated in this process, by everything the simulation reads: the
#: chain's arrays, the two laws' kernel constants, the speed, the duration, the sampling and
#: the settled share. A point is a pure function of these, so it is simulated once per process
#: however many runs ask for it -- every run of a well in one process (a sweep's worker, a Gym
#: environment's episodes, a test session) meets the same strings at the same depths.
#: Bounded: cleared when full (8,192 points of about 1 kB each).
_SEVERITIES: dict = {}
_SEVERITIES_SIZE = 8192
#: The chains those points ran on, checked (:func:`drillsim.dynamics.torsional.checked_chain`),
#: by the bytes of their arrays: a depth's chain serves tens of points.
_CHAINS: dict = {}
_CHAINS_SIZE = 256


def _point_key(model, surface, bit_law, rpm, duration, sample_dt, settle, contact_torque):
    """Everything :func:`point_severity`'s simulation reads, as a dictionary key."""

    def raw(x):
        return None if x is None else np.asarray(x, dtype=float).tobytes()

    contact = model.contact_torque if contact_torque is None else contact_torque
    return (
        raw(model.inertia),
        raw(model.stiffness),
        raw(model.damping),
        raw(model.structural_damping),
        raw(contact),
        type(surface).__name__,
        raw(surface.kernel_params()),
        type(bit_law).__name__,
        raw(bit_law.kernel_params()),
        getattr(bit_law, "decay_rpm", None),  # the step's bound reads it (stable_time_step)
        float(rpm),
        float(duration),
        None if sample_dt is None else float(sample_dt),
        float(settle),
    )


def point_severity(
    model,
    surface,
    bit_law,
    rpm: float,
    *,
    duration: float = POINT_DURATION,
    sample_dt: float = POINT_SAMPLE_DT,
    settle: float = 0.5,
    contact_torque=None,
) -> float:
    """Stick-slip severity of one operating point, by simulating the string [-].

    The torsional model runs ``duration`` seconds under the surface boundary and the bit's
    friction law; the severity is :func:`stick_slip_severity` of the settled bit speed, and at
    least 1 when the bit is stalled (its settled mean speed under half the surface speed: a
    stuck bit's speed does not oscillate, yet it does not drill smoothly either). The one
    definition of "the severity at a point" of the simulator, the optimiser's window and the
    SSS map. A point is simulated once per process: asked again with the same chain, laws,
    speed and settings, the severity simulated then is returned.

    Parameters
    ----------
    model : TorsionalModel
        The string at the current depth.
    surface : boundary law
        :class:`~drillsim.dynamics.ConstantSpeed`, :class:`~drillsim.dynamics.SoftTorque` ...
    bit_law : friction law
        :class:`~drillsim.dynamics.BitRockFriction` ...
    rpm : float
        The surface speed the severity is relative to [rev/min], > 0.
    duration, sample_dt : float
        [s].
    settle : float
        Transient fraction discarded [-].
    contact_torque : float or array_like, optional
        Along-string contact torque per node [N.m]; the model's own if None.
    """
    key = _key_or_none(model, surface, bit_law, rpm, duration, sample_dt, settle, contact_torque)
    if key is not None:
        sev = _SEVERITIES.get(key)
        if sev is not None:
            return sev
    if key is not None and _fast_scalars(settle, sample_dt, (rpm,)):
        # the chain checked once per process, the scalars here: the same numbers as below
        chain = _checked(model, key, contact_torque)
        bit_rpm = bit_speed(chain, surface, bit_law, duration, sample_dt)
    else:
        extra = {} if contact_torque is None else {"contact_torque": contact_torque}
        bit_rpm = model.simulate(surface, bit_law, duration, sample_dt=sample_dt, **extra).bit_rpm
    sev = _severity_of(bit_rpm, rpm, settle)
    _remember(key, sev)
    return sev


def _key_or_none(model, surface, bit_law, rpm, duration, sample_dt, settle, contact_torque):
    """The point's key, or None for a chain or laws the key cannot read (simulated as given,
    to say why)."""
    try:
        return _point_key(model, surface, bit_law, rpm, duration, sample_dt, settle, contact_torque)
    except (AttributeError, TypeError, ValueError):
        return None


def _fast_scalars(settle, sample_dt, rpms) -> bool:
    """The scalars in range: the checked chain's path may run (else the checks say why)."""
    return (
        0.0 <= settle < 1.0
        and sample_dt is not None
        and all(r > 0.0 and math.isfinite(r) for r in rpms)
    )


def _checked(model, key, contact_torque) -> tuple:
    """The point's chain, checked once per process (:data:`_CHAINS`)."""
    chain = _CHAINS.get(key[:5])
    if chain is None:
        contact = model.contact_torque if contact_torque is None else contact_torque
        chain = checked_chain(
            model.inertia,
            model.stiffness,
            model.damping,
            model.structural_damping,
            0.0 if contact is None else contact,
        )
        # copies of its own: the model's arrays can change in place after their bytes are a key
        chain = tuple(np.array(x) if isinstance(x, np.ndarray) else x for x in chain)
        if len(_CHAINS) >= _CHAINS_SIZE:
            _CHAINS.clear()
        _CHAINS[key[:5]] = chain
    return chain


def _severity_of(bit_rpm, rpm, settle) -> float:
    """:func:`point_severity`'s severity of a simulated bit speed [-]."""
    sev = stick_slip_severity(bit_rpm, rpm, settle)
    settled = bit_rpm[int(settle * bit_rpm.size) :]
    if float(np.mean(settled)) < STALLED_SHARE * rpm:
        sev = max(sev, 1.0)
    return sev


def _remember(key, sev) -> None:
    if key is not None:
        if len(_SEVERITIES) >= _SEVERITIES_SIZE:
            _SEVERITIES.clear()
        _SEVERITIES[key] = sev


def stick_slip_spectral_energy(
    bit_rpm, sample_dt: float, band=(0.1, 10.0), settle: float = 0.5
) -> float:
    """Energy of the bit-speed fluctuation in a frequency band [rpm^2].

    The integral of the Welch power spectral density of the settled, mean-removed bit speed over
    ``band`` [Hz] -- the variance of the bit speed carried by torsional oscillation in the
    Drillbotics stick-slip band (0.1-10 Hz by default).

    Parameters
    ----------
    bit_rpm : array_like
        [rev/min], evenly sampled.
    sample_dt : float
        Sampling interval [s].
    band : (float, float)
        [Hz].
    settle : float
        Fraction discarded as transient [-].
    """
    b = as_array("bit_rpm", bit_rpm, unit="rev/min", min_size=8)
    dt = as_scalar("sample_dt", sample_dt, lo=0.0, lo_open=True, unit="s")
    lo, hi = (float(x) for x in band)
    if not 0.0 <= lo < hi:
        raise ValueError(f"band must be (low, high) with 0 <= low < high, got {band!r}")
    part = b[int(settle * b.size) :]
    part = part - part.mean()
    from scipy import signal  # here: the module takes 0.35 s to import, one function uses it

    f, pxx = signal.welch(part, fs=1.0 / dt, nperseg=min(part.size, 1024))
    m = (f >= lo) & (f <= hi)
    if m.sum() < 2:
        return float(np.sum(pxx[m]) * (f[1] - f[0]))
    return float(np.trapezoid(pxx[m], f[m]))


def stribeck_critical_rpm(bit: StribeckFriction, damping: float) -> float:
    """Surface speed below which steady rotation of a bit on a spring is unstable [rev/min].

    ``W_c = w_s ln((T_s - T_k) / (c w_s))`` (module docstring); 0 if the damping alone
    stabilises every speed.

    Parameters
    ----------
    bit : StribeckFriction
    damping : float
        Total viscous damping acting on the bit's speed [N.m.s/rad], > 0.
    """
    c = as_scalar("damping", damping, lo=0.0, lo_open=True, unit="N.m.s/rad")
    ws = bit.decay_rpm * RPM
    drop = bit.static_torque - bit.kinetic_torque
    arg = drop / (c * ws)
    return max(ws * math.log(arg), 0.0) / RPM if arg > 1.0 else 0.0


@dataclass(frozen=True, eq=False)
class SSSMap:
    """Stick-slip severity over a WOB x RPM grid.

    Attributes
    ----------
    wob : numpy.ndarray
        [N], one per row.
    rpm : numpy.ndarray
        Surface speed [rev/min], one per column.
    severity : numpy.ndarray
        SSS [-], shape (len(wob), len(rpm)).
    threshold : float
        Safe-window threshold [-].
    """

    wob: np.ndarray
    rpm: np.ndarray
    severity: np.ndarray
    threshold: float

    @property
    def safe(self) -> np.ndarray:
        """True where the severity is below the threshold (the safe window)."""
        return self.severity < self.threshold

    def nearest_safe(self, wob: float, rpm: float) -> tuple[float, float]:
        """The safe grid point nearest to a requested one, distances scaled by each axis range.

        Returns (wob [N], rpm [rev/min]); raises ValueError if no point is safe.
        """
        if not self.safe.any():
            raise ValueError("no point of the map is below the threshold")
        wr = max(np.ptp(self.wob), 1e-12)
        rr = max(np.ptp(self.rpm), 1e-12)
        gw, gr = np.meshgrid(self.wob, self.rpm, indexing="ij")
        d = ((gw - wob) / wr) ** 2 + ((gr - rpm) / rr) ** 2
        d = np.where(self.safe, d, np.inf)
        i, j = np.unravel_index(np.argmin(d), d.shape)
        return float(self.wob[i]), float(self.rpm[j])

    def plot(self, ax=None, *, wob_unit: str = "kN"):
        """A filled contour of the severity with the safe window outlined (matplotlib)."""
        import matplotlib.pyplot as plt

        from drillsim import units

        if ax is None:
            _, ax = plt.subplots(figsize=(6.4, 4.8))
        w = units.from_si(self.wob, "force", wob_unit)
        levels = np.linspace(0.0, max(1.5, float(np.nanmax(self.severity))), 16)
        cs = ax.contourf(self.rpm, w, self.severity, levels=levels, cmap="RdYlBu_r")
        ax.contour(self.rpm, w, self.severity, levels=[self.threshold], colors="k", linewidths=2.0)
        ax.set_xlabel("surface speed [rev/min]")
        ax.set_ylabel(f"WOB [{wob_unit}]")
        ax.set_title(f"stick-slip severity (safe: SSS < {self.threshold:g}, black line)")
        ax.figure.colorbar(cs, ax=ax, label="SSS [-]")
        return ax


def sss_map(
    model,
    wob,
    rpm,
    bit_law,
    *,
    duration: float = 30.0,
    threshold: float = DEFAULT_THRESHOLD,
    settle: float = 0.5,
    workers: int | None = None,
    contact_torque=None,
) -> SSSMap:
    """Stick-slip severity over a WOB x RPM grid, the points computed in parallel.

    Parameters
    ----------
    model : TorsionalModel
        The string at the current depth.
    wob : array_like
        [N].
    rpm : array_like
        Surface speeds [rev/min], > 0.
    bit_law : callable
        ``bit_law(wob) -> friction law`` (e.g. ``lambda w: BitRockFriction(w, d, 1.0, 0.5,
        10.0)``).
    duration : float
        Simulated time per point [s].
    threshold : float
        Safe-window threshold [-] (default 0.5).
    settle : float
        Transient fraction discarded [-].
    workers : int, optional
        Threads (the compiled integrator releases the GIL); all cores by default.
    contact_torque : float or array_like, optional
        Along-string contact torque per node [N.m]; the model's own (``with_contact``) if None.
    """
    w = as_array("wob", wob, lo=0.0, lo_open=True, unit="N")
    r = as_array("rpm", rpm, lo=0.0, lo_open=True, unit="rev/min")
    threshold = as_scalar("threshold", threshold, lo=0.0, lo_open=True)
    sev = severity_grid(
        model,
        [bit_law(x) for x in w],
        r,
        duration=duration,
        settle=settle,
        workers=workers,
        contact_torque=contact_torque,
    )
    return SSSMap(w, r, sev, threshold)


def severity_grid(
    model,
    laws,
    rpm,
    *,
    duration: float = POINT_DURATION,
    settle: float = 0.5,
    workers: int | None = None,
    contact_torque=None,
) -> np.ndarray:
    """:func:`point_severity` of every (bit law, surface speed) pair, in parallel [-].

    The points are independent runs of the compiled integrator, which releases the GIL, so
    they run in threads; each is computed exactly as a serial call would compute it. On a
    rigidly driven chain without contact friction (the stick-slip window's) the points that
    share a step run side by side in one call per thread
    (:func:`drillsim.dynamics.torsional.bit_speed_lanes`), about twice as fast a point; a
    point already simulated in this process is not simulated again.

    Parameters
    ----------
    model : TorsionalModel
        The string at the current depth.
    laws : sequence of friction laws
        One bit law per row (e.g. one per WOB).
    rpm : array_like
        Surface speeds, one per column [rev/min], > 0.
    duration, settle : float
        As :func:`point_severity` [s], [-].
    workers : int, optional
        Threads; all cores by default.
    contact_torque : float or array_like, optional
        As :func:`point_severity` [N.m].

    Returns
    -------
    numpy.ndarray
        Severity, shape ``(len(laws), len(rpm))`` [-].
    """
    r = np.asarray(rpm, dtype=float)
    threads = workers or os.cpu_count() or 1
    sev = np.empty((len(laws), r.size))
    jobs = [(i, j) for i in range(len(laws)) for j in range(r.size)]
    surfaces = {j: ConstantSpeed(float(r[j])) for j in range(r.size)}
    keys = {
        (i, j): _key_or_none(
            model,
            surfaces[j],
            laws[i],
            float(r[j]),
            duration,
            POINT_SAMPLE_DT,
            settle,
            contact_torque,
        )
        for i, j in jobs
    }
    todo = []
    for ij in jobs:
        known = None if keys[ij] is None else _SEVERITIES.get(keys[ij])
        if known is None:
            todo.append(ij)
        else:
            sev[ij] = known
    if not todo:
        return sev
    chain = None
    if all(keys[ij] is not None for ij in todo):
        if _fast_scalars(settle, POINT_SAMPLE_DT, [float(r[j]) for _, j in todo]):
            chain = _checked(model, keys[todo[0]], contact_torque)
            if not lanes_apply(chain, [surfaces[j] for _, j in todo], [laws[i] for i, _ in todo]):
                chain = None
    if chain is not None:
        # the points side by side, a share of them in each thread
        parts = [todo[k::threads] for k in range(min(threads, len(todo)))]

        def lanes(part):
            speeds = bit_speed_lanes(
                chain,
                [surfaces[j] for _, j in part],
                [laws[i] for i, _ in part],
                duration,
                POINT_SAMPLE_DT,
            )
            return [
                _severity_of(b, float(r[j]), settle) for b, (_, j) in zip(speeds, part, strict=True)
            ]

        # the calling thread takes the first share, the process's pool the others: no
        # thread started per grid, and no wait for a new thread to get the interpreter
        others = [_workers(len(parts) - 1).submit(lanes, part) for part in parts[1:]]
        found = [lanes(parts[0])] + [f.result() for f in others]
        for part, values in zip(parts, found, strict=True):
            for ij, s in zip(part, values, strict=True):
                sev[ij] = s
                _remember(keys[ij], s)
        return sev

    def one(ij):
        i, j = ij
        return point_severity(
            model,
            surfaces[j],
            laws[i],
            float(r[j]),
            duration=duration,
            settle=settle,
            contact_torque=contact_torque,
        )

    for ij, s in zip(todo, _workers(threads).map(one, todo), strict=True):
        sev[ij] = s
    return sev


_POOL: tuple | None = None  # (pid, threads, executor), made at the first grid
_POOL_LOCK = threading.Lock()


def _workers(threads: int) -> ThreadPoolExecutor:
    """The process's pool for the grid's points, of ``threads`` threads at least.

    Kept between grids: starting two threads for each grid cost about 2.5 ms, up to the
    interpreter's switch interval, while the new thread waited for the running one to yield.
    A forked child (a sweep's worker) makes its own: threads do not survive a fork.
    """
    global _POOL
    with _POOL_LOCK:
        pid = os.getpid()
        if _POOL is None or _POOL[0] != pid or _POOL[1] < threads:
            # the old pool's threads end when their queue is empty (not waited for here)
            if _POOL is not None and _POOL[0] == pid:
                _POOL[2].shutdown(wait=False)
            _POOL = (pid, max(threads, 1), ThreadPoolExecutor(max(threads, 1), "drillsim-sss"))
        return _POOL[2]
