"""The simulator's speed and memory, side by side with an earlier version, on the same machine.

    python benchmarks/bench_simulator.py [--baseline REV] [--no-baseline] [--repeat N]
                                         [--json FILE]

Timed in one run, each case in a process of its own (so its peak resident memory is its own):

- the default scenario to TD with the automated and with the roadmap driller, and a well twice
  as long (roadmap driller), every model active -- torque & drag, buckling limit, hydraulics
  and ECD, bit-rock and wear, the torsional stick-slip estimate, hole growth, sensors -- and
  recorded in a run store;
- ``Simulator.step`` alone, in microseconds per step (the roadmap driller's setpoints, its own
  time left out);
- the same cases with the version of drillsim at ``--baseline`` (a git revision of this
  repository, checked out in a temporary worktree and imported from there), so that the ratio
  is measured, not remembered;
- a fixed yardstick, minimum curvature of 100,000 stations with wellpathpy (``pip install
  '.[bench]'``), so that figures from different machines can be compared.

With ``--repeat N`` every case runs N times, this version and the baseline one after the
other in each round (so that a machine that slows down or speeds up during the run weighs on
both alike), and each case reports its fastest run: one run's figures scatter by 10-20 % on a
shared machine.

Printed: simulated time, wall time, the real-time factor, peak RSS, and the ratios.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: The last version before the speed work: what the speed-up is measured against.
BASELINE_REV = "4bfc4c5"
ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, resource, sys, time, yaml
import drillsim
from drillsim.scenario import load_scenario, scenario_yaml
try:
    from drillsim.runner import run_scenario
except ImportError:  # before the run loop had its own module
    from drillsim.engine import run_scenario
store, kind, driller = sys.argv[1:4]
data = yaml.safe_load(scenario_yaml("default"))
if kind == "long":
    data["name"] = "default-long"
    data["well"]["hold_after"] = "3400 m"      # TD 3,324 m -> 6,664 m MD
    data["hole"][-1]["bottom"] = "7000 m"
    data["drill_string"]["components"][-1]["length"] = "6600 m"  # the pipe reaches the new TD
    # a deeper well's top drive: below about 4,050 m the string takes more torque than the
    # default rig's 60 kN.m drive gives at 160 rev/min (41 kN.m, constant power above 110),
    # and 62 kN.m by 5,400 m; the drive would stall there (an earlier plant only flagged it)
    data["rig"] = {"top_drive": {"max_torque": "120 kN.m"}}
    pipe = data["drill_string"]["components"][-1]
    if "tool_joint_makeup_torque" in pipe:
        # and its pipe's connections: high-torque double-shouldered ones made up to 65,000
        # ft.lbf (88 kN.m), over the 82 kN.m the string takes at TD (the default's 30,700
        # ft.lbf would be turned past its make-up below about 4,000 m); a version before
        # the field drills the same well
        pipe["tool_joint_makeup_torque"] = "65000 ft*lbf"
if kind == "step":
    from drillsim.engine import Simulator
    try:
        from drillsim.automation import RoadmapDriller
    except ImportError:
        from drillsim.engine import RoadmapDriller
    sim = Simulator(load_scenario(data))
    drv = RoadmapDriller(sim.scenario)
    m = sim.reset()
    for _ in range(2000):  # warm up: the compiled kernels load, the first severities fill
        m = sim.step(drv.step(m))
    spent, n = 0.0, 0
    for _ in range(30000):
        sp = drv.step(m)
        t0 = time.perf_counter()
        m = sim.step(sp)
        spent += time.perf_counter() - t0
        n += 1
    print(json.dumps({"step_us": spent / n * 1e6, "steps": n, "where": drillsim.__file__}))
else:
    res = run_scenario(load_scenario(data), store, driller=driller)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB -> MB on Linux
    print(json.dumps({**res.summary, "peak_rss_mb": rss, "where": drillsim.__file__}))
"""

CASES = (
    ("default", "auto"),
    ("default", "roadmap"),
    # the roadmap driller, as in the figures before (the long well's drive is a deeper
    # well's, so that neither driller stalls it)
    ("long", "roadmap"),
    ("step", "roadmap"),
)


