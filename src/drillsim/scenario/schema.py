"""The scenario schema (version 1): everything a run needs, validated with its units.

Quantities are given in SI or as strings with a unit (``"8.5 in"``, ``"1.25 sg"``,
``"12 ppg"``, ``"2200 L/min"``); they are stored in SI. Every error names its path, the value
and the allowed range: ``drill_string.components[3].id: must be smaller than od ...``.
"""

from __future__ import annotations

import itertools
import math
import unicodedata
from typing import Annotated, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationInfo,
    WithJsonSchema,
    create_model,
    field_validator,
    model_validator,
)

from drillsim import units
from drillsim.drillstring import STEEL, Component
from drillsim.dynamics.laws import MAX_BIT_FRICTION
from drillsim.hydraulics.circulation import MAX_FLOW_RATE, MAX_NOZZLE_DIAMETER

SCHEMA_VERSION = 1


def _quantity(kind: str, description: str):
    def parse(v):
        if isinstance(v, bool):
            raise ValueError(f"expected a {kind} (number or string with a unit), got {v!r}")
        try:
            return units.parse_quantity(v, kind)
        except units.UnitError as exc:
            raise ValueError(str(exc)) from None

    unit = units.KINDS[kind].replace("**", "^").replace("*", ".").replace("_per_", "/")
    return Annotated[
        float,
        BeforeValidator(parse),
        WithJsonSchema(
            {
                "anyOf": [{"type": "number"}, {"type": "string"}],
                "description": f"{description} [{unit}, or a string with a unit]",
            }
        ),
    ]


Length = _quantity("length", "length")
Diameter = _quantity("diameter", "diameter")
Density = _quantity("density", "density")
Force = _quantity("force", "force")
Torque = _quantity("torque", "torque")
Pressure = _quantity("pressure", "pressure")
Stress = _quantity("stress", "stress")
FlowRate = _quantity("flow_rate", "flow rate")
LinearWeight = _quantity("linear_weight", "weight per length")
Angle = _quantity("angle", "angle")
Speed = _quantity("velocity", "speed")
Rop = _quantity("rop", "rate of penetration")
RotarySpeed = _quantity("rotary_speed", "rotary speed")
Dls = _quantity("dls", "dogleg severity")
Time = _quantity("time", "time")
Inertia = _quantity("mass_moment_of_inertia", "moment of inertia")
Power = _quantity("power", "power")
ForceRate = _quantity("force_rate", "rate of change of force")
RotaryAcceleration = _quantity("rotary_acceleration", "rate of change of rotary speed")
RevPerVolume = _quantity("rev_per_volume", "turns per volume pumped")


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


#: The deepest and farthest a well may reach [m] (the deepest wells drilled are about 12 km
#: MD): anything beyond is a slip of unit, refused.
MAX_DEPTH = 15_000.0
MAX_REACH = 20_000.0


class TieInSpec(_Model):
    md: Length = Field(0.0, ge=0.0, le=MAX_DEPTH)
    tvd: Length = Field(0.0, ge=-1000.0, le=MAX_DEPTH)
    north: Length = Field(0.0, ge=-MAX_REACH, le=MAX_REACH)
    east: Length = Field(0.0, ge=-MAX_REACH, le=MAX_REACH)
    inc: Angle = Field(0.0, ge=0.0, le=180.0)
    azi: Angle = Field(0.0, ge=0.0, lt=360.0)


def _one_line(name: str) -> str:
    bad = sorted({c for c in name if unicodedata.category(c) == "Cc"})
    if bad:
        # a name is a line of the LAS header, a WITSML element, a table's cell: a newline in
        # it made the LAS export a header line of its own ("WELL:2"), which readers reject
        raise ValueError(
            f"a name is one line of text, without control characters "
            f"({', '.join(repr(c) for c in bad)})"
        )
    return name


#: A name of the scenario's (the scenario, a target, a hole section, a formation, a
#: component): one line of text.
Name = Annotated[str, AfterValidator(_one_line)]


class TargetSpec(_Model):
    name: Name
    tvd: Length = Field(gt=0.0, le=MAX_DEPTH)
    north: Length = Field(ge=-MAX_REACH, le=MAX_REACH)
    east: Length = Field(ge=-MAX_REACH, le=MAX_REACH)
    radius: Length = Field(15.0, gt=0.0, le=500.0)


class WellSpec(_Model):
    tie_in: TieInSpec = TieInSpec()
    kickoff_md: Length = Field(
        0.0, ge=0.0, le=MAX_DEPTH, description="straight hole below the tie-in [m]"
    )
    targets: list[TargetSpec] = Field(min_length=1)
    dls_max: Dls = Field(3.0, gt=0.0, le=30.0)
    hold_after: Length = Field(30.0, ge=0.0, le=MAX_DEPTH)


