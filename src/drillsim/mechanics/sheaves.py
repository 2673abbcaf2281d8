"""Hoisting-system line tensions: what the deadline sensor reads for a given hook load.

A block strung with ``n`` lines has ``n + 1`` sheaves between the drawworks and the deadline
anchor, each passing the line with an efficiency ``e`` (tension out / tension in for the
direction the line moves). Numbering the supporting lines from the deadline, while hoisting
the tensions grow towards the fast line, ``T_k = T_d / e^k``; while lowering they shrink,
``T_k = T_d e^k``. The block hangs on the ``n`` supporting lines::

    hoisting:  W = T_d sum_{k=0}^{n-1} e^-k,     T_fast = T_d e^-n
    lowering:  W = T_d sum_{k=0}^{n-1} e^k,      T_fast = T_d e^n

A deadline load cell calibrated statically (``W = n T_d``) therefore reads low while picking
up and high while slacking off (Luke & Juvkam-Wold, SPE 22282, 1993; Bourgoyne et al.,
Applied Drilling Engineering, 1986, section 1.3). At rest all tensions equal ``W / n``.
"""

from __future__ import annotations

import numpy as np

from drillsim._validate import as_array, as_scalar, shown

__all__ = [
    "deadline_hookload",
    "fast_line_tension",
    "hoisting_efficiency",
    "hook_load_from_deadline",
    "line_sums",
]

_DIRECTIONS = ("hoisting", "lowering", "static")


def line_sums(n_lines: int, efficiency: float, direction: str) -> tuple[float, float]:
    """(sum of the supporting lines' tensions, fast-line tension), both over the deadline's [-].

    ``W / T_d`` and ``T_fast / T_d`` of the module docstring, for a block of ``n_lines`` lines
    and sheaves of ``efficiency`` moving in ``direction``.

    Examples
    --------
    >>> line_sums(10, 0.97, "static")
    (10.0, 1.0)
    """
    if direction not in _DIRECTIONS:
        raise ValueError(f"direction must be one of {', '.join(_DIRECTIONS)}; got {direction!r}")
    if not isinstance(n_lines, (int, np.integer)) or n_lines < 2:
        raise ValueError(f"n_lines must be an integer >= 2, got {shown(n_lines)}")
    e = as_scalar("sheave_efficiency", efficiency, lo=0.5, hi=1.0)
    if direction == "static" or e == 1.0:
        return float(n_lines), 1.0
    k = np.arange(n_lines)
    if direction == "hoisting":
        return float(np.sum(e**-k)), float(e**-n_lines)
    return float(np.sum(e**k)), float(e**n_lines)


def deadline_hookload(
    hook_load,
    n_lines: int,
    sheave_efficiency: float = 0.98,
    direction: str = "static",
    travelling_weight: float = 0.0,
):
    """Hookload a deadline sensor shows for a true load on the hook [N].

    Parameters
    ----------
    hook_load : array_like
        True string load on the hook [N].
    n_lines : int
        Number of lines strung between crown and travelling block.
    sheave_efficiency : float
        Efficiency of one sheave [-], in [0.5, 1] (0.96-0.98 for roller bearings).
    direction : {"hoisting", "lowering", "static"}
        Movement of the block.
    travelling_weight : float
        Weight of block, hook and top drive hanging on the lines [N].

    Returns
    -------
    numpy.ndarray or float
        ``n T_d - travelling_weight`` [N]: the indicator's reading with the travelling
        equipment zeroed out.

    Examples
    --------
    >>> round(deadline_hookload(1e6, 10, 0.97, "hoisting"))
    868584
    """
    w = as_array("hook_load", hook_load, lo=0.0, unit="N", ndim=None)
    tw = as_scalar("travelling_weight", travelling_weight, lo=0.0, unit="N")
    total, _ = line_sums(n_lines, sheave_efficiency, direction)
    out = deadline_reading(w, n_lines, total, tw)
    return float(out) if out.ndim == 0 else out


def deadline_reading(hook_load, n_lines: int, line_sum: float, travelling_weight: float):
    """:func:`deadline_hookload` from a precomputed :func:`line_sums` total, unchecked: the
    simulator's per-step call (``(W + W_tb) n / sum - W_tb`` [N])."""
    return (hook_load + travelling_weight) * n_lines / line_sum - travelling_weight


def hook_load_from_deadline(
    indicated,
    n_lines: int,
    sheave_efficiency: float = 0.98,
    direction: str = "static",
    travelling_weight: float = 0.0,
):
    """Inverse of :func:`deadline_hookload`: the true hook load from an indicator reading [N]."""
    ind = as_array("indicated", indicated, unit="N", ndim=None)
    tw = as_scalar("travelling_weight", travelling_weight, lo=0.0, unit="N")
    total, _ = line_sums(n_lines, sheave_efficiency, direction)
    out = (ind + tw) * total / n_lines - tw
    return float(out) if out.ndim == 0 else out


def fast_line_tension(
    hook_load,
    n_lines: int,
    sheave_efficiency: float = 0.98,
    direction: str = "hoisting",
    travelling_weight: float = 0.0,
):
    """Tension in the fast line (to the drawworks drum) [N] for a load on the hook [N]."""
    w = as_array("hook_load", hook_load, lo=0.0, unit="N", ndim=None)
    tw = as_scalar("travelling_weight", travelling_weight, lo=0.0, unit="N")
    total, fast = line_sums(n_lines, sheave_efficiency, direction)
    out = (w + tw) / total * fast
    return float(out) if out.ndim == 0 else out


def hoisting_efficiency(n_lines: int, sheave_efficiency: float = 0.98) -> float:
    """Block-and-tackle efficiency while hoisting, E = W / (n T_fast) [-]."""
    total, fast = line_sums(n_lines, sheave_efficiency, "hoisting")
    return total / (n_lines * fast)
