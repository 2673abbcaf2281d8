"""The toolface reference frame: high side, or north near vertical (magnetic toolface)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MAGNETIC_TOOLFACE_BELOW", "high_side_to_tool", "toolface_frame"]

#: Below this inclination [deg] toolface is referenced to north (magnetic toolface), as MWD
#: tools do: the high side is ill-defined near vertical and swings with the smallest tilt.
MAGNETIC_TOOLFACE_BELOW = 5.0
_COS = math.cos(math.radians(MAGNETIC_TOOLFACE_BELOW))


def toolface_frame(t) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (reference, right) perpendicular to the hole direction ``t`` (N, E, down).

    Toolface ``tf`` steers towards ``cos(tf) reference + sin(tf) right``: the reference is the
    high side above :data:`MAGNETIC_TOOLFACE_BELOW`, north (projected) below it.
    """
    t = np.asarray(t, dtype=float)
    if t[2] > _COS:
        ref = np.array([1.0, 0.0, 0.0]) - t[0] * t
    else:
        horiz = math.hypot(t[0], t[1])
        ref = np.array([t[0] * t[2] / horiz, t[1] * t[2] / horiz, -horiz])
    ref = ref / np.linalg.norm(ref)
    right = np.array(
        [
            t[1] * ref[2] - t[2] * ref[1],
            t[2] * ref[0] - t[0] * ref[2],
            t[0] * ref[1] - t[1] * ref[0],
        ]
    )
    return ref, right


def high_side_to_tool(toolface: float, inc: float, azi: float) -> float:
    """A toolface from the high side (gravity toolface) as the tool's toolface [deg].

    An attitude controller works in the hole's high-side frame of ``(inc, azi)``: 0 builds,
    90 turns right -- the frame of its inclination and azimuth errors, defined from the angles
    at any inclination (at vertical the high side points along ``azi``). The tool steers in
    :func:`toolface_frame`, which is that high side above :data:`MAGNETIC_TOOLFACE_BELOW` and
    north (magnetic toolface) below it; there the same direction has another toolface, about
    the gravity toolface plus the azimuth. Sent unconverted, a controller's "drop" (180) at
    2 deg of inclination and azimuth 160 would push the bit towards south, building the hole
    it meant to drop.

    Parameters
    ----------
    toolface : float
        Toolface from the high side of ``(inc, azi)`` [deg].
    inc, azi : float
        The hole's direction [deg].

    Returns
    -------
    float
        The toolface of the same steering direction in :func:`toolface_frame` [deg], in
        [0, 360); the same number at and above :data:`MAGNETIC_TOOLFACE_BELOW`.

    Examples
    --------
    Near vertical, heading east, the high side is east: a build is a magnetic toolface of 90.

    >>> round(high_side_to_tool(0.0, 1.0, 90.0), 1)
    90.0
    """
    if inc >= MAGNETIC_TOOLFACE_BELOW:
        return toolface % 360.0
    i, a, f = math.radians(inc), math.radians(azi), math.radians(toolface)
    si, ci, sa, ca = math.sin(i), math.cos(i), math.sin(a), math.cos(a)
    # the steering direction: cos(tf) high side + sin(tf) right, both from the angles
    cf, sf = math.cos(f), math.sin(f)
    v0, v1, v2 = cf * ci * ca - sf * sa, cf * ci * sa + sf * ca, -cf * si
    # toolface_frame of the direction t = (si ca, si sa, ci), its branch below
    # MAGNETIC_TOOLFACE_BELOW (north projected), in floats: the same operations in the same
    # order as the arrays' (the same bits, tested), at a tenth of the cost of numpy's calls
    # on three numbers -- the steering calls it every step of a near-vertical hole
    t0, t1, t2 = si * ca, si * sa, ci
    r0, r1, r2 = 1.0 - t0 * t0, 0.0 - t0 * t1, 0.0 - t0 * t2
    norm = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    r0, r1, r2 = r0 / norm, r1 / norm, r2 / norm
    q0, q1, q2 = t1 * r2 - t2 * r1, t2 * r0 - t0 * r2, t0 * r1 - t1 * r0  # right = t x ref
    return (
        math.degrees(math.atan2(v0 * q0 + v1 * q1 + v2 * q2, v0 * r0 + v1 * r1 + v2 * r2)) % 360.0
    )