class HoleSectionSpec(_Model):
    name: Name = ""
    top: Length = Field(ge=0.0, le=MAX_DEPTH)
    bottom: Length = Field(gt=0.0, le=MAX_DEPTH)
    diameter: Diameter = Field(gt=0.0, le=2.0)
    cased: bool
    friction: float = Field(0.25, ge=0.0, le=1.0)

    @model_validator(mode="after")
    def _order(self):
        if self.bottom <= self.top:
            raise ValueError(f"bottom ({self.bottom} m) must be deeper than top ({self.top} m)")
        return self


#: Founder ROP at 1 hp/in^2 of bit HSI by rock type [m/h], the default of
#: ``FormationSpec.cleaning_rop``: clays and shales ball first (they stick to the cutters and
#: fill the junk slots), brittle rocks clear freely. Relative values after the balling
#: tendencies of Dupriest (SPE 99186, 2006) and Bourgoyne et al. (1986, 5.4); absolute ones set
#: so the founder point of each built-in rock lies inside its roadmap window at its flow.
CLEANING_ROP = {
    "shale": 12.0,
    "claystone": 14.0,
    "marl": 15.0,
    "siltstone": 16.0,
    "tuff": 16.0,
    "chalk": 17.0,
    "limestone": 17.0,
    "sandstone": 17.0,
    "dolomite": 18.0,
    "other": 16.0,
}


#: The rock strengths a formation takes [Pa]: from the softest clays (0.1 MPa; a bare number is
#: pascals, and "12" for 12 MPa is refused) to the hardest igneous rock.
MIN_UCS, MAX_UCS = 0.1e6, 400e6


class FormationSpec(_Model):
    name: Name
    top_tvd: Length = Field(ge=0.0, le=MAX_DEPTH)
    rock: str = "sandstone"
    ucs: Stress = Field(ge=MIN_UCS, le=MAX_UCS)
    friction_angle: Angle = Field(30.0, ge=0.0, lt=60.0)
    pore_gradient: Density = Field(1030.0, ge=800.0, le=2600.0)
    fracture_gradient: Density = Field(1800.0, ge=800.0, le=3000.0)
    aggressiveness: float = Field(1.0, gt=0.0, le=5.0)
    abrasiveness: float = Field(1.0, ge=0.0, le=10.0)
    walk_rate: Dls = Field(0.0, ge=-5.0, le=5.0)
    static_friction_ratio: float = Field(
        1.6,
        ge=1.0,
        le=4.0,
        description="bit-rock friction at rest over the kinetic one [-]: the velocity "
        "weakening that drives stick-slip (docs/dynamics.md)",
    )
    cleaning_rop: Rop | None = Field(
        None,
        gt=0.0,
        le=0.1,
        description="the founder point: the ROP the bit's hydraulics clear at 1 hp/in^2 of "
        "HSI (drillsim.bit.dysfunction) [m/s]; default by rock type (CLEANING_ROP)",
    )
    whirl_rpm: RotarySpeed = Field(
        140.0,
        gt=0.0,
        le=1000.0,
        description="bit speed above which a bit not held in its cut whirls [rev/min]",
    )
    stick_slip_rop_loss: float = Field(
        0.3, ge=0.0, le=1.0, description="ROP lost in full stick-slip (SSS >= 1) [-]"
    )

    @model_validator(mode="after")
    def _cleaning_by_rock(self):
        if self.cleaning_rop is None:
            rate = CLEANING_ROP.get(self.rock.lower(), CLEANING_ROP["other"])
            object.__setattr__(self, "cleaning_rop", rate / 3600.0)
        return self

    @model_validator(mode="after")
    def _window(self):
        if self.fracture_gradient <= self.pore_gradient:
            raise ValueError(
                f"fracture_gradient ({self.fracture_gradient:.0f} kg/m3) must exceed "
                f"pore_gradient ({self.pore_gradient:.0f} kg/m3)"
            )
        return self


#: The least pressure rating of pumps and motors [Pa]: 0.1 MPa (15 psi), under a lab rig's
#: pumps; a bare number is pascals, and "5000" for 5,000 psi is refused.
MIN_PUMP_PRESSURE = 0.1e6

#: A component's weight in air per length over that of its steel section, tool joints
#: included [-]: aluminium drill pipe on steel tool joints weighs about 0.4 of it, a bit sub
#: 0.8, pipe and collars about 1, heavy-weight pipe and motors (a rotor inside the housing)
#: 1.1-1.3; the bounds leave room either side for tools not listed. A misread unit is off
#: by a factor of 9.8 (kg/m) or 14.6 (lbf/ft).
LINEAR_WEIGHT_RATIO = (0.3, 4.0)


def _steel_weight(c) -> float:
    """Weight in air per length of a component spec's steel section, tool joints included
    [N/m] (the assembled component's, without a linear weight)."""
    return Component(
        "bha",
        c.od,
        c.id,
        c.length,
        tool_joint_od=c.tool_joint_od,
        tool_joint_id=c.tool_joint_id,
        tool_joint_length=c.tool_joint_length,  # at most 5 m: shorter than a joint
    ).weight_in_air