def run(kind: str, driller: str, src: Path | None = None) -> dict:
    """One case in a fresh process, importing drillsim from ``src`` (this checkout if None)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src) + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryDirectory() as store:
        out = subprocess.run(
            [sys.executable, "-c", CHILD, store, kind, driller],
            check=True,
            capture_output=True,
            text=True,
            env=env,
            cwd=store,
        ).stdout
    return json.loads(out.strip().splitlines()[-1])


def baseline_checkout(rev: str, folder: Path) -> Path:
    """A worktree of this repository at ``rev``; its ``src`` folder."""
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(folder), rev],
        check=True,
        capture_output=True,
    )
    return folder / "src"


def yardstick() -> float | None:
    """Best of 7: wellpathpy's minimum curvature of 100,000 stations [s] (None if absent)."""
    try:
        import wellpathpy as wp
    except ImportError:
        return None
    n = 100_000
    md = np.linspace(0.0, 10_000.0, n)
    inc = np.linspace(0.0, 60.0, n)
    azi = np.linspace(0.0, 90.0, n)
    best = float("inf")
    for _ in range(7):
        t0 = time.perf_counter()
        wp.mincurve.minimum_curvature(md, inc, azi, course_length=30)
        best = min(best, time.perf_counter() - t0)
    return best


def keep_fastest(figures: dict, key: str, new: dict) -> None:
    """Keep in ``figures[key]`` the faster of its run so far and ``new`` (with the count)."""
    old = figures.get(key)
    runs = 1 if old is None else old["runs"] + 1
    if old is not None:
        faster = (
            new["step_us"] < old["step_us"]
            if "step_us" in new
            else new["realtime_factor"] > old["realtime_factor"]
        )
        if not faster:
            new = old
    figures[key] = {**new, "runs": runs}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=BASELINE_REV, help="git revision to compare with")
    ap.add_argument("--no-baseline", action="store_true", help="time this version only")
    ap.add_argument(
        "--repeat", type=int, default=1, help="runs of each case; the fastest is reported"
    )
    ap.add_argument("--json", type=Path, help="write the figures here")
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error(f"--repeat must be 1 or more, got {args.repeat}")
    stick = yardstick()
    now: dict = {}
    before: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        src = None if args.no_baseline else baseline_checkout(args.baseline, Path(tmp) / "base")
        try:
            for _ in range(args.repeat):
                for k, d in CASES:
                    keep_fastest(now, f"{k}-{d}", run(k, d))
                    if src is not None:
                        keep_fastest(before, f"{k}-{d}", run(k, d, src))
        finally:
            if src is not None:
                subprocess.run(
                    ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(src.parent)],
                    check=False,
                    capture_output=True,
                )
    print("simulator, every model active, 1 s physics step, 1 Hz log")
    if args.repeat > 1:
        print(f"  each case the fastest of {args.repeat} runs")
    if stick is not None:
        print(f"  yardstick: wellpathpy minimum curvature, 100,000 stations: {stick * 1e3:.1f} ms")
    for label, figures in (("this version", now), (f"baseline {args.baseline}", before)):
        if not figures:
            continue
        print(f"  {label}:")
        for (kind, driller), key in zip(CASES, figures, strict=False):
            r = figures[key]
            if kind == "step":
                print(f"    Simulator.step alone       {r['step_us']:7.0f} us per step")
                continue
            name = {"default": "default", "long": "twice as long"}[kind]
            print(
                f"    {name:14s} {driller:8s} {r['final_md_m']:8.1f} m MD  simulated "
                f"{r['simulated_time_s'] / 3600:6.1f} h  wall {r['wall_time_s']:6.1f} s  "
                f"{r['realtime_factor']:7.0f}x real time  peak RSS {r['peak_rss_mb']:6.1f} MB"
                # a run that ended short of TD did not drill the same well: not comparable
                + ("  TD NOT REACHED" if r.get("td_reached") is False else "")
            )
    auto, road, long_ = now["default-auto"], now["default-roadmap"], now["long-roadmap"]
    line = (
        f"SUMMARY {auto['realtime_factor']:.0f}x real time with the automated driller, "
        f"{road['realtime_factor']:.0f}x with the roadmap's; the long well at "
        f"{long_['realtime_factor'] / road['realtime_factor']:.2f} of the default's factor; "
        f"peak RSS {road['peak_rss_mb']:.0f} MB vs {long_['peak_rss_mb']:.0f} MB; "
        f"step {now['step-roadmap']['step_us']:.0f} us"
    )
    if before:

        def gain(key):
            return now[key]["realtime_factor"] / before[key]["realtime_factor"]

        step_gain = before["step-roadmap"]["step_us"] / now["step-roadmap"]["step_us"]
        line += (
            f"; speed-up over {args.baseline}: automated {gain('default-auto'):.2f}x, "
            f"roadmap {gain('default-roadmap'):.2f}x, long {gain('long-roadmap'):.2f}x, "
            f"step {step_gain:.2f}x"
        )
    print(line)
    if args.json:
        args.json.write_text(
            json.dumps({"now": now, "baseline": before, "yardstick_s": stick}, indent=1)
        )


if __name__ == "__main__":
    main()
