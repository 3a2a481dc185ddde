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

__all__ = ["field_axial_tensor", "field_axial_load", "contract"]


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


def _contract_py(t3, x, z, out):  # pragma: no mutate block (compiled by numba)
    # out[t, c, j] = sum_a x[t, a, j] sum_b t3[a, c, b] z[t, b, j], in this order for every design
    # (design innermost: the compiler vectorises across designs, each lane's sums the same)
    n_t, na, n = x.shape
    nc, nb = t3.shape[1], t3.shape[2]
    inner = np.empty(n)
    for t in range(n_t):
        for c in range(nc):
            for j in range(n):
                out[t, c, j] = 0.0
            for a in range(na):
                for j in range(n):
                    inner[j] = 0.0
                for b in range(nb):
                    v = t3[a, c, b]
                    if v == 0.0:
                        continue
                    for j in range(n):
                        inner[j] += v * z[t, b, j]
                for j in range(n):
                    out[t, c, j] += x[t, a, j] * inner[j]
    return 0


try:  # compiled: the cubic sums are mb^3 per time and design (4096 at 8 elements)
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]
_contract_kernel = _numba.njit(cache=True)(_contract_py) if _numba is not None else _contract_py


def contract(t3, x, z):
    """``out[:, c] = sum_a x[:, a] sum_b t3[a, c, b] z[:, b]`` of modal states (n_t, m, N), (n_t, nc, N);
    the sums in a fixed order per design, so that a design's result does not depend on its batch."""
    x, z = np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(z, dtype=float)
    out = np.empty((x.shape[0], t3.shape[1], x.shape[2]))
    _contract_kernel(np.ascontiguousarray(t3, dtype=float), x, z, out)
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

    The sums run in a fixed order (a compiled loop, not BLAS), so that a design's result does not
    depend on the batch it is simulated in.
    """
    rate = 2.0 * omega[:, None] * qd + alpha[:, None] * q
    return -contract(tensor, rate, q) / length
