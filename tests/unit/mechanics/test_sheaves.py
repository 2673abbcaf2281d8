import numpy as np
import pytest

from drillsim.mechanics import (
    deadline_hookload,
    fast_line_tension,
    hoisting_efficiency,
    hook_load_from_deadline,
)


@pytest.mark.parametrize(("n", "table"), [(6, 0.874), (8, 0.842), (10, 0.811), (12, 0.782)])
def test_block_efficiency_matches_bourgoyne_table(n, table):
    # Bourgoyne et al., Applied Drilling Engineering, Table 1.2 (e = 0.9615 per sheave),
    # printed to three decimals: agreement to 0.001.
    assert hoisting_efficiency(n, 0.9615) == pytest.approx(table, abs=1e-3)


def test_reading_low_while_hoisting_high_while_lowering():
    w = 1.5e6
    up = deadline_hookload(w, 10, 0.97, "hoisting")
    down = deadline_hookload(w, 10, 0.97, "lowering")
    assert up < w < down
    assert deadline_hookload(w, 10, 0.97, "static") == pytest.approx(w)


def test_inverse_and_fast_line():
    w, tw = 1.2e6, 3e5
    ind = deadline_hookload(w, 12, 0.96, "hoisting", travelling_weight=tw)
    assert hook_load_from_deadline(
        ind, 12, 0.96, "hoisting", travelling_weight=tw
    ) == pytest.approx(w, rel=1e-12)
    # fast line carries (W + tw) / (n E) while hoisting
    eff = hoisting_efficiency(12, 0.96)
    assert fast_line_tension(w, 12, 0.96, travelling_weight=tw) == pytest.approx(
        (w + tw) / (12 * eff), rel=1e-12
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_lines": 1}, "n_lines"),
        ({"sheave_efficiency": 1.2}, "sheave_efficiency"),
        ({"direction": "up"}, "direction"),
        ({"hook_load": -1.0}, "hook_load"),
    ],
)
def test_bad_input(kwargs, message):
    args = {"hook_load": 1e6, "n_lines": 10, "sheave_efficiency": 0.97, "direction": "hoisting"}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        deadline_hookload(**args)


@pytest.mark.parametrize(
    ("n_lines", "shown"), [(np.float64(8.0), "8.0"), (1, "1"), ("ten", "'ten'")]
)
def test_a_line_count_that_is_not_an_integer_of_two_or_more_is_named_as_written(n_lines, shown):
    # a count read from a float column is refused, and said as the number it is, not as
    # numpy 2's repr of the scalar ("np.float64(8.0)")
    with pytest.raises(ValueError, match=rf"n_lines must be an integer >= 2, got {shown}$"):
        hoisting_efficiency(n_lines)
