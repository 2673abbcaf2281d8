"""The compiled kernels a run needs, made on both cores the first time a machine runs one.

drillsim's hot loops are numba kernels, compiled on their first call and kept in numba's
cache (``cache=True``: the ``__pycache__`` folders beside the sources, or numba's user-wide
folder where those cannot be written). On a machine whose cache is empty -- the first
``drillsim run`` after ``pip install``, or after an upgrade -- a run of the default well
compiles eleven kernels one after the other, as it first calls them: about 12 s of one core.

:func:`warm_up` compiles the kernels missing from the cache before the run, on two cores:
this process and a helper process each take the longest one to compile that neither has
claimed yet (a file made with ``O_EXCL`` in a private folder). The helper writes
what it compiles to the cache, where the run finds it (numba looks into its cache before
compiling). The code is the same either way, so are the run's numbers. The run does not wait
for a helper slower than itself (a machine whose second core is busy): what the helper has
not made by then, the run compiles as it would have without one. ``drillsim run`` calls it
and says so; nothing is done when every kernel is in the cache.

``DRILLSIM_WARMUP=0`` in the environment turns the helper off (the kernels are then compiled
in this process alone).

Run as ``python -m drillsim.warmup FOLDER KERNEL...`` it is the helper: it compiles those of
the kernels named, in order, that it can claim in ``FOLDER``.
"""

from __future__ import annotations

import importlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

__all__ = ["KERNELS", "WarmupReport", "cold_kernels", "kernel_signatures", "warm_up"]


def kernel_signatures() -> tuple[tuple[str, tuple], ...]:
    """Each kernel of :data:`KERNELS` with the argument types a run calls it with.

    Returns
    -------
    tuple of (str, tuple of numba types)
        ``("module.kernel", (argument types, ...))``, in the order of :data:`KERNELS`.
    """
    from numba import types as nt

    f, n, b = nt.float64, nt.int64, nt.boolean
    a1, a2 = nt.float64[::1], nt.float64[:, ::1]  # C-contiguous float64 arrays
    sigs = {
        "drillsim.trajectory.survey.mincurve_kernel": (a1, a1, a1, f, f, f),
        "drillsim.mechanics.torque_drag.geometry_kernel": (a1, a1),
        "drillsim.mechanics.torque_drag.td_surface_kernel": (*(a1,) * 8, f, f, b, f, f),
        "drillsim.mechanics.torque_drag.td_kernel": (*(a1,) * 8, f, f, b, f, f),
        "drillsim.hydraulics.circulation.circulation_sums_kernel": (f, f, f, f, *(a1,) * 8),
        "drillsim.directional.response.turn_kernel": (f,) * 9,
        "drillsim.automation.window.project_kernel": (*(f,) * 8, a1, a1, a2, f),
        "drillsim.dynamics.torsional.simulate_kernel": (
            *(a1,) * 5,
            f,
            a1,
            a1,
            f,
            n,
            n,
            a1,
            a1,
        ),
        "drillsim.engine.hole.extend_kernel": (f,) * 12,
        "drillsim.dynamics.torsional.constant_speed_lanes_kernel": (*(a1,) * 5, a2, f, n, n),
        "drillsim.automation.esc.seek_kernel": (*(f,) * 13, a2, *(f,) * 9, a1, a1, a2, f),
    }
    return tuple((name, sigs[name]) for name in KERNELS)


#: The kernels a run of the default well with the automated driller compiles, the longest to
#: compile first (measured: 3.5 s for the circulation's sums down to 0.3 s for the build rate's
#: turn, 11.6 s in all). :func:`warm_up`'s two processes each take the first one of these no
#: process has claimed yet -- the longest processing time first, which for two workers ends
#: them within about the shortest kernel of each other. A test runs the well and compares the
#: kernels it compiled, and their argument types, with :func:`kernel_signatures`.
KERNELS = (
    "drillsim.hydraulics.circulation.circulation_sums_kernel",
    "drillsim.dynamics.torsional.simulate_kernel",
    "drillsim.dynamics.torsional.constant_speed_lanes_kernel",
    "drillsim.automation.window.project_kernel",
    "drillsim.trajectory.survey.mincurve_kernel",
    "drillsim.automation.esc.seek_kernel",
    "drillsim.engine.hole.extend_kernel",
    "drillsim.mechanics.torque_drag.geometry_kernel",
    "drillsim.mechanics.torque_drag.td_kernel",
    "drillsim.mechanics.torque_drag.td_surface_kernel",
    "drillsim.directional.response.turn_kernel",
)


def _dispatcher(name: str):
    module, _, attr = name.rpartition(".")
    return getattr(importlib.import_module(module), attr)


def _cached(dispatcher, sig) -> bool:
    """Whether numba's cache holds ``dispatcher`` compiled for ``sig``, for this machine and
    this version of its source (read from the cache's index, without loading the code)."""
    cache = dispatcher._cache
    ctx = dispatcher.targetctx
    ctx.refresh()
    key = cache._index_key(sig, ctx.codegen())
    return key in cache._cache_file._load_index()


