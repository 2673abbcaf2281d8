"""Dysfunction detection from the rig's readings (seed 3.3, 7.2, 7.7).

What the automated driller watches, apart from what it does about it
(:mod:`drillsim.automation.mitigation`). Detection uses what the sensors show, never the
simulator's truth:

- **stick-slip**: the SSS of the MWD bit speed over 20 s, ``(max - min) / (2 mean surface
  RPM)``, over its threshold, counted once the rotary has turned for the MWD's delay;
- **buckling**: the surface WOB over ``buckling_margin`` times the helical-buckling WOB of the
  surveyed hole, five readings in a row (not the hookload's noise), rotating only (sliding,
  the surface WOB is mostly wall drag);
- **motor stall**: the motor dP (SPP on bottom less off bottom) over ``stall_margin`` times
  the stall dP;
- **MSE rise**: the MSE/DS/DOC classifier (:class:`~drillsim.diagnosis.DysfunctionClassifier`)
  on surface WOB, RPM, torque on bit (surface less off-bottom torque) and ROP, every 10 s of
  settled rotary drilling: a formation change, wear or balling, or vibration.

When several show at once the most severe is named first: a stall, buckling, stick-slip, then
what the classifier says.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from drillsim.diagnosis import DysfunctionClassifier
from drillsim.indicators import mse_unchecked
from drillsim.interface import Measurements, RigState

__all__ = ["DysfunctionDetector", "Findings", "StickSlipMonitor"]

#: Consecutive readings over the buckling limit that make a detection (not the noise).
BUCKLING_READINGS = 5
#: A prognosed formation top crossed this recently [s]: a change of the indicators is the new
#: rock, and its baseline.
FRESH_FORMATION = 600.0
#: How often the classifier is fed while drilling [s].
CLASSIFY_EVERY = 10.0
#: A top-drive stall: asked for more than this RPM [rev/min] ...
TORQUE_STALL_RPM = 5.0
#: ... the string reads under this share of it (a stalled drive reads zero and its noise) ...
TORQUE_STALL_SPEED = 0.2
#: ... with the torque read over this share of the drive's rating at that speed (the stalled
#: drive holds its limit; the torque sensor's noise is a few per cent of it) ...
TORQUE_STALL_SHARE = 0.9
#: ... for this many readings running.
TORQUE_STALL_READINGS = 3


class StickSlipMonitor:
    """SSS from the MWD bit speed over a moving window of readings.

    ``SSS = (max - min) / (2 mean surface RPM)`` over the last ``window`` seconds, of the
    readings taken once the rotary has turned for the MWD's ``delay``: the bit speed the MWD
    sends is that old, so until then it still shows the bit before the rotary turned (the
    motor's speed alone after a slide, a standing bit after a connection). A window across
    that step would read it as an oscillation: on the bent-motor well, (139 - 63) / (2 x 75)
    = 0.51 at every change from sliding to rotating, over the 0.5 threshold, where the bit
    speed's own SSS is 0.02-0.04.

    Parameters
    ----------
    window : float
        [s].
    dt : float
        Between readings [s].
    delay : float
        The MWD's transmission delay [s] (``sensors.mwd_delay``); 0 counts every reading.
    """

    def __init__(self, window: float = 20.0, dt: float = 1.0, delay: float = 0.0):
        self._bit = deque(maxlen=max(round(window / dt), 3))
        self._surf = deque(maxlen=self._bit.maxlen)
        self._skip = max(round(delay / dt), 0)  # readings left out after the rotary starts
        self._turning = 0  # readings since it started
        self.value = 0.0

    @property
    def samples(self) -> int:
        """Readings in the window now."""
        return len(self._bit)

    def reset(self) -> None:
        """Empty the window."""
        self._bit.clear()
        self._surf.clear()
        self._turning = 0
        self.value = 0.0

    def update(self, bit_rpm: float, surface_rpm: float) -> float:
        """Take one reading of the bit and surface speeds [rev/min]; the SSS [-]."""
        if not (math.isfinite(bit_rpm) and surface_rpm > 1.0):
            self.reset()
            return 0.0
        if self._turning < self._skip:  # the MWD still sends the bit before the rotary turned
            self._turning += 1
            return 0.0
        self._bit.append(bit_rpm)
        self._surf.append(surface_rpm)
        if len(self._bit) < self._bit.maxlen:
            self.value = 0.0
        else:
            # the mean surface speed: an exactly rounded sum (fsum), not an array per reading
            mean = math.fsum(self._surf) / len(self._surf)
            self.value = (max(self._bit) - min(self._bit)) / (2.0 * mean)
        return self.value


@dataclass
class Findings:
    """What the indicators show at one reading.

    ``sss`` [-]; ``stick_slip``, ``buckling``, ``stall`` (the motor's), ``torque_stall`` (the
    top drive's): over their thresholds; ``verdict``:
    the classifier's class (``"normal"`` while it cannot judge). Which dysfunction to
    mitigate first is :meth:`DysfunctionDetector.candidate`'s.
    """

    sss: float = 0.0
    stick_slip: bool = False
    buckling: bool = False
    stall: bool = False
    torque_stall: bool = False
    verdict: str = "normal"


class DysfunctionDetector:
    """Watches the readings for stick-slip, buckling, a motor stall and an MSE rise.

    Parameters
    ----------
    config : AutomationSpec
        The scenario's ``controller.automation`` (thresholds and margins).
    bit_diameter : float
        [m].
    stall_dp : float or None
        The motor's stall differential pressure [Pa]; None without a motor.
    mwd_delay : float
        The MWD's transmission delay [s] (``sensors.mwd_delay``): the stick-slip monitor
        leaves out the bit speeds it sends that long after the rotary starts
        (:class:`StickSlipMonitor`).
    """

    def __init__(self, config, bit_diameter: float, stall_dp: float | None, mwd_delay: float = 0.0):
        self.config = config
        self.bit_diameter = bit_diameter
        self.stall_dp = stall_dp
        self.mwd_delay = mwd_delay
        self.reset()

    def reset(self) -> None:
        """Forget everything seen."""
        self.sss_monitor = StickSlipMonitor(delay=self.mwd_delay)
        # fed every 10 s of drilling: a 5-min window against a 10-min baseline, 1 min dwell
        self.classifier = DysfunctionClassifier(self.bit_diameter, window=30, baseline=60, dwell=6)
        self._classified = -math.inf
        self._mse_hist: deque = deque(maxlen=2000)
        self._buckling_count = 0
        self._torque_stall_count = 0
        self._last_verdict = "normal"

    def update(
        self,
        m: Measurements,
        tob: float | None,
        bit_rpm: float,
        dp: float | None,
        *,
        settled: bool,
        max_wob: float,
        wob_setpoint: float,
        protocol_running: bool,
        fresh_formation: bool,
        rpm_setpoint: float = 0.0,
        torque_limit: float = math.inf,
    ) -> Findings:
        """Read the indicators.

        Parameters
        ----------
        m : Measurements
        tob : float or None
            Torque on bit estimated from the surface torque [N.m].
        bit_rpm : float
            Surface plus the motor's no-load speed [rev/min].
        dp : float or None
            Motor differential pressure read [Pa].
        settled : bool
            Drilling long enough for the readings to mean something.
        max_wob : float
            Helical-buckling WOB of the surveyed hole [N].
        wob_setpoint : float
            [N].
        protocol_running : bool
            A protocol is running (the classifier is not fed meanwhile).
        fresh_formation : bool
            A prognosed formation top was crossed within the last 10 minutes.
        rpm_setpoint : float
            The RPM asked of the top drive [rev/min].
        torque_limit : float
            The top drive's continuous torque at that speed [N.m] (its torque-speed
            envelope); a stall is the string standing with the torque read at 90 % of it.
        """
        c = self.config
        rotating = m.rig_state == RigState.ROTATING
        sss = self.sss_monitor.update(m.mwd_bit_rpm, m.surface_rpm) if rotating else 0.0
        if not rotating:
            self.sss_monitor.reset()
        f = Findings(sss=sss)
        f.stick_slip = sss > c.sss_threshold
        over = max_wob < math.inf and m.wob > c.buckling_margin * max_wob
        self._buckling_count = self._buckling_count + 1 if (over and rotating) else 0
        f.buckling = self._buckling_count >= BUCKLING_READINGS
        if self.stall_dp is not None and dp is not None:
            f.stall = dp > c.stall_margin * self.stall_dp
        # the top drive stands at its rating: asked to turn, the string reads almost no speed
        # and the torque read is at the drive's limit (three readings: not a noisy one)
        standing = (
            rpm_setpoint > TORQUE_STALL_RPM
            and m.surface_rpm < TORQUE_STALL_SPEED * rpm_setpoint
            and m.surface_torque > TORQUE_STALL_SHARE * torque_limit
        )
        self._torque_stall_count = self._torque_stall_count + 1 if standing else 0
        f.torque_stall = self._torque_stall_count >= TORQUE_STALL_READINGS
        if (
            settled
            and rotating
            and tob is not None
            and not protocol_running
            and m.wob > 0.3 * max(wob_setpoint, 1.0)
            and m.rop > 0
        ):
            if m.time - self._classified >= CLASSIFY_EVERY:
                self._classified = m.time
                self.classifier.update(m.wob, bit_rpm, tob, m.rop)
                self._mse_hist.append(
                    (
                        m.hole_depth,
                        mse_unchecked(m.wob, bit_rpm, tob, m.rop, self.bit_diameter),
                    )
                )
            f.verdict = self.classifier.label
            if f.verdict == "wear_or_balling" and self._abrupt():
                # wear builds over hundreds of metres, balling over tens; an MSE that was
                # at its baseline 8-20 m ago and is 15 % up now met a new rock
                f.verdict = "formation_harder"
            if fresh_formation:
                # a prognosed formation top was just crossed: a change of the indicators
                # is the new rock, whatever the class says -- and the rock's new baseline
                f.verdict = "normal"
        return f

    def candidate(self, f: Findings, m: Measurements, dp: float | None, max_wob: float):
        """The dysfunction to mitigate first and its evidence, or None (no protocol running).

        A formation change is named once, when the classifier leaves ``normal``.
        """
        name, evidence = None, {}
        if f.torque_stall:
            name = "torque_stall"
            evidence = {"surface_torque_Nm": m.surface_torque, "surface_rpm": m.surface_rpm}
        elif f.stall:
            name, evidence = "motor_stall", {"motor_dp_Pa": dp}
        elif f.buckling:
            name, evidence = "buckling", {"wob_N": m.wob, "buckling_wob_N": max_wob}
        elif f.stick_slip:
            name, evidence = "stick_slip", {"sss": f.sss, "surface_rpm": m.surface_rpm}
        elif f.verdict in ("wear_or_balling", "vibration"):
            name = f.verdict
            evidence = {"verdict": f.verdict, **self.classifier.last.evidence}
        elif (
            f.verdict in ("formation_harder", "formation_softer") and self._last_verdict == "normal"
        ):
            name = "formation_change"
            evidence = {"verdict": f.verdict, **self.classifier.last.evidence}
        self._last_verdict = f.verdict
        return None if name is None else (name, evidence)

    def is_clear(
        self, kind: str, m: Measurements, f: Findings, dp: float | None, max_wob: float
    ) -> bool:
        """Whether the indicator of a running protocol ``kind`` is clear."""
        c = self.config
        if kind == "stick_slip":
            return (
                m.rig_state == RigState.ROTATING
                and f.sss < 0.8 * c.sss_threshold
                and self.sss_monitor.samples >= 10
            )
        if kind == "buckling":
            return m.wob < 0.85 * max_wob
        if kind == "motor_stall":
            return dp is None or dp < 0.7 * self.stall_dp
        if kind == "torque_stall":
            return self._torque_stall_count == 0
        return self.classifier.label not in ("wear_or_balling", "vibration")

    def _abrupt(self) -> bool:
        """Was MSE still at the classifier's baseline 8 to 20 m behind the bit?"""
        ev = self.classifier.last.evidence
        if not self._mse_hist or "mse_base" not in ev:
            return False
        md = self._mse_hist[-1][0]
        back = [e for d, e in self._mse_hist if md - 20.0 <= d <= md - 8.0]
        if len(back) < 3:
            return False
        return abs(float(np.median(back)) / ev["mse_base"] - 1.0) < 0.5 * (
            self.classifier.change_threshold
        )
