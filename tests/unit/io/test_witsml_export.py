"""The WITSML 1.4.1.1 export: read back by drillsim's readers with equal values, and shaped
like the Volve documents (an independent XML parse finds their elements and units)."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from drillsim.io import witsml_export
from drillsim.io.exports import definitive_survey
from drillsim.io.witsml import read_witsml_log, read_witsml_trajectory
from drillsim.io.witsml_export import export_witsml
from drillsim.runner import make_runner
from drillsim.store import RunStore
from tests.conftest import SHARED_DATA

NS = "{http://www.witsml.org/schemas/1series}"
VOLVE = SHARED_DATA / "volve" / "15_9-F-9"


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    store = tmp_path_factory.mktemp("witsml-store")
    r = make_runner("short", store)
    r.start()
    while r.simulator.hole_depth < 1232.0:  # past the first survey station
        r.step()
    r.finish()
    out = tmp_path_factory.mktemp("witsml")
    rs = RunStore(store, create=False)
    old = witsml_export.ROWS_PER_FILE
    witsml_export.ROWS_PER_FILE = 1000  # several chunks, as the Volve logs come
    try:
        files = export_witsml(rs, 1, out)
        log = rs.log(1)
        survey = definitive_survey(rs, 1)
    finally:
        witsml_export.ROWS_PER_FILE = old
        rs.close()
    return out, files, log, survey


def test_the_tree_has_each_object(exported):
    out, files, log, _ = exported
    assert (out / "well" / "1.xml").is_file() and (out / "wellbore" / "1.xml").is_file()
    assert (out / "trajectory" / "1.xml").is_file()
    chunks = sorted((out / "log").glob("1_*.xml"))
    assert len(chunks) == -(-len(log) // 1000)
    for f in files:
        root = ET.parse(f).getroot()
        assert root.tag.startswith(NS) and root.get("version") == "1.4.1.1"


def test_the_log_reads_back_equal(exported):
    out, _, log, _ = exported
    back = read_witsml_log(sorted((out / "log").glob("1_*.xml")))
    assert len(back) == len(log)
    elapsed = (back.index - back.index[0]).total_seconds().to_numpy()
    np.testing.assert_allclose(elapsed, log.index.to_numpy() - log.index[0], atol=1e-3)
    pairs = {
        "HKLA [N]": "hookload [N]",
        "DBTM [m]": "bit_depth [m]",
        "DMEA [m]": "hole_depth [m]",
        "TQA [N.m]": "surface_torque [N.m]",
        "SPPA [Pa]": "spp [Pa]",
        "MFIA [m3/s]": "flow_in [m3/s]",
        "ROPA [m/s]": "rop [m/s]",
        "RPMA [rpm]": "surface_rpm [rpm]",
        "SINC [deg]": "mwd_inc [deg]",  # written in rad, read back in degrees
        "MSE [Pa]": "mse [Pa]",
    }
    for ours, logged in pairs.items():
        # the log is float32, written by repr: equal but for the degree <-> rad round trip
        np.testing.assert_allclose(
            back[ours].to_numpy(), log[logged].to_numpy(), rtol=1e-12, atol=1e-9, err_msg=ours
        )


def test_the_trajectory_reads_back_equal(exported):
    out, _, _, survey = exported
    sv = read_witsml_trajectory(out / "trajectory" / "1.xml")
    np.testing.assert_allclose(sv.md, survey["MD [m]"], atol=1e-9)
    np.testing.assert_allclose(sv.inc, survey["Inc [deg]"], atol=1e-9)
    np.testing.assert_allclose(sv.azi, survey["Azi [deg]"], atol=1e-9)
    np.testing.assert_allclose(sv.tvd, survey["TVD [m]"], atol=1e-6)
    np.testing.assert_allclose(sv.reference["dls"], survey["DLS [deg/30m]"], atol=1e-9)


@pytest.mark.skipif(
    not VOLVE.is_dir(),
    reason=f"the Volve documents are absent at {VOLVE} (../shared/data or DRILLSIM_SHARED_DATA)",
)
def test_shaped_like_the_volve_documents(exported):
    out, _, _, _ = exported

    def station(path):
        traj = ET.parse(path).getroot().find(NS + "trajectory")
        st = traj.findall(NS + "trajectoryStation")[-1]
        return traj, {el.tag.removeprefix(NS): el.get("uom") for el in st}

    vt, volve = station(VOLVE / "trajectory" / "1.xml")
    ot, ours = station(out / "trajectory" / "1.xml")
    for tag in ("md", "tvd", "incl", "azi", "dispNs", "dispEw", "vertSect", "dls"):
        assert tag in volve and tag in ours, tag
        assert ours[tag] == volve[tag], (tag, ours[tag], volve[tag])
    for tag in ("nameWell", "nameWellbore", "name", "mdMn", "mdMx", "aziRef"):
        assert vt.find(NS + tag) is not None and ot.find(NS + tag) is not None, tag

    def log_header(path):
        lg = ET.parse(path).getroot().find(NS + "log")
        data = lg.find(NS + "logData")
        mn = data.findtext(NS + "mnemonicList").split(",")
        un = data.findtext(NS + "unitList").split(",")
        return lg, dict(zip(mn, un, strict=True))

    vl, vunits = log_header(sorted((VOLVE / "log" / "GenTime").glob("*.xml"))[0])
    ol, ounits = log_header(sorted((out / "log").glob("1_*.xml"))[0])
    for tag in ("indexType", "indexCurve", "nullValue", "direction", "startDateTimeIndex"):
        assert vl.findtext(NS + tag) is not None and ol.findtext(NS + tag) is not None, tag
    assert ol.findtext(NS + "indexType") == vl.findtext(NS + "indexType") == "date time"
    info = ol.find(NS + "logCurveInfo")
    for tag in ("mnemonic", "unit", "curveDescription", "typeLogData"):
        assert info.find(NS + tag) is not None, tag
    # the same quantity in the same unit symbol as Volve's rig log
    same = {
        "HKLD_AVG": "HKLA",
        "WOB_AVG": "WOBA",
        "TORQUE_AVG": "TQA",
        "FLOWIN": "MFIA",
        "ROP_AVG": "ROPA",
        "BITDEP": "DBTM",
        "Depth": "DMEA",
    }
    for volve_name, our_name in same.items():
        assert ounits[our_name] == vunits[volve_name], (our_name, volve_name)
