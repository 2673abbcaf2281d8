"""A real well's WITSML tree becomes a scenario that validates and drills: Volve 15/9-F-9."""

import numpy as np
import pytest
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.io.witsml import read_witsml_trajectory
from drillsim.io.witsml_scenario import scenario_from_witsml
from drillsim.runner import make_runner
from drillsim.scenario import assemble, load_scenario
from tests.conftest import SHARED_DATA

F9 = SHARED_DATA / "volve" / "15_9-F-9"
pytestmark = pytest.mark.skipif(
    not F9.is_dir(),
    reason=f"the Volve WITSML tree is absent at {F9} (../shared/data or DRILLSIM_SHARED_DATA)",
)


def test_f9_becomes_a_scenario_that_validates_and_drills(tmp_path):
    data, notes = scenario_from_witsml(F9)
    sc = load_scenario(data)
    w = assemble(sc)
    real = read_witsml_trajectory(F9 / "trajectory" / "1.xml")
    # the hole is the tree's: the 9 5/8 in casing's shoe at 941 m, a 6 5/8 in open hole
    assert w.start_md == pytest.approx(941.0)
    assert sc.bit.diameter == pytest.approx(0.168275, abs=1e-6)
    # the plan goes through the real well: within the targets' 10 m radius at the shoe and TD
    for md in (941.0, float(real.md[-1])):
        p = real.interpolate([md])
        q = w.plan.survey
        d = np.min(np.hypot(np.hypot(q.north - p.north[0], q.east - p.east[0]), q.tvd - p.tvd[0]))
        assert d < 10.0, (md, d)
    # what the tree lacks is listed
    text = " ".join(notes)
    for what in ("BHA", "formations", "mud", "roadmap"):
        assert what in text, what
    r = make_runner(sc, tmp_path)
    r.start()
    for _ in range(2000):
        r.step()
    assert r.simulator.hole_depth > 941.5  # it drills below the shoe
    r.finish()


def test_the_command_writes_a_valid_scenario(tmp_path):
    out = tmp_path / "f9.yaml"
    res = CliRunner().invoke(app, ["scenario", "from-witsml", str(F9), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "taken from the defaults" in res.output
    res = CliRunner().invoke(app, ["scenario", "validate", str(out)])
    assert res.exit_code == 0 and "valid scenario" in " ".join(res.output.split())
