"""Parameter sweeps on Dask: many runs of one scenario with some of its fields varied.

A sweep spec (YAML) names a base scenario and the fields to vary by their path in the scenario
schema, as grids or distributions, with units::

    name: friction-and-rock
    scenario: short                  # a built-in name, or a file (relative to the spec)
    driller: auto                    # auto | roadmap
    mitigation: true                 # optional (the scenario's default otherwise)
    samples: 4                       # draws per grid point (default 1)
    seed: 1                          # of the draws
    parameters:
      hole.1.friction: {grid: [0.2, 0.3]}
      formations.0.ucs: {uniform: [10 MPa, 14 MPa]}
      bit.aggressiveness: {normal: [0.8, 0.05]}
      mud.density: {choice: [1.15 sg, 1.2 sg]}

The runs are the full factorial of the grids times ``samples`` draws of the distributions (in
the order the spec lists them, from one generator seeded with ``seed``). Every run is checked
against the schema before anything is sent. The simulation seed stays the base scenario's
unless ``simulation.seed`` is one of the parameters: runs then differ by their parameters only.

:func:`run_sweep` runs them on ``dask.distributed`` -- a ``LocalCluster`` of ``workers``
processes on loopback, or an existing scheduler -- one task a run. The worker drills the run
into its own store (``OUT/runs/run-NNNN``) and returns its summary; the client writes one
Parquet file a run into ``OUT/results/`` (a Parquet dataset: ``pandas.read_parquet(OUT /
"results")``). A rerun skips the runs whose result is there, so a killed sweep resumes; a run
that fails is recorded with its error and does not stop the sweep.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from drillsim import units
from drillsim._text import load_yaml, read_text
from drillsim.scenario import builtin_names, load_scenario, scenario_yaml

__all__ = ["SweepSpec", "load_spec", "plan_runs", "read_results", "run_one", "run_sweep"]

_DISTRIBUTIONS = ("grid", "uniform", "normal", "choice")
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep spec (see the module)."""

    name: str
    scenario: object  # a built-in name or a Path
    driller: str
    mitigation: bool | None
    samples: int
    seed: int
    parameters: dict = field(default_factory=dict)  # path -> (kind, values)
    source: Path | None = None


class SweepError(ValueError):
    """A sweep spec or output folder that cannot be used; the message names the field."""


def _is_folder(path) -> bool:
    """``path`` names an existing folder (False for YAML text, however long)."""
    try:
        return Path(path).is_dir()
    except (OSError, ValueError):  # a name too long for the system, a NUL in YAML text
        return False


def _read_yaml(path: Path, what: str):
    """A YAML file's data; a :class:`SweepError` naming the file where it cannot be read."""
    try:
        return load_yaml(read_text(path))  # by its byte-order mark; a key given twice refused
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise SweepError(f"the {what} {str(path)!r} cannot be read: {exc}") from None
    except OSError as exc:
        raise SweepError(
            f"the {what} {str(path)!r} cannot be read: {exc.strerror or exc}"
        ) from None


