"""The built-in default well: a 3D directional well through three targets, about 3,300 m MD.

Vertical to a kick-off at 600 m, a 3 deg/30 m build and turn to 37 deg towards the first
target, a second build and turn to 61 deg, then a drop back towards vertical into the third
target -- the build, turn and drop of a typical North Sea development well. 9 5/8 in casing to
1,200 m, 8 1/2 in open hole below, a 1.25 sg water-based mud, a push-the-bit RSS BHA and 5 in
drill pipe.
"""

from __future__ import annotations

from dataclasses import dataclass

from drillsim.drillstring import Component, DrillString
from drillsim.formation import Formation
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
        current = self.formations[0]
        for f in self.formations:
            if f.top_tvd <= tvd:
                current = f
        return current


def default_well() -> BuiltinWell:
    """The default well (see the module docstring)."""
    targets = [
        Target(1500.0, 500.0, 200.0, radius=15.0, name="T1"),
        Target(2050.0, 1250.0, 650.0, radius=15.0, name="T2"),
        Target(2500.0, 1500.0, 800.0, radius=15.0, name="T3"),
    ]
    dls_max = 3.0
    plan = plan_trajectory(
        TieIn(), targets, dls_max, hold_before=600.0, hold_after=60.0, name="default plan"
    )
    bit = q("8.5 in", "diameter")
    wellbore = Wellbore(
        (
            HoleSection(
                0.0, 1200.0, q("8.681 in", "diameter"), True, 0.22, "9 5/8 in 47 ppf casing"
            ),
            HoleSection(1200.0, 5000.0, bit, False, 0.30, "8 1/2 in open hole"),
        )
    )
    lbf_ft = "linear_weight"
    string = DrillString(
        (
            Component(
                "bit", bit, q("2 in", "diameter"), 0.3, q("150 lbf/ft", lbf_ft), name="PDC bit"
            ),
            Component(
                "bha",
                q("6.75 in", "diameter"),
                q("2.25 in", "diameter"),
                4.5,
                q("100 lbf/ft", lbf_ft),
                name="push-the-bit RSS",
            ),
            Component(
                "bha",
                q("6.75 in", "diameter"),
                q("2.8125 in", "diameter"),
                18.0,
                q("100 lbf/ft", lbf_ft),
                name="MWD/LWD",
            ),
            Component(
                "collar",
                q("6.5 in", "diameter"),
                q("2.8125 in", "diameter"),
                56.0,
                q("91 lbf/ft", lbf_ft),
                name="6 1/2 in drill collars",
            ),
            Component(
                "hwdp",
                q("5 in", "diameter"),
                q("3 in", "diameter"),
                140.0,
                q("49.3 lbf/ft", lbf_ft),
                tool_joint_od=q("6.625 in", "diameter"),
                tool_joint_length=1.2,
                name="5 in HWDP",
            ),
            Component(
                "drill_pipe",
                q("5 in", "diameter"),
                q("4.276 in", "diameter"),
                3000.0,
                q("22.6 lbf/ft", lbf_ft),
                tool_joint_od=q("6.625 in", "diameter"),
                tool_joint_id=q("3.25 in", "diameter"),
                tool_joint_length=0.8,
                name="5 in 19.5 ppf S-135 drill pipe",
            ),
        ),
        name="8 1/2 in RSS string",
    )
    formations = (
        Formation("Nordland shale", 0.0, 15e6, 20.0, 1030.0, 1550.0, 1.2, 0.5, 0.0),
        Formation("Hordaland claystone", 800.0, 30e6, 24.0, 1050.0, 1650.0, 1.0, 0.8, 0.2),
        Formation("Balder tuff", 1600.0, 55e6, 30.0, 1080.0, 1750.0, 0.8, 1.5, -0.3),
        Formation("Heimdal sandstone", 2100.0, 70e6, 34.0, 1150.0, 1850.0, 0.9, 2.5, 0.4),
    )
    return BuiltinWell(
        "default",
        plan,
        wellbore,
        string,
        q("1.25 sg", "density"),
        dls_max,
        bit,
        formations,
        fann=((600.0, 55.0), (300.0, 35.0), (200.0, 28.0), (100.0, 20.0), (6.0, 8.0), (3.0, 7.0)),
        nozzle_diameters=(q("13/32 in", "diameter"),) * 5,
        flow_rate=q("2200 L/min", "flow_rate"),
        drive_pressure_drop=q("350 psi", "pressure"),
    )
