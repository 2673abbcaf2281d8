"""The roadmap driller: the scenario's parameters by depth, steered by the directional driller.

It sees only :class:`~drillsim.interface.Measurements` -- exactly what an outside controller
sees -- and answers with :class:`~drillsim.interface.Setpoints`: the roadmap's WOB, RPM, flow
and ROP limit for the hole depth, and the toolface and steering ratio of the
:class:`~drillsim.automation.steering.DirectionalDriller`.
"""

from __future__ import annotations

from drillsim.automation.steering import DirectionalDriller
from drillsim.interface import Measurements, Setpoints
from drillsim.scenario import Scenario, Well, assemble
from drillsim.scenario.schema import DrillerLimits, RoadmapStep

__all__ = ["DEFAULT_ROP_MAX", "LIMIT_FIELDS", "RoadmapDriller", "limited"]

#: ROP limit where the roadmap sets none [m/s] (180 m/h).
DEFAULT_ROP_MAX = 0.05
#: The driller's limits (:class:`~drillsim.scenario.schema.DrillerLimits`) and their units.
LIMIT_FIELDS = {
    "wob_max": "N",
    "rpm_max": "rev/min",
    "rop_max": "m/s",
    "torque_max": "N.m",
    "dp_max": "Pa",
}


def limited(road: RoadmapStep, limits: DrillerLimits) -> RoadmapStep:
    """The roadmap step under the driller's limits: each limit the lower of the two, and the
    nominal pair and the search window's lower bounds brought under a lowered maximum.

    Parameters
    ----------
    road : RoadmapStep
        The roadmap in force (SI).
    limits : DrillerLimits
        The driller's (SI); a field left None keeps the roadmap's.

    Examples
    --------
    >>> from drillsim.scenario.schema import DrillerLimits, RoadmapStep
    >>> road = RoadmapStep(from_md=0.0, wob=100e3, rpm=120.0, flow_rate=0.03)
    >>> limited(road, DrillerLimits(wob_max=80e3)).wob
    80000.0
    """
    update = {}
    for name in LIMIT_FIELDS:
        lim = getattr(limits, name)
        if lim is None:
            continue
        own = getattr(road, name)
        update[name] = lim if own is None else min(own, lim)
    for q in ("wob", "rpm"):
        hi = update.get(f"{q}_max")
        if hi is None:
            continue
        update[q] = min(getattr(road, q), hi)
        lo = getattr(road, f"{q}_min")
        if lo is not None and lo >= hi:
            update[f"{q}_min"] = 0.5 * hi
    return road.model_copy(update=update) if update else road


class _Limited:
    """The roadmap in force at a depth under the driller's limits, made once per change."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.limits = DrillerLimits()
        self._cache: tuple = (None, None, None)

    def at(self, md: float) -> RoadmapStep:
        road = self.scenario.roadmap_at(md)
        if self._cache[0] is road and self._cache[1] is self.limits:
            return self._cache[2]
        out = limited(road, self.limits)
        self._cache = (road, self.limits, out)
        return out

    def set(self, **values) -> DrillerLimits:
        """Validated like a scenario field (numbers SI, or strings with a unit); the new limits.
        ``None`` lifts one."""
        merged = {**self.limits.model_dump(), **values}
        self.limits = DrillerLimits.model_validate(merged)
        return self.limits


class RoadmapDriller:
    """Fixed parameters by depth from the roadmap, steering by the directional driller.

    Parameters
    ----------
    scenario : Scenario
    lookahead : float, optional
        Pursuit look-ahead [m] (:class:`~drillsim.automation.steering.DirectionalDriller`).
    steering : {"auto", "pursuit", "pi", "areas"}
        The steering of the directional driller; ``auto`` (default) takes PI for an RSS and
        pursuit for a bent motor.
    well : Well, optional
        The scenario's well objects, when already built.
    """

    def __init__(
        self,
        scenario: Scenario,
        lookahead: float | None = None,
        steering: str = "auto",
        well: Well | None = None,
    ):
        self.scenario = scenario
        well = assemble(scenario) if well is None else well
        self.directional = DirectionalDriller(scenario, well, lookahead, steering)
        self.plan = well.plan
        self.events = self.directional.events
        self._road = _Limited(scenario)

    @property
    def limits(self) -> DrillerLimits:
        """The driller's limits in force (:meth:`set_limits`)."""
        return self._road.limits

    def set_limits(self, **limits) -> DrillerLimits:
        """Set the driller's limits (:class:`~drillsim.scenario.schema.DrillerLimits`:
        ``wob_max`` [N], ``rpm_max`` [rev/min], ``rop_max`` [m/s], ``torque_max`` [N.m],
        ``dp_max`` [Pa], or strings with a unit) from the next step on; the limits now.
        Raises pydantic's ``ValidationError`` naming the field, value and range."""
        return self._road.set(**limits)

    def roadmap_at(self, md: float) -> RoadmapStep:
        """The roadmap step at ``md`` [m] under the driller's limits."""
        return self._road.at(md)

    @property
    def steering(self) -> str:
        """The steering mode in use (``"pursuit"``, ``"pi"`` or ``"areas"``)."""
        return self.directional.steering

    @property
    def active_plan(self):
        """The plan as last re-planned from the bit."""
        return self.directional.active_plan

    def project_to_bit(self, m: Measurements):
        """Bit position (north, east, tvd) [m] and direction projected from the last survey."""
        return self.directional.project_to_bit(m)

    def reset(self, first: Measurements | None = None) -> None:
        """Start a new well: forget the surveys."""
        self.directional.reset()
        self.events = self.directional.events

    def step(self, m: Measurements) -> Setpoints:
        """The next setpoints for these readings."""
        tf, ratio = self.directional.command(m)
        road = self._road.at(m.hole_depth)
        rop_max = road.rop_max if road.rop_max is not None else DEFAULT_ROP_MAX
        return Setpoints(
            wob=road.wob,
            rpm=road.rpm,
            flow_rate=road.flow_rate,
            rop_max=rop_max,
            toolface=tf,
            steering_ratio=ratio,
            on_bottom=True,
        )
