"""The tapered (per-element thickness) rod of simulate_slider_crank: uniform limit, a stepped
beam's frequency against its exact (transfer-matrix) solution, mass, bad input."""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics._tapered import element_matrices
from flexmech_problems.mechanics.beam import link_matrices
from flexmech_problems.problems.registry import PAPER_MODEL

PAPER = dict(PAPER_MODEL, slider="kinematic")
X = np.array([[50, 350, 2660, 71e9, 1.5, 24], [60, 400, 2400, 70e9, 1.2, 28], [30, 250, 2900, 66e9, 1.9, 21]], float)


def _worst(a, b):
    """Largest difference over every float response, relative to that response's largest value."""
    worst = 0.0
    for k in a.keys():
        va, vb = np.asarray(a[k]), np.asarray(b[k])
        if va.dtype.kind != "f":
            continue
        assert va.shape == vb.shape, k
        scale = np.nanmax(np.abs(va)) or 1.0
        worst = max(worst, float(np.nanmax(np.abs(va - vb)) / scale))
    return worst


def test_element_matrices_sum_to_the_link_matrices():
    for n in (2, 5):
        em, lm = element_matrices(n), link_matrices(n)
        for key, total in (("mass", lm.mass), ("stiffness", lm.stiffness), ("geometric", lm.geometric),
                           ("bending_load", lm.bending_load), ("axial_mass", lm.axial_mass),
                           ("axial_stiffness", lm.axial_stiffness), ("axial_load", lm.axial_load)):
            np.testing.assert_allclose(em[key].sum(axis=0), total, rtol=0, atol=1e-13)


@pytest.mark.parametrize("n", [2, 4])
@pytest.mark.parametrize("rotating_frame", [False, True])
def test_uniform_thickness_equals_the_scalar_rod(n, rotating_frame):
    opts = dict(PAPER, n_elements=n, rotating_frame=rotating_frame)
    a = fm.simulate_slider_crank(X, **opts)
    b = fm.simulate_slider_crank(X, rod_thickness=np.repeat(X[:, 4:5], n, axis=1), **opts)
    # two routes to the same modes (the shared basis, a batched Cholesky per design): 1e-12 apart
    # under OpenBLAS's SkylakeX kernels, 2.2e-12 under its Haswell ones (tests/_rounding.py)
    assert _worst(a, b) < 1e-11
    np.testing.assert_array_equal(a.valid, b.valid)


def test_uniform_thickness_on_a_fine_mesh():
    # 8 elements: the lowest eigenvalue of either path carries ~1e-11 of rounding (the stiffness
    # matrix's condition number grows as n^4); the two routes (scipy's sygvd for the shared basis,
    # a batched Cholesky here) agree to that, not to 1e-12
    opts = dict(PAPER, n_elements=8)
    a = fm.simulate_slider_crank(X, **opts)
    b = fm.simulate_slider_crank(X, rod_thickness=np.repeat(X[:, 4:5], 8, axis=1), **opts)
    assert _worst(a, b) < 1e-10


def _exact_first_frequency(h_el, rho, e_mod, width, length):
    """First bending frequency (Hz) of a pinned-pinned stepped beam, exact Euler-Bernoulli: each
    uniform step's closed-form solution (Krylov functions) chained by transfer matrices of
    ``[w, w', M, V]``, and the lowest root of the pinned end conditions' determinant (brentq).
    Independent of the finite elements (no shape functions, no mesh)."""
    from scipy.optimize import brentq

    h = np.asarray(h_el, dtype=float) * 1e-3
    seg = length / len(h)

    def det(omega):
        t = np.eye(4)
        for hi in h:
            area, ei = hi * width, e_mod * width * hi**3 / 12
            b = (rho * area * omega**2 / ei) ** 0.25
            x = b * seg
            S, T = (np.cosh(x) + np.cos(x)) / 2, (np.sinh(x) + np.sin(x)) / 2
            U, V = (np.cosh(x) - np.cos(x)) / 2, (np.sinh(x) - np.sin(x)) / 2
            step = np.array([[S, T / b, U / (ei * b**2), V / (ei * b**3)],
                             [b * V, S, T / (ei * b), U / (ei * b**2)],
                             [ei * b**2 * U, ei * b * V, S, T / b],
                             [ei * b**3 * T, ei * b**2 * U, b * V, S]])
            t = step @ t
        # start: w = M = 0 (pinned), unknowns theta_0 and V_0; end: w = M = 0
        return np.linalg.det(t[np.ix_([0, 2], [1, 3])])

    grid = np.linspace(2 * np.pi * 5, 2 * np.pi * 100, 400)
    vals = [det(w) for w in grid]
    i = next(i for i in range(len(grid) - 1) if np.sign(vals[i]) != np.sign(vals[i + 1]))
    return brentq(det, grid[i], grid[i + 1], xtol=1e-12, rtol=1e-14) / (2 * np.pi)


