"""Drilling automation (seed 7): autodriller, extremum-seeking optimiser, dysfunction mitigation.

Everything here drives the simulator through ``step(setpoints)`` and sees only its
:class:`~drillsim.engine.simulator.Measurements`, like any outside controller.
"""

from drillsim.automation.autodriller import LIMITERS, Autodriller, RateLimiter, TopDrivePLC
from drillsim.automation.driller import AutoDriller
from drillsim.automation.esc import ExtremumSeeker
from drillsim.automation.mitigation import KINDS, Action, MitigationManager, Protocol
from drillsim.automation.window import OperatingWindow, predicted_rpm_floor

__all__ = [
    "KINDS",
    "LIMITERS",
    "Action",
    "AutoDriller",
    "Autodriller",
    "ExtremumSeeker",
    "MitigationManager",
    "OperatingWindow",
    "Protocol",
    "RateLimiter",
    "TopDrivePLC",
    "predicted_rpm_floor",
]
