"""Attitude controllers for steering (seed 8): steering areas, and PI with feedback linearisation.

Both turn an attitude error -- the wanted inclination and azimuth against the measured ones --
into the two commands a steerable tool takes: a toolface and a steering ratio.

The PI controller works on the virtual controls of the seed's transformation::

    U_DLS = K_DLS sqrt(U_inc^2 + U_azi^2),   TF = atan2(U_azi, U_inc)

which turns the tool kinematics into two decoupled integrators,
``dInc/ds = K_DLS U_inc`` and ``sin(Inc) dAz/ds = K_DLS U_azi`` (per drilled length). Each axis
is a PI loop on the attitude error -- the angle from the hole's direction to the wanted one,
split along the high side and to its right (``dInc`` and ``sin(Inc) dAz`` for small errors away
from vertical, and the turn the hole needs at any inclination). Their toolface is measured from
the high side of the measured ``(inc, azi)``; the tool's own frame is magnetic near vertical
(:func:`drillsim.directional.toolface.high_side_to_tool` converts).

:func:`loop_margins` gives the gain and phase margins of one axis with the toolface lag, the
actuation delay (half a drilling cycle, first-order Pade) and the measurement delay
``D / ROP`` (the sensor behind the bit, first-order Pade) -- the unmodelled dynamics the seed
asks the design to include.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["PIAttitudeController", "SteeringAreas", "loop_margins"]


def _errors(inc, azi, inc_target, azi_target):
    """The attitude error in the hole's high-side frame: (along the high side, to the right)
    [deg], the angle between the two directions split along the great circle that joins them.

    For small errors away from vertical it is ``(dInc, sin(Inc) dAz)``, the seed's
    linearisation. Near vertical it stays the turn the hole needs, where ``sin(Inc) dAz`` does
    not: to a vertical target (whose azimuth means nothing) from 0.7 deg at azimuth 167 that
    form asked for a turn of up to 1.2 deg beside the 0.7 deg drop, and steered the hole away
    from vertical. The high side ``(cos I cos A, cos I sin A, -sin I)`` and the right
    ``(-sin A, cos A, 0)`` are taken from the angles, defined at any inclination.
    """
    i, a = math.radians(inc), math.radians(azi)
    it, at = math.radians(inc_target), math.radians(azi_target)
    si, ci, sa, ca = math.sin(i), math.cos(i), math.sin(a), math.cos(a)
    sit, cit = math.sin(it), math.cos(it)
    tx, ty = sit * math.cos(at), sit * math.sin(at)
    along_t = si * (ca * tx + sa * ty) + ci * cit  # cos of the angle between them
    high = ci * (ca * tx + sa * ty) - si * cit
    right = ca * ty - sa * tx
    s = math.hypot(high, right)  # sin of the angle between them
    if s == 0.0:
        return (0.0, 0.0) if along_t > 0.0 else (180.0, 0.0)
    angle = math.degrees(math.atan2(s, along_t))
    return angle * high / s, angle * right / s


@dataclass(frozen=True)
class SteeringAreas:
    """The seed's steering areas: nested ellipses in the (azimuth, inclination) error plane.

    Inside the inner ellipse the tool holds (steering ratio 0); outside the outer it steers at
    full capacity (1); between them the ratio grows linearly with the elliptical radius. The
    toolface points along the error vector, ``TF = atan2(dAz, dInc)``.

    Attributes
    ----------
    inner_inc, inner_azi : float
        Semi-axes of the inner ellipse [deg] (inclination error, turn angle ``sin(Inc) dAz``).
    outer_inc, outer_azi : float
        Semi-axes of the outer ellipse [deg], larger than the inner.
    """

    inner_inc: float = 0.1
    inner_azi: float = 0.1
    outer_inc: float = 1.5
    outer_azi: float = 1.5

    def __post_init__(self):
        if not (0 < self.inner_inc < self.outer_inc and 0 < self.inner_azi < self.outer_azi):
            raise ValueError("steering areas need 0 < inner < outer semi-axes [deg]")

    def command(self, inc, azi, inc_target, azi_target) -> tuple[float, float]:
        """(toolface from the high side [deg], steering ratio [-]) for the attitude error."""
        d_inc, d_turn = _errors(inc, azi, inc_target, azi_target)
        rho_in = math.hypot(d_inc / self.inner_inc, d_turn / self.inner_azi)
        if rho_in <= 1.0:
            return 0.0, 0.0
        ang = math.atan2(d_turn, d_inc)
        # the elliptical radii of both ellipses along the error's direction
        r_in = 1.0 / math.hypot(math.cos(ang) / self.inner_inc, math.sin(ang) / self.inner_azi)
        r_out = 1.0 / math.hypot(math.cos(ang) / self.outer_inc, math.sin(ang) / self.outer_azi)
        mag = math.hypot(d_inc, d_turn)
        sr = min(1.0, max(0.0, (mag - r_in) / (r_out - r_in)))
        return math.degrees(ang) % 360.0, sr


class PIAttitudeController:
    """PI control of inclination and azimuth with the seed's feedback linearisation.

    Parameters
    ----------
    kp : float
        Proportional gain [deg/30 m of curvature per deg of attitude error].
    ki : float
        Integral gain [deg/30 m per (deg . m)] -- integrated over drilled length, so the loop
        behaves the same at any ROP.
    dls_max : float
        The tool's curvature capacity ``K_DLS`` [deg/30 m].
    """

    def __init__(self, kp: float, ki: float, dls_max: float):
        if kp <= 0 or ki < 0 or dls_max <= 0:
            raise ValueError("kp and dls_max must be > 0 and ki >= 0")
        self.kp, self.ki, self.dls_max = float(kp), float(ki), float(dls_max)
        self.reset()

    def reset(self):
        self.i_inc = 0.0
        self.i_azi = 0.0

    def command(self, inc, azi, inc_target, azi_target, ds) -> tuple[float, float]:
        """(toolface from the high side [deg], steering ratio [-]) after drilling ``ds`` [m]
        since the last call."""
        e_inc, e_azi = _errors(inc, azi, inc_target, azi_target)
        u_inc = self.kp * e_inc + self.ki * self.i_inc
        u_azi = self.kp * e_azi + self.ki * self.i_azi
        u = math.hypot(u_inc, u_azi)  # wanted curvature [deg/30 m]
        sr = u / self.dls_max
        if sr < 1.0:  # anti-windup: integrate only while the tool is not saturated
            self.i_inc += e_inc * ds
            self.i_azi += e_azi * ds
        tf = math.degrees(math.atan2(u_azi, u_inc)) % 360.0 if u > 0 else 0.0
        return tf, min(sr, 1.0)


def loop_margins(kp, ki, rop, toolface_lag, drill_cycle, sensor_offset):
    """Gain and phase margins of one attitude axis with the tool's lags and delays.

    Open loop, per drilled length turned into time at the ROP: the PI controller
    ``C(s) = kp + ki ROP / s`` [deg/30 m per deg], the tool as an integrator
    ``G(s) = ROP / (30 s)`` [deg per deg/30 m], the toolface lag ``1 / (1 + lambda s)``, the
    actuation delay of half a drilling cycle and the measurement delay ``D / ROP``, each a
    first-order Pade approximant (python-control).

    Parameters
    ----------
    kp, ki : float
        As in :class:`PIAttitudeController`.
    rop : float
        [m/s], > 0.
    toolface_lag : float
        [s].
    drill_cycle : float
        Duration of one drilling cycle [s].
    sensor_offset : float
        Distance from the bit to the attitude sensor [m].

    Returns
    -------
    dict
        ``gain_margin`` [-] (inf if the phase never crosses -180 deg), ``phase_margin`` [deg],
        ``crossover`` [rad/s], ``delay`` [s] (total of the two delays).
    """
    import control as ct

    s = ct.tf("s")
    c = kp + ki * rop / s
    g = rop / 30.0 / s
    lag = 1.0 / (1.0 + toolface_lag * s)
    tau1 = 0.5 * drill_cycle
    tau2 = sensor_offset / rop
    h1 = ct.tf(*ct.pade(tau1, 1))
    h2 = ct.tf(*ct.pade(tau2, 1))
    gm, pm, _, wc = ct.margin(c * g * lag * h1 * h2)
    return {
        "gain_margin": float(gm),
        "phase_margin": float(pm),
        "crossover": float(wc),
        "delay": tau1 + tau2,
    }
