"""Well trajectory: minimum curvature surveys, interpolation on the arc, and planning (seed 2)."""

from drillsim.trajectory.planner import (
    PlanSection,
    Target,
    TieIn,
    UnreachableTargetError,
    WellPlan,
    plan_trajectory,
)
from drillsim.trajectory.survey import (
    Survey,
    dogleg,
    minimum_curvature,
    minimum_curvature_reference,
    tangent,
)

__all__ = [
    "PlanSection",
    "Survey",
    "Target",
    "TieIn",
    "UnreachableTargetError",
    "WellPlan",
    "dogleg",
    "minimum_curvature",
    "minimum_curvature_reference",
    "plan_trajectory",
    "tangent",
]
