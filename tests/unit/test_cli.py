import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from drillsim.cli import app

runner = CliRunner()


def test_analyse_default_well():
    res = runner.invoke(app, ["analyse"])
    assert res.exit_code == 0, res.output
    for text in ("Plan sections", "Torque & drag at TD", "pickup", "max WOB"):
        assert text in res.output


def test_analyse_field_units():
    res = runner.invoke(app, ["analyse", "--units", "field"])
    assert res.exit_code == 0
    assert "klbf" in res.output and "ft" in res.output


def test_analyse_in_field_units_gives_every_dls_and_interval_in_field_units():
    # the DLS limit and the plan's sections said deg/30 m, and the survey "every 300 m", under
    # columns in feet and deg/100ft. The short well's 2 deg/30 m is 2.03 deg/100ft (30 m is
    # 98.43 ft); its survey is sampled at round 1,000 ft
    res = runner.invoke(app, ["analyse", "short", "--units", "field"], terminal_width=200)
    assert res.exit_code == 0, res.output
    assert "deg/30" not in res.output and " m)" not in res.output
    assert "DLS limit 2.03 deg/100ft" in res.output
    assert "Survey (every 1,000 ft)" in res.output and "3,000.0" in res.output


def test_analyse_rejects_bad_unit_system_and_well():
    assert runner.invoke(app, ["analyse", "--units", "cubits"]).exit_code != 0
    res = runner.invoke(app, ["analyse", "nowhere"])
    assert res.exit_code == 2 and "nowhere" in res.output


def _own_scenario(tmp_path, **changes):
    """The built-in short scenario written to a file as an engineer would, with changes."""
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data.update(changes)
    data["name"] = "mine"
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("command", ["analyse", "hydraulics", "bit"])
def test_every_engineering_command_takes_a_built_in_or_a_file(tmp_path, command):
    # an engineer's own scenario, not only the built-in default
    for source in ("short", str(_own_scenario(tmp_path))):
        res = runner.invoke(app, [command, source])
        assert res.exit_code == 0, res.output
    assert "mine" in res.output


def test_sss_map_of_an_own_scenario(tmp_path):
    out = tmp_path / "map.png"
    res = runner.invoke(
        app,
        [
            "sss-map",
            str(_own_scenario(tmp_path)),
            "-o",
            str(out),
            "--points",
            "3",
            "--duration",
            "5",
        ],
    )
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 1000


def test_an_unknown_formation_lists_the_scenarios_own():
    res = runner.invoke(app, ["bit", "short", "--formation", "Balder tuff"])
    assert res.exit_code != 0 and "Shale" in res.output and "Sand" in res.output


