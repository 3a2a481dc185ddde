"""Exact modal propagation with modal damping (Eqs. 18-22), batched over designs.

Each retained mode obeys ``q'' + 2 zeta omega q' + omega^2 q = g(t) - c(t)``: ``g`` is the modal
inertial load of the rigid-body motion (Eq. 22) and ``c = sum_j p_j(t) G_j q`` the optional
geometric-stiffness coupling. Damping built as in Eqs. (18)-(19), ``C = sum_k 2 zeta omega_k
(M phi_k)(M phi_k)^T``, is diagonal in the mass-normalised modal basis, where it is
``2 zeta omega_k``.

**Scheme.** With ``s = -zeta omega + i omega_d`` and ``z = q' - conj(s) q`` every mode is the
scalar ODE ``z' = s z + g - c`` whose solution over one step ``h`` is exact::

    z(h) = e^{sh} z(0) + integral_0^h e^{s(h - tau)} (g - c)(tau) d tau,     q = Im(z) / omega_d

The load ``g`` is smooth (it comes from closed-form kinematics) and is taken as the cubic through
its values at the four grid times around the step, so the integral is exact for it; the coupling
``c`` is taken as the cubic Hermite interpolant of its values and rates at the step ends
(``c' = p' G q + p G q'``, with ``q'`` from the state), in a predictor-corrector (PECE) step. The
stiff modes (the ~850 Hz axial/slider mode, the upper bending modes) are therefore propagated, not
integrated: the step is set by the load, not by the highest frequency. The observed order of the
scheme and the default step are in ``docs/validation.md``.

Two implementations share the weights below: :func:`propagate` (numpy, vectorised over designs,
the reference) and a compiled kernel (numba, one pass per design, the fast path). Tests check they
agree to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Coupling", "interval_weights", "propagate", "propagate_fast"]

# monomial coefficients (in u = tau/h, powers 0..3) of the cubic Lagrange basis on u = -1, 0, 1, 2
_LAGRANGE = np.array(
    [
        [0.0, -2.0, 3.0, -1.0],  # l_{-1} = -u (u - 1)(u - 2) / 6
        [6.0, -3.0, -6.0, 3.0],  # l_0   = (u + 1)(u - 1)(u - 2) / 2
        [0.0, 6.0, 3.0, -3.0],  # l_1   = -(u + 1) u (u - 2) / 2
        [0.0, -1.0, 0.0, 1.0],  # l_2   = (u + 1) u (u - 1) / 6
    ]
) / 6.0
# cubic Hermite basis h00, h10, h01, h11 on [0, 1]
_HERMITE = np.array(
    [
        [1.0, 0.0, -3.0, 2.0],
        [0.0, 1.0, -2.0, 1.0],
        [0.0, 0.0, 3.0, -2.0],
        [0.0, 0.0, -1.0, 1.0],
    ]
)


# the constants of the small-argument series of _moments, per order p = 0..3 (rows): p!, (p + 1)!
# and the divisors n + p + 1 (exact in floating point; complex as the series divides by them)
_SERIES_FACT = np.array([1.0, 1.0, 2.0, 6.0], dtype=complex)[:, None]
_SERIES_DEN = np.array([1.0, 2.0, 6.0, 24.0])[:, None]
_SERIES_DIV = (np.arange(16)[:, None] + np.arange(4)[None, :] + 1).astype(complex)[:, :, None]


def _moments(x: np.ndarray) -> np.ndarray:
    """``I_p(x) = integral_0^1 e^{x (1 - u)} u^p du`` for p = 0..3, shape ``x.shape + (4,)``."""
    x = np.asarray(x, dtype=complex)
    small = np.abs(x) < 0.5
    # forward recurrence I_p = (p I_{p-1} - 1) / x: it amplifies rounding by at most p!/|x|^p (48
    # at |x| = 0.5), harmless
    xl = np.where(small, 1.0, x)
    i_prev = (np.exp(xl) - 1.0) / xl
    rec = [i_prev]
    for p in range(1, 4):
        i_prev = (p * i_prev - 1.0) / xl
        rec.append(i_prev)
    out = np.stack(rec, axis=-1)
    if small.any():
        # series I_p = sum_n x^n p! / (n + p + 1)!  (no cancellation for small |x|; 16 terms reach
        # 0.5^16 / 16! ~ 1e-18 there), only where it is needed: the elementwise work on the few
        # small entries is the same, the fixed cost of a small batch much lower
        # the four orders p are rows of one array (the same element-wise operations as one
        # order at a time, a quarter of the numpy calls: this series was most of the fixed cost
        # of a small batch's evaluation)
        xs = x[small]
        term = np.broadcast_to(_SERIES_FACT, (4, xs.size)) / _SERIES_DEN  # p! / (p + 1)!
        acc = term.copy()
        for n in range(1, 16):
            term = term * xs / _SERIES_DIV[n]
            acc = acc + term
        out[small] = acc.T
    return out


def interval_weights(omega: np.ndarray, zeta: float, h: float):
    """Exact one-step weights for modes of circular frequency ``omega`` (rad/s) and step ``h`` (s).

    Returns ``(s, e, w_load, w_coupling)``: ``s`` the complex pole, ``e = exp(s h)``, ``w_load``
    (..., 4) the weights of the load at the grid times ``-h, 0, h, 2h`` (cubic Lagrange) and
    ``w_coupling`` (..., 4) those of ``c(0), h c'(0), c(h), h c'(h)`` (cubic Hermite).
    """
    omega = np.asarray(omega, dtype=float)
    wd = omega * np.sqrt(1.0 - zeta * zeta)
    s = -zeta * omega + 1j * wd
    mom = _moments(s * h) * h
    return s, np.exp(s * h), mom @ _LAGRANGE.T, mom @ _HERMITE.T


@dataclass
class Coupling:
    """Geometric-stiffness coupling ``c = sum_j p_j(t) G_j q`` on blocks of the modal vector.

    Arrays are time-major with the design last (the layout the compiled kernel vectorises over):
    ``p`` and ``dp`` (n_nodes, n_p, N) hold the coefficients and their time derivatives at the
    grid times (index 0 = one step before ``t = 0``), ``g`` (n_p, mb, mb) the modal matrices and
    ``offset`` (n_p,) where each block of ``mb`` modes starts in the modal vector.
    """

    p: np.ndarray
    dp: np.ndarray
    g: np.ndarray
    offset: np.ndarray

    def apply(self, node, q, qd):
        """``(c, c')`` at grid index ``node`` for states ``q, qd`` of shape (m, N)."""
        c = np.zeros_like(q)
        cd = np.zeros_like(q)
        mb = self.g.shape[1]
        for j in range(self.g.shape[0]):
            sl = slice(int(self.offset[j]), int(self.offset[j]) + mb)
            gq = self.g[j] @ q[sl]
            gqd = self.g[j] @ qd[sl]
            c[sl] += self.p[node, j] * gq
            cd[sl] += self.dp[node, j] * gq + self.p[node, j] * gqd
        return c, cd

    def matrix(self, node: int, m: int, rates: bool = False) -> np.ndarray:
        """The coupling (or its rate) as an (N, m, m) matrix at grid index ``node``."""
        p = self.dp if rates else self.p
        out = np.zeros((p.shape[2], m, m))
        mb = self.g.shape[1]
        for j in range(self.g.shape[0]):
            sl = slice(int(self.offset[j]), int(self.offset[j]) + mb)
            out[:, sl, sl] += p[node, j][:, None, None] * self.g[j]
        return out


def propagate(omega, zeta, h, load, q0, qd0, coupling: Coupling | None = None):
    """Reference propagator (numpy, vectorised over designs, loop over time steps).

    Parameters
    ----------
    omega : ndarray, shape (m, N)
        Circular frequencies in rad/s (all > 0) of m modes of N designs.
    zeta : float
        Modal damping ratio in [0, 1).
    h : float
        Grid step in s.
    load : ndarray, shape (n_nodes, m, N)
        Modal load ``g`` at the grid times ``-h, 0, h, ..., (n_nodes - 2) h``; the outputs are at
        ``0 .. (n_nodes - 3) h`` (the last node only closes the last cubic).
    q0, qd0 : ndarray, shape (m, N)
        Initial modal displacement and velocity at ``t = 0``.
    coupling : Coupling, optional

    Returns
    -------
    q, qd, qdd : ndarray, shape (n_out, m, N)
    """
    s, e, wl, wc = interval_weights(omega, zeta, h)
    wl, wc = np.moveaxis(wl, -1, 0), np.moveaxis(wc, -1, 0)
    s2r = -zeta * omega
    wd = s.imag
    n_out = load.shape[0] - 2
    q = np.empty((n_out,) + omega.shape)
    qd = np.empty_like(q)
    qdd = np.empty_like(q)
    z = qd0 - np.conj(s) * q0
    qk, qdk = q0, qd0
    c0 = np.zeros_like(q0)
    if coupling is not None:
        c0, cd0 = coupling.apply(1, qk, qdk)
    q[0], qd[0] = qk, qdk
    qdd[0] = load[1] - c0 - 2 * zeta * omega * qdk - omega**2 * qk
    for k in range(n_out - 1):
        zc = e * z + (wl * load[k : k + 4]).sum(axis=0)
        if coupling is None:
            z = zc
        else:
            zc = zc - wc[0] * c0 - wc[1] * h * cd0
            zp = zc - wc[2] * (c0 + h * cd0) - wc[3] * h * cd0
            qp = zp.imag / wd
            c1, cd1 = coupling.apply(k + 2, qp, zp.real + s2r * qp)
            z = zc - wc[2] * c1 - wc[3] * h * cd1
        qk = z.imag / wd
        qdk = z.real + s2r * qk
        if coupling is not None:
            c0, cd0 = coupling.apply(k + 2, qk, qdk)
        q[k + 1], qd[k + 1] = qk, qdk
        qdd[k + 1] = load[k + 2] - c0 - 2 * zeta * omega * qdk - omega**2 * qk
    return q, qd, qdd


try:  # the compiled fast path; the numpy reference above gives the same numbers
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]


