"""Rig equipment (seed 10): drawworks and hoisting, top drive, mud pumps -- with their limits.

Each ``limit`` method returns the value the equipment can deliver and whether it had to clip
the request, so the engine can log it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from drillsim._validate import as_scalar
from drillsim.drillstring import G
from drillsim.mechanics.sheaves import hoisting_efficiency

__all__ = ["FLOW_RESOLUTION", "Drawworks", "MudPumps", "TopDrive", "stopping_distance"]

#: Resolution of the pumps' limited flow, a share of the request [-] (2^-30: what thirty
#: halvings of the request give; a flow meter reads to about 1e-3).
FLOW_RESOLUTION = 2.0**-30


#: The warm search's budget of evaluations: twice the bisection's thirty.
_MAX_EVALS = 60


def _warm_search(margin, near: float, q: float, tol: float, max_evals: int = _MAX_EVALS):
    """The largest flow in ``(0, q)`` with ``margin >= 0``, to ``tol``, searched from ``near``.

    A bracket is widened from ``near`` (steps growing 8x from ``1e-4 q``) until the margin
    changes sign, then closed by the Illinois variant of regula falsi; the fitting end is
    returned. None when it takes more than ``max_evals`` evaluations (the caller bisects).
    The first step is 1e-4 of the request because the limited flow moves by less than that
    from one 1 s step to the next (the ROP's cuttings and the hole's few centimetres); 8x
    reaches any flow in ``(0, q)`` within six widenings; ``max_evals`` is twice the
    bisection's thirty, a budget a pathological margin cannot exceed.
    """
    evals = 1
    g_near = margin(near)
    d = 1e-4 * q
    if g_near >= 0.0:
        lo, g_lo = near, g_near
        while True:
            x = min(lo + d, q)
            g = margin(x)
            evals += 1
            if g < 0.0:
                hi, g_hi = x, g
                break
            if x >= q or evals > max_evals:
                return None
            lo, g_lo, d = x, g, 8.0 * d
    else:
        hi, g_hi = near, g_near
        while True:
            x = max(hi - d, 0.0)
            g = margin(x)
            evals += 1
            if g >= 0.0:
                lo, g_lo = x, g
                break
            if x <= 0.0 or evals > max_evals:
                return None
            hi, g_hi, d = x, g, 8.0 * d
    side = 0
    while hi - lo > tol:
        if evals > max_evals:
            return None
        x = hi - g_hi * (hi - lo) / (g_hi - g_lo)  # g_lo >= 0 > g_hi: inside the bracket
        # never closer to an end than half the resolution: progress, and an end that moves
        x = min(max(x, lo + 0.5 * tol), hi - 0.5 * tol)
        g = margin(x)
        evals += 1
        if g >= 0.0:
            lo, g_lo = x, g
            if side == 1:
                g_hi *= 0.5  # Illinois: the end kept twice has its value halved
            side = 1
        else:
            hi, g_hi = x, g
            if side == -1:
                g_lo *= 0.5
            side = -1
    return lo


def stopping_distance(
    block_speed: float,
    hook_load: float,
    brake_force: float,
    travelling_mass: float,
    reaction_time: float = 0.3,
) -> float:
    """Distance a moving load travels before the drawworks brake stops it [m] (seed 10).

    Lowering at ``v`` with a hook load ``W`` (string + block), the brake's holding force
    ``F_b`` at the hook decelerates the hanging mass ``m = W / g + m_tb`` at
    ``a = (F_b - W) / m`` after the reaction time ``t_r``::

        s = v t_r + v^2 / (2 a)

    Parameters
    ----------
    block_speed : float
        [m/s], >= 0.
    hook_load : float
        [N], >= 0.
    brake_force : float
        Largest holding force of the brake, referred to the hook [N], > hook load.
    travelling_mass : float
        Mass of block, hook and top drive [kg].
    reaction_time : float
        Time before the brake bites [s].

    Examples
    --------
    >>> round(stopping_distance(1.0, 1.5e6, 3.0e6, 35e3), 3)
    0.363
    """
    v = as_scalar("block_speed", block_speed, lo=0.0, unit="m/s")
    w = as_scalar("hook_load", hook_load, lo=0.0, unit="N")
    fb = as_scalar("brake_force", brake_force, lo=w, lo_open=True, unit="N")
    m = w / G + as_scalar("travelling_mass", travelling_mass, lo=0.0, unit="kg")
    tr = as_scalar("reaction_time", reaction_time, lo=0.0, unit="s")
    a = (fb - w) / m
    return v * tr + v * v / (2.0 * a)


@dataclass(frozen=True)
class Drawworks:
    """Hoisting system: hook-load rating, block speed and drum power.

    ``max_hookload`` [N], ``max_block_speed`` [m/s], ``max_power`` [W], ``lines`` [-],
    ``sheave_efficiency`` [-], ``travelling_weight`` [N].
    """

    max_hookload: float
    max_block_speed: float
    max_power: float
    lines: int
    sheave_efficiency: float
    travelling_weight: float

    def __post_init__(self):  # the scenario schema's ranges, for a rig built by hand
        as_scalar("max_hookload", self.max_hookload, lo=0.0, lo_open=True, unit="N")
        as_scalar("max_block_speed", self.max_block_speed, lo=0.0, lo_open=True, unit="m/s")
        as_scalar("max_power", self.max_power, lo=0.0, lo_open=True, unit="W")
        as_scalar("lines", self.lines, lo=2.0, hi=16.0)
        as_scalar("sheave_efficiency", self.sheave_efficiency, lo=0.5, lo_open=True, hi=1.0)
        as_scalar("travelling_weight", self.travelling_weight, lo=0.0, unit="N")

    def max_speed(self, hook_load: float) -> float:
        """Largest hoisting speed at a hook load [m/s]: rated speed, or the power at the hook."""
        eff = hoisting_efficiency(self.lines, self.sheave_efficiency)
        total = hook_load + self.travelling_weight
        return min(self.max_block_speed, eff * self.max_power / max(total, 1.0))

    def limit_speed(self, speed: float, hook_load: float) -> tuple[float, bool]:
        """Block speed the drawworks can give [m/s] and whether it clipped the request."""
        vmax = self.max_speed(hook_load)
        if abs(speed) > vmax:
            return math.copysign(vmax, speed), True
        return speed, False


@dataclass(frozen=True)
class TopDrive:
    """Top drive: constant torque up to ``base_rpm``, constant power above, up to ``max_rpm``.

    ``max_rpm`` [rev/min], ``max_torque`` [N.m], ``base_rpm`` [rev/min], ``inertia`` [kg.m^2].
    """

    max_rpm: float
    max_torque: float
    base_rpm: float
    inertia: float

    def __post_init__(self):  # the scenario schema's ranges, for a rig built by hand
        as_scalar("max_rpm", self.max_rpm, lo=0.0, lo_open=True, unit="rev/min")
        as_scalar("max_torque", self.max_torque, lo=0.0, lo_open=True, unit="N.m")
        as_scalar("base_rpm", self.base_rpm, lo=0.0, lo_open=True, unit="rev/min")
        as_scalar("inertia", self.inertia, lo=0.0, lo_open=True, unit="kg.m^2")

    def torque_limit(self, rpm: float) -> float:
        """Largest continuous torque at a speed [N.m] (the torque-speed envelope)."""
        r = abs(rpm)
        return self.max_torque if r <= self.base_rpm else self.max_torque * self.base_rpm / r

    def limit_rpm(self, rpm: float) -> tuple[float, bool]:
        """Speed the top drive can give [rev/min] and whether it clipped the request."""
        if rpm > self.max_rpm:
            return self.max_rpm, True
        if rpm < 0.0:
            return 0.0, True
        return rpm, False


@dataclass(frozen=True)
class MudPumps:
    """Mud pumps: ``max_pressure`` [Pa], ``max_flow`` [m^3/s], ``max_power`` [W]."""

    max_pressure: float
    max_flow: float
    max_power: float

    def __post_init__(self):  # the scenario schema's ranges, for pumps built by hand
        as_scalar("max_pressure", self.max_pressure, lo=0.0, lo_open=True, unit="Pa")
        as_scalar("max_flow", self.max_flow, lo=0.0, lo_open=True, unit="m^3/s")
        as_scalar("max_power", self.max_power, lo=0.0, lo_open=True, unit="W")

    def limit_flow(
        self,
        flow: float,
        pressure_at_flow: Callable[[float], float],
        near: float | None = None,
        search: Callable | None = None,
        pressure: float | None = None,
    ):
        """Flow the pumps can give [m^3/s] and whether they clipped the request.

        ``pressure_at_flow(q)`` is the standpipe pressure the circulating system needs at
        ``q`` [Pa]. When the request does not fit the pumps' pressure and hydraulic power,
        the flow is the largest that does, to :data:`FLOW_RESOLUTION` of the request: a flow
        that fits with one a resolution above it that does not.

        ``near`` [m^3/s], the last step's flow, starts the search there: a bracket
        widened from it, closed by regula falsi (Illinois), takes a handful of evaluations
        where bisection from zero takes thirty. Without it, or when the bracket fails, the
        search is bisection over ``[0, flow]``.

        ``search``, optional: that warm search done elsewhere, ``search(near, q, tol,
        max_evals, max_pressure, max_power) -> flow or None``, with the same result (a
        circulating system's compiled one, :meth:`~drillsim.hydraulics.CirculatingSystem.
        flow_search`).

        ``pressure``, optional: ``pressure_at_flow(flow)`` [Pa] when the caller has it (the
        simulator solved the request before it asked), not computed again.
        """
        q = min(max(flow, 0.0), self.max_flow)
        clipped = q != flow
        p_max, w_max = self.max_pressure, self.max_power

        def fits(x, p=None):  # p: the standpipe pressure at x [Pa], asked for if not given
            if p is None:
                p = pressure_at_flow(x)
            return p <= p_max and p * x <= w_max

        def margin(x):  # >= 0 where the flow fits: the pressure left under the tighter limit
            p = pressure_at_flow(x)
            return (p_max if x <= 0.0 else min(p_max, w_max / x)) - p

        # the caller's pressure is the request's, not a clipped rate's
        if q > 0 and not fits(q, None if clipped else pressure):
            found = None
            if near is not None and 0.0 < near < q:
                tol = q * FLOW_RESOLUTION
                if search is not None:
                    found = search(near, q, tol, _MAX_EVALS, p_max, w_max)
                else:
                    found = _warm_search(margin, near, q, tol, _MAX_EVALS)
            if found is None:  # thirty halvings of [0, q]: a resolution of q 2^-30
                lo, hi = 0.0, q
                for _ in range(30):
                    mid = 0.5 * (lo + hi)
                    lo, hi = (mid, hi) if fits(mid) else (lo, mid)
                found = lo
            q, clipped = found, True
        return q, clipped
