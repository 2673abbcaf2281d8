"""WITS level 0: records as the standard writes them, read back by an independent decoder
(``witskit``, which the project did not write), equal to the run's log at the same second."""

import socket
import threading
import time
from datetime import datetime

import numpy as np
import pytest

from drillsim.io.exports import export_log, log_frame
from drillsim.io.wits import ITEMS, WitsStream, encode_record, mnemonic, parse_address
from drillsim.runner import make_runner
from drillsim.store import RunStore


def test_a_record_is_framed_by_the_standard():
    rec = encode_record({"0108": 1234.5, "0114": 45.6789, "0120": float("nan")})
    assert rec.startswith("&&\r\n") and rec.endswith("!!\r\n")
    lines = rec.split("\r\n")
    assert lines[1] == "01081234.50"  # DBTM to the centimetre
    assert lines[2] == "011445.679"  # HKLA in kDaN, three decimals
    assert "0120" not in rec  # no NaN in WITS: the item is left out
    with pytest.raises(ValueError, match="four digits"):
        encode_record({"108": 1.0})


def test_items_and_mnemonics_follow_the_standard():
    # record 1 of WITS0 (the standard's numbering): 08 DBTM, 10 DMEA, 14 HKLA, 21 SPPA
    assert {c: ITEMS[c].mnemonic for c in ("0108", "0110", "0114", "0121")} == {
        "0108": "DBTM",
        "0110": "DMEA",
        "0114": "HKLA",
        "0121": "SPPA",
    }
    assert mnemonic("hookload") == "HKLA" and mnemonic("wob_surface") == "WOBA"
    # 1 kDaN = 10 kN; 1 m/s = 3600 m/h; 1 m3/s = 60,000 L/min
    assert ITEMS["0114"].factor * 1e4 == pytest.approx(1.0)
    assert ITEMS["0113"].factor == pytest.approx(3600.0)
    assert ITEMS["0130"].factor == pytest.approx(60_000.0)


def test_addresses():
    assert parse_address("tcp://127.0.0.1:5001", 5000) == ("127.0.0.1", 5001)
    assert parse_address(":5002", 5000) == ("127.0.0.1", 5002)
    assert parse_address("localhost", 5000) == ("localhost", 5000)
    with pytest.raises(ValueError, match="port"):
        parse_address("tcp://127.0.0.1:99999", 5000)


def test_exports_take_the_wits_mnemonics(tmp_path):
    r = make_runner("short", tmp_path)
    r.start()
    for _ in range(200):
        r.step()
    r.finish()
    rs = RunStore(tmp_path, create=False)
    try:
        frame = log_frame(rs, 1, names="wits")
        for col in ("HKLA [kN]", "SPPA [kPa]", "DBTM [m]", "DMEA [m]", "RPMA [rpm]"):
            assert col in frame.columns, col
        assert "Stick-Slip Severity [-]" in frame.columns  # no WITS item: its own name
        lasio = pytest.importorskip("lasio")
        path = export_log(rs, 1, "las", tmp_path / "w.las", names="wits")
        las = lasio.read(path)  # an independent reader
        assert "HKLA" in las.keys() and las.curves["HKLA"].unit == "kN"
        np.testing.assert_allclose(las["HKLA"], frame["HKLA [kN]"], rtol=1e-5)
    finally:
        rs.close()


witskit = pytest.importorskip("witskit", reason="the independent WITS decoder (witskit)")


def _listen(port, out, stop):
    from witskit.transport.tcp_reader import TCPReader

    reader = TCPReader("127.0.0.1", port, send_handshake=False)
    for frame in reader.stream():
        out.append(frame)
        if stop.is_set():
            break


def test_an_independent_listener_reads_the_stream_equal_to_the_log(tmp_path):
    from loguru import logger
    from witskit.decoder.wits_decoder import WITSDecoder

    logger.remove()  # witskit logs every item it decodes at DEBUG

    # at 1,000x real time (1,000 records a second; the stream's 4,096-record queue holds four
    # seconds of them): a listener on a loaded machine keeps up, and the stream drops records
    # only for one that does not. Unpaced, the run once produced records faster than the
    # listener's thread was scheduled beside a busy test session, and the stream rightly
    # dropped some
    runner = make_runner("short", tmp_path, realtime=1000.0)
    stream = WitsStream("127.0.0.1", 0)
    stream.attach(runner)
    frames, stop = [], threading.Event()
    listener = threading.Thread(target=_listen, args=(stream.port, frames, stop), daemon=True)
    listener.start()
    # a second listener that goes away at once: the run goes on
    quitter = socket.create_connection(("127.0.0.1", stream.port))
    t0 = time.perf_counter()
    while stream.listeners < 2:
        assert time.perf_counter() - t0 < 10
        time.sleep(0.01)
    quitter.close()
    runner.start()
    while runner.simulator.hole_depth < 1232.0:  # past the first survey station (28.5 m)
        runner.step()
    runner.finish()
    # until the listener has had everything: its count stands still for half a second (the
    # stream's `sent` also counts what was queued for the listener that went away)
    t0, seen = time.perf_counter(), -1
    while len(frames) != seen and time.perf_counter() - t0 < 20:
        seen = len(frames)
        time.sleep(0.5)
    stop.set()
    stream.close()
    assert stream.dropped == 0
    decoder = WITSDecoder(use_metric_units=True, strict_mode=True)
    decoded = [decoder.decode_frame(f) for f in frames]
    assert decoded and all(not d.errors for d in decoded)  # no parse error
    rs = RunStore(tmp_path, create=False)
    try:
        log = rs.log(1)
        started = rs.run(1)["started_utc"]
    finally:
        rs.close()
    epoch = datetime.fromisoformat(started.replace("Z", "+00:00")).replace(microsecond=0)
    by_record = {}
    for d in decoded:
        values = {p.symbol_code: p.parsed_value for p in d.data_points}
        by_record.setdefault(next(iter(values))[:2], []).append(values)
    assert set(by_record) >= {"01", "07", "09"}  # time-based, survey, MWD
    # record 1 against the log at the same second: the value to the decimals written
    checks = {
        "0108": ("bit_depth [m]", 1.0, 0.005),
        "0110": ("hole_depth [m]", 1.0, 0.005),
        "0114": ("hookload [N]", 1e-4, 0.0005),
        "0116": ("wob_surface [N]", 1e-4, 0.0005),
        "0118": ("surface_torque [N.m]", 1e-3, 0.0005),
        "0120": ("surface_rpm [rpm]", 1.0, 0.5),  # a short integer in WITS0
        "0121": ("spp [Pa]", 1e-3, 0.05),
        "0130": ("flow_in [m3/s]", 60_000.0, 0.05),
        "0113": ("rop [m/s]", 3600.0, 0.005),
    }
    n = 0
    for values in by_record["01"]:
        when = datetime.strptime(f"{values['0105']:06d}{values['0106']:06d}", "%y%m%d%H%M%S")
        t = (when - epoch.replace(tzinfo=None)).total_seconds()
        row = log.loc[t]
        for code, (col, factor, half_digit) in checks.items():
            logged = float(row[col]) * factor
            # the last written decimal, and the log's float32 (7 significant digits)
            tol = half_digit + 1e-6 * abs(logged)
            assert values[code] == pytest.approx(logged, abs=tol), (code, t)
        n += 1
    assert n == len(log)  # every logged second streamed
    surveys = by_record["07"]
    assert all(0.0 <= s["0713"] <= 180.0 for s in surveys)
    assert all(s["0708"] > 1200.0 for s in surveys)