def load_spec(spec) -> SweepSpec:
    """Read and check a sweep spec: a YAML file, YAML text or a dict."""
    source = None
    if isinstance(spec, (str, Path)) and _is_folder(spec):
        raise SweepError(f"{str(spec)!r} is a folder; give the sweep spec's YAML file")
    if isinstance(spec, (str, Path)) and Path(spec).suffix in (".yaml", ".yml"):
        source = Path(spec)
        if not source.is_file():
            raise SweepError(f"no sweep spec {str(spec)!r}")
        data = _read_yaml(source, "sweep spec")
    elif isinstance(spec, str):
        try:
            data = load_yaml(spec)  # a key given twice is refused, not the last one kept
        except yaml.YAMLError as exc:
            raise SweepError(f"the sweep spec is not YAML: {exc}") from None
    else:
        data = spec
    if not isinstance(data, dict):
        raise SweepError("a sweep spec is a mapping with scenario and parameters")
    unknown = set(data) - {
        "name",
        "scenario",
        "driller",
        "mitigation",
        "samples",
        "seed",
        "parameters",
    }
    if unknown:
        raise SweepError(f"unknown sweep field(s) {sorted(unknown)}")
    scenario = data.get("scenario", "short")
    if not isinstance(scenario, str | Path):
        raise SweepError(f"scenario must be a built-in name or a .yaml file, got {scenario!r}")
    if isinstance(scenario, Path) or scenario.endswith((".yaml", ".yml")):
        # a file's path: beside the spec's own file, or as given (from the working folder)
        scenario = (source.parent / scenario if source is not None else Path(scenario)).resolve()
        if not scenario.is_file():
            raise SweepError(f"scenario: no file {str(scenario)!r}")
    elif scenario not in builtin_names():
        raise SweepError(
            f"scenario: {scenario!r} is not a built-in scenario ({', '.join(builtin_names())}) "
            "or a .yaml file"
        )
    driller = data.get("driller", "auto")
    if driller not in ("auto", "roadmap"):
        raise SweepError(f"driller must be 'auto' or 'roadmap', got {driller!r}")
    samples = data.get("samples", 1)
    if not (isinstance(samples, int) and 1 <= samples <= 100_000):
        raise SweepError(f"samples must be an integer in [1, 100000], got {samples!r}")
    seed = data.get("seed", 0)
    if not isinstance(seed, int):
        raise SweepError(f"seed must be an integer, got {seed!r}")
    mitigation = data.get("mitigation")
    if mitigation is not None and not isinstance(mitigation, bool):
        raise SweepError(f"mitigation must be true or false, got {mitigation!r}")
    params = {}
    raw = data.get("parameters") or {}
    if not isinstance(raw, dict) or not raw:
        raise SweepError("parameters must map at least one scenario path to a grid or distribution")
    base = _base_data(scenario)
    for path, how in raw.items():
        _resolve(base, str(path))  # the path must name a field of the scenario
        if not (isinstance(how, dict) and len(how) == 1 and next(iter(how)) in _DISTRIBUTIONS):
            raise SweepError(
                f"parameters.{path}: give one of {', '.join(_DISTRIBUTIONS)}, got {how!r}"
            )
        kind, values = next(iter(how.items()))
        if not isinstance(values, list) or not values:
            raise SweepError(f"parameters.{path}.{kind} must be a non-empty list, got {values!r}")
        if kind in ("uniform", "normal"):
            if len(values) != 2:
                raise SweepError(f"parameters.{path}.{kind} takes two values, got {values!r}")
            a, unit_a = _number(path, kind, values[0])
            b, unit_b = _number(path, kind, values[1])
            if unit_b != unit_a:
                # the high bound in the low one's unit, read as the scenario reads a quantity
                # (a rotary speed in turns, a weight in mass units for a force)
                try:
                    b = units.convert_quantity(str(values[1]), unit_a)
                except units.UnitError as exc:
                    raise SweepError(
                        f"parameters.{path}.{kind}: {values[1]!r} cannot be compared with "
                        f"{values[0]!r}: {exc}"
                    ) from None
            if kind == "uniform" and not a < b:
                raise SweepError(f"parameters.{path}.uniform: low must be below high, got {values}")
            if kind == "normal" and not b > 0:
                raise SweepError(f"parameters.{path}.normal: sd must be > 0, got {values}")
            values = [a, b, unit_a]
        params[str(path)] = (kind, list(values))
    return SweepSpec(
        name=str(data.get("name", "sweep")),
        scenario=scenario,
        driller=driller,
        mitigation=mitigation,
        samples=samples,
        seed=seed,
        parameters=params,
        source=source,
    )


def _number(path, kind, value):
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value), ""
    m = _NUMBER_UNIT.match(str(value))
    if m is None or not math.isfinite(float(m.group(1))):
        raise SweepError(f"parameters.{path}.{kind}: {value!r} is not a number with a unit")
    if m.group(2):
        try:
            units.convert(1.0, m.group(2), m.group(2))
        except units.UnitError as exc:
            raise SweepError(f"parameters.{path}.{kind}: {exc}") from None
    return float(m.group(1)), m.group(2)


def _resolve(data, path: str):
    """The container and key of a dotted path (``hole.1.friction``) in scenario data."""
    node, parts = data, path.split(".")
    for i, p in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise SweepError(f"parameters.{path}: no item {p!r} in a list of {len(node)}")
            key = int(p)
        elif isinstance(node, dict):
            key = p
            if p not in node and not last:
                raise SweepError(f"parameters.{path}: no field {p!r} in the scenario")
        else:
            raise SweepError(f"parameters.{path}: {'.'.join(parts[:i])} is not a section")
        if last:
            return node, key
        node = node[key]
    raise SweepError(f"parameters: empty path {path!r}")


