"""The paper's two mechanisms through the general linkage path reproduce the specialised simulators.

Tolerance 1e-9 relative (of each response's largest magnitude): the general path runs the same
formulas in a different arrangement, so only rounding may differ (measured: the four-bar bit for
bit, the slider-crank within 1e-15).
"""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics.linkage import (
    FOUR_BAR_LINKAGE,
    SLIDER_CRANK_LINKAGE,
    as_four_bar_responses,
    as_slider_crank_responses,
    simulate_linkage,
)
from flexmech_problems.problems import PAPER_MODEL

PRESETS = {"default": {}, "paper": dict(PAPER_MODEL)}
FOUR_BARS = np.array([[285, 100, 250, 250], [260, 80, 280, 220], [200, 75, 270, 230],
                      [100, 120, 250, 250]])  # the last does not assemble (crank longer than frame)
SLIDER_CRANKS = np.array([[50, 350, 2660, 71e9, 1.5, 24], [40, 400, 2900, 65e9, 1.2, 20],
                          [30, 250, 2200, 75e9, 2.0, 30], [80, 500, 2000, 75e9, 2.0, 30],
                          [70, 450, 2900, 65e9, 1.0, 20]])  # the last buckles with geometric stiffness


def _assert_same(a, b):
    assert set(a) == set(b)
    np.testing.assert_array_equal(a.valid, b.valid)
    for k in a:
        va, vb = np.asarray(a[k]), np.asarray(b[k])
        if va.dtype.kind != "f":
            continue
        np.testing.assert_array_equal(np.isnan(va), np.isnan(vb), err_msg=k)
        scale = np.nanmax(np.abs(va)) if np.isfinite(va).any() else 1.0
        assert np.nanmax(np.abs(va - vb), initial=0.0) <= 1e-9 * max(scale, 1e-300), k


@pytest.mark.parametrize("preset", PRESETS)
def test_four_bar_as_a_linkage(preset):
    opts = PRESETS[preset]
    _assert_same(fm.simulate_four_bar(FOUR_BARS, **opts),
                 as_four_bar_responses(simulate_linkage(FOUR_BAR_LINKAGE, FOUR_BARS, **opts)))


@pytest.mark.parametrize("preset", PRESETS)
def test_slider_crank_as_a_linkage(preset):
    opts = dict(PRESETS[preset], slider="kinematic") if preset == "paper" else {}
    ref = fm.simulate_slider_crank(SLIDER_CRANKS, **opts)
    got = as_slider_crank_responses(simulate_linkage(SLIDER_CRANK_LINKAGE, SLIDER_CRANKS, **opts))
    _assert_same(ref, got)
    if preset == "default":
        assert not ref.valid[-1] and "buckles" in got.reason[-1]


def test_four_bar_per_link_properties_and_undeformed_start():
    props = np.array([[2700, 70e9, 1.2, 20], [7850, 200e9, 1.0, 15]])
    opts = dict(link_properties=props, initial_state="undeformed", zeta=0.0, n_elements=4)
    _assert_same(fm.simulate_four_bar(FOUR_BARS[:2], **opts),
                 as_four_bar_responses(simulate_linkage(FOUR_BAR_LINKAGE, FOUR_BARS[:2], **opts)))
