import json

import pytest
import yaml
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.scenario import (
    ScenarioError,
    builtin_names,
    load_scenario,
    scenario_json_schema,
    scenario_yaml,
)

runner = CliRunner()


def test_builtins_load_in_si():
    assert set(builtin_names()) >= {"default", "bent-motor", "short"}
    sc = load_scenario("default")
    assert sc.bit.diameter == pytest.approx(8.5 * 0.0254)
    assert sc.mud.density == pytest.approx(1250.0)
    assert sc.roadmap[0].wob == pytest.approx(12e3 * 9.80665)  # "12 t" of WOB
    assert sc.roadmap[0].flow_rate == pytest.approx(2.2 / 60)
    assert load_scenario("bent-motor").drill_string.bha.type == "bent_motor"


def test_yaml_round_trip(tmp_path):
    p = tmp_path / "mine.yaml"
    p.write_text(scenario_yaml("short"))
    assert load_scenario(p) == load_scenario("short")
    j = tmp_path / "mine.json"
    j.write_text(json.dumps(yaml.safe_load(scenario_yaml("short"))))
    assert load_scenario(j).name == "short"


def _error_at(data: dict, path: str) -> str:
    """The loader's message for the field at ``path`` of a scenario it must refuse."""
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    return dict(info.value.errors)[path]


def test_a_motor_takes_its_turns_per_volume_as_its_data_sheet_writes_them():
    data = yaml.safe_load(scenario_yaml("bent-motor"))
    bha = data["drill_string"]["bha"]
    gal = 3.785411784e-3  # US gallon [m^3], NIST
    for text in ("0.2 rev/gal", "0.2 rpm/gpm"):
        bha["rev_per_volume"] = text
        got = load_scenario(data).drill_string.bha.rev_per_volume
        assert got == pytest.approx(0.2 / gal, rel=1e-12)  # exact factors: rounding only
    bha["rev_per_volume"] = "0.2 m"
    message = _error_at(data, "drill_string.bha.rev_per_volume")
    assert "'0.2 m'" in message and "dimensions differ" in message


def broken():
    data = yaml.safe_load(scenario_yaml("short"))
    data["drill_string"]["components"][3]["id"] = "9 in"
    data["mud"]["density"] = "30 ppg"
    data["bit"]["nozzles"][0] = "14/32 furlongz"
    data["rig"] = {"drawworks": {"lines": 1}}
    return data


def test_every_error_is_listed_with_its_path_range_and_unit():
    with pytest.raises(ScenarioError) as info:
        load_scenario(broken())
    paths = dict(info.value.errors)
    assert "must be smaller than od" in paths["drill_string.components[3].id"]
    assert "less than or equal to 2600 kg/m^3" in paths["mud.density"]
    assert "unknown unit 'furlongz'" in paths["bit.nozzles[0]"]
    assert "greater than or equal to 2" in paths["rig.drawworks.lines"]


# YAML reads `nan` as the text "nan" and `.nan` as the float
@pytest.mark.parametrize("nan", ["nan", yaml.safe_load(".nan"), float("nan")])
def test_a_field_given_nan_is_called_not_a_number(nan):
    # NaN fails every bound, and the message said only "less than or equal to 5"
    data = yaml.safe_load(scenario_yaml("short"))
    data["formations"][0]["aggressiveness"] = nan
    assert _error_at(data, "formations[0].aggressiveness").startswith("not a number; ")


def test_cross_field_errors():
    data = yaml.safe_load(scenario_yaml("short"))
    data["formations"][0]["fracture_gradient"] = "0.9 sg"
    with pytest.raises(ScenarioError, match="fracture_gradient"):
        load_scenario(data)
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0]["from_md"] = "10 m"
    with pytest.raises(ScenarioError, match="from_md must start at 0"):
        load_scenario(data)


def test_unknown_fields_and_files():
    data = yaml.safe_load(scenario_yaml("short"))
    data["mud"]["colour"] = "brown"
    with pytest.raises(ScenarioError, match=r"mud\.colour"):
        load_scenario(data)
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario("nowhere.yaml")


