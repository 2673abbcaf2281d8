"""The rig display's cost, side by side in one run.

1. Speed: the same well drilled headless (``drillsim run``) and with the display attached at
   maximum speed (``drillsim serve --max-speed``, one viewer connected), each in its own
   process; the realtime factors of the two runs as the store records them, and their ratio
   (goal: the display within 10 %).
2. Viewers: 20 WebSocket viewers on loopback, in this process, while the server drills at
   maximum speed: the median latency of a frame (from the server's push to its arrival) and the
   age of its data (from the snapshot to its arrival), and the frame rate each viewer gets
   (goal: median latency under 100 ms).
3. Memory: the server's resident set sampled over the whole well (goal: flat).

Run: ``python benchmarks/bench_display.py [SCENARIO]`` (default: the built-in ``default`` well;
``short`` for a quick look). Loopback only; bounded by the well's length.
"""

import asyncio
import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import websockets

from drillsim.store import RunStore

VIEWERS = 20


def _summary(store: Path) -> dict:
    rs = RunStore(store, create=False)
    try:
        return rs.runs()[-1]["summary"] or {}
    finally:
        rs.close()


def headless(scenario: str, store: Path) -> dict:
    subprocess.run(
        ["drillsim", "run", scenario, "--no-exports", "--store", str(store)],
        check=True,
        capture_output=True,
    )
    return _summary(store)


def _start_server(scenario: str, store: Path):
    proc = subprocess.Popen(
        ["drillsim", "serve", scenario, "--max-speed", "--port", "0", "--store", str(store)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    while True:
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError("drillsim serve did not start")
        m = re.search(r"viewers:\s+http://([\d.]+):(\d+)/", line)
        if m:
            return proc, m.group(1), int(m.group(2))


def _rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


async def _viewer(uri: str, stats: dict, done: asyncio.Event):
    latency, age, n = [], [], 0
    t0 = None
    async with websockets.connect(uri, max_size=2**26) as ws:
        while not done.is_set():
            try:
                text = await asyncio.wait_for(ws.recv(), timeout=1.0)
            except TimeoutError:
                continue
            now = time.time()
            msg = json.loads(text)
            if msg.get("type") != "frame":
                continue
            t0 = t0 or time.perf_counter()
            n += 1
            latency.append(now - msg["sent"])
            age.append(now - msg["wall"])
            if msg["run"]["state"] in ("finished", "stopped", "failed"):
                done.set()
    span = time.perf_counter() - t0 if t0 else 0.0
    stats.setdefault("latency", []).extend(latency)
    stats.setdefault("age", []).extend(age)
    stats.setdefault("fps", []).append(n / span if span > 0 else 0.0)


async def _watch(host: str, port: int, pid: int, n_viewers: int) -> dict:
    uri = f"ws://{host}:{port}/ws"
    stats: dict = {}
    done = asyncio.Event()
    rss = []

    async def sample():
        while not done.is_set():
            rss.append((time.perf_counter(), _rss_kib(pid)))
            with urllib.request.urlopen(f"http://{host}:{port}/api/state", timeout=10) as r:
                state = json.loads(r.read())["run"]["state"]
            if state in ("finished", "stopped", "failed"):
                done.set()
            await asyncio.sleep(1.0)

    await asyncio.gather(sample(), *(_viewer(uri, stats, done) for _ in range(n_viewers)))
    stats["rss"] = rss
    return stats


def attached(scenario: str, store: Path, n_viewers: int) -> tuple[dict, dict]:
    proc, host, port = _start_server(scenario, store)
    try:
        stats = asyncio.run(_watch(host, port, proc.pid, n_viewers))
    finally:
        proc.terminate()
        proc.wait(60)
        proc.stdout.close()
    return _summary(store), stats


#: Trials of each speed case, alternated; the best of each is compared (a shared machine's
#: noise only ever slows a run down).
TRIALS = 3


def main(scenario: str = "default") -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        heads, disps = [], []
        for i in range(TRIALS):
            heads.append(headless(scenario, tmp / f"headless-{i}"))
            disps.append(attached(scenario, tmp / f"display-1-{i}", 1)[0])
        head = max(heads, key=lambda s: s["realtime_factor"])
        disp = max(disps, key=lambda s: s["realtime_factor"])
        _, many = attached(scenario, tmp / "display-20", VIEWERS)
    print(f"well: {scenario}, {head['simulated_time_s'] / 3600:.1f} simulated hours")
    print(f"{'':34}{'realtime factor':>16}{'wall [s]':>10}")
    print(
        f"{'headless (drillsim run)':34}{head['realtime_factor']:>15,.0f}x"
        f"{head['wall_time_s']:>10.1f}"
    )
    print(
        f"{'display, 1 viewer (serve --max-speed)':34}{disp['realtime_factor']:>15,.0f}x"
        f"{disp['wall_time_s']:>10.1f}"
    )
    ratio = disp["realtime_factor"] / head["realtime_factor"]
    print(f"display / headless speed: {ratio:.3f} (goal: >= 0.90), best of {TRIALS} each")
    lat = sorted(many["latency"])
    age = sorted(many["age"])
    fps = many["fps"]
    print(
        f"{VIEWERS} viewers: median frame latency {statistics.median(lat) * 1e3:.1f} ms "
        f"(95th percentile {lat[int(0.95 * (len(lat) - 1))] * 1e3:.1f} ms; goal: median < 100 ms); "
        f"median data age {statistics.median(age) * 1e3:.1f} ms"
    )
    print(f"frames per second per viewer: min {min(fps):.2f}, median {statistics.median(fps):.2f}")
    rss = many["rss"]
    n = len(rss)
    marks = [rss[max(int(f * (n - 1)), 0)][1] / 1024 for f in (0.1, 0.5, 1.0)]
    print(
        f"server memory (RSS) at 10 / 50 / 100 % of the well: "
        f"{marks[0]:.0f} / {marks[1]:.0f} / {marks[2]:.0f} MiB"
    )


if __name__ == "__main__":
    main(*sys.argv[1:2])
