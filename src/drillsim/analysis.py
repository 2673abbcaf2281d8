"""Engineering analyses of a scenario's well, as the engineering commands print them.

:func:`string_loads`: the loads along the string at a bit depth and mode -- effective tension,
torque and side force -- against the pipe's tensile and torsional yield divided by a design
factor (:mod:`drillsim.mechanics.strength`), the tool joints' make-up torque where the scenario
gives it, and the helical-buckling limit of each course; and the overpull margin at surface.

:func:`hole_cleaning`: each annulus section's mean velocity at a flow rate against the minimum
that lifts the cuttings at a ROP and the section's inclination
(:func:`drillsim.hydraulics.minimum_flow_rate`, Guo & Liu 2011 with Rubiandini's inclination
factor).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from drillsim._validate import as_scalar
from drillsim.mechanics import GRADES, StringModel, tensile_yield, torsional_yield
from drillsim.scenario import Scenario, Well, assemble, load_scenario

__all__ = ["StringLoads", "hole_cleaning", "string_loads"]


@dataclass(frozen=True)
class StringLoads:
    """Loads along the string and the margins (SI).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per course from surface to bit: ``md_top [m]``, ``md_bottom [m]``,
        ``component``, ``tension [N]`` (effective, at the course's top; negative =
        compression), ``torque [N.m]``, ``side_force [N/m]``, ``tensile_limit [N]``,
        ``torque_limit [N.m]``, ``helical_limit [N]`` (compression the course takes before
        helical buckling; inf for a full-gauge course, the bit or a stabiliser, which touches
        the wall all round and cannot buckle), ``tension_use [-]`` and ``torque_use [-]``
        (load over limit).
    mode : str
    bit_depth : float
        [m].
    design_factor : float
        [-].
    hookload : float
        In the mode [N].
    pickup_hookload : float
        Picking up from the same depth [N].
    overpull_margin : float
        The surface pipe's tensile limit less the pick-up hookload [N]: what can be pulled on
        a stuck string before the top of it yields (negative: already over).
    """

    table: pd.DataFrame
    mode: str
    bit_depth: float
    design_factor: float
    hookload: float
    pickup_hookload: float
    overpull_margin: float


def _component_limits(sc: Scenario, well: Well, distance_from_bit, design_factor: float):
    """Name, tensile and torsional limit of the component at each distance from the bit."""
    comps = sc.drill_string.components  # the specs of the well's components, in order
    idx = np.minimum(
        np.searchsorted(well.string.boundaries, distance_from_bit, side="left"), len(comps) - 1
    )
    names, tens, tors = [], [], []
    for c in comps:
        ym = GRADES[c.grade] if c.grade is not None else c.yield_strength
        names.append(c.name or c.kind)
        if ym is None:
            tens.append(np.inf)
            tors.append(np.inf)
            continue
        tens.append(tensile_yield(c.od, c.id, ym) / design_factor)
        q = torsional_yield(c.od, c.id, ym) / design_factor
        if c.tool_joint_makeup_torque is not None:
            q = min(q, c.tool_joint_makeup_torque)  # a joint is not turned past its make-up
        tors.append(q)
    return [names[i] for i in idx], np.array(tens)[idx], np.array(tors)[idx]


def string_loads(
    scenario,
    bit_depth: float | None = None,
    mode: str = "drilling",
    wob: float = 0.0,
    tob: float = 0.0,
    design_factor: float = 1.0,
    well: Well | None = None,
) -> StringLoads:
    """The loads along the string of a scenario's well, against its limits.

    Parameters
    ----------
    scenario : Scenario or str
        A built-in name, a file or a validated scenario.
    bit_depth : float, optional
        [m]; the planned TD if None.
    mode : str
        One of :data:`drillsim.mechanics.MODES` (``"pickup"``, ``"slackoff"``, ``"rotating"``,
        ``"drilling"``, ``"sliding"``).
    wob, tob : float
        Weight [N], in [0, 2e6] (the setpoints' range), and torque [N.m], in [0, 2e5], on bit,
        in the on-bottom modes (ignored off bottom). A WOB more than the string's weight gives
        at the depth makes the hookload negative (:attr:`StringLoads.hookload`): the hook
        would have to push.
    design_factor : float
        The yield is divided by it [-], >= 1 (1.3 for tension is common practice).
    well : Well, optional
        The scenario's well objects, when already built.

    Examples
    --------
    The built-in well picking up from TD, its S-135 pipe at a design factor of 1.3:

    >>> loads = string_loads("default", mode="pickup", design_factor=1.3)
    >>> round(loads.overpull_margin / 1e3), bool(loads.table["tension_use [-]"].max() < 1)
    (1269, True)
    """
    sc = load_scenario(scenario)
    if not design_factor >= 1.0:
        raise ValueError(f"design_factor must be >= 1, got {design_factor!r}")
    wob = as_scalar("wob", wob, lo=0.0, hi=2e6, unit="N")
    # twice the largest top drives' continuous torque (about 100 kN.m, 75 kft.lbf)
    tob = as_scalar("tob", tob, lo=0.0, hi=2e5, unit="N.m")
    w = assemble(sc) if well is None else well
    depth = w.plan.total_depth if bit_depth is None else float(bit_depth)
    if not 0.0 < depth <= w.plan.total_depth + 1e-6:
        raise ValueError(
            f"bit_depth must be in (0, {w.plan.total_depth:.1f}] m (the planned TD), got {depth!r}"
        )
    if mode not in ("drilling", "sliding"):
        wob, tob = 0.0, 0.0  # off bottom: nothing on the bit
    model = StringModel(w.plan.survey, w.string, w.wellbore, w.mud_density)
    g = model.geometry(depth)
    res = model.loads(depth, mode, wob, tob, geometry=g)
    pick = model.loads(depth, "pickup", geometry=g)
    buck = model.buckling(depth, mode if mode in ("drilling", "sliding") else "drilling", wob, tob)
    top, bottom = g.md[:-1], g.md[1:]
    mid_from_bit = depth - 0.5 * (top + bottom)
    names, t_lim, q_lim = _component_limits(sc, w, mid_from_bit, design_factor)
    tension = res.tension[:-1]
    torque = res.torque[:-1]
    side = res.normal_force / np.maximum(bottom - top, 1e-9)
    table = pd.DataFrame(
        {
            "md_top [m]": top,
            "md_bottom [m]": bottom,
            "component": names,
            "tension [N]": tension,
            "torque [N.m]": torque,
            "side_force [N/m]": side,
            "tensile_limit [N]": t_lim,
            "torque_limit [N.m]": q_lim,
            "helical_limit [N]": buck.helical_limit,
            "tension_use [-]": np.abs(tension) / t_lim,
            "torque_use [-]": np.abs(torque) / q_lim,
        }
    )
    return StringLoads(
        table,
        mode,
        depth,
        float(design_factor),
        float(res.hookload),
        float(pick.hookload),
        float(t_lim[0] - pick.hookload),
    )


def hole_cleaning(
    scenario,
    rop: float,
    flow_rate: float | None = None,
    rpm: float | None = None,
    bit_depth: float | None = None,
    *,
    cuttings_concentration: float = 0.05,
    sphericity: float = 0.8,
    well: Well | None = None,
) -> pd.DataFrame:
    """Annular velocity against the minimum that cleans the hole, section by section.

    Parameters
    ----------
    scenario : Scenario or str
        A built-in name, a file or a validated scenario.
    rop : float
        [m/s], in (0, 0.1].
    flow_rate : float, optional
        [m^3/s]; the roadmap's at the bit depth if None.
    rpm : float, optional
        String rotary speed [rev/min], in (0, 1000]; the roadmap's at the bit depth if None. It
        sizes the cuttings (``60 ROP / RPM`` [m]) and enters the inclination factor.
    bit_depth : float, optional
        [m]; the planned TD if None.
    cuttings_concentration : float
        Largest cuttings volume fraction allowed in the annulus [-].
    sphericity : float
        Cuttings sphericity [-].
    well : Well, optional
        The scenario's well objects, when already built.

    Returns
    -------
    pandas.DataFrame
        One row per annulus section with pipe in it, surface down: ``md_top [m]``,
        ``md_bottom [m]``, ``hole_diameter [m]``, ``pipe_od [m]``, ``inclination [deg]`` (the
        steepest in the section), ``annular_velocity [m/s]``, ``minimum_velocity [m/s]``,
        ``minimum_flow_rate [m^3/s]``, ``slip_velocity [m/s]``, ``cleans`` (the flow is at
        least the minimum).

    Examples
    --------
    >>> t = hole_cleaning("default", rop=30 / 3600)
    >>> bool(t["cleans"].all()), round(t["minimum_flow_rate [m^3/s]"].max() * 60e3)
    (True, 398)
    """
    from drillsim.hydraulics import CirculatingSystem, minimum_flow_rate, total_flow_area

    sc = load_scenario(scenario)
    w = assemble(sc) if well is None else well
    depth = w.plan.total_depth if bit_depth is None else float(bit_depth)
    if not 0.0 < depth <= w.plan.total_depth + 1e-6:
        raise ValueError(
            f"bit_depth must be in (0, {w.plan.total_depth:.1f}] m (the planned TD), got {depth!r}"
        )
    step = sc.roadmap_at(depth)
    q = float(step.flow_rate if flow_rate is None else flow_rate)
    n = float(step.rpm if rpm is None else rpm)
    as_scalar("flow_rate", q, lo=0.0, lo_open=True, hi=1.0, unit="m^3/s")  # the setpoints'
    if not 0.0 < n <= 1000.0:
        raise ValueError(
            f"rpm must be in (0, 1000] rev/min, got {n!r}: the cuttings are sized by the bit's "
            "depth of cut per revolution (60 ROP / RPM)"
        )
    system = CirculatingSystem(
        w.plan.survey,
        w.string,
        w.wellbore,
        depth,
        w.mud_density,
        w.bingham,
        total_flow_area(w.nozzle_diameters),
        drive_pressure_drop=w.drive_pressure_drop,
    )
    survey = w.plan.survey
    rows = []
    for i in range(len(system.length)):
        if system.length[i] <= 0:
            continue
        top, bottom = float(system.md_top[i]), float(system.md_bottom[i])
        inside = (survey.md > top) & (survey.md < bottom)
        ends = survey.interpolate(np.clip([top, bottom], survey.md[0], survey.md[-1])).inc
        inc = float(max(np.max(ends), np.max(survey.inc[inside], initial=0.0)))
        dh, dp = float(system.hole[i]), float(system.pipe_od[i])
        need = minimum_flow_rate(
            dh,
            dp,
            rop,
            w.mud_density,
            w.bingham.plastic_viscosity,
            w.bingham.yield_point,
            rpm=n,
            bit_diameter=w.bit_diameter,
            cuttings_density=w.cuttings_density,
            sphericity=sphericity,
            cuttings_concentration=cuttings_concentration,
            inclination=inc,
        )
        v = q / (np.pi / 4.0 * (dh * dh - dp * dp))
        rows.append(
            {
                "md_top [m]": top,
                "md_bottom [m]": bottom,
                "hole_diameter [m]": dh,
                "pipe_od [m]": dp,
                "inclination [deg]": inc,
                "annular_velocity [m/s]": v,
                "minimum_velocity [m/s]": need.velocity,
                "minimum_flow_rate [m^3/s]": need.flow_rate,
                "slip_velocity [m/s]": need.slip_velocity,
                "cleans": bool(q >= need.flow_rate),
            }
        )
    return pd.DataFrame(rows)


def drill_off(
    scenario,
    md: float,
    rpm: float,
    wobs,
    flow_rate: float | None = None,
    *,
    dwell: float = 90.0,
    settle: float = 45.0,
    well: Well | None = None,
) -> pd.DataFrame:
    """A simulated drill-off test: the simulator at ``md``, constant RPM, the WOB stepped up.

    The bit is put on bottom of a hole drilled along the plan to ``md``
    (:meth:`drillsim.engine.Simulator.place`) and the simulator is stepped with the rig's own
    WOB control at each WOB of ``wobs`` for ``dwell`` seconds; the readings of the last
    ``dwell - settle`` seconds of each step are averaged. The roadmap's ROP limit is lifted:
    a drill-off test reads what the bit does. Past the founder point the ROP stops following
    the WOB and the MSE rises (:mod:`drillsim.bit.dysfunction`).

    Parameters
    ----------
    scenario : Scenario or str
    md : float
        [m], below the casing shoe.
    rpm : float
        [rev/min], > 0.
    wobs : array_like
        WOB steps [N], > 0, increasing.
    flow_rate : float, optional
        [m^3/s]; the roadmap's at ``md`` if None.
    dwell, settle : float
        Time at each WOB and the part of it left to settle [s].
    well : Well, optional

    Returns
    -------
    pandas.DataFrame
        One row per WOB step: ``wob [N]`` (true, averaged), ``rop [m/s]``, ``tob [N.m]``,
        ``mse [Pa]`` (Teale's, from the true WOB, bit speed, TOB and ROP), ``doc [m]`` (depth
        of cut per revolution), ``sss [-]``, ``formation``.
    """
    from drillsim.engine import Simulator
    from drillsim.indicators import mse_unchecked
    from drillsim.interface import Setpoints

    sc = load_scenario(scenario)
    road = [r.model_copy(update={"rop_max": None}) for r in sc.roadmap]
    sc = sc.model_copy(update={"roadmap": road})
    w = assemble(sc) if well is None else well
    n = float(rpm)
    if not 0.0 < n <= 1000.0:
        raise ValueError(f"rpm must be in (0, 1000] rev/min, got {rpm!r}")
    steps = np.asarray(wobs, dtype=float)
    if steps.ndim != 1 or steps.size < 2 or np.any(~np.isfinite(steps)) or np.any(steps <= 0):
        raise ValueError(f"wobs must be two or more finite WOBs > 0 N, got {wobs!r}")
    if not settle < dwell:
        raise ValueError(f"settle ({settle} s) must be shorter than dwell ({dwell} s)")
    sim = Simulator(sc, well=w)
    sim.place(md)
    q = sc.roadmap_at(md).flow_rate if flow_rate is None else float(flow_rate)
    rows = []
    for target in steps:
        sp = Setpoints(wob=float(target), rpm=n, flow_rate=q, rop_max=1.0, on_bottom=True)
        acc = []
        t0 = sim.t
        while sim.t - t0 < dwell and not sim.done:
            sim.step(sp)
            if sim.t - t0 > settle:
                tr = sim.truth
                acc.append((tr["wob"], sim.rop, sim.tob, sim.sss))
        a = np.array(acc)
        wob, rop, tob, sss = a.mean(axis=0)
        rows.append(
            {
                "wob [N]": wob,
                "rop [m/s]": rop,
                "tob [N.m]": tob,
                "mse [Pa]": mse_unchecked(wob, n, tob, rop, w.bit_diameter) if rop > 0 else np.inf,
                "doc [m]": rop * 60.0 / n,
                "sss [-]": sss,
                "formation": sim.formation.name,
            }
        )
    return pd.DataFrame(rows)


def formation_intervals(scenario, well: Well | None = None) -> list[tuple[str, float, float]]:
    """The formations the planned well drills below its casing shoe: ``(name, md_top [m],
    md_bottom [m])`` along the plan, top down."""
    sc = load_scenario(scenario)
    w = assemble(sc) if well is None else well
    sv = w.plan.survey
    md = np.linspace(w.start_md, w.plan.total_depth, 2000)
    tvd = sv.interpolate(md).tvd
    names = [w.formation_at(t).name for t in tvd]
    out, start = [], 0
    for i in range(1, len(md) + 1):
        if i == len(md) or names[i] != names[start]:
            out.append((names[start], float(md[start]), float(md[i - 1])))
            start = i
    return out


def founder_wob(table: pd.DataFrame, rise: float = 0.1) -> float:
    """The founder point of a drill-off table (:func:`drill_off`): the highest WOB step whose
    MSE is within ``rise`` of the lowest MSE of the test [N] -- past it more WOB costs more
    energy per volume of rock (Dupriest & Koederitz 2005). ``inf`` if MSE never rises."""
    mse = table["mse [Pa]"].to_numpy()
    wob = table["wob [N]"].to_numpy()
    floor = float(np.min(mse))
    low = int(np.argmin(mse))
    over = np.flatnonzero((mse > (1.0 + rise) * floor) & (np.arange(len(mse)) > low))
    return float(wob[over[0] - 1]) if over.size else float("inf")


def operating_map(
    scenario,
    md: float,
    wobs=None,
    rpms=None,
    flow_rate: float | None = None,
    *,
    well: Well | None = None,
) -> pd.DataFrame:
    """The bit's steady ROP and MSE over a WOB x RPM grid at a depth: the offline map an
    optimiser searches (:meth:`drillsim.engine.Simulator.bit_response`).

    Parameters
    ----------
    scenario : Scenario or str
    md : float
        [m], below the casing shoe.
    wobs, rpms : array_like, optional
        The grid [N], [rev/min]; default 25 steps over the roadmap's window at ``md``
        (``wob_min``-``wob_max``, ``rpm_min``-``rpm_max``), the WOB capped at the
        helical-buckling WOB of the planned hole.
    flow_rate : float, optional
        [m^3/s]; the roadmap's at ``md`` if None.
    well : Well, optional

    Returns
    -------
    pandas.DataFrame
        One row per grid point: ``wob [N]``, ``rpm [rev/min]``, ``rop [m/s]``, ``mse [Pa]``,
        ``sss [-]``, ``whirl [-]``.
    """
    from drillsim.engine import Simulator

    sc = load_scenario(scenario)
    w = assemble(sc) if well is None else well
    sim = Simulator(sc, well=w)
    sim.place(md)
    road = sc.roadmap_at(md)
    if wobs is None:
        hi = min(road.wob_max or 2.0 * road.wob, sim.max_wob)
        wobs = np.linspace(road.wob_min or 0.25 * road.wob, hi, 25)
    if rpms is None:
        rpms = np.linspace(road.rpm_min or 0.5 * road.rpm, road.rpm_max or 1.5 * road.rpm, 25)
    rows = []
    for wob in np.asarray(wobs, dtype=float):
        for n in np.asarray(rpms, dtype=float):
            r = sim.bit_response(float(wob), float(n), flow_rate)
            rows.append(
                {
                    "wob [N]": float(wob),
                    "rpm [rev/min]": float(n),
                    "rop [m/s]": r["rop"],
                    "mse [Pa]": r["mse"],
                    "sss [-]": r["sss"],
                    "whirl [-]": r["whirl"],
                }
            )
    return pd.DataFrame(rows)
