"""The display's session: screen data, the driller's changes, their refusals and records."""

import math
import time

import numpy as np
import pytest

pytest.importorskip("fastapi", reason="the display needs the 'display' extra")

from drillsim import units
from drillsim.display.session import (
    LiveSession,
    OperatorError,
    ReplaySession,
    alarm_severity,
    dls_to_target,
    unit_table,
)
from drillsim.runner import make_runner
from drillsim.store import RunStore


@pytest.fixture(scope="module")
def live(tmp_path_factory, until):
    store = tmp_path_factory.mktemp("display-store")
    s = LiveSession(make_runner("short", store), speed=400.0)
    s.start()
    s.wait_started()
    until(lambda: s.snapshot().get("run", {}).get("rig_state") == 1)  # drilling
    yield s
    s.close()


def test_dls_to_target_is_the_arc_through_the_target():
    # a quarter circle of radius 100 m: from vertical to horizontal over (100 m east, 100 m
    # down); DLS = 30 x 180 / (pi x 100) by the definition of the dogleg per 30 m
    assert dls_to_target([0, 0, 0], [0, 0, 1], [0, 100.0, 100.0]) == pytest.approx(
        30 * 180 / (math.pi * 100), rel=1e-12
    )
    # straight ahead: no dogleg needed
    assert dls_to_target([0, 0, 0], [0, 0, 2.0], [0, 0, 500.0]) == 0.0
    # a radius-R circle through a chord at angle a to the tangent: R = c / (2 sin a)
    a, c = math.radians(10.0), 300.0
    tgt = [c * math.sin(a), 0.0, c * math.cos(a)]
    assert dls_to_target([0, 0, 0], [0, 0, 1], tgt) == pytest.approx(
        30 * 180 / (math.pi * c / (2 * math.sin(a))), rel=1e-9
    )


def test_unit_table_uses_the_units_layer():
    field = unit_table("field")
    assert field["hookload"]["unit"] == units.unit_for("force", "field") == "klbf"
    # 1 klbf = 4448.2216 N (NIST SP 811: 1 lbf = 4.4482216152605 N)
    assert 4448.2216 * field["hookload"]["factor"] == pytest.approx(1.0, rel=1e-6)
    assert unit_table("metric")["rop"]["factor"] == pytest.approx(3600.0)  # m/s to m/h
    with pytest.raises(OperatorError, match="units must be one of"):
        unit_table("imperial-ish")


def test_alarm_severity_reads_the_event():
    assert alarm_severity("alarm", "severity 3: buckling detected") == 3
    assert alarm_severity("alarm", "severity 1: stick-slip detected") == 1
    assert alarm_severity("mitigation_step", "stick-slip: raise RPM") == 1
    assert alarm_severity("well_control", "kick") == 3
    assert alarm_severity("stalled", "under 0.5 m of new hole in 24 h") == 3  # the run is over
    assert alarm_severity("connection", "connection at 1200 m") == 0
    # the trajectory is at risk when a slide is given up: a warning
    assert alarm_severity("slide", "slide hung up at 2000.8 m MD: ...") == 2


def test_every_screen_has_its_data(live):
    snap = live.snapshot()
    assert snap["run"]["state"] in ("running", "paused")
    assert snap["run"]["total_depth"] > snap["run"]["hole_depth"] > 0
    from drillsim.interface import CHANNELS

    assert set(snap["values"]) == {c.name for c in CHANNELS}
    adr = snap["adr"]
    assert [lim["name"] for lim in adr["limiters"]] == [
        "wob",
        "rop",
        "torque",
        "differential_pressure",
    ]
    assert sum(lim["active"] for lim in adr["limiters"]) <= 1
    assert set(adr["limits"]) == {"wob_max", "rpm_max", "rop_max", "torque_max", "dp_max"}
    opt = snap["optimisation"]
    assert opt["available"]
    wob_lo, wob_hi, rpm_lo, rpm_hi = opt["box"]
    assert 0 <= wob_lo < wob_hi and 0 <= rpm_lo < rpm_hi
    assert opt["buckling_wob"] > 0
    d = snap["directional"]
    # the bit is on the plan's line within metres in the short well's straight hole
    assert d["to_plan"]["distance"] < 20.0
    assert 0.0 <= d["slide_share"] <= 1.0
    assert live.meta()["plan"]["targets"]