def _weight_in_air(c) -> float:
    """A component spec's weight in air per length [N/m]: its linear weight, else its steel's."""
    return c.linear_weight if c.linear_weight is not None else _steel_weight(c)


class ComponentSpec(_Model):
    kind: Literal["bit", "bha", "motor", "rss", "mwd", "collar", "hwdp", "drill_pipe"]
    name: Name = ""
    od: Diameter = Field(gt=0.0, le=1.0)
    id: Diameter = Field(ge=0.0, le=1.0)
    length: Length = Field(gt=0.0, le=MAX_DEPTH)
    linear_weight: LinearWeight | None = Field(None, gt=0.0, le=1e5)
    tool_joint_od: Diameter | None = Field(None, gt=0.0, le=1.0)
    tool_joint_id: Diameter | None = Field(None, ge=0.0, le=1.0)
    tool_joint_length: Length = Field(0.0, ge=0.0, le=5.0)
    grade: Literal["E-75", "X-95", "G-105", "S-135"] | None = Field(
        None, description="API 5DP grade of a pipe (its minimum yield strength)"
    )
    yield_strength: Stress | None = Field(
        None, gt=0.0, le=3e9, description="minimum yield strength [Pa], if no grade is given"
    )
    tool_joint_makeup_torque: Torque | None = Field(
        None, gt=0.0, le=2e5, description="recommended make-up torque of the tool joint [N.m]"
    )

    @model_validator(mode="after")
    def _weight_of_the_section(self):
        # a weight far from the steel section's is a unit misread: "91" for 91 lbf/ft is
        # 91 N/m, a fifteenth of the collar's steel
        if self.linear_weight is None:
            return self
        steel = _steel_weight(self)
        lo, hi = LINEAR_WEIGHT_RATIO
        ratio = self.linear_weight / steel
        if not lo <= ratio <= hi:
            raise ValueError(
                f"linear_weight ({self.linear_weight:,.1f} N/m) is {ratio:.2g} times the weight "
                f"of the component's steel section ({steel:,.0f} N/m in air); a component "
                f"weighs {lo:g} to {hi:g} times that (steel pipe and collars about 1) -- a "
                f"bare number is N/m: write the unit, e.g. '22.6 lbf/ft'"
            )
        return self

    @field_validator("id")
    @classmethod
    def _id_below_od(cls, v, info: ValidationInfo):
        od = info.data.get("od")
        if od is not None and v >= od:
            raise ValueError(f"must be smaller than od ({od:.4f} m)")
        return v

    @field_validator("tool_joint_od")
    @classmethod
    def _tj_above_od(cls, v, info: ValidationInfo):
        od = info.data.get("od")
        if v is not None and od is not None and v < od:
            raise ValueError(f"must be at least od ({od:.4f} m)")
        return v

    @field_validator("tool_joint_id")
    @classmethod
    def _tj_id_below_tj_od(cls, v, info: ValidationInfo):
        tj_od = info.data.get("tool_joint_od")
        if v is not None and tj_od is not None and v >= tj_od:
            raise ValueError(f"must be smaller than tool_joint_od ({tj_od:.4f} m)")
        return v


class RssSpec(_Model):
    type: Literal["rss"] = "rss"
    pad_offset: Length = Field(0.012, gt=0.0, le=0.05, description="tool offset OS [m]")
    pad_to_bit: Length = Field(2.0, gt=0.0, le=10.0)
    toolface_lag: Time = Field(20.0, gt=0.0, le=600.0)
    pressure_drop: Pressure = Field(
        units.to_si(350.0, "psi", "pressure"),
        ge=0.0,
        le=20e6,
        description="pressure drop across the RSS while circulating [Pa] (350 psi)",
    )


class MotorSpec(_Model):
    type: Literal["bent_motor"] = "bent_motor"
    bend_angle: Angle = Field(1.5, gt=0.0, le=3.0)
    bit_to_bend: Length = Field(1.8, gt=0.0)
    bend_to_stabilizer: Length = Field(5.5, gt=0.0)
    # a motor's speed per flow, as its data sheet gives it ("0.16 rev/gal")
    rev_per_volume: RevPerVolume = Field(units.to_si(0.16, "rev/gal", "rev_per_volume"), gt=0.0)
    max_flow: FlowRate = Field(0.04, gt=0.0)
    max_dp: Pressure = Field(5.2e6, ge=MIN_PUMP_PRESSURE)
    max_torque: Torque = Field(10.8e3, gt=0.0)
    stall_dp: Pressure = Field(9.4e6, ge=MIN_PUMP_PRESSURE)
    wear_per_hour: float = Field(0.002, ge=0.0)
    toolface_lag: Time = Field(30.0, gt=0.0, le=600.0)

    @model_validator(mode="after")
    def _stall(self):
        if self.stall_dp <= self.max_dp:
            raise ValueError("stall_dp must exceed max_dp")
        return self


