"""Fuzz the command line: random values for the arguments a person types give a result or a
clear usage error (exit 0 or 2, a message) -- never a traceback. Bounded: derandomized, a few
dozen examples per command (the engineering commands take a second each)."""

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from drillsim.cli import app

runner = CliRunner()

WORDS = st.one_of(
    st.text(max_size=16),
    st.sampled_from(
        [
            "nan",
            "inf",
            "-1 m",
            "0",
            "1e308 kN",
            "2500 m",
            "150 kN",
            "12 t",
            "3 furlongs",
            "8 kN.m",
            "20 m/h",
            "2200 L/min",
            "-5 kN",
            "1e-9 m",
            "pickup",
            "sliding",
            "--",
            "-x",
        ]
    ),
)


def _quantity(units_):
    """A number (any float, including 0, negatives, huge and tiny) with one of these units --
    or any of WORDS."""
    number = st.one_of(
        st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12),
        st.sampled_from([0.0, 1e-12, 1e300, -1.0]),
    )
    return st.one_of(st.builds(lambda x, u: f"{x:g} {u}", number, st.sampled_from(units_)), WORDS)


def _clean(res):
    # exit 0 (a result) or 2 (a usage error with its message); an uncaught exception is the
    # only thing CliRunner reports as an exception other than SystemExit
    assert res.exception is None or isinstance(res.exception, SystemExit), res.output
    assert res.exit_code in (0, 2), (res.exit_code, res.output)
    assert "Traceback" not in res.output


@settings(max_examples=80, deadline=None, derandomize=True)
@given(
    quantity=_quantity(["m", "ft", "psi", "bar", "sg", "ppg", "psi/ft", "t", "klbf", "in"]),
    unit=st.one_of(st.sampled_from(["m", "ft", "bar", "sg", "kPa/m", "klbf", "kN", "mm"]), WORDS),
)
def test_convert_fuzz(quantity, unit):
    _clean(runner.invoke(app, ["convert", quantity, unit]))


@settings(
    max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    depth=_quantity(["m", "ft"]),
    mode=st.one_of(
        st.sampled_from(["pickup", "slackoff", "rotating", "drilling", "sliding"]), WORDS
    ),
    wob=_quantity(["kN", "klbf", "t"]),
    units_=st.sampled_from(["metric", "field", "si", "x"]),
)
def test_loads_fuzz(depth, mode, wob, units_):
    _clean(
        runner.invoke(
            app,
            ["loads", "short", "--depth", depth, "--mode", mode, "--wob", wob, "--units", units_],
        )
    )


@settings(
    max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    flow=_quantity(["L/min", "gpm", "m^3/s"]),
    rop=_quantity(["m/h", "ft/h"]),
    margin=_quantity(["sg", "ppg"]),
)
@example(flow="-9.0665e-27 gpm", rop="0", margin="0")  # found by this test: a traceback once
def test_hydraulics_fuzz(flow, rop, margin):
    _clean(
        runner.invoke(
            app, ["hydraulics", "short", "--flow", flow, "--rop", rop, "--margin", margin]
        )
    )


# -- paths ---------------------------------------------------------------------------------------
#: What a person may give where a file goes: a folder, bytes that are no text, an empty file, a
#: name that does not exist, a name under a file.
BAD_PATHS = ("folder", "junk.yaml", "empty.yaml", "missing.yaml", "a_file/x.yaml", "junk.csv")

#: Every command reading a path the user names ({p}); the other arguments are good ones.
PATH_COMMANDS = (
    ["run", "{p}", "--store", "store", "--no-exports"],
    ["scenario", "validate", "{p}"],
    ["analyse", "{p}"],
    ["loads", "{p}"],
    ["bit", "{p}"],
    ["hydraulics", "{p}"],
    ["sss-map", "{p}", "-o", "map.png", "--points", "3"],
    ["drill-off", "{p}", "-o", "off.png"],
    ["survey", "{p}"],
    ["calibrate", "{p}", "--scenario", "short", "-o", "cal"],
    ["calibrate", "log.csv", "--scenario", "{p}", "-o", "cal"],
    ["calibrate", "log.csv", "--scenario", "short", "--survey", "{p}", "-o", "cal"],
    ["replay", "{p}", "--scenario", "short", "-o", "rep"],
    ["sweep", "{p}", "-o", "sweep"],
    ["sweep", "report", "{p}"],
    ["scenario", "from-witsml", "{p}"],
    ["runs", "--store", "{p}"],
    ["export", "1", "--store", "{p}"],
    ["report", "1", "--store", "{p}"],
)


def test_a_bad_path_is_an_error_exit_never_a_traceback(tmp_path, monkeypatch):
    # once: a folder as the scenario (IsADirectoryError), a binary sweep spec
    # (UnicodeDecodeError), an unknown sweep scenario (ScenarioError) escaped as tracebacks
    monkeypatch.chdir(tmp_path)
    (tmp_path / "folder").mkdir()
    (tmp_path / "junk.yaml").write_bytes(bytes(range(128, 256)) * 8)
    (tmp_path / "junk.csv").write_bytes(bytes(range(128, 256)) * 8)
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "a_file").write_text("x")
    rows = ["DEPT,HKLD,SWOB,TQA,RPM,SPPA,TFLO,ROP", "m,kN,kN,kN.m,rpm,kPa,L/min,m/h"]
    rows += [f"{1205 + 2 * i},560,80,6.5,150,14000,2200,25" for i in range(60)]
    (tmp_path / "log.csv").write_text("\n".join(rows) + "\n")  # a good log beside a bad path
    for command in PATH_COMMANDS:
        for path in BAD_PATHS:
            args = [a.replace("{p}", path) for a in command]
            res = runner.invoke(app, args)
            # an error exit (1: refused after reading, 2: a usage error) with a message
            assert res.exit_code in (1, 2), (args, res.exit_code, res.output)
            assert isinstance(res.exception, SystemExit), (args, repr(res.exception))
            assert res.output.strip(), args
