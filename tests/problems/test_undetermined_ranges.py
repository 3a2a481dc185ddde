"""What a slider-crank target leaves free, against ranges derived by hand from the Table II box.

With the paper preset the responses fix l2, l3 and K = E h^2 / rho (docs/well_posed.md): over
the box rho in [2000, 3000] kg/m^3, E in [65, 75] GPa, h in [1, 2] mm, a in [20, 30] mm, the
designs with the same K span closed-form intervals (each variable's extreme is reached with the
others at a bound). The full model also fixes E / rho and rho h a: one direction is left,
rho and E up by a factor k and a down by k, with k bounded by the three boxes.
"""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems._identifiability import (
    _exact_null,
    direction_text,
    equivalent_designs,
    identifiability,
    response_jacobian,
    scaling_groups,
    undetermined_ranges,
    undetermined_text,
)

X = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
RHO, E, H, A = (2000.0, 3000.0), (65e9, 75e9), (1.0, 2.0), (20.0, 30.0)


@pytest.fixture(scope="module")
def paper():
    return fm.get_problem("slider-crank-combined")


@pytest.fixture(scope="module")
def full():
    return fm.SliderCrankSynthesis()


def _paper_ranges(x):
    k = x[3] * x[4] ** 2 / x[2]  # E h^2 / rho
    h = (max(H[0], np.sqrt(k * RHO[0] / E[1])), min(H[1], np.sqrt(k * RHO[1] / E[0])))
    rho = (max(RHO[0], E[0] * H[0] ** 2 / k), min(RHO[1], E[1] * H[1] ** 2 / k))
    e = (max(E[0], k * RHO[0] / H[1] ** 2), min(E[1], k * RHO[1] / H[0] ** 2))
    return {"rho": rho, "E": e, "h": h, "a": A}


@pytest.mark.parametrize("x", [X, np.array([30.0, 420.0, 2100.0, 74e9, 1.1, 29.0]),
                               np.array([70.0, 250.0, 2950.0, 66e9, 1.95, 20.5])])
def test_paper_preset_ranges_match_the_hand_derivation(paper, x):
    got = undetermined_ranges(paper, x)
    want = _paper_ranges(x)
    assert set(got) == set(want)
    for name, (lo, hi) in want.items():
        np.testing.assert_allclose(got[name], (lo, hi), rtol=1e-9, err_msg=name)


def test_full_model_leaves_one_direction(full):
    got = undetermined_ranges(full, X)
    k_lo = max(RHO[0] / X[2], E[0] / X[3], X[5] / A[1])
    k_hi = min(RHO[1] / X[2], E[1] / X[3], X[5] / A[0])
    assert set(got) == {"rho", "E", "a"}  # l2, l3 and h are fixed
    np.testing.assert_allclose(got["rho"], (X[2] * k_lo, X[2] * k_hi), rtol=1e-9)
    np.testing.assert_allclose(got["E"], (X[3] * k_lo, X[3] * k_hi), rtol=1e-9)
    np.testing.assert_allclose(got["a"], (X[5] / k_hi, X[5] / k_lo), rtol=1e-9)


def test_ranges_are_empty_outside_the_box_and_for_the_four_bar(paper):
    assert undetermined_ranges(paper, X * np.array([1, 1, 1, 1, 1, 2.0])) == {}  # a = 48 mm > 30
    assert undetermined_ranges(paper, X * np.array([1, 1, 0.5, 1, 1, 1])) == {}  # rho below 2000
    fb = fm.get_problem("four-bar-combined")
    assert undetermined_ranges(fb, [285, 100, 250, 250]) == {}
    assert undetermined_text(fb, [285, 100, 250, 250]) == []


def test_equivalent_designs_fill_the_hand_ranges(paper):
    eq = equivalent_designs(paper, X, n=400, seed=3)
    assert eq.shape == (400, 6)
    assert np.all(eq >= paper.xl) and np.all(eq <= paper.xu)
    np.testing.assert_allclose(eq[:, 3] * eq[:, 4] ** 2 / eq[:, 2], X[3] * X[4] ** 2 / X[2], rtol=1e-12)
    np.testing.assert_allclose(eq[:, :2], np.broadcast_to(X[:2], (400, 2)), rtol=1e-12)
    want = _paper_ranges(X)
    for j, name in ((2, "rho"), (3, "E"), (4, "h"), (5, "a")):
        lo, hi = want[name]
        # 400 uniform draws over a 3-D polytope reach within 10 % of each extent's ends
        assert eq[:, j].min() < lo + 0.1 * (hi - lo) and eq[:, j].max() > hi - 0.1 * (hi - lo), name
    assert len(equivalent_designs(paper, X, n=7, seed=0)) == 7
    np.testing.assert_array_equal(equivalent_designs(paper, X, n=7, seed=0), equivalent_designs(paper, X, n=7, seed=0))
    assert not np.array_equal(equivalent_designs(paper, X, n=7, seed=0), equivalent_designs(paper, X, n=7, seed=1))