def test_a_folder_or_an_unreadable_path_is_a_scenario_error(tmp_path, monkeypatch):
    # a folder given as the scenario once escaped as IsADirectoryError's traceback
    with pytest.raises(ScenarioError, match="is a folder, not a scenario file"):
        load_scenario(tmp_path)
    res = runner.invoke(app, ["run", str(tmp_path), "--store", str(tmp_path / "store")])
    assert res.exit_code == 2 and "is a folder" in res.output and "Traceback" not in res.output
    assert not (tmp_path / "store").exists()  # refused before anything is written
    # a file the user may not read (mode 000 for another user; root reads anything, so the
    # refusal is the system's, stood in for here): the loader's error with the system's reason
    import errno
    from pathlib import Path

    a_file = tmp_path / "a.yaml"
    a_file.write_text("version: 1\n")

    def refused(self, *args, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied", str(self))

    monkeypatch.setattr(Path, "read_bytes", refused)
    with pytest.raises(ScenarioError, match="cannot be read: Permission denied"):
        load_scenario(a_file)


def test_json_schema_describes_units():
    schema = scenario_json_schema()
    text = json.dumps(schema)
    assert "or a string with a unit" in text and "Scenario" in schema["title"]


def test_cli_scenario_commands(tmp_path):
    assert "default" in runner.invoke(app, ["scenario", "list"]).output
    shown = runner.invoke(app, ["scenario", "show", "short"])
    assert shown.exit_code == 0 and "name: short" in shown.output
    assert json.loads(runner.invoke(app, ["scenario", "schema"]).output)["type"] == "object"
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(broken()))
    res = runner.invoke(app, ["scenario", "validate", str(bad)])
    assert res.exit_code == 2
    assert "drill_string.components[3].id" in res.output
    res = runner.invoke(app, ["run", str(bad), "--store", str(tmp_path / "st")])
    assert res.exit_code == 2
    assert not (tmp_path / "st").exists()  # nothing written before the scenario is valid
    assert runner.invoke(app, ["scenario", "validate", "short"]).exit_code == 0


def test_roadmap_bounds_are_checked():
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0].update(wob_min="12 t", wob_max="11 t")
    with pytest.raises(ScenarioError, match="wob_min"):
        load_scenario(data)
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0].update(rpm_max=100)  # the nominal pair is 150 rev/min
    with pytest.raises(ScenarioError, match=r"rpm \(150 rev/min\) is above rpm_max"):
        load_scenario(data)
    data = yaml.safe_load(scenario_yaml("short"))
    data["controller"] = {"automation": {"wob_rate": "2 klbf/min", "rpm_period": "5 min"}}
    a = load_scenario(data).controller.automation
    assert a.wob_rate == pytest.approx(2 * 4448.2216 / 60, rel=1e-6)
    assert a.rpm_period == 300.0


def _short(**edit):
    """The short scenario as a mapping, edited by ``edit(data)`` callables."""
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    for fn in edit.values():
        fn(data)
    return data


def test_a_roadmap_flow_above_the_pumps_is_refused():
    from drillsim.scenario import ScenarioError, load_scenario

    def flow(d):
        d["roadmap"][0]["flow_rate"] = "9000 L/min"  # the rig's pumps give 4,200

    with pytest.raises(ScenarioError, match=r"roadmap\[0\]\.flow_rate"):
        load_scenario(_short(flow=flow))


def test_mud_outside_the_pore_fracture_window_is_refused_unless_accepted():
    from drillsim.scenario import ScenarioError, load_scenario

    def light(d):
        d["mud"]["density"] = "0.9 sg"  # pore gradients 1.03-1.05 sg

    def accept(d):
        d["mud"]["allow_outside_window"] = True

    with pytest.raises(ScenarioError, match=r"mud\.density .* below the pore pressure"):
        load_scenario(_short(light=light))
    assert load_scenario(_short(light=light, accept=accept)).mud.density == pytest.approx(900.0)

    def heavy(d):
        d["mud"]["density"] = "1.8 sg"  # fracture gradients 1.6-1.7 sg

    with pytest.raises(ScenarioError, match=r"above the fracture pressure"):
        load_scenario(_short(heavy=heavy))


