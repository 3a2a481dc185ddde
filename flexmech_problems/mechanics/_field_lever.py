"""What the exact pointwise moment of a flexible link's inertia adds to ``_field_inertia``'s.

``_field_inertia.link_loads`` takes the moment about the start pin of the field's acceleration
``a`` with the lever ``x_hat L e + w n`` (plus the moved chord's ``x_hat dd`` on the rigid-body
inertia), the lever's axial acceleration that of the rigid link. The exact moment
``int (r - r_s) x a dm``, ``r - r_s = x_hat (L e + dd) + u e + w n`` (``u`` the axial modes plus
the bent link's shift ``u2``), adds

* the joints' part of the lever's axial acceleration, ``-int w (a0x + a1x x_hat)``;
* the axial field's part of it, ``-int w (u'' - omega^2 u)``;
* the moved chord's arm on the field's acceleration, ``int x_hat (de a_n - dn a_e)``;
* the arm ``u e``: ``int u (t0 + t1 x_hat + a_n)``,

with ``a_e = u'' - 2 omega w' - alpha w - omega^2 u``, ``a_n = w'' + 2 omega u' + alpha u -
omega^2 w`` (primes: time rates). With the geometric stiffness of the field's own axial inertia
(``_field_axial``) it is this torque whose work balances the kinetic plus strain energy
(docs/validation.md, section 6). Products of ``u2`` with itself (fourth order in the bending
field) are left out (measured there).

Modal integrals only: ``A = int phi phi``, ``C = int psi phi`` and the cubic forms
``int psi_a (x_hat S1 - S(x_hat))_bc``, ``int phi_i (x_hat S1 - S(x_hat))_bc`` (``S`` as
``_field_axial``), precomputed per element count and summed in a fixed order.
"""

from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import numpy as np

from . import beam
from ._field_axial import contract
from ._link import combine

__all__ = ["lever_tables", "exact_moment"]


@lru_cache(maxsize=None)
def lever_tables(n_el: int) -> SimpleNamespace:
    """The modal integrals of a link of ``n_el`` elements (8 Gauss points per element: exact)."""
    bb, ab, lm = beam.bending_basis(n_el), beam.axial_basis_fixed(n_el), beam.link_matrices(n_el)
    mb, ma = bb.shapes.shape[1], ab.shapes.shape[1]
    le = 1.0 / n_el
    gx, gw = np.polynomial.legendre.leggauss(8)
    gx, gw = 0.5 * (gx + 1.0), 0.5 * gw
    s1 = bb.shapes.T @ lm.geometric[0] @ bb.shapes
    a = np.zeros((ma, ma))
    c = np.zeros((mb, ma))
    kb = np.zeros((mb, mb, mb))
    ka = np.zeros((ma, mb, mb))
    for e in range(n_el):
        _, tr = beam.element_shape_functions(gx, le)
        for g, xi in enumerate(gx):
            x_hat, weight = (e + xi) * le, gw[g] * le
            row = np.zeros(bb.shapes.shape[0])
            row[2 * e : 2 * e + 4] = tr[0, g]
            psi = row @ bb.shapes
            phi = lm.axial_at(x_hat) @ ab.shapes
            shift = x_hat * s1 - bb.shapes.T @ beam._slope_square_integral(n_el, x_hat) @ bb.shapes
            a += weight * np.outer(phi, phi)
            c += weight * np.outer(psi, phi)
            kb += weight * psi[:, None, None] * shift[None]
            ka += weight * phi[:, None, None] * shift[None]
    return SimpleNamespace(a=a, c=c, kb=0.5 * (kb + kb.transpose(0, 2, 1)), ka=0.5 * (ka + ka.transpose(0, 2, 1)))


def _bilinear(mat, x, y):
    """``sum_ij mat[i, j] x_i y_j`` of modal states (n_t, m, N), in a fixed order."""
    acc = np.zeros_like(x[:, 0])
    for i in range(x.shape[1]):
        acc = acc + x[:, i] * combine(mat[i], y)
    return acc


def _cubic(tensor, x, y, z):
    """``sum_abc tensor[a, b, c] x_a y_b z_c`` (fixed order; ``_field_axial.contract``)."""
    return _dot(contract(tensor, x, z), y)


def _dot(inner, y):
    """``sum_b inner[:, b] y[:, b]`` (fixed order)."""
    acc = np.zeros_like(inner[:, 0])
    for b in range(inner.shape[1]):
        acc = acc + y[:, b] * inner[:, b]
    return acc


def exact_moment(tables, length, omega, alpha, acc, rigid, bending, axial, rel, terms, bb, ab):
    """The moment about the start pin per unit mass (m^2/s^2, (n_t, N)) that the exact pointwise
    moment adds to ``link_loads``'s (multiply by ``rho A L``).

    ``acc`` the chord's acceleration coefficients ``t0, t1, a0, a1`` (m/s^2), ``rigid`` the
    rigid link's ``a0, a1``; ``bending``, ``axial`` ``(q, q', q'')`` (n_t, m, N); ``rel``
    ``(dd . e, dd . n)`` (m); ``terms`` ``(w0, w1, wd1, a0, a1, ad1, add1, an1)`` as
    ``_field_inertia.field_inertia`` forms them (``int x_hat^k`` of ``w``, ``u`` and their rates).
    """
    qb, qdb, qddb = bending
    qa, qda, qdda = axial
    w0, w1, wd1, a0, a1, an1, add1 = terms
    de, dn = rel
    om2 = omega**2
    inv = 1.0 / length
    # the joints' part of the lever's axial acceleration
    out = -((acc["a0"] - rigid["a0"]) * w0 + (acc["a1"] - rigid["a1"]) * w1)
    # int w u, int w u'' (u = axial modes + u2)
    # the cubic forms are symmetric in their last two indices: sum K_abc x_a y_b z_c is
    # contract(K, x, y) . z as well as contract(K, x, z) . y, so the contractions are shared
    kb_qq = contract(tables.kb, qb, qb)
    ka_qaq = contract(tables.ka, qa, qb)
    w_u = _bilinear(tables.c, qb, qa) + 0.5 * inv * _dot(kb_qq, qb)
    w_udd = _bilinear(tables.c, qb, qdda) + inv * (_cubic(tables.kb, qb, qdb, qdb) + _dot(kb_qq, qddb))
    out = out - w_udd + om2 * w_u
    # the moved chord's arm on the field's acceleration
    w1dd = combine(bb.load[1], qddb)
    ae1 = add1 - om2 * a1 - 2.0 * omega * wd1 - alpha * w1
    out = out + de * (an1 + w1dd) - dn * ae1
    # the arm u e: int u (t0 + t1 x_hat + w'' + 2 omega u' + alpha u - omega^2 w), u2 u2 left out
    u_wdd = _bilinear(tables.c, qddb, qa) + 0.5 * inv * _cubic(tables.kb, qddb, qb, qb)
    u_ud = _bilinear(tables.a, qa, qda) + inv * _dot(ka_qaq, qdb) + 0.5 * inv * _cubic(tables.ka, qda, qb, qb)
    u_u = _bilinear(tables.a, qa, qa) + inv * _dot(ka_qaq, qb)
    out = out + acc["t0"] * a0 + acc["t1"] * a1 + u_wdd - om2 * w_u + 2.0 * omega * u_ud + alpha * u_u
    return out
