import math

import numpy as np
import pytest

from drillsim.mechanics import MODES, torque_drag, torque_drag_modes
from drillsim.mechanics.torque_drag import MODES as _MODES
from drillsim.mechanics.torque_drag import (
    geometry_kernel,
    td_kernel,
    td_surface_kernel,
    torque_drag_reference,
)


def curved_well(rng, n=300):
    md = np.concatenate([[0.0], np.cumsum(rng.uniform(5.0, 30.0, n - 1))])
    inc = np.clip(np.cumsum(rng.normal(0.3, 1.0, n)), 0.0, 120.0)
    azi = np.cumsum(rng.normal(0.0, 2.0, n))
    return md, inc, azi


def curved_string(rng):
    """A curved well and a string in it: stations, and weight, friction and radius per course."""
    md, inc, azi = curved_well(rng)
    nc = md.size - 1
    w = rng.uniform(200.0, 1500.0, nc)
    mu = rng.uniform(0.1, 0.4, nc)
    r = rng.uniform(0.06, 0.1, nc)
    return md, inc, azi, w, mu, r


@pytest.mark.parametrize("mode", list(_MODES))
def test_compiled_kernels_agree_with_reference(rng, mode):
    md, inc, azi, w, mu, r = curved_string(rng)
    res = torque_drag(md, inc, azi, w, r, mu, mode, bit_force=5e4, bit_torque=3e3)
    sign, rotating = MODES[mode]
    t, m, fn = torque_drag_reference(md, inc, azi % 360, w, mu, r, 1.0, sign, rotating, -5e4, 3e3)
    # same arithmetic in a different order: agreement to 1e-9 relative is rounding
    np.testing.assert_allclose(res.tension, t, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(res.torque, m, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(res.normal_force, fn, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("mode", list(_MODES))
def test_the_surface_kernel_is_the_full_kernels_surface_to_the_bit(rng, mode):
    # the simulator's per-step hookload and surface torque: the same recursion as the
    # kernel behind torque_drag, so the same two numbers to the last bit
    md, inc, azi, w, mu, r = curved_string(rng)
    geometry = geometry_kernel(np.asarray(inc, float), np.asarray(azi % 360, float))
    sign, rotating = MODES[mode]
    for wob, tob in ((5e4, 3e3), (0.0, 0.0), (-2e5, 0.0), (3e5, 2.5e4)):
        args = (md, *geometry, w, mu, r, 1.0, sign, rotating, -wob, tob)
        tension, torque, _ = td_kernel(*args)
        assert td_surface_kernel(*args) == (tension[0], torque[0])


def test_modes_batch_equals_single_calls(rng):
    md, inc, azi = curved_well(rng, 100)
    batch = torque_drag_modes(md, inc, azi, 300.0, 0.08, 0.25, tuple(MODES), 1e4, 2e3)
    for mode in MODES:
        one = torque_drag(md, inc, azi, 300.0, 0.08, 0.25, mode, 1e4, 2e3)
        np.testing.assert_array_equal(batch[mode].tension, one.tension)


def test_ordering_of_modes_in_a_deviated_well(rng):
    md, inc, azi = curved_well(rng)
    res = torque_drag_modes(md, inc, azi, 400.0, 0.08, 0.3, ("pickup", "rotating", "slackoff"))
    assert res["pickup"].hookload > res["rotating"].hookload > res["slackoff"].hookload
    assert res["rotating"].surface_torque > 0.0
    assert res["pickup"].surface_torque == 0.0


def test_sliding_carries_reactive_torque_and_drags():
    md = np.linspace(0.0, 2000.0, 101)
    inc = np.linspace(0.0, 60.0, 101)
    res = torque_drag(md, inc, np.zeros_like(md), 300.0, 0.08, 0.3, "sliding", 5e4, 4e3)
    np.testing.assert_allclose(res.torque, 4e3)
    slack = torque_drag(md, inc, np.zeros_like(md), 300.0, 0.08, 0.3, "slackoff", 5e4)
    np.testing.assert_allclose(res.tension, slack.tension)


def test_correction_scales_friction_terms_only():
    md = np.linspace(0.0, 1000.0, 51)
    inc = np.full_like(md, 45.0)
    w, mu = 300.0, 0.3
    full = torque_drag(md, inc, np.zeros_like(md), w, 0.08, mu, "pickup")
    half = torque_drag(md, inc, np.zeros_like(md), w, 0.08, mu, "pickup", correction=0.5)
    weight = w * 1000.0 * math.cos(math.radians(45))
    # straight hole: drag = mu c w L sin(inc), linear in the correction
    assert full.hookload - weight == pytest.approx(2 * (half.hookload - weight), rel=1e-12)


def test_neutral_point_of_a_vertical_string():
    md = np.linspace(0.0, 1000.0, 101)
    res = torque_drag(
        md, np.zeros_like(md), np.zeros_like(md), 200.0, 0.08, 0.3, "drilling", bit_force=40e3
    )
    # tension = w (L - x) - WOB crosses zero at x = L - WOB / w = 800 m
    assert res.neutral_point == pytest.approx(800.0, abs=1e-9)
    assert math.isnan(
        torque_drag(
            md, np.zeros_like(md), np.zeros_like(md), 200.0, 0.08, 0.3, "pickup"
        ).neutral_point
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mode": "tripping"}, "mode must be one of"),
        ({"buoyed_weight": -1.0}, "buoyed_weight must be in"),
        ({"friction": 1.5}, "friction must be in"),
        ({"radius": 0.0}, "radius must be in"),
        ({"friction": [0.2, 0.3, 0.4]}, "one value per course"),
        ({"md": [0.0, 100.0, 50.0]}, "md must be strictly increasing"),
        ({"inc": [0.0, 200.0, 10.0]}, "inc must be in"),
        ({"bit_force": math.nan}, "bit_force must be finite"),
        ({"md": [0.0], "inc": [0.0], "azi": [0.0]}, "at least two stations"),
    ],
)
def test_bad_input(kwargs, message):
    args = {
        "md": [0.0, 100.0, 200.0],
        "inc": [0.0, 5.0, 10.0],
        "azi": [0.0, 0.0, 0.0],
        "buoyed_weight": 300.0,
        "radius": 0.08,
        "friction": 0.3,
        "mode": "pickup",
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        torque_drag(**args)
