"""A link that is never in compression over the output grid has an infinite buckling safety
factor; that is a real value, not an overflow, so such a design stays valid (it used to be
masked as "not finite" on grids shorter than the part of the cycle where a link is compressed)."""

import numpy as np
import pytest

import flexmech_problems as fm

SHORT = np.linspace(0.0, 0.02, 21)  # 0.02 s: under a tenth of a crank turn at 26.18 rad/s


@pytest.mark.parametrize("coupling", ["substructured", "coupled"])
def test_four_bar_on_a_short_grid_is_valid_with_an_infinite_safety(coupling):
    r = fm.simulate_four_bar([285, 100, 250, 250], SHORT, coupling=coupling)
    assert bool(r.valid), r.reason
    safety = [float(r[f"{k}_buckling_safety"]) for k in ("coupler", "follower")]
    assert np.isinf(safety).any() and np.isfinite(r["coupler_midpoint_deflection"]).all()
    # the responses on the short grid are those of the full run at the same times
    full = fm.simulate_four_bar([285, 100, 250, 250], np.linspace(0.0, 0.48, 481), coupling=coupling)
    np.testing.assert_allclose(r["coupler_midpoint"], full["coupler_midpoint"][:21], rtol=0, atol=1e-9)  # m; the two grids differ in their last steps only


def test_slider_crank_on_a_short_grid_is_valid_with_an_infinite_safety():
    r = fm.simulate_slider_crank([50, 350, 2660, 71e9, 1.5, 24], SHORT)
    assert bool(r.valid), r.reason
    assert np.isinf(float(r["rod_buckling_safety"]))
    assert np.isfinite(r["slider_velocity"]).all()


def test_a_nan_safety_still_masks_the_design():
    from flexmech_problems.mechanics._grid import finish

    part = {"rod_buckling_safety": np.array([np.inf, np.nan]), "x": np.zeros((2, 3))}
    out = finish([part], np.arange(3.0), np.array([True, True]), np.array(["", ""], dtype=object),
                 np.zeros((2, 1)), single=False)
    assert out["valid"].tolist() == [True, False]
