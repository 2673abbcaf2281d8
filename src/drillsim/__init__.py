"""drillsim: an automated directional drilling system.

A physics-based digital twin of a rig, its drill string and the rock, and the automation that
drills a directional well on its own. SI inside and at the public API (survey angles in
degrees, rotary speed in rev/min); field and metric units at the edges through
:mod:`drillsim.units`.

The package itself imports nothing else, so that ``import drillsim.units`` (or any one part)
costs only that part. ``drillsim.__version__`` is the installed distribution's version,
read when it is first asked for.

>>> import drillsim
>>> isinstance(drillsim.__version__, str)
True
"""

from __future__ import annotations

__all__ = ["__version__"]


def __getattr__(name: str):
    # PEP 562: the version is read from the installed metadata on first use (importing
    # importlib.metadata costs about 15 ms, more than the package's own import)
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            value = version("drillsim")
        except PackageNotFoundError:  # the sources on the path, not installed
            value = "unknown"
        globals()["__version__"] = value
        return value
    raise AttributeError(f"module 'drillsim' has no attribute {name!r}")
