"""The fused kernels' compiled small linear algebra against its numpy specification.

``end_mass_modes`` replaces ``beam.axial_modes_with_end_mass`` (batched LAPACK) and the modal
rows the slider-crank takes from it; ``_not_pd`` replaces ``eigvalsh(K)[0] <= 0`` of
``mechanics._link.buckling``. Eigenvalues agree to rounding, mode shapes up to their sign (which
LAPACK leaves arbitrary too), decisions exactly, also next to the decision's boundary.
"""

import warnings

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics import beam
from flexmech_problems.mechanics._fused_linalg import _not_pd, end_mass_modes
from flexmech_problems.mechanics._fused_slider_crank import FUSED_KEYS, slider_crank_errors


@pytest.mark.parametrize("n_el", [2, 3, 5, 8])
def test_end_mass_modes_match_the_lapack_specification(n_el):
    rng = np.random.default_rng(n_el)
    # no end mass, the slider-crank's range (~0.1-10) and far beyond it on both sides
    mu = np.concatenate([[0.0, 1e-8, 1e-3, 1.0, 1e3, 1e6], 10.0 ** rng.uniform(-2, 2, 60)])
    vals, aload, end_a, mid_a = end_mass_modes(n_el, mu)
    ref_vals, phi = beam.axial_modes_with_end_mass(n_el, mu)
    np.testing.assert_allclose(vals, ref_vals, rtol=1e-13, atol=0)
    assert np.all(np.diff(vals, axis=1) > 0)  # ascending, as eigh
    lm = beam.link_matrices(n_el)
    # the same rows from the numpy shapes, as mechanics.slider_crank builds them
    ref_load = np.einsum("ki,nim->nkm", lm.axial_load, phi)
    ref_end = phi[:, -1, :]
    ref_mid = lm.axial_at(0.5) @ phi - 0.5 * phi[:, -1, :]
    s = np.sign(end_a * ref_end)  # each mode's sign (the end entry of a held link's mode is not 0)
    assert np.all(s != 0)
    scale = np.abs(phi).max(axis=1)  # (N, n): every entry against the size of its mode
    for got, ref, sc in ((end_a * s, ref_end, scale), (mid_a * s, ref_mid, scale),
                         (aload * s[:, None, :], ref_load, scale[:, None, :])):
        assert (np.abs(got - ref) / sc).max() < 1e-12


def test_end_mass_modes_solve_the_generalised_eigenproblem():
    # independent of LAPACK: with 2 elements the free DOFs are u(1/2) and u(1), which the outputs
    # give back (end_a = u(1), mid_a = u(1/2) - u(1)/2); they must solve K phi = lam M phi with the
    # end mass in M, mass-normalised
    n_el = 2
    mu = np.array([0.0, 0.37, 2.5, 40.0])
    vals, _, end_a, mid_a = end_mass_modes(n_el, mu)
    lm = beam.link_matrices(n_el)
    shapes = np.stack([mid_a + 0.5 * end_a, end_a], axis=1)  # (N, 2, n)
    k = lm.axial_stiffness[1:, 1:]
    for d in range(mu.size):
        m = lm.axial_mass[1:, 1:].copy()
        m[-1, -1] += mu[d]
        ph = shapes[d]
        np.testing.assert_allclose(ph.T @ m @ ph, np.eye(2), atol=1e-14)
        np.testing.assert_allclose(k @ ph, m @ ph * vals[d], rtol=0, atol=1e-13 * vals[d].max())


def test_not_pd_decides_as_the_lowest_eigenvalue():
    rng = np.random.default_rng(5)
    n_same = 0
    for size in (1, 2, 4, 6):
        for _ in range(300):
            q, _ = np.linalg.qr(rng.standard_normal((size, size)))
            lam = rng.uniform(0.1, 10.0, size) * 10.0 ** rng.integers(-3, 4)
            # the lowest eigenvalue a small fraction of the largest, either sign (near the boundary)
            lam[0] = rng.choice([-1.0, 1.0]) * lam.max() * 10.0 ** rng.uniform(-9, 0)
            k = (q * lam) @ q.T
            k = 0.5 * (k + k.T)
            ref = np.linalg.eigvalsh(k)[0] <= 0.0
            assert _not_pd(k.copy()) == ref
            n_same += 1
    assert n_same == 1200
    # a non-finite matrix is not decided (masked later as not finite), as eigvalsh's NaN <= 0
    for bad in (np.nan, np.inf, -np.inf):
        k = np.eye(4)
        k[2, 1] = k[1, 2] = bad
        assert not _not_pd(k)
    assert _not_pd(np.diag([1.0, 0.0, 2.0]))  # semi-definite buckles, as eigvalsh's 0 <= 0


def _reason(x, **opts):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fm.simulate_slider_crank(x, None, **opts)["reason"]


def test_buckling_decisions_next_to_the_boundary_equal_the_reference():
    # designs of the paper's box bracketing the buckling boundary to 6e-11 of the segment from a
    # buckling to a sound design, by bisection on the numpy reference: the fused kernel (Cholesky)
    # masks the same ones as the reference (eigvalsh at the worst instant). These boundaries lie
    # at a first-mode ratio of about 1 - 2e-4: the definiteness test decides them, not ratio >= 1
    p = fm.get_problem("slider-crank-combined")
    rng = np.random.default_rng(8)
    x = p.xl + (p.xu - p.xl) * rng.random((400, 6))
    why = _reason(x)
    buck = np.char.startswith(why.astype(str), "rod buckles")
    ok = why == ""
    a, b = x[buck][:6], x[ok][:6]  # pairs: a buckles, b does not
    assert a.shape[0] == 6 and b.shape[0] == 6
    lo, hi = np.zeros(6), np.ones(6)  # along a + s (b - a): s = lo buckles, s = hi does not
    for _ in range(34):
        mid = 0.5 * (lo + hi)
        r = _reason(a + mid[:, None] * (b - a))
        bk = np.char.startswith(r.astype(str), "rod buckles")
        lo = np.where(bk, mid, lo)
        hi = np.where(bk, hi, mid)
    ends = np.concatenate([a + lo[:, None] * (b - a), a + hi[:, None] * (b - a)])
    ref_t = fm.simulate_slider_crank(np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0]), None)
    out = slider_crank_errors(ends, None, {k: ref_t[k] for k in FUSED_KEYS})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = fm.simulate_slider_crank(ends, None)
    np.testing.assert_array_equal(out["valid"], ref["valid"])
    r = ref["reason"].astype(str)
    # the brackets are real: buckled on one side, other kinds of rejection do not hide it
    assert np.char.startswith(r[:6], "rod buckles").all() and not np.char.startswith(r[6:], "rod buckles").any()
