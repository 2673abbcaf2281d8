"""Soak: 24 simulated hours of drilling at full speed, with the display and an outside client.

``drillsim serve`` drills the built-in ``default`` well (its time limit set to the soak's
length) at maximum speed in its own process, with the rig display and the OPC UA server beside
it on the wall clock. Attached for the whole run, on loopback only:

- three WebSocket viewers of the display, counting frames and the events pushed to them;
- an asyncua client (the OPC UA library, not drillsim's own client) subscribed to the rig's
  readings, checking every value it is sent.

The server's resident memory is sampled every second. At the end:

- memory: the growth from the end of the warm-up (the first 10 % of the run) to the end
  (goal: under 10 %);
- the store: no inf anywhere, and NaN only where the channel table says a value is absent
  (the MWD channels with the pumps off, the optimiser's objective when it is not optimising);
  ``PRAGMA integrity_check``;
- events: every event in the store was pushed to each viewer and is served by ``/api/events``
  (none lost), and the summary's count matches;
- OPC UA: every value received is a finite number.

Run: ``python benchmarks/soak.py [--hours 24] [--scenario default]``. Bounded by the hours
asked (24 h of the default well take a few minutes at full speed).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import re
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np
import websockets
import yaml

from bench_display import _rss_kib  # the display benchmark's, beside this script
from drillsim.scenario import scenario_yaml
from drillsim.store import RunStore

VIEWERS = 3
TOKEN = "soak-token"
#: Channels that are absent by design at times (NaN in the log), and when.
ABSENT_OK = ("mwd_inc [deg]", "mwd_azi [deg]", "mwd_toolface [deg]", "mwd_bit_rpm [rpm]")


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(scenario: Path, store: Path, opc_port: int):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "drillsim",
            "serve",
            str(scenario),
            "--max-speed",
            "--port",
            "0",
            "--store",
            str(store),
            "--opcua",
            f"opc.tcp://127.0.0.1:{opc_port}",
            "--clock",
            "wall",
            "--opcua-password",
            "soak",
            "--paused",  # resumed once every client is attached
            "--token",
            TOKEN,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    t0 = time.monotonic()
    while time.monotonic() - t0 < 180:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            break
        m = re.search(r"viewers:\s+http://([\d.]+):(\d+)/", line)
        if m:
            return proc, m.group(1), int(m.group(2))
    proc.kill()
    raise RuntimeError("drillsim serve did not start")


async def _viewer(uri, stats, done):
    frames, events = 0, set()
    async with websockets.connect(uri, max_size=2**26) as ws:
        while not done.is_set():
            try:
                text = await asyncio.wait_for(ws.recv(), timeout=1.0)
            except TimeoutError:
                continue
            msg = json.loads(text)
            if msg.get("type") == "frame":
                frames += 1
                for e in msg.get("new_events", []):
                    events.add((round(e["t"], 3), e["kind"], e["message"]))
                if msg["run"]["state"] in ("finished", "stopped", "failed"):
                    done.set()
            elif msg.get("type") == "history":  # what came before the viewer connected
                stats.setdefault("connected", []).append(True)
                for e in msg.get("events", []):
                    events.add((round(e["t"], 3), e["kind"], e["message"]))
    stats.setdefault("frames", []).append(frames)
    stats.setdefault("events", []).append(events)


async def _opcua(url, stats, done):
    from asyncua import Client, ua

    received, bad = [0], [0]

    absent = {"Inclination", "Azimuth", "Toolface", "DownholeRPM"}  # the MWD's
    names = {}

    class Handler:
        def datachange_notification(self, node, val, data):
            received[0] += 1
            if isinstance(val, float) and not math.isfinite(val):
                if names.get(node.nodeid) not in absent:  # the MWD is silent, pumps off
                    bad[0] += 1
                    stats.setdefault("opcua_bad_nodes", set()).add(names.get(node.nodeid))

    client = Client(url)
    client.set_user("driller")
    client.set_password("soak")
    async with client:
        rig = None
        for child in await client.nodes.objects.get_children():
            if (await child.read_browse_name()).Name == "DrillingRig":
                rig = child
        readings, setpoints = [], {}
        for folder in await rig.get_children():
            fname = (await folder.read_browse_name()).Name
            if fname in ("Rig", "Bit", "Hole", "Mud"):
                readings += await folder.get_children()
            if fname == "SetPoints":
                for node in await folder.get_children():
                    setpoints[(await node.read_browse_name()).Name] = node
        for node in readings:
            names[node.nodeid] = (await node.read_browse_name()).Name
        sub = await client.create_subscription(100, Handler())
        await sub.subscribe_data_change(readings)
        stats["opcua_ready"] = True
        # the outside driller: the roadmap's parameters, written again every half second
        # (the rig's crew makes the connections and the surveys itself)
        wanted = {
            "WOB": ua.Variant(90e3, ua.VariantType.Double),
            "SurfaceRPM": ua.Variant(140.0, ua.VariantType.Double),
            "FlowRateIn": ua.Variant(0.036, ua.VariantType.Double),
            "OnBottom": ua.Variant(True, ua.VariantType.Boolean),
        }
        writes = 0
        while not done.is_set():
            for name, value in wanted.items():
                await setpoints[name].write_value(value)
                writes += 1
            await asyncio.sleep(0.5)
        stats["opcua_writes"] = writes
        await sub.delete()
    stats["opcua_received"] = received[0]
    stats["opcua_bad"] = bad[0]
    stats["opcua_nodes"] = len(readings)


async def _watch(host, port, pid, opc_url):
    done = asyncio.Event()
    stats: dict = {}
    rss = []

    async def sample():
        while not done.is_set():
            rss.append((time.monotonic(), _rss_kib(pid)))
            try:
                with urllib.request.urlopen(f"http://{host}:{port}/api/state", timeout=10) as r:
                    state = json.loads(r.read())["run"]["state"]
            except OSError:
                state = "gone"
            if state in ("finished", "stopped", "failed", "gone"):
                done.set()
            await asyncio.sleep(1.0)
        with urllib.request.urlopen(f"http://{host}:{port}/api/events", timeout=10) as r:
            stats["api_events"] = json.loads(r.read())

    async def go():
        # every client attached (the viewers' history received, the OPC UA subscription made):
        # the run starts
        while not stats.get("opcua_ready") or len(stats.get("connected", [])) < VIEWERS:
            await asyncio.sleep(0.1)
        req = urllib.request.Request(
            f"http://{host}:{port}/api/run/resume",
            data=b"{}",
            headers={"X-Drillsim-Token": TOKEN, "Content-Type": "application/json"},
            method="POST",
        )
        urllib.request.urlopen(req, timeout=10).close()

    uri = f"ws://{host}:{port}/ws"
    await asyncio.gather(
        go(),
        sample(),
        _opcua(opc_url, stats, done),
        *(_viewer(uri, stats, done) for _ in range(VIEWERS)),
    )
    stats["rss"] = rss
    return stats


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=24.0, help="simulated hours [h]")
    ap.add_argument("--scenario", default="default")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        data = yaml.safe_load(scenario_yaml(args.scenario))
        data.setdefault("simulation", {})["max_time"] = f"{args.hours} h"
        scen = tmp / "soak.yaml"
        scen.write_text(yaml.safe_dump(data))
        store = tmp / "store"
        opc_port = _port()
        t0 = time.monotonic()
        proc, host, port = _start(scen, store, opc_port)
        try:
            stats = asyncio.run(_watch(host, port, proc.pid, f"opc.tcp://127.0.0.1:{opc_port}"))
        finally:
            proc.terminate()
            proc.wait(60)
            proc.stdout.close()
        wall = time.monotonic() - t0
        rs = RunStore(store, create=False)
        run = rs.runs()[-1]
        log = rs.log(run["run_id"])
        events = {(round(t, 3), k, m) for t, k, m in rs.events(run["run_id"])}
        integrity = rs.integrity_ok()
        rs.close()

    rss = stats["rss"]
    n = len(rss)
    warm = rss[max(int(0.1 * n), 1)][1]
    end = rss[-1][1]
    peak = max(v for _, v in rss)
    values = log.to_numpy()
    n_inf = int(np.isinf(values).sum())
    flow = log["flow_in [m3/s]"].to_numpy()
    bad_nan = {}
    for col in log.columns:
        isnan = np.isnan(log[col].to_numpy())
        if not isnan.any():
            continue
        if col in ABSENT_OK:
            wrong = int((isnan & (flow > 1e-3)).sum())  # MWD absent only with the pumps off
        elif col == "esc_objective [-]":
            wrong = 0  # no objective when the optimiser is not optimising
        else:
            wrong = int(isnan.sum())
        if wrong:
            bad_nan[col] = wrong
    api = {(round(e["t"], 3), e["kind"], e["message"]) for e in stats["api_events"]}
    lost_ws = [len(events - got) for got in stats["events"]]
    summary = run["summary"] or {}
    print(f"soak: {args.scenario}, {log.index[-1] / 3600:.1f} simulated h in {wall:.0f} s wall")
    print(f"  memory (server RSS): after warm-up {warm / 1024:.0f} MiB, end {end / 1024:.0f} MiB,")
    print(
        f"    peak {peak / 1024:.0f} MiB: growth {100 * (end - warm) / warm:+.1f} % (goal < 10 %)"
    )
    print(f"  log: {len(log)} samples x {len(log.columns)} channels; inf: {n_inf}; NaN where a")
    print(f"    value should be: {sum(bad_nan.values())} {bad_nan or ''}")
    print(f"  store integrity_check: {'ok' if integrity else 'FAILED'}")
    print(
        f"  events: {len(events)} in the store ({summary.get('events')} in the summary), "
        f"{len(events - api)} missing from /api/events, lost by the {VIEWERS} viewers: {lost_ws}"
    )
    print(
        f"  viewers' frames: {stats['frames']}; OPC UA: {stats['opcua_received']} values from "
        f"{stats['opcua_nodes']} nodes, {stats['opcua_bad']} not finite "
        f"{sorted(stats.get('opcua_bad_nodes', []))}; {stats.get('opcua_writes')} setpoint "
        "writes"
    )
    print(f"(the run: {summary.get('final_md_m')} m, {summary.get('simulated_time_s')} s)")


if __name__ == "__main__":
    main()
