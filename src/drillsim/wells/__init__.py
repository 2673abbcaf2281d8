"""Built-in wells: complete, realistic cases to learn from, test against and start from."""

from drillsim.wells.default import BuiltinWell, default_well

__all__ = ["BuiltinWell", "default_well"]
