"""drillsim.report: a run's summary as people read it, in the unit system asked for."""

import pytest

from drillsim.report import summary_rows

SUMMARY = {
    "td_reached": True,
    "final_md_m": 3048.0,  # 10,000 ft exactly (1 ft = 0.3048 m)
    "simulated_time_s": 7200.0,
    "average_rop_m_per_h": 30.48,  # 100 ft/h
    "tortuosity_deg_per_30m": 1.0,  # 1.016 deg/100 ft (30.48 m / 30 m)
    "stick_slip_time_fraction": 0.0125,
    "bit_dull_grade": 2.5,
    "targets": [{"name": "T1", "miss_distance_m": 0.3048}],
}


def test_the_summary_in_field_units_converts_lengths_rop_and_tortuosity():
    rows = {label: (value, unit) for label, value, unit in summary_rows(SUMMARY, "field")}
    assert rows["final hole depth, MD"] == ("10,000.0", "ft")
    assert rows["average on-bottom ROP"] == ("100", "ft/h")
    assert rows["tortuosity over the plan"] == ("1.016", "deg/100ft")
    assert rows["miss distance, target T1"] == ("1.00", "ft")
    # what has no unit system is as in metric
    assert rows["simulated time to the end"] == ("2.00", "h")
    assert rows["rotating time in stick-slip"] == ("1.25", "%")
    assert rows["TD reached"] == ("yes", "")


def test_the_summary_in_metric_is_as_the_keys_say():
    rows = {label: (value, unit) for label, value, unit in summary_rows(SUMMARY)}
    assert rows["final hole depth, MD"] == ("3,048.0", "m")
    assert rows["average on-bottom ROP"] == ("30.48", "m/h")
    assert rows["tortuosity over the plan"] == ("1.000", "deg/30 m")


def test_the_summary_rows_keep_the_order_asked_and_skip_what_is_missing():
    rows = summary_rows(SUMMARY, "metric", ["bit_dull_grade", "events", "final_md_m"])
    assert [r[0] for r in rows] == [
        "bit dull grade at the end, IADC",
        "final hole depth, MD",
        "miss distance, target T1",
    ]


def test_an_unknown_unit_system_is_named():
    with pytest.raises(ValueError, match=r"system must be one of .*'imperial'"):
        summary_rows(SUMMARY, "imperial")


def test_names_with_dollar_signs_are_drawn_as_written(tmp_path):
    # matplotlib read a pair of "$" in a formation's name as mathtext: "Sand $50$" came out
    # with an italic 50, and "Hod $\frac$" stopped the report with a parse error
    import yaml

    from drillsim.report import write_report
    from drillsim.runner import make_runner
    from drillsim.scenario import load_scenario, scenario_yaml
    from drillsim.store import RunStore

    data = yaml.safe_load(scenario_yaml("short"))
    # the second formation's top is the one drawn (the first starts at the surface)
    data["formations"][0]["name"] = "Sand $50$"
    data["formations"][1]["name"] = r"Hod $\frac$ chalk"
    r = make_runner(load_scenario(data), tmp_path)
    r.start()
    for _ in range(60):
        r.step()
    run_id = r.finish()["run_id"]
    rs = RunStore(tmp_path, create=False)
    try:
        write_report(rs, run_id, tmp_path / "report.html")
    finally:
        rs.close()
    page = (tmp_path / "report.html").read_text()
    assert "data:image/png" in page  # its plots drawn, the formation tops' names on them
