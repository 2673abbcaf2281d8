"""Boundary conditions of the torsional string: bit friction laws and top-drive controllers.

Each object is a frozen parameter holder; the compiled integrator reads its ``_params()``
vector. Angular speeds are in rad/s inside, rotary speeds in rev/min at the interface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_scalar

__all__ = [
    "BitRockFriction",
    "ConstantSpeed",
    "CoulombFriction",
    "FreeEnd",
    "PISpeedControl",
    "SmoothStribeckFriction",
    "SoftTorque",
    "StribeckFriction",
]

RPM = 2.0 * math.pi / 60.0  # rad/s per rev/min


# -- bit friction laws -------------------------------------------------------------------------
@dataclass(frozen=True)
class CoulombFriction:
    """Coulomb friction at the bit: sticks below ``static_torque``, slides at ``kinetic_torque``.

    Attributes
    ----------
    static_torque : float
        Break-away torque [N.m], >= kinetic_torque.
    kinetic_torque : float
        Sliding torque [N.m], >= 0.
    """

    static_torque: float
    kinetic_torque: float

    def __post_init__(self):
        as_scalar("kinetic_torque", self.kinetic_torque, lo=0.0, unit="N.m")
        as_scalar("static_torque", self.static_torque, lo=self.kinetic_torque, unit="N.m")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        # mode 0; Ts, Tk, decay speed (unused), viscous (unused)
        return np.array([0.0, self.static_torque, self.kinetic_torque, 1.0, 0.0])

    def torque(self, rpm):
        """Sliding friction torque at a bit speed [rev/min] -> [N.m] (sign opposes motion)."""
        w = np.asarray(rpm, dtype=float)
        return np.sign(w) * self.kinetic_torque


@dataclass(frozen=True)
class StribeckFriction:
    """Velocity-weakening bit friction ``T(w) = T_k + (T_s - T_k) exp(-|w| / w_s)``.

    Attributes
    ----------
    static_torque, kinetic_torque : float
        [N.m].
    decay_rpm : float
        Stribeck speed ``w_s`` [rev/min], > 0: how fast the torque falls from static to
        kinetic.
    """

    static_torque: float
    kinetic_torque: float
    decay_rpm: float

    def __post_init__(self):
        as_scalar("kinetic_torque", self.kinetic_torque, lo=0.0, unit="N.m")
        as_scalar("static_torque", self.static_torque, lo=self.kinetic_torque, unit="N.m")
        as_scalar("decay_rpm", self.decay_rpm, lo=0.0, lo_open=True, unit="rev/min")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        return np.array([1.0, self.static_torque, self.kinetic_torque, self.decay_rpm * RPM, 0.0])

    def torque(self, rpm):
        """Sliding friction torque at a bit speed [rev/min] -> [N.m]."""
        w = np.asarray(rpm, dtype=float)
        return np.sign(w) * (
            self.kinetic_torque
            + (self.static_torque - self.kinetic_torque) * np.exp(-np.abs(w) / self.decay_rpm)
        )

    def slope(self, rpm) -> float:
        """dT/dw at a positive speed [N.m per rad/s] (negative: velocity weakening)."""
        w = float(rpm)
        return (
            -(self.static_torque - self.kinetic_torque)
            / (self.decay_rpm * RPM)
            * math.exp(-w / self.decay_rpm)
        )


@dataclass(frozen=True)
class SmoothStribeckFriction:
    """Stribeck friction regularised through zero: ``tanh(w / w_eps) T(|w|)``, no stick phase.

    The form a general ODE solver can integrate; the stuck phase becomes a slow creep of
    speed ``~w_eps``. Used to compare integrators on one smooth right-hand side.

    Attributes
    ----------
    static_torque, kinetic_torque : float
        [N.m].
    decay_rpm : float
        [rev/min].
    smoothing_rpm : float
        ``w_eps`` [rev/min], > 0.
    """

    static_torque: float
    kinetic_torque: float
    decay_rpm: float
    smoothing_rpm: float

    def __post_init__(self):
        StribeckFriction(self.static_torque, self.kinetic_torque, self.decay_rpm)
        as_scalar("smoothing_rpm", self.smoothing_rpm, lo=0.0, lo_open=True, unit="rev/min")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        return np.array(
            [
                2.0,
                self.static_torque,
                self.kinetic_torque,
                self.decay_rpm * RPM,
                self.smoothing_rpm * RPM,
            ]
        )

    def torque(self, rpm):
        """Friction torque at a bit speed [rev/min] -> [N.m]."""
        w = np.asarray(rpm, dtype=float)
        return np.tanh(w / self.smoothing_rpm) * (
            self.kinetic_torque
            + (self.static_torque - self.kinetic_torque) * np.exp(-np.abs(w) / self.decay_rpm)
        )


#: The largest apparent bit-rock friction coefficient the bit law takes [-]: past any bit (a
#: bit's sliding friction is typically 0.6-2.0, seed 7.6 after Pessier & Fear, SPE 24584), so
#: a larger one is a slip of the inputs
MAX_BIT_FRICTION = 5.0


def BitRockFriction(
    wob: float, bit_diameter: float, mu_static: float, mu_kinetic: float, decay_rpm: float
) -> StribeckFriction:
    """Bit-rock torque law with velocity weakening, from the WOB.

    ``TOB(w) = (d_b / 3) WOB mu(w)`` with ``mu(w) = mu_k + (mu_s - mu_k) exp(-|w| / w_s)`` --
    Pessier's friction torque (seed 7.6, as in the DSATS bit model) with the bit's apparent
    friction falling with speed, the mechanism that drives stick-slip (Brett 1992; Richard,
    Germay & Detournay 2007 give its origin in the cutting process). It is a Stribeck law whose
    torques scale with WOB: higher WOB raises the torque drop and widens the unstable range.

    Parameters
    ----------
    wob : float
        [N], > 0.
    bit_diameter : float
        [m].
    mu_static, mu_kinetic : float
        Apparent bit friction at rest and at high speed [-].
    decay_rpm : float
        [rev/min].
    """
    wob = as_scalar("wob", wob, lo=0.0, lo_open=True, unit="N")
    d = as_scalar("bit_diameter", bit_diameter, lo=0.0, lo_open=True, unit="m")
    mk = as_scalar("mu_kinetic", mu_kinetic, lo=0.0, hi=MAX_BIT_FRICTION)
    ms = as_scalar("mu_static", mu_static, lo=mk, hi=MAX_BIT_FRICTION)
    return StribeckFriction(d / 3.0 * wob * ms, d / 3.0 * wob * mk, decay_rpm)


# -- surface boundaries ------------------------------------------------------------------------
@dataclass(frozen=True)
class ConstantSpeed:
    """A stiff top drive: the top of spring 0 turns at ``rpm`` from t = 0 on.

    Attributes
    ----------
    rpm : float
        [rev/min].
    """

    rpm: float

    def __post_init__(self):
        as_scalar("rpm", self.rpm, lo=-400.0, hi=400.0, unit="rev/min")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        # mode, setpoint [rad/s], kp, ki, inertia, torque limit, impedance, filter time
        return np.array([0.0, self.rpm * RPM, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class FreeEnd:
    """No top drive: spring 0 carries no torque (for free-vibration checks)."""

    rpm: float = 0.0

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        return np.array([3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class PISpeedControl:
    """Top drive under PI speed control: motor torque ``kp e + ki int(e)``, clipped.

    Attributes
    ----------
    rpm : float
        Speed setpoint [rev/min].
    kp : float
        Proportional gain [N.m per rad/s].
    ki : float
        Integral gain [N.m per rad].
    inertia : float
        Top-drive (motor, gearbox, quill) inertia [kg.m^2], > 0.
    torque_limit : float
        Largest motor torque [N.m], > 0.
    """

    rpm: float
    kp: float
    ki: float
    inertia: float
    torque_limit: float

    def __post_init__(self):
        as_scalar("rpm", self.rpm, lo=-400.0, hi=400.0, unit="rev/min")
        as_scalar("kp", self.kp, lo=0.0, unit="N.m.s/rad")
        as_scalar("ki", self.ki, lo=0.0, unit="N.m/rad")
        as_scalar("inertia", self.inertia, lo=0.0, lo_open=True, unit="kg.m^2")
        as_scalar("torque_limit", self.torque_limit, lo=0.0, lo_open=True, unit="N.m")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        return np.array(
            [1.0, self.rpm * RPM, self.kp, self.ki, self.inertia, self.torque_limit, 0.0, 1.0]
        )


@dataclass(frozen=True)
class SoftTorque:
    """Stick-slip mitigation of the soft-torque kind: the top drive absorbs torsional waves.

    A PI speed loop whose setpoint droops with the string torque's fluctuation::

        w_set = W - (T_string - T_avg) / Z

    with ``T_avg`` the string torque low-passed with time constant ``filter_time``. A wave
    arriving at the surface finds an impedance ``Z`` instead of a rigid end; with ``Z`` near the
    pipe's characteristic impedance ``I_p sqrt(G rho)`` it is absorbed rather than reflected
    back to the bit (Kyllingstad & Halsey 1988; Dwars, Runia & others' "soft torque"), and the
    mean speed still follows ``W``.

    Attributes
    ----------
    rpm, kp, ki, inertia, torque_limit
        As in :class:`PISpeedControl`.
    impedance : float
        ``Z`` [N.m.s/rad], > 0.
    filter_time : float
        [s], > 0.
    """

    rpm: float
    kp: float
    ki: float
    inertia: float
    torque_limit: float
    impedance: float
    filter_time: float = 5.0

    def __post_init__(self):
        PISpeedControl(self.rpm, self.kp, self.ki, self.inertia, self.torque_limit)
        as_scalar("impedance", self.impedance, lo=0.0, lo_open=True, unit="N.m.s/rad")
        as_scalar("filter_time", self.filter_time, lo=0.0, lo_open=True, unit="s")

    def kernel_params(self) -> np.ndarray:
        """The law as the compiled integrator reads it (mode code, then its constants)."""
        return np.array(
            [
                2.0,
                self.rpm * RPM,
                self.kp,
                self.ki,
                self.inertia,
                self.torque_limit,
                self.impedance,
                self.filter_time,
            ]
        )
