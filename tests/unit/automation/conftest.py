"""Shared cases of the automation tests."""

from types import SimpleNamespace

import pytest


@pytest.fixture(scope="module")
def motor_under_plan():
    """The bent-motor well surveyed along its plan to 1,990 m MD, its last station 3 deg of
    inclination under the plan (the pursuit slides to build): ``scenario``, ``well``,
    ``stations`` (``(md, inc, azi, accepted)``) and the last station's ``md``, ``inc``,
    ``azi`` [m, deg]."""
    from drillsim.scenario import assemble, load_scenario

    sc = load_scenario("bent-motor")
    well = assemble(sc)
    sv = well.plan.survey.resample(30.0)
    stations = [
        (float(md), float(i), float(a), True)
        for md, i, a in zip(sv.md, sv.inc, sv.azi, strict=True)
        if md < 1990.0
    ]
    md, inc, azi, _ = stations[-1]
    inc -= 3.0
    stations[-1] = (md, inc, azi, True)
    return SimpleNamespace(scenario=sc, well=well, stations=stations, md=md, inc=inc, azi=azi)
