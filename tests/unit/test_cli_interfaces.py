"""The command line of the interfaces: serve's address rules, WITSML and WITS-named exports."""

from types import SimpleNamespace

import pytest
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.runner import make_runner

runner = CliRunner()


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A store holding a run of 300 steps, and that run's summary."""
    folder = tmp_path_factory.mktemp("cli-interfaces")
    r = make_runner("short", folder)
    r.start()
    for _ in range(300):
        r.step()
    return folder, r.finish()


@pytest.fixture(scope="module")
def store(finished):
    return finished[0]


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (["--host", "0.0.0.0"], "not a loopback address"),
        (["--wits", "tcp://192.0.2.1:5000"], "not a loopback address"),
        (["--wits", "tcp://127.0.0.1:70000"], "port must be a number"),
        (["--no-display"], "--no-display needs --wits"),
        (["--token", "short"], "at least 8 characters"),
    ],
)
def test_serve_refuses_what_it_should(args, match):
    res = runner.invoke(app, ["serve", "short", *args])
    assert res.exit_code == 2
    assert match in " ".join(res.output.split())


def test_export_witsml_and_wits_names(store, tmp_path):
    res = runner.invoke(
        app, ["export", "1", "--store", str(store), "--format", "witsml", "-o", str(tmp_path / "w")]
    )
    assert res.exit_code == 0, res.output
    assert (tmp_path / "w" / "trajectory" / "1.xml").is_file()
    assert sorted((tmp_path / "w" / "log").glob("1_*.xml"))
    out = tmp_path / "log.csv"
    res = runner.invoke(
        app, ["export", "1", "--store", str(store), "--names", "wits", "-o", str(out)]
    )
    assert res.exit_code == 0, res.output
    header = out.read_text().splitlines()[0]
    for col in ("HKLA [kN]", "WOBA [kN]", "SPPA [kPa]", "DMEA [m]", "ROPA [m/h]"):
        assert col in header, col
    res = runner.invoke(app, ["export", "1", "--store", str(store), "--names", "mud-log"])
    assert res.exit_code == 2 and "use export, wits" in " ".join(res.output.split())


def _served(summary, depths):
    """A stand-in for drillsim.control.drive: the readings at ``depths`` [m], then ``summary``
    (the server's run summary), without a server (a whole well through OPC UA takes a
    minute; tests/validation/test_opcua_lockstep.py drives a real one)."""

    async def drive(url, driller, *, user, password, steering, progress, **security):
        for i, md in enumerate(depths):
            progress(SimpleNamespace(hole_depth=md, time=3600.0 * i))
        return summary

    return drive


@pytest.mark.parametrize(
    ("system", "factor", "unit"),
    # 1 ft = 0.3048 m exactly (the international foot)
    [("metric", 1.0, "m"), ("field", 1.0 / 0.3048, "ft")],
)
def test_control_prints_progress_and_summary_in_the_units_asked(
    finished, monkeypatch, system, factor, unit
):
    import drillsim.control

    summary = dict(finished[1])
    summary["targets"] = [{"name": "T1", "miss_distance_m": 12.5}]
    monkeypatch.setattr(drillsim.control, "drive", _served(summary, [10.0, 70.0, 100.0, 130.0]))
    res = runner.invoke(
        app,
        ["control", "opc.tcp://127.0.0.1:4840", "--password", "x" * 8, "--units", system],
    )
    assert res.exit_code == 0, res.output
    lines = res.output.splitlines()
    # a progress line per 50 m of new hole: at 70 m and at 130 m, not at 10 m or 100 m
    progress = [ln.split() for ln in lines if ln.strip().endswith(" h") and " t " in ln]
    expected = [70.0 * factor, 130.0 * factor]
    # printed with one decimal: half of its last digit
    assert [float(p[0]) for p in progress] == pytest.approx(expected, abs=0.05)
    assert {p[1] for p in progress} == {unit}
    # the summary table as `drillsim run` prints it: the final depth and the miss converted
    rows = dict(
        [c.strip() for c in ln.strip().strip("│").split("│")] for ln in lines if ln.count("│") == 3
    )
    assert rows[f"final hole depth, MD ({unit})"] == f"{summary['final_md_m'] * factor:,.1f}"
    assert rows[f"miss distance, target T1 ({unit})"] == f"{12.5 * factor:.2f}"


def test_control_refuses_unknown_units_and_says_when_there_is_no_summary(monkeypatch):
    import drillsim.control

    def never(*args, **kwargs):  # the units are checked before any connection
        raise AssertionError("connected")

    monkeypatch.setattr(drillsim.control, "drive", never)
    args = ["control", "opc.tcp://127.0.0.1:4840", "--password", "x" * 8]
    res = runner.invoke(app, [*args, "--units", "imperial"])
    assert res.exit_code == 2
    assert "use si, field or metric" in " ".join(res.output.split())
    monkeypatch.setattr(drillsim.control, "drive", _served({}, [10.0]))
    res = runner.invoke(app, args)
    assert res.exit_code == 1
    assert "no summary" in res.output


def test_paths_are_printed_as_they_are(store, tmp_path):
    # rich read "[b]" in a path as bold markup and dropped it, and wrapped a long path at the
    # 80 columns it takes for a pipe: the line printed named a file that was not written
    out = tmp_path / "run [b]" / ("a-long-folder-name-" * 5) / "log.csv"
    out.parent.mkdir(parents=True)
    res = runner.invoke(app, ["export", "1", "--store", str(store), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert out.is_file()
    assert f"wrote {out}" in res.output.splitlines()


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--cert", "c.der"], "--cert and --key go together"),
        (["--server-cert", "s.der"], "needs --cert and --key"),
    ],
)
def test_control_refuses_half_a_certificate(monkeypatch, tmp_path, extra, match):
    import drillsim.control

    def never(*args, **kwargs):  # refused before any connection
        raise AssertionError("connected")

    monkeypatch.setattr(drillsim.control, "drive", never)
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["control", "opc.tcp://127.0.0.1:4840", "--password", "x" * 8, *extra])
    assert res.exit_code == 2
    assert match in " ".join(res.output.split())
    assert not list(tmp_path.iterdir())  # and nothing made


def test_serve_refuses_half_a_certificate(tmp_path):
    res = runner.invoke(
        app,
        [
            "serve",
            "short",
            "--opcua",
            "opc.tcp://127.0.0.1:4840",
            "--no-display",
            "--opcua-key",
            str(tmp_path / "k.pem"),
        ],
    )
    assert res.exit_code == 2
    assert "--opcua-cert and --opcua-key go together" in " ".join(res.output.split())
