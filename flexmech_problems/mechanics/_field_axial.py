"""The geometric stiffness of the bending field's own axial inertia (issue #18, FB4's remainder).

The bending equations' geometric stiffness takes the fixed point's axial force
``N = n0 + n1 x_hat + n2 x_hat^2`` (the rigid link's and the chords' axial inertia). The elastic
field's own axial acceleration ``a_e = u'' - 2 omega w' - alpha w - omega^2 u`` adds the tension
``dN(x_hat) = -rho A L int_x_hat^1 a_e``, which works on the bent link's shortening rate; left
out, that work is a parametric power of non-zero cycle mean (docs/validation.md, section 6,
"FB4's remainder named"). Only its Coriolis and tangential parts ``-2 omega w' - alpha w`` are
taken: in FB4's damped periodic state (zeta 0.1, 0.25 ms, revolutions 3-8) they do
+3.18e-7 + 5.09e-8 J per revolution on the coupler, +1.30e-8 - 1.2e-10 J on the follower, the
parts ``u''`` and ``-omega^2 u`` (axial modes and the bent link's shift u2) at most 6.8e-10 J
(``python docs/scripts/fb4_geometric_axial.py``, its ``axial_table``).

By parts, with ``S_cb(x_hat) = int_0^x_hat psi_c' psi_b'``, the modal force on bending mode ``c``
is ``int dN psi_c' psi_b' q_b dx_hat / (rho A L^2) = -(1/L) int a_e S_cb q_b dx_hat``, for the
kept parts ``(1/L) sum_ab T[a, c, b] (2 omega qd_a + alpha q_a) q_b`` with the precomputed
``T[a, c, b] = int_0^1 psi_a S_cb dx_hat``: a cubic term, taken from the previous pass's state
so that it converges with the fixed point.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import beam

__all__ = ["field_axial_tensor", "field_axial_load"]


@lru_cache(maxsize=None)
def field_axial_tensor(n_el: int) -> np.ndarray:
    """``T[a, c, b] = int_0^1 psi_a(x_hat) S_cb(x_hat) dx_hat`` (nondimensional, (mb, mb, mb)) of the
    mass-normalised bending modes of a link of ``n_el`` elements; symmetric in ``c, b``.

    8 Gauss points per element integrate it exactly: ``psi`` is cubic and ``S`` quintic there.
    """
    bb = beam.bending_basis(n_el)
    le = 1.0 / n_el
    gx, gw = np.polynomial.legendre.leggauss(8)
    gx, gw = 0.5 * (gx + 1.0), 0.5 * gw
    out = np.zeros((bb.shapes.shape[1],) * 3)
    for e in range(n_el):
        _, tr = beam.element_shape_functions(gx, le)
        for g, xi in enumerate(gx):
            row = np.zeros(bb.shapes.shape[0])
            row[2 * e : 2 * e + 4] = tr[0, g]
            psi = row @ bb.shapes
            s = bb.shapes.T @ beam._slope_square_integral(n_el, (e + xi) * le) @ bb.shapes
            out += gw[g] * le * psi[:, None, None] * s[None]
    out = 0.5 * (out + out.transpose(0, 2, 1))  # exactly symmetric in c, b
    out.setflags(write=False)
    return out


def field_axial_load(tensor, q, qd, omega, alpha, length):
    """The modal load (m/s^2, (n_t, mb, N)) of ``dN``'s geometric stiffness on a link's bending
    modes, ``-(1/L) sum_ab T[a, c, b] (2 omega qd_a + alpha q_a) q_b``, to be added to the loads.

    Parameters
    ----------
    tensor : ndarray (mb, mb, mb)
        ``field_axial_tensor(n_el)``.
    q, qd : ndarray (n_t, mb, N)
        The link's bending modal state (m, m/s), mass-normalised as the propagator's.
    omega, alpha : ndarray (n_t, N)
        The link's angular velocity (rad/s) and acceleration (rad/s^2).
    length : ndarray (N,)
        The link's length (m).

    The sums run in a fixed order (explicit products, not BLAS), so that a design's result does
    not depend on the batch it is simulated in.
    """
    mb = q.shape[1]
    rate = [2.0 * omega * qd[:, a] + alpha * q[:, a] for a in range(mb)]
    products = {}
    out = np.empty_like(q)
    for c in range(mb):
        acc = np.zeros_like(q[:, 0])
        for a in range(mb):
            for b in range(mb):
                t = tensor[a, c, b]
                if t == 0.0:
                    continue
                key = (a, b)
                if key not in products:
                    products[key] = rate[a] * q[:, b]
                acc = acc + t * products[key]
        out[:, c] = -acc / length
    return out