def test_equivalent_designs_errors_and_the_identifiable_case(paper):
    with pytest.raises(ValueError, match=r"lies outside the problem's bounds"):
        equivalent_designs(paper, X * np.array([1, 1, 1, 1, 1, 2.0]))
    with pytest.raises(ValueError, match="n must be a positive integer; got 0"):
        equivalent_designs(paper, X, n=0)
    fb = fm.get_problem("four-bar-combined")
    np.testing.assert_array_equal(equivalent_designs(fb, [285, 100, 250, 250]), [[285, 100, 250, 250]])


def test_bad_designs_name_the_variables(paper):
    with pytest.raises(ValueError) as info:
        undetermined_ranges(paper, [1.0, 2.0, 3.0])
    assert str(info.value) == "x must have 6 values (l2, l3, rho, E, h, a); got 3"
    for bad in ([50, 350, -2660, 71e9, 1.5, 24], [50, 350, 2660, 71e9, 0.0, 24], [50, 350, np.nan, 71e9, 1.5, 24],
                [50, 350, 2660, np.inf, 1.5, 24]):
        with pytest.raises(ValueError) as info:
            response_jacobian(paper, bad)
        assert str(info.value) == ("x must be finite and > 0 in every variable (log space); got "
                                   f"{np.asarray(bad, float).tolist()}")


def test_direction_text_signs_and_threshold():
    assert direction_text(("a", "b", "c"), [-0.7, 0.7, 0.01]) == "+0.70 ln a -0.70 ln b"
    assert direction_text(("a", "b", "c"), [0.2, -0.9, 0.06]) == "-0.20 ln a +0.90 ln b -0.06 ln c"
    assert direction_text(("a", "b"), [0.5, 0.04], tol=0.03) == "+0.50 ln a +0.04 ln b"


def test_response_jacobian_against_a_plain_central_difference(full):
    """The 4-point stencil of `response_jacobian` against a 2-point central difference at a
    smaller step (1e-4 against 2.5e-4 in ln x; they agree to ~1e-6 of the scale)."""
    jac = response_jacobian(full, X)
    target = full._target_on_grid
    h = 1e-4
    cols = []
    for j in range(6):
        zp, zm = np.log(X).copy(), np.log(X).copy()
        zp[j] += h
        zm[j] -= h
        r = full.responses(np.exp(np.vstack([zp, zm])))
        col = []
        for term in full.terms:
            key = full.catalog[term].key
            rng = np.ptp(np.asarray(target[key]), axis=0)
            rng = np.where(rng > 0, rng, 1.0)
            v = np.asarray(r[key]) / rng
            col.append(((v[0] - v[1]) / (2 * h)).ravel())
        cols.append(np.concatenate(col))
    ref = np.stack(cols, axis=1)
    assert jac.shape == ref.shape
    np.testing.assert_allclose(jac, ref, rtol=0, atol=1e-5 * np.abs(ref).max())


def test_numerical_labels_for_nearly_null_directions(full):
    """At rtol above the full model's smallest determined singular value (~1.2e-5) that
    direction is reported as numerically undetermined, beside the exact groups, and it is
    orthogonal to the exact invariance."""
    idn = identifiability(full, X, rtol=1e-4)
    assert idn.rank == 4
    exact_labels = [g for g, _ in scaling_groups(full)]
    assert list(idn.groups[: len(exact_labels)]) == exact_labels
    extra = idn.groups[len(exact_labels):]
    assert len(extra) == 1 and extra[0].startswith("numerical: ") and extra[0].endswith(" nearly undetermined")
    _, exact = _exact_null(full)
    assert exact.shape == (1, 6)
    # the numerical null space (2-D) contains the exact direction
    np.testing.assert_allclose(np.linalg.norm(idn.null_directions @ exact.T), 1.0, atol=1e-6)
    assert identifiability(full, X).groups == tuple(exact_labels)