def test_survey_command(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("md,inc,azi\n0,0,0\n300,10,90\n")
    res = runner.invoke(app, ["survey", str(p)])
    assert res.exit_code == 0 and "300.0" in res.output and "10.00" in res.output
    bad = tmp_path / "b.csv"
    bad.write_text("md,inc\n0,0\n")
    res = runner.invoke(app, ["survey", str(bad)])
    assert res.exit_code == 2 and "no column for azi" in res.output


def test_convert_command():
    res = runner.invoke(app, ["convert", "10 ppg", "sg"])
    assert res.exit_code == 0 and "1.19826" in res.output
    assert runner.invoke(app, ["convert", "10 ppg", "m"]).exit_code == 2


def test_convert_says_which_unit_a_bare_number_was_read_in():
    # "12" to psi is 12 Pa, as a scenario file reads a bare number: printed as "12 = 0.00174
    # psi" it read like a wrong conversion (12 Pa x 1 psi / 6894.757 Pa)
    res = runner.invoke(app, ["convert", "12", "psi"])
    assert res.exit_code == 0
    assert "12 Pa = 0.00174045 psi" in res.output and "no unit given" in res.output
    res = runner.invoke(app, ["convert", "12 bar", "psi"])
    assert res.exit_code == 0
    assert "12 bar = 174.045 psi" in res.output and "no unit given" not in res.output


def test_convert_takes_a_negative_quantity_without_a_double_dash():
    # "-40 degF" was read as an option "-4"; the two scales cross at -40 (by definition of
    # both: C = (F - 32) 5/9), and an inch is 25.4 mm exactly
    res = runner.invoke(app, ["convert", "-40 degF", "degC"])
    assert res.exit_code == 0 and "= -40 degC" in res.output
    res = runner.invoke(app, ["convert", "-5 in", "mm"])
    assert res.exit_code == 0 and "= -127 mm" in res.output
    # a real unknown option is still refused
    assert runner.invoke(app, ["convert", "5 in", "mm", "--bogus"]).exit_code == 2


def test_bit_table():
    res = runner.invoke(app, ["bit", "--units", "field"])
    assert res.exit_code == 0, res.output
    assert "ROP (ft/h)" in res.output and "MSE (psi)" in res.output
    # the rock's depth in feet too (Balder tuff's top at 1,600 m TVD, shown 100 m below it:
    # 1,700 m is 5,577 ft); it said "at 1,700 m TVD" whatever --units asked for
    assert "at 5,577 ft TVD" in _words(res.output)


def test_hydraulics_report():
    res = runner.invoke(app, ["hydraulics"])
    assert res.exit_code == 0, res.output
    for text in (
        "standpipe pressure",
        "ECD at the shoe",
        "safe tripping speed out",
        "Hole cleaning",
    ):
        assert text in res.output
    assert runner.invoke(app, ["hydraulics", "--flow", "3 furlongs"]).exit_code != 0
    bad = runner.invoke(app, ["hydraulics", "--rpm", "-5"])
    assert bad.exit_code != 0 and "--rpm" in bad.output


def test_hydraulics_flags_a_flow_that_does_not_clean_the_hole():
    # 100 L/min cannot lift 60 m/h of cuttings in an 8 1/2 in hole
    res = runner.invoke(app, ["hydraulics", "short", "--flow", "100 L/min", "--rop", "60 m/h"])
    assert res.exit_code == 0, res.output
    assert "NO" in res.output


def test_sss_map_writes_a_png(tmp_path):
    out = tmp_path / "map.png"
    res = runner.invoke(app, ["sss-map", "-o", str(out), "--points", "3", "--duration", "5"])
    assert res.exit_code == 0, res.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_refuses_a_bad_driller_and_warm_start(tmp_path):
    r = runner.invoke(app, ["run", "short", "--store", str(tmp_path), "--driller", "manual"])
    assert r.exit_code != 0 and "--driller" in r.output
    r = runner.invoke(app, ["run", "short", "--store", str(tmp_path), "--warm-start", "4"])
    assert r.exit_code != 0 and "no run 4" in r.output


def test_a_run_that_ends_short_of_td_says_why(tmp_path):
    # pumps rated under the RSS's pressure drop circulate nothing, the bit drills nothing, and
    # the run stops after the scenario's stall time with the reason under the summary
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    data["rig"] = {"pumps": {"max_pressure": "0.2 MPa"}}
    data["simulation"] = {"stall_time": "1 h"}
    path = tmp_path / "weak-pumps.yaml"
    path.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["run", str(path), "--store", str(tmp_path / "runs"), "--no-exports"])
    assert r.exit_code == 0, r.output
    text = " ".join(r.output.split())  # the console wraps long lines
    assert "TD not reached -- stalled at 1.0 h: under 0.5 m of new hole in 1 h" in text
    assert "could not deliver: flow" in text


def test_hydraulics_takes_the_trip_margin_in_any_unit():
    plain = runner.invoke(app, ["hydraulics"])
    wide = runner.invoke(app, ["hydraulics", "--margin", "0.3 ppg"])
    assert plain.exit_code == 0 and wide.exit_code == 0, wide.output
    assert "margin 0.020 sg" in plain.output and "margin 0.036 sg" in wide.output
    bad = runner.invoke(app, ["hydraulics", "--margin", "0.3 bar"])
    assert bad.exit_code != 0 and "density" in bad.output


