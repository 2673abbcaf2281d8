"""drillsim._text through the readers that use it: files as Windows tools write them.

The encoded bytes come from Python's codecs, the way each tool writes the text: Windows
PowerShell 5's ``>`` (UTF-16 LE with a byte-order mark, CRLF line ends), Notepad's "UTF-16 BE",
Excel's "CSV UTF-8" (UTF-8 with a mark), UTF-32 with a mark, and Latin-1 without one.
"""

from __future__ import annotations

import codecs
import dataclasses
import json

import pytest
import yaml

from drillsim.io import read_survey_csv
from drillsim.io.drilling_log import LogError, read_drilling_log
from drillsim.scenario import ScenarioError, load_scenario, scenario_yaml
from drillsim.sweep import SweepError, load_spec


def _crlf(text: str) -> str:
    return text.replace("\n", "\r\n")


#: (name, bytes of a text as that tool writes it)
WRITERS = {
    "powershell-5 (utf-16 le, bom, crlf)": lambda t: (
        codecs.BOM_UTF16_LE + _crlf(t).encode("utf-16-le")
    ),
    "utf-16 be, bom": lambda t: codecs.BOM_UTF16_BE + t.encode("utf-16-be"),
    "utf-8, bom, crlf": lambda t: codecs.BOM_UTF8 + _crlf(t).encode("utf-8"),
    "utf-32 le, bom": lambda t: codecs.BOM_UTF32_LE + t.encode("utf-32-le"),
    "old mac (utf-8, cr)": lambda t: t.replace("\n", "\r").encode("utf-8"),
}


@pytest.mark.parametrize("writer", WRITERS, ids=list(WRITERS))
def test_a_scenario_written_by_a_windows_tool_reads_as_the_utf8_one(tmp_path, writer):
    # before: "cannot be read: 'utf-8' codec can't decode byte 0xff in position 0"
    p = tmp_path / "my.yaml"
    p.write_bytes(WRITERS[writer](scenario_yaml("short")))
    assert load_scenario(p) == load_scenario("short")


def test_a_json_scenario_with_a_utf8_mark_reads(tmp_path):
    # json.loads refuses a text that starts with the mark ("Unexpected UTF-8 BOM")
    p = tmp_path / "my.json"
    p.write_bytes(codecs.BOM_UTF8 + json.dumps(yaml.safe_load(scenario_yaml("short"))).encode())
    assert load_scenario(p) == load_scenario("short")


def test_a_scenario_in_latin1_is_refused_with_what_to_do(tmp_path):
    p = tmp_path / "my.yaml"
    p.write_bytes(scenario_yaml("short").replace("short", "Sørvest", 1).encode("latin-1"))
    with pytest.raises(ScenarioError, match="save it as UTF-8") as err:
        load_scenario(p)
    assert "my.yaml" in str(err.value) and "position" in str(err.value)


def _read_both(tmp_path, text, writer, read):
    """``read`` of ``text`` saved as UTF-8, and as ``writer`` writes it."""
    plain, other = tmp_path / "plain.csv", tmp_path / "other.csv"
    plain.write_bytes(text.encode("utf-8"))
    other.write_bytes(WRITERS[writer](text))
    return read(plain), read(other)


SURVEY = "MD [m],Inc [deg],Azi [deg]\n0,0,0\n500,10,45\n1000,30,50\n"


@pytest.mark.parametrize("writer", WRITERS, ids=list(WRITERS))
def test_a_survey_csv_written_by_a_windows_tool_reads_as_the_utf8_one(tmp_path, writer):
    a, b = _read_both(tmp_path, SURVEY, writer, read_survey_csv)
    assert a.md.tolist() == b.md.tolist() and a.tvd.tolist() == b.tvd.tolist()
    assert b.md[-1] == 1000.0


LOG = "DEPT,HKLD,SWOB\nm,kN,kN\n1000,200,20\n1001,201,21\n"


