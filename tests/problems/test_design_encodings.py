"""The design problems' boxes, constraint names and values, encodings and masks, each against
what the docstrings state (lengths in mm, the material column in [0, n_materials)), and the
synthesis problems' behaviour the mutation run found unchecked (masked designs' errors, the
fused kernel on a user's time grid, the paper's list of problems)."""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems._base import INFEASIBLE_ERROR
from flexmech_problems.problems._identifiability import identifiability, undetermined_ranges

MATS = ("S355", "Al-6061-T6")


def test_slider_crank_design_box_and_constraint_names():
    p = fm.SliderCrankDesign(materials=MATS, bounds={"h": (1.0, 3.0)})
    np.testing.assert_array_equal(p.xl, [20.0, 200.0, 0.0, 1.0, 5.0])
    np.testing.assert_array_equal(p.xu, [80.0, 500.0, 2 - 1e-9, 3.0, 40.0])
    assert p.constraint_names[:5] == ("l2 < l3 (Eq. 25)", "stress <= yield / SF", "amplitude <= fatigue / SF",
                                      "buckling safety", "first bending frequency")


@pytest.mark.parametrize("column, why", [(2.0, r"\[0, 2\)"), (-0.5, r"\[0, 2\)")])
def test_slider_crank_design_material_column_out_of_range(column, why):
    p = fm.SliderCrankDesign(materials=MATS)
    with pytest.raises(ValueError, match=rf"^the material column must lie in {why}; got \["):
        p.evaluate(np.array([[50.0, 350.0, column, 1.5, 24.0]]))


def test_slider_crank_design_material_index_in_a_dict():
    p = fm.SliderCrankDesign(materials=MATS)
    with pytest.raises(ValueError, match=r"^material index 2 outside \[0, 2\)$"):
        p.evaluate([{"l2": 50.0, "l3": 350.0, "material": 2, "h": 1.5, "a": 24.0}])
    ok = p.evaluate([{"l2": 50.0, "l3": 350.0, "material": 1.9, "h": 1.5, "a": 24.0}], return_values_of=["F"])
    same = p.evaluate([{"l2": 50.0, "l3": 350.0, "material": "Al-6061-T6", "h": 1.5, "a": 24.0}], return_values_of=["F"])
    np.testing.assert_array_equal(ok, same)


def test_four_bar_design_box_constraints_and_grid():
    t = np.linspace(0.0, 0.24, 61)
    p = fm.FourBarDesign(materials=MATS, t=t)
    lo = [p.box[n][0] for n in p.variables if not n.endswith("material")]
    np.testing.assert_array_equal(np.delete(p.xl, [4, 7]), lo)
    assert p.xl[4] == p.xl[7] == 0.0 and p.xu[4] == p.xu[7] == pytest.approx(2 - 1e-9)
    x = {"l1": 285.0, "l2": 100.0, "l3": 250.0, "l4": 250.0, "coupler_material": "S355", "coupler_h": 1.5,
         "coupler_a": 24.0, "follower_material": "Al-6061-T6", "follower_h": 1.5, "follower_a": 24.0}
    g = p.evaluate([x], return_values_of=["G"])[0]
    s = 285 + 100 + 250 + 250
    np.testing.assert_allclose(g[:3], [(100 + 250 - 285 - 250) / s, (100 + 250 - 285 - 250) / s,
                                       (285 + 100 - 250 - 250) / s], rtol=1e-12)
    r = p.responses([x])
    assert r["coupler_midpoint_deflection"].shape[-1] == 61
    with pytest.raises(ValueError, match=r"^designs must have 10 columns \(l1, l2, l3, l4, coupler_material, "):
        p.responses(np.zeros((1, 9)))  # (pymoo's evaluate refuses the shape before the problem sees it)
    row = np.array([[285.0, 100.0, 250.0, 250.0, 2.0, 1.5, 24.0, 0.5, 1.5, 24.0]])
    with pytest.raises(ValueError, match=r"material"):
        p.evaluate(row)


