import dataclasses
import math

import numpy as np
import pytest

from drillsim.hydraulics import (
    BinghamPlastic,
    CirculatingSystem,
    SurfaceEquipment,
    bingham_annulus_pressure_loss,
    bingham_pipe_pressure_loss,
    bit_nozzle_pressure_drop,
    cuttings_concentration,
    cuttings_hydrostatic,
    total_flow_area,
)
from drillsim.hydraulics.circulation import CirculationResult, circulation_kernel
from drillsim.units import from_si
from drillsim.units import parse_quantity as q
from drillsim.wells import default_well


def test_nozzle_drop_matches_field_formula():
    # Bourgoyne eq. 4.88: dP [psi] = 8.311e-5 rho [ppg] Q^2 [gpm] / (C_d^2 TFA^2 [in^2]);
    # the common "/ 12,032" form is this with C_d = 1
    tfa_in2 = 3 * math.pi / 4 * (12 / 32) ** 2
    field = 8.311e-5 * 11.0 * 500.0**2 / (0.95**2 * tfa_in2**2)
    dp = bit_nozzle_pressure_drop(
        q("500 gpm", "flow_rate"),
        q("11 ppg", "density"),
        total_flow_area([q("12/32 in", "diameter")] * 3),
    )
    # 8.311e-5 is printed to four figures: 1e-3 relative
    assert from_si(dp, "pressure", "psi") == pytest.approx(field, rel=1e-3)


def test_cuttings_load():
    assert cuttings_concentration(0.0, 0.2159, 0.04) == 0.0
    phi = cuttings_concentration(30 / 3600, 0.2159, 0.04)
    made = 30 / 3600 * math.pi / 4 * 0.2159**2
    assert phi == pytest.approx(made / (made + 0.04))
    assert cuttings_hydrostatic(0.0, 2600.0, 1200.0, 2000.0) == 0.0
    assert cuttings_hydrostatic(0.01, 2600.0, 1200.0, 2000.0) == pytest.approx(
        0.01 * 1400 * 9.80665 * 2000
    )


def system():
    w = default_well()
    return w, CirculatingSystem(
        w.plan.survey,
        w.string,
        w.wellbore,
        w.plan.total_depth,
        w.mud_density,
        w.bingham,
        total_flow_area(w.nozzle_diameters),
        drive_pressure_drop=w.drive_pressure_drop,
    )


def test_breakdown_sums_and_sections_agree_with_pure_functions():
    w, s = system()
    r = s.solve(w.flow_rate, rop=20 / 3600)
    br = r.breakdown()
    parts = sum(v for k, v in br.items() if k != "standpipe pressure")
    assert br["standpipe pressure"] == pytest.approx(parts)
    rh = w.bingham
    for i in np.flatnonzero(s.length > 0):
        rough = 3e-4 if w.wellbore.cased_at([0.5 * (s.md_top[i] + s.md_bottom[i])])[0] else 3e-3
        # the compiled kernel against the documented numpy functions: rounding only
        assert r.annulus_loss[i] == pytest.approx(
            bingham_annulus_pressure_loss(
                w.flow_rate,
                s.hole[i],
                s.pipe_od[i],
                s.length[i],
                w.mud_density,
                rh.plastic_viscosity,
                rh.yield_point,
                rough,
            ),
            rel=1e-10,
        )
        assert r.pipe_loss[i] == pytest.approx(
            bingham_pipe_pressure_loss(
                w.flow_rate,
                s.pipe_id[i],
                s.length[i],
                w.mud_density,
                rh.plastic_viscosity,
                rh.yield_point,
            ),
            rel=1e-10,
        )


def test_kernel_agrees_with_its_python_source():
    _, s = system()
    args = (
        0.035,
        s.mud_density,
        s.rheology.plastic_viscosity,
        s.rheology.yield_point,
        s.length,
        s.pipe_id,
        s.pipe_od,
        s.hole,
        s.roughness,
        s.tj_od,
        s.tj_id,
        s.joint_length,
    )
    np.testing.assert_allclose(
        circulation_kernel(*args), circulation_kernel.py_func(*args), rtol=1e-12
    )


