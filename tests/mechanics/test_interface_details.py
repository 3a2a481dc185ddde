"""Small public behaviours that the physics tests do not reach: the shape functions' defaults
and axial part, the Responses repr, how numbers are written into error messages, and the
four-bar's invariance to the section width."""

import numpy as np
import pytest

from flexmech_problems import simulate_four_bar, simulate_slider_crank
from flexmech_problems.mechanics import beam
from flexmech_problems.mechanics._checks import fmt


def test_shape_functions_default_to_a_unit_element_and_interpolate_the_axial_field_linearly():
    xi = np.linspace(0.0, 1.0, 7)
    axial, tr = beam.element_shape_functions(xi)
    # textbook Hermite cubics of a unit element (written in powers of xi, not of 1 - xi)
    hermite = np.stack([1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3, 3 * xi**2 - 2 * xi**3,
                        -(xi**2) + xi**3], axis=-1)
    np.testing.assert_allclose(tr[0], hermite, atol=1e-15)
    assert axial.shape == (7, 2)
    np.testing.assert_allclose(axial, np.stack([1 - xi, xi], axis=-1), atol=1e-15)
    # an element of length 2: the rotation functions and the derivatives carry it
    axial2, tr2 = beam.element_shape_functions(xi, 2.0)
    np.testing.assert_allclose(axial2, axial)
    np.testing.assert_allclose(tr2[0][:, [1, 3]], 2.0 * hermite[:, [1, 3]], atol=1e-15)
    slope = np.stack([-6 * xi + 6 * xi**2, 6 * xi - 6 * xi**2], axis=-1)  # d/dxi of N1, N3
    np.testing.assert_allclose(tr2[1][:, [0, 2]], slope / 2.0, atol=1e-15)


def test_shape_functions_of_integer_coordinates_are_floats():
    axial, tr = beam.element_shape_functions([0, 1])
    assert axial.dtype == np.float64 and tr.dtype == np.float64
    np.testing.assert_array_equal(axial, [[1.0, 0.0], [0.0, 1.0]])


def test_responses_repr_names_the_designs_samples_and_series():
    one = simulate_four_bar([285, 100, 250, 250])
    three = simulate_four_bar([[285, 100, 250, 250]] * 3)
    text = repr(one)
    assert text.startswith("Responses(1 design(s), 121 samples: coupler_midpoint, ")
    assert repr(three).startswith("Responses(3 design(s), 121 samples: ")
    names = text[text.index(": ") + 2 : -1].split(", ")
    assert set(names) == set(one) - {"t", "valid", "reason"}
    assert repr(simulate_slider_crank([50, 350, 2660, 71e9, 1.5, 24], np.linspace(0, 0.1, 26))).startswith(
        "Responses(1 design(s), 26 samples: ")


@pytest.mark.parametrize("value, text", [(True, "True"), (np.bool_(False), "False"), (3, "3"),
                                         (np.int64(-2), "-2"), (np.float64(-50.0), "-50.0"),
                                         (1 + 2j, "(1+2j)"), (np.complex128(-1j), "(-0-1j)"), ("x", "'x'")])
def test_numbers_in_messages_are_plain_text(value, text):
    assert fmt(value) == text


def test_four_bar_does_not_depend_on_the_section_width():
    # mass, stiffness and every inertial force scale with the width a: deflections, stresses,
    # frequencies and buckling ratios do not change (the four-bar carries no payload)
    x = np.array([285.0, 100.0, 250.0, 250.0])
    wide, narrow = simulate_four_bar(x, a=24.0), simulate_four_bar(x, a=6.0)
    for key in ("coupler_max_stress", "follower_max_stress", "coupler_stress_amplitude",
                "follower_stress_amplitude", "coupler_midpoint_deflection", "follower_midpoint",
                "coupler_buckling_ratio", "follower_buckling_ratio", "coupler_bending_frequencies"):
        np.testing.assert_allclose(narrow[key], wide[key], rtol=1e-9, atol=0, err_msg=key)
    np.testing.assert_allclose(narrow["coupler_axial_force"], wide["coupler_axial_force"] / 4, rtol=1e-9)
    np.testing.assert_allclose(narrow["coupler_mass"], wide["coupler_mass"] / 4, rtol=1e-12)
    # the stress is not the axial part alone: it depends on the thickness
    thick = simulate_four_bar(x, h=3.0)
    assert not np.allclose(thick["coupler_max_stress"], wide["coupler_max_stress"], rtol=0.05)