def plan_runs(spec: SweepSpec) -> list[dict]:
    """Every run's parameter values ``{path: value}``, in order (see the module)."""
    grids = [(p, v) for p, (k, v) in spec.parameters.items() if k == "grid"]
    draws = [(p, k, v) for p, (k, v) in spec.parameters.items() if k != "grid"]
    rng = np.random.default_rng(spec.seed)
    runs = []
    for point in itertools.product(*[v for _, v in grids]) if grids else [()]:
        for _ in range(spec.samples):
            values = {p: x for (p, _), x in zip(grids, point, strict=True)}
            for p, kind, v in draws:
                if kind == "choice":
                    values[p] = v[int(rng.integers(len(v)))]
                else:
                    x = rng.uniform(v[0], v[1]) if kind == "uniform" else rng.normal(v[0], v[1])
                    values[p] = f"{x!r} {v[2]}" if v[2] else float(x)
            runs.append(values)
    return runs


def _base_data(scenario) -> dict:
    """The base scenario's data, a fresh copy: a file's or a built-in's YAML."""
    if isinstance(scenario, Path):
        return _read_yaml(scenario, "sweep's scenario")
    return yaml.safe_load(scenario_yaml(scenario))


def run_scenarios(spec: SweepSpec, runs: list[dict]) -> list[dict]:
    """Each run's scenario data, checked against the schema (an error names the run and
    field)."""
    out = []
    for i, values in enumerate(runs):
        data = _base_data(spec.scenario)
        data["name"] = f"{data.get('name', spec.name)}-{spec.name}-{i:04d}"
        for path, v in values.items():
            node, key = _resolve(data, path)
            node[key] = v
        try:
            load_scenario(data)
        except Exception as exc:  # the scenario loader's clear errors, with the run's values
            raise SweepError(f"run {i} ({values}): {exc}") from None
        out.append(data)
    return out


def run_one(index: int, data: dict, store: str, driller: str, mitigation) -> dict:
    """Drill one run into its own store; its summary as a flat row (or its error)."""
    from drillsim.runner import run_scenario

    t0 = time.perf_counter()
    row = {"run_index": index, "store": store, "error": ""}
    try:
        s = run_scenario(load_scenario(data), store, driller=driller, mitigation=mitigation).summary
    except Exception as exc:  # a run that fails is recorded, and the sweep goes on
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["traceback"] = traceback.format_exc(limit=5)
        row["wall_s"] = time.perf_counter() - t0
        return row
    for k, v in s.items():
        if isinstance(v, (int, float, str, bool)) and k not in ("run_id",):
            row[k] = v
    misses = [t["miss_distance_m"] for t in s.get("targets", [])]
    for t in s.get("targets", []):
        row[f"miss_{t['name']}_m"] = t["miss_distance_m"]
    row["max_miss_m"] = max(misses) if misses else float("nan")
    row["wall_s"] = time.perf_counter() - t0
    return row


