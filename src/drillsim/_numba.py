"""Where numba caches drillsim's compiled kernels, on any machine that can import drillsim.

Every kernel is compiled with ``cache=CACHE``. numba keeps a compiled kernel beside its
source (the ``__pycache__`` folders), else in its user-wide folder (``~/.cache/numba`` on
Linux), else where ``NUMBA_CACHE_DIR`` says. Where none of them can be written -- a package
installed read-only (a system-wide install, a container image, a read-only root file system)
used by an account without a writable home -- numba refuses to decorate a kernel with
``cache=True`` at all (``RuntimeError: cannot cache function ...: no locator available``), and
nothing of drillsim could be imported.

Imported by every module with kernels, before it decorates them, this module asks numba
itself (a probe function decorated here, never called) whether it can find a folder. When it
cannot and ``NUMBA_CACHE_DIR`` is not set, the cache goes to a folder of this user's in the
temporary folder, ``drillsim-numba-cache-<uid>``, made private (mode 0700) and used only if
it is this user's own, not a link, and writable by nobody else: numba's cache files are
pickles, and a folder another user could write to would let them choose the code loaded. It
is set as ``NUMBA_CACHE_DIR`` too, so the warm-up's helper process (drillsim.warmup) and a
sweep's workers find it. Where no folder can be written at all, the kernels are compiled in
every process (``CACHE`` is False, about 12 s more a run of the default well), said once as a
warning that names ``NUMBA_CACHE_DIR``.
"""

from __future__ import annotations

import os
import stat
import tempfile
import warnings

import numba

__all__ = ["CACHE"]

#: The folder's name in the temporary folder; the user's id is appended.
_FOLDER = "drillsim-numba-cache"


def _probe():  # pragma: no cover - never called: decorated to ask numba for a cache folder
    return 0


def _cache_found() -> bool:
    """Whether numba finds a folder to cache a kernel of this package in (it looks when a
    function is decorated with ``cache=True``, and raises RuntimeError when it finds none)."""
    try:
        numba.njit(cache=True)(_probe)
    except RuntimeError:
        return False
    return True


def _private_folder() -> str | None:
    """This user's folder in the temporary folder, made if missing; None where it cannot be
    made, or exists and is not this user's private folder."""
    getuid = getattr(os, "getuid", None)
    if getuid is None:  # no user ids (Windows): a new private folder of this process's own
        try:
            return tempfile.mkdtemp(prefix=_FOLDER + "-")
        except OSError:
            return None
    try:
        tmp = tempfile.gettempdir()
    except OSError:  # none of the temporary folders can be written
        return None
    if os.path.realpath(tmp) == os.path.realpath(os.getcwd()) and not any(
        os.environ.get(name) for name in ("TMPDIR", "TEMP", "TMP")
    ):
        return None  # Python's last resort when no temporary folder can be written: not ours
    path = os.path.join(tmp, f"{_FOLDER}-{getuid()}")
    try:
        os.mkdir(path, 0o700)
    except FileExistsError:
        pass
    except OSError:
        return None
    try:
        st = os.lstat(path)
    except OSError:
        return None
    if (
        not stat.S_ISDIR(st.st_mode)
        or st.st_uid != getuid()
        or st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)
    ):
        return None
    return path


def _find_cache() -> bool:
    """Whether the kernels can be cached; sets ``NUMBA_CACHE_DIR`` to the fallback folder
    where one is needed and found."""
    if _cache_found():
        return True
    if not os.environ.get("NUMBA_CACHE_DIR"):
        folder = _private_folder()
        if folder is not None:
            previous = numba.config.CACHE_DIR
            numba.config.CACHE_DIR = folder  # read when a kernel is decorated
            if _cache_found():
                # numba reads the variable again when it compiles, and child processes
                # inherit it
                os.environ["NUMBA_CACHE_DIR"] = folder
                return True
            numba.config.CACHE_DIR = previous
    warnings.warn(
        "drillsim: numba finds no folder it can write to cache the compiled kernels in (not "
        "beside the installed package, nor its user-wide folder, "
        + (
            f"nor NUMBA_CACHE_DIR={os.environ['NUMBA_CACHE_DIR']!r}"
            if os.environ.get("NUMBA_CACHE_DIR")
            else "nor the temporary folder"
        )
        + "): they are compiled in every process, about 12 s more a run. Set NUMBA_CACHE_DIR "
        "to a writable folder to keep them.",
        RuntimeWarning,
        stacklevel=2,
    )
    return False


#: Whether the kernels are cached (``cache=CACHE`` on every one of them); the folder is
#: ``NUMBA_CACHE_DIR`` where numba found none of its own.
CACHE = _find_cache()
