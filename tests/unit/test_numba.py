"""Where numba caches drillsim's kernels when neither the package nor the home can be written.

Each test copies the package into a folder of its own and runs a fresh interpreter on the copy
with that folder and the home read-only: a read-only bind mount in a mount namespace of its own
(``unshare -m``) when the tests run as root, whom file modes do not stop, and the files' modes
otherwise. The interpreter compiles one kernel (the build rate's turn, the quickest to
compile) and prints where numba's cache went, its hits, and the kernel's answer, which must be
the vector function's.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import drillsim
from drillsim.directional.response import advance_direction

pytestmark = pytest.mark.skipif(
    not hasattr(os, "getuid"), reason="read-only folders are made by POSIX modes or mounts here"
)

# an inclined tangent (45 deg, azimuth 30 deg), one metre at half steering with a 6 deg/30 m
# tool, toolface 40 deg
TANGENT = (0.5**0.5 * np.cos(np.radians(30.0)), 0.5**0.5 * np.sin(np.radians(30.0)), 0.5**0.5)
TURN = (1.0, 0.5, 6.0, 40.0)

CHILD = """
    import json, os, warnings
    import drillsim
    from drillsim.directional.response import turn_kernel
    try:
        open(os.path.join(os.path.dirname(drillsim.__file__), "probe"), "w").close()
        package_writable = True
    except OSError:
        package_writable = False
    out = turn_kernel({tx!r}, {ty!r}, {tz!r}, {length!r}, {sr!r}, {dls!r}, {tf!r}, 0.0, 0.0)
    print(json.dumps({{
        "file": drillsim.__file__,
        "package_writable": package_writable,
        "cache_dir": os.environ.get("NUMBA_CACHE_DIR"),
        "hits": sum(turn_kernel.stats.cache_hits.values()),
        "tangent": list(out),
    }}))
"""

# in a mount namespace of its own: the folders named before "--" read-only, then the command
MOUNT = (
    'mount --make-rprivate / || exit 1; while [ "$1" != -- ]; do '
    'mount --bind "$1" "$1" && mount -o remount,ro,bind "$1" || exit 1; shift; done; shift; '
    'exec "$@"'
)


def _read_only(path: Path) -> None:
    for p in [path, *path.rglob("*")]:
        p.chmod(0o555 if p.is_dir() else 0o444)


def _writable(path: Path) -> None:
    for p in [path, *path.rglob("*")]:
        p.chmod(0o755 if p.is_dir() else 0o644)


@pytest.fixture
def sandbox(tmp_path):
    """``run(env, read_only)``: the child on a read-only copy of the package, with ``HOME``
    read-only, numba's own variables cleared and ``env`` added; ``read_only`` are more
    folders to make read-only. Returns the CompletedProcess and the child's JSON."""
    site, home = tmp_path / "site", tmp_path / "home"
    shutil.copytree(
        Path(drillsim.__file__).parent,
        site / "drillsim",
        ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"),
    )
    home.mkdir()
    code = textwrap.dedent(CHILD).format(
        tx=float(TANGENT[0]),
        ty=float(TANGENT[1]),
        tz=float(TANGENT[2]),
        length=TURN[0],
        sr=TURN[1],
        dls=TURN[2],
        tf=TURN[3],
    )
    made_read_only = []

    def run(env: dict, read_only=()):
        full = {
            k: v
            for k, v in os.environ.items()
            if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "TMPDIR", "TEMP", "TMP")
        }
        full.update(HOME=str(home), PYTHONPATH=str(site), **env)
        folders = [site, home, *read_only]
        cmd = [sys.executable, "-c", code]
        if os.geteuid() == 0:
            if shutil.which("unshare") is None:
                pytest.skip("running as root, the read-only folders need unshare (util-linux)")
            mount = ["unshare", "-m", "sh", "-c", MOUNT, "sh", *map(str, folders), "--"]
            tried = subprocess.run([*mount, "true"], capture_output=True, text=True, timeout=60)
            if tried.returncode != 0:  # a container without CAP_SYS_ADMIN, say
                pytest.skip(
                    "running as root, the read-only folders need a mount namespace, and "
                    f"unshare -m could not make one here: {tried.stderr.strip()}"
                )
            cmd = [*mount, *cmd]
        else:
            for folder in folders:
                _read_only(folder)
                made_read_only.append(folder)
        out = subprocess.run(cmd, capture_output=True, text=True, env=full, timeout=300)
        result = json.loads(out.stdout.strip().splitlines()[-1]) if out.returncode == 0 else {}
        if result:
            # the setup is what the test says: the copy ran, and it could not be written
            assert result["file"] == str(site / "drillsim" / "__init__.py")
            assert not result["package_writable"]
        return out, result

    yield run
    for folder in made_read_only:
        _writable(folder)


def _expected():
    return advance_direction(np.array(TANGENT), TURN[0], TURN[1], TURN[2], TURN[3])


def test_a_read_only_install_caches_its_kernels_in_a_private_temporary_folder(sandbox, tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    folder = tmp / f"drillsim-numba-cache-{os.getuid()}"
    out, first = sandbox({"TMPDIR": str(tmp)})
    # before: numba's "cannot cache function 'bit_kick': no locator available", at import
    assert out.returncode == 0, out.stderr
    assert "RuntimeWarning" not in out.stderr
    assert first["cache_dir"] == str(folder)
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700
    assert list(folder.rglob("response.turn_kernel-*.nbi"))  # numba's index, written there
    # agrees with the vector form to round-off (turn_kernel's docstring: sums taken in order)
    np.testing.assert_allclose(first["tangent"], _expected(), rtol=0, atol=1e-15)
    assert first["hits"] == 0
    # a second process finds the kernel in that cache rather than compiling it again
    out, second = sandbox({"TMPDIR": str(tmp)})
    assert out.returncode == 0, out.stderr
    assert second["hits"] == 1
    assert second["tangent"] == first["tangent"]


def test_with_no_folder_to_write_the_kernels_are_compiled_and_the_warning_says_what_to_set(
    sandbox, tmp_path
):
    cache = tmp_path / "cache"
    cache.mkdir()
    out, result = sandbox({"NUMBA_CACHE_DIR": str(cache)}, read_only=[cache])
    assert out.returncode == 0, out.stderr
    assert "RuntimeWarning" in out.stderr and f"NUMBA_CACHE_DIR='{cache}'" in out.stderr
    np.testing.assert_allclose(result["tangent"], _expected(), rtol=0, atol=1e-15)
    assert not any(cache.iterdir())


def test_a_temporary_folder_others_can_write_is_not_used(sandbox, tmp_path):
    # numba's cache files are pickles: a folder another user could write would let them
    # choose the code this user loads
    tmp = tmp_path / "tmp"
    folder = tmp / f"drillsim-numba-cache-{os.getuid()}"
    folder.mkdir(parents=True)
    folder.chmod(0o777)
    out, result = sandbox({"TMPDIR": str(tmp)})
    assert out.returncode == 0, out.stderr
    assert "RuntimeWarning" in out.stderr and "NUMBA_CACHE_DIR" in out.stderr
    assert result["cache_dir"] is None
    assert not any(folder.iterdir())
    np.testing.assert_allclose(result["tangent"], _expected(), rtol=0, atol=1e-15)