def _nozzle_size(d: float) -> float:
    if not 0.0 < d <= MAX_NOZZLE_DIAMETER:
        # a bare number is metres, as everywhere in the file; nozzles are sized in 32nds of
        # an inch, and a bare "14" meant 14/32 in
        raise ValueError(
            f"a nozzle is in (0, {MAX_NOZZLE_DIAMETER * 1e3:g} mm], got {d:g} m -- write its "
            f"size with the unit, e.g. '14/32 in'"
        )
    return d


Nozzle = Annotated[Diameter, AfterValidator(_nozzle_size)]


class BitSpec(_Model):
    diameter: Diameter = Field(gt=0.0, le=1.0)
    aggressiveness: float = Field(0.8, gt=0.0, le=5.0)
    efficiency: float = Field(0.35, gt=0.0, le=1.0)
    nozzles: list[Nozzle] = Field(min_length=1)
    wear_coefficient: float = Field(
        5e-4,
        ge=0.0,
        le=0.1,
        description="dull grade per metre drilled at abrasiveness 1 and UCS 100 MPa [1/m] "
        "(a grade in 2 km of such rock)",
    )
    wear_exponent: float = Field(1.0, gt=0.0)
    wear_flat_area: float = Field(
        0.03,
        ge=0.0,
        le=0.5,
        description="fraction of the bit's face a grade-8 cutting structure presses flat [-]",
    )
    contact_friction: float = Field(
        0.5,
        ge=0.0,
        le=1.0,
        description="friction of wear flats and balled contact over the cutters' [-]",
    )
    stable_depth_of_cut: Length = Field(
        2e-3, gt=0.0, le=0.05, description="depth of cut that holds the bit against whirl [m]"
    )
    whirl_rop_loss: float = Field(0.5, ge=0.0, le=1.0, description="ROP lost in full whirl [-]")
    impact_wear: float = Field(
        4.0,
        ge=0.0,
        le=100.0,
        description="wear-rate multiplier per unit of stick-slip or whirl severity [-]",
    )


class DrillStringSpec(_Model):
    components: list[ComponentSpec] = Field(min_length=2)
    bha: RssSpec | MotorSpec = Field(discriminator="type")

    @model_validator(mode="after")
    def _order(self):
        if self.components[-1].kind != "drill_pipe":
            raise ValueError("the last component (top of the string) must be drill_pipe")
        return self

    @property
    def makeup_torque(self) -> float | None:
        """The lowest tool-joint make-up torque of the string's components [N.m], None when
        none gives one. Every connection carries at most the surface torque (the string's
        contact friction takes torque off below it), so a surface torque under this value
        turns no connection past its make-up."""
        given = [c.tool_joint_makeup_torque for c in self.components]
        return min((v for v in given if v is not None), default=None)


class MudSpec(_Model):
    density: Density = Field(ge=800.0, le=2600.0)
    fann: dict[float, float] = Field(
        default_factory=lambda: {
            600.0: 55.0,
            300.0: 35.0,
            200.0: 28.0,
            100.0: 20.0,
            6.0: 8.0,
            3.0: 7.0,
        },
        description="Fann 35 readings {rev/min: dial}",
    )
    cuttings_density: Density = Field(2600.0, ge=1500.0, le=4000.0)
    allow_outside_window: bool = Field(
        False,
        description="drill with a mud density outside the formations' pore-fracture window "
        "(an underbalanced or a lossy well, on purpose); refused otherwise",
    )

    @field_validator("fann")
    @classmethod
    def _fann(cls, v: dict[float, float]) -> dict[float, float]:
        # a Fann 35 runs at 3 to 600 rev/min and its dial reads to 300 degrees (API RP 13B-1);
        # some viscometers turn to 1,000 rev/min; the shear stress rises with the shear rate
        if len(v) < 2:
            raise ValueError(f"at least two readings are needed (got {len(v)})")
        for speed, dial in v.items():
            if not (math.isfinite(speed) and 0.0 < speed <= 1000.0):
                raise ValueError(f"speed {speed!r} rev/min is outside (0, 1000]")
            if not (math.isfinite(dial) and 0.0 <= dial <= 400.0):
                raise ValueError(f"dial reading {dial!r} at {speed:g} rev/min is outside [0, 400]")
        pairs = sorted(v.items())
        for (s1, d1), (s2, d2) in itertools.pairwise(pairs):
            if d2 < d1:
                raise ValueError(
                    f"the dial reading falls from {d1:g} at {s1:g} rev/min to {d2:g} at "
                    f"{s2:g} rev/min: a fluid's shear stress rises with its shear rate"
                )
        return v