@pytest.mark.parametrize("writer", WRITERS, ids=list(WRITERS))
def test_a_drilling_log_written_by_a_windows_tool_reads_as_the_utf8_one(tmp_path, writer):
    # before: a UTF-16 log was read as Latin-1, its header "ÿþD\x00E\x00..." matching nothing
    a, b = _read_both(tmp_path, LOG, writer, read_drilling_log)
    assert b.values("hookload").tolist() == a.values("hookload").tolist() == [200e3, 201e3]


def test_a_latin1_drilling_log_still_reads(tmp_path):
    # older rig software: Latin-1 without a mark, a degree sign in a header
    p = tmp_path / "old.csv"
    p.write_bytes("DEPT,HKLD,SWOB,Comment\nm,kN,kN,-\n1000,200,20,Sørvest 30°\n".encode("latin-1"))
    assert read_drilling_log(p).values("hookload").tolist() == [200e3]


def test_a_sweep_spec_written_by_powershell_reads(tmp_path):
    spec = {
        "name": "süd",
        "scenario": "short",
        "samples": 2,
        "seed": 1,
        "parameters": {"mud.density": {"choice": ["1.15 sg", "1.2 sg"]}},
    }
    p = tmp_path / "spec.yaml"
    text = yaml.safe_dump(spec, allow_unicode=True)
    p.write_bytes(WRITERS["powershell-5 (utf-16 le, bom, crlf)"](text))
    got = load_spec(p)
    assert got.source == p  # where it was read from; the rest as the same spec given as data
    assert dataclasses.replace(got, source=None) == load_spec(spec)


def test_a_truncated_utf16_file_is_an_error_naming_it(tmp_path):
    # a byte-order mark, then an odd number of bytes: not UTF-16 (found by the log's fuzz test)
    p = tmp_path / "cut.csv"
    p.write_bytes(WRITERS["powershell-5 (utf-16 le, bom, crlf)"](LOG)[:-1])
    with pytest.raises(LogError, match=r"cut\.csv: cannot be read as text"):
        read_drilling_log(p)
    p.write_bytes(WRITERS["powershell-5 (utf-16 le, bom, crlf)"](SURVEY)[:-1])
    with pytest.raises(ValueError, match=r"cut\.csv: cannot be read as text.*save it as UTF-8"):
        read_survey_csv(p)


def test_a_log_from_a_spreadsheet_in_a_decimal_comma_locale_reads(tmp_path):
    # Excel in a Norwegian or German locale saves "CSV" with semicolons and decimal commas,
    # and "Unicode text" as UTF-16 with tabs: both read as the comma-separated file
    plain = tmp_path / "plain.csv"
    plain.write_bytes(b"DEPT,HKLD,SWOB\nm,kN,kN\n1000.5,200.25,20\n1001.5,201,-2.5e1\n")
    semicolons = tmp_path / "semicolons.csv"
    semicolons.write_bytes(
        "DEPT;HKLD;SWOB\r\nm;kN;kN\r\n1000,5;200,25;20\r\n1001,5;201;-2,5e1\r\n".encode("cp1252")
    )
    tabs = tmp_path / "tabs.txt"
    tabs.write_bytes(
        WRITERS["powershell-5 (utf-16 le, bom, crlf)"](
            "DEPT\tHKLD\tSWOB\nm\tkN\tkN\n1000,5\t200,25\t20\n1001,5\t201\t-2,5e1\n"
        )
    )
    want = read_drilling_log(plain)
    assert want.values("hookload").tolist() == [200.25e3, 201e3]  # the file's numbers, in N
    for p in (semicolons, tabs):
        got = read_drilling_log(p, format="csv")
        assert got.position.tolist() == want.position.tolist()
        for channel in ("hookload", "wob_surface"):
            assert got.values(channel).tolist() == want.values(channel).tolist()