def test_static_ecd_is_mud_weight_and_circulating_ecd_is_higher():
    w, s = system()
    still = s.solve(0.0)
    np.testing.assert_allclose(
        still.ecd([500.0, 2000.0, w.plan.total_depth]), w.mud_density, rtol=1e-12
    )
    moving = s.solve(w.flow_rate, rop=20 / 3600)
    ecd = moving.ecd([500.0, 2000.0, w.plan.total_depth])
    assert np.all(ecd > w.mud_density)
    # annular friction accumulates with depth faster than TVD in this well: ECD grows
    assert ecd[-1] > ecd[0]
    # ECD at TD = (rho g TVD + all annular friction + cuttings) / (g TVD)
    tvd = s.tvd_edges[-1]
    total = (
        w.mud_density * 9.80665 * tvd + moving.annulus + moving.tool_joints_out + moving.cuttings
    )
    assert ecd[-1] == pytest.approx(total / (9.80665 * tvd), rel=1e-9)


def test_spp_rises_with_flow():
    _w, s = system()
    spp = [s.solve(f).standpipe_pressure for f in np.linspace(0.005, 0.05, 10)]
    assert np.all(np.diff(spp) > 0)


def test_surface_equipment():
    se = SurfaceEquipment(1e5, 0.0, 0.0, 0.0)
    assert se.pressure_loss(0.04, 1200.0) == pytest.approx(1e5 * 1200 * 0.04**2)


def test_bad_system():
    w = default_well()
    with pytest.raises(ValueError, match="flow_rate"):
        system()[1].solve(-0.01)
    # 0.5 L/min against 20 m/h of 8 1/2 in hole (12 L/min of cuttings): the cuttings would
    # fill 96 % of the annulus, more than a packed bed's 60 %; the error says so in the
    # flow's and the ROP's terms, not as an out-of-range concentration
    with pytest.raises(ValueError, match=r"0\.5 L/min cannot carry the cuttings.*96%"):
        system()[1].solve(0.5 / 6e4, rop=20.0 / 3600.0)
    with pytest.raises(ValueError, match="nozzle_area"):
        CirculatingSystem(
            w.plan.survey, w.string, w.wellbore, 2000.0, 1200.0, BinghamPlastic(0.02, 7.0), 0.0
        )
    with pytest.raises(ValueError, match="nozzle_diameters"):
        total_flow_area([0.0])


def test_the_pumps_quick_standpipe_pressure_is_the_solved_one():
    # the pumps' flow search asks only for the standpipe pressure: the same sum, bit for bit
    from drillsim.scenario import assemble

    w = assemble("short")
    system = CirculatingSystem(
        w.plan.survey,
        w.string,
        w.wellbore,
        w.plan.total_depth,
        w.mud_density,
        w.bingham,
        w.nozzle_area,
        drive_pressure_drop=w.drive_pressure_drop,
    )
    for flow, rop in [(0.03, 0.0), (0.036, 0.01), (0.05, 0.02), (0.0, 0.0)]:
        solved = system.solve(flow, rop=rop).standpipe_pressure
        assert system.standpipe_pressure(flow, rop=rop) == solved


@pytest.mark.parametrize("drive", ["constant", "callable"])
def test_the_search_standpipe_pressure_is_the_solved_one_at_any_rate(rng, drive):
    # a constant drive drop takes the compiled standpipe_kernel, a drop that follows the flow
    # (a motor's) the kept sums: both are the solution's sum to the last bit, at rates and
    # ROPs spread over the pumps' range, the request's rate solved before or not
    w, s = system()
    if drive == "callable":
        s.drive_pressure_drop = lambda flow: 2.0e6 * (flow / 0.04) ** 2
    else:
        s.drive_pressure_drop = 1.7e6
    flows = np.concatenate([[0.0, 1e-9, w.flow_rate], rng.uniform(0.0, 0.08, 200)])
    for flow in flows:
        for rop in (0.0, 1e-4, 0.01, 0.05):
            solved = s.solve(float(flow), rop=rop, check=False).standpipe_pressure
            assert s.standpipe_pressure(float(flow), rop=rop) == solved, (flow, rop)
    if drive == "constant":  # the compiled kernel is its plain Python
        from drillsim.hydraulics.circulation import standpipe_kernel

        rh = s.rheology
        sections = np.vstack(
            [s.length, s.pipe_id, s.pipe_od, s.hole, s.roughness, s.tj_od, s.tj_id, s.joint_length]
        )
        args = (0.031, 0.004, s.mud_density, rh.plastic_viscosity, rh.yield_point, sections)
        args += (s.surface.coefficient, s.nozzle_area, 1.7e6, s.hole[-1], s.tvd_edges[-1])
        assert standpipe_kernel(*args, 2600.0, 1.0) == standpipe_kernel.py_func(*args, 2600.0, 1.0)
        assert standpipe_kernel(*args, 2600.0, 1.0) == s.standpipe_pressure(0.031, rop=0.004)
    # a drive changed after the first call is the one the next call sums
    s.drive_pressure_drop = 0.5e6
    solved = s.solve(0.03, rop=0.01, check=False).standpipe_pressure
    assert s.standpipe_pressure(0.03, rop=0.01) == solved


