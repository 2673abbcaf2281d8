"""Hydraulics: Bingham circulating losses, SPP and ECD (seed 5), surge and swab (seed 6), bit
hydraulics and hole cleaning."""

from drillsim.hydraulics.bingham import (
    BinghamFlow,
    bingham_annulus_flow,
    bingham_annulus_pressure_loss,
    bingham_pipe_flow,
    bingham_pipe_pressure_loss,
    buckingham_reiner_wall_stress,
    slot_wall_stress,
)
from drillsim.hydraulics.bit_hydraulics import (
    NozzleChoice,
    bit_hydraulic_power,
    hydraulic_power_per_area,
    jet_impact_force,
    nozzle_sizes,
    optimum_nozzles,
)
from drillsim.hydraulics.circulation import (
    CirculatingSystem,
    CirculationResult,
    CirculationTerms,
    SurfaceEquipment,
    bit_nozzle_pressure_drop,
    cuttings_concentration,
    cuttings_hydrostatic,
    total_flow_area,
)
from drillsim.hydraulics.hole_cleaning import (
    HoleCleaning,
    cuttings_friction_factor,
    cuttings_slip_velocity,
    inclination_factor,
    minimum_flow_rate,
)
from drillsim.hydraulics.rheology import BinghamPlastic, HerschelBulkley
from drillsim.hydraulics.surge_swab import (
    TrippingCase,
    TrippingCheck,
    geometric_parameters,
    newtonian_annulus_surge_gradient,
    open_end_flow_split,
    safe_tripping_speed,
    surge_swab_pressure,
    tripping_check,
)

__all__ = [
    "BinghamFlow",
    "BinghamPlastic",
    "CirculatingSystem",
    "CirculationResult",
    "CirculationTerms",
    "HerschelBulkley",
    "HoleCleaning",
    "NozzleChoice",
    "SurfaceEquipment",
    "TrippingCase",
    "TrippingCheck",
    "bingham_annulus_flow",
    "bingham_annulus_pressure_loss",
    "bingham_pipe_flow",
    "bingham_pipe_pressure_loss",
    "bit_hydraulic_power",
    "bit_nozzle_pressure_drop",
    "buckingham_reiner_wall_stress",
    "cuttings_concentration",
    "cuttings_friction_factor",
    "cuttings_hydrostatic",
    "cuttings_slip_velocity",
    "geometric_parameters",
    "hydraulic_power_per_area",
    "inclination_factor",
    "jet_impact_force",
    "minimum_flow_rate",
    "newtonian_annulus_surge_gradient",
    "nozzle_sizes",
    "open_end_flow_split",
    "optimum_nozzles",
    "safe_tripping_speed",
    "slot_wall_stress",
    "surge_swab_pressure",
    "total_flow_area",
    "tripping_check",
]
