"""Drill-string mechanics: torque & drag (seed 3.1), buckling (seed 3.2), hoisting lines."""

from drillsim.mechanics.buckling import (
    HELICAL_COEFFICIENT,
    SINUSOIDAL_COEFFICIENT,
    helical_buckling_load,
    sinusoidal_buckling_load,
    vertical_buckling_loads,
)
from drillsim.mechanics.sheaves import (
    deadline_hookload,
    fast_line_tension,
    hoisting_efficiency,
    hook_load_from_deadline,
)
from drillsim.mechanics.strength import GRADES, tensile_yield, torsional_yield
from drillsim.mechanics.string_loads import (
    FULL_GAUGE_CLEARANCE,
    BucklingResult,
    CalibrationResult,
    FrictionTrials,
    StringGeometry,
    StringModel,
    vertical_survey,
)
from drillsim.mechanics.torque_drag import (
    MODES,
    TorqueDragResult,
    torque_drag,
    torque_drag_modes,
)

__all__ = [
    "FULL_GAUGE_CLEARANCE",
    "GRADES",
    "HELICAL_COEFFICIENT",
    "MODES",
    "SINUSOIDAL_COEFFICIENT",
    "BucklingResult",
    "CalibrationResult",
    "FrictionTrials",
    "StringGeometry",
    "StringModel",
    "TorqueDragResult",
    "deadline_hookload",
    "fast_line_tension",
    "helical_buckling_load",
    "hoisting_efficiency",
    "hook_load_from_deadline",
    "sinusoidal_buckling_load",
    "tensile_yield",
    "torque_drag",
    "torque_drag_modes",
    "torsional_yield",
    "vertical_buckling_loads",
    "vertical_survey",
]