def test_the_compiled_flow_search_is_the_pumps_own_to_the_bit(rng):
    # pumps limited by pressure or by power, the search started below, above or at the
    # answer, far from it or near: the system's compiled search gives the flow the pumps'
    # reference search gives on its standpipe pressure, to the last bit
    from drillsim.equipment import MudPumps
    from drillsim.hydraulics.circulation import flow_search_kernel

    _, s = system()
    s.drive_pressure_drop = 1.7e6
    at = s.standpipe_pressure(0.03, rop=0.01)
    cases = 0
    for _ in range(150):
        rop = float(rng.choice([0.0, 1e-3, 0.01]))
        p_max = at * float(rng.uniform(0.5, 1.3))
        w_max = p_max * 0.03 * float(rng.uniform(0.6, 2.0))
        pumps = MudPumps(max_pressure=p_max, max_flow=0.06, max_power=w_max)
        req = float(rng.uniform(0.02, 0.06))
        near = float(rng.choice([rng.uniform(0.001, req), req * (1 - 1e-5)]))

        def pressure(x, rop=rop):
            return s.standpipe_pressure(x, rop=rop)

        reference = pumps.limit_flow(req, pressure, near=near)
        compiled = pumps.limit_flow(req, pressure, near=near, search=s.flow_search(rop))
        assert compiled == reference, (req, near, p_max, w_max, rop)
        cases += reference[1]
    assert cases > 50  # most cases clip the request: the searches ran
    # the compiled search is its plain Python, and gives up as a budget of one tells it to
    rh = s.rheology
    sections = np.vstack(
        [s.length, s.pipe_id, s.pipe_od, s.hole, s.roughness, s.tj_od, s.tj_id, s.joint_length]
    )
    consts = (s.mud_density, rh.plastic_viscosity, rh.yield_point, sections)
    consts += (s.surface.coefficient, s.nozzle_area, 1.7e6, s.hole[-1], s.tvd_edges[-1], 2600.0)
    args = (0.01, 0.05, 0.05 * 2.0**-30, 60, at, at * 0.04, 0.01, (*consts, 1.0))
    assert flow_search_kernel(*args) == flow_search_kernel.py_func(*args) > 0.0
    assert flow_search_kernel(0.01, 0.05, 0.05 * 2.0**-30, 1, *args[4:]) == -1.0
    # a drive drop that follows the flow has no compiled search
    s.drive_pressure_drop = lambda flow: 2.0e6 * (flow / 0.04) ** 2
    assert s.flow_search(0.01) is None


def test_the_kept_friction_sums_are_the_documented_functions_bit_for_bit():
    # what a system keeps per flow rate -- the nozzles' drop and the sums of the section
    # losses -- is what the public function and numpy's sum give, to the last bit, at any rate
    w, s = system()
    tfa = total_flow_area(w.nozzle_diameters)
    for flow in np.linspace(0.005, 0.06, 23):
        r = s.solve(float(flow), rop=0.01)
        assert r.bit == bit_nozzle_pressure_drop(float(flow), w.mud_density, tfa)
        assert r.string == float(np.sum(r.pipe_loss))
        assert r.annulus == float(np.sum(r.annulus_loss))
        assert r.tool_joints_in == float(np.sum(r.tool_joint_in_loss))
        assert r.tool_joints_out == float(np.sum(r.tool_joint_out_loss))


def test_a_solution_holds_every_field_and_its_own_load():
    # every field of the result is set, the velocities are the flow over each section's own
    # area, and two solutions at one flow keep their own cuttings and drive terms
    w, s = system()
    flow = w.flow_rate
    slow, fast = s.solve(flow, rop=5 / 3600), s.solve(flow, rop=40 / 3600)
    for f in dataclasses.fields(CirculationResult):
        assert hasattr(slow, f.name), f.name
    again = dataclasses.replace(slow)  # through __init__: every field given back
    assert again.standpipe_pressure == slow.standpipe_pressure
    live = s.length > 0
    annulus_area = np.pi / 4.0 * (s.hole**2 - s.pipe_od**2)
    pipe_area = np.pi / 4.0 * s.pipe_id**2
    # the flow over the area, as the kernel divides it: rounding only
    assert np.allclose(slow.annular_velocity[live], flow / annulus_area[live], rtol=1e-12)
    assert np.allclose(slow.pipe_velocity[live], flow / pipe_area[live], rtol=1e-12)
    assert slow.flow_rate == flow and slow.mud_density == w.mud_density
    assert fast.cuttings > slow.cuttings > 0.0
    assert fast.cuttings_concentration > slow.cuttings_concentration
    assert slow.cuttings == s.solve(flow, rop=5 / 3600).cuttings  # the later solve left it alone


