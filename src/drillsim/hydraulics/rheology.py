"""Drilling-fluid rheology: Bingham plastic and Herschel-Bulkley, from Fann readings.

A Fann 35 (API RP 13B / 13D) viscometer at ``N`` rev/min shears the fluid at
``1.7023 N`` 1/s and its dial reading ``theta`` is a shear stress of ``1.0678 theta``
lbf/100 ft^2 = ``0.5109 theta`` Pa (R1-B1-F1 geometry, spring F1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_array, as_scalar

__all__ = ["FANN_SHEAR_RATE", "FANN_STRESS", "LBF_PER_100FT2", "BinghamPlastic", "HerschelBulkley"]

#: Shear rate per rev/min of a Fann 35 (R1-B1) [1/s per rev/min].
FANN_SHEAR_RATE = 1.7023
#: One lbf/100 ft^2 [Pa].
LBF_PER_100FT2 = 0.47880259
#: Shear stress per dial degree of a Fann 35 with the F1 spring [Pa/deg]
#: (1.0678 lbf/100 ft^2 x 0.478803 Pa per lbf/100 ft^2).
FANN_STRESS = 1.0678 * 0.47880259


@dataclass(frozen=True)
class BinghamPlastic:
    """Bingham-plastic mud: ``tau = yield_point + plastic_viscosity * gamma``.

    Attributes
    ----------
    plastic_viscosity : float
        PV [Pa.s], > 0.
    yield_point : float
        YP [Pa], >= 0.
    """

    plastic_viscosity: float
    yield_point: float

    def __post_init__(self):
        as_scalar(
            "plastic_viscosity", self.plastic_viscosity, lo=0.0, lo_open=True, hi=1.0, unit="Pa.s"
        )
        as_scalar("yield_point", self.yield_point, lo=0.0, hi=200.0, unit="Pa")

    @classmethod
    def from_fann(cls, r600: float, r300: float) -> BinghamPlastic:
        """From the 600 and 300 rev/min dial readings [deg] (API RP 13D).

        ``PV = R600 - R300`` [cP] and ``YP = R300 - PV`` [lbf/100 ft^2], the numbers of the
        mud report, converted to SI (0.001 Pa.s per cP, 0.47880 Pa per lbf/100 ft^2). The
        instrument's exact spring constant (1.0678 lbf/100 ft^2 per degree) would make YP 7 %
        higher; the field convention is kept so that a YP typed from a mud report and one
        computed from its readings agree.
        """
        r600 = as_scalar("r600", r600, lo=0.0, lo_open=True, unit="deg")
        r300 = as_scalar("r300", r300, lo=0.0, lo_open=True, unit="deg")
        if r600 <= r300:
            raise ValueError(f"r600 ({r600}) must exceed r300 ({r300})")
        pv = (r600 - r300) * 1e-3
        yp = (2.0 * r300 - r600) * LBF_PER_100FT2
        if yp < 0:
            raise ValueError(f"r300 ({r300}) is below r600 / 2 ({r600 / 2}): negative yield point")
        return cls(pv, yp)

    def stress(self, shear_rate):
        """Shear stress [Pa] at shear rates [1/s]."""
        g = as_array("shear_rate", shear_rate, lo=0.0, unit="1/s", ndim=None)
        return self.yield_point + self.plastic_viscosity * g


@dataclass(frozen=True)
class HerschelBulkley:
    """Herschel-Bulkley (yield-power-law) mud: ``tau = tau_0 + k gamma^n``.

    Attributes
    ----------
    yield_stress : float
        ``tau_0`` [Pa], >= 0.
    consistency_index : float
        ``k`` [Pa.s^n], > 0.
    flow_index : float
        ``n`` [-], in (0, 1.5].
    """

    yield_stress: float
    consistency_index: float
    flow_index: float

    def __post_init__(self):
        as_scalar("yield_stress", self.yield_stress, lo=0.0, hi=200.0, unit="Pa")
        as_scalar(
            "consistency_index",
            self.consistency_index,
            lo=0.0,
            lo_open=True,
            hi=100.0,
            unit="Pa.s^n",
        )
        as_scalar("flow_index", self.flow_index, lo=0.0, lo_open=True, hi=1.5)

    @classmethod
    def from_fann(cls, readings: dict) -> HerschelBulkley:
        """Fit to Fann readings ``{rev/min: dial deg}`` (at least three speeds).

        Starts from the API RP 13D estimates -- ``tau_0 = 2 R3 - R6`` (the low-shear yield
        stress) and ``n``, ``k`` from the line of ``log(tau - tau_0)`` against ``log(gamma)`` --
        then refines all three by least squares on the relative stress residuals
        (``scipy.optimize.least_squares``, ``0 <= tau_0 <=`` the lowest reading's stress).
        """
        from scipy.optimize import least_squares

        if not isinstance(readings, dict) or len(readings) < 3:
            raise ValueError("readings must map at least three speeds [rev/min] to dial readings")
        rpm = np.array(sorted(readings), dtype=float)
        dial = np.array([readings[r] for r in sorted(readings)], dtype=float)
        as_array("readings speeds", rpm, lo=0.0, lo_open=True, unit="rev/min")
        as_array("readings dial", dial, lo=0.0, lo_open=True, unit="deg")
        if np.any(np.diff(dial) < 0):
            raise ValueError("dial readings must not fall as the speed rises")
        gamma = rpm * FANN_SHEAR_RATE
        tau = dial * FANN_STRESS
        if 3.0 in readings and 6.0 in readings:
            tau0 = min(max(2.0 * readings[3.0] - readings[6.0], 0.0), readings[3.0])
            tau0 *= FANN_STRESS
        else:
            tau0 = 0.9 * tau[0]
        tau0 = min(tau0, 0.99 * tau[0])
        x = np.log(gamma)
        y = np.log(np.maximum(tau - tau0, 1e-6 * tau))
        n0, logk0 = np.polyfit(x, y, 1)
        n0 = float(np.clip(n0, 0.05, 1.5))

        def resid(p):
            t0, lk, n = p
            return (t0 + np.exp(lk) * gamma**n) / tau - 1.0

        fit = least_squares(
            resid,
            [tau0, logk0, n0],
            bounds=([0.0, -20.0, 0.05], [tau[0], 10.0, 1.5]),
            xtol=1e-12,
            ftol=1e-12,
        )
        t0, lk, n = fit.x
        return cls(float(t0), float(np.exp(lk)), float(n))

    def stress(self, shear_rate):
        """Shear stress [Pa] at shear rates [1/s]."""
        g = as_array("shear_rate", shear_rate, lo=0.0, unit="1/s", ndim=None)
        return self.yield_stress + self.consistency_index * g**self.flow_index