@pytest.mark.parametrize(
    ("quantity", "to", "expected"),
    [
        # what scenarios accept, convert accepts: exact factors (NIST SP 811) and g = 9.80665
        ("8 1/2 in", "mm", "215.9"),
        ("13/32 in", "mm", "10.318"),  # 10.31875, shown to six figures
        ("12 t", "klbf", "26.4555"),  # 12,000 kg x g / 4448.2216 N
        ("35 kft-lbf", "kN.m", "47.4536"),
        ("0.5 psi/ft", "sg", "1.15333"),  # 0.5 x 6894.757 / 0.3048 / 9806.65
        ("1.2 sg", "kPa/m", "11.768"),
    ],
)
def test_convert_reads_quantities_as_the_scenarios_do(quantity, to, expected):
    res = runner.invoke(app, ["convert", quantity, to])
    assert res.exit_code == 0, res.output
    assert f"= {expected}" in res.output


def test_a_conversion_error_keeps_its_dimensions():
    res = runner.invoke(app, ["convert", "12 t", "bar"])
    assert res.exit_code == 2
    assert "[mass]" in res.output and "dimensions differ" in res.output


def test_a_store_that_does_not_exist_is_an_error_not_a_new_one(tmp_path):
    typo = tmp_path / "typo"
    for args in (["runs"], ["export", "999"], ["report", "1"]):
        res = runner.invoke(app, [*args, "--store", str(typo)])
        assert res.exit_code == 2 and "no run store" in res.output, res.output
    assert not typo.exists()


def test_survey_refuses_an_unknown_unit_system(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("md,inc,azi\n0,0,0\n300,10,90\n")
    res = runner.invoke(app, ["survey", str(p), "--units", "cubits"])
    assert res.exit_code == 2 and "cubits" in res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)


