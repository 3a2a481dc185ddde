"""The public fused kernels' defaults and warnings as documented: Eq. (24) normalised by the
candidate's range unless told otherwise, and the implausible-input warning pointing at the
caller's line, like the numpy simulators'."""

import os

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics._fused_four_bar import FUSED_KEYS as FB_KEYS, four_bar_errors
from flexmech_problems.mechanics._fused_slider_crank import FUSED_KEYS as SC_KEYS, slider_crank_errors

FB = np.array([[285.0, 100.0, 250.0, 250.0], [300.0, 110.0, 260.0, 240.0]])
SC = np.array([[50.0, 350.0, 2660.0, 71e9, 1.5, 24.0], [45.0, 330.0, 2500.0, 70e9, 1.3, 25.0]])


def test_the_default_normalisation_is_the_candidates():
    ref = fm.simulate_four_bar(FB[0])
    targets = {k: ref[k] for k in FB_KEYS}
    np.testing.assert_array_equal(four_bar_errors(FB, None, targets)["errors"],
                                  four_bar_errors(FB, None, targets, "candidate")["errors"])
    assert not np.array_equal(four_bar_errors(FB, None, targets)["errors"],
                              four_bar_errors(FB, None, targets, "target")["errors"])
    ref = fm.simulate_slider_crank(SC[0])
    targets = {k: ref[k] for k in SC_KEYS}
    np.testing.assert_array_equal(slider_crank_errors(SC, None, targets)["errors"],
                                  slider_crank_errors(SC, None, targets, "candidate")["errors"])
    assert not np.array_equal(slider_crank_errors(SC, None, targets)["errors"],
                              slider_crank_errors(SC, None, targets, "target")["errors"])


@pytest.mark.skipif("MUTANT_UNDER_TEST" in os.environ, reason="mutmut's trampolines add call frames")
def test_implausible_input_warnings_point_at_the_caller():
    x = FB.copy()
    x[1, 2] = 1e300  # outside the range the model can compute
    ref = fm.simulate_four_bar(FB[0])
    targets = {k: ref[k] for k in FB_KEYS}
    with pytest.warns(fm.mechanics.ImplausibleInputWarning) as rec:
        fm.simulate_four_bar(x)
    assert rec[0].filename == __file__
    with pytest.warns(fm.mechanics.ImplausibleInputWarning) as rec:
        four_bar_errors(x, None, targets)
    assert rec[0].filename == __file__
