"""Exact messages of the simulators' input errors: each names the parameter, its value and what
is allowed (the brief's rule for bad input); the mutation run found these unchecked."""

import numpy as np
import pytest

import flexmech_problems as fm

X = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])


@pytest.mark.parametrize("call, kind, message", [
    (lambda: fm.simulate_slider_crank(X + 0j), ValueError,
     "design must be real; got a complex array (the imaginary part would be dropped)"),
    (lambda: fm.simulate_slider_crank(X, omega="fast"), ValueError, "omega (rad/s) must be a real number; got 'fast'"),
    (lambda: fm.simulate_slider_crank(X, t=np.array([0.001, 0.005, 0.009])), ValueError,
     "t[0] = 0.001 s must be 0 or a whole number of steps (0.004 s) after 0"),
])
def test_input_errors_name_parameter_value_and_range(call, kind, message):
    with pytest.raises(kind) as info:
        call()
    assert str(info.value) == message


def test_an_unknown_response_lists_the_known_ones():
    spec = fm.get_mechanism("four-bar")
    with pytest.raises(KeyError) as info:
        spec.response("nope")
    msg = info.value.args[0]
    assert msg.startswith("the four-bar has no response 'nope'; it has crank_midpoint, coupler_midpoint, ")
    assert all(r.key in msg for r in spec.responses)
