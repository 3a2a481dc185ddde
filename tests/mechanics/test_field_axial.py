"""The modal integrals of the field's own axial inertia (``_field_axial``) and of the exact
moment (``_field_lever``) against a dense sampling of the bending and axial bases, and their
sums' independence of the batch."""

from __future__ import annotations

import numpy as np
import pytest

from flexmech_problems.mechanics import beam
from flexmech_problems.mechanics._field_axial import field_axial_load, field_axial_tensor
from flexmech_problems.mechanics._field_lever import _cubic, lever_tables


def _sampled(n_el, n=20001):
    """psi, phi (n, m) and S(x) (n, m, m) on a fine grid, S by the trapezoid rule of psi' (the
    derivative by central differences of ``bending_at``): independent of the Gauss tables."""
    bb, ab, lm = beam.bending_basis(n_el), beam.axial_basis_fixed(n_el), beam.link_matrices(n_el)
    x = np.linspace(0.0, 1.0, n)
    psi = np.array([lm.bending_at(v) @ bb.shapes for v in x])
    phi = np.array([lm.axial_at(v) @ ab.shapes for v in x])
    dpsi = np.gradient(psi, x, axis=0, edge_order=2)
    prod = dpsi[:, :, None] * dpsi[:, None, :]
    s = np.concatenate([np.zeros((1,) + prod.shape[1:]),
                        np.cumsum(0.5 * (prod[1:] + prod[:-1]) * np.diff(x)[:, None, None], axis=0)])
    return x, psi, phi, s


@pytest.mark.parametrize("n_el", [2, 3])
def test_tensors_match_a_dense_sampling(n_el):
    x, psi, phi, s = _sampled(n_el)
    trap = lambda f: np.trapezoid(f, x, axis=0)  # noqa: E731
    t_ref = trap(psi[:, :, None, None] * s[:, None])
    t = field_axial_tensor(n_el)
    # the sampled S carries the slope's kinks at the nodes to O(dx^2): 1e-6 of the largest entry
    assert np.abs(t - t_ref).max() < 1e-6 * np.abs(t_ref).max()
    tab = lever_tables(n_el)
    shift = x[:, None, None] * s[-1][None] - s
    assert np.abs(tab.a - trap(phi[:, :, None] * phi[:, None, :])).max() < 1e-6
    assert np.abs(tab.c - trap(psi[:, :, None] * phi[:, None, :])).max() < 1e-6
    kb_ref, ka_ref = trap(psi[:, :, None, None] * shift[:, None]), trap(phi[:, :, None, None] * shift[:, None])
    assert np.abs(tab.kb - kb_ref).max() < 1e-6 * np.abs(kb_ref).max()
    assert np.abs(tab.ka - ka_ref).max() < 1e-6 * np.abs(ka_ref).max()


def test_field_axial_load_is_the_quadrature_and_independent_of_the_batch():
    rng = np.random.default_rng(7)
    n_el, n_t, n = 2, 5, 6
    t = field_axial_tensor(n_el)
    mb = t.shape[0]
    q, qd = rng.normal(size=(n_t, mb, n)), rng.normal(size=(n_t, mb, n))
    om, al, length = rng.normal(size=(n_t, n)), rng.normal(size=(n_t, n)), rng.uniform(0.1, 0.3, n)
    out = field_axial_load(t, q, qd, om, al, length)
    ref = -np.einsum("acb,tan,tbn->tcn", t, 2 * om[:, None] * qd + al[:, None] * q, q) / length
    assert np.allclose(out, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    for i in range(n):  # each design alone gives its bits in the batch
        alone = field_axial_load(t, q[..., i:i + 1], qd[..., i:i + 1], om[:, i:i + 1], al[:, i:i + 1], length[i:i + 1])
        assert np.array_equal(alone[..., 0], out[..., i])
    cub = _cubic(lever_tables(n_el).kb, q, qd, q)
    assert np.array_equal(_cubic(lever_tables(n_el).kb, q[..., :1], qd[..., :1], q[..., :1])[..., 0], cub[..., 0])
