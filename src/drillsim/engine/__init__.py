"""The simulator engine: scenario -> equipment, string, hydraulics, bit, hole -> sensors."""

from drillsim.engine.driller import RoadmapDriller
from drillsim.engine.equipment import Drawworks, MudPumps, TopDrive, stopping_distance
from drillsim.engine.run import CHANNELS, RunResult, run_scenario
from drillsim.engine.simulator import RIG_STATES, STAGES, Measurements, Setpoints, Simulator

__all__ = [
    "CHANNELS",
    "RIG_STATES",
    "STAGES",
    "Drawworks",
    "Measurements",
    "MudPumps",
    "RoadmapDriller",
    "RunResult",
    "Setpoints",
    "Simulator",
    "TopDrive",
    "run_scenario",
    "stopping_distance",
]