def test_a_limit_change_reaches_the_setpoint_and_the_store(live, until):
    store_dir = live.runner.store.folder
    fut = live.submit("limits", {"wob_max": "40 kN"})
    result = fut.result(30)
    assert result["limits"]["wob_max"] == pytest.approx(40e3)
    ctl = live.runner.controller
    # the WOB setpoint ramps down at the driller's WOB rate, then stays under the limit
    until(lambda: live.snapshot()["adr"]["limits"]["wob_max"] == pytest.approx(40e3))
    until(lambda: ctl.status["wob_setpoint"] <= 40e3 + 1.0, timeout=120)

    def recorded():  # the writer commits by wall time (a quarter second): wait for it
        store = RunStore(store_dir, create=False)
        try:
            ops = [m for _, k, m in store.events(live.run_id) if k == "operator"]
        finally:
            store.close()
        return any("limit wob_max [N]: none -> 40000" in m and "m MD" in m for m in ops)

    until(recorded, timeout=10)
    live.submit("limits", {"wob_max": None}).result(30)  # lifted again


@pytest.mark.parametrize(
    ("what", "values", "match"),
    [
        ("limits", {"wob_max": "-5 kN"}, "limits.wob_max"),
        ("limits", {"wob_max": "70 kPa"}, "dimensions differ"),
        ("limits", {"wob_max": float("nan")}, "limits.wob_max"),
        ("limits", {"wob_max": [1, 2]}, "limits.wob_max"),
        ("limits", {"wob_mx": 1e5}, "unknown limit 'wob_mx'"),
        ("limits", {"rpm_max": 900}, "less than or equal to 400"),
        ("roadmap", {"wob_min": "900 kN"}, "below wob_min"),
        # quoted as typed beside the SI value it was read as (99,000 L/min is 1.65 m^3/s)
        ("roadmap", {"flow_rate": "99000 L/min"}, r"got '99000 L/min', 1\.65 m\^3/s"),
        ("limits", {"rpm_max": 900}, r"400 rpm \(got 900 rpm\)"),
        ("roadmap", {"from_md": 0.0}, "unknown roadmap field"),
        ("speed", {"speed": 0.0}, "speed must be in"),
        ("speed", {"speed": "fast"}, "speed must be a number"),
        ("mitigation", {"on": "yes"}, "true or false"),
        ("ack", {"event": 10**6}, "event must be an event id"),
        ("reboot", {}, "unknown change"),
    ],
)
def test_a_refused_change_says_why_and_changes_nothing(live, what, values, match):
    before_limits = live.runner.controller.limits
    before_road = list(live.runner.scenario.roadmap)
    n_events = len(live.events())
    with pytest.raises(OperatorError, match=match):
        live.submit(what, values)
    assert live.runner.controller.limits == before_limits
    assert live.runner.scenario.roadmap == before_road
    time.sleep(0.05)
    assert not [e for e in live.events()[n_events:] if e["kind"] == "operator"]


def test_a_roadmap_edit_is_the_step_in_force_for_plant_and_driller(live, until):
    md = live.runner.simulator.hole_depth
    old = live.runner.scenario.roadmap_at(md)
    result = live.submit("roadmap", {"rop_max": "30 m/h"}).result(30)
    new = live.runner.scenario.roadmap_at(live.runner.simulator.hole_depth)
    assert new.rop_max == pytest.approx(30 / 3600)
    assert result["changes"][0]["old"] == pytest.approx(old.rop_max)
    # the driller drills to it: the ROP limiter's setpoint
    until(lambda: live.snapshot()["adr"]["limiters"][1]["setpoint"] == pytest.approx(30 / 3600))
    live.submit("roadmap", {"rop_max": old.rop_max}).result(30)


