from typer.testing import CliRunner

from drillsim.cli import app

runner = CliRunner()


def test_run_default_well():
    res = runner.invoke(app, ["run"])
    assert res.exit_code == 0, res.output
    for text in ("Plan sections", "Torque & drag at TD", "pickup", "max WOB"):
        assert text in res.output


def test_run_field_units():
    res = runner.invoke(app, ["run", "--units", "field"])
    assert res.exit_code == 0
    assert "klbf" in res.output and "ft" in res.output


def test_run_rejects_bad_unit_system_and_well():
    assert runner.invoke(app, ["run", "--units", "cubits"]).exit_code != 0
    res = runner.invoke(app, ["run", "nowhere"])
    assert res.exit_code != 0 and "unknown well" in res.output


def test_survey_command(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("md,inc,azi\n0,0,0\n300,10,90\n")
    res = runner.invoke(app, ["survey", str(p)])
    assert res.exit_code == 0 and "300.00" in res.output
    bad = tmp_path / "b.csv"
    bad.write_text("md,inc\n0,0\n")
    res = runner.invoke(app, ["survey", str(bad)])
    assert res.exit_code == 2 and "no column for azi" in res.output


def test_convert_command():
    res = runner.invoke(app, ["convert", "10 ppg", "sg"])
    assert res.exit_code == 0 and "1.19826" in res.output
    assert runner.invoke(app, ["convert", "10 ppg", "m"]).exit_code == 2