def test_hole_and_string_must_reach_td():
    from drillsim.scenario import assemble, load_scenario

    def short_hole(d):
        d["hole"][-1]["bottom"] = "1300 m"  # TD is 1,345 m

    def short_string(d):
        # bit 0.3 + RSS 4.5 + MWD 18 + collars 56 m of BHA, and 1,000 m of drill pipe
        d["drill_string"]["components"][-1]["length"] = "1000 m"

    with pytest.raises(ValueError, match=r"hole\[1\]\.bottom \(1300\.0 m\) is above the planned"):
        assemble(load_scenario(_short(h=short_hole)))
    with pytest.raises(ValueError, match=r"string is 1078\.8 m long, shorter than the planned TD"):
        assemble(load_scenario(_short(s=short_string)))


def test_run_refuses_a_well_that_cannot_be_drilled(tmp_path):
    import yaml
    from typer.testing import CliRunner

    from drillsim.cli import app

    def short_hole(d):
        d["hole"][-1]["bottom"] = "1300 m"

    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(_short(h=short_hole)))
    store = tmp_path / "runs"
    res = CliRunner().invoke(app, ["run", str(path), "--store", str(store)])
    assert res.exit_code == 2 and "must reach TD" in res.output
    assert not store.exists()  # refused before anything was written


def test_a_target_above_the_kick_off_is_refused_not_reached_by_a_u_turn():
    # the new user's case: a target 300 m above the kick-off made the planner turn through
    # 180 deg; the path would head back up -- refused, naming the target
    from drillsim.scenario import assemble, load_scenario

    def above(d):
        d["well"]["targets"][0]["tvd"] = "900 m"  # kick-off at 1,200 m

    with pytest.raises(ValueError, match=r"well\.targets\[0\] \(T1\).*back up"):
        assemble(load_scenario(_short(a=above)))


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("drill_string", "components", 3, "length"), "12 pc", "length"),  # 12 parsecs
        (("drill_string", "components", 4, "tool_joint_id"), "7 in", "tool_joint_id"),
        (("hole", 1, "bottom"), "40000 m", "bottom"),
        (("well", "targets", 0, "north"), "300 km", "north"),
    ],
)
def test_physically_absurd_sizes_are_refused(path, value, field):
    from drillsim.scenario import ScenarioError, load_scenario

    def edit(d):
        node = d
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value

    with pytest.raises(ScenarioError) as err:
        load_scenario(_short(e=edit))
    assert any(field in p for p, _ in err.value.errors), err.value.errors


@pytest.mark.parametrize(
    ("fann", "match"),
    [
        ({600: 55.0}, "at least two readings"),
        ({600: float("nan"), 300: 35.0}, "dial reading nan"),
        ({600: 55.0, float("inf"): 35.0}, "speed inf"),
        ({600: 55.0, 300: -1.0}, "dial reading -1"),
        ({600: 30.0, 300: 35.0}, "falls from 35 at 300 rev/min"),
    ],
)
def test_fann_readings_are_finite_in_range_and_rise_with_speed(fann, match):
    data = load_scenario("short").model_dump(mode="json")
    data["mud"]["fann"] = fann
    with pytest.raises(ScenarioError, match=match):
        load_scenario(data)


def test_a_bare_nozzle_size_is_refused_with_the_unit_to_write():
    # a bare number is metres, as everywhere in the file: "14" for 14/32 in was read as a
    # 14 m nozzle and ended in a traceback of the hydraulics
    data = yaml.safe_load(scenario_yaml("short"))
    data["bit"]["nozzles"] = [14, "14/32 in", "0 in"]
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    paths = dict(info.value.errors)
    assert "got 14 m -- write its size with the unit, e.g. '14/32 in'" in paths["bit.nozzles[0]"]
    assert "bit.nozzles[1]" not in paths
    assert "(0, 50 mm], got 0 m" in paths["bit.nozzles[2]"]
    data["bit"]["nozzles"] = ["32/32 in", "12 mm"]  # the largest made, and metric sizes
    assert load_scenario(data).bit.nozzles == pytest.approx([0.0254, 0.012])