def _kernel_py(er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, load, p, dp, g, offset, has_c,
               q0, qd0, h, q, qd, qdd):  # pragma: no mutate block (numba compiles it: see pyproject)
    # Loops run time -> mode -> design with the design innermost and contiguous, so that the
    # compiler vectorises across designs; complex numbers are split into real/imaginary arrays.
    m, n = er.shape
    n_out = q.shape[0]
    zr = np.empty((m, n))
    zi = np.empty((m, n))
    zcr = np.empty((m, n))
    zci = np.empty((m, n))
    qk = np.empty((m, n))
    qdk = np.empty((m, n))
    c0 = np.zeros((m, n))
    cd0 = np.zeros((m, n))
    c1 = np.zeros((m, n))
    cd1 = np.zeros((m, n))
    for i in range(m):
        for j in range(n):
            zr[i, j] = qd0[i, j] - s2r[i, j] * q0[i, j]
            zi[i, j] = wd[i, j] * q0[i, j]
            qk[i, j] = q0[i, j]
            qdk[i, j] = qd0[i, j]
    if has_c:
        _apply(p, dp, g, offset, 1, qk, qdk, c0, cd0)
    for i in range(m):
        for j in range(n):
            q[0, i, j] = qk[i, j]
            qd[0, i, j] = qdk[i, j]
            qdd[0, i, j] = load[1, i, j] - c0[i, j] - tz[i, j] * qdk[i, j] - om2[i, j] * qk[i, j]
    for k in range(n_out - 1):
        for i in range(m):
            for j in range(n):
                g0 = load[k, i, j]
                g1 = load[k + 1, i, j]
                g2 = load[k + 2, i, j]
                g3 = load[k + 3, i, j]
                dr = wlr[0, i, j] * g0 + wlr[1, i, j] * g1 + wlr[2, i, j] * g2 + wlr[3, i, j] * g3
                di = wli[0, i, j] * g0 + wli[1, i, j] * g1 + wli[2, i, j] * g2 + wli[3, i, j] * g3
                zcr[i, j] = er[i, j] * zr[i, j] - ei[i, j] * zi[i, j] + dr
                zci[i, j] = er[i, j] * zi[i, j] + ei[i, j] * zr[i, j] + di
        if has_c:
            for i in range(m):
                for j in range(n):
                    a0 = c0[i, j]
                    a1 = h * cd0[i, j]
                    # known part: c(0), h c'(0); predicted end: c(h) ~ c(0) + h c'(0), c'(h) ~ c'(0)
                    zcr[i, j] -= wcr[0, i, j] * a0 + wcr[1, i, j] * a1
                    zci[i, j] -= wci[0, i, j] * a0 + wci[1, i, j] * a1
                    pr = zcr[i, j] - wcr[2, i, j] * (a0 + a1) - wcr[3, i, j] * a1
                    pi = zci[i, j] - wci[2, i, j] * (a0 + a1) - wci[3, i, j] * a1
                    qk[i, j] = pi / wd[i, j]
                    qdk[i, j] = pr + s2r[i, j] * qk[i, j]
            _apply(p, dp, g, offset, k + 2, qk, qdk, c1, cd1)
            for i in range(m):
                for j in range(n):
                    b1 = h * cd1[i, j]
                    zr[i, j] = zcr[i, j] - wcr[2, i, j] * c1[i, j] - wcr[3, i, j] * b1
                    zi[i, j] = zci[i, j] - wci[2, i, j] * c1[i, j] - wci[3, i, j] * b1
                    qk[i, j] = zi[i, j] / wd[i, j]
                    qdk[i, j] = zr[i, j] + s2r[i, j] * qk[i, j]
            _apply(p, dp, g, offset, k + 2, qk, qdk, c0, cd0)
        else:
            for i in range(m):
                for j in range(n):
                    zr[i, j] = zcr[i, j]
                    zi[i, j] = zci[i, j]
                    qk[i, j] = zi[i, j] / wd[i, j]
                    qdk[i, j] = zr[i, j] + s2r[i, j] * qk[i, j]
        for i in range(m):
            for j in range(n):
                q[k + 1, i, j] = qk[i, j]
                qd[k + 1, i, j] = qdk[i, j]
                qdd[k + 1, i, j] = (load[k + 2, i, j] - c0[i, j] - tz[i, j] * qdk[i, j]
                                    - om2[i, j] * qk[i, j])
    return 0


