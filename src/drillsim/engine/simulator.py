"""The plant: a drilling rig, string and rock in simulated time, ``reset()`` then ``step()``.

:meth:`Simulator.step` takes :class:`~drillsim.interface.Setpoints` and returns
:class:`~drillsim.interface.Measurements` (the contract of :mod:`drillsim.interface`). A step is
the list of stages :data:`STAGES`, run in that order, each a method that reads and writes the
step's :class:`StepState`:

1. ``read_setpoints`` -- the rig crew takes the string during a connection;
2. ``equipment`` -- what the top drive can turn, the WOB the string may take;
3. ``hydraulics`` -- what the pumps deliver against the standpipe pressure they need;
4. ``wob_transfer`` -- the WOB that reaches the bit through the string's compliance;
5. ``bit_rock`` -- rock strength, motor, ROP and torque on bit, stick-slip;
6. ``torque_drag`` -- hookload and surface torque of the loaded string;
7. ``hole_extension`` -- the bit advances and the hole bends (or the block moves);
8. ``sensors`` -- what the rig's sensors and the MWD read of it all.

Truth and readings are kept apart: the downhole truth (WOB, TOB, bit RPM, motor dP, the hole's
real path) comes from the models and is in :attr:`Simulator.truth`; what a controller sees are
the sensor readings -- surface channels with noise, bias and delay, MWD inclination/azimuth
from a sensor behind the bit, and surveys taken at connections, late and noisy. Every
controller, the built-in drillers included, sees only Measurements.

The plant owns its parts: the rig equipment (:mod:`drillsim.equipment`), the rig crew
(:class:`~drillsim.engine.rig_crew.RigCrew`: connections and surveys), the drilled hole
(:class:`~drillsim.engine.hole.Hole`) and the sensors, all drawing from one seeded generator in
a fixed order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from drillsim._validate import as_scalar
from drillsim.bit.dysfunction import HSI_REFERENCE, response_unchecked
from drillsim.bit.models import drillbotics_si
from drillsim.bit.rock import ccs_unchecked
from drillsim.bit.steerability import torsional_windup
from drillsim.drillstring import G, axial_stiffness
from drillsim.dynamics import (
    BitRockFriction,
    lumped_model,
    natural_frequencies,
    point_severity,
)
from drillsim.dynamics.laws import ConstantSpeed, SoftTorque
from drillsim.dynamics.string_model import MUD_DAMPING, TorsionalModel
from drillsim.engine.hole import Hole
from drillsim.engine.rig_crew import RigCrew
from drillsim.engine.sensors import Sensor, SensorGroup, draw_noise
from drillsim.equipment import Drawworks, MudPumps, TopDrive
from drillsim.formation import formation_at
from drillsim.hydraulics import CirculatingSystem
from drillsim.hydraulics.circulation import MAX_FLOW_RATE
from drillsim.interface import (
    RIG_STATES,
    SLIDE_RATIO,
    Measurements,
    RigState,
    SetpointError,
    Setpoints,
)
from drillsim.mechanics.sheaves import deadline_reading, line_sums
from drillsim.mechanics.string_loads import StringModel
from drillsim.mechanics.torque_drag import MODES, geometry_kernel, td_surface_kernel
from drillsim.scenario import Scenario, Well, assemble, load_scenario
from drillsim.trajectory import Survey, minimum_curvature

__all__ = [
    "RIG_STATES",
    "STAGES",
    "Measurements",
    "RigState",
    "SetpointError",
    "Setpoints",
    "Simulator",
    "StepState",
]

#: The stages of a step, in the order the physics runs (each is ``Simulator._<stage>``).
STAGES = (
    "read_setpoints",
    "equipment",
    "hydraulics",
    "wob_transfer",
    "bit_rock",
    "torque_drag",
    "hole_extension",
    "sensors",
)

_PICK_UP = 3.0  # the bit is lifted this far off bottom for a connection [m]
_DROP = 0.1  # the BHA's drop tendency alpha [deg/30 m] (seed 8: DR = alpha sin(inc))
_TD_SPRING = 5e5  # torsional stiffness of a top drive's gearbox and quill [N.m/rad]
_QUILL_INERTIA = 1.0  # the quill and saver sub between the drive's spring and the pipe [kg.m^2]
_TD_GAINS = (5e4, 5e4)  # the drive's speed loop [N.m per rad/s, N.m per rad] (docs/dynamics.md)
_BUCKET = 5.0  # the string geometry and hydraulics are rebuilt every this much new hole [m]
_SSS_DEPTH_CELL = 6  # severity cached per 6 buckets of hole (30 m) ...
_SSS_WOB_CELL = 10e3  # ... per 10 kN of WOB [N] ...
_SSS_RPM_CELL = 10.0  # ... and per 10 rev/min
_STRIBECK_RPM = 30.0  # the bit's Stribeck speed [rev/min] (docs/dynamics.md)
_TORSION_ELEMENTS = 12  # elements of the lumped torsional string
#: Time constant of the rig's own WOB control (the drill-off response) [s].
DRILL_OFF_TIME = 20.0
#: Flow requests are capped here, before the pumps' own limits [m^3/s]: the largest flow a
#: circulating system is solved at.
_MAX_FLOW_REQUEST = MAX_FLOW_RATE
#: New hole that counts as progress for ``simulation.stall_time`` [m]: more than the block
#: and the string's stretch move the bit without drilling.
STALL_PROGRESS = 0.5
_MOTOR_NO_LOAD = 0.08  # a motor's no-load pressure drop, as a share of its rated dP at max flow
_BLOCK_SHARE = 0.2  # the driller moves the block at this share of the drawworks' top speed
_WOB_CAP = 1.0e6  # the buckling WOB search's upper bound [N]
_BLOCK_HEADROOM = 2.0  # block height above a stand's length when the stand starts [m]
#: A string standing still needs this much more torque to start turning than to keep turning
#: (static over kinetic friction of steel on casing and rock in mud, at the low end of the
#: 1.1-1.5 reported): a stalled top drive turns again only when the torque it would need
#: is that far under its limit -- not on and off every step at the limit.
_BREAKAWAY = 1.1
#: A surface torque over the tool joints' make-up torque is said to be back once it has stayed
#: under this share of it (a torque swinging a few percent about the make-up says so once) ...
_MAKEUP_HYSTERESIS = 0.95
#: ... for this long [s]: the alarm's off-delay. A torque limiter holding 95 % of the make-up
#: overshoots it every 5-50 s (the short well with its off-bottom torque at the make-up: 725
#: alarms in 10 h without it), a chattering alarm by ISA-18.2's measure (three in a minute);
#: EEMUA 191 suppresses chatter with an off-delay, 60 s its figure for slow process signals.
_MAKEUP_CLEAR_TIME = 60.0


@dataclass
class StepState:
    """The values one step passes from stage to stage (SI, rev/min, degrees)."""

    setpoints: Setpoints
    clipped: list = field(default_factory=list)
    limits: object = None  # the roadmap's limits at the hole depth
    rpm: float = 0.0  # top-drive speed delivered [rev/min]
    block_mode: bool = False  # a controller drives the block (block_speed given)
    wob_request: float = 0.0  # [N]
    flow: float = 0.0  # [m^3/s]
    circulation: object = None  # the circulating pressures at that flow (CirculationTerms)
    on_bottom: bool = False
    sliding: bool = False
    bottomhole_pressure: float = 0.0  # [Pa]
    ccs: float = 0.0  # [Pa]
    motor_rpm: float = 0.0  # [rev/min]
    bit_rpm_mean: float = 0.0  # [rev/min]
    rop: float = 0.0  # [m/s]
    bit_rpm: float = 0.0  # with the stick-slip oscillation [rev/min]
    whirl: float = 0.0  # whirl severity [-]
    hookload: float = 0.0  # true hookload [N]
    surface_torque: float = 0.0  # true [N.m]
    rotating_weight: float = 0.0  # off-bottom rotating hookload [N]
    torque_limit: float = 0.0  # the drive's at this speed or the joints' make-up, lower [N.m]
    rpm_request: float = 0.0  # the speed asked of the top drive, within its limits [rev/min]
    stalled: bool = False  # the top drive stands at its torque limit, the string not turning
    tob_turning: float = 0.0  # the TOB the bit would take turning at rpm_request [N.m]
    bit_depth_start: float = 0.0  # where the bit was when the step began [m]


@dataclass
class HoleModels:
    """The models of the hole as drilled, rebuilt each time it grows by a bucket (5 m)."""

    survey: Survey  # the drilled hole, every metre
    string_model: StringModel  # the string in it (torque & drag, buckling)
    td_geometry: tuple  # the soft-string kernel's geometry of the hole
    td_properties: tuple  # buoyed weight, friction and radius per course
    rotating_weight: float  # off-bottom rotating hookload, the rig's WOB reference [N]
    max_wob: float  # helical-buckling WOB, the string rotating [N]
    max_wob_sliding: float  # the same not rotating, a motor's slide (an RSS: max_wob) [N]
    circulation: CirculatingSystem
    tvd_bit: float  # [m]
    formation: object  # the formation at the bit (FormationSpec)
    torsion: TorsionalModel  # the lumped torsional string
    stick_slip_frequency: float  # its first natural frequency [Hz]
    axial_stiffness: float  # [N/m]


def _channels_read(rotating: bool, flowing: bool, pumps_on: bool) -> tuple[str, ...]:
    """The sensors a step reads, in the order it reads them: every reading with the top
    drive turning, the standpipe and the flow channels with flow, the MWD with the pumps
    giving it the flow its pulses need (its inclination, azimuth, toolface and bit speed, one
    :class:`~drillsim.engine.sensors.SensorGroup`)."""
    return (
        "hookload",
        *(("torque", "rpm") if rotating else ()),
        # the standpipe's transducer reads whatever pressure a flow makes, however small; it
        # once read only above the MWD's minimum flow, and showed 0 under a 200 L/min flow
        *(("spp",) if flowing else ()),
        *(("flow_in", "flow_out") if flowing else ()),
        "block",
        *(("mwd",) if pumps_on else ()),
    )


def _mud_drag(bit_depth, rpm):
    """Viscous drag of the mud on the rotating string [N.m] at a depth [m] and speed
    [rev/min]: the torsional model's damping per length (MUD_DAMPING) times the length."""
    return MUD_DAMPING * bit_depth * rpm * 2.0 * math.pi / 60.0