class DrawworksSpec(_Model):
    max_hookload: Force = Field(4.5e6, gt=0.0)
    max_block_speed: Speed = Field(1.5, gt=0.0)
    max_power: Power = Field(1.5e6, gt=0.0)
    lines: int = Field(10, ge=2, le=16)
    sheave_efficiency: float = Field(0.97, gt=0.5, le=1.0)
    travelling_weight: Force = Field(3.5e5, ge=0.0)
    stand_length: Length = Field(28.5, gt=5.0, le=45.0)


class TopDriveSpec(_Model):
    max_rpm: RotarySpeed = Field(220.0, gt=0.0)
    max_torque: Torque = Field(60e3, gt=0.0)
    base_rpm: RotarySpeed = Field(110.0, gt=0.0, description="constant-torque up to here")
    inertia: Inertia = Field(150.0, gt=0.0)


def _pump_flow(q: float) -> float:
    # up to the largest flow a circulating system is solved at: a bare 1200 for 1,200 gpm is
    # 1,200 m^3/s. That maximum written in L/min converts to a rounding over it (12,000 L/min
    # is 0.2 m^3/s plus 2e-16 relative), taken as the maximum itself
    if q > MAX_FLOW_RATE * (1.0 + 1e-12):
        raise ValueError(
            f"Input should be less than or equal to {MAX_FLOW_RATE:g} m^3/s "
            f"({MAX_FLOW_RATE * 60e3:,.0f} L/min); "
            "write the unit, e.g. '1200 gpm'"
        )
    return min(q, MAX_FLOW_RATE)


class PumpSpec(_Model):
    max_pressure: Pressure = Field(34.5e6, ge=MIN_PUMP_PRESSURE)
    max_flow: Annotated[FlowRate, AfterValidator(_pump_flow)] = Field(0.07, gt=0.0)
    max_power: Power = Field(2.2e6, gt=0.0)


class RigSpec(_Model):
    drawworks: DrawworksSpec = DrawworksSpec()
    top_drive: TopDriveSpec = TopDriveSpec()
    pumps: PumpSpec = PumpSpec()


class ChannelNoise(_Model):
    noise: float = Field(0.0, ge=0.0, description="standard deviation, in the channel's SI unit")
    bias: float = 0.0
    delay: Time = Field(0.0, ge=0.0, le=600.0)


def _channel(name: str, kind: str, reading: str) -> type[ChannelNoise]:
    """A channel's noise and bias in its own quantity: SI numbers, or strings with a unit
    ("5 kN", "50 psi"), as every other field of a scenario. ``name`` is the class's name in
    this module (a scenario is pickled with a run's checkpoints)."""
    quantity = _quantity(kind, reading)
    return create_model(
        name,
        __base__=ChannelNoise,
        __module__=__name__,
        noise=(quantity, Field(0.0, ge=0.0, description="standard deviation of the reading")),
        bias=(quantity, Field(0.0, description="constant offset of the reading")),
    )


HookloadNoise = _channel("HookloadNoise", "force", "hookload")
TorqueNoise = _channel("TorqueNoise", "torque", "surface torque")
RpmNoise = _channel("RpmNoise", "rotary_speed", "surface rpm")
SppNoise = _channel("SppNoise", "pressure", "standpipe pressure")
FlowNoise = _channel("FlowNoise", "flow_rate", "flow")
BlockNoise = _channel("BlockNoise", "length", "block position")


class SensorsSpec(_Model):
    rate: float | None = Field(
        None,
        gt=0.0,
        le=100.0,
        description="log rate [Hz]: a whole number of simulation.dt steps a row; if null, "
        "1 Hz (every step when a step is longer)",
    )
    hookload: HookloadNoise = HookloadNoise(noise=2e3)
    torque: TorqueNoise = TorqueNoise(noise=150.0)
    rpm: RpmNoise = RpmNoise(noise=0.5)
    spp: SppNoise = SppNoise(noise=2e4)
    flow: FlowNoise = FlowNoise(noise=2e-4)
    block_position: BlockNoise = BlockNoise(noise=0.005)
    mwd_bit_to_sensor: Length = Field(12.0, ge=0.0, le=100.0)
    mwd_delay: Time = Field(20.0, ge=0.0, le=600.0)
    inc_noise: Angle = Field(0.1, ge=0.0, le=5.0)
    azi_noise: Angle = Field(0.3, ge=0.0, le=10.0)
    survey_interval: Length = Field(28.5, gt=0.0, le=100.0)
    #: the least flow the MWD's mud pulses need to send its readings (600 L/min, 158 gpm: a
    #: 6 3/4 in tool's); below it the MWD is silent. The roadmap's flow may not be under it
    mwd_min_flow: FlowRate = Field(0.01, gt=0.0, le=0.1)


