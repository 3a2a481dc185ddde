"""The slider-crank's exact scaling groups, for every model preset, against its responses.

`scaling_groups` derives by hand which products of the design variables the responses depend
on; here each claim is checked against the simulator, not against the derivation: moving the
design along a direction the groups leave free must leave every error term unchanged (to
rounding), and the numerical rank of the response Jacobian must equal the number of groups (no
group claimed that the responses ignore, none missed). The hand table below is the expected
set of labels per preset (docs/well_posed.md).
"""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems._identifiability import _exact_null, identifiability, scaling_groups

X = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])  # l2, l3 (mm), rho (kg/m^3), E (Pa), h, a (mm)

# (synthesis, model options) -> the groups the responses depend on
CASES = [
    ("displacement", dict(slider="kinematic", geometric_stiffness=False), {"l2", "l3", "E*h^2/rho"}),
    ("displacement", dict(slider="kinematic", geometric_stiffness=True), {"l2", "l3", "E*h^2/rho", "rho*h*a"}),
    ("displacement", dict(slider="kinematic", geometric_stiffness=True, slider_mass=0.0), {"l2", "l3", "E*h^2/rho"}),
    ("velocity", dict(slider="kinematic", geometric_stiffness=False), {"l2", "l3"}),
    ("velocity", dict(slider="elastic", geometric_stiffness=False), {"l2", "l3", "E/rho", "rho*h*a"}),
    ("acceleration", dict(slider="elastic", geometric_stiffness=False, slider_mass=0.0), {"l2", "l3", "E/rho"}),
    ("combined", dict(slider="elastic", geometric_stiffness=False, slider_mass=0.0),
     {"l2", "l3", "E*h^2/rho", "E/rho"}),
    ("combined", dict(), {"l2", "l3", "E*h^2/rho", "E/rho", "rho*h*a"}),
]


def _problem(synthesis, options):
    return fm.SliderCrankSynthesis(synthesis, **options)


@pytest.mark.parametrize("synthesis, options, expected", CASES)
def test_groups_are_those_the_responses_depend_on(synthesis, options, expected):
    p = _problem(synthesis, options)
    groups = scaling_groups(p)
    assert {label for label, _ in groups} == expected
    # every group's exponents, as an independent hand table
    table = {"l2": {"l2": 1}, "l3": {"l3": 1}, "E*h^2/rho": {"E": 1, "h": 2, "rho": -1},
             "E/rho": {"E": 1, "rho": -1}, "rho*h*a": {"rho": 1, "h": 1, "a": 1}}
    for label, e in groups:
        want = np.zeros(6)
        for name, v in table[label].items():
            want[p.variables.index(name)] = v
        np.testing.assert_array_equal(e, want, err_msg=label)
    # the numerical rank of the responses' Jacobian is the number of groups; the elastic
    # slider's share of the velocity is ~1e-8 of its range, the null directions' ~1e-13
    # (measured), so the rank is taken at rtol 1e-10
    assert identifiability(p, X, rtol=1e-10).rank == len(expected)


@pytest.mark.parametrize("synthesis, options, expected", CASES)
def test_moving_along_the_free_directions_leaves_the_errors_unchanged(synthesis, options, expected):
    p = _problem(synthesis, options)
    _, null = _exact_null(p)
    assert null.shape == (6 - len(expected), 6)
    # the target is the design X itself: its errors are 0, and stay ~0 along the null space
    p = fm.SliderCrankSynthesis(synthesis, target=fm.Target.from_design("slider-crank", X, **options), **options)
    moved = np.exp(np.log(X) + 0.05 * null)  # 5 % in log space along each free direction
    # (F: the terms the synthesis uses; E also lists the terms it does not match)
    err = p.evaluate(moved, return_values_of=["F"])
    assert np.all(np.abs(err) < 1e-11), err
    # and a move along a determined group's exponents is seen
    groups = scaling_groups(p)
    determined = np.exp(np.log(X) + 0.05 * np.array([e / np.linalg.norm(e) for _, e in groups]))
    err_d = p.evaluate(determined, return_values_of=["F"])
    # (the elastic slider's share of the slider terms is ~1e-7 of the error scale, measured)
    assert np.all(err_d > 1e-8), dict(zip([g for g, _ in groups], err_d.ravel()))