def _loads(td_geometry, td_properties, mode, wob, tob):
    """Hookload [N] and surface torque [N.m] of the soft-string kernel in a mode."""
    md, aa, ag, gg, cz = td_geometry
    w, mu, r = td_properties
    sign, rotating = MODES[mode]
    return td_surface_kernel(md, aa, ag, gg, cz, w, mu, r, 1.0, sign, rotating, -wob, tob)


class Simulator:
    """A drilling rig, string and rock in simulated time.

    Parameters
    ----------
    scenario : Scenario or str
        A validated scenario, a built-in name or a file.
    well : Well, optional
        The scenario's well objects (:func:`drillsim.scenario.assemble`), when the caller has
        built them already (a run shares one with its controller).

    Attributes
    ----------
    done : bool
        The run is over: TD, ``simulation.max_time``, or under 0.5 m of new hole in
        ``simulation.stall_time`` (each with its event).
    stalled : bool
        It ended for the last reason: a ``"stalled"`` event says what the rig could not
        deliver.
    makeup_torque : float or None
        The lowest tool-joint make-up torque of the string [N.m]
        (:attr:`drillsim.scenario.schema.DrillStringSpec.makeup_torque`), None when the
        scenario gives none. A surface torque over it is a severity-2 alarm (the connections
        are turned past their make-up), and a ``"connections"`` event once it has stayed under
        95 % of it for 60 s (the alarm's off-delay); the run counts it as a limit violation.
    top_drive_stalled : bool
        The top drive stands at its torque limit: the string needed more torque than the
        drive's envelope gives at the speed asked (:meth:`drillsim.equipment.TopDrive.
        torque_limit`). The string does not turn and the bit does not cut; a motor still
        turns it, and a bent motor's bend, standing still, then builds the hole at its
        dogleg capacity towards the toolface where the string stopped (drawn from the run's
        generator when it stalls), as when sliding. The torque read is the limit. It turns
        again from the step after the torque it would need, 10 % more to break away from
        rest, is under the limit -- less WOB, off bottom -- or at once when the rotary is
        stopped. Entering is a severity-3 alarm, leaving a ``"top_drive"`` event.
    """

    def __init__(self, scenario, well: Well | None = None):
        self.scenario: Scenario = load_scenario(scenario)
        sc = self.scenario
        well = assemble(sc) if well is None else well
        self.well = well
        self.plan = well.plan
        self.targets = well.plan.targets
        self.total_depth = self.plan.total_depth
        self.wellbore = well.wellbore
        self.start_md = well.start_md
        self.string = well.string
        self.is_motor = well.motor is not None
        self.motor = well.motor
        self.dls_max = well.tool_dls
        self.toolface_lag = sc.drill_string.bha.toolface_lag
        self.rheology = well.bingham
        self.nozzle_area = well.nozzle_area
        r = sc.rig
        self.drawworks = Drawworks(
            r.drawworks.max_hookload,
            r.drawworks.max_block_speed,
            r.drawworks.max_power,
            r.drawworks.lines,
            r.drawworks.sheave_efficiency,
            r.drawworks.travelling_weight,
        )
        self.top_drive = TopDrive(
            r.top_drive.max_rpm, r.top_drive.max_torque, r.top_drive.base_rpm, r.top_drive.inertia
        )
        self.pumps = MudPumps(r.pumps.max_pressure, r.pumps.max_flow, r.pumps.max_power)
        self.makeup_torque = sc.drill_string.makeup_torque
        dw = self.drawworks
        self._line_sums = {
            d: line_sums(dw.lines, dw.sheave_efficiency, d)[0]
            for d in ("hoisting", "lowering", "static")
        }
        self.dt = sc.simulation.dt
        self._stall_time = sc.simulation.stall_time
        # the stage methods, bound once: the step calls them in the order of STAGES
        self._stages = tuple(getattr(self, "_" + name) for name in STAGES)
        self.reset()

    # -- set-up -------------------------------------------------------------------------------
    def reset(self) -> Measurements:
        """Start (again) at the casing shoe, at rest, off bottom. Returns the first readings."""
        sc = self.scenario
        self.rng = np.random.default_rng(sc.simulation.seed)
        s = sc.sensors

        def sensor(c):
            return Sensor(c.noise, c.bias, c.delay, self.rng)

        #: standard normal draws a step's readings take, by which channels it reads
        self._noise_draws: dict[tuple[bool, bool, bool], int] = {}
        self._mwd_min_flow = s.mwd_min_flow  # [m^3/s]
        self.sensors = {
            "hookload": sensor(s.hookload),
            "torque": sensor(s.torque),
            "rpm": sensor(s.rpm),
            "spp": sensor(s.spp),
            "flow_in": sensor(s.flow),
            "flow_out": sensor(s.flow),
            "block": sensor(s.block_position),
            # inclination [deg], azimuth [deg], toolface [deg], bit speed [rev/min]
            "mwd": SensorGroup((s.inc_noise, s.azi_noise, 2.0, 1.0), (0.0,) * 4, s.mwd_delay),
        }
        plan_md = self.plan.survey.md
        md = np.append(plan_md[plan_md < self.start_md], self.start_md)
        self.hole = Hole(self.plan.survey.interpolate(md), self.total_depth)
        self.events: list = []
        self.crew = RigCrew(sc, self.start_md, self.rng, self.events)
        self.t = 0.0
        self.bit_depth = self.start_md - _PICK_UP
        self.toolface = 0.0
        self.dull = 0.0
        self.motor_hours = 0.0
        self.wob = 0.0
        self.rpm = 0.0
        self._slide_mode = False  # the last setpoints slide a motor (its buckling limit)
        self.flow = 0.0
        self.rop = 0.0
        self.tob = 0.0
        self.motor_dp = 0.0
        self.motor_rpm = 0.0
        self.sss = 0.0
        self.top_drive_stalled = False
        self._stall_start = 0.0
        self._over_makeup = False
        self._makeup_clear_since: float | None = None  # [s] under 95 % of it since
        self.truth: dict = {}
        self._bucket = None
        self._sss_cache: dict = {}
        self._soft_key = None
        self._stick_slip_phase = 0.0
        self._underbalanced = False
        # (hole depth [m], time [s]) when the hole last grew by STALL_PROGRESS
        self._progress = (self.start_md, 0.0)
        self.stalled = False
        self.done = False
        self._last_meas = None
        return self.step(Setpoints(on_bottom=False))

    # -- the hole, by its earlier names ---------------------------------------------------------
    @property
    def hole_depth(self) -> float:
        """Measured depth of the hole [m]."""
        return self.hole.depth

    def over_limit(self) -> bool:
        """The last step's truth over a hard limit: the WOB over the helical-buckling WOB or
        the roadmap's ``wob_max``, the surface torque over the run's torque limit (the
        drive's at this speed or the tool joints' make-up, the lower) or the roadmap's
        ``torque_max``; 0.1 % and 1 N or 1 N.m over, to stay clear of round-off. The one
        check of a run's ``limit_violations`` and of the Gymnasium env's violation seconds."""
        truth = self.truth
        if not truth:
            return False
        road = self.scenario.roadmap_at(self.hole.depth)
        wob_limit = truth["max_wob"]
        if road.wob_max is not None and road.wob_max < wob_limit:
            wob_limit = road.wob_max
        torque_limit = truth["torque_limit"]
        if road.torque_max is not None and road.torque_max < torque_limit:
            torque_limit = road.torque_max
        return (
            truth["wob"] > wob_limit * 1.001 + 1.0
            or truth["surface_torque"] > torque_limit * 1.001 + 1.0
        )

    @property
    def survey_log(self) -> list:
        """Every survey station that reached the surface: ``(md, inc, azi, accepted)``."""
        return self.crew.log

    def _refresh(self):
        """Rebuild the models of the hole -- string geometry, buckling limit, circulating
        system, torsional string -- when it has grown by another bucket."""
        key = int(self.hole.depth // _BUCKET)
        if key == self._bucket:
            return
        self._bucket = key
        sv = self.hole.survey(f"{self.scenario.name} drilled")
        depth = self.hole.depth
        string_model = StringModel(
            sv, self.string, self.wellbore, self.scenario.mud.density, max_course=30.0
        )
        g = string_model.geometry(depth)
        # the soft-string geometry of this hole, computed once per bucket (the kernels of
        # drillsim.mechanics.torque_drag; the per-step call skips the argument checks)
        td_geom = (g.md, *geometry_kernel(g.inc, g.azi))
        td_props = (g.buoyed_weight, g.friction, g.radius)
        drive = self.motor_dp_fn if self.is_motor else self.well.drive_pressure_drop
        circulation = CirculatingSystem(
            sv,
            self.string,
            self.wellbore,
            depth,
            self.scenario.mud.density,
            self.rheology,
            self.nozzle_area,
            drive_pressure_drop=drive,
        )
        tvd_bit = float(sv.tvd[-1])
        torsion = lumped_model(self.string, depth, _TORSION_ELEMENTS)
        # a motor's string slides or rotates, each with its limit; the slide's was once the
        # limit of both, and a rotating lateral "violated" it with every newton
        rotating_limit, sliding_limit = string_model.max_wob_modes(
            depth, self.is_motor, wob_cap=_WOB_CAP, geometry=g
        )
        self.models = HoleModels(
            survey=sv,
            string_model=string_model,
            td_geometry=td_geom,
            td_properties=td_props,
            # off-bottom rotating weight: depends on the hole only, the WOB reference of the rig
            rotating_weight=_loads(td_geom, td_props, "rotating", 0.0, 0.0)[0],
            max_wob=rotating_limit,
            max_wob_sliding=sliding_limit,
            circulation=circulation,
            tvd_bit=tvd_bit,
            formation=formation_at(self.scenario.formations, tvd_bit),
            torsion=torsion,
            # the stick-slip cycle runs near the string's first torsional mode (0.21 Hz for
            # the default well's 3.3 km, 0.5 Hz at its shoe)
            stick_slip_frequency=float(natural_frequencies(torsion.inertia, torsion.stiffness)[0]),
            axial_stiffness=axial_stiffness(self.string, depth),
        )

    # the hole's models, by the names the plant and its users read
    @property
    def max_wob(self) -> float:
        """Helical-buckling WOB [N] of the string as it drills: sliding (a motor's slide, the
        last setpoints') or rotating."""
        m = self.models
        return m.max_wob_sliding if self._slide_mode else m.max_wob

    axial_stiffness = property(
        lambda self: self.models.axial_stiffness, doc="Axial stiffness of the string [N/m]."
    )
    formation = property(lambda self: self.models.formation, doc="The formation at the bit.")
    circulation = property(lambda self: self.models.circulation, doc="The circulating system.")
    torsion = property(lambda self: self.models.torsion, doc="The lumped torsional string.")
    tvd_bit = property(lambda self: self.models.tvd_bit, doc="TVD of the bit [m].")

    def _soft_torque_chain(self):
        """The torsional chain behind a compliant top drive, and its soft-torque impedance."""
        key = self._bucket
        if self._soft_key != key:
            m = self.torsion
            inertia = m.inertia.copy()
            inertia[0] += _QUILL_INERTIA
            stiffness = m.stiffness.copy()
            stiffness[0] = _TD_SPRING
            pipe = self.string.components[-1]
            z = pipe.polar_moment * math.sqrt(pipe.material.shear_modulus * pipe.material.density)
            self._soft = (
                TorsionalModel(inertia, stiffness, m.damping, m.structural_damping, m.depth),
                z,
            )
            self._soft_key = key
        return self._soft

    def motor_dp_fn(self, q):
        """Motor pressure drop [Pa]: no-load loss (8 % of rated) plus the load's."""
        return _MOTOR_NO_LOAD * self.motor.max_dp * (q / self.motor.max_flow) ** 2 + self.motor_dp

    def stick_slip_severity(self, wob: float, rpm: float, soft: bool = False) -> float:
        """Stick-slip severity [-] of the string at the current depth and formation.

        Parameters
        ----------
        wob : float
            [N].
        rpm : float
            Bit speed (rotary plus motor) [rev/min].
        soft : bool
            The top drive runs soft torque (a compliant drive under
            :class:`~drillsim.dynamics.SoftTorque`) instead of holding its speed.

        Raises
        ------
        ValueError
            A WOB outside [0, 5e6] N or a speed outside [0, 1000] rev/min (or not a number).
        """
        w = as_scalar("wob", wob, lo=0.0, hi=5e6, unit="N")
        n = as_scalar("rpm", rpm, lo=0.0, hi=1000.0, unit="rev/min")
        self._refresh()
        return self._severity(w, n, soft)

    def _severity(self, wob, rpm, soft=False):
        """Stick-slip severity at this depth, formation, WOB and RPM (cached on a grid)."""
        if rpm <= 0 or wob <= 0:
            return 0.0
        # grid: every 30 m of hole (6 buckets), per formation, 10 kN of WOB, 10 rev/min
        key = (
            self._bucket // _SSS_DEPTH_CELL,
            self.formation.name,
            round(wob / _SSS_WOB_CELL),
            round(rpm / _SSS_RPM_CELL),
            bool(soft),
        )
        if key not in self._sss_cache:
            # the bit's kinetic friction is the DSATS mu (formation x bit aggressiveness); at
            # rest it is the formation's static_friction_ratio times that (1.6 by default) --
            # the velocity weakening that puts stick-slip at low RPM and high WOB
            # (docs/dynamics.md); the Stribeck speed is 30 rev/min
            mu = self.formation.aggressiveness * self.scenario.bit.aggressiveness
            law = BitRockFriction(
                max(key[2], 0.5) * _SSS_WOB_CELL,
                self.scenario.bit.diameter,
                mu * self.formation.static_friction_ratio,
                self.formation.aggressiveness * self.scenario.bit.aggressiveness,
                _STRIBECK_RPM,
            )
            w_set = max(key[3], 1) * _SSS_RPM_CELL
            if soft:
                chain, z = self._soft_torque_chain()
                td = self.top_drive
                # the drive's own speed loop: a stiff PI, the one under which
                # docs/dynamics.md shows stick-slip without soft torque
                surface = SoftTorque(w_set, *_TD_GAINS, td.inertia, td.torque_limit(w_set), z)
                sev = point_severity(chain, surface, law, w_set)
            else:
                sev = point_severity(self.torsion, ConstantSpeed(w_set), law, w_set)
            self._sss_cache[key] = sev
        return self._sss_cache[key]

    # -- the step ----------------------------------------------------------------------------
    def step(self, sp: Setpoints) -> Measurements:
        """Advance one physics step with the controller's setpoints; return the readings.

        Runs the stages of :data:`STAGES` in order on one :class:`StepState`.
        """
        if not isinstance(sp, Setpoints):
            raise SetpointError(
                f"step() takes drillsim.interface.Setpoints, got {type(sp).__name__}"
            )
        if self.done:
            return self._last_meas
        self._refresh()
        state = StepState(sp)
        for stage in self._stages:
            stage(state)
        return self._last_meas

    def _read_setpoints(self, st: StepState) -> None:
        """The rig crew owns the string during a connection: its setpoints replace the
        controller's. In: the controller's setpoints. Out: ``setpoints``, ``limits``."""
        crew = self.crew
        if crew.stand_down(self.hole.depth, self.bit_depth):
            crew.start_connection(self.t, self.hole.depth)
        if crew.busy:
            st.setpoints, ended = crew.setpoints(st.setpoints, self.dt, self.t, self.hole)
            if ended:
                self.bit_depth = self.hole.depth
        st.limits = self.scenario.roadmap_at(self.hole.depth)
        st.bit_depth_start = self.bit_depth

    def _equipment(self, st: StepState) -> None:
        """What the top drive delivers and the WOB the string may take.
        In: setpoints, limits. Out: ``rpm``, ``block_mode``, ``wob_request``, ``sliding``."""
        sp, limits = st.setpoints, st.limits
        sliding = self.is_motor and sp.steering_ratio >= SLIDE_RATIO
        rpm, c = self.top_drive.limit_rpm(0.0 if sliding else sp.rpm)
        if limits.rpm_max is not None and rpm > limits.rpm_max:
            rpm, c = limits.rpm_max, True
        if c:
            st.clipped.append("rpm")
        st.rpm_request = rpm
        if self.top_drive_stalled:
            if rpm > 0.0:
                # the drive stands at its torque limit: the string does not turn this step
                st.stalled = True
                rpm = 0.0
            else:
                # asked to stop, the drive lets the wound-up string go
                self._release_top_drive("rotary stopped")
        crew_free = not self.crew.busy
        st.block_mode = sp.block_speed is not None and crew_free and sp.on_bottom
        st.sliding = self._slide_mode = sliding
        wob_cap = self.max_wob  # the buckling limit of the mode just set
        if limits.wob_max is not None:
            wob_cap = min(wob_cap, limits.wob_max)
        wob_req = max(sp.wob, 0.0) if (sp.on_bottom and crew_free) else 0.0
        if wob_req > wob_cap and not st.block_mode:
            wob_req = wob_cap
            st.clipped.append("wob")
        st.rpm = rpm
        st.wob_request = wob_req
        self.rpm = rpm

    def _hydraulics(self, st: StepState) -> None:
        """What the pumps deliver against the standpipe pressure the flow needs.
        In: setpoints. Out: ``flow``, ``circulation``."""
        req = min(max(st.setpoints.flow_rate, 0.0), _MAX_FLOW_REQUEST)
        system, rop = self.circulation, self.rop
        # the pressures' terms alone: the step reads no section array, and a pump-limited
        # flow is a new rate every step (its arrays were half the stage's time)
        circ = system.terms(req, rop=rop, check=False)
        spp_req = circ.standpipe_pressure
        pumps = self.pumps
        if (
            spp_req <= pumps.max_pressure
            and spp_req * req <= pumps.max_power
            and req <= pumps.max_flow
        ):
            flow = req
        else:
            # searched from the last step's flow, which the limited flow stays close to
            flow, _ = pumps.limit_flow(
                req,
                lambda q: system.standpipe_pressure(q, rop=rop),
                near=self.flow,
                search=system.flow_search(rop),
                pressure=spp_req,
            )
            circ = system.terms(flow, rop=rop, check=False)
            st.clipped.append("flow")
        st.flow = flow
        st.circulation = circ
        self.flow = flow

    def _wob_transfer(self, st: StepState) -> None:
        """The WOB that reaches the bit: the string's compliance under the block, or the rig's
        own WOB control with the drill-off lag. In: block_mode, wob_request. Out: ``wob``
        (plant), ``on_bottom``."""
        dt = self.dt
        if st.block_mode:
            # the autodriller drives the block: the string is a spring between block and bit,
            # dWOB/dt = K_ax (v_block - ROP) (ROP of the previous step; K_ax dt dROP/dWOB is
            # below 0.2 for these strings, well inside explicit Euler's stability)
            v_block = max(st.setpoints.block_speed, 0.0)
            if self.bit_depth >= self.hole.depth - 1e-6:
                self.wob = max(self.wob + self.axial_stiffness * (v_block - self.rop) * dt, 0.0)
            else:  # still going down to tag bottom
                self.wob = 0.0
                self.bit_depth = min(self.bit_depth + max(v_block, 0.01) * dt, self.hole.depth)
            st.on_bottom = self.bit_depth >= self.hole.depth - 1e-6 and self.wob > 0
        else:
            st.on_bottom = self.bit_depth >= self.hole.depth - 1e-6 and st.wob_request > 0
            if self.bit_depth < self.hole.depth - 1e-6:
                # a bit off bottom carries no weight: picking up releases the WOB at once
                self.wob = 0.0
            else:
                target_wob = st.wob_request if st.on_bottom else 0.0
                self.wob += (target_wob - self.wob) * (1.0 - math.exp(-dt / DRILL_OFF_TIME))

    def _bit_rock(self, st: StepState) -> None:
        """Rock strength at the bottomhole pressure, the motor, the bit's ROP and TOB, and
        stick-slip. In: flow, circulation, rpm, wob. Out: ``rop``, ``bit_rpm``, ``ccs`` and
        the plant's ``tob``, ``motor_dp``, ``sss``."""
        dt = self.dt
        sp, circ, flow, rpm = st.setpoints, st.circulation, st.flow, st.rpm
        p_bottom, ccs = self._rock_at(circ)
        st.bottomhole_pressure = p_bottom
        st.ccs = ccs
        motor_rpm = 0.0
        if self.is_motor and flow > 0:
            self.motor_dp = self.motor.differential_pressure(self.tob) if self.wob > 0 else 0.0
            motor_rpm = self.motor.speed(
                min(flow, self.motor.max_flow),
                min(self.motor_dp, self.motor.stall_dp),
                self.motor_hours,
            )
            self.motor_hours += dt / 3600.0
        else:
            self.motor_dp = 0.0
        self.motor_rpm = motor_rpm
        st.motor_rpm = motor_rpm
        bit_rpm_mean = rpm + motor_rpm
        st.bit_rpm_mean = bit_rpm_mean
        # the stick-slip severity at the bit's speed: a motor turns the bit at rotary + motor
        # speed, and the bit's velocity weakening acts at that speed, where the friction curve
        # is flat (the motor's torque follows its dP, not the bit's speed). A string that
        # does not turn -- sliding, or standing under a stalled drive -- has no torsional
        # cycle driven from the surface
        self.sss = (
            self._severity(self.wob, rpm + motor_rpm, sp.soft_torque)
            if (st.on_bottom and not st.sliding and not st.stalled)
            else 0.0
        )
        rop, self.tob, st.whirl = self._bit_law(
            self.wob, bit_rpm_mean, ccs, flow, circ.bit, self.sss
        )
        if st.stalled and self.wob > 0.0:
            # what the bit would take if the string turned: whether the drive can turn it
            # (picked up, the bit keeps its load until the WOB has drilled off)
            st.tob_turning = self._bit_law(
                self.wob, st.rpm_request + motor_rpm, ccs, flow, circ.bit, 0.0
            )[1]
        if st.block_mode:
            # the bit drills what the rock gives at its WOB; the autodriller's ROP limiter
            # holds the average through the block, the rig does not clip the bit
            rop_cap = self.drawworks.max_block_speed
        else:
            rop_cap = min(sp.rop_max, st.limits.rop_max or math.inf, self.drawworks.max_block_speed)
        if rop > rop_cap:
            rop = rop_cap
            st.clipped.append("rop")
        st.rop = rop
        # the bit's speed oscillates at the string's first torsional mode with the severity's
        # amplitude. The MWD samples it at an instant of its own clock within the step, so a
        # once-a-step reading of a cycle shorter than two steps shows its amplitude at random
        # phases, not a stroboscopic alias of it
        w = 2.0 * math.pi * self.models.stick_slip_frequency
        instant = float(self.rng.random()) * self.dt
        phase = self._stick_slip_phase + w * instant
        self._stick_slip_phase = (self._stick_slip_phase + w * self.dt) % (2.0 * math.pi)
        st.bit_rpm = max(bit_rpm_mean * (1.0 + self.sss * math.sin(phase)), 0.0)

    def _rock_at(self, circ):
        """Bottomhole circulating pressure -- head + annular friction + cuttings load -- [Pa]
        and the formation's CCS under its overbalance [Pa], for a circulation solution."""
        f = self.formation
        p_bottom = (
            self.scenario.mud.density * G * self.tvd_bit
            + circ.annulus
            + circ.tool_joints_out
            + circ.cuttings
        )
        dp_over = max(p_bottom - f.pore_gradient * G * self.tvd_bit, 0.0)
        return p_bottom, ccs_unchecked(f.ucs, f.friction_angle, float(dp_over))

    def _bit_law(self, wob, bit_rpm, ccs, flow, bit_dp, sss):
        """ROP [m/s], TOB [N.m] and whirl severity [-] of the bit at a WOB, bit speed, CCS,
        flow and nozzle pressure drop, with the scenario's dysfunctions
        (:func:`drillsim.bit.dysfunction.bit_response`; all off: the DSATS model with wear
        scaling the efficiency)."""
        f = self.formation
        bit = self.scenario.bit
        dys = self.scenario.dysfunctions
        if dys.wear_flats:
            eff = bit.efficiency  # wear acts through the flats (bit.dysfunction)
        else:
            wear = 1.0 - (min(self.dull, 8.0) / 8.0) ** bit.wear_exponent
            eff = bit.efficiency * max(wear, 0.05)
        # Teale's thrust term kept (bit.models.drillbotics_bit_model): the rock's specific
        # energy is exactly CCS / efficiency. A WOB near the thrust that alone would crush the
        # rock (A CCS / eff, tens of MN for real rock) is held just under it.
        wob_crush = 0.99 * math.pi / 4.0 * bit.diameter**2 * ccs / eff
        mu = f.aggressiveness * bit.aggressiveness
        if not (wob > 1.0 and bit_rpm > 0):
            return 0.0, 0.0, 0.0
        if dys.founder or dys.whirl or dys.stick_slip or dys.wear_flats:
            founder = math.inf
            if dys.founder:
                hsi = flow * bit_dp / (math.pi / 4.0 * bit.diameter**2)
                founder = max(f.cleaning_rop * math.sqrt(hsi / HSI_REFERENCE), 1e-12)
            res = response_unchecked(
                min(wob, wob_crush),
                bit_rpm,
                ccs,
                mu,
                eff,
                bit.diameter,
                min(self.dull, 8.0),
                founder,
                f.whirl_rpm if dys.whirl else None,
                bit.stable_depth_of_cut,
                bit.whirl_rop_loss,
                sss if dys.stick_slip else 0.0,
                f.stick_slip_rop_loss,
                bit.wear_flat_area if dys.wear_flats else 0.0,
                bit.contact_friction,
            )
            return res.rop, res.tob, res.whirl
        rop, tob = drillbotics_si(
            mu, min(wob, wob_crush), bit_rpm, eff, bit.diameter, ccs, thrust_term=True
        )
        return rop, tob, 0.0

    def bit_response(
        self, wob: float, rpm: float, flow_rate: float | None = None, soft_torque: bool = False
    ) -> dict:
        """The bit's steady response at the bit's depth now, drilling at a WOB and RPM.

        What the bit-rock stage of a step gives once the WOB has settled: the CCS at the
        bottomhole circulating pressure of ``flow_rate``, the stick-slip severity of the string
        at this depth, the founder point of the nozzles' hydraulics, whirl and the wear flats
        of the bit's dull grade now (for the offline search of an optimum, or a drill-off
        test). A rotary BHA; the motor's speed is not added.

        Parameters
        ----------
        wob : float
            [N], >= 0.
        rpm : float
            [rev/min], >= 0.
        flow_rate : float, optional
            [m^3/s]; the roadmap's at this depth if None.
        soft_torque : bool
            The top drive runs soft torque.

        Returns
        -------
        dict
            ``rop`` [m/s], ``tob`` [N.m], ``mse`` [Pa], ``sss`` [-], ``whirl`` [-], ``ccs``
            [Pa], ``hsi`` [W/m^2].
        """
        from drillsim.indicators import mse_unchecked

        w = as_scalar("wob", wob, lo=0.0, hi=5e6, unit="N")
        n = as_scalar("rpm", rpm, lo=0.0, hi=1000.0, unit="rev/min")
        self._refresh()
        q = self.scenario.roadmap_at(self.hole.depth).flow_rate if flow_rate is None else flow_rate
        q = as_scalar("flow_rate", q, lo=0.0, hi=1.0, unit="m^3/s")
        circ = self.circulation.solve(q, rop=self.rop, check=False)
        ccs = self._rock_at(circ)[1]
        sss = self._severity(w, n, soft_torque)
        rop, tob, whirl = self._bit_law(w, n, ccs, q, circ.bit, sss)
        mse = mse_unchecked(w, n, tob, rop, self.scenario.bit.diameter) if rop > 0 else math.inf
        hsi = q * circ.bit / (math.pi / 4.0 * self.scenario.bit.diameter**2)
        return {
            "rop": rop,
            "tob": tob,
            "mse": mse,
            "sss": sss,
            "whirl": whirl,
            "ccs": ccs,
            "hsi": hsi,
        }

    def place(self, md: float, survey: Survey | None = None) -> None:
        """Put the bit on bottom of a hole drilled along the plan (or along ``survey``, a
        real well's path) to ``md`` [m] (below the start), at rest: for a test at a depth
        without drilling to it, or to replay a real well depth by depth."""
        d = as_scalar("md", md, lo=self.start_md, hi=self.total_depth, unit="m")
        path = self.plan.survey if survey is None else survey
        if d > path.md[-1] + 1e-6:
            raise ValueError(
                f"md ({d:.1f} m) is below the survey's last station ({path.md[-1]:.1f} m)"
            )
        grid = np.append(path.md[path.md < d], d)
        self.hole = Hole(path.interpolate(grid), self.total_depth)
        self.bit_depth = d
        self.crew = RigCrew(self.scenario, d, self.rng, self.events)
        self._progress = (d, self.t)
        self._bucket = None
        self._refresh()

    def _torque_drag(self, st: StepState) -> None:
        """Hookload and surface torque of the string with the bit's load (soft string).
        In: wob, tob, rpm, on_bottom. Out: ``hookload``, ``surface_torque``,
        ``torque_limit``."""
        rpm = st.rpm
        mode = "sliding" if st.sliding else ("drilling" if st.on_bottom else "rotating")
        if rpm <= 0 and mode == "rotating":
            mode = "pickup" if self.crew.stage == "pick_up" else "slackoff"
        if st.stalled:
            # the string stands: on bottom it is pushed down without turning (the axial
            # friction of sliding), and the drive holds its torque limit at the speed asked
            if st.on_bottom:
                mode = "sliding"
            hook_true, _ = self._loads(mode, self.wob, self.tob)
            t_lim = self.top_drive.torque_limit(st.rpm_request)
            surface_torque = t_lim
            st.clipped.append("torque")
            if _BREAKAWAY * self._turning_torque(st) <= t_lim:
                self._release_top_drive("the string's torque is under the drive's limit")
        else:
            hook_true, surface_torque = self._loads(mode, self.wob, self.tob)
            surface_torque += _mud_drag(self.bit_depth, rpm)
            if rpm <= 0:
                surface_torque = 0.0
            t_lim = self.top_drive.torque_limit(rpm)
            if surface_torque > t_lim:  # only turning: the limit is positive
                st.clipped.append("torque")
                # the drive cannot give the torque the string needs: it stalls. This step
                # it turned at its limit; from the next one it stands (see _equipment) until
                # the torque the string needs is under the limit
                self._stall_top_drive(surface_torque, t_lim, rpm)
                surface_torque = t_lim
        makeup = self.makeup_torque
        if makeup is not None and (surface_torque > makeup or self._over_makeup):
            self._connections(surface_torque, makeup)
        st.rotating_weight = self.models.rotating_weight
        if self.crew.stage == "slips":
            # the string hangs in the slips, not on the hook: the hook carries only the
            # travelling equipment, which the deadline reading zeroes out
            hook_true = 0.0
        st.hookload = hook_true
        st.surface_torque = surface_torque
        # the hard limit a run counts violations against: the drive's at this speed, or the
        # tool joints' make-up torque where that is lower
        st.torque_limit = t_lim if makeup is None or makeup >= t_lim else makeup

    def _hole_extension(self, st: StepState) -> None:
        """On bottom the bit advances and the hole bends as the BHA and the rock make it (and
        the bit wears); off bottom the block moves. In: rop, on_bottom, setpoints. Out: the
        plant's hole, bit depth, dull grade, ``rop``; the clock advances."""
        dt = self.dt
        if st.on_bottom:
            ds = st.rop * dt
            self._extend(ds, st.setpoints, st.sliding, st.stalled)
            self.bit_depth = self.hole.depth
            f = self.formation
            bit = self.scenario.bit
            rate = bit.wear_coefficient * f.abrasiveness * (f.ucs / 100e6)
            if self.scenario.dysfunctions.impact_wear:
                # stick-slip and whirl break cutters (bit.dysfunction.impact_wear_factor)
                rate *= 1.0 + bit.impact_wear * (min(self.sss, 1.5) + st.whirl)
            self.dull += rate * ds
        else:
            self._move_block(st.setpoints, dt)
        self.rop = st.rop if st.on_bottom else 0.0
        self.t += dt

    def _sensors(self, st: StepState) -> None:
        """What the rig's sensors and the MWD read, and the truth beside it; TD and the time
        limit. In: everything above. Out: the step's Measurements and :attr:`truth`."""
        rpm, flow = st.rpm, st.flow
        on_bottom = st.on_bottom
        # the deadline sensor reads through the sheaves in the direction the line runs: down
        # on bottom and going to bottom, up picking up, neither at rest
        moved = self.bit_depth - st.bit_depth_start
        if on_bottom or moved > 1e-9:
            direction = "lowering"
        elif moved < -1e-9:
            direction = "hoisting"
        else:
            direction = "static"
        hook_true = st.hookload
        # the deadline reading (drillsim.mechanics.deadline_hookload), the line sums computed
        # once per direction
        dw = self.drawworks
        hook_ind = deadline_reading(
            max(hook_true, 0.0), dw.lines, self._line_sums[direction], dw.travelling_weight
        )
        s = self.sensors
        t = self.t
        pumps_on = flow >= self._mwd_min_flow  # the MWD's pulses have the flow they need
        # the noise of every channel read this step in one draw of the run's generator, taken
        # by the readings in the order they are read (the numbers a draw each would give)
        turning = rpm > 0 or st.stalled  # a stalled drive's torque and speed are read
        key = (turning, flow > 0, pumps_on)
        n = self._noise_draws.get(key)
        if n is None:
            n = self._noise_draws[key] = sum(s[c].noisy for c in _channels_read(*key))
        draws = draw_noise(self.rng, n)
        hookload = s["hookload"].read(t, hook_ind, draws)
        wob_surface = max(st.rotating_weight - hook_true, 0.0)
        spp_true = st.circulation.standpipe_pressure if flow > 0 else 0.0
        mwd_depth = max(self.hole.depth - self.scenario.sensors.mwd_bit_to_sensor, 0.0)
        surface_torque = st.surface_torque
        # the channels in _channels_read's order
        meas = Measurements(
            time=t,
            rig_state=self._state_code(on_bottom, st.sliding),
            hookload=hookload,
            surface_torque=(
                max(s["torque"].read(t, surface_torque, draws), 0.0) if turning else 0.0
            ),
            surface_rpm=max(s["rpm"].read(t, rpm, draws), 0.0) if turning else 0.0,
            spp=s["spp"].read(t, spp_true, draws) if flow > 0 else 0.0,
            flow_in=max(s["flow_in"].read(t, flow, draws), 0.0) if flow > 0 else 0.0,
            flow_out=max(s["flow_out"].read(t, flow, draws), 0.0) if flow > 0 else 0.0,
            block_position=s["block"].read(t, self._block_position(), draws),
            bit_depth=self.bit_depth,
            hole_depth=self.hole.depth,
            rop=self.rop,
            wob=wob_surface,
            mwd_depth=mwd_depth,
            # the MWD's four channels are read last, below, with the pumps on
            mwd_inc=math.nan,
            mwd_azi=math.nan,
            mwd_toolface=math.nan,
            mwd_bit_rpm=math.nan,
            surveys=self.crew.due_surveys(t),
            clipped=tuple(st.clipped),
        )
        if pumps_on:
            inc_s, azi_s = self.hole.inc_azi_at(mwd_depth)
            inc_r, azi_r, tf_r, rpm_r = s["mwd"].read(
                t, (inc_s, azi_s, self.toolface, st.bit_rpm), draws
            )
            meas.mwd_inc = inc_r
            meas.mwd_azi = azi_r % 360.0
            meas.mwd_toolface = tf_r % 360.0
            meas.mwd_bit_rpm = max(rpm_r, 0.0)
        if next(draws, None) is not None:  # a channel list out of step with the readings
            raise RuntimeError("the step drew more sensor noise than its readings took")
        inc, azi = self.hole.inc_azi
        pos = self.hole.xyz
        self.truth = {
            "wob": self.wob,
            "tob": self.tob,
            "bit_rpm": st.bit_rpm,
            "bit_rpm_mean": st.bit_rpm_mean,
            "motor_dp": self.motor_dp,
            "motor_rpm": st.motor_rpm,
            "hookload": hook_true,
            "surface_torque": surface_torque,
            "spp": spp_true,
            "ecd": st.bottomhole_pressure / (G * self.tvd_bit),
            "sss": self.sss,
            "ccs": st.ccs,
            "dull_grade": self.dull,
            "inc": inc,
            "azi": azi,
            "tvd": pos[2],
            "north": pos[0],
            "east": pos[1],
            "toolface": self.toolface,
            "steering_ratio": st.setpoints.steering_ratio,
            "max_wob": self.max_wob,
            "torque_limit": st.torque_limit,
            "flow": flow,
            "rpm": rpm,
        }
        # well control: the bottomhole pressure under the formation's pore pressure lets the
        # well flow -- a severity-3 alarm on entering that state, an event on leaving it
        pore = self.formation.pore_gradient * G * self.tvd_bit
        under = st.bottomhole_pressure < pore
        if under != self._underbalanced:
            self._underbalanced = under
            if under:
                self.events.append(
                    (
                        t,
                        "alarm",
                        f"severity 3: well control -- bottomhole pressure "
                        f"{st.bottomhole_pressure / 1e5:.1f} bar under the pore pressure "
                        f"{pore / 1e5:.1f} bar of {self.formation.name} at "
                        f"{self.tvd_bit:.0f} m TVD",
                    )
                )
            else:
                self.events.append((t, "well_control", "bottomhole pressure above pore again"))
        if self.hole.depth >= self.total_depth - 1e-6 and not self.crew.busy:
            self.done = True
            meas.done = True
            meas.rig_state = RigState.FINISHED
            self.events.append((self.t, "td", f"TD reached at {self.hole.depth:.1f} m MD"))
        if t >= self.scenario.simulation.max_time:
            self.done = True
            meas.done = True
            self.events.append((self.t, "timeout", "simulation.max_time reached before TD"))
        # a rig that cannot drill (pumps, top drive or a controller that never goes to bottom)
        # would otherwise grind on to max_time: the run ends, and says what held it
        depth = self.hole.depth
        if depth >= self._progress[0] + STALL_PROGRESS:
            self._progress = (depth, t)
        elif self._stall_time is not None and t - self._progress[1] >= self._stall_time:
            if not self.done:
                self.done = True
                self.stalled = True
                meas.done = True
                limits = ", ".join(st.clipped) or "none"
                self.events.append(
                    (
                        t,
                        "stalled",
                        f"under {STALL_PROGRESS:g} m of new hole in {self._stall_time / 3600:g} h "
                        f"(simulation.stall_time): hole at {depth:.1f} m MD, bit at "
                        f"{self.bit_depth:.1f} m, WOB {self.wob / 1e3:.1f} kN, "
                        f"{rpm:.0f} rev/min, flow {flow * 60e3:,.0f} L/min, ROP "
                        f"{self.rop * 3600:.3g} m/h; the rig could not deliver: {limits}",
                    )
                )
        self._last_meas = meas

    # -- pieces of the stages -----------------------------------------------------------------
    def _turning_torque(self, st: StepState) -> float:
        """The surface torque [N.m] the string would need to turn at the speed asked, with
        the bit's load now (drilling while the bit carries weight, rotating off bottom, the
        mud's drag)."""
        if self.wob > 0.0:
            torque = self._loads("drilling", self.wob, st.tob_turning)[1]
        else:
            torque = self._loads("rotating", 0.0, 0.0)[1]
        return torque + _mud_drag(self.bit_depth, st.rpm_request)

    def _stall_top_drive(self, needed: float, limit: float, rpm: float) -> None:
        """The top drive stalls: an alarm with what the string needed and the drive had."""
        self.top_drive_stalled = True
        if self.is_motor:
            # a rotating string stops where the torque left it: at a toolface no one chose
            self.toolface = float(self.rng.uniform(0.0, 360.0))
        t_end = self.t + self.dt  # the event is the step's, stamped at its end as the others
        self._stall_start = t_end
        self.events.append(
            (
                t_end,
                "alarm",
                f"severity 3: top drive stalled -- the string needs {needed / 1e3:.2f} kN.m at "
                f"{rpm:.0f} rev/min, over the drive's {limit / 1e3:.2f} kN.m; it stands "
                f"until the torque comes under its limit (less WOB, or off bottom)",
            )
        )

    def _connections(self, torque: float, makeup: float) -> None:
        """The surface torque over the tool joints' make-up torque: a severity-2 alarm on
        going over, an event once it has stayed under 95 % of it for a minute (the
        hysteresis and the off-delay keep a torque that swings about the make-up, or a
        limiter that overshoots it now and then, from saying so every swing)."""
        t_end = self.t + self.dt
        if torque >= _MAKEUP_HYSTERESIS * makeup:
            self._makeup_clear_since = None
        if not self._over_makeup and torque > makeup:
            self._over_makeup = True
            self.events.append(
                (
                    t_end,
                    "alarm",
                    f"severity 2: surface torque {torque / 1e3:.1f} kN.m over the tool joints' "
                    f"make-up torque {makeup / 1e3:.1f} kN.m: the connections are turned past "
                    "their make-up (less WOB or RPM, or a drive torque limit under it)",
                )
            )
        elif self._over_makeup and torque < _MAKEUP_HYSTERESIS * makeup:
            if self._makeup_clear_since is None:
                self._makeup_clear_since = self.t
            if t_end - self._makeup_clear_since < _MAKEUP_CLEAR_TIME:
                return
            self._over_makeup = False
            self._makeup_clear_since = None
            self.events.append(
                (t_end, "connections", "surface torque back under the tool joints' make-up")
            )

    def _release_top_drive(self, why: str) -> None:
        """The stall is over: the drive turns the string again from the next step."""
        self.top_drive_stalled = False
        t_end = self.t + self.dt
        self.events.append(
            (
                t_end,
                "top_drive",
                f"top drive turning again after {t_end - self._stall_start:.0f} s stalled: {why}",
            )
        )

    def _loads(self, mode, wob, tob):
        """Hookload [N] and surface torque [N.m] of the soft-string model in a mode."""
        return _loads(self.models.td_geometry, self.models.td_properties, mode, wob, tob)

    def _state_code(self, on_bottom, sliding) -> RigState:
        if self.crew.busy:
            return self.crew.state
        if on_bottom:
            return RigState.SLIDING if sliding else RigState.ROTATING
        return RigState.OFF_BOTTOM

    def _block_position(self):
        stand = self.scenario.rig.drawworks.stand_length
        return max(stand + _BLOCK_HEADROOM - (self.bit_depth - self.crew.stand_start), 0.0)

    def _move_block(self, sp, dt):
        v = self.drawworks.max_block_speed * _BLOCK_SHARE
        stage = self.crew.stage
        if stage not in (None, "pick_up", "to_bottom"):
            return  # in slips or circulating at the connection: the block stands still
        if (stage is None and sp.on_bottom) or stage == "to_bottom":
            self.bit_depth = min(self.bit_depth + v * dt, self.hole.depth)
        else:  # picking up, or held off bottom
            self.bit_depth = max(self.bit_depth - v * dt, self.hole.depth - _PICK_UP)

    def windup(self) -> float:
        """Twist of the string under the motor's reactive torque while sliding [deg].

        ``Theta = T L / (G J)`` of the drill pipe (seed 9.1) with ``T`` the torque on bit: the
        motor turns the bit to the right and twists the string to the left, so the toolface
        at the bit lags the one set at the surface by ``Theta`` (the string's static friction
        is neglected -- the upper bound of the offset).
        """
        pipe = self.string.components[-1]
        length = max(self.hole.depth - self.string.bha_length, 0.0)
        return torsional_windup(self.tob, length, pipe.material.shear_modulus, pipe.polar_moment)

    def _extend(self, ds, sp, sliding, stalled):
        """Grow the hole by ``ds`` [m] from the bit, bending as the BHA, bit and rock make it."""
        if ds <= 0:
            return
        if stalled and self.is_motor:
            # the top drive stands and the motor still turns the bit: the bent housing no
            # longer turns with the string, so the hole builds at the motor's dogleg capacity
            # towards the toolface where the string stopped (drawn when it stalled), as when
            # sliding -- but nobody orients it: it holds until the string turns again
            ratio = 1.0
        else:
            lag = self.toolface_lag
            demand = sp.toolface
            if self.is_motor and sliding:
                demand = (demand - self.windup()) % 360.0  # the reactive torque twists it back
            err = (demand - self.toolface + 180.0) % 360.0 - 180.0
            self.toolface = (self.toolface + err * (1.0 - math.exp(-self.dt / lag))) % 360.0
            if self.is_motor:
                ratio = 1.0 if sliding else 0.0
            else:
                ratio = min(max(sp.steering_ratio, 0.0), 1.0)
        # seed 8's tool response in vector form; a drop tendency of 0.1 deg/30 m sin(inc)
        self.hole.extend(ds, ratio, self.dls_max, self.toolface, self.formation.walk_rate, _DROP)

    # -- results -----------------------------------------------------------------------------
    def drilled_survey(self) -> Survey:
        """The hole as drilled (truth), stations every metre."""
        return self.hole.survey(f"{self.scenario.name} drilled")

    def tortuosity(self) -> float:
        """Mean absolute deviation of the drilled DLS from the plan's [deg/30 m].

        Both are taken over the same 30 m courses of the section drilled (from the shoe to
        the bit): a well that follows its plan exactly scores 0, one that zig-zags about it
        scores the mean extra curvature it put in the hole.
        """
        # the last station can lie up to a station spacing behind the bit (a run stopped
        # between stations): the courses end at the last station, not at the bit
        sv = self.drilled_survey()
        end = min(float(sv.md[-1]), self.total_depth)
        if end - self.start_md < 60.0:
            return 0.0
        md = np.arange(self.start_md, end, 30.0)
        drilled = sv.interpolate(md)
        planned = self.plan.survey.interpolate(md)
        d = minimum_curvature(md, drilled.inc, drilled.azi).dls[1:]
        p = minimum_curvature(md, planned.inc, planned.azi).dls[1:]
        return float(np.mean(np.abs(d - p)))

    def miss_distances(self) -> list[tuple[str, float]]:
        """Closest approach of the drilled hole to each target centre [m]."""
        sv = self.drilled_survey()
        fine = sv.resample(1.0)
        pts = fine.positions
        return [
            (t.name, float(np.min(np.linalg.norm(pts - t.position, axis=1)))) for t in self.targets
        ]
