"""The command line of the interfaces: serve's address rules, WITSML and WITS-named exports."""

import pytest
from typer.testing import CliRunner

from drillsim.cli import app
from drillsim.runner import make_runner

runner = CliRunner()


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli-interfaces")
    r = make_runner("short", folder)
    r.start()
    for _ in range(300):
        r.step()
    r.finish()
    return folder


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
