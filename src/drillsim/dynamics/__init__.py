"""Torsional drill-string dynamics and stick-slip (seed 3.3)."""

from drillsim.dynamics.laws import (
    BitRockFriction,
    ConstantSpeed,
    CoulombFriction,
    FreeEnd,
    PISpeedControl,
    SmoothStribeckFriction,
    SoftTorque,
    StribeckFriction,
)
from drillsim.dynamics.stick_slip import (
    DEFAULT_THRESHOLD,
    SSSMap,
    point_severity,
    severity_grid,
    sss_map,
    stick_slip_severity,
    stick_slip_spectral_energy,
    stribeck_critical_rpm,
)
from drillsim.dynamics.string_model import TorsionalModel, lumped_model, two_dof_model
from drillsim.dynamics.torsional import (
    TorsionalResult,
    natural_frequencies,
    simulate_torsional,
    stable_time_step,
)

__all__ = [
    "DEFAULT_THRESHOLD",
    "BitRockFriction",
    "ConstantSpeed",
    "CoulombFriction",
    "FreeEnd",
    "PISpeedControl",
    "SSSMap",
    "SmoothStribeckFriction",
    "SoftTorque",
    "StribeckFriction",
    "TorsionalModel",
    "TorsionalResult",
    "lumped_model",
    "natural_frequencies",
    "point_severity",
    "severity_grid",
    "simulate_torsional",
    "sss_map",
    "stable_time_step",
    "stick_slip_severity",
    "stick_slip_spectral_energy",
    "stribeck_critical_rpm",
    "two_dof_model",
]
