"""WITS level 0: the drilling industry's ASCII data feed, written and streamed.

A WITS0 record is a block of lines between ``&&`` and ``!!``; each line is a four-digit item
code -- two digits of record, two of item -- followed by the value, and every line ends with
CR LF::

    &&
    01083012.45
    01103012.45
    0114145.21
    !!

drillsim writes the standard's metric items (WITS, *Wellsite Information Transfer
Specification*, the record and item numbers of its level 0): record 1 (general time-based:
depths, block, ROP, hookload, WOB, torque, rotary speed, standpipe pressure, flow in and out)
once a logged second, record 7 (survey/directional) when a survey station is taken, and record
9 (MWD mechanical: the downhole speed) when a new MWD reading arrives. Units are WITS's metric
set: m, m/h, kDaN (ten kilonewtons), kN.m, rev/min, kPa, L/min, degrees.

Item 0105 (DATE, ``yymmdd``) and 0106 (TIME, ``hhmmss``) are the run's start, to the whole
second below, plus the simulated time: a listener finds the log's sample of the same second.
Item 0107 (activity code) carries drillsim's rig-state code
(:class:`~drillsim.interface.RigState`): WITS leaves the codes to the rig.

:class:`WitsStream` serves the records over TCP to any number of listeners; a listener that
is slow loses records (its queue is bounded), one that goes away is dropped -- the run goes on.
"""

from __future__ import annotations

import math
import queue
import socket
import threading
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta

from drillsim import units
from drillsim.interface import CHANNELS, RigState

__all__ = [
    "ITEMS",
    "WitsItem",
    "WitsStream",
    "encode_record",
    "mnemonic",
    "parse_address",
    "record_items",
]


@dataclass(frozen=True)
class WitsItem:
    """One item of the WITS0 dictionary that drillsim writes.

    Attributes
    ----------
    code : str
        Record and item, four digits (``"0108"``).
    mnemonic : str
        The standard's mnemonic (``"DBTM"``).
    description : str
    unit : str
        The standard's metric unit as WITS writes it (``"KDN"``), or ``""``.
    kind : str
        Kind of quantity of :mod:`drillsim.units`.
    factor : float
        SI value times this is the WITS value.
    digits : int
        Decimals written.
    """

    code: str
    mnemonic: str
    description: str
    unit: str
    kind: str
    factor: float
    digits: int

    @property
    def record(self) -> int:
        return int(self.code[:2])


def _f(kind: str, unit: str) -> float:
    return float(units.from_si(1.0, kind, unit))


_KDAN = 1.0e-4  # N to kilodecanewton (1 kDaN = 10 kN)
#: The WITS0 items drillsim writes, by code (metric units of the standard).
ITEMS: dict[str, WitsItem] = {
    it.code: it
    for it in (
        WitsItem("0104", "SQID", "sequence identifier", "", "dimensionless", 1.0, 0),
        WitsItem("0105", "DATE", "date (yymmdd)", "", "dimensionless", 1.0, 0),
        WitsItem("0106", "TIME", "time (hhmmss)", "", "dimensionless", 1.0, 0),
        WitsItem("0107", "ACTC", "activity code (drillsim rig state)", "", "dimensionless", 1, 0),
        WitsItem("0108", "DBTM", "depth bit (meas)", "M", "length", 1.0, 2),
        WitsItem("0110", "DMEA", "depth hole (meas)", "M", "length", 1.0, 2),
        WitsItem("0112", "BPOS", "block position", "M", "length", 1.0, 2),
        WitsItem("0113", "ROPA", "rate of penetration (avg)", "M/HR", "rop", _f("rop", "m/h"), 2),
        WitsItem("0114", "HKLA", "hookload (avg)", "KDN", "force", _KDAN, 3),
        WitsItem("0116", "WOBA", "weight on bit (surf, avg)", "KDN", "force", _KDAN, 3),
        WitsItem("0118", "TQA", "rotary torque (surf, avg)", "KNM", "torque", 1.0e-3, 3),
        WitsItem("0120", "RPMA", "rotary speed (surf, avg)", "RPM", "rotary_speed", 1.0, 0),
        WitsItem("0121", "SPPA", "standpipe pressure (avg)", "KPA", "pressure", 1.0e-3, 1),
        WitsItem(
            "0129", "MFOA", "mud flow out (avg)", "L/M", "flow_rate", _f("flow_rate", "L/min"), 1
        ),
        WitsItem(
            "0130", "MFIA", "mud flow in (avg)", "L/M", "flow_rate", _f("flow_rate", "L/min"), 1
        ),
        WitsItem("0704", "SQID", "sequence identifier", "", "dimensionless", 1.0, 0),
        WitsItem("0705", "DATE", "date (yymmdd)", "", "dimensionless", 1.0, 0),
        WitsItem("0706", "TIME", "time (hhmmss)", "", "dimensionless", 1.0, 0),
        WitsItem("0708", "DSVM", "depth survey/reading (meas)", "M", "length", 1.0, 2),
        WitsItem("0711", "DMEA", "depth hole (meas)", "M", "length", 1.0, 2),
        WitsItem("0713", "SINC", "survey inclination", "DEG", "angle", 1.0, 2),
        WitsItem("0715", "SAZC", "survey azimuth (corrected)", "DEG", "angle", 1.0, 2),
        WitsItem("0717", "SGTF", "survey gravity toolface", "DEG", "angle", 1.0, 1),
        WitsItem("0904", "SQID", "sequence identifier", "", "dimensionless", 1.0, 0),
        WitsItem("0905", "DATE", "date (yymmdd)", "", "dimensionless", 1.0, 0),
        WitsItem("0906", "TIME", "time (hhmmss)", "", "dimensionless", 1.0, 0),
        WitsItem("0908", "DMEA", "depth hole (meas)", "M", "length", 1.0, 2),
        WitsItem("0910", "DBTM", "depth bit (meas)", "M", "length", 1.0, 2),
        WitsItem("0919", "MMRP", "downhole motor/bit RPM", "RPM", "rotary_speed", 1.0, 0),
    )
}