def _apply_py(p, dp, g, offset, node, qv, qdv, c, cd):  # pragma: no mutate block (compiled by numba)
    m, n = c.shape
    for i in range(m):
        for j in range(n):
            c[i, j] = 0.0
            cd[i, j] = 0.0
    mb = g.shape[1]
    for jj in range(g.shape[0]):
        o = offset[jj]
        for a in range(mb):
            for b in range(mb):
                gab = g[jj, a, b]
                if gab == 0.0:
                    continue
                for j in range(n):
                    pq = gab * qv[o + b, j]
                    c[o + a, j] += p[node, jj, j] * pq
                    cd[o + a, j] += dp[node, jj, j] * pq + p[node, jj, j] * gab * qdv[o + b, j]


if _numba is not None:
    _apply = _numba.njit(cache=True)(_apply_py)
    _kernel = _numba.njit(cache=True)(_kernel_py)
else:  # pragma: no cover
    _apply = _apply_py
    _kernel = None


def propagate_fast(omega, zeta, h, load, q0, qd0, coupling: Coupling | None = None):
    """Same as :func:`propagate`, compiled (numba) and vectorised across designs."""
    if _kernel is None:  # pragma: no cover
        return propagate(omega, zeta, h, load, q0, qd0, coupling)
    s, e, wl, wc = interval_weights(omega, zeta, h)
    wl, wc = np.moveaxis(wl, -1, 0), np.moveaxis(wc, -1, 0)
    m, n = omega.shape
    n_out = load.shape[0] - 2
    q = np.empty((n_out, m, n))
    qd = np.empty_like(q)
    qdd = np.empty_like(q)
    if coupling is None:
        p = np.zeros((load.shape[0], 1, n))
        dp = p
        g = np.zeros((1, 1, 1))
        offset = np.zeros(1, dtype=np.int64)
    else:
        p, dp, g = coupling.p, coupling.dp, coupling.g
        offset = np.asarray(coupling.offset, dtype=np.int64)
    c = np.ascontiguousarray
    _kernel(
        c(e.real), c(e.imag), c(wl.real), c(wl.imag), c(wc.real), c(wc.imag),
        c(-zeta * omega), c(s.imag), c(2 * zeta * omega), c(omega**2),
        c(load), c(p), c(dp), c(g), offset, coupling is not None, c(q0), c(qd0), float(h), q, qd, qdd,
    )
    return q, qd, qdd