def _plan_digest(spec: SweepSpec, scenarios: list[dict]) -> str:
    text = json.dumps([spec.driller, spec.mitigation, scenarios], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def run_sweep(
    spec,
    out,
    *,
    scheduler: str | None = None,
    workers: int = 2,
    progress=None,
) -> pd.DataFrame:
    """Run a sweep on Dask; the results, one row a run (see the module).

    Parameters
    ----------
    spec : SweepSpec, path or dict
    out : path
        The sweep's folder: ``runs/`` (each run's store), ``results/`` (one Parquet file a
        run), ``plan.json``.
    scheduler : str, optional
        An existing scheduler's address (``tcp://127.0.0.1:8786``); a ``LocalCluster`` of
        ``workers`` processes on loopback if None.
    workers : int
        Worker processes of the local cluster, >= 1.
    progress : callable, optional
        ``progress(done, total)`` after each run.
    """
    from dask.distributed import Client, LocalCluster, as_completed

    spec = spec if isinstance(spec, SweepSpec) else load_spec(spec)
    if not (isinstance(workers, int) and 1 <= workers <= 1024):
        raise SweepError(f"workers must be an integer in [1, 1024], got {workers!r}")
    out = Path(out)
    runs = plan_runs(spec)
    scenarios = run_scenarios(spec, runs)  # every run checked before anything is sent
    digest = _plan_digest(spec, scenarios)
    (out / "results").mkdir(parents=True, exist_ok=True)
    (out / "runs").mkdir(exist_ok=True)
    plan_file = out / "plan.json"
    if plan_file.exists():
        old = json.loads(plan_file.read_text())
        if old.get("digest") != digest:
            raise SweepError(
                f"{out} holds another sweep ({old.get('name')!r}, {old.get('runs')} runs): "
                "give a new -o folder"
            )
    else:
        plan_file.write_text(
            json.dumps(
                {"name": spec.name, "runs": len(runs), "digest": digest, "parameters": runs},
                indent=1,
                default=str,
            )
        )
    todo = [i for i in range(len(runs)) if not (out / "results" / f"run-{i:04d}.parquet").exists()]
    done = len(runs) - len(todo)
    if progress is not None:
        progress(done, len(runs))
    if todo:
        import dask

        cluster = None
        # What a worker does beside the task slows the simulator's Python-heavy step, measured
        # in-task against a plain process (benchmarks/bench_sweep.py; 4 short runs):
        # - the statistical profiler samples every thread's stack every 10 ms and the event
        #   loop's watchdog ticks every 20 ms, both taking the GIL: the profiler off, the
        #   ticks at 1 s, the system monitor at 5 s, no dashboard (a sweep has its progress);
        # - the memory monitor reads the process's memory every 100 ms, and spilling and
        #   pausing act on it: 5 s, no spill or pause (a run's results are a row; the nanny
        #   still ends a worker past 95 % of its memory limit); +4 % of run time before;
        # - the nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, so that glibc gives
        #   memory back to the system at once, at the price of mapping it again: the numpy
        #   temporaries of every step paid it, +4 %. glibc's own threshold instead.
        dask.config.set(
            {
                "distributed.worker.profile.enabled": False,
                "distributed.admin.tick.interval": "1s",
                "distributed.admin.system-monitor.interval": "5s",
                "distributed.worker.memory.monitor-interval": "5s",
                "distributed.worker.memory.target": False,
                "distributed.worker.memory.spill": False,
                "distributed.worker.memory.pause": False,
                "distributed.nanny.pre-spawn-environ": {
                    "OMP_NUM_THREADS": 1,
                    "MKL_NUM_THREADS": 1,
                    "OPENBLAS_NUM_THREADS": 1,
                },
            }
        )
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                # the scheduler serves HTTP (health, metrics) even without the dashboard, by
                # default on port 8787, and only warns when that port is taken -- another
                # cluster on the machine then fails a run under -W error. A free port the
                # system picks, on loopback, and still no dashboard.
                scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            )
            client = Client(cluster)
        else:
            client = Client(scheduler)
        try:
            futures = [
                client.submit(
                    run_one,
                    i,
                    scenarios[i],
                    str((out / "runs" / f"run-{i:04d}").resolve()),
                    spec.driller,
                    spec.mitigation,
                    key=f"drillsim-{digest[:12]}-{i}",
                    pure=False,
                )
                for i in todo
            ]
            for fut in as_completed(futures):
                row = fut.result()
                i = row["run_index"]
                for path, v in runs[i].items():
                    row[f"param:{path}"] = v
                frame = pd.DataFrame([row])
                tmp = out / "results" / f".run-{i:04d}.parquet.tmp"
                frame.to_parquet(tmp, index=False)
                tmp.replace(out / "results" / f"run-{i:04d}.parquet")  # whole, or not there
                done += 1
                if progress is not None:
                    progress(done, len(runs))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return read_results(out)


def read_results(out) -> pd.DataFrame:
    """The sweep's results, one row a run, in run order."""
    folder = Path(out) / "results"
    files = sorted(folder.glob("run-*.parquet"))
    if not files:
        raise SweepError(f"no sweep results in {folder}")
    frame = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)
    return frame.sort_values("run_index").reset_index(drop=True)


#: The figures a sweep report shows: (column, label).
FIGURES = (
    ("average_rop_m_per_h", "average on-bottom ROP [m/h]"),
    ("max_miss_m", "largest target miss [m]"),
    ("limit_violations", "hard-limit violations [steps]"),
    ("stick_slip_time_fraction", "rotating time in stick-slip [-]"),
)