def test_string_loads_against_their_limits(tmp_path):
    plot = tmp_path / "loads.png"
    res = runner.invoke(app, ["loads", "--mode", "pickup", "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    assert "overpull" in res.output and "S-135" in res.output
    assert plot.stat().st_size > 10_000
    own = runner.invoke(app, ["loads", "short", "--depth", "1300 m", "--units", "field"])
    assert own.exit_code == 0 and "klbf" in own.output
    bad = runner.invoke(app, ["loads", "--depth", "9000 m"])
    # the option the user gave is named, not the library's argument behind it
    said = _words(bad.output)
    assert bad.exit_code == 2 and "--depth" in said and "planned well" in said
    assert "bit_depth" not in said
    typo = runner.invoke(app, ["loads", "--tob", "8 kN"])  # a force where a torque goes
    assert typo.exit_code == 2 and "--tob" in _words(typo.output)
    # a WOB the string's weight cannot give at TD: the hookload comes out negative, and the
    # table says so rather than printing it as if it were a load (the default string's
    # buoyed weight at TD is about 810 kN, its rotating hookload)
    heavy = runner.invoke(app, ["loads", "--wob", "1000 kN"])
    assert heavy.exit_code == 0 and "hookload is negative" in _words(heavy.output)
    light = runner.invoke(app, ["loads", "--wob", "150 kN"])
    assert light.exit_code == 0 and "negative" not in light.output


def test_names_from_the_scenario_are_shown_as_written(tmp_path):
    # a component called "HWDP [heavy]" lost its "[heavy]" to rich's markup in the loads table
    import yaml

    from drillsim.scenario import scenario_yaml

    data = yaml.safe_load(scenario_yaml("short"))
    comps = data["drill_string"]["components"]
    comps[-1]["name"] = "pipe [b]"
    path = tmp_path / "named.yaml"
    path.write_text(yaml.safe_dump(data))
    res = runner.invoke(app, ["loads", str(path)])
    assert res.exit_code == 0, res.output
    assert "pipe [b]" in res.output


def test_hydraulics_refuses_a_flow_that_cannot_carry_the_cuttings():
    # once a traceback ("concentration must be in [0, 0.6]"); now the option's error
    res = runner.invoke(app, ["hydraulics", "--flow", "0.5 L/min"])
    assert res.exit_code == 2
    assert "cannot carry the cuttings" in _words(res.output)
    assert "Traceback" not in res.output


def test_hydraulics_takes_its_stated_maximum_flow_and_names_a_zero_speed():
    # "up to 12,000 L/min": 12,000 L/min converts to 0.2 m^3/s plus a rounding, once refused
    # as outside the range; it is in it (and over the short rig's pumps, which say so)
    top = runner.invoke(app, ["hydraulics", "short", "--flow", "12000 L/min"])
    assert top.exit_code == 2 and "is outside" not in top.output
    assert "over the pumps'" in _words(top.output) and "Traceback" not in top.output
    over = runner.invoke(app, ["hydraulics", "short", "--flow", "12001 L/min"])
    assert over.exit_code == 2 and "is outside" in _words(over.output)
    # the error quotes what was typed, in its unit, not only the flow in m^3/s
    assert "'12001 L/min'" in _words(over.output)
    backwards = runner.invoke(app, ["hydraulics", "short", "--rop", "-5 ft/h"])
    assert backwards.exit_code == 2 and "'-5 ft/h'" in _words(backwards.output)
    # a zero rotary speed: the option's own error, not an argument the command does not have
    still = runner.invoke(app, ["hydraulics", "--rpm", "0"])
    assert still.exit_code == 2 and "depth of cut per revolution" in _words(still.output)
    assert "cuttings_diameter" not in still.output


def test_hydraulics_gives_the_bits_power_impact_and_optimum_nozzles():
    res = runner.invoke(app, ["hydraulics", "short"])
    assert res.exit_code == 0, res.output
    assert "HSI" in res.output and "jet impact" in res.output
    import re

    # the optimum's flow area as nozzles a bit takes: whole 32nds, at most 1/32 in apart
    sets = re.findall(r"\b(\d{1,2})-(\d{1,2})-(\d{1,2})\b", res.output)
    assert len(sets) == 2, res.output  # hydraulic power and jet impact
    for s in sets:
        sizes = sorted(int(x) for x in s)
        assert 7 <= sizes[0] and sizes[-1] <= 32 and sizes[-1] - sizes[0] <= 1


def _words(output: str) -> str:
    """The printed text as one line of words, without rich's box drawing."""
    import re

    return " ".join(re.sub("[\u2500-\u257f]", " ", output).split())


def test_help_shows_the_units_in_brackets():
    # the help is not read as rich markup: "[rev/min]" is the option's unit, not a style tag
    res = runner.invoke(app, ["hydraulics", "--help"])
    assert res.exit_code == 0
    assert "Rotary speed [rev/min]" in _words(res.output)
    res = runner.invoke(app, ["--help"])  # the command list: each first paragraph reflowed
    assert "against the pipe's yield over a design factor" in _words(res.output)


@pytest.mark.parametrize(
    ("module", "args", "command"),
    [
        (
            "drillsim.opcua",
            ["--opcua", "opc.tcp://127.0.0.1:4840", "--no-display"],
            "pip install 'drillsim[opcua]'",
        ),
        ("uvicorn", [], "pip install 'drillsim[display]'"),
    ],
)
def test_a_missing_extra_names_its_install_command(monkeypatch, tmp_path, module, args, command):
    import sys

    monkeypatch.setitem(sys.modules, module, None)  # the extra not installed: its import fails
    res = runner.invoke(app, ["serve", "short", "--store", str(tmp_path), *args])
    assert res.exit_code == 2
    assert command in _words(res.output)


@pytest.mark.parametrize(
    "args", [["loads"], ["loads", "--units", "field"], ["analyse", "--units", "field"]]
)
def test_tables_show_every_number_whole_in_80_columns(args):
    # squeezed into 80 columns, rich once cut cells with an ellipsis: "1,260..." for an MD
    res = runner.invoke(app, args, terminal_width=80)
    assert res.exit_code == 0, res.output
    assert "\u2026" not in res.output
    # the string loads table still has its nine columns' headers and a row per station
    if args[0] == "loads":
        assert "helical" in res.output and res.output.count(" ok ") >= 10


def test_drill_off_in_field_units_titles_its_panels_in_feet(tmp_path, monkeypatch):
    # each formation's panel said "... m MD" whatever --units asked for
    from matplotlib.axes import Axes

    titles = []
    set_title = Axes.set_title

    def recorded(self, label, *args, **kwargs):
        titles.append(label)
        return set_title(self, label, *args, **kwargs)

    monkeypatch.setattr(Axes, "set_title", recorded)

    # the tests themselves are drillsim.analysis's (tests/validation/test_drill_off.py): here
    # a drill-off's table as it gives one, linear ROP and an MSE that rises past its floor
    def table(scenario, md, rpm, wobs, flow_rate, well=None):
        wobs = np.asarray(wobs, dtype=float)
        return pd.DataFrame(
            {"wob [N]": wobs, "rop [m/s]": wobs * 1e-8, "mse [Pa]": 1e8 + wobs * (wobs > wobs[1])}
        )

    monkeypatch.setattr("drillsim.analysis.drill_off", table)
    out = tmp_path / "d.png"
    args = ["drill-off", "short", "--steps", "3", "--flow", "2000 L/min", "--units", "field"]
    res = runner.invoke(app, [*args, "-o", str(out)])
    assert res.exit_code == 0, res.output
    panels = [t for t in titles if t.endswith(" MD")]
    assert len(panels) == 2  # the short well's shale and sand
    assert all(t.endswith(" ft MD") for t in panels), panels


def test_hydraulics_in_field_units_trips_at_round_field_speeds():
    # the surge and swab table was tabulated at 0.25-1.5 m/s, so its rows read 49.2, 98.4
    # and 196.9 ft/min; in field units they are 50-300 ft/min, the speeds a driller names
    res = runner.invoke(app, ["hydraulics", "short", "--units", "field"], terminal_width=200)
    assert res.exit_code == 0, res.output
    # the first cell of the tripping table's rows (five columns: six rules)
    speeds = {ln.split("│")[1].strip() for ln in res.output.splitlines() if ln.count("│") == 6}
    assert {"-200.0", "-100.0", "-50.0", "50.0", "100.0", "200.0", "300.0"} <= speeds
    assert "196.9" not in res.output


def test_version_names_drillsim_and_what_it_runs_on():
    import importlib.metadata
    import platform

    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0, res.output
    said = _words(res.output)
    # read independently of the package: pip's metadata and the interpreter running the test
    assert said.startswith(f"drillsim {importlib.metadata.version('drillsim')} ")
    assert f"Python {platform.python_version()}" in said
    assert f"numba {importlib.metadata.version('numba')}" in said
    # the option runs before any command, and a command still runs without it
    assert runner.invoke(app, ["--version", "convert", "1 in", "mm"]).output == res.output
    assert "25.4 mm" in runner.invoke(app, ["convert", "1 in", "mm"]).output


def test_an_output_in_a_missing_folder_is_written_there(tmp_path):
    # as the folder outputs (calibrate, replay) already were; a PNG into a new folder once
    # ended in matplotlib's FileNotFoundError traceback
    plot = tmp_path / "new" / "sub" / "loads.png"
    res = runner.invoke(app, ["loads", "short", "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_an_output_that_is_a_folder_or_cannot_be_made_is_a_usage_error(tmp_path):
    a_file = tmp_path / "a_file.txt"
    a_file.write_text("x")
    for args, option, said in (
        (["sss-map", "short", "-o", str(tmp_path)], "--output", "is a folder"),
        (["drill-off", "short", "-o", str(a_file / "x.png")], "--output", "is a file, not a"),
        (["loads", "short", "--plot", str(a_file / "x" / "y.png")], "--plot", "is a file, not"),
    ):
        res = runner.invoke(app, args)
        words = _words(res.output)
        assert res.exit_code == 2, (args, res.output)
        assert option in words and said in words, (args, words)
        assert "Traceback" not in res.output


def test_run_refuses_an_unknown_unit_system_before_drilling(tmp_path):
    store = tmp_path / "runs"
    res = runner.invoke(app, ["run", "short", "--store", str(store), "--units", "imperial"])
    assert res.exit_code == 2 and "'imperial'; use si, field or metric" in _words(res.output)
    assert not store.exists()  # nothing was written


def test_run_refuses_a_summary_path_it_cannot_write_before_drilling(tmp_path):
    a_file = tmp_path / "a_file.txt"
    a_file.write_text("x")
    store = tmp_path / "store"
    res = runner.invoke(
        app,
        ["run", "short", "--store", str(store), "--summary-json", str(a_file / "s.json")],
    )
    assert res.exit_code == 2 and "--summary-json" in _words(res.output)
    # refused before the run: no run was recorded (no store was even made)
    assert not (store / "drillsim.sqlite").exists()


def test_a_write_that_fails_says_so_with_its_path(tmp_path, monkeypatch, short_55m):
    import errno

    import yaml

    import drillsim.report

    well = tmp_path / "short-55m.yaml"
    well.write_text(yaml.safe_dump(short_55m))
    store = tmp_path / "store"
    assert (
        runner.invoke(app, ["run", str(well), "--store", str(store), "--no-exports"]).exit_code == 0
    )

    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    # a disk that fills while the report is written (the store's own faults: test_store_faults)
    monkeypatch.setattr(drillsim.report, "write_report", full_disk)
    out = tmp_path / "r.html"
    res = runner.invoke(app, ["report", "1", "--store", str(store), "-o", str(out)])
    words = _words(res.output)
    assert res.exit_code == 1, res.output
    assert f"could not write {out}" in words and "No space left on device" in words
    assert "Traceback" not in res.output


def test_a_report_of_a_run_whose_stored_scenario_no_longer_validates_says_so(tmp_path, short_55m):
    # a run an earlier drillsim recorded, with a roadmap flow today's loader refuses (under the
    # MWD's minimum): the report cannot be drawn, and says why instead of a traceback
    import sqlite3

    import yaml

    well = tmp_path / "short-55m.yaml"
    well.write_text(yaml.safe_dump(short_55m))
    store = tmp_path / "store"
    drilled = runner.invoke(app, ["run", str(well), "--store", str(store), "--no-exports"])
    assert drilled.exit_code == 0, drilled.output
    old = dict(short_55m)
    old["roadmap"] = [{**short_55m["roadmap"][0], "flow_rate": "200 L/min"}]
    con = sqlite3.connect(store / "drillsim.sqlite")
    try:
        with con:
            con.execute("UPDATE runs SET scenario_yaml = ? WHERE id = 1", (yaml.safe_dump(old),))
    finally:
        con.close()
    res = runner.invoke(app, ["report", "1", "--store", str(store)])
    words = _words(res.output)
    assert res.exit_code == 2, res.output
    assert "stored scenario does not validate" in words and "200 L/min" in words
    assert "Traceback" not in res.output
    # the run itself is still read
    exported = runner.invoke(
        app, ["export", "1", "--store", str(store), "-o", str(tmp_path / "l.csv")]
    )
    assert exported.exit_code == 0 and (tmp_path / "l.csv").stat().st_size > 0