class RoadmapStep(_Model):
    """The driller's parameters and limits from ``from_md`` down (seed 7.3).

    ``wob`` and ``rpm`` are the nominal pair: the fixed-parameter driller drills at them and
    the optimiser starts from them. ``wob_min``/``wob_max`` and ``rpm_min``/``rpm_max`` bound
    the optimiser's search (default: half and 1.5 times the nominal values; RPM never above
    the top drive's rating). ``rop_max``, ``torque_max`` and ``dp_max`` are the
    autodriller's limiter setpoints (ROP, surface torque, motor differential pressure).
    """

    # upper bounds: what a setpoint may carry (drillsim.interface.Setpoints) and the driller's
    # limits (DrillerLimits) -- beyond them a value is a slip of unit, refused here rather
    # than failing the run at its first step
    from_md: Length = Field(ge=0.0, le=MAX_DEPTH)
    wob: Force = Field(gt=0.0, le=2.0e6)
    rpm: RotarySpeed = Field(ge=0.0, le=400.0)
    flow_rate: FlowRate = Field(gt=0.0, le=1.0)
    wob_min: Force | None = Field(None, ge=0.0, le=2.0e6)
    wob_max: Force | None = Field(None, gt=0.0, le=2.0e6)
    rpm_min: RotarySpeed | None = Field(None, ge=0.0, le=400.0)
    rpm_max: RotarySpeed | None = Field(None, gt=0.0, le=400.0)
    rop_max: Rop | None = Field(None, gt=0.0, le=0.5)
    torque_max: Torque | None = Field(None, gt=0.0, le=2.0e5)
    dp_max: Pressure | None = Field(None, gt=0.0, le=5.0e7)

    @model_validator(mode="after")
    def _bounds(self):
        # said in the units a driller reads them (kN, rev/min), as the file may write tonnes
        for name, scale, unit in (("wob", 1e-3, "kN"), ("rpm", 1.0, "rev/min")):
            lo, hi = getattr(self, f"{name}_min"), getattr(self, f"{name}_max")
            nominal = getattr(self, name)

            def shown(v, scale=scale, unit=unit):
                return f"{v * scale:.4g} {unit}"

            if lo is not None and hi is not None and lo >= hi:
                raise ValueError(f"{name}_min ({shown(lo)}) must be below {name}_max ({shown(hi)})")
            # 1e-9 relative: the round-off of values written in other units (tonnes, klbf),
            # so that a nominal written equal to its bound is taken
            if hi is not None and nominal > hi * (1 + 1e-9):
                raise ValueError(f"{name} ({shown(nominal)}) is above {name}_max ({shown(hi)})")
            if lo is not None and nominal < lo * (1 - 1e-9):
                raise ValueError(f"{name} ({shown(nominal)}) is below {name}_min ({shown(lo)})")
        return self


class DrillerLimits(_Model):
    """The driller's limits on the automation, at every depth, over the roadmap's (seed 7:
    "the driller sets the limits the autodriller and the optimiser work inside"). Each is
    the lower of it and the roadmap's own; None leaves the roadmap's."""

    wob_max: Force | None = Field(None, gt=0.0, le=2.0e6)
    rpm_max: RotarySpeed | None = Field(None, gt=0.0, le=400.0)
    rop_max: Rop | None = Field(None, gt=0.0, le=0.5)
    torque_max: Torque | None = Field(None, gt=0.0, le=2.0e5)
    dp_max: Pressure | None = Field(None, gt=0.0, le=5.0e7)


class AutomationSpec(_Model):
    """Autodriller, optimiser and mitigation settings (seed 7; docs/automation.md)."""

    objective: Literal["rop", "rop_mse"] = Field(
        "rop", description="maximise ROP, or ROP less mse_weight x MSE (both relative)"
    )
    mse_weight: float = Field(0.5, ge=0.0, le=10.0)
    wob_amplitude: Force = Field(8e3, gt=0.0, description="ESC perturbation of WOB [N]")
    rpm_amplitude: RotarySpeed = Field(8.0, gt=0.0, le=50.0)
    wob_period: Time = Field(300.0, ge=20.0, le=7200.0, description="ESC WOB perturbation")
    rpm_period: Time = Field(200.0, ge=20.0, le=7200.0, description="ESC RPM perturbation")
    gain: float = Field(
        6e-4, gt=0.0, le=0.1, description="ESC integrator gain [box fraction per s per unit]"
    )
    settle_time: Time = Field(
        120.0, ge=0.0, le=3600.0, description="drilling time before the ESC resumes"
    )
    wob_rate: ForceRate = Field(
        2e3, gt=0.0, description="largest WOB setpoint change [N/s] (table 7.1)"
    )
    rpm_rate: RotaryAcceleration = Field(
        2.0, gt=0.0, description="largest RPM setpoint change [rev/min per s] (table 7.1)"
    )
    sss_threshold: float = Field(0.5, gt=0.0, le=2.0, description="stick-slip alarm [-]")
    dwell: Time = Field(
        180.0, ge=0.0, le=3600.0, description="indicator clear this long before resuming"
    )
    buckling_margin: float = Field(
        0.9, gt=0.0, le=1.0, description="WOB over helical buckling limit that alarms [-]"
    )
    stall_margin: float = Field(
        0.85, gt=0.0, le=1.0, description="motor dP over stall dP that alarms [-]"
    )


