"""The toolface reference frame: high side, or north near vertical (magnetic toolface)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MAGNETIC_TOOLFACE_BELOW", "toolface_frame"]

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
