import numpy as np
import pytest

from drillsim.wellbore import HoleSection, Wellbore


def test_lookup_by_depth():
    wb = Wellbore.simple(1000.0, 0.2205, 0.2159, 0.2, 0.35)
    np.testing.assert_array_equal(
        wb.friction_at([10.0, 999.0, 1000.0, 8000.0, 20000.0]), [0.2, 0.2, 0.35, 0.35, 0.35]
    )
    assert wb.shoe_md == 1000.0
    assert list(wb.cased_at([500.0, 1500.0])) == [True, False]
    w2 = wb.with_friction(open_hole=0.4)
    assert w2.friction_at([1500.0])[0] == 0.4 and w2.friction_at([500.0])[0] == 0.2


def test_sections_must_be_contiguous():
    with pytest.raises(ValueError, match="contiguous"):
        Wellbore(
            (HoleSection(0.0, 100.0, 0.3, True, 0.2), HoleSection(120.0, 500.0, 0.2, False, 0.3))
        )
    with pytest.raises(ValueError, match="start at md 0"):
        Wellbore((HoleSection(10.0, 100.0, 0.3, True, 0.2),))
    with pytest.raises(ValueError, match="friction"):
        HoleSection(0.0, 100.0, 0.3, True, 1.5)