@pytest.mark.parametrize("profile", [np.linspace(1.0, 2.0, 8), np.array([0.8, 1.2, 1.8, 2.2, 2.2, 1.8, 1.2, 0.8])])
def test_stepped_beam_first_frequency_against_the_exact_solution(profile):
    design = np.array([50, 350, 2660, 71e9, 1.5, 24], float)
    exact = _exact_first_frequency(profile, 2660.0, 71e9, 24e-3, 0.350)
    freqs = []
    for split in (1, 2, 4):  # the same steps, each cut into `split` elements: mesh convergence
        h = np.repeat(profile, split)
        r = fm.simulate_slider_crank(design, rod_thickness=h, **dict(PAPER, n_elements=h.size))
        freqs.append(float(r["bending_frequencies"][0]))
    errors = [abs(f / exact - 1) for f in freqs]
    assert errors[-1] < 1e-6, (freqs, exact)
    assert errors[0] > errors[-1]  # converges towards the independent solution
    # and the taper matters: the uniform rod of the mean thickness is far off
    uniform = fm.simulate_slider_crank(np.r_[design[:4], profile.mean(), design[5]], **dict(PAPER, n_elements=8))
    assert abs(float(uniform["bending_frequencies"][0]) / exact - 1) > 1e-3


def test_tapered_mass_is_exact():
    h = np.array([[1.0, 1.5, 2.0, 2.5], [1.2, 1.2, 1.2, 1.8]])
    r = fm.simulate_slider_crank(X[:2], rod_thickness=h, **dict(PAPER, n_elements=4))
    expected = X[:2, 2] * X[:2, 1] * 1e-3 * X[:2, 5] * 1e-3 * h.mean(axis=1) * 1e-3
    np.testing.assert_allclose(r["rod_mass"], expected, rtol=1e-14)


def test_a_design_does_not_depend_on_its_batch_beyond_rounding():
    # the per-design modes come from batched numpy linear algebra (BLAS, einsum), whose
    # summation order may change with the batch: equal to rounding (~1e-11 relative), not bit for
    # bit as the uniform rod's explicit sums are
    rng = np.random.default_rng(3)
    h = 1 + rng.random((5, 4))
    xs = np.repeat(X[:1], 5, axis=0)
    opts = dict(PAPER, n_elements=4)
    batch = fm.simulate_slider_crank(xs, rod_thickness=h, **opts)
    one = fm.simulate_slider_crank(xs[3], rod_thickness=h[3], **opts)
    scale = np.abs(one["rod_midpoint_deflection"]).max()
    np.testing.assert_allclose(batch["rod_midpoint_deflection"][3], one["rod_midpoint_deflection"], rtol=0,
                               atol=1e-10 * scale)


@pytest.mark.parametrize("bad, match", [
    (np.ones((3, 3)), r"shape \(3, 4\)"),
    (np.array([1.0, np.nan, 1.0, 1.0]), r"rod_thickness\[0, 1\] = nan"),
    (np.array([1.0, 1.0, 0.0, 1.0]), r"rod_thickness\[0, 2\] = 0.0 mm"),
])
def test_bad_thickness_is_refused_by_name(bad, match):
    with pytest.raises(ValueError, match=match):
        fm.simulate_slider_crank(X, rod_thickness=bad, **dict(PAPER, n_elements=4))


def test_unsupported_model_options_are_refused():
    with pytest.raises(ValueError, match="rod_thickness .* slider='kinematic' and geometric_stiffness=False"):
        fm.simulate_slider_crank(X[0], rod_thickness=np.ones(2), n_elements=2)