def test_a_name_is_one_line_of_text():
    # a scenario called "evil\nWELL. x : y" wrote a second WELL line into its LAS export's
    # header, which lasio then read as two wells
    data = yaml.safe_load(scenario_yaml("short"))
    data["name"] = "evil\nWELL. x : y"
    data["formations"][0]["name"] = "Sh\tale"
    data["well"]["targets"][0]["name"] = "T\x001"
    data["drill_string"]["components"][-1]["name"] = "pipe\r"
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    paths = dict(info.value.errors)
    for path, char in (
        ("name", "'\\n'"),
        ("formations[0].name", "'\\t'"),
        ("well.targets[0].name", "'\\x00'"),
        ("drill_string.components[-1].name", "'\\r'"),
    ):
        key = path.replace("[-1]", f"[{len(data['drill_string']['components']) - 1}]")
        assert "one line of text" in paths[key] and char in paths[key], (key, paths)
    # names in any script, with spaces and punctuation, stay as they are
    data = yaml.safe_load(scenario_yaml("short"))
    data["name"] = "Ærfugl 6507/3-A-4 (sidetrack) [v2]"
    assert load_scenario(data).name == "Ærfugl 6507/3-A-4 (sidetrack) [v2]"


def test_formations_with_the_same_top_are_refused_by_name():
    # the upper one would have no thickness and never be drilled
    data = yaml.safe_load(scenario_yaml("short"))
    data["formations"][1]["top_tvd"] = data["formations"][0]["top_tvd"]
    with pytest.raises(ScenarioError, match=r"formations\[1\] \(Sand\) has top_tvd 0 m, not below"):
        load_scenario(data)
    data["formations"][1]["top_tvd"] = "1 m"  # a metre of shale is a formation
    assert load_scenario(data).formations[1].top_tvd == 1.0


def test_a_weight_far_from_the_steel_section_is_refused_as_a_misread_unit():
    # "91" for the collar's 91 lbf/ft is 91 N/m, 0.07 times its steel section (6.5 x 2.8125 in:
    # 0.0174 m^2 x 7850 kg/m^3 x g = 1,340 N/m); the weight of the section itself is taken
    data = yaml.safe_load(scenario_yaml("short"))
    data["drill_string"]["components"][3]["linear_weight"] = 91
    msg = _error_at(data, "drill_string.components[3]")
    assert "linear_weight (91.0 N/m) is 0.068 times" in msg
    assert "steel section (1,340 N/m in air)" in msg and "'22.6 lbf/ft'" in msg
    # aluminium pipe on steel tool joints (0.4 of the steel) and heavy-weight pipe are taken
    for weight in ("1340 N/m", "536 N/m", "130 lbf/ft"):
        data["drill_string"]["components"][3]["linear_weight"] = weight
        assert load_scenario(data).drill_string.components[3].linear_weight > 0
    data["drill_string"]["components"][3]["linear_weight"] = "400 N/m"  # 0.2985: under 0.3
    with pytest.raises(ScenarioError, match=r"is 0\.3 times"):
        load_scenario(data)


def test_a_rock_strength_below_the_softest_clay_is_refused_with_its_unit():
    # a bare number is pascals: "12" for 12 MPa drilled a 12 Pa rock at the rig's ROP limit
    data = yaml.safe_load(scenario_yaml("short"))
    data["formations"][0]["ucs"] = 12
    with pytest.raises(ScenarioError, match=r"greater than or equal to 100000 Pa \(got 12"):
        load_scenario(data)


def test_a_quantity_out_of_range_is_quoted_as_written_beside_its_si_value():
    # 60,000 ft is 18,288 m (0.3048 m a foot), over the 15,000 m a kickoff may be: the error
    # shows what the file says and what it was read as, so a wrong unit is seen at once
    data = yaml.safe_load(scenario_yaml("short"))
    data["well"]["kickoff_md"] = "60000 ft"
    assert _error_at(data, "well.kickoff_md").endswith("15000 m (got '60000 ft', 18288 m)")
    # a bare number is already SI: it is shown with the unit it was read in
    data["well"]["kickoff_md"] = 20000
    assert _error_at(data, "well.kickoff_md").endswith("(got 20000.0 m)")