def test_pause_holds_the_clock_and_resume_goes_on(live, until):
    live.submit("pause", {}).result(30)
    t0 = live.runner.simulator.t
    time.sleep(0.3)
    assert live.runner.simulator.t == t0
    assert live.snapshot()["run"]["state"] == "paused"
    live.submit("resume", {}).result(30)
    until(lambda: live.runner.simulator.t > t0)


def test_mitigation_and_optimiser_switch(live):
    ctl = live.runner.controller
    live.submit("mitigation", {"on": False}).result(30)
    assert ctl.mitigation_on is False
    live.submit("mitigation", {"on": True}).result(30)
    live.submit("optimiser", {"on": False}).result(30)
    assert ctl.optimise is False
    live.submit("optimiser", {"on": True}).result(30)
    assert ctl.optimise is True


def test_history_comes_from_the_store(live, until):
    until(lambda: len(live.history(50)["rows"]) > 10)
    rows = live.history(50)["rows"]
    assert len(rows) <= 60
    t = np.array([r[0] for r in rows])
    assert np.all(np.diff(t) > 0)


def test_stop_and_replay(tmp_path, until):
    s = LiveSession(make_runner("short", tmp_path), speed=None)
    s.start()
    s.wait_started()
    until(lambda: s.runner.simulator.hole_depth > 1205.0)
    s.submit("limits", {"rpm_max": "140 rpm"}).result(30)
    s.submit("stop", {}).result(30)
    s.join(30)
    assert s.state == "stopped"
    store = RunStore(tmp_path, create=False)
    try:
        info = store.run(s.run_id)
        assert info["state"] == "stopped"
        assert info["summary"]["final_md_m"] > 1205.0
        from drillsim.report import write_report

        html = write_report(store, s.run_id, tmp_path / "report.html").read_text()
    finally:
        store.close()
    # the end-of-well report lists what the driller changed, with its MD
    section = html.split("<h2>Operator changes</h2>", 1)[1].split("<h2>", 1)[0]
    assert "limit rpm_max [rev/min]: none -&gt; 140 at" in section or (
        "limit rpm_max [rev/min]: none -> 140 at" in section
    )
    assert "run: running -&gt; stopped" in section or "run: running -> stopped" in section
    with pytest.raises(OperatorError, match="has ended"):
        s.submit("pause", {})
    r = ReplaySession(tmp_path, s.run_id)
    assert r.duration > 0
    mid = r.frame_at(r.duration / 2, 60.0, False)
    assert 1200.0 <= mid["run"]["hole_depth"] <= info["summary"]["final_md_m"] + 1e-3
    rows = r.rows(0.0, r.duration, points=100)
    assert 0 < len(rows) <= 101
    assert r.history(until=0.0)["rows"] == r.rows(t1=0.0)


def test_the_direction_to_the_plan_is_a_toolface_across_the_hole():
    from drillsim.display.session import PlanView

    # a horizontal plan heading north at 1,000 m TVD (N, E, TVD): facing down the hole, high
    # side is up and the right hand points east -- the toolface convention
    plan = PlanView.__new__(PlanView)
    plan.md = np.arange(0.0, 101.0)
    plan.pos = np.column_stack([plan.md, np.zeros(101), np.full(101, 1000.0)])
    dist, direction, md = plan.to_plan([50.0, -5.0, 1000.0])  # 5 m west of the plan
    assert (dist, md) == (5.0, 50.0)
    assert direction == pytest.approx(90.0)  # the plan is to the right (east)
    assert plan.to_plan([50.0, 0.0, 1010.0])[1] == pytest.approx(0.0)  # below it: high side
    assert plan.to_plan([50.0, 0.0, 990.0])[1] == pytest.approx(180.0)  # above it: low side
    assert plan.to_plan([50.0, 3.0, 1000.0])[1] == pytest.approx(270.0)  # east of it: left