class ControllerSpec(_Model):
    driller: Literal["roadmap", "auto"] = "auto"
    steer_gain: float = Field(1.0, gt=0.0, le=10.0)
    mitigation: bool = True
    automation: AutomationSpec = AutomationSpec()


class DysfunctionSpec(_Model):
    """Which of the bit's limiters beyond the DSATS model act (drillsim.bit.dysfunction).

    All on by default; all off is the seed's pure DSATS bit, with wear scaling its efficiency.
    """

    founder: bool = Field(True, description="bit balling past the founder point (hydraulics)")
    whirl: bool = Field(True, description="whirl at high RPM and low depth of cut")
    stick_slip: bool = Field(True, description="stick-slip costs ROP while it lasts")
    wear_flats: bool = Field(
        True, description="worn cutters carry WOB on wear flats (else wear scales efficiency)"
    )
    impact_wear: bool = Field(True, description="stick-slip and whirl accelerate wear")

    @classmethod
    def none(cls) -> DysfunctionSpec:
        """Every limiter off: the pure DSATS model."""
        return cls(
            founder=False, whirl=False, stick_slip=False, wear_flats=False, impact_wear=False
        )


class SimulationSpec(_Model):
    dt: Time = Field(1.0, gt=0.0, le=10.0, description="physics step [s]")
    seed: int = 1
    max_time: Time = Field(30 * 86400.0, gt=0.0)
    stall_time: Time | None = Field(
        86400.0,
        ge=3600.0,
        description="end a run that drills under 0.5 m of hole in this long [s] (null: never)",
    )
    connection_times: dict[str, float] = Field(
        default_factory=lambda: {
            "pick_up": 45.0,
            "pumps_off": 30.0,
            "slips": 90.0,
            "pumps_on": 45.0,
            "to_bottom": 30.0,
        },
        description="duration of each connection stage [s]",
    )


