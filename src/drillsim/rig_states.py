"""What the rig was doing, read from its surface channels (rig-state detection).

Each sample of a drilling log is put in one :class:`ObservedState` from bit depth, hole depth,
hookload, top-drive speed, flow and the movement of the bit, by the rules below (thresholds in
:class:`RigStateThresholds`, the defaults written there). They are the rules of the rig-state
engines of the mud-logging and drilling-contractor industry (the IADC Drilling Manual's
operations codes, and the state tables of e.g. Cayeux et al., SPE 168018, 2014), in this order:

1. **in slips**: the hookload is below ``slips_hookload`` -- the string's weight is in the
   slips and the hook carries only the travelling equipment. By default it is found from the
   log: its 0.5th percentile hookload (the emptiest hook) plus ``slips_margin``.
2. **on bottom**: the bit is within ``on_bottom_distance`` of the hole's bottom, and the
   surface WOB is above ``wob_min`` or the hole got deeper since the previous sample (a
   depth-indexed drilling log, which has no bit depth, is on bottom throughout): **rotary
   drilling** when the top drive turns faster than ``rpm_min``, else **slide drilling**.
3. off bottom, the bit moving faster than ``speed_min`` (from the bit depth's rate of
   change): **tripping in** (down) or **tripping out** (up) -- with or without rotation and
   pumps (reaming and washing are tripping with them);
4. off bottom and still: **rotating off bottom** (top drive turning), **circulating** (pumps
   above ``flow_min``, no rotation), or **stationary**.

A sample without the channels a rule needs is ``UNKNOWN``.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from drillsim.interface import RigState

__all__ = [
    "SIMULATOR_STATES",
    "ObservedState",
    "RigStateThresholds",
    "classify_rig_states",
    "simulated_states",
]


class ObservedState(IntEnum):
    """A rig state as seen from the surface channels."""

    UNKNOWN = 0
    ROTARY_DRILLING = 1
    SLIDE_DRILLING = 2
    ROTATING_OFF_BOTTOM = 3
    CIRCULATING = 4
    TRIPPING_IN = 5
    TRIPPING_OUT = 6
    IN_SLIPS = 7
    STATIONARY = 8

    @property
    def label(self) -> str:
        """Lower-case name with spaces: ``"rotary drilling"``."""
        return self.name.lower().replace("_", " ")


@dataclass(frozen=True)
class RigStateThresholds:
    """The thresholds of :func:`classify_rig_states`.

    Attributes
    ----------
    on_bottom_distance : float
        Largest distance from the bit to the hole's bottom that is on bottom [m] (0.3 m: the
        resolution of a rig's depth tracking over a stand).
    wob_min : float
        Surface WOB above which a bit at the bottom is drilling [N] (5 kN: above the
        hookload sensor's noise).
    rpm_min : float
        Top-drive speed above which the string rotates [rev/min].
    flow_min : float
        Flow above which the pumps are on [m^3/s] (100 L/min).
    speed_min : float
        Bit speed above which the string moves [m/s] (1.2 m/min; drilling is faster only on
        bottom, where the rule does not apply).
    slips_hookload : float or None
        Hookload below which the string is in the slips [N]; found from the log if None.
    slips_margin : float
        Margin over the log's lowest hookload (its 0.5th percentile) for the default
        ``slips_hookload`` [N] (100 kN: less than any string's weight in a hole worth a rig).
    """

    on_bottom_distance: float = 0.3
    wob_min: float = 5.0e3
    rpm_min: float = 5.0
    flow_min: float = 100.0 / 60000.0
    speed_min: float = 0.02
    slips_hookload: float | None = None
    slips_margin: float = 1.0e5


def _channel(log, name):
    if hasattr(log, "values") and callable(log.values) and hasattr(log, "has"):
        return log.values(name) if log.has(name) else None
    for col in log.columns:
        if col.rsplit(" [", 1)[0] == name:
            return log[col].to_numpy(dtype=float)
    return None


def classify_rig_states(log, thresholds: RigStateThresholds | None = None) -> np.ndarray:
    """The :class:`ObservedState` code of each sample of a drilling log.

    Parameters
    ----------
    log : DrillingLog or pandas.DataFrame
        A log of :func:`drillsim.io.read_drilling_log`, or a run store's log
        (:meth:`drillsim.store.RunStore.log`): columns ``"<channel> [<unit>]"`` in SI,
        indexed by time [s] or depth [m].
    thresholds : RigStateThresholds, optional

    Returns
    -------
    numpy.ndarray of int
        One :class:`ObservedState` code per sample.

    Examples
    --------
    >>> import pandas as pd
    >>> log = pd.DataFrame({"bit_depth [m]": [1000.0, 1000.0, 998.0], "hole_depth [m]": 1000.0,
    ...     "hookload [N]": [9e5, 9e5, 1e6], "surface_rpm [rpm]": [120.0, 120.0, 0.0],
    ...     "flow_in [m3/s]": 0.04, "wob_surface [N]": [8e4, 8e4, 0.0]},
    ...     index=pd.Index([0.0, 10.0, 20.0], name="time [s]"))
    >>> [ObservedState(c).label for c in classify_rig_states(log)]
    ['rotary drilling', 'rotary drilling', 'tripping out']
    """
    th = thresholds or RigStateThresholds()
    data = log.data if hasattr(log, "data") and hasattr(log, "flags") else log
    n = len(data)
    index_name = str(data.index.name or "")
    position = data.index.to_numpy(dtype=float)
    time_indexed = index_name.startswith("time")
    bit = _channel(log, "bit_depth")
    hole = _channel(log, "hole_depth")
    hook = _channel(log, "hookload")
    rpm = _channel(log, "surface_rpm")
    flow = _channel(log, "flow_in")
    wob = _channel(log, "wob_surface")
    nan = np.full(n, np.nan)
    rpm = nan if rpm is None else rpm
    flow = nan if flow is None else flow
    rotating = rpm > th.rpm_min
    pumping = flow > th.flow_min
    out = np.full(n, int(ObservedState.UNKNOWN))
    if n == 0:
        return out

    if bit is None and not time_indexed:
        # a depth-indexed drilling log: every sample was taken making hole
        known = np.isfinite(rpm)
        out[known & rotating] = ObservedState.ROTARY_DRILLING
        out[known & ~rotating] = ObservedState.SLIDE_DRILLING
        return out
    if bit is None:
        return out

    if hole is None:
        # without the hole's depth the bit is never known to be on bottom (a trip log)
        distance = np.where(np.isfinite(bit), np.inf, np.nan)
        on_bottom = np.zeros(n, dtype=bool)
    else:
        distance = hole - bit
        deeper = np.zeros(n, dtype=bool)
        deeper[1:] = np.diff(hole) > 1e-4
        loaded = (wob > th.wob_min) if wob is not None else np.ones(n, dtype=bool)
        on_bottom = (distance <= th.on_bottom_distance) & (loaded | deeper)

    speed = np.zeros(n)
    if time_indexed and n > 1:
        # centred difference (one-sided at the ends); a repeated time stamp moves nothing
        lo = np.maximum(np.arange(n) - 1, 0)
        hi = np.minimum(np.arange(n) + 1, n - 1)
        dt = position[hi] - position[lo]
        ok = dt > 0
        speed[ok] = (bit[hi] - bit[lo])[ok] / dt[ok]
    moving = np.abs(speed) > th.speed_min

    slips = np.zeros(n, dtype=bool)
    if hook is not None and np.isfinite(hook).any():
        limit = th.slips_hookload
        if limit is None:
            limit = float(np.nanpercentile(hook, 0.5)) + th.slips_margin
        slips = hook < limit

    out[:] = ObservedState.STATIONARY
    out[~moving & pumping] = ObservedState.CIRCULATING
    out[~moving & rotating] = ObservedState.ROTATING_OFF_BOTTOM
    out[moving & (speed > 0)] = ObservedState.TRIPPING_IN
    out[moving & (speed < 0)] = ObservedState.TRIPPING_OUT
    out[on_bottom & rotating] = ObservedState.ROTARY_DRILLING
    out[on_bottom & ~rotating] = ObservedState.SLIDE_DRILLING
    out[slips & ~on_bottom] = ObservedState.IN_SLIPS
    out[~np.isfinite(bit) | np.isnan(distance)] = ObservedState.UNKNOWN
    return out


#: The observed state each of the simulator's rig states is (the test oracle of
#: :func:`classify_rig_states`): the simulator's states are the steps of its rig crew's
#: procedure, the observed ones what the channels show while it runs them.
SIMULATOR_STATES: dict[RigState, ObservedState] = {
    RigState.ROTATING: ObservedState.ROTARY_DRILLING,
    RigState.SLIDING: ObservedState.SLIDE_DRILLING,
    RigState.OFF_BOTTOM: ObservedState.TRIPPING_IN,  # going to bottom at the start
    RigState.CONNECTION_PICK_UP: ObservedState.CIRCULATING,  # pumps on, held off bottom
    RigState.CONNECTION_PUMPS_OFF: ObservedState.STATIONARY,
    RigState.CONNECTION_SLIPS: ObservedState.IN_SLIPS,
    RigState.CONNECTION_PUMPS_ON: ObservedState.CIRCULATING,
    RigState.SURVEY: ObservedState.CIRCULATING,  # pumps on, still, for the MWD
    RigState.CONNECTION_TO_BOTTOM: ObservedState.TRIPPING_IN,
    RigState.FINISHED: ObservedState.STATIONARY,
}


def simulated_states(codes) -> np.ndarray:
    """The simulator's rig-state channel as :class:`ObservedState` codes (by
    :data:`SIMULATOR_STATES`)."""
    table = {int(k): int(v) for k, v in SIMULATOR_STATES.items()}
    return np.array([table.get(int(c), 0) for c in np.asarray(codes)], dtype=int)