def test_a_roadmap_flow_the_mwd_cannot_pulse_with_is_refused():
    # a mistyped "200 L/min" for 2,000 drilled without surveys at 0.4 m/h, saying nothing
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0]["flow_rate"] = "200 L/min"
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    said = str(info.value)
    assert "roadmap[0].flow_rate (200 L/min) is below the 600 L/min" in said
    assert "sensors.mwd_min_flow" in said
    # an MWD that pulses with less takes it (a slim tool's 150 L/min)
    data["sensors"] = {**data.get("sensors", {}), "mwd_min_flow": "150 L/min"}
    # 150 L/min is 150 / 60,000 m^3/s; pytest's default 1e-6 relative covers the rounding
    assert load_scenario(data).sensors.mwd_min_flow == pytest.approx(150.0 / 60e3)


def test_a_sensors_noise_and_bias_take_units():
    # "5 kN" of hookload noise was refused as "unable to parse string as a number"; each
    # channel reads its own quantity, converted to SI like every other field
    import pickle

    data = yaml.safe_load(scenario_yaml("short"))
    data["sensors"] = {
        "hookload": {"noise": "5 kN", "bias": "-1 klbf"},
        "spp": {"noise": "50 psi"},
        "torque": {"noise": "100 ft*lbf"},
        "flow": {"noise": "2 gpm"},
        "block_position": {"noise": "1 cm"},
        "rpm": {"noise": 1.5},
    }
    sc = load_scenario(data)
    s = sc.sensors
    # expected values from the units' definitions: 1 lbf = 4.4482216152605 N, 1 psi =
    # 6894.757293168 Pa, 1 ft = 0.3048 m, 1 gal = 3.785411784 L
    assert s.hookload.noise == 5000.0
    assert s.hookload.bias == pytest.approx(-4448.2216152605, rel=1e-12)
    assert s.spp.noise == pytest.approx(50 * 6894.757293168, rel=1e-12)
    assert s.torque.noise == pytest.approx(100 * 0.3048 * 4.4482216152605, rel=1e-12)
    assert s.flow.noise == pytest.approx(2 * 3.785411784e-3 / 60.0, rel=1e-12)
    # 1 cm is 0.01 m: pytest's default 1e-6 relative covers the rounding of the conversion
    assert s.block_position.noise == pytest.approx(0.01) and s.rpm.noise == 1.5
    # a force where a pressure goes is refused naming the field
    data["sensors"]["spp"] = {"noise": "50 kN"}
    with pytest.raises(ScenarioError, match=r"sensors\.spp\.noise"):
        load_scenario(data)
    # a scenario is pickled with a run's checkpoints: its channel models too
    assert pickle.loads(pickle.dumps(sc)) == sc


def test_a_log_rate_must_be_a_whole_number_of_steps():
    # 100 Hz with 1 s steps was logged at 1 Hz, and 0.3 Hz at 0.333 Hz, without a word
    data = yaml.safe_load(scenario_yaml("short"))
    for rate, dt in ((100.0, "1 s"), (0.3, "1 s"), (0.2, "10 s")):
        data["sensors"] = {"rate": rate}
        data["simulation"] = {**data.get("simulation", {}), "dt": dt}
        with pytest.raises(ScenarioError, match=r"sensors\.rate .* whole number"):
            load_scenario(data)
    for rate, dt in ((0.5, "1 s"), (10.0, "0.1 s"), (0.1, "10 s")):
        data["sensors"] = {"rate": rate}
        data["simulation"]["dt"] = dt
        assert load_scenario(data).sensors.rate == rate
    # left at its default, the log is every step when a step is longer than a second; and the
    # scenario as a run stores it (every field written out, as drillsim.runner does) reads
    # back, as a resume reads it
    data.pop("sensors")
    data["simulation"]["dt"] = "10 s"
    sc = load_scenario(data)
    assert sc.simulation.dt == 10.0 and sc.sensors.rate is None
    stored = yaml.safe_dump(sc.model_dump(mode="json"), sort_keys=False)
    assert load_scenario(yaml.safe_load(stored)) == sc