def test_the_kernels_sums_are_numpys_to_the_bit(rng):
    # the pumps' search sums the section losses in compiled code: numpy's pairwise summation
    # of float64 to the last bit, at every length its three branches cover (a numpy that sums
    # otherwise fails here, not silently in a run)
    from drillsim.hydraulics.circulation import pairwise_sum

    for n in [*range(0, 40), 63, 64, 65, 127, 128, 129, 255, 256, 300, 1000, 4099]:
        for _ in range(20):
            x = rng.standard_normal(n) * 10.0 ** rng.uniform(-3.0, 7.0, n)
            assert pairwise_sum(x, 0, n) == float(np.add.reduce(x)), n
            if n > 3:  # a slice, as the kernels sum rows
                assert pairwise_sum(x, 3, n - 3) == float(np.add.reduce(x[3:])), n


def test_the_searchs_sums_are_the_solutions(rng):
    # a rate the pumps' search tries (sums only, no arrays) and a solved rate give the same
    # terms: the sums of the solution's own arrays, as numpy sums them
    from drillsim.hydraulics.circulation import circulation_sums_kernel, loss_sums

    _, s = system()
    for flow in rng.uniform(0.001, 0.08, 30):
        r = s.solve(float(flow), rop=0.01)
        assert circulation_sums_kernel(*_kernel_args(s, float(flow))) == (
            r.string,
            r.tool_joints_in,
            r.annulus,
            r.tool_joints_out,
        )
        out = np.stack([r.pipe_loss, r.annulus_loss, r.tool_joint_in_loss, r.tool_joint_out_loss])
        assert loss_sums(out) == (r.string, r.tool_joints_in, r.annulus, r.tool_joints_out)


def _kernel_args(s, flow):
    rh = s.rheology
    return (flow, s.mud_density, rh.plastic_viscosity, rh.yield_point, s.length, s.pipe_id,
            s.pipe_od, s.hole, s.roughness, s.tj_od, s.tj_id, s.joint_length)  # fmt: skip


@pytest.mark.parametrize("drive", ["constant", "callable"])
def test_the_terms_are_the_solutions_scalars_to_the_last_bit(rng, drive):
    # the simulator's per-step call: every scalar of solve() at the same rate and ROP, equal
    # as floats (not close), at rates the system has solved before and at rates new to it
    from drillsim.hydraulics import CirculationTerms

    _, s = system()
    s.drive_pressure_drop = (lambda q: 2.0e6 * (q / 0.04) ** 2) if drive == "callable" else 1.7e6
    names = ("flow_rate", "string", "tool_joints_in", "annulus", "tool_joints_out", "surface")
    names += ("drive", "bit", "cuttings", "cuttings_concentration", "standpipe_pressure")
    flows = np.concatenate([[0.0, 1e-9, 0.2], rng.uniform(0.0, 0.08, 60)])
    for i, flow in enumerate(flows):
        for rop in (0.0, 0.01, 0.05):
            q = float(flow)
            if i % 2:  # the terms first, at a rate the system has not seen
                terms = s.terms(q, rop=rop, cuttings_density=2500.0, check=False)
                solved = s.solve(q, rop=rop, cuttings_density=2500.0, check=False)
            else:
                solved = s.solve(q, rop=rop, cuttings_density=2500.0, check=False)
                terms = s.terms(q, rop=rop, cuttings_density=2500.0, check=False)
            assert isinstance(terms, CirculationTerms)
            for name in names:
                assert getattr(terms, name) == getattr(solved, name), (name, q, rop)
    assert "standpipe_pressure=" in repr(terms) and "Pa" in repr(terms)
    # checked by default, as solve is: the same numbers where the arguments are good, and
    # the argument and its range named where they are not
    assert s.terms(0.03, rop=0.01).standpipe_pressure == s.solve(0.03, rop=0.01).standpipe_pressure
    with pytest.raises(ValueError, match=r"flow_rate"):
        s.terms(-0.01)
    with pytest.raises(ValueError, match=r"flow_rate"):
        s.terms(float("nan"))
    with pytest.raises(ValueError, match="cannot carry the cuttings"):
        s.terms(1e-6, rop=0.05)
