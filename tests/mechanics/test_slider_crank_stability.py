"""Which slider-cranks the geometric (axial-load) stiffness masks, and what a masked design reports.

Found by scanning the rod thickness h (250 rpm, the Table I materials): with l2 = 50, l3 = 350 mm
the rod buckles for h <= 0.86 mm (ratio 1.02 there) and is valid from 0.87 mm (0.99); with
l2 = 100, l3 = 400 mm and h = 1.16 mm it stays below its Euler load (0.98) but diverges under
its oscillating axial force.
"""

import warnings

import numpy as np
import pytest

from flexmech_problems import simulate_slider_crank

BUCKLES = [50.0, 350.0, 2660.0, 71e9, 0.86, 24.0]
JUST_BELOW = [50.0, 350.0, 2660.0, 71e9, 0.87, 24.0]
DIVERGES = [100.0, 400.0, 2660.0, 71e9, 1.16, 24.0]


def _run(x, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return simulate_slider_crank(np.array([x]), **kw)


def test_a_rod_past_its_euler_load_masks_the_design_as_buckling():
    r = _run(BUCKLES)
    assert r["rod_buckling_ratio"][0] > 1.0
    assert not r["valid"][0] and r["reason"][0].startswith("rod buckles")


def test_a_rod_just_below_its_euler_load_is_valid():
    r = _run(JUST_BELOW)
    assert 0.95 < r["rod_buckling_ratio"][0] < 1.0
    assert r["valid"][0] and r["reason"][0] == ""


def test_a_parametric_instability_below_the_euler_load_is_masked_as_diverging():
    r = _run(DIVERGES)
    assert r["rod_buckling_ratio"][0] < 1.0
    assert not r["valid"][0] and r["reason"][0].startswith("rod diverges")


@pytest.mark.parametrize("x", [BUCKLES, DIVERGES], ids=["buckles", "diverges"])
def test_a_masked_design_reports_the_scalars_of_the_model_without_axial_force(x):
    masked, linear = _run(x), _run(x, geometric_stiffness=False)
    assert not masked["valid"][0]
    for key in ("rod_deflection_ratio", "rod_max_stress", "rod_stress_amplitude", "rod_buckling_ratio"):
        np.testing.assert_array_equal(masked[key], linear[key], err_msg=key)