#: The channel each record's item carries (channels of :data:`drillsim.interface.CHANNELS`).
_RECORD_1 = {
    "0107": "rig_state",
    "0108": "bit_depth",
    "0110": "hole_depth",
    "0112": "block_position",
    "0113": "rop",
    "0114": "hookload",
    "0116": "wob_surface",
    "0118": "surface_torque",
    "0120": "surface_rpm",
    "0121": "spp",
    "0129": "flow_out",
    "0130": "flow_in",
}
_RECORD_9 = {"0908": "hole_depth", "0910": "bit_depth", "0919": "mwd_bit_rpm"}
#: Channels and their WITS item where the standard has one (record 1 first).
CHANNEL_ITEMS: dict[str, str] = {
    **{ch: code for code, ch in _RECORD_1.items()},
    "mwd_inc": "0713",
    "mwd_azi": "0715",
    "mwd_toolface": "0717",
    "mwd_bit_rpm": "0919",
}
_INDEX = {c.name: i for i, c in enumerate(CHANNELS)}


def mnemonic(channel: str) -> str | None:
    """The WITS0 mnemonic of a channel (``"hookload"`` -> ``"HKLA"``), or None.

    Examples
    --------
    >>> mnemonic("hookload"), mnemonic("sss")
    ('HKLA', None)
    """
    code = CHANNEL_ITEMS.get(channel)
    return ITEMS[code].mnemonic if code else None


def encode_record(items: dict[str, float | int | str]) -> str:
    """One WITS0 record: ``&&``, a line ``CCCCvalue`` per item, ``!!``, each line ending in
    CR LF.

    Parameters
    ----------
    items : dict
        ``{code: value}``; numbers are written with the item's decimals (:data:`ITEMS`),
        strings as given. A non-finite number is left out (WITS has no NaN).

    Examples
    --------
    >>> encode_record({"0108": 1234.5, "0120": 120.0})
    '&&\\r\\n01081234.50\\r\\n0120120\\r\\n!!\\r\\n'
    """
    lines = ["&&"]
    for code, value in items.items():
        if len(code) != 4 or not code.isdigit():
            raise ValueError(f"a WITS item code is four digits; got {code!r}")
        if isinstance(value, str):
            lines.append(f"{code}{value}")
            continue
        v = float(value)
        if not math.isfinite(v):
            continue
        digits = ITEMS[code].digits if code in ITEMS else 3
        lines.append(f"{code}{v:.{digits}f}")
    lines.append("!!")
    return "\r\n".join(lines) + "\r\n"


def _stamp(epoch: datetime, t: float) -> tuple[str, str]:
    when = epoch + timedelta(seconds=math.floor(t))
    return when.strftime("%y%m%d"), when.strftime("%H%M%S")


def record_items(record: int, values: dict, epoch: datetime, t: float, sequence: int) -> dict:
    """The items of record 1, 7 or 9 from SI values (channel names, or for record 7
    ``survey_md``, ``inc``, ``azi``), in WITS units."""
    date, clock = _stamp(epoch, t)
    rr = f"{record:02d}"
    out: dict = {f"{rr}04": str(sequence), f"{rr}05": date, f"{rr}06": clock}
    if record == 1:
        for code, ch in _RECORD_1.items():
            out[code] = values[ch] * ITEMS[code].factor
    elif record == 7:
        out["0708"] = values["survey_md"]
        out["0711"] = values["hole_depth"]
        out["0713"] = values["inc"]
        out["0715"] = values["azi"]
        out["0717"] = values["mwd_toolface"]
    elif record == 9:
        for code, ch in _RECORD_9.items():
            out[code] = values[ch] * ITEMS[code].factor
    else:
        raise ValueError(f"drillsim writes WITS records 1, 7 and 9; got {record}")
    return out


def parse_address(address: str, default_port: int) -> tuple[str, int]:
    """``tcp://HOST:PORT`` (or ``HOST:PORT``, ``:PORT``) -> (host, port); host 127.0.0.1
    by default."""
    a = address.removeprefix("tcp://")
    host, _, port = a.rpartition(":")
    if not _:
        host, port = a, str(default_port)
    host = host.strip("[]") or "127.0.0.1"
    if not port.isdigit() or not 0 <= int(port) <= 65535:
        raise ValueError(f"{address!r}: the port must be a number in [0, 65535]")
    return host, int(port)