@pytest.mark.parametrize(
    "text",
    [
        "MD [m];Inc [deg];Azi [deg]\n0;0;0\n500,5;10,25;45\n1000;30;50,5\n",
        "MD [m]\tInc [deg]\tAzi [deg]\n0\t0\t0\n500,5\t10,25\t45\n1000\t30\t50,5\n",
        "MD Inc Azi\nm deg deg\n0 0 0\n500,5 10,25 45\n1000 30 50,5\n",
    ],
    ids=["semicolons", "tabs", "blanks"],
)
def test_a_survey_with_decimal_commas_reads_as_the_comma_separated_one(tmp_path, text):
    plain, other = tmp_path / "plain.csv", tmp_path / "other.csv"
    plain.write_text("MD [m],Inc [deg],Azi [deg]\n0,0,0\n500.5,10.25,45\n1000,30,50.5\n")
    other.write_text(text)
    a, b = read_survey_csv(plain), read_survey_csv(other)
    assert b.md.tolist() == a.md.tolist() == [0.0, 500.5, 1000.0]
    assert b.inc.tolist() == a.inc.tolist() and b.azi.tolist() == a.azi.tolist()
    assert b.tvd.tolist() == a.tvd.tolist()


# -- a key given twice -------------------------------------------------------------------------


def test_a_scenario_key_given_twice_is_refused_naming_it_and_both_lines(tmp_path):
    # before: loaded, drilling with the second density and no word of the first
    text = scenario_yaml("short").replace(
        "mud: {density: 1.2 sg}", "mud:\n  density: 1.2 sg\n  density: 1.5 sg"
    )
    line = text.splitlines().index("  density: 1.2 sg") + 1
    p = tmp_path / "edited.yaml"
    p.write_text(text)
    with pytest.raises(ScenarioError, match="'density' a second time") as err:
        load_scenario(p)
    assert f"first on line {line}" in str(err.value) and f"line {line + 1}" in str(err.value)


def test_a_scenario_section_given_twice_is_refused(tmp_path):
    p = tmp_path / "edited.yaml"
    p.write_text(scenario_yaml("short") + "mud: {density: 1.6 sg}\n")
    with pytest.raises(ScenarioError, match="'mud' a second time"):
        load_scenario(p)


def test_a_json_scenario_name_given_twice_is_refused(tmp_path):
    data = yaml.safe_load(scenario_yaml("short"))
    text = json.dumps(data)[:-1] + ', "mud": {"density": "1.6 sg"}}'
    p = tmp_path / "edited.json"
    p.write_text(text)
    with pytest.raises(ScenarioError, match="'mud' is given twice"):
        load_scenario(p)


def test_a_merge_key_may_still_be_overridden(tmp_path):
    # YAML's merge key brings an anchor's keys, which the keys beside it override: not a repeat
    stage = "{from_md: 0 m, wob: 10 t, rpm: 150, flow_rate: 2200 L/min, rop_max: 90 m/h}"
    text = scenario_yaml("short")
    assert f"  - {stage}\n" in text
    text = text.replace(
        f"  - {stage}\n", f"  - &stage {stage}\n  - {{<<: *stage, from_md: 800 m, wob: 12 t}}\n"
    )
    p = tmp_path / "merged.yaml"
    p.write_text(text)
    first, second = load_scenario(p).roadmap
    assert second.from_md == 800.0 and second.rpm == first.rpm == 150.0
    # 12 t of weight is 12,000 kg x 9.80665 m/s^2 (standard gravity, the units layer's)
    assert second.wob == pytest.approx(12e3 * 9.80665)


def test_a_sweep_spec_key_given_twice_is_refused(tmp_path):
    text = "name: t\nscenario: short\nsamples: 2\nsamples: 20\nparameters: {}\n"
    p = tmp_path / "spec.yaml"
    p.write_text(text)
    for spec in (p, text):
        with pytest.raises(SweepError, match="'samples' a second time"):
            load_spec(spec)