class Scenario(_Model):
    """A complete, validated scenario (SI inside)."""

    version: Literal[1] = SCHEMA_VERSION
    name: Name
    description: str = ""
    well: WellSpec
    hole: list[HoleSectionSpec] = Field(min_length=1)
    formations: list[FormationSpec] = Field(min_length=1)
    drill_string: DrillStringSpec
    bit: BitSpec
    mud: MudSpec
    rig: RigSpec = RigSpec()
    sensors: SensorsSpec = SensorsSpec()
    roadmap: list[RoadmapStep] = Field(min_length=1)
    controller: ControllerSpec = ControllerSpec()
    dysfunctions: DysfunctionSpec = DysfunctionSpec()
    simulation: SimulationSpec = SimulationSpec()

    def roadmap_at(self, md: float) -> RoadmapStep:
        """The roadmap step in force at a measured depth [m]."""
        step = self.roadmap[0]
        for r in self.roadmap:
            if r.from_md <= md:
                step = r
        return step

    @model_validator(mode="after")
    def _consistency(self):
        tops = [s.top for s in self.hole]
        if tops[0] != 0.0 or any(
            abs(a.bottom - b.top) > 1e-6 for a, b in zip(self.hole[:-1], self.hole[1:], strict=True)
        ):
            raise ValueError("hole sections must start at md 0 and be contiguous")
        if self.bit.diameter > self.hole[-1].diameter + 1e-9:
            raise ValueError(
                f"bit.diameter ({self.bit.diameter:.4f} m) is larger than the open hole "
                f"({self.hole[-1].diameter:.4f} m)"
            )
        for i, c in enumerate(self.drill_string.components):
            if c.od > self.hole[-1].diameter + 1e-9:
                raise ValueError(
                    f"drill_string.components[{i}].od ({c.od:.4f} m) does not fit the hole "
                    f"({self.hole[-1].diameter:.4f} m)"
                )
        md = [r.from_md for r in self.roadmap]
        if md[0] != 0.0 or any(b <= a for a, b in itertools.pairwise(md)):
            raise ValueError("roadmap from_md must start at 0 and increase")
        for i, (a, b) in enumerate(itertools.pairwise(self.formations)):
            if b.top_tvd <= a.top_tvd:
                # equal tops: the upper formation would have no thickness and never be drilled
                raise ValueError(
                    f"formations must be listed from the top down, each below the one above: "
                    f"formations[{i + 1}] ({b.name}) has top_tvd {b.top_tvd:g} m, not below "
                    f"formations[{i}] ({a.name}) at {a.top_tvd:g} m"
                )
        # the drawworks holds the string hanging straight in the mud (its largest static load
        # before any drag): a rating under that is a misread unit, not a rig
        weight = sum(_weight_in_air(c) * c.length for c in self.drill_string.components)
        hanging = weight * (1.0 - self.mud.density / STEEL.density)
        if self.rig.drawworks.max_hookload < hanging:
            raise ValueError(
                f"rig.drawworks.max_hookload ({self.rig.drawworks.max_hookload / 1e3:,.1f} kN) "
                f"cannot hold the string: it weighs {hanging / 1e3:,.0f} kN hanging in the "
                f"{self.mud.density / 1000:.2f} sg mud -- a bare number is N: write the unit, "
                f"e.g. '1000 klbf'"
            )
        # the log is written every whole number of physics steps: a rate over the step's, or
        # one whose period falls between steps, would be logged at another rate without a word
        # (a rate left null is about 1 Hz: every step when a step is longer)
        rate, dt = self.sensors.rate, self.simulation.dt
        steps = None if rate is None else 1.0 / (rate * dt)
        # 1e-9: the round-off of 1 / (rate dt) for an exact rate; 1e-4 of the period: a rate
        # written to five figures (0.33333 Hz for a 3 s period) stands for the whole period
        if steps is not None and (steps < 1.0 - 1e-9 or abs(steps - round(steps)) > 1e-4 * steps):
            raise ValueError(
                f"sensors.rate ({self.sensors.rate:g} Hz) gives a log period of {steps:.4g} "
                f"physics steps of simulation.dt ({dt:g} s): it must be a whole number of "
                f"them, 1 or more (e.g. {1.0 / dt:g} Hz, {0.5 / dt:g} Hz, {0.1 / dt:g} Hz)"
            )
        # the bit's apparent friction in each rock (the DSATS mu, formation x bit
        # aggressiveness) and at rest (times the velocity weakening): the torsional model's
        # bit-rock law holds up to 5, past any bit (typically 0.6-2.0: seed 7.6, Pessier & Fear)
        for i, f in enumerate(self.formations):
            mu = f.aggressiveness * self.bit.aggressiveness
            # 1e-12 relative: the round-off of the product, so that the bound itself is taken
            if mu * f.static_friction_ratio > MAX_BIT_FRICTION * (1.0 + 1e-12):
                raise ValueError(
                    f"formations[{i}] '{f.name}': the bit's friction at rest, aggressiveness "
                    f"{f.aggressiveness:g} x bit.aggressiveness {self.bit.aggressiveness:g} x "
                    f"static_friction_ratio {f.static_friction_ratio:g} = "
                    f"{mu * f.static_friction_ratio:.3g}, is over {MAX_BIT_FRICTION:g} (a "
                    "bit's sliding friction is typically 0.6-2.0): lower one of them"
                )
        pumps = self.rig.pumps.max_flow
        mwd = self.sensors.mwd_min_flow
        # 1e-9 relative: the round-off of a flow written in L/min or gpm and read in m^3/s, so
        # that a roadmap flow written equal to a bound is taken
        for i, r in enumerate(self.roadmap):
            if r.flow_rate > pumps * (1.0 + 1e-9):
                raise ValueError(
                    f"roadmap[{i}].flow_rate ({r.flow_rate * 60e3:,.0f} L/min) is above the "
                    f"pumps' rating rig.pumps.max_flow ({pumps * 60e3:,.0f} L/min)"
                )
            if r.flow_rate < mwd * (1.0 - 1e-9):
                # the well would be drilled blind: no survey, toolface or bit speed reaches
                # the surface (a mistyped "200 L/min" for 2,000 once drilled at 0.4 m/h so)
                raise ValueError(
                    f"roadmap[{i}].flow_rate ({r.flow_rate * 60e3:,.0f} L/min) is below the "
                    f"{mwd * 60e3:,.0f} L/min the MWD's mud pulses need "
                    "(sensors.mwd_min_flow): the well would be drilled without surveys, "
                    "toolface or bit speed"
                )
        if not self.mud.allow_outside_window:
            # the formations the well crosses: those whose top is above its deepest target
            deepest = max(t.tvd for t in self.well.targets)
            crossed = [f for f in self.formations if f.top_tvd < deepest] or self.formations[:1]
            for f in crossed:
                i = self.formations.index(f)
                if self.mud.density < f.pore_gradient:
                    raise ValueError(
                        f"mud.density ({self.mud.density / 1000:.3f} sg) is below the pore "
                        f"pressure of formations[{i}] '{f.name}' "
                        f"({f.pore_gradient / 1000:.3f} sg): the well would flow (set "
                        "mud.allow_outside_window: true to drill it underbalanced on purpose)"
                    )
                if self.mud.density > f.fracture_gradient:
                    raise ValueError(
                        f"mud.density ({self.mud.density / 1000:.3f} sg) is above the fracture "
                        f"pressure of formations[{i}] '{f.name}' "
                        f"({f.fracture_gradient / 1000:.3f} sg): the well would lose mud (set "
                        "mud.allow_outside_window: true to drill it on purpose)"
                    )
        return self
