"""The per-call checks' shortcuts: a time grid remembered by its values, one-test fast paths."""

from __future__ import annotations

import numpy as np
import pytest

from flexmech_problems.mechanics import _checks
from flexmech_problems.mechanics._checks import (
    as_design_array,
    check_time_grid,
    numeric_range_mask,
)
from flexmech_problems.mechanics.slider_crank import SLIDER_CRANK_UNITS, SLIDER_CRANK_VARIABLES


def test_a_remembered_grid_gives_the_checked_answer():
    t = np.linspace(0.0, 0.48, 121)
    first = check_time_grid(t)
    again = check_time_grid(t)
    assert again[0] is t and again[1:] == first[1:] == _checks._check_time_grid(t)[1:]


def test_a_grid_changed_in_place_is_checked_again():
    t = np.linspace(0.0, 0.48, 121)
    check_time_grid(t)
    t[5] = t[6]  # the same array object, now not strictly increasing
    with pytest.raises(ValueError, match="strictly increasing"):
        check_time_grid(t)


def test_the_memory_of_grids_stays_bounded():
    for k in range(200):
        check_time_grid(np.linspace(0.0, 1.0 + k, 11))
    assert len(_checks._GRIDS_CHECKED) <= 64


def test_fast_paths_give_the_loops_answers():
    rng = np.random.default_rng(4)
    x = np.exp(rng.uniform(-12, 30, (400, 6)))  # far outside every range in places
    ok, why = numeric_range_mask(x, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS)
    assert not ok.all() and ok.any() and all(("outside the range" in r) != o for r, o in zip(why, ok))
    inside = x[ok]
    ok2, why2 = numeric_range_mask(inside, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS)
    assert ok2.all() and set(why2) == {""}
    bad = inside.copy()
    bad[3, 2] = -1.0
    with pytest.raises(ValueError, match=r"rho \(kg/m\^3\) must be finite and > 0; got -1.0 in design row 3"):
        as_design_array(bad, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS)
