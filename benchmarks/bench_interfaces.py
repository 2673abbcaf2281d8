"""The rig interfaces' speed, side by side in one run.

1. Lock-step through OPC UA: ``drillsim serve short --opcua`` in its own process, the built-in
   automated driller as an asyncua client here (read the readings, write the setpoints, call
   ``Advance(1)``), against the same driller stepping the same well in process. Steps per
   second of each after a warm-up (goal: at least 200 through OPC UA, so a 3,000 m well drills
   in minutes from outside).
2. WITS0 at 1 Hz: ``drillsim serve short --wits --realtime 1 --no-display``; the arrival
   times of record 1 at a listener here, their period and jitter.

Run: ``python benchmarks/bench_interfaces.py``. Loopback only; bounded counts.
"""

import asyncio
import itertools
import re
import socket
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from drillsim.control import drive
from drillsim.runner import make_runner

WARMUP, STEPS = 300, 3000
RECORDS = 30  # WITS0 records timed (about half a minute at 1 Hz)
PASSWORD = "bench-password"


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(args, pattern):
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    while True:
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError(f"{args[:3]} did not start")
        if re.search(pattern, line):
            return proc


def _stop(proc):
    proc.terminate()
    proc.wait(60)
    proc.stdout.close()


def in_process(store: Path) -> float:
    r = make_runner("short", store)
    r.start()
    for _ in range(WARMUP):
        r.step()
    t0 = time.perf_counter()
    for _ in range(STEPS):
        r.step()
    dt = time.perf_counter() - t0
    r.finish()
    return STEPS / dt


def through_opcua(store: Path) -> float:
    url = f"opc.tcp://127.0.0.1:{_port()}"
    proc = _start(
        [
            "drillsim",
            "serve",
            "short",
            "--opcua",
            url,
            "--no-display",
            "--opcua-password",
            PASSWORD,
            "--store",
            str(store),
        ],
        r"OPC UA: opc\.tcp://",
    )
    marks = {}

    def progress(m, n=[0]):  # noqa: B006 - a counter across calls
        n[0] += 1
        if n[0] == WARMUP:
            marks["t0"] = time.perf_counter()
        elif n[0] == WARMUP + STEPS:
            marks["t1"] = time.perf_counter()

    try:
        asyncio.run(
            drive(url, "auto", password=PASSWORD, progress=progress, max_steps=WARMUP + STEPS)
        )
    finally:
        _stop(proc)
    return STEPS / (marks["t1"] - marks["t0"])


def wits_jitter(store: Path) -> tuple[float, float, float]:
    port = _port()
    proc = _start(
        [
            "drillsim",
            "serve",
            "short",
            "--wits",
            f"tcp://127.0.0.1:{port}",
            "--no-display",
            "--realtime",
            "1",
            "--store",
            str(store),
        ],
        r"WITS0: tcp://",
    )
    arrivals = []
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
            buf = b""
            while len(arrivals) < RECORDS:
                buf += s.recv(65536)
                while b"!!\r\n" in buf:
                    rec, buf = buf.split(b"!!\r\n", 1)
                    if b"\r\n0108" in rec:  # record 1
                        arrivals.append(time.perf_counter())
    finally:
        _stop(proc)
    gaps = [b - a for a, b in itertools.pairwise(arrivals[1:])]  # the first may lag the connect
    return statistics.mean(gaps), statistics.pstdev(gaps), max(abs(g - 1.0) for g in gaps)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        local = in_process(tmp / "local")
        remote = through_opcua(tmp / "opcua")
        period, sd, worst = wits_jitter(tmp / "wits")
    print(f"lock-step, short well, automated driller, {STEPS} steps after {WARMUP}:")
    print(f"  in process:          {local:8.0f} steps/s")
    print(
        f"  through OPC UA:      {remote:8.0f} steps/s (goal: >= 200), "
        f"{remote / local:.3f} of in process"
    )
    print(f"  a 3,000 m well (about 200,000 steps) from outside: {200_000 / remote / 60:.0f} min")
    print(
        f"WITS0 record 1 at 1x real time, {RECORDS} records: period {period * 1e3:.1f} ms, "
        f"jitter (standard deviation) {sd * 1e3:.2f} ms, worst {worst * 1e3:.2f} ms off 1 s"
    )


if __name__ == "__main__":
    main()