def _numeric(series: pd.Series) -> pd.Series:
    """A parameter's values as numbers: magnitudes of '12 MPa' strings, codes of choices."""

    def magnitude(v):
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return float(v)
        m = _NUMBER_UNIT.match(str(v))
        return float(m.group(1)) if m else math.nan

    x = series.map(magnitude)
    if x.isna().any():
        x = pd.Series(pd.Categorical(series.astype(str)).codes, index=series.index, dtype=float)
    return x


def sweep_report(out, path=None) -> Path:
    """An HTML page of a sweep: the distributions of the figures that matter and each
    parameter's effect on them (a tornado chart of rank correlations and scatter plots)."""
    import base64
    import html
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    df = read_results(out)
    ok = df[df["error"] == ""] if "error" in df else df
    params = [c for c in df.columns if c.startswith("param:")]
    figures = [(c, label) for c, label in FIGURES if c in ok and ok[c].notna().any()]

    def png(fig) -> str:
        buf = io.BytesIO()
        fig.tight_layout()
        fig.savefig(buf, format="png", dpi=90)
        plt.close(fig)
        return base64.b64encode(buf.getvalue()).decode()

    parts = [
        f"<h1>Sweep {html.escape(out.name)}</h1>",
        f"<p>{len(df)} runs, {len(ok)} finished, {len(df) - len(ok)} failed.</p>",
    ]
    if figures:
        fig, axes = plt.subplots(1, len(figures), figsize=(4 * len(figures), 3.2), squeeze=False)
        for ax, (c, label) in zip(axes[0], figures, strict=True):
            ax.hist(ok[c].astype(float), bins=min(20, max(len(ok), 2)))
            ax.set_xlabel(label)
            ax.set_ylabel("runs")
        parts.append("<h2>Distributions</h2>")
        parts.append(f'<img src="data:image/png;base64,{png(fig)}">')
    if params and figures and len(ok) >= 3:
        rows = []
        for c, label in figures:
            y = ok[c].astype(float)
            for p in params:
                x = _numeric(ok[p])
                rho = x.rank().corr(y.rank()) if x.nunique() > 1 and y.nunique() > 1 else 0.0
                rows.append((label, p.removeprefix("param:"), 0.0 if pd.isna(rho) else rho))
        effect = pd.DataFrame(rows, columns=["figure", "parameter", "spearman"])
        fig, axes = plt.subplots(
            1, len(figures), figsize=(4 * len(figures), 0.6 * len(params) + 1.6), squeeze=False
        )
        for ax, (_c, label) in zip(axes[0], figures, strict=True):
            e = effect[effect["figure"] == label].sort_values("spearman", key=abs)
            ax.barh(
                e["parameter"],
                e["spearman"],
                color=["C3" if v < 0 else "C0" for v in e["spearman"]],
            )
            ax.set_xlim(-1, 1)
            ax.set_title(label, fontsize=9)
            ax.axvline(0, color="k", lw=0.5)
        parts.append("<h2>Effect of each parameter (Spearman rank correlation)</h2>")
        parts.append(f'<img src="data:image/png;base64,{png(fig)}">')
        fig, axes = plt.subplots(
            len(params), len(figures), figsize=(4 * len(figures), 3 * len(params)), squeeze=False
        )
        for i, p in enumerate(params):
            for j, (c, label) in enumerate(figures):
                ax = axes[i][j]
                ax.plot(_numeric(ok[p]), ok[c].astype(float), "o")
                ax.set_xlabel(p.removeprefix("param:"))
                ax.set_ylabel(label, fontsize=8)
        parts.append("<h2>Each figure against each parameter</h2>")
        parts.append(f'<img src="data:image/png;base64,{png(fig)}">')
    cols = ["run_index", *params, *[c for c, _ in figures], "error"]
    table = df[[c for c in cols if c in df]].to_html(index=False, float_format=lambda v: f"{v:.4g}")
    parts.append("<h2>Runs</h2>" + table)
    page = (
        "<!doctype html><html><head><meta charset='utf-8'><title>drillsim sweep</title>"
        "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px}</style></head><body>"
        + "\n".join(parts)
        + "</body></html>"
    )
    target = Path(path) if path is not None else out / "report.html"
    target.write_text(page)
    return target
