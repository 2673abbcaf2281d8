"""What happens at the bottom of the hole: bit-rock models, rock strength, motor, bit walk."""

from drillsim.bit.models import (
    DrillboticsBitResult,
    aggressivity_rop,
    bit_wear_increment,
    drillbotics_bit_model,
    motor_bit_torque,
    mse_rop,
    pessier_torque,
    wear_function,
    worn_bit_torque,
)
from drillsim.bit.motor import MudMotor
from drillsim.bit.rock import akbari_mse, confined_compressive_strength
from drillsim.bit.steerability import bit_walk, cutting_structure_walk, torsional_windup

__all__ = [
    "DrillboticsBitResult",
    "MudMotor",
    "aggressivity_rop",
    "akbari_mse",
    "bit_walk",
    "bit_wear_increment",
    "confined_compressive_strength",
    "cutting_structure_walk",
    "drillbotics_bit_model",
    "motor_bit_torque",
    "mse_rop",
    "pessier_torque",
    "torsional_windup",
    "wear_function",
    "worn_bit_torque",
]
