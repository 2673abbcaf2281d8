"""Positive-displacement mud motor (PDM) performance (seed 7.5).

A PDM turns flow into shaft speed through its displacement and turns differential pressure
into torque. Its catalogue curve -- speed falling as the differential pressure (the load)
rises, torque rising in proportion to it, stall at the end -- follows from two facts:

- torque is hydraulic: ``T = eta_m dP V_rev / (2 pi)``, proportional to ``dP``; the catalogue
  gives it as ``T = T_max dP / dP_max``;
- flow that leaks past the rotor-stator seal does not turn the rotor, and the leak grows with
  the pressure across the seal: ``N = (Q - Q_leak) / V_rev`` with ``Q_leak = c_L dP``.

The motor stalls when the differential pressure reaches ``stall_dp`` (the seal lets all the flow
through, speed 0) -- catalogues put stall at 1.5-2 times the rated differential pressure.
Stator wear opens the seal: the leak coefficient grows with circulating hours, which lowers the
effective RPM factor (rev per volume) at any load, as the field tests the seed cites show
(El-Sayed et al. 2020). Bit RPM = surface RPM + motor RPM.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_array, as_scalar

__all__ = ["MudMotor"]


@dataclass(frozen=True)
class MudMotor:
    """A PDM, from its catalogue sheet.

    Attributes
    ----------
    rev_per_volume : float
        Speed per flow at no load, the "RPM factor" [rev/m^3] (catalogues: rev/gal).
    max_flow : float
        Largest flow rate allowed [m^3/s].
    max_dp : float
        Rated (full-load) differential pressure [Pa].
    max_torque : float
        Torque at ``max_dp`` [N.m].
    stall_dp : float
        Differential pressure at which the motor stalls [Pa], > ``max_dp``.
    wear_per_hour : float
        Relative growth of the leak coefficient per circulating hour [1/h] (stator wear).
    bend_angle : float
        Bent-housing angle [deg] (0 for a straight motor).
    """

    rev_per_volume: float
    max_flow: float
    max_dp: float
    max_torque: float
    stall_dp: float
    wear_per_hour: float = 0.0
    bend_angle: float = 0.0

    def __post_init__(self):
        as_scalar("rev_per_volume", self.rev_per_volume, lo=0.0, lo_open=True, unit="rev/m^3")
        as_scalar("max_flow", self.max_flow, lo=0.0, lo_open=True, unit="m^3/s")
        as_scalar("max_dp", self.max_dp, lo=0.0, lo_open=True, unit="Pa")
        as_scalar("max_torque", self.max_torque, lo=0.0, lo_open=True, unit="N.m")
        as_scalar("stall_dp", self.stall_dp, lo=self.max_dp, lo_open=True, unit="Pa")
        as_scalar("wear_per_hour", self.wear_per_hour, lo=0.0, unit="1/h")
        as_scalar("bend_angle", self.bend_angle, lo=0.0, hi=4.0, unit="deg")

    def leak_coefficient(self, flow_rate, hours=0.0):
        """``c_L`` [m^3/s/Pa]: with the sharp seal, all of ``flow_rate`` leaks at ``stall_dp``.

        Wear scales it by ``1 + wear_per_hour * hours``.
        """
        return flow_rate / self.stall_dp * (1.0 + self.wear_per_hour * hours)

    def speed(self, flow_rate, differential_pressure, hours=0.0):
        """Shaft speed relative to the housing [rev/min].

        ``N = 60 rev_per_volume max(Q - c_L(Q, h) dP, 0)``.

        Parameters
        ----------
        flow_rate : array_like
            [m^3/s], in [0, max_flow].
        differential_pressure : array_like
            [Pa], >= 0.
        hours : float
            Circulating hours of the stator [h], >= 0.
        """
        q = as_array("flow_rate", flow_rate, lo=0.0, hi=self.max_flow, unit="m^3/s", ndim=None)
        dp = as_array("differential_pressure", differential_pressure, lo=0.0, unit="Pa", ndim=None)
        h = as_scalar("hours", hours, lo=0.0, unit="h")
        n = 60.0 * self.rev_per_volume * np.maximum(q - self.leak_coefficient(q, h) * dp, 0.0)
        return float(n) if n.ndim == 0 else n

    def torque(self, differential_pressure):
        """Output torque ``T = T_max dP / dP_max`` [N.m], 0 below 0, capped at stall."""
        dp = as_array("differential_pressure", differential_pressure, lo=0.0, unit="Pa", ndim=None)
        t = self.max_torque / self.max_dp * np.minimum(dp, self.stall_dp)
        return float(t) if t.ndim == 0 else t

    def differential_pressure(self, torque):
        """Differential pressure the motor develops to deliver ``torque`` [N.m] -> [Pa]."""
        t = as_array("torque", torque, lo=0.0, unit="N.m", ndim=None)
        dp = t * self.max_dp / self.max_torque
        return float(dp) if dp.ndim == 0 else dp

    def stalled(self, differential_pressure, hours=0.0):
        """True where the leak takes all the flow (``dP >= stall_dp / (1 + wear h)``)."""
        dp = as_array("differential_pressure", differential_pressure, lo=0.0, unit="Pa", ndim=None)
        out = dp >= self.stall_dp / (1.0 + self.wear_per_hour * hours)
        return bool(out) if out.ndim == 0 else out

    def rpm_factor(self, hours=0.0, differential_pressure=None):
        """Effective speed per flow [rev/min per m^3/s] at a load (default: ``max_dp``)."""
        dp = self.max_dp if differential_pressure is None else differential_pressure
        return self.speed(self.max_flow, dp, hours) / self.max_flow

    def power(self, flow_rate, differential_pressure, hours=0.0):
        """Mechanical output power ``2 pi N T`` [W]."""
        return (
            2.0
            * math.pi
            * np.asarray(self.speed(flow_rate, differential_pressure, hours))
            / 60.0
            * np.asarray(self.torque(differential_pressure))
        )