def _chosen(kernels) -> list[str]:
    if kernels is None:
        return list(KERNELS)
    kernels = [kernels] if isinstance(kernels, str) else list(kernels)
    unknown = [k for k in kernels if k not in KERNELS]
    if unknown:
        raise ValueError(f"kernels: {unknown} are not among drillsim.warmup.KERNELS {KERNELS}")
    return [k for k in KERNELS if k in kernels]


def cold_kernels(kernels=None) -> list[str]:
    """The kernels of :data:`KERNELS` that numba's cache does not hold yet, in that order.

    Parameters
    ----------
    kernels : sequence of str, optional
        Only these of :data:`KERNELS` (all if None).

    Returns
    -------
    list of str
        Their ``"module.kernel"`` names; empty when every one is cached. A cache this version
        of numba cannot be asked about (its internals are not public) counts as warm: a run
        then compiles what it needs as it would without :func:`warm_up`.
    """
    chosen = _chosen(kernels)
    try:
        sigs = dict(kernel_signatures())
        return [name for name in chosen if not _cached(_dispatcher(name), sigs[name])]
    except Exception:  # numba's cache internals are not public API: never fail a run on them
        return []


def _claim(folder: str, name: str) -> bool:
    """Claim ``name`` for this process: True if no process had (atomic, O_EXCL)."""
    try:
        os.close(os.open(os.path.join(folder, name), os.O_CREAT | os.O_EXCL | os.O_WRONLY))
    except FileExistsError:
        return False
    return True


def _compile_claimed(folder: str, names, sigs: dict) -> list[str]:
    """Compile those of ``names``, in order, that this process can claim; those it did."""
    done = []
    for name in names:
        if not _claim(folder, name):
            continue  # the other process has it
        dispatcher = _dispatcher(name)
        if not _cached(dispatcher, sigs[name]):  # another run may have made it meanwhile
            dispatcher.compile(sigs[name])
        done.append(name)
    return done


@dataclass(frozen=True)
class WarmupReport:
    """What :func:`warm_up` did.

    Attributes
    ----------
    cold : tuple of str
        The kernels missing from the cache when it started.
    compiled_here : tuple of str
        Those this process compiled.
    helper : bool
        Whether a helper process took the others.
    wall_time : float
        Its wall time [s].
    """

    cold: tuple[str, ...]
    compiled_here: tuple[str, ...]
    helper: bool
    wall_time: float


def warm_up(kernels=None, *, helper: bool = True) -> WarmupReport:
    """Compile the kernels of :data:`KERNELS` missing from numba's cache, on two cores.

    Parameters
    ----------
    kernels : sequence of str, optional
        Only these of :data:`KERNELS` (all if None).
    helper : bool
        Share the kernels with a helper process, each taking the longest one not yet claimed
        (unless ``DRILLSIM_WARMUP=0``); False compiles them all here.

    Returns
    -------
    WarmupReport
        The kernels that were cold, those compiled here, whether a helper took part, and the
        wall time [s]. Nothing is compiled, and no helper started, when none was cold.

    Examples
    --------
    >>> from drillsim.warmup import warm_up
    >>> warm_up().cold  # doctest: +SKIP
    ()
    """
    t0 = time.perf_counter()
    cold = cold_kernels(kernels)
    sigs = dict(kernel_signatures())
    if not cold:
        return WarmupReport((), (), False, time.perf_counter() - t0)
    use_helper = helper and len(cold) > 1 and os.environ.get("DRILLSIM_WARMUP", "1").strip() != "0"
    folder = tempfile.mkdtemp(prefix="drillsim-warmup-")
    proc = None
    try:
        if use_helper:
            try:
                proc = subprocess.Popen(
                    [sys.executable, "-m", "drillsim.warmup", folder, *cold],
                    stdin=subprocess.DEVNULL,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                    start_new_session=True,  # a Ctrl-C in the terminal is for the run
                )
            except OSError:
                proc = None
        t_own = time.perf_counter()
        here = _compile_claimed(folder, cold, sigs)
        own = time.perf_counter() - t_own
        if proc is not None and len(here) < len(cold):
            # the two halves end about together (the longest first): wait for the helper as
            # long as this process's half took, no longer -- a helper on a busy core is left
            # behind, and the run compiles what it has not made yet when it first calls it
            # (and a helper that claimed nothing is not waited for at all)
            try:
                proc.wait(timeout=max(own, 2.0))
            except subprocess.TimeoutExpired:
                pass
    finally:
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        shutil.rmtree(folder, ignore_errors=True)
    return WarmupReport(tuple(cold), tuple(here), proc is not None, time.perf_counter() - t0)


def _main(argv: list[str]) -> int:
    """The helper: ``FOLDER KERNEL...``; compile those of the kernels named, in order, that
    this process can claim in ``FOLDER``."""
    if not argv:
        print("usage: python -m drillsim.warmup FOLDER KERNEL...", file=sys.stderr)
        return 2
    folder, names = argv[0], argv[1:]
    sigs = dict(kernel_signatures())
    unknown = [n for n in names if n not in sigs]
    if unknown:
        print(f"unknown kernels {unknown}; known: {list(sigs)}", file=sys.stderr)
        return 2
    _compile_claimed(folder, names, sigs)
    return 0


if __name__ == "__main__":
    raise SystemExit(_main(sys.argv[1:]))
