"""Which four-bars the geometric (axial-load) stiffness masks, and what a masked design reports.

Thin links (``link_properties`` with a smaller in-plane thickness for one link) put one link at
a time past its Euler load, or into a parametric instability below it. The designs were found
by scanning the thickness (Table I lengths, 250 rpm): coupler h = 0.32 mm buckles (ratio 1.16),
follower h = 0.36 mm buckles (1.26), follower h = 0.5 mm stays below its Euler load (0.50)
but diverges under its oscillating axial force, coupler h = 0.34 mm (0.97) stays valid.
"""

import warnings

import numpy as np
import pytest

from flexmech_problems import simulate_four_bar

X = np.array([285.0, 100.0, 250.0, 250.0])
LINK = [2660.0, 71e9, 1.5, 24.0]  # the default links (kg/m^3, Pa, mm, mm)
SCALARS = ("coupler_deflection_ratio", "follower_deflection_ratio", "coupler_max_stress",
           "follower_max_stress", "coupler_stress_amplitude", "follower_stress_amplitude")


def _thin(link, h):
    props = np.array([LINK, LINK])
    props[link, 2] = h
    return props


def _run(props, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # thin links are flagged as implausible
        return simulate_four_bar(X[None], link_properties=props, **kw)


@pytest.mark.parametrize("link, h", [(0, 0.32), (1, 0.36)], ids=["coupler", "follower"])
def test_one_link_past_its_euler_load_masks_the_design_as_buckling(link, h):
    r = _run(_thin(link, h))
    names = ("coupler_buckling_ratio", "follower_buckling_ratio")
    assert r[names[link]][0] > 1.0 > r[names[1 - link]][0]
    assert not r["valid"][0]
    assert r["reason"][0].startswith("a link buckles")


def test_a_link_just_below_its_euler_load_is_valid():
    r = _run(_thin(0, 0.34))
    assert 0.9 < r["coupler_buckling_ratio"][0] < 1.0
    assert r["valid"][0] and r["reason"][0] == ""


def test_a_parametric_instability_below_the_euler_load_is_masked_as_diverging():
    r = _run(_thin(1, 0.5))
    assert r["follower_buckling_ratio"][0] < 1.0
    assert not r["valid"][0]
    assert r["reason"][0].startswith("a link diverges")


@pytest.mark.parametrize("link, h", [(0, 0.32), (1, 0.36), (1, 0.5)], ids=["coupler", "follower", "diverging"])
def test_a_masked_design_reports_the_scalars_of_the_model_without_axial_force(link, h):
    # the linear model cannot follow a buckled or diverging link: its per-design scalars
    # (which say why it was masked) come from the response without the axial force, exactly
    masked, linear = _run(_thin(link, h)), _run(_thin(link, h), geometric_stiffness=False)
    assert not masked["valid"][0] and linear["valid"][0] in (True, False)
    for key in SCALARS:
        np.testing.assert_array_equal(masked[key], linear[key], err_msg=key)

