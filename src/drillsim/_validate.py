"""Argument checks shared by the physics functions.

Every public function checks its inputs with these helpers so that a user mistake is a
``ValueError`` that names the argument, the value found and the allowed range -- never a NaN
or a silently wrong number further down.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["as_array", "as_scalar", "per_course", "require_increasing", "scalar_or_array", "shown"]


def _describe(values: np.ndarray) -> str:
    if values.size == 1:
        return repr(float(values.reshape(-1)[0]))
    return f"[{values.min():g} .. {values.max():g}]"


def as_array(
    name: str,
    value,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
    ndim: int | None = 1,
    min_size: int = 0,
) -> np.ndarray:
    """Return ``value`` as a float array after checking it is finite and inside [lo, hi].

    Raises
    ------
    ValueError
        Naming ``name``, the offending value and the allowed range.
    """
    if (
        ndim is None
        and min_size <= 1
        and isinstance(value, (float, int))
        and not isinstance(value, bool)
    ):
        # the hot path for scalars (per-step calls): plain float checks, same messages
        return np.asarray(_check_float(name, float(value), lo, hi, lo_open, hi_open, unit))
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric, got {value!r}") from None
    if ndim is not None and arr.ndim != ndim:
        if ndim == 1 and arr.ndim == 0:
            arr = arr.reshape(1)
        else:
            raise ValueError(f"{name} must be a {ndim}-D array, got shape {arr.shape}")
    if arr.size < min_size:
        raise ValueError(f"{name} needs at least {min_size} values, got {arr.size}")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.flatnonzero(bad.reshape(-1))[0])
        raise ValueError(f"{name} must be finite; element {i} is {shown(arr.reshape(-1)[i])}")
    u = f" {unit}" if unit else ""
    if lo is not None:
        below = arr <= lo if lo_open else arr < lo
        if below.any():
            i = int(np.flatnonzero(below.reshape(-1))[0])
            rng = _range(lo, hi, lo_open, hi_open)
            raise ValueError(
                f"{name} must be in {rng}{u}; element {i} is {shown(arr.reshape(-1)[i])}"
                if arr.size > 1
                else f"{name} must be in {rng}{u}, got {shown(arr.reshape(-1)[0])}"
            )
    if hi is not None:
        above = arr >= hi if hi_open else arr > hi
        if above.any():
            i = int(np.flatnonzero(above.reshape(-1))[0])
            rng = _range(lo, hi, lo_open, hi_open)
            raise ValueError(
                f"{name} must be in {rng}{u}; element {i} is {shown(arr.reshape(-1)[i])}"
                if arr.size > 1
                else f"{name} must be in {rng}{u}, got {shown(arr.reshape(-1)[0])}"
            )
    return arr


def shown(value) -> str:
    """A value as a message shows it: a numpy scalar as the Python number it holds (``50.0``,
    ``nan``), not numpy 2's ``np.float64(50.0)``."""
    return repr(value.item() if isinstance(value, np.generic) else value)


def _check_float(name, v, lo, hi, lo_open, hi_open, unit) -> float:
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite; element 0 is {v!r}")
    if (lo is not None and (v <= lo if lo_open else v < lo)) or (
        hi is not None and (v >= hi if hi_open else v > hi)
    ):
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in {_range(lo, hi, lo_open, hi_open)}{u}, got {v!r}")
    return v


def _range(lo, hi, lo_open, hi_open) -> str:
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    a = "-inf" if lo is None else f"{lo:g}"
    b = "inf" if hi is None else f"{hi:g}"
    return f"{left}{a}, {b}{right}"


def as_scalar(name: str, value, **kwargs) -> float:
    """Return ``value`` as a float after the checks of :func:`as_array`."""
    if isinstance(value, (float, int)) and not isinstance(value, bool):
        return _check_float(
            name,
            float(value),
            kwargs.get("lo"),
            kwargs.get("hi"),
            kwargs.get("lo_open", False),
            kwargs.get("hi_open", False),
            kwargs.get("unit", ""),
        )
    arr = as_array(name, value, ndim=None, **kwargs)
    if arr.size != 1:
        raise ValueError(f"{name} must be a single number, got shape {arr.shape}")
    return float(arr.reshape(-1)[0])


def per_course(name: str, value, n_courses: int, **kwargs) -> np.ndarray:
    """Broadcast a scalar or check an array to one value per course (between two stations)."""
    arr = as_array(name, value, ndim=None, **kwargs)
    if arr.ndim == 0 or arr.size == 1:
        return np.full(n_courses, float(arr.reshape(-1)[0]))
    if arr.ndim != 1 or arr.size != n_courses:
        raise ValueError(
            f"{name} must be a scalar or have one value per course ({n_courses}), "
            f"got shape {arr.shape}"
        )
    return arr


def require_increasing(name: str, values: np.ndarray, *, strict: bool = True) -> None:
    """Check that a depth array increases from station to station."""
    step = np.diff(values)
    bad = step <= 0 if strict else step < 0
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        word = "strictly increasing" if strict else "non-decreasing"
        raise ValueError(
            f"{name} must be {word}; element {i + 1} ({shown(values[i + 1])}) does not exceed "
            f"element {i} ({shown(values[i])})"
        )


def scalar_or_array(x):
    """A 0-d result as a Python float, anything else as the array it is."""
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x