class WitsStream:
    """A WITS0 TCP server: the records of a run to every listener.

    Parameters
    ----------
    host : str
        Address to bind (loopback by default).
    port : int
        0 picks a free one (:attr:`port` says which).
    epoch : datetime, optional
        The run's start (UTC); DATE and TIME are ``epoch + simulated time``.
    backlog : int
        Records queued for a slow listener before the oldest are dropped.
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 5000, epoch=None, backlog: int = 4096):
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self._sock = socket.socket(family, socket.SOCK_STREAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind((host, port))
        self._sock.listen(64)
        self.host, self.port = host, self._sock.getsockname()[1]
        self.epoch = epoch
        self.backlog = backlog
        self._clients: list[_Listener] = []
        self._lock = threading.Lock()
        self._closed = False
        self._seq = {1: 0, 7: 0, 9: 0}
        self._mwd = None
        self.sent = 0
        self.dropped = 0
        threading.Thread(target=self._accept, name="wits-accept", daemon=True).start()

    @property
    def listeners(self) -> int:
        with self._lock:
            return len(self._clients)

    def _accept(self) -> None:
        while not self._closed:
            try:
                conn, _ = self._sock.accept()
            except OSError:
                return
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            listener = _Listener(conn, self.backlog, self)
            with self._lock:
                self._clients.append(listener)

    def _drop(self, listener) -> None:
        with self._lock:
            if listener in self._clients:
                self._clients.remove(listener)

    def send(self, record: str) -> None:
        """Queue a record for every listener."""
        with self._lock:
            clients = list(self._clients)
        for c in clients:
            if c.put(record):
                self.sent += 1
            else:
                self.dropped += 1

    def attach(self, runner) -> None:
        """Stream a :class:`~drillsim.runner.Runner`'s run: record 1 on every logged step,
        record 7 on every survey, record 9 when the MWD reading changes."""
        self._runner = runner
        runner.observe(self.on_frame)

    def _start_epoch(self, t: float) -> datetime:
        runner = getattr(self, "_runner", None)
        if runner is not None and runner.writer is not None:
            started = runner.store.run(runner.writer.run_id)["started_utc"]
            return datetime.fromisoformat(started.replace("Z", "+00:00")).replace(microsecond=0)
        return datetime.now(UTC).replace(microsecond=0) - timedelta(seconds=math.floor(t))

    def on_frame(self, frame) -> None:
        """A runner observer (:meth:`attach`)."""
        if self.epoch is None:
            self.epoch = self._start_epoch(frame.measurements.time)
        if not self._clients:
            return
        m = frame.measurements
        if frame.logged and frame.row is not None:
            values = {ch: frame.row[_INDEX[ch]] for ch in _RECORD_1.values()}
            values["rig_state"] = int(RigState(m.rig_state))
            self._seq[1] += 1
            self.send(encode_record(record_items(1, values, self.epoch, m.time, self._seq[1])))
        for st in m.surveys:
            md, inc, azi = st[0], st[1], st[2]
            self._seq[7] += 1
            v = {
                "survey_md": md,
                "hole_depth": m.hole_depth,
                "inc": inc,
                "azi": azi,
                "mwd_toolface": m.mwd_toolface,
            }
            self.send(encode_record(record_items(7, v, self.epoch, m.time, self._seq[7])))
        mwd = (m.mwd_bit_rpm, m.mwd_inc, m.mwd_azi, m.mwd_toolface)
        if mwd != self._mwd:
            self._mwd = mwd
            self._seq[9] += 1
            v = {"hole_depth": m.hole_depth, "bit_depth": m.bit_depth, "mwd_bit_rpm": mwd[0]}
            self.send(encode_record(record_items(9, v, self.epoch, m.time, self._seq[9])))

    def close(self) -> None:
        self._closed = True
        try:
            self._sock.close()
        except OSError:
            pass
        with self._lock:
            clients, self._clients = self._clients, []
        for c in clients:
            c.close()


class _Listener:
    """One connected listener: a bounded queue and a thread that writes it."""

    def __init__(self, conn: socket.socket, backlog: int, server: WitsStream):
        self.conn = conn
        self.q: queue.Queue = queue.Queue(maxsize=backlog)
        self.server = server
        threading.Thread(target=self._write, name="wits-listener", daemon=True).start()

    def put(self, record: str) -> bool:
        try:
            self.q.put_nowait(record)
            return True
        except queue.Full:
            return False

    def _write(self) -> None:
        try:
            while True:
                rec = self.q.get()
                if rec is None:
                    break
                self.conn.sendall(rec.encode("ascii"))
        except OSError:
            pass  # the listener went away: drop it, the run goes on
        finally:
            self.server._drop(self)
            try:
                self.conn.close()
            except OSError:
                pass

    def close(self) -> None:
        try:
            self.q.put_nowait(None)
        except queue.Full:
            try:
                self.conn.close()
            except OSError:
                pass
