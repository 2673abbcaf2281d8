"""drillsim.warmup: the kernels a run compiles, made ahead on two cores into numba's cache.

numba reads where its cache lives (NUMBA_CACHE_DIR) when it is imported, so every test that
needs an empty cache runs in a process of its own with one.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from drillsim.warmup import KERNELS, cold_kernels, kernel_signatures, warm_up

TURN = "drillsim.directional.response.turn_kernel"
GEOMETRY = "drillsim.mechanics.torque_drag.geometry_kernel"
TD_SURFACE = "drillsim.mechanics.torque_drag.td_surface_kernel"
TD = "drillsim.mechanics.torque_drag.td_kernel"
EXTEND = "drillsim.engine.hole.extend_kernel"


def _python(code: str, cache=None, **env) -> dict:
    """Run ``code`` in a fresh interpreter with numba's cache in ``cache`` (this machine's
    own if None); its last line of output, read as JSON."""
    full_env = {**os.environ, **env}
    if cache is not None:
        full_env["NUMBA_CACHE_DIR"] = str(cache)
    out = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        env=full_env,
        timeout=300,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_the_kernels_are_those_a_run_of_the_default_well_compiles():
    # a fresh process drills the default well's first 600 s with the automated driller (its
    # last kernel, the extremum seeker's, is first called at 501 s) and lists every drillsim
    # kernel it compiled, with the argument types: those are what warm_up must make
    code = """
        import json, sys, tempfile
        from numba.core.registry import CPUDispatcher
        from drillsim.runner import make_runner
        with tempfile.TemporaryDirectory() as d:
            r = make_runner("default", d, driller="auto")
            for _ in range(600):
                r.step()
        # sys.modules may hold objects that are not modules and have no __name__ (Cython's
        # shadow of cython.parallel, once anything imports cython): only drillsim's are read
        used = sorted(
            [f"{m.__name__}.{k}", repr(s)]
            for m in list(sys.modules.values())
            if getattr(m, "__name__", "").startswith("drillsim.")
            for k, v in list(vars(m).items())
            if isinstance(v, CPUDispatcher) and v.py_func.__module__ == m.__name__
            for s in v.signatures
        )
        print(json.dumps(used))
    """
    used = {tuple(x) for x in _python(code)}
    assert used == {(name, repr(sig)) for name, sig in kernel_signatures()}


def test_kernels_are_listed_once_with_a_signature_each():
    names = [name for name, _ in kernel_signatures()]
    assert names == list(KERNELS)
    assert len(set(KERNELS)) == len(KERNELS)


def test_an_unknown_kernel_is_named():
    with pytest.raises(ValueError, match="nope_kernel"):
        cold_kernels(["drillsim.nope_kernel"])
    with pytest.raises(ValueError, match="nope_kernel"):
        warm_up(["drillsim.nope_kernel"])


def test_the_helper_refuses_an_unknown_kernel(tmp_path):
    helper = subprocess.run(
        [sys.executable, "-m", "drillsim.warmup", str(tmp_path), "drillsim.nope_kernel"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert helper.returncode == 2
    assert "drillsim.nope_kernel" in helper.stderr


@pytest.mark.slow  # eight kernels compiled from an empty cache, in three processes: 6 s
def test_warm_up_and_its_helper_fill_an_empty_cache(tmp_path):
    # one fresh process with an empty cache: warm_up alone, with a helper, with nothing left
    # to do; then the helper by itself, told that the run has claimed one of two kernels
    claims = tmp_path / "claims"
    claims.mkdir()
    (claims / TD).touch()  # the other process (the run) has claimed it: the helper leaves it
    code = f"""
        import json, os, subprocess, sys
        from drillsim.warmup import cold_kernels, warm_up
        first = cold_kernels()
        os.environ["DRILLSIM_WARMUP"] = "0"
        alone = warm_up([{TURN!r}])
        del os.environ["DRILLSIM_WARMUP"]
        both = warm_up([{GEOMETRY!r}, {TD_SURFACE!r}])
        again = warm_up([{TURN!r}, {GEOMETRY!r}, {TD_SURFACE!r}])
        left = cold_kernels([{TURN!r}, {GEOMETRY!r}, {TD_SURFACE!r}])
        helper = subprocess.run(
            [sys.executable, "-m", "drillsim.warmup", {str(claims)!r}, {TD!r}, {EXTEND!r}],
            capture_output=True, text=True, timeout=300,
        )
        assert helper.returncode == 0, helper.stderr
        after = cold_kernels([{TD!r}, {EXTEND!r}])
        print(json.dumps([first, alone.__dict__, both.__dict__, again.__dict__, left, after]))
    """
    first, alone, both, again, left, after = _python(code, tmp_path / "numba")
    assert first == list(KERNELS)  # an empty cache holds none of them
    # turned off: this process compiles it alone
    assert alone["helper"] is False
    assert alone["cold"] == alone["compiled_here"] == [TURN]
    # two cold kernels: a helper takes part; this process compiles those it claims (the
    # longest first, and the helper starts later: at least the first), the helper the rest
    assert both["helper"] is True
    assert both["cold"] == [GEOMETRY, TD_SURFACE]
    assert both["compiled_here"][:1] == [GEOMETRY]
    # all three are in the cache now, whoever made them: nothing to do, no helper
    assert left == []
    assert again["cold"] == again["compiled_here"] == []
    assert again["helper"] is False
    # the helper compiled into the cache the kernel it could claim, and only that one
    assert (claims / EXTEND).exists()
    assert after == [TD]