def test_a_rock_and_bit_too_aggressive_for_the_bit_law_are_refused():
    # bit aggressiveness 3.3 in the bent-motor well's shale (1.2, velocity weakening 1.6) gave
    # a friction at rest of 6.3, and the run stopped at its first severity point with
    # "mu_static must be in [3.2723, 5]"
    data = yaml.safe_load(scenario_yaml("bent-motor"))
    data["bit"]["aggressiveness"] = 3.3
    with pytest.raises(ScenarioError, match=r"formations\[0\] .* = 6\.34, is over 5"):
        load_scenario(data)
    # at the bound itself it is taken: 1.2 x 2.6 x 1.6 = 4.99
    data["bit"]["aggressiveness"] = 2.6
    assert load_scenario(data).bit.aggressiveness == 2.6


def test_a_roadmap_pair_outside_its_bounds_is_said_in_kn_and_rev_per_min():
    # "wob (201723) is above wob_max (196133)": newtons without their unit, where the file
    # wrote tonnes. 20.57 t and 20 t are 201.7 and 196.1 kN (g = 9.80665 m/s^2)
    data = yaml.safe_load(scenario_yaml("default"))
    data["roadmap"][0]["wob"] = "20.57 t"
    with pytest.raises(ScenarioError, match=r"wob \(201\.7 kN\) is above wob_max \(196\.1 kN\)"):
        load_scenario(data)
    data = yaml.safe_load(scenario_yaml("default"))
    data["roadmap"][0]["rpm"] = 54
    with pytest.raises(ScenarioError, match=r"rpm \(54 rev/min\) is below rpm_min \(80 rev/min\)"):
        load_scenario(data)


def test_an_optional_quantity_out_of_range_names_its_unit():
    # rop_max is optional (Rop | None): its unit had been left out of the range error
    data = yaml.safe_load(scenario_yaml("short"))
    data["roadmap"][0]["rop_max"] = 90
    with pytest.raises(
        ScenarioError, match=r"rop_max: Input should be less than or equal to 0\.5 m/s"
    ):
        load_scenario(data)


def test_a_rig_that_cannot_hold_its_string_or_pumps_rated_in_pascals_are_refused():
    data = yaml.safe_load(scenario_yaml("short"))
    # a bare 500 is 500 N; the short well's 1,430 m of string weighs 469 kN in its 1.2 sg
    # mud (553 kN in air: 1,350 m of drill pipe at 22.6 lbf/ft, 445 kN, and 79 m of BHA)
    data["rig"] = {"drawworks": {"max_hookload": 500}}
    with pytest.raises(
        ScenarioError, match=r"max_hookload \(0\.5 kN\) cannot hold the string: it "
    ):
        load_scenario(data)
    data["rig"] = {"drawworks": {"max_hookload": "110 klbf"}}  # 489 kN holds it
    assert load_scenario(data).rig.drawworks.max_hookload == pytest.approx(489.3e3, rel=1e-3)
    # a bare 5000 for 5,000 psi is 5,000 Pa: no pump, not even a lab rig's (0.1 MPa up)
    data["rig"] = {"pumps": {"max_pressure": 5000}}
    with pytest.raises(ScenarioError, match=r"max_pressure: Input should be greater than or "):
        load_scenario(data)
    # a bare 1200 for 1,200 gpm is 1,200 m^3/s, past the 12,000 L/min a circulation is solved at
    data["rig"] = {"pumps": {"max_flow": 1200}}
    with pytest.raises(ScenarioError, match=r"max_flow: Input should be less than or equal"):
        load_scenario(data)
    # the maximum itself written in L/min (a rounding over 0.2 m^3/s once converted) is taken
    data["rig"] = {"pumps": {"max_flow": "12000 L/min"}}
    assert load_scenario(data).rig.pumps.max_flow == 0.2  # 12,000 L/min / 60,000 (L/min)/(m^3/s)
