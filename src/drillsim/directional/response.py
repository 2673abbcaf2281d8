"""Tool response: how the hole's inclination and azimuth evolve while drilling (seed 8).

The seed's phenomenological model (Panchal et al. 2010; Matheus 2014)::

    dInc/dt = ROP (SR DLS_max cos TF) + DR,        DR = alpha sin(Inc)
    dAz/dt  = ROP (SR DLS_max sin TF) / sin(Inc) + WR
    dTF/dt  = (TFD - TF) / lambda

with the steering ratio ``SR`` (the duty cycle of the drilling cycles), the tool's curvature
capacity ``DLS_max`` (from the BHA tendency models), the toolface ``TF`` following its demand
``TFD`` with the lag ``lambda``, a drop tendency ``alpha`` and a walk (turn) rate ``WR``.

Two choices, both stated here:

- The disturbances are per drilled length, like the tool's own curvature: ``alpha`` and ``WR``
  are in deg/30 m and act as ``ROP alpha sin(Inc)`` and ``ROP WR``. (Written per time, as the
  seed prints them, the hole would keep turning with the bit off bottom.)
- Near vertical, ``1 / sin(Inc)`` makes the azimuth equation singular although nothing
  physical is: the hole's direction is a unit vector and bends smoothly through vertical. The
  integration (:func:`advance_direction`) therefore works on the tangent vector -- the same
  equations, multiplied through by ``sin(Inc)`` -- and never divides by it;
  :func:`tool_response_rates` gives the seed's rates for ``Inc`` above 0.1 deg.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim.directional.toolface import MAGNETIC_TOOLFACE_BELOW, toolface_frame

__all__ = ["advance_direction", "tool_response_rates", "turn_kernel"]


def tool_response_rates(
    inc, tf, tf_demand, steering_ratio, rop, dls_max, drop=0.0, walk=0.0, toolface_lag=20.0
):
    """The seed's rates of change of inclination, azimuth and toolface [deg/s].

    Parameters
    ----------
    inc : float
        Inclination [deg], in [0.1, 179.9] (see the module docstring for vertical hole).
    tf, tf_demand : float
        Toolface and its demand [deg].
    steering_ratio : float
        [-], in [0, 1].
    rop : float
        [m/s].
    dls_max : float
        Tool curvature capacity [deg/30 m].
    drop : float
        ``alpha`` [deg/30 m].
    walk : float
        ``WR`` [deg/30 m], positive to the right.
    toolface_lag : float
        ``lambda`` [s], > 0.

    Returns
    -------
    (dinc, dazi, dtf) : tuple of float
        [deg/s].
    """
    if not 0.1 <= inc <= 179.9:
        raise ValueError(
            f"inc must be in [0.1, 179.9] deg for the rate form, got {inc!r}; "
            "use advance_direction near vertical"
        )
    if not 0.0 <= steering_ratio <= 1.0:
        raise ValueError(f"steering_ratio must be in [0, 1], got {steering_ratio!r}")
    if toolface_lag <= 0:
        raise ValueError(f"toolface_lag must be > 0 s, got {toolface_lag!r}")
    k = rop / 30.0  # per second, per deg/30 m
    t = math.radians(tf)
    s = math.sin(math.radians(inc))
    dinc = k * (steering_ratio * dls_max * math.cos(t)) - k * drop * s
    dazi = k * (steering_ratio * dls_max * math.sin(t)) / s + k * walk
    err = (tf_demand - tf + 180.0) % 360.0 - 180.0
    return dinc, dazi, err / toolface_lag


def advance_direction(tangent, ds, steering_ratio, dls_max, toolface, walk=0.0, drop=0.0):
    """The hole's unit tangent after drilling ``ds`` [m] (vector form of the tool response).

    The tangent turns at ``SR DLS_max`` towards the toolface direction of
    :func:`~drillsim.directional.toolface.toolface_frame`, plus the walk (to the right,
    scaled by ``sin(Inc)``: the azimuth rate ``WR`` of the seed times ``sin(Inc)``) and the drop
    (towards the low side, ``alpha sin(Inc)``). Exact for a constant bend over ``ds`` to first
    order; the engine steps a metre or less.

    Parameters
    ----------
    tangent : array_like
        Unit vector (north, east, down).
    ds : float
        Drilled length [m], >= 0.
    steering_ratio : float
        [-].
    dls_max : float
        [deg/30 m].
    toolface : float
        [deg].
    walk, drop : float
        [deg/30 m].
    """
    t = np.asarray(tangent, dtype=float)
    ref, right = toolface_frame(t)
    horiz = math.hypot(t[0], t[1])
    if horiz > 1e-9:  # high side and its right for the walk and the drop
        h = np.array([t[0] * t[2] / horiz, t[1] * t[2] / horiz, -horiz])
        r = np.array(
            [t[1] * h[2] - t[2] * h[1], t[2] * h[0] - t[0] * h[2], t[0] * h[1] - t[1] * h[0]]
        )
    else:
        h, r = ref, right
    sin_inc = horiz
    kappa = math.radians(steering_ratio * dls_max / 30.0)
    tf = math.radians(toolface)
    bend = (
        kappa * (math.cos(tf) * ref + math.sin(tf) * right)
        + math.radians(walk / 30.0) * sin_inc * r
        - math.radians(drop / 30.0) * sin_inc * h
    )
    out = t + bend * ds
    return out / np.linalg.norm(out)


_COS_MAGNETIC = math.cos(math.radians(MAGNETIC_TOOLFACE_BELOW))


@numba.njit(cache=CACHE, error_model="numpy", inline="always")
def turn_kernel(tx, ty, tz, length, steering_ratio, tool_dls, toolface, walk, drop):
    """:func:`advance_direction` over plain floats, compiled: the unit tangent (north, east,
    down) [-] after drilling ``length`` [m] from the unit tangent ``tx, ty, tz`` [-], at a
    steering ratio [-], the tool's ``tool_dls`` [deg/30 m], a ``toolface`` [deg] and the
    ``walk`` and ``drop`` [deg/30 m].

    The same arithmetic as the vector functions (the toolface frame of
    :func:`~drillsim.directional.toolface.toolface_frame`, the walk to the right and the drop
    to the low side, both scaled by ``sin(Inc)``) in scalars; it agrees with them to round-off
    (tested; the sums of squares are taken in order, where numpy's dot may fuse them). The
    hole's step (:func:`drillsim.engine.hole.extend_kernel`) and the driller's projection to
    the bit (:meth:`drillsim.automation.DirectionalDriller.bit_tvd`) turn with it.
    """
    # the toolface frame: high side, or north projected near vertical (magnetic toolface)
    horiz = math.hypot(tx, ty)
    if tz > _COS_MAGNETIC:
        rx, ry, rz = 1.0 - tx * tx, -tx * ty, -tx * tz
    else:
        rx, ry, rz = tx * tz / horiz, ty * tz / horiz, -horiz
    n = math.sqrt(rx * rx + ry * ry + rz * rz)
    rx, ry, rz = rx / n, ry / n, rz / n
    qx, qy, qz = ty * rz - tz * ry, tz * rx - tx * rz, tx * ry - ty * rx  # right of ref
    # the high side and its right, for the walk and the drop
    if horiz > 1e-9:
        hx, hy, hz = tx * tz / horiz, ty * tz / horiz, -horiz
        wx, wy, wz = ty * hz - tz * hy, tz * hx - tx * hz, tx * hy - ty * hx
    else:
        hx, hy, hz = rx, ry, rz
        wx, wy, wz = qx, qy, qz
    kappa = math.radians(steering_ratio * tool_dls / 30.0)
    tf = math.radians(toolface)
    c, s = math.cos(tf), math.sin(tf)
    kw = math.radians(walk / 30.0) * horiz
    kd = math.radians(drop / 30.0) * horiz
    ox = tx + (kappa * (c * rx + s * qx) + kw * wx - kd * hx) * length
    oy = ty + (kappa * (c * ry + s * qy) + kw * wy - kd * hy) * length
    oz = tz + (kappa * (c * rz + s * qz) + kw * wz - kd * hz) * length
    n = math.sqrt(ox * ox + oy * oy + oz * oz)
    ux, uy, uz = ox / n, oy / n, oz / n
    return ux, uy, uz
