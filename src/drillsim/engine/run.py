"""The run loop: a controller drives the simulator; everything is recorded as it goes."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

from drillsim.engine.driller import RoadmapDriller
from drillsim.engine.simulator import Simulator
from drillsim.indicators import mechanical_specific_energy
from drillsim.scenario import load_scenario, scenario_yaml
from drillsim.store import RunStore

__all__ = ["CHANNELS", "RunResult", "run_scenario"]

#: Logged channels: (name, unit) -- readings first, then the downhole truth.
CHANNELS = (
    ("rig_state", "-"),
    ("bit_depth", "m"),
    ("hole_depth", "m"),
    ("block_position", "m"),
    ("hookload", "N"),
    ("surface_torque", "N.m"),
    ("surface_rpm", "rpm"),
    ("spp", "Pa"),
    ("flow_in", "m3/s"),
    ("flow_out", "m3/s"),
    ("rop", "m/s"),
    ("wob_surface", "N"),
    ("mwd_inc", "deg"),
    ("mwd_azi", "deg"),
    ("mwd_toolface", "deg"),
    ("mwd_bit_rpm", "rpm"),
    ("wob", "N"),
    ("tob", "N.m"),
    ("bit_rpm", "rpm"),
    ("motor_dp", "Pa"),
    ("ecd", "kg/m3"),
    ("mse", "Pa"),
    ("sss", "-"),
    ("dull_grade", "-"),
    ("inc", "deg"),
    ("azi", "deg"),
    ("tvd", "m"),
    ("north", "m"),
    ("east", "m"),
    ("toolface", "deg"),
    ("steering_ratio", "-"),
    ("max_wob", "N"),
    ("clipped", "-"),
)
_CLIP_BITS = {"rpm": 1, "wob": 2, "flow": 4, "rop": 8, "torque": 16}


@dataclass
class RunResult:
    """What a run did: its id in the store and the summary figures."""

    run_id: int
    summary: dict
    store: Path


def _row(m, truth, bit_diameter):
    mse = (
        mechanical_specific_energy(
            truth["wob"], truth["bit_rpm"], truth["tob"], m.rop, bit_diameter
        )
        if m.rop > 0 and truth["wob"] > 0
        else 0.0
    )
    clipped = sum(_CLIP_BITS.get(c, 0) for c in m.clipped)
    return (
        m.rig_state,
        m.bit_depth,
        m.hole_depth,
        m.block_position,
        m.hookload,
        m.surface_torque,
        m.surface_rpm,
        m.spp,
        m.flow_in,
        m.flow_out,
        m.rop,
        m.wob,
        m.mwd_inc,
        m.mwd_azi,
        m.mwd_toolface,
        m.mwd_bit_rpm,
        truth["wob"],
        truth["tob"],
        truth["bit_rpm"],
        truth["motor_dp"],
        truth["ecd"],
        mse,
        truth["sss"],
        truth["dull_grade"],
        truth["inc"],
        truth["azi"],
        truth["tvd"],
        truth["north"],
        truth["east"],
        truth["toolface"],
        truth["steering_ratio"],
        truth["max_wob"],
        clipped,
    )


def run_scenario(
    scenario,
    store_dir="drillsim-runs",
    *,
    controller=None,
    realtime=None,
    progress=None,
    steering: str = "auto",
) -> RunResult:
    """Drill a scenario to TD with a controller (the roadmap driller by default).

    Parameters
    ----------
    scenario : Scenario or str
        A built-in name, a file or a validated scenario.
    store_dir : str or Path
        Folder of the run store.
    controller : object with ``step(measurements) -> setpoints``, optional
    realtime : float, optional
        Pace the run at this many times the wall clock (1 = live); as fast as possible if None.
    progress : callable, optional
        Called as ``progress(simulator, measurements)`` about once a simulated minute.
    steering : {"auto", "pursuit", "pi", "areas"}
        The built-in driller's steering: pursuit of the (re-planned) path, the PI attitude
        controller with feedback linearisation, or the steering areas; ``auto`` takes PI for
        an RSS and pursuit for a bent motor.
    """
    sc = load_scenario(scenario)
    text = (
        scenario_yaml(sc.name)
        if isinstance(scenario, str) and scenario == sc.name
        else _dump_yaml(sc)
    )
    store = RunStore(store_dir)
    writer = store.new_run(sc.name, text, CHANNELS)
    sim = Simulator(sc)
    ctl = controller or RoadmapDriller(sc, steering=steering)
    m = sim.reset()
    wall0 = time.perf_counter()
    log_every = max(1, round(1.0 / (sc.sensors.rate * sim.dt)))
    k = 0
    state = "finished"
    on_bottom_time = 0.0
    drilled = 0.0
    violations = 0
    n_events = 0
    n_sim_events = 0
    try:
        while not m.done:
            sp = ctl.step(m)
            depth_before = sim.hole_depth
            m = sim.step(sp)
            truth = sim.truth
            if m.rig_state in (1, 2):
                on_bottom_time += sim.dt
                drilled += sim.hole_depth - depth_before
            if (
                truth["wob"] > truth["max_wob"] * 1.001 + 1.0
                or truth["surface_torque"] > truth["torque_limit"] * 1.001 + 1.0
            ):
                violations += 1
            for st in m.surveys:
                writer.survey(m.time, *st)
            while n_sim_events < len(sim.events):
                t_e, kind, msg = sim.events[n_sim_events]
                writer.event(t_e, kind, msg)
                n_sim_events += 1
                n_events += 1
            ctl_events = getattr(ctl, "events", None)
            if ctl_events:
                for t_e, kind, msg in ctl_events:
                    writer.event(t_e, kind, msg)
                    n_events += 1
                ctl_events.clear()
            if k % log_every == 0:
                writer.sample(m.time, _row(m, truth, sc.bit.diameter))
            k += 1
            if progress is not None and k % 60 == 0:
                progress(sim, m)
            if realtime:
                ahead = m.time / realtime - (time.perf_counter() - wall0)
                if ahead > 0:
                    time.sleep(ahead)
    except BaseException:
        state = "interrupted"
        raise
    finally:
        wall = time.perf_counter() - wall0
        misses = sim.miss_distances()
        summary = {
            "run_id": writer.run_id,
            "scenario": sc.name,
            "td_reached": bool(sim.hole_depth >= sim.total_depth - 1e-6),
            "final_md_m": round(float(sim.hole_depth), 3),
            "planned_td_m": round(float(sim.total_depth), 3),
            "simulated_time_s": round(float(sim.t), 3),
            "wall_time_s": round(wall, 3),
            "realtime_factor": round(float(sim.t) / wall, 1) if wall > 0 else math.inf,
            "average_rop_m_per_h": round(drilled / on_bottom_time * 3600.0, 3)
            if on_bottom_time > 0
            else 0.0,
            "targets": [{"name": n, "miss_distance_m": round(d, 3)} for n, d in misses],
            "tortuosity_deg_per_30m": round(sim.tortuosity(), 4),
            "limit_violations": int(violations),
            "events": int(n_events),
            "surveys": len(sim.survey_log),
        }
        writer.finish(state, summary)
        store.close()
    return RunResult(writer.run_id, summary, Path(store_dir))


def _dump_yaml(sc) -> str:
    import yaml

    return yaml.safe_dump(sc.model_dump(mode="json"), sort_keys=False)