def test_masked_designs_get_the_infeasible_error_on_both_paths():
    p = fm.get_problem("four-bar-combined")
    X = np.array([[100.0, 300.0, 100.0, 100.0], [285.0, 100.0, 250.0, 250.0]])  # the first does not assemble
    for fused in (True, False):
        p.use_fused = fused
        E = p.evaluate(X, return_values_of=["E"])
        np.testing.assert_array_equal(E[0], np.full(E.shape[1], INFEASIBLE_ERROR))
        assert np.all(E[1] < 1.0)
    p.use_fused = True


def test_the_fused_slider_crank_uses_the_problems_time_grid():
    t = np.linspace(0.0, 0.24, 61)
    X = np.array([[50.0, 350.0, 2660.0, 71e9, 1.5, 24.0], [45.0, 330.0, 2500.0, 70e9, 1.3, 25.0]])
    p = fm.SliderCrankSynthesis(t=t, target=fm.Target.from_design("slider-crank", X[0], t))
    fused = p.evaluate(X, return_values_of=["E"])
    p.use_fused = False
    numpy_path = p.evaluate(X, return_values_of=["E"])
    np.testing.assert_allclose(fused, numpy_path, rtol=1e-12, atol=1e-15)
    assert fused[0].max() < 1e-12 < fused[1].min()


def test_paper_problems_are_listed_by_default_the_others_on_request():
    listed = fm.list_problems()
    assert "slider-crank-combined" in listed and "four-bar-combined" in listed
    assert not any(n.startswith("six-bar") for n in listed)
    assert "six-bar-combined" in fm.list_problems(everything=True)


def test_linkage_multi_objective_takes_two_objectives():
    from flexmech_problems.problems.linkage import LinkageMultiObjective

    p = LinkageMultiObjective("six-bar", ["joint_e_path", "link6_deflection"])
    assert p.n_obj == 2
    with pytest.raises(ValueError):
        LinkageMultiObjective("six-bar", ["joint_e_path"])


def test_identifiability_takes_a_row_and_ranges_at_a_bound():
    paper = fm.get_problem("slider-crank-combined")
    x = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
    assert identifiability(paper, x[None, :]).rank == identifiability(paper, x).rank == 3
    at_bound = x.copy()
    at_bound[5] = 20.0  # a = its lower bound: still inside the box
    assert undetermined_ranges(paper, at_bound)["a"] == pytest.approx((20.0, 30.0))


def test_equivalent_designs_cover_a_wide_box():
    """A box wider than e in some variable: the invariance polytope's extent exceeds 1 in log
    space, and the draws must still reach both ends of it."""
    bounds = {"rho": (500.0, 20000.0), "E": (1e9, 1e12)}
    p = fm.get_problem("slider-crank-combined", bounds=bounds)
    x = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
    eq = p.equivalent_designs(x, n=400, seed=2)
    rho = np.log(eq[:, 2])
    lo, hi = np.log(undetermined_ranges(p, x)["rho"])
    assert hi - lo > 1.0
    assert rho.min() < lo + 0.15 * (hi - lo) and rho.max() > hi - 0.15 * (hi - lo)


def test_constraints_are_clipped_to_the_infeasible_value():
    """A ratio of absurd lengths gives a huge but finite G; the problems clip every constraint to
    +-INFEASIBLE_ERROR (1e3) so that a violation stays a finite, comparable number."""
    import warnings

    p = fm.get_problem("slider-crank-combined")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the implausible-input warning of the 1e6 mm crank
        G = p.evaluate(np.array([[1e6, 1e-1, 2660.0, 71e9, 1.5, 24.0]]), return_values_of=["G"])
    assert G[0, 0] == INFEASIBLE_ERROR  # l2 / l3 - 1 = 1e7 without the clip
