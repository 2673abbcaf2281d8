"""The built-in wells, built from their scenarios: the default is a 3D directional well through
three targets, about 3,300 m MD.

Vertical to a kick-off at 600 m, a 3 deg/30 m build and turn to 37 deg towards the first
target, a second build and turn to 61 deg, then a drop back towards vertical into the third
target -- the build, turn and drop of a typical North Sea development well. 9 5/8 in casing to
1,200 m, 8 1/2 in open hole below, a 1.25 sg water-based mud, a push-the-bit RSS BHA and 5 in
drill pipe.
"""

from __future__ import annotations

from dataclasses import dataclass

from drillsim.drillstring import Component, DrillString
from drillsim.formation import Formation, formation_at
from drillsim.trajectory import Target, TieIn, WellPlan, plan_trajectory
from drillsim.units import parse_quantity as q
from drillsim.wellbore import HoleSection, Wellbore

__all__ = ["BuiltinWell", "default_well"]


@dataclass(frozen=True, eq=False)
class BuiltinWell:
    """A complete well case: plan, hole, string and mud."""

    name: str
    plan: WellPlan
    wellbore: Wellbore
    string: DrillString
    mud_density: float  # [kg/m^3]
    dls_max: float  # [deg/30 m]
    bit_diameter: float  # [m]
    formations: tuple[Formation, ...] = ()
    bit_aggressiveness: float = 0.8  # Drillbotics bit model [-]
    bit_efficiency: float = 0.35  # mechanical efficiency at the bit [-]
    fann: tuple[tuple[float, float], ...] = ()  # (rev/min, dial deg) of the mud
    nozzle_diameters: tuple[float, ...] = ()  # [m]
    flow_rate: float = 0.0  # drilling flow rate [m^3/s]
    drive_pressure_drop: float = 0.0  # RSS or motor pressure drop [Pa]
    cuttings_density: float = 2600.0  # [kg/m^3]

    @property
    def bingham(self):
        """Bingham-plastic rheology from the 600/300 readings."""
        from drillsim.hydraulics import BinghamPlastic

        f = dict(self.fann)
        return BinghamPlastic.from_fann(f[600.0], f[300.0])

    @property
    def herschel_bulkley(self):
        """Herschel-Bulkley rheology fitted to all readings."""
        from drillsim.hydraulics import HerschelBulkley

        return HerschelBulkley.from_fann(dict(self.fann))

    def formation_at(self, tvd: float) -> Formation:
        """The formation at a true vertical depth [m]."""
        return formation_at(self.formations, tvd)


def build_well(scenario) -> BuiltinWell:
    """The well of a scenario -- plan, hole, string, mud, formations -- for the analyses.

    The simulator builds its well the same way, so an analysis and a run of one scenario
    describe the same well. The deepest hole section is extended to below the planned TD.
    """
    from drillsim.scenario import load_scenario

    sc = load_scenario(scenario)
    w = sc.well
    ti = w.tie_in
    targets = [Target(t.tvd, t.north, t.east, t.radius, t.name) for t in w.targets]
    plan = plan_trajectory(
        TieIn(ti.md, ti.tvd, ti.north, ti.east, ti.inc, ti.azi),
        targets,
        w.dls_max,
        hold_before=w.kickoff_md,
        hold_after=w.hold_after,
        step=10.0,
        name=f"{sc.name} plan",
    )
    last = len(sc.hole) - 1
    wellbore = Wellbore(
        tuple(
            HoleSection(
                h.top,
                max(h.bottom, plan.total_depth + 100.0) if i == last else h.bottom,
                h.diameter,
                h.cased,
                h.friction,
                h.name,
            )
            for i, h in enumerate(sc.hole)
        )
    )
    kinds = {"drill_pipe": "drill_pipe", "bit": "bit", "collar": "collar", "hwdp": "hwdp"}
    string = DrillString(
        tuple(
            Component(
                kinds.get(c.kind, "bha"),
                c.od,
                c.id,
                c.length,
                c.linear_weight,
                c.tool_joint_od,
                c.tool_joint_id,
                c.tool_joint_length,
                name=c.name or c.kind,
            )
            for c in sc.drill_string.components
        ),
        name=f"{sc.name} string",
    )
    formations = tuple(
        Formation(
            f.name,
            f.top_tvd,
            f.ucs,
            f.friction_angle,
            f.pore_gradient,
            f.fracture_gradient,
            f.aggressiveness,
            f.abrasiveness,
            f.walk_rate,
        )
        for f in sc.formations
    )
    drive = 0.0 if sc.drill_string.bha.type == "bent_motor" else q("350 psi", "pressure")
    return BuiltinWell(
        sc.name,
        plan,
        wellbore,
        string,
        sc.mud.density,
        w.dls_max,
        sc.bit.diameter,
        formations,
        bit_aggressiveness=sc.bit.aggressiveness,
        bit_efficiency=sc.bit.efficiency,
        fann=tuple(sorted(sc.mud.fann.items(), reverse=True)),
        nozzle_diameters=tuple(sc.bit.nozzles),
        flow_rate=sc.roadmap[0].flow_rate,
        drive_pressure_drop=drive,
        cuttings_density=sc.mud.cuttings_density,
    )


def default_well() -> BuiltinWell:
    """The well of the built-in ``default`` scenario (see the module docstring)."""
    return build_well("default")
