"""The control contract between the simulated rig and whoever drives it.

Both sides import this module and nothing of each other: the plant
(:class:`drillsim.engine.Simulator`) takes :class:`Setpoints` and returns
:class:`Measurements`; a controller (the built-in drillers, an outside program over OPC UA, a
Gymnasium agent) implements :class:`Controller`. The run loop (:mod:`drillsim.runner`) joins
the two and records what passes between them in the channels of :data:`CHANNELS`, the one
table the log, the exports, the display and the rig interfaces all read.

Units are SI, except rotary speed in rev/min and angles in degrees.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from enum import IntEnum
from typing import Protocol, runtime_checkable

from drillsim import units

__all__ = [
    "CHANNELS",
    "CONTROLLER_CHANNELS",
    "RIG_STATES",
    "SLIDE_RATIO",
    "Channel",
    "Controller",
    "Measurements",
    "RigState",
    "SetpointError",
    "Setpoints",
    "channel",
]


class RigState(IntEnum):
    """What the rig is doing: the rig-state channel's codes.

    An ``IntEnum``, so a state compares equal to its code and is logged as a number.
    """

    ROTATING = 1
    SLIDING = 2
    OFF_BOTTOM = 3
    CONNECTION_PICK_UP = 4
    CONNECTION_PUMPS_OFF = 5
    CONNECTION_SLIPS = 6
    CONNECTION_PUMPS_ON = 7
    SURVEY = 8
    CONNECTION_TO_BOTTOM = 9
    FINISHED = 10

    @property
    def drilling(self) -> bool:
        """On bottom and making hole (rotating or sliding)."""
        return self in (RigState.ROTATING, RigState.SLIDING)

    @property
    def in_connection(self) -> bool:
        """The rig crew has the string (a connection or a survey)."""
        return RigState.CONNECTION_PICK_UP <= self <= RigState.CONNECTION_TO_BOTTOM


#: Rig-state codes and their names (lower case), as earlier versions exposed them.
RIG_STATES: dict[int, str] = {int(s): s.name.lower() for s in RigState}


class SetpointError(ValueError):
    """A setpoint that no rig could take: the message names the field, value, unit and range."""


#: A bent motor slides when its setpoints' steering ratio is at least this [-], and rotates
#: below it (a motor's ratio is 1 or 0; one in between is taken as the nearer of the two)
SLIDE_RATIO = 0.5

#: Allowed range of each numeric setpoint: (low, high, unit). The
#: ranges catch nonsense and slips of unit, not the rig's ratings: the equipment clips what
#: it cannot deliver and says so in ``Measurements.clipped``.
_RANGES: dict[str, tuple[float, float, str]] = {
    "wob": (0.0, 2.0e6, "N"),
    "rpm": (0.0, 1000.0, "rev/min"),
    "flow_rate": (0.0, 1.0, "m^3/s"),
    "rop_max": (0.0, 1.0, "m/s"),
    "toolface": (-360.0, 360.0, "deg"),
    "steering_ratio": (0.0, 1.0, "-"),
    "block_speed": (0.0, 10.0, "m/s"),
}
#: A likely slip of unit for a value above its range: (unit, kind) to suggest.
_SLIPS = {
    "flow_rate": ("L/min", "flow_rate"),
    "rop_max": ("m/h", "rop"),
}


@dataclass(frozen=True)
class Setpoints:
    """What a controller asks the rig for, checked where it enters.

    Attributes
    ----------
    wob : float
        Weight on bit [N], in [0, 2e6].
    rpm : float
        Top-drive speed [rev/min], in [0, 1000].
    flow_rate : float
        Pump rate [m^3/s], in [0, 1] (2,200 L/min is 0.0367 m^3/s).
    rop_max : float
        Largest rate of penetration the rig's WOB control may drill at [m/s], in [0, 1].
    toolface : float
        Steering toolface [deg], in [-360, 360]: from the high side, or from north below 5 deg
        inclination (magnetic toolface; :func:`drillsim.directional.toolface.toolface_frame`).
    steering_ratio : float
        RSS: fraction of the time the pads push at the toolface [-], in [0, 1]; bent motor: 1
        to slide at the toolface, 0 to rotate (:data:`SLIDE_RATIO` and over slides).
    on_bottom : bool
        Drill (True) or hold the bit off bottom (False).
    block_speed : float or None
        Lowering speed of the block [m/s], in [0, 10], for a controller that drives the
        drawworks itself (an autodriller): the WOB then follows from the string's axial
        compliance, ``dWOB/dt = K_ax (v_block - ROP)``; ``wob`` and ``rop_max`` are then
        ignored (the controller's own limiters hold them). ``None`` (default): the rig's own WOB
        control delivers ``wob`` with the string's drill-off lag, and ROP is clipped at
        ``rop_max``.
    soft_torque : bool
        Switch the top drive's soft-torque stick-slip mitigation on
        (:class:`drillsim.dynamics.SoftTorque`, impedance-matched to the drill pipe).

    Raises
    ------
    SetpointError
        A value that is not a finite number in its range (the message names the field, the
        value, the unit and the range, and a likely slip of unit).

    Examples
    --------
    >>> Setpoints(wob=100e3, rpm=140.0, flow_rate=0.036).flow_rate
    0.036
    >>> try:
    ...     Setpoints(flow_rate=2200.0)
    ... except SetpointError as err:
    ...     print(err)
    flow_rate: 2200 m^3/s is outside [0, 1] m^3/s (2200 L/min would be 0.03667 m^3/s)
    """

    wob: float = 0.0
    rpm: float = 0.0
    flow_rate: float = 0.0
    rop_max: float = 0.05
    toolface: float = 0.0
    steering_ratio: float = 0.0
    on_bottom: bool = True
    block_speed: float | None = None
    soft_torque: bool = False

    def __post_init__(self):
        # the fast path of every step: all numbers in range (a NaN fails every comparison)
        try:
            bs = self.block_speed
            if (
                0.0 <= self.wob <= 2.0e6
                and 0.0 <= self.rpm <= 1000.0
                and 0.0 <= self.flow_rate <= 1.0
                and 0.0 <= self.rop_max <= 1.0
                and -360.0 <= self.toolface <= 360.0
                and 0.0 <= self.steering_ratio <= 1.0
                and (bs is None or 0.0 <= bs <= 10.0)
                and type(self.on_bottom) is bool
                and type(self.soft_torque) is bool
                and bool not in (type(self.wob), type(self.rpm), type(self.flow_rate))
            ):
                return
        except TypeError:
            pass
        self._check()

    def _check(self) -> None:
        """Name the field that is wrong (the slow path)."""
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("on_bottom", "soft_torque"):
                if not isinstance(value, bool | int):
                    raise SetpointError(f"{f.name}: must be True or False, got {value!r}")
                continue
            if value is None and f.name == "block_speed":
                continue
            lo, hi, unit = _RANGES[f.name]
            if isinstance(value, bool) or not isinstance(value, int | float):
                try:
                    value = float(value)
                except (TypeError, ValueError):
                    raise SetpointError(
                        f"{f.name}: expected a number in {unit}, got {value!r}"
                    ) from None
            if not math.isfinite(value) or not lo <= value <= hi:
                u = "" if unit == "-" else f" {unit}"
                allowed = f"[{lo:g}, {hi:g}]{u}"
                if not math.isfinite(value):
                    raise SetpointError(f"{f.name}: {value!r} is not a number; allowed {allowed}")
                hint = ""
                slip = _SLIPS.get(f.name)
                if slip is not None and value > hi:
                    as_si = units.to_si(value, slip[0], slip[1])
                    if lo <= as_si <= hi:
                        hint = f" ({value:g} {slip[0]} would be {as_si:.4g}{u})"
                raise SetpointError(f"{f.name}: {value:g}{u} is outside {allowed}{hint}")

    def replace(self, **changes) -> Setpoints:
        """A copy with some fields changed (checked like a new one)."""
        return dataclasses.replace(self, **changes)


@dataclass
class Measurements:
    """What the rig's sensors and the MWD report at one time (readings, not truth).

    Attributes
    ----------
    time : float
        Simulated time since the start [s].
    rig_state : RigState
        What the rig is doing.
    hookload : float
        Deadline sensor, through the sheaves [N].
    surface_torque : float
        [N.m].
    surface_rpm : float
        [rev/min].
    spp : float
        Standpipe pressure [Pa].
    flow_in, flow_out : float
        [m^3/s].
    block_position : float
        Height of the block above the rig floor [m].
    bit_depth, hole_depth : float
        Measured depths [m].
    rop : float
        Rate of penetration [m/s].
    wob : float
        The surface estimate: off-bottom minus on-bottom hookload [N].
    mwd_depth : float
        Depth of the MWD sensor [m].
    mwd_inc, mwd_azi, mwd_toolface : float
        Downhole, delayed [deg]; NaN with the pumps off.
    mwd_bit_rpm : float
        Downhole speed [rev/min]; NaN with the pumps off.
    surveys : list
        New survey stations this step, ``(md [m], inc [deg], azi [deg], accepted)``.
    clipped : tuple of str
        What the equipment could not deliver this step (``"rpm"``, ``"wob"``, ``"flow"``,
        ``"rop"``, ``"torque"``).
    done : bool
        The run is over (TD, or the scenario's time limit).
    """

    time: float
    rig_state: RigState
    hookload: float
    surface_torque: float
    surface_rpm: float
    spp: float
    flow_in: float
    flow_out: float
    block_position: float
    bit_depth: float
    hole_depth: float
    rop: float
    wob: float
    mwd_depth: float
    mwd_inc: float
    mwd_azi: float
    mwd_toolface: float
    mwd_bit_rpm: float
    surveys: list = field(default_factory=list)
    clipped: tuple = ()
    done: bool = False


@runtime_checkable
class Controller(Protocol):
    """Whatever drives the rig: readings in, setpoints out, once a step.

    A controller may also expose, and the run loop records when present:

    - ``events``: a list of ``(time [s], kind, message)`` it appends to; the run loop empties
      it into the store after each step;
    - ``status``: a dict with the :data:`CONTROLLER_CHANNELS` it reports;
    - ``optimiser_results()``: best setpoints per formation, stored with the run.
    """

    def reset(self, first: Measurements | None = None) -> None:
        """Start a new well, given the rig's first readings."""

    def step(self, measurements: Measurements) -> Setpoints:
        """The next setpoints for these readings."""


@dataclass(frozen=True)
class Channel:
    """One recorded channel: declared once, read by the log, the exports and the interfaces.

    Attributes
    ----------
    name : str
        Log name (``hookload``); the log column is ``"name [unit]"``.
    unit : str
        SI unit as written in the log (``"N"``, ``"m3/s"``, ``"-"``).
    kind : str
        Kind of quantity of :mod:`drillsim.units` (converts it for display).
    description : str
        What it is, for people.
    source : {"reading", "truth", "controller"}
        A sensor reading (what a controller sees), the downhole truth, or the controller's own.
    export_name : str or None
        Column name in CSV/Parquet/LAS exports (``"Hookload"``); None: not exported.
    export_unit : str or None
        Display unit of the export (``"kN"``).
    wits_item : str or None
        WITS level 0 record and item (``"0108"``), where one is assigned.
    dwis : str or None
        D-WIS semantic term, where one is assigned.
    """

    name: str
    unit: str
    kind: str
    description: str
    source: str = "reading"
    export_name: str | None = None
    export_unit: str | None = None
    wits_item: str | None = None
    dwis: str | None = None

    @property
    def column(self) -> str:
        """The log column: ``"name [unit]"``."""
        return f"{self.name} [{self.unit}]"

    @property
    def export_column(self) -> str | None:
        """The export column: ``"Export Name [unit]"``, or None."""
        if self.export_name is None:
            return None
        return f"{self.export_name} [{self.export_unit}]"

    @property
    def export_factor(self) -> float:
        """SI value times this is the exported value."""
        if self.export_unit is None or self.export_unit == self.unit:
            return 1.0
        unit = _UNIT_SPELLING.get(self.export_unit, self.export_unit)
        return float(units.from_si(1.0, self.kind, unit))


#: Export units written for people, spelled for the units layer.
_UNIT_SPELLING = {"kN.m": "kN*m"}

_C = Channel
#: Logged channels, in log order: readings first, then the downhole truth, then the
#: controller's own.
CHANNELS: tuple[Channel, ...] = (
    _C("rig_state", "-", "dimensionless", "rig-state code (RigState)", "reading", "Rig State", "-"),
    _C("bit_depth", "m", "length", "bit measured depth", "reading", "Bit Depth", "m"),
    _C("hole_depth", "m", "length", "hole measured depth", "reading", "Hole Depth", "m"),
    _C(
        "block_position",
        "m",
        "length",
        "block height above the floor",
        "reading",
        "Block Position",
        "m",
    ),
    _C("hookload", "N", "force", "hookload from the deadline sensor", "reading", "Hookload", "kN"),
    _C("surface_torque", "N.m", "torque", "top-drive torque", "reading", "Surface Torque", "kN.m"),
    _C("surface_rpm", "rpm", "rotary_speed", "top-drive speed", "reading", "Surface RPM", "rpm"),
    _C("spp", "Pa", "pressure", "standpipe pressure", "reading", "SPP", "kPa"),
    _C("flow_in", "m3/s", "flow_rate", "pump flow in", "reading", "Flow In", "L/min"),
    _C("flow_out", "m3/s", "flow_rate", "flow out", "reading", "Flow Out", "L/min"),
    _C("rop", "m/s", "rop", "rate of penetration", "reading", "ROP", "m/h"),
    _C(
        "wob_surface",
        "N",
        "force",
        "surface WOB (off-bottom less on-bottom hookload)",
        "reading",
        "WOB",
        "kN",
    ),
    _C("mwd_inc", "deg", "angle", "MWD inclination", "reading", "MWD Inclination", "deg"),
    _C("mwd_azi", "deg", "angle", "MWD azimuth", "reading", "MWD Azimuth", "deg"),
    _C("mwd_toolface", "deg", "angle", "MWD toolface", "reading", "MWD Toolface", "deg"),
    _C(
        "mwd_bit_rpm", "rpm", "rotary_speed", "MWD downhole speed", "reading", "Downhole RPM", "rpm"
    ),
    _C("wob", "N", "force", "weight on bit (truth)", "truth", "Downhole WOB", "kN"),
    _C("tob", "N.m", "torque", "torque on bit (truth)", "truth", "Downhole Torque", "kN.m"),
    _C(
        "bit_rpm",
        "rpm",
        "rotary_speed",
        "bit speed with its stick-slip oscillation (truth)",
        "truth",
        "Bit RPM",
        "rpm",
    ),
    _C(
        "motor_dp",
        "Pa",
        "pressure",
        "motor differential pressure (truth)",
        "truth",
        "Motor dP",
        "kPa",
    ),
    _C(
        "ecd",
        "kg/m3",
        "density",
        "equivalent circulating density at the bit",
        "truth",
        "ECD",
        "kg/m3",
    ),
    _C("mse", "Pa", "stress", "Teale's MSE at the bit's mean speed (truth)", "truth", "MSE", "MPa"),
    _C(
        "sss",
        "-",
        "dimensionless",
        "stick-slip severity (truth)",
        "truth",
        "Stick-Slip Severity",
        "-",
    ),
    _C(
        "dull_grade",
        "-",
        "dimensionless",
        "IADC dull grade of the bit (truth)",
        "truth",
        "Bit Dull Grade",
        "-",
    ),
    _C("inc", "deg", "angle", "true inclination at the bit", "truth"),
    _C("azi", "deg", "angle", "true azimuth at the bit", "truth"),
    _C("tvd", "m", "length", "true vertical depth of the bit", "truth"),
    _C("north", "m", "length", "bit position north", "truth"),
    _C("east", "m", "length", "bit position east", "truth"),
    _C("toolface", "deg", "angle", "true toolface of the tool", "truth"),
    _C("steering_ratio", "-", "dimensionless", "steering ratio applied", "truth"),
    _C("max_wob", "N", "force", "helical-buckling WOB of the drilled hole", "truth"),
    _C(
        "clipped",
        "-",
        "dimensionless",
        "equipment limit flags: 1 rpm, 2 wob, 4 flow, 8 rop, 16 torque",
        "truth",
        "Equipment Limit Flags",
        "-",
    ),
    _C("wob_setpoint", "N", "force", "the controller's WOB setpoint", "controller"),
    _C("rpm_setpoint", "rpm", "rotary_speed", "the controller's RPM setpoint", "controller"),
    _C(
        "active_limiter",
        "-",
        "dimensionless",
        "autodriller limiter in control: 0 none, 1 wob, 2 rop, 3 torque, 4 dP",
        "controller",
    ),
    _C("alarm", "-", "dimensionless", "alarm severity (0-3)", "controller"),
    _C(
        "mitigation",
        "-",
        "dimensionless",
        "mitigation running: 0 none, 1 stick-slip, 2 buckling, 3 MSE, 4 motor stall, "
        "5 top-drive stall",
        "controller",
    ),
    _C("soft_torque", "-", "dimensionless", "soft torque on (1) or off (0)", "controller"),
    _C("esc_objective", "-", "dimensionless", "the optimiser's objective", "controller"),
)
del _C

#: Channels a controller reports in its ``status`` (zero for one that has none).
CONTROLLER_CHANNELS: tuple[str, ...] = tuple(c.name for c in CHANNELS if c.source == "controller")

_BY_NAME = {c.name: c for c in CHANNELS}


def channel(name: str) -> Channel:
    """The channel called ``name``."""
    try:
        return _BY_NAME[name]
    except KeyError:
        raise KeyError(f"no channel {name!r}; channels: {', '.join(_BY_NAME)}") from None
