"""The protocols that mitigate drilling dysfunctions, and their manager.

Detection is :mod:`drillsim.automation.detection`; this module holds what is done about it.

Seed 3.3, 7.2 and 7.7: when an indicator crosses its threshold the optimiser stops, the kind
of dysfunction is identified, and a predetermined sequence of parameter changes -- the ones a
driller would make -- is run. Once the indicator has stayed clear for a dwell time, the
optimiser takes over again. Every detection logs an event with its evidence and raises an
alarm with a severity (1 information, 2 warning, 3 critical).

Detection uses what the sensors show, never the simulator's truth:

============  ==============================================  =================================
dysfunction   indicator                                       protocol
============  ==============================================  =================================
stick-slip    SSS of the MWD bit speed over 20 s,             RPM +15 % and WOB -10 %; soft
              ``(max - min) / (2 mean surface RPM)``          torque on; WOB -20 % and RPM to
                                                              its upper limit
buckling      surface WOB over ``margin`` x the helical       WOB to 80 % of the limit
              buckling WOB of the surveyed hole
MSE rise      the MSE/DS/DOC classifier                       formation change: restart the
              (:class:`~drillsim.diagnosis.DysfunctionClassifier`)  optimiser (from the best
              on surface WOB, RPM, torque on bit (surface     setpoints known for the rock);
              less off-bottom torque) and ROP                 wear/balling: flow +10 %, WOB
                                                              -10 %, then pick up and spin;
                                                              vibration: RPM +15 %, WOB -10 %
motor stall   motor dP (SPP on bottom less off bottom) over   stop the block and WOB -25 %;
              ``margin`` x stall dP                           pick up off bottom; back to
                                                              drilling with the dP limit at
                                                              80 % of the dP that alarmed
top-drive     surface RPM under 20 % of the setpoint with     the torque limiter a tenth
stall         the torque read at 90 % of the drive's          lower (the driller's); stop the
              rating at that speed, 3 readings running        block and WOB -25 %; pick up off
                                                              bottom (the string turns free);
                                                              back to drilling with the WOB
                                                              under 90 % of the WOB that
                                                              stalled it
============  ==============================================  =================================
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

__all__ = [
    "KINDS",
    "Action",
    "MitigationManager",
    "Protocol",
    "default_protocols",
]

#: Codes of the ``mitigation`` channel.
KINDS = {0: "none", 1: "stick_slip", 2: "buckling", 3: "mse", 4: "motor_stall", 5: "torque_stall"}
_CODE = {v: k for k, v in KINDS.items()}


@dataclass(frozen=True)
class Action:
    """One step of a protocol: parameter changes, held for ``hold`` seconds.

    ``wob_factor`` and ``rpm_factor`` scale the setpoints of the moment the protocol started;
    ``rpm_to_max`` takes RPM to the window's upper limit; ``wob_to_limit`` sets WOB to that
    fraction of the buckling limit; ``flow_factor`` scales the roadmap flow; ``soft_torque``
    switches the top drive's mitigation on; ``off_bottom`` picks the bit up; ``stop_block``
    stops the block (the bit drills off).
    """

    text: str
    hold: float
    wob_factor: float = 1.0
    rpm_factor: float = 1.0
    rpm_to_max: bool = False
    wob_to_limit: float | None = None
    flow_factor: float = 1.0
    soft_torque: bool | None = None
    off_bottom: bool = False
    stop_block: bool = False


@dataclass(frozen=True)
class Protocol:
    """A named sequence of actions for one dysfunction; the last action is kept until clear."""

    kind: str
    actions: tuple[Action, ...]
    severity: int = 2


def default_protocols() -> dict[str, Protocol]:
    """The protocols of the table above, keyed by dysfunction (``mse`` by classifier verdict)."""
    return {
        "stick_slip": Protocol(
            "stick_slip",
            (
                Action("raise RPM 15 %, lower WOB 10 %", 90.0, wob_factor=0.9, rpm_factor=1.15),
                Action("soft torque on", 90.0, wob_factor=0.9, rpm_factor=1.15, soft_torque=True),
                Action(
                    "lower WOB 20 %, RPM to its upper limit",
                    120.0,
                    wob_factor=0.8,
                    rpm_to_max=True,
                    soft_torque=True,
                ),
            ),
            severity=2,
        ),
        "buckling": Protocol(
            "buckling", (Action("WOB to 80 % of the buckling limit", 60.0, wob_to_limit=0.8),), 2
        ),
        "wear_or_balling": Protocol(
            "mse",
            (
                Action("flow +10 %, WOB -10 %", 120.0, wob_factor=0.9, flow_factor=1.1),
                Action("pick up and spin off bottom", 60.0, off_bottom=True, flow_factor=1.1),
                Action("back to bottom at WOB -10 %", 120.0, wob_factor=0.9, flow_factor=1.1),
            ),
            severity=2,
        ),
        "vibration": Protocol(
            "mse",
            (Action("raise RPM 15 %, lower WOB 10 %", 120.0, wob_factor=0.9, rpm_factor=1.15),),
            severity=2,
        ),
        "formation_change": Protocol(
            "mse", (Action("restart the optimiser for the new rock", 0.0),), severity=1
        ),
        "motor_stall": Protocol(
            "motor_stall",
            (
                Action("stop the block, WOB -25 %", 10.0, wob_factor=0.75, stop_block=True),
                Action("pick up off bottom", 30.0, wob_factor=0.75, off_bottom=True),
                Action("back to drilling at WOB -25 %", 60.0, wob_factor=0.75),
            ),
            severity=3,
        ),
        # the top drive stalled at its torque rating: the wound-up string is let go off
        # bottom (the driller's practice: stop, pick up, let the torque out, go back lighter)
        "torque_stall": Protocol(
            "torque_stall",
            (
                Action("stop the block, WOB -25 %", 10.0, wob_factor=0.75, stop_block=True),
                Action(
                    "pick up off bottom, the string turns free",
                    30.0,
                    wob_factor=0.75,
                    off_bottom=True,
                ),
                Action("back to drilling at WOB -25 %", 60.0, wob_factor=0.75),
            ),
            severity=3,
        ),
    }


@dataclass
class _Running:
    protocol: Protocol
    name: str
    start: float
    base_wob: float
    base_rpm: float
    step: int = 0
    step_start: float = 0.0
    clear_since: float | None = None
    evidence: dict = field(default_factory=dict)


class MitigationManager:
    """Runs one protocol at a time; tells the driller what to override.

    Parameters
    ----------
    dwell : float
        Time the indicator must stay clear before the optimiser resumes [s].
    """

    def __init__(self, dwell: float = 180.0, protocols: dict | None = None):
        self.dwell = float(dwell)
        self.protocols = protocols or default_protocols()
        self.running: _Running | None = None
        self.events: list = []
        self.count = 0
        self.alarm = 0
        self.alarm_text = ""
        self.history: list[dict] = []

    @property
    def active(self) -> bool:
        return self.running is not None

    @property
    def code(self) -> int:
        """The running protocol as a :data:`KINDS` code."""
        return _CODE[self.running.protocol.kind] if self.running else 0

    def start(self, name: str, t: float, wob: float, rpm: float, evidence: dict) -> None:
        """Start protocol ``name`` at time ``t`` from the setpoints ``wob`` [N], ``rpm``."""
        p = self.protocols[name]
        self.running = _Running(p, name, t, wob, rpm, 0, t, None, evidence)
        self.count += 1
        self.alarm = max(self.alarm, p.severity)
        self.alarm_text = f"{name}: {p.actions[0].text}"
        self.events.append(
            (
                t,
                "mitigation",
                json.dumps(
                    {
                        "dysfunction": name,
                        "protocol": [a.text for a in p.actions],
                        "severity": p.severity,
                        "evidence": _round(evidence),
                        "wob_setpoint_N": round(wob, 1),
                        "rpm_setpoint": round(rpm, 2),
                    }
                ),
            )
        )
        self.events.append((t, "alarm", f"severity {p.severity}: {name} detected"))

    @property
    def action(self) -> Action | None:
        return self.running.protocol.actions[self.running.step] if self.running else None

    def update(self, t: float, clear: bool) -> str | None:
        """Advance the running protocol; returns ``"recovered"`` when it ends, else None.

        ``clear``: the indicator is below its threshold now.
        """
        r = self.running
        if r is None:
            return None
        actions = r.protocol.actions
        if r.step < len(actions) - 1 and t - r.step_start >= actions[r.step].hold:
            r.step += 1
            r.step_start = t
            self.alarm_text = f"{r.name}: {actions[r.step].text}"
            self.events.append((t, "mitigation_step", f"{r.name}: {actions[r.step].text}"))
        last = r.step == len(actions) - 1 and t - r.step_start >= actions[r.step].hold
        if clear:
            if r.clear_since is None:
                r.clear_since = t
        else:
            r.clear_since = None
        if r.clear_since is not None and t - r.clear_since >= self.dwell and last:
            self.events.append(
                (t, "recovered", f"{r.name}: clear for {self.dwell:.0f} s, optimiser resumes")
            )
            self.history.append(
                {"dysfunction": r.name, "start": r.start, "end": t, "evidence": r.evidence}
            )
            self.running = None
            self.alarm = 0
            self.alarm_text = ""
            return "recovered"
        return None

    def abandon(self, t: float, why: str) -> None:
        """End the running protocol without recovery (e.g. a new formation)."""
        if self.running is not None:
            self.events.append((t, "mitigation_end", f"{self.running.name}: {why}"))
            self.running = None
            self.alarm = 0
            self.alarm_text = ""


def _round(d: dict) -> dict:
    return {k: round(v, 4) if isinstance(v, float) else v for k, v in d.items()}
