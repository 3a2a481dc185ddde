"""What the design problems and the registry promise in their docstrings, checked one by one:
constructor arguments reach the model, names and units are those documented, and every bad
argument gets the error that names it (the mutation run found these unchecked)."""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems import registry
from flexmech_problems.problems.six_bar import SixBarSynthesis

X_SC = np.array([[50.0, 350.0, 2660.0, 71e9, 1.5, 24.0], [40.0, 300.0, 2900.0, 66e9, 1.2, 21.0]])


def test_model_validity_is_the_peak_deflection_over_a_tenth_of_the_length():
    """docs: the peak elastic midpoint deflection over 10 % of the link's length, minus 1."""
    p = fm.SliderCrankSynthesis()
    r = p.responses(X_SC)
    ratios = np.fmax.reduce([np.asarray(v, float) for k, v in r.items() if k.endswith("_deflection_ratio")])
    g = p.evaluate(X_SC, return_values_of=["G"])
    assert p.constraint_names[-1] == "model validity"
    np.testing.assert_allclose(g[:, -1], ratios / 0.1 - 1.0, rtol=1e-12)
    assert np.all(ratios > 0) and np.all(g[:, -1] < 0)


def test_slider_crank_design_arguments_reach_the_model_and_the_limits():
    t = np.linspace(0.0, 0.24, 61)
    p = fm.SliderCrankDesign("error", frequency_ratio=2.0, t=t)
    np.testing.assert_array_equal(p.synthesis_problem.t, t)
    assert p.limits["frequency_ratio"] == 2.0
    assert p.choices == {"material": list(p.materials)}
    x = {"l2": 50.0, "l3": 350.0, "material": "Al-6061-T6", "h": 1.5, "a": 24.0}
    r = p.responses([x])
    g = p.evaluate([x], return_values_of=["G"])
    j = p.constraint_names.index("first bending frequency")
    np.testing.assert_allclose(g[0, j], 2.0 / r["rod_frequency_ratio"][0] - 1.0, rtol=1e-12)


def test_slider_crank_design_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match=r"^materials must name at least one catalogue material$"):
        fm.SliderCrankDesign(materials=())
    with pytest.raises(ValueError) as info:
        fm.SliderCrankDesign(bounds={"l9": (1, 2)})
    assert str(info.value) == "bounds must be a dict with names among l2, l3, h, a; got {'l9': (1, 2)}"
    with pytest.raises(ValueError, match=r"^bounds must be a dict with names among l2, l3, h, a; got \[1, 2\]$"):
        fm.SliderCrankDesign(bounds=[1, 2])
    p = fm.SliderCrankDesign(materials=("S355", "Al-6061-T6"))
    with pytest.raises(ValueError) as info:
        p.evaluate([{"l2": 50.0, "l3": 350.0, "material": "unobtainium", "h": 1.5, "a": 24.0}])
    assert str(info.value) == f"material 'unobtainium' is not among this problem's: {', '.join(p.materials)}"


def test_four_bar_design_units_and_constraint_names_as_documented():
    p = fm.FourBarDesign()
    assert p.units == ("mm", "mm", "mm", "mm", "-", "mm", "mm", "-", "mm", "mm")
    assert len(p.units) == len(p.variables)
    want = ["l2 + l4 < l1 + l3", "l2 + l3 < l1 + l4", "l1 + l2 < l3 + l4"]
    for link in ("coupler", "follower"):
        want += [f"{link} stress <= yield / SF", f"{link} amplitude <= fatigue / SF", f"{link} buckling safety",
                 f"{link} first bending frequency"]
    assert list(p.constraint_names[: len(want)]) == want


def test_six_bar_problems_are_the_six_bar_mechanism():
    p = SixBarSynthesis()
    assert p.mechanism == "six-bar"
    assert fm.get_mechanism(p.mechanism).name == "six-bar"
    q = fm.get_problem("six-bar-combined")
    assert q.mechanism == "six-bar" and type(q) is type(p)


def test_a_problem_provider_serves_its_prefix_and_bad_prefixes_are_refused():
    made = []

    def factory(name, **kwargs):
        made.append(name)
        return fm.get_problem("slider-crank-velocity")

    registry.register_problem_provider("zz-test-", factory)
    try:
        p = fm.get_problem("zz-test-anything")
        assert made == ["zz-test-anything"] and p.synthesis == "velocity"
    finally:
        registry._PROVIDERS.pop("zz-test-", None)
    for bad in ("", None, 3):
        with pytest.raises(ValueError, match=rf"^prefix must be a non-empty string; got {bad!r}$"):
            registry.register_problem_provider(bad, factory)


def test_a_box_the_mechanism_does_not_declare_is_asked_for_by_name():
    from flexmech_problems.problems._base import _require_box

    with pytest.raises(ValueError) as info:
        _require_box(("l1", "x6", "y6"), ("mm", "mm", "mm"), np.array([1.0, np.nan, np.nan]))
    assert str(info.value) == ("bounds: no box for x6 [mm], y6 [mm] (the mechanism declares none); give "
                               "bounds={name: (low, high)} for them")
