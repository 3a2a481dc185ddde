"""Small dense linear algebra of the fused kernels, one design at a time (numba when importable).

The fused kernels solve a few tiny systems per design (the quasi-static start, the buckling test,
the slider-crank's axial modes with the slider mass); numpy's batched LAPACK calls on stacks of
2x2 to 6x6 matrices cost more in their set-up than in their arithmetic, and a compiled kernel
cannot call them per design cheaply. Each routine here has its numpy specification next to it
(named in its comment), which the tests compare it with.
"""

from __future__ import annotations

import numpy as np

__all__ = ["end_mass_modes"]

try:
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]

#: cyclic Jacobi sweeps at most (a symmetric n x n matrix converges quadratically: a handful)
_MAX_SWEEPS = 60


def _solve_py(a, b, x):  # pragma: no mutate block (numba)
    # Gaussian elimination with partial pivoting of one small system (a is overwritten); a
    # singular or non-finite system gives non-finite x, masked later as in the reference path
    m = b.shape[0]
    for i in range(m):
        x[i] = b[i]
    for col in range(m):
        piv = col
        best = abs(a[col, col])
        for r in range(col + 1, m):
            if abs(a[r, col]) > best:
                best = abs(a[r, col])
                piv = r
        if piv != col:
            for c in range(m):
                a[col, c], a[piv, c] = a[piv, c], a[col, c]
            x[col], x[piv] = x[piv], x[col]
        for r in range(col + 1, m):
            f = a[r, col] / a[col, col]
            for c in range(col, m):
                a[r, c] -= f * a[col, c]
            x[r] -= f * x[col]
    for i in range(m - 1, -1, -1):
        acc = x[i]
        for c in range(i + 1, m):
            acc -= a[i, c] * x[c]
        x[i] = acc / a[i, i]


