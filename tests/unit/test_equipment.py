"""The mud pumps' limited flow: the largest flow that fits their pressure and power."""

import pytest

from drillsim.equipment import FLOW_RESOLUTION, Drawworks, MudPumps, TopDrive

PUMPS = MudPumps(max_pressure=300e5, max_flow=0.06, max_power=1.2e6)


def smooth(q):
    """A turbulent standpipe curve, p = 2e5 + 2.4e10 q^1.8 [Pa] (q [m^3/s])."""
    return 2e5 + 2.4e10 * q**1.8


def kinked(q):
    """The same with a laminar-turbulent jump of 8 bar at 0.021 m^3/s."""
    return smooth(q) + (8e5 if q > 0.021 else 0.0)


#: Where each curve meets the pumps' 300 bar, by hand: 2e5 + 2.4e10 q^1.8 = 300e5 (and 8 bar
#: less above the kink, which the answer is past); the power there (about 0.73 MW) is under
#: the 1.2 MW rating, so the pressure binds.
BOUNDARY = {
    smooth: ((300e5 - 2e5) / 2.4e10) ** (1 / 1.8),
    kinked: ((300e5 - 2e5 - 8e5) / 2.4e10) ** (1 / 1.8),
}


def counted(f):
    calls = []

    def g(q):
        calls.append(q)
        return f(q)

    return g, calls


def bisection(pumps, flow, p):
    """Thirty halvings of [0, flow], the reference search."""

    def fits(x):
        return p(x) <= pumps.max_pressure and p(x) * x <= pumps.max_power

    lo, hi = 0.0, flow
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if fits(mid) else (lo, mid)
    return lo


def fits(pumps, p, x):
    return p(x) <= pumps.max_pressure and p(x) * x <= pumps.max_power


def test_a_request_that_fits_is_delivered_unclipped():
    assert PUMPS.limit_flow(0.02, smooth) == (0.02, False)
    assert PUMPS.limit_flow(0.09, lambda q: 1e5) == (0.06, True)  # the pumps' own maximum


@pytest.mark.parametrize("curve", [smooth, kinked])
def test_without_a_start_the_search_is_the_bisection(curve):
    q, clipped = PUMPS.limit_flow(0.05, curve)
    assert clipped and q == bisection(PUMPS, 0.05, curve)
    assert q == pytest.approx(BOUNDARY[curve], abs=2 * 0.05 * FLOW_RESOLUTION)


@pytest.mark.parametrize("curve", [smooth, kinked])
@pytest.mark.parametrize("near", [0.0301, 0.0299999, 0.001, 0.0499, 0.0215, 0.0205])
def test_from_a_start_the_largest_fitting_flow_to_the_resolution(curve, near):
    flow = 0.05
    tol = flow * FLOW_RESOLUTION
    q, clipped = PUMPS.limit_flow(flow, curve, near=near)
    assert clipped and 0.0 < q < flow
    # a flow that fits, with one two resolutions above it that does not (the boundary is
    # between: regula falsi stops within one resolution of it)
    assert fits(PUMPS, curve, q) and not fits(PUMPS, curve, q + 2 * tol)
    # the same flow as the bisection, to the resolution both work to
    assert q == pytest.approx(bisection(PUMPS, flow, curve), abs=2 * tol)
    # and the flow the curve's closed form gives
    assert q == pytest.approx(BOUNDARY[curve], abs=2 * tol)


def test_the_power_limit_binds_when_it_is_the_tighter():
    # 1.2 MW at 300 bar is 0.04 m^3/s: a flat 320 bar curve never fits the pressure; at 250 bar
    # the power binds at 1.2e6 / 250e5 = 0.048 m^3/s
    q, _ = PUMPS.limit_flow(0.055, lambda x: 250e5, near=0.047)
    assert q == pytest.approx(0.048, abs=0.055 * FLOW_RESOLUTION * 2)


def test_a_start_near_the_answer_takes_a_handful_of_evaluations():
    # the last step's flow moves by 1e-6 of itself: the warm search, not thirty halvings
    answer = bisection(PUMPS, 0.05, smooth)
    p, calls = counted(smooth)
    PUMPS.limit_flow(0.05, p, near=answer * (1 + 1e-6))
    warm = len(calls)
    p, calls = counted(smooth)
    PUMPS.limit_flow(0.05, p)
    assert warm <= 10 < len(calls)


def test_a_search_given_replaces_the_warm_search_and_falls_back_to_the_bisection():
    # limit_flow's search= is asked with the start, the request, the resolution, the budget
    # and the pumps' two limits; its flow is the answer, and a search that gives up (None)
    # leaves the bisection to find it. A request that fits, or no start, never asks it
    asked = []

    def search(near, q, tol, max_evals, max_pressure, max_power):
        asked.append((near, q, tol, max_evals, max_pressure, max_power))
        return 0.0321

    assert PUMPS.limit_flow(0.05, smooth, near=0.03, search=search) == (0.0321, True)
    ((near, q, tol, budget, p_max, w_max),) = asked
    assert (near, q, tol) == (0.03, 0.05, 0.05 * FLOW_RESOLUTION)
    assert budget >= 30 and (p_max, w_max) == (PUMPS.max_pressure, PUMPS.max_power)
    asked.clear()
    assert PUMPS.limit_flow(0.02, smooth, near=0.01, search=search) == (0.02, False)
    assert PUMPS.limit_flow(0.05, smooth, search=search) == PUMPS.limit_flow(0.05, smooth)
    assert not asked

    # the request's pressure, when the caller has it, is not asked again; a request over
    # the pumps' flow is clipped first and its pressure asked at the clipped rate
    calls = []

    def counted(x):
        calls.append(x)
        return smooth(x)

    at = smooth(0.05)
    assert PUMPS.limit_flow(0.05, counted, near=0.03, search=search, pressure=at) == (0.0321, True)
    assert calls == []
    assert PUMPS.limit_flow(0.02, counted, pressure=smooth(0.02)) == (0.02, False) and not calls
    PUMPS.limit_flow(0.09, counted, pressure=123.0)
    assert calls[0] == PUMPS.max_flow
    asked.clear()

    def gives_up(*args):
        return None

    q, clipped = PUMPS.limit_flow(0.05, smooth, near=0.03, search=gives_up)
    assert clipped and q == bisection(PUMPS, 0.05, smooth)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (
            lambda: MudPumps(max_pressure=float("nan"), max_flow=0.06, max_power=1.2e6),
            "max_pressure",
        ),
        (lambda: MudPumps(max_pressure=300e5, max_flow=0.0, max_power=1.2e6), "max_flow"),
        (lambda: TopDrive(float("nan"), 60e3, 110.0, 150.0), "max_rpm"),
        (lambda: TopDrive(220.0, 60e3, 110.0, -1.0), "inertia"),
        (lambda: Drawworks(4.5e6, 1.5, 1.0e6, 10, 1.2, 3e5), "sheave_efficiency"),
        (lambda: Drawworks(4.5e6, 1.5, 1.0e6, 1, 0.97, 3e5), "lines"),
    ],
)
def test_equipment_built_by_hand_names_a_bad_rating(make, name):
    # a NaN rating once made no limit at all: TopDrive(nan, ...).limit_rpm(120) let 120 through
    with pytest.raises(ValueError, match=rf"^{name} must be"):
        make()
