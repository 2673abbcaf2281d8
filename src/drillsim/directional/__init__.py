"""Directional drilling: BHA tendency (seed 4)."""

from drillsim.directional.tendency import (
    bent_motor_build_rate,
    point_the_bit_dls,
    point_the_bit_side_force,
    push_the_bit_dls,
    push_the_bit_max_dls,
    push_the_bit_side_force,
    rss_tilt,
)

__all__ = [
    "bent_motor_build_rate",
    "point_the_bit_dls",
    "point_the_bit_side_force",
    "push_the_bit_dls",
    "push_the_bit_max_dls",
    "push_the_bit_side_force",
    "rss_tilt",
]