def _cholesky_py(a):  # pragma: no mutate block (numba)
    # the lower Cholesky factor of a small symmetric matrix, in place (its lower triangle; the
    # upper one is left as it was); whether every pivot was positive. A non-positive pivot does
    # not stop it: its square root (NaN, or 0.0) carries into the rest of the factor
    n = a.shape[0]
    ok = True
    for j in range(n):
        d = a[j, j]
        for p in range(j):
            d -= a[j, p] * a[j, p]
        if not d > 0.0:
            ok = False
        d = np.sqrt(d)
        a[j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for p in range(j):
                s -= a[i, p] * a[j, p]
            a[i, j] = s / d
    return ok


def _not_pd_py(kmat):  # pragma: no mutate block (numba)
    # whether a small symmetric matrix is not positive definite (Cholesky), NaN-safe: False if
    # any entry is not finite (as eigvalsh on a masked row gives NaN, and NaN <= 0 is False);
    # the test of mechanics._link.buckling (lowest eigenvalue <= 0) without the eigenvalues.
    # kmat is overwritten by its factor
    mb = kmat.shape[0]
    for a in range(mb):
        for b in range(mb):
            if not np.isfinite(kmat[a, b]):
                return False
    return not _cholesky(kmat)


def _jacobi_py(a, v):  # pragma: no mutate block (numba)
    # eigenvalues (left on a's diagonal) and orthonormal eigenvectors (v's columns) of a small
    # symmetric matrix by cyclic Jacobi rotations (Rutishauser's form; Golub & Van Loan, 8.5);
    # a non-finite matrix stops after _MAX_SWEEPS sweeps with non-finite output
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            v[i, j] = 1.0 if i == j else 0.0
    for _sweep in range(_MAX_SWEEPS):
        off = 0.0
        for p in range(n - 1):
            for q in range(p + 1, n):
                off += a[p, q] * a[p, q]
        if off == 0.0 or off != off:
            return
        for p in range(n - 1):
            for q in range(p + 1, n):
                apq = a[p, q]
                if apq == 0.0:
                    continue
                app, aqq = a[p, p], a[q, q]
                # a rotation that changes no diagonal entry (|apq| below their rounding) just
                # zeroes the entry, as the reference's tridiagonal reduction would
                g = 100.0 * abs(apq)
                if abs(app) + g == abs(app) and abs(aqq) + g == abs(aqq):
                    a[p, q] = 0.0
                    a[q, p] = 0.0
                    continue
                theta = 0.5 * (aqq - app) / apq
                t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / np.sqrt(t * t + 1.0)
                s = t * c
                tau = s / (1.0 + c)
                a[p, p] = app - t * apq
                a[q, q] = aqq + t * apq
                a[p, q] = 0.0
                a[q, p] = 0.0
                for r in range(n):
                    if r != p and r != q:
                        arp, arq = a[r, p], a[r, q]
                        a[r, p] = arp - s * (arq + tau * arp)
                        a[p, r] = a[r, p]
                        a[r, q] = arq + s * (arp - tau * arq)
                        a[q, r] = a[r, q]
                for r in range(n):
                    vrp, vrq = v[r, p], v[r, q]
                    v[r, p] = vrp - s * (vrq + tau * vrp)
                    v[r, q] = vrq + s * (vrp - tau * vrq)


def _end_mass_modes_py(mu, mass, stiff, load, mid, vals, aload, end_a, mid_a):  # pragma: no mutate block (numba)
    # per design, what mechanics.slider_crank takes from beam.axial_modes_with_end_mass (the
    # specification: batched LAPACK): the generalised eigenproblem K phi = lam (M + mu e e^T) phi
    # of the held link with the end mass, through M's Cholesky factor L (A = L^-1 K L^-T, then
    # phi = L^-T y), eigenvalues ascending, phi mass-normalised; then the modal loads
    # load @ phi, the end displacement phi[-1] and the midpoint's axial motion relative to the
    # chord midpoint (mid @ phi - phi[-1] / 2). mass and stiff are the free DOFs' blocks (n, n);
    # load (2, n) and mid (n,) their rows; every output is per design, modes last
    n = mass.shape[0]
    lo = np.empty((n, n))
    a = np.empty((n, n))
    v = np.empty((n, n))
    phi = np.empty((n, n))
    order = np.empty(n, dtype=np.int64)
    for d in range(mu.shape[0]):
        for i in range(n):
            for j in range(n):
                lo[i, j] = mass[i, j]
        lo[n - 1, n - 1] += mu[d]
        _cholesky(lo)  # M is positive definite for mu >= 0
        # a = L^-1 K (forward substitution on K's columns), then a = L^-1 a^T (a symmetric result)
        for half in range(2):
            for c in range(n):
                for i in range(n):
                    t = stiff[i, c] if half == 0 else phi[c, i]
                    for p in range(i):
                        t -= lo[i, p] * a[p, c]
                    a[i, c] = t / lo[i, i]
            if half == 0:
                for i in range(n):
                    for j in range(n):
                        phi[i, j] = a[i, j]
        # symmetrise the rounding of the two substitutions before the rotations
        for i in range(n):
            for j in range(i + 1, n):
                s = 0.5 * (a[i, j] + a[j, i])
                a[i, j] = s
                a[j, i] = s
        _jacobi(a, v)
        # ascending eigenvalues (insertion sort of the few modes)
        for i in range(n):
            order[i] = i
        for i in range(1, n):
            k = order[i]
            j = i - 1
            while j >= 0 and a[order[j], order[j]] > a[k, k]:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = k
        # phi = L^-T y (back substitution), one mode per column
        for c in range(n):
            oc = order[c]
            vals[d, c] = a[oc, oc]
            for i in range(n - 1, -1, -1):
                t = v[i, oc]
                for p in range(i + 1, n):
                    t -= lo[p, i] * phi[p, c]
                phi[i, c] = t / lo[i, i]
        for c in range(n):
            aload[d, 0, c] = 0.0
            aload[d, 1, c] = 0.0
            u = 0.0
            for i in range(n):
                aload[d, 0, c] += load[0, i] * phi[i, c]
                aload[d, 1, c] += load[1, i] * phi[i, c]
                u += mid[i] * phi[i, c]
            end_a[d, c] = phi[n - 1, c]
            mid_a[d, c] = u - 0.5 * phi[n - 1, c]
    return 0


if _numba is not None:
    _njit = _numba.njit(cache=True, error_model="numpy")
    _solve = _njit(_solve_py)
    _cholesky = _njit(_cholesky_py)
    _not_pd = _njit(_not_pd_py)
    _jacobi = _njit(_jacobi_py)
    _end_mass_modes = _njit(_end_mass_modes_py)
else:  # pragma: no cover
    _solve = _cholesky = _not_pd = _jacobi = _end_mass_modes = None


def end_mass_modes(n_elements, mu):
    """The axial modes of a held link with a point mass at its free end, per design, compiled.

    The quantities the fused slider-crank kernel reads from
    :func:`~.beam.axial_modes_with_end_mass` (its specification) for end masses ``mu`` (N,)
    (divided by the link mass, nondimensional): ``(eigenvalues (N, n), loads (N, 2, n), end
    (N, n), midpoint (N, n))``, the modal loads of the ``x_hat**k`` axial loads, the end
    displacement and the midpoint's axial displacement relative to the chord midpoint, each per
    mass-normalised mode (the sign of a mode is arbitrary, as in LAPACK).
    """
    from . import beam

    lm = beam.link_matrices(n_elements)
    c = np.ascontiguousarray
    mu = c(mu, dtype=float)
    n_des, n = mu.shape[0], lm.axial_mass.shape[0] - 1
    vals, end_a, mid_a = np.empty((n_des, n)), np.empty((n_des, n)), np.empty((n_des, n))
    aload = np.empty((n_des, 2, n))
    _end_mass_modes(mu, c(lm.axial_mass[1:, 1:]), c(lm.axial_stiffness[1:, 1:]), c(lm.axial_load[:, 1:]),
                    c(lm.axial_at(0.5)[1:]), vals, aload, end_a, mid_a)
    return vals, aload, end_a, mid_a
