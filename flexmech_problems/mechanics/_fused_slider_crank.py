"""Fused compiled evaluation of slider-crank designs against a target: Eq. 24 errors only.

:func:`slider_crank_errors` computes, for a population, what a synthesis problem reads from
:func:`~flexmech_problems.simulate_slider_crank` (the validity mask, the buckling and
deflection ratios) and the normalised RMS errors (Eq. 24) of the rod midpoint deflection and the
slider velocity and acceleration against a target, without building response series: one
compiled pass per design does the closed-form kinematics, the modal loads, the axial force,
the exact modal propagation (the recurrences and weights of :mod:`.modal`; only the coupling
``sum_j p_j G_j q`` is summed as one matrix per node, shared by the predictor and the corrector)
and the responses, and keeps only the per-design results. The numpy simulator stays the
readable specification; ``tests/mechanics/test_fused_slider_crank.py`` checks this path against it
to 1e-12 relative, masks included.

Designs are processed one per loop iteration: the per-design scratch (a few kB: loads, axial
force coefficients and modal states on the internal grid) stays in the first-level cache, and a
design that diverges under its axial force is rerun alone.

The per-design set-up without a time axis is compiled too where numpy's batched calls on tiny
matrices cost more than the kernel's use of them: the buckling decision (a Cholesky test inside
the kernel), the axial modes with the slider mass (:mod:`._fused_linalg`) and, for the coupled
models, the one-step modal weights (:func:`propagation_arrays`).

Every model option of the simulator is supported (slider ``"elastic"`` or ``"kinematic"``, either
initial state, with or without geometric stiffness and the rotating-frame term, any number of
elements and any uniform grid).
"""

from __future__ import annotations

import numpy as np

from . import beam
from ._link import DIVERGENCE_SCALE, _D0, too_deformed
from ._fused_coupled import propagate_coupled as _propagate_coupled
from ._fused_coupled_unrolled import MA as _UNROLLED_MA
from ._fused_coupled_unrolled import MB as _UNROLLED_MB
from ._fused_coupled_unrolled import propagate_coupled_6 as _propagate_coupled_6
from ._fused_linalg import _not_pd, _solve, end_mass_modes
from ._options import ModelOptions
from .modal import _HERMITE, _LAGRANGE, interval_weights
from .sections import rod_section
from .slider_crank import _prepare, slider_guide_rates

__all__ = ["slider_crank_errors", "FUSED_KEYS", "available"]

#: the responses whose errors the kernel computes, in its column order
FUSED_KEYS = ("rod_midpoint_deflection", "slider_velocity", "slider_acceleration")
#: designs per pass: bounds the per-design arrays (weights, modal shapes) to a few MB
_CHUNK = 4096
_DEFAULTS = ModelOptions.defaults()  # the simulator's keyword options, from their one source

try:
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]


def available() -> bool:
    """Whether the compiled kernel can run (numba importable)."""
    return _numba is not None


# ---------------------------------------------------------------------------------------------
# compiled parts (plain Python below, compiled with numba when it is importable)

def _coupling_at_py(pc, dpc, gm, node, cm, cdm):  # pragma: no mutate block (numba)
    # the coupling matrix C = sum_j p_j G_j of one design at a grid node, and its rate: built once
    # per node and shared by the predictor and the corrector of the step that ends there
    mb = gm.shape[1]
    for a in range(mb):
        for b in range(mb):
            cm[a, b] = 0.0
            cdm[a, b] = 0.0
    for jj in range(gm.shape[0]):
        p, dp = pc[node, jj], dpc[node, jj]
        for a in range(mb):
            for b in range(mb):
                gab = gm[jj, a, b]
                if gab != 0.0:
                    cm[a, b] += p * gab
                    cdm[a, b] += dp * gab


def _apply1_py(cm, cdm, q, qd, c, cd):  # pragma: no mutate block (numba)
    # c = C q and c' = C' q + C q' on the bending block (offset 0); zero on the other modes
    for i in range(c.shape[0]):
        c[i] = 0.0
        cd[i] = 0.0
    mb = cm.shape[0]
    for a in range(mb):
        acc = 0.0
        accd = 0.0
        for b in range(mb):
            acc += cm[a, b] * q[b]
            accd += cdm[a, b] * q[b] + cm[a, b] * qd[b]
        c[a] = acc
        cd[a] = accd


def _start_py(quasi, has_c, load, om2, pc, dpc, gm, mb, h, d0, q0, qd0, amat, rhs, tmp):  # pragma: no mutate block (numba)
    # initial state at grid index 1, as mechanics._link.initial_state
    m = q0.shape[0]
    if not quasi:
        for i in range(m):
            q0[i] = 0.0
            qd0[i] = 0.0
        return
    for i in range(m):
        rhs[i] = (d0[0] * load[0, i] + d0[1] * load[1, i] + d0[2] * load[2, i] + d0[3] * load[3, i]) / h
    if not has_c:
        for i in range(m):
            q0[i] = load[1, i] / om2[i]
            qd0[i] = rhs[i] / om2[i]
        return
    # (diag(omega^2) + C(0)) q0 = g(0); (diag(omega^2) + C(0)) q0' = g'(0) - C'(0) q0
    for rate in range(2):
        for i in range(m):
            for j in range(m):
                amat[i, j] = 0.0
        src = dpc if rate == 1 else pc
        for jj in range(gm.shape[0]):
            for a in range(mb):
                for b in range(mb):
                    amat[a, b] += src[1, jj] * gm[jj, a, b]
        if rate == 0:
            for i in range(m):
                amat[i, i] += om2[i]
            for i in range(m):
                tmp[i] = load[1, i]
            _solve(amat, tmp, q0)
        else:
            for i in range(m):
                acc = 0.0
                for j in range(m):
                    acc += amat[i, j] * q0[j]
                tmp[i] = rhs[i] - acc
    # the second solve needs the matrix again (the first overwrote it)
    for i in range(m):
        for j in range(m):
            amat[i, j] = 0.0
    for jj in range(gm.shape[0]):
        for a in range(mb):
            for b in range(mb):
                amat[a, b] += pc[1, jj] * gm[jj, a, b]
    for i in range(m):
        amat[i, i] += om2[i]
    _solve(amat, tmp, qd0)


def _propagate_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, has_c, q0, qd0, h,
                  r, start, n_t, rates, qs, qds, qdds, zr, zi, zcr, zci, qk, qdk, c0, cd0, c1, cd1):  # pragma: no mutate block (numba)
    # one design's PECE propagation, the recurrences of modal._kernel_py (the coupling from one
    # matrix per node: the same sums regrouped, equal to rounding); keeps
    # the requested outputs and returns the peak |q| over every output (NaN if any is NaN).
    # Without coupling, or entry by entry (skipping zero entries) for a design with a non-finite
    # coupling coefficient (masked later); _fused_coupled.propagate_coupled takes the others
    # The coupled branch multiplies by 1 / w_d where the uncoupled one (the paper preset, pinned
    # bit for bit) divides, and takes the Hermite weights of the coupling's rates times h (h w_1,
    # h w_3, h (w_2 + w_3)) instead of the rates times h on the bending modes: q = Im z / w_d and
    # h c' sit on the step's dependent chain twice per mode and step; all three coupled routes do
    # the same operations (the same bits in each)
    m = q0.shape[0]
    n_out = load.shape[0] - 2
    peak = 0.0
    nxt = start  # next output step and its index (no integer division in the loop)
    o = 0
    for i in range(m):
        zr[i] = qd0[i] - s2r[n, i] * q0[i]
        zi[i] = wd[n, i] * q0[i]
        qk[i] = q0[i]
        qdk[i] = qd0[i]
        c0[i] = 0.0
        cd0[i] = 0.0
    mb = gm.shape[1]
    cm = np.zeros((mb, mb))
    cdm = np.zeros((mb, mb))
    if has_c:
        _coupling_at(pc, dpc, gm, 1, cm, cdm)
        _apply1(cm, cdm, qk, qdk, c0, cd0)
    for k in range(n_out):
        if k > 0:
            for i in range(m):
                g0 = load[k - 1, i]
                g1 = load[k, i]
                g2 = load[k + 1, i]
                g3 = load[k + 2, i]
                dr = wlr[n, i, 0] * g0 + wlr[n, i, 1] * g1 + wlr[n, i, 2] * g2 + wlr[n, i, 3] * g3
                di = wli[n, i, 0] * g0 + wli[n, i, 1] * g1 + wli[n, i, 2] * g2 + wli[n, i, 3] * g3
                zcr[i] = er[n, i] * zr[i] - ei[n, i] * zi[i] + dr
                zci[i] = er[n, i] * zi[i] + ei[n, i] * zr[i] + di
            if has_c:
                for i in range(m):
                    a0 = c0[i]
                    if i < mb:
                        cd = cd0[i]
                        zcr[i] -= wcr[n, i, 0] * a0 + (wcr[n, i, 1] * h) * cd
                        zci[i] -= wci[n, i, 0] * a0 + (wci[n, i, 1] * h) * cd
                        pr = zcr[i] - wcr[n, i, 2] * a0 - ((wcr[n, i, 2] + wcr[n, i, 3]) * h) * cd
                        pi = zci[i] - wci[n, i, 2] * a0 - ((wci[n, i, 2] + wci[n, i, 3]) * h) * cd
                    else:  # an axial mode (zero coupling), as _fused_coupled.propagate_coupled
                        a1 = h * cd0[i]
                        zcr[i] -= wcr[n, i, 0] * a0 + wcr[n, i, 1] * a1
                        zci[i] -= wci[n, i, 0] * a0 + wci[n, i, 1] * a1
                        pr = zcr[i] - wcr[n, i, 2] * (a0 + a1) - wcr[n, i, 3] * a1
                        pi = zci[i] - wci[n, i, 2] * (a0 + a1) - wci[n, i, 3] * a1
                    qk[i] = pi * (1.0 / wd[n, i])
                    qdk[i] = pr + s2r[n, i] * qk[i]
                _coupling_at(pc, dpc, gm, k + 1, cm, cdm)
                _apply1(cm, cdm, qk, qdk, c1, cd1)
                for i in range(m):
                    if i < mb:
                        zr[i] = zcr[i] - wcr[n, i, 2] * c1[i] - (wcr[n, i, 3] * h) * cd1[i]
                        zi[i] = zci[i] - wci[n, i, 2] * c1[i] - (wci[n, i, 3] * h) * cd1[i]
                    else:
                        b1 = h * cd1[i]
                        zr[i] = zcr[i] - wcr[n, i, 2] * c1[i] - wcr[n, i, 3] * b1
                        zi[i] = zci[i] - wci[n, i, 2] * c1[i] - wci[n, i, 3] * b1
                    qk[i] = zi[i] * (1.0 / wd[n, i])
                    qdk[i] = zr[i] + s2r[n, i] * qk[i]
                _apply1(cm, cdm, qk, qdk, c0, cd0)
            else:
                for i in range(m):
                    zr[i] = zcr[i]
                    zi[i] = zci[i]
                    qk[i] = zi[i] / wd[n, i]
                    qdk[i] = zr[i] + s2r[n, i] * qk[i]
        for i in range(m):
            v = abs(qk[i])
            if v != v or peak != peak:
                peak = np.nan
            elif v > peak:
                peak = v
        if k == nxt and o < n_t:
            for i in range(m):
                qs[o, i] = qk[i]
            if rates:  # the slider's elastic rates need them; the rest reads q only
                for i in range(m):
                    qds[o, i] = qdk[i]
                    qdds[o, i] = load[k + 1, i] - c0[i] - tz[n, i] * qdk[i] - om2[n, i] * qk[i]
            o += 1
            nxt += r
    return peak


def _buckles_py(pc, g00, wsq, gm, wn, kmat):  # pragma: no mutate block (numba)
    # mechanics._link.buckling for one design whose axial-force coefficients pc[:, :3] the node
    # loop has written: whether the modal stiffness diag(omega^2) + sum_j p_j G_j at the instant
    # of largest compression loses definiteness (a Cholesky test, not eigenvalues; wn the design's
    # frequencies). That instant is the node loop's: the first node of least quotient
    # (numerator / wsq), a NaN never but at node 0. A separate function, called only by the
    # models with geometric stiffness, so that the node loop the paper preset runs is unchanged:
    # the least numerator gives the least quotient (wsq > 0), and an earlier node can tie with it
    # only within rounding, where the quotient itself decides
    nmin = 0.0
    wk = 0
    for k in range(pc.shape[0]):
        num = pc[k, 0] * g00[0] + pc[k, 1] * g00[1] + pc[k, 2] * g00[2]
        if k == 0 or num < nmin:
            nmin = num
            wk = k
    worst = wk
    qmin = nmin / wsq
    for k in range(wk):
        num = pc[k, 0] * g00[0] + pc[k, 1] * g00[1] + pc[k, 2] * g00[2]
        if abs(num - nmin) <= 1e-12 * abs(nmin) and num / wsq == qmin:
            worst = k
            break
    mb = kmat.shape[0]
    for a in range(mb):
        for b in range(mb):
            kmat[a, b] = pc[worst, 0] * gm[0, a, b] + pc[worst, 1] * gm[1, a, b] + pc[worst, 2] * gm[2, a, b]
        kmat[a, a] += wn[a] ** 2
    return _not_pd(kmat)


def _kernel_py(c2, s2, omega, m_s, h, l2v, l3v, rho_av, rho_alv, mu_sv, bload, aload, end_a, mid_a,
               bmid, shorten, slope, gm, n_geo, rotating, elastic, quasi, d0, buckles, wv,
               er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, r, start, n_t, tgt, cand, trange,
               floor, g00, wb0sq, err, dratio, bratio, finite, gone):  # pragma: no mutate block (numba)
    n_nodes = c2.shape[0]
    n_des, m = wv.shape
    mb = bload.shape[1]
    ma = m - mb
    ncol = gm.shape[0]
    has_c = ncol > 0
    om2c = omega**2
    # per-design scratch, reused
    load = np.empty((n_nodes, m))
    pc = np.zeros((n_nodes, max(ncol, 1)))
    dpc = np.zeros((n_nodes, max(ncol, 1)))
    kc3 = np.empty(n_nodes)
    ks3 = np.empty(n_nodes)
    kw3 = np.empty(n_nodes)
    kal3 = np.empty(n_nodes)
    kx = np.empty(n_nodes)
    kv = np.empty(n_nodes)
    ka = np.empty(n_nodes)
    kn0 = np.empty(n_nodes)
    qs = np.empty((n_t, m))
    qds = np.empty((n_t, m))
    qdds = np.empty((n_t, m))
    ser = np.empty((3, n_t))
    q0 = np.empty(m)
    qd0 = np.empty(m)
    amat = np.empty((m, m))
    kmat = np.empty((mb, mb))
    rhs = np.empty(m)
    tmp = np.empty(m)
    zr = np.empty(m)
    zi = np.empty(m)
    zcr = np.empty(m)
    zci = np.empty(m)
    qk = np.empty(m)
    qdk = np.empty(m)
    c0 = np.empty(m)
    cd0 = np.empty(m)
    c1 = np.empty(m)
    cd1 = np.empty(m)
    two_h = 2.0 * h
    # the coupling matrices transposed and flattened, for _fused_coupled.propagate_coupled
    gt = np.empty((ncol, mb * mb))
    for jj in range(ncol):
        for a in range(mb):
            for b in range(mb):
                gt[jj, b * mb + a] = gm[jj, a, b]
    for n in range(n_des):
        l2, l3, rho_a_l, mu_s = l2v[n], l3v[n], rho_alv[n], mu_sv[n]
        den = rho_av[n] * l3**2
        lam = l2 / l3
        ok = True
        for i in range(m):
            if not np.isfinite(wv[n, i]):
                ok = False
        qmin = 0.0
        qnan = False
        # kinematics, modal loads and axial-force coefficients at every grid node
        for k in range(n_nodes):
            s3 = -lam * s2[k]
            c3 = np.sqrt(1.0 - s3 * s3)
            w3 = -l2 * omega * c2[k] / (l3 * c3)
            al3 = (l2 * om2c * s2[k] + l3 * w3**2 * s3) / (l3 * c3)
            a = -l2 * om2c * c2[k] - l3 * al3 * s3 - l3 * w3**2 * c3
            kc3[k], ks3[k], kw3[k], kal3[k] = c3, s3, w3, al3
            kx[k] = l2 * c2[k] + l3 * c3
            kv[k] = -l2 * omega * s2[k] - l3 * w3 * s3
            ka[k] = a
            a_ax = -l2 * om2c * c2[k]
            a_ay = -l2 * om2c * s2[k]
            a_t0 = -a_ax * s3 + a_ay * c3
            a_t1 = al3 * l3
            a_a0 = a_ax * c3 + a_ay * s3
            a_a1 = -(w3**2) * l3
            for i in range(mb):
                load[k, i] = -(a_t0 * bload[0, i] + a_t1 * bload[1, i])
            for i in range(ma):
                if elastic:
                    load[k, mb + i] = -(a_a0 * aload[n, 0, i] + a_a1 * aload[n, 1, i]
                                        + (mu_s * a / c3) * end_a[n, i])
                else:
                    load[k, mb + i] = -(a_a0 * aload[n, 0, i] + a_a1 * aload[n, 1, i])
            f_n = rho_a_l * (0.5 * a_t0 + a_t1 / 3.0)
            f_e = (-m_s * a + f_n * s3) / c3
            n1 = rho_a_l * a_a0
            n2 = 0.5 * rho_a_l * a_a1
            n0 = f_e - n1 - n2
            kn0[k] = n0
            p0, p1, p2 = n0 / den, n1 / den, n2 / den
            # the first bending mode's buckling quotient (mechanics._link.buckling)
            quo = (p0 * g00[0] + p1 * g00[1] + p2 * g00[2]) / wb0sq[n]
            if quo != quo:
                qnan = True
            if k == 0 or quo < qmin:
                qmin = quo
            if n_geo > 0:
                pc[k, 0] = p0
                pc[k, 1] = p1
                pc[k, 2] = p2
            if rotating:
                pc[k, n_geo] = -(w3**2)
        bratio[n] = np.nan if qnan else max(-qmin, 0.0)
        if n_geo > 0:
            buckles[n] = _buckles(pc, g00, wb0sq[n], gm, wv[n], kmat) or bratio[n] >= 1.0
        # whether a coefficient or a rate is not finite, from the rates alone: every coefficient
        # enters a rate with weight +-1 / 2h, so a non-finite one makes one non-finite (inf - x,
        # inf - inf, NaN); d - d is 0 for a finite d and NaN otherwise (no branch in the loop)
        odd = False
        if has_c:
            # rates as numpy.gradient(edge_order=2) along the grid (mechanics._link.rate)
            for jj in range(ncol):
                if jj < n_geo and buckles[n]:
                    for k in range(n_nodes):
                        pc[k, jj] = 0.0
                for k in range(1, n_nodes - 1):
                    d = (pc[k + 1, jj] - pc[k - 1, jj]) / two_h
                    dpc[k, jj] = d
                    odd = odd | ((d - d) != 0.0)
                d = -1.5 / h * pc[0, jj] + 2.0 / h * pc[1, jj] + -0.5 / h * pc[2, jj]
                dpc[0, jj] = d
                odd = odd | ((d - d) != 0.0)
                d = (0.5 / h * pc[n_nodes - 3, jj] + -2.0 / h * pc[n_nodes - 2, jj]
                     + 1.5 / h * pc[n_nodes - 1, jj])
                dpc[n_nodes - 1, jj] = d
                odd = odd | ((d - d) != 0.0)
        for attempt in range(2):
            _start(quasi, has_c, load, om2[n], pc, dpc, gm, mb, h, d0, q0, qd0, amat, rhs, tmp)
            # the coupled step in one function when every coefficient is finite: the same bits as
            # the entry-by-entry route, which skips zero entries (p * 0 is NaN for p = inf); the
            # rerun (geometric coefficients zeroed) tests them again
            flat = has_c and not odd
            if attempt == 1:
                for k in range(n_nodes if has_c else 0):
                    for jj in range(ncol):
                        if not (np.isfinite(pc[k, jj]) and np.isfinite(dpc[k, jj])):
                            flat = False
            if flat and mb == _UNROLLED_MB and ma == _UNROLLED_MA:
                # the default 2 elements: the same step unrolled into scalar locals (same bits)
                peak = _propagate_coupled_6(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, mb,
                                            q0, qd0, h, r, start, n_t, elastic, qs, qds, qdds)
            elif flat:
                peak = _propagate_coupled(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, mb,
                                          q0, qd0, h, r, start, n_t, elastic, qs, qds, qdds)
            else:
                peak = _propagate(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, has_c,
                                  q0, qd0, h, r, start, n_t, elastic, qs, qds, qdds, zr, zi, zcr, zci, qk, qdk,
                                  c0, cd0, c1, cd1)
            if attempt == 1 or n_geo == 0 or buckles[n]:
                break
            if peak == peak and not peak > DIVERGENCE_SCALE * l3:
                break
            # parametrically unstable under its axial force: masked, rerun without it (bounded)
            gone[n] = True
            buckles[n] = True
            for jj in range(n_geo):
                for k in range(n_nodes):
                    pc[k, jj] = 0.0
                    dpc[k, jj] = 0.0
        # responses at the output times (kinematics nodes are one ahead: they start at -h)
        dmax = 0.0
        dnan = False
        nf = 0.0
        full = not peak <= 1e100
        for o in range(n_t):
            node = start + o * r + 1
            c3, s3 = kc3[node], ks3[node]
            defl = bmid[0] * qs[o, 0]
            for i in range(1, mb):
                defl = defl + bmid[i] * qs[o, i]
            if elastic:
                u = end_a[n, 0] * qs[o, mb]
                ud = end_a[n, 0] * qds[o, mb]
                udd = end_a[n, 0] * qdds[o, mb]
                for i in range(1, ma):
                    u = u + end_a[n, i] * qs[o, mb + i]
                    ud = ud + end_a[n, i] * qds[o, mb + i]
                    udd = udd + end_a[n, i] * qdds[o, mb + i]
                s_el, sd_el, sdd_el = _slider_rates(u, ud, udd, c3, s3, kw3[node], kal3[node])
                u_end = u
            else:
                s_el = sd_el = sdd_el = u_end = 0.0
            vel = kv[node] + sd_el
            acc = ka[node] + sdd_el
            # every response the simulator returns must be finite for the design to stay valid
            # (v * 0 is 0 for a finite v and NaN otherwise: one test per design, no branches here)
            nf += defl * 0.0 + vel * 0.0 + acc * 0.0 + (kx[node] + s_el) * 0.0 + kn0[node] * 0.0
            if full:
                # the responses nobody reads (midpoint axial motion and position), built only to see
                # whether they are finite; with every |q| <= 1e100 they are (O(1) coefficients)
                sh = 0.0
                sl = 0.0
                for a_ in range(mb):
                    for b_ in range(a_, mb):
                        prod = qs[o, a_] * qs[o, b_]
                        cs = shorten[a_, b_] if a_ == b_ else shorten[a_, b_] + shorten[b_, a_]
                        if cs != 0.0:
                            sh = sh + cs * prod
                        cl = slope[a_, b_] if a_ == b_ else slope[a_, b_] + slope[b_, a_]
                        if cl != 0.0:
                            sl = sl + cl * prod
                u_lin = mid_a[n, 0] * qs[o, mb]
                for i in range(1, ma):
                    u_lin = u_lin + mid_a[n, i] * qs[o, mb + i]
                axial_mid = u_lin + sh / l3
                mx_r = 0.5 * (l2 * c2[node] + kx[node])
                my_r = 0.5 * l2 * s2[node]
                u_m = u_lin + 0.5 * u_end - 0.5 * sl / l3
                w_m = defl - 0.5 * u_end * s3 / c3
                nf += (axial_mid * 0.0 + (mx_r + c3 * u_m - s3 * w_m) * 0.0
                       + (my_r + s3 * u_m + c3 * w_m) * 0.0)
            ser[0, o] = defl
            ser[1, o] = vel
            ser[2, o] = acc
            ad = abs(defl)
            if ad != ad:
                dnan = True
            elif ad > dmax:
                dmax = ad
        dratio[n] = np.nan if dnan else dmax / l3
        finite[n] = ok and nf == 0.0 and np.isfinite(dratio[n])
        # Eq. 24, as synthesis.error.normalized_rms, the three series in one pass: three
        # independent sums, each in the reference's order, whose dependent chains overlap
        if cand:
            # a series with a NaN belongs to a design masked as not finite: its error is unused
            hi0 = lo0 = ser[0, 0]
            hi1 = lo1 = ser[1, 0]
            hi2 = lo2 = ser[2, 0]
            for o in range(1, n_t):
                hi0 = max(hi0, ser[0, o])
                lo0 = min(lo0, ser[0, o])
                hi1 = max(hi1, ser[1, o])
                lo1 = min(lo1, ser[1, o])
                hi2 = max(hi2, ser[2, o])
                lo2 = min(lo2, ser[2, o])
            rg0, rg1, rg2 = hi0 - lo0, hi1 - lo1, hi2 - lo2
        else:
            rg0, rg1, rg2 = trange[0], trange[1], trange[2]
        rg0 = np.nan if rg0 != rg0 else max(rg0, floor[0])
        rg1 = np.nan if rg1 != rg1 else max(rg1, floor[1])
        rg2 = np.nan if rg2 != rg2 else max(rg2, floor[2])
        s0 = 0.0
        s1 = 0.0
        s2_ = 0.0
        for o in range(n_t):
            d = (ser[0, o] - tgt[0, o]) / rg0
            s0 += d * d
            d = (ser[1, o] - tgt[1, o]) / rg1
            s1 += d * d
            d = (ser[2, o] - tgt[2, o]) / rg2
            s2_ += d * d
        # a column no target asked for holds a value nobody reads
        err[n, 0] = np.sqrt(s0 / n_t)
        err[n, 1] = np.sqrt(s1 / n_t)
        err[n, 2] = np.sqrt(s2_ / n_t)
    return 0


def _cdiv(ar, ai, big_r, rat, scl):  # pragma: no mutate block (numba)
    # complex division by b as numpy's loops do it (Smith's method, scaled by one reciprocal);
    # rat and scl depend on b alone (see _cdiv_of), so a run of divisions by one b shares them
    if big_r:
        return (ar + ai * rat) * scl, (ai - ar * rat) * scl
    return (ar * rat + ai) * scl, (ai * rat - ar) * scl


def _cdiv_of(br, bi):  # pragma: no mutate block (numba)
    # the divisor's part of _cdiv: which component is larger, their ratio, the scale
    if abs(br) >= abs(bi):
        rat = bi / br
        return True, rat, 1.0 / (br + bi * rat)
    rat = br / bi
    return False, rat, 1.0 / (bi + br * rat)


def _weights_py(w, zeta, h, lag, her, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2):  # pragma: no mutate block (numba)
    # modal.interval_weights per mode of every design (w (N, m) in rad/s), written in the kernels'
    # layout: s = -zeta w + i w_d, e = exp(s h), the moments I_p(s h) of modal._moments (forward
    # recurrence, or the 16-term series below |s h| = 0.5) times h, then their products with the
    # Lagrange and Hermite bases
    wfac = np.sqrt(1.0 - zeta * zeta)
    mr = np.empty(4)
    mi = np.empty(4)
    for n in range(w.shape[0]):
        for i in range(w.shape[1]):
            om = w[n, i]
            sr = -zeta * om
            si = om * wfac
            xr = sr * h
            xi = si * h
            ex = np.exp(xr)
            e_r = ex * np.cos(xi)
            e_i = ex * np.sin(xi)
            if xr * xr + xi * xi < 0.25:  # numpy: abs(x) < 0.5 (they may differ within rounding of 0.5)
                for p in range(4):
                    fact = 6.0 if p == 3 else (2.0 if p == 2 else 1.0)
                    tr = fact / (1.0 if p == 0 else (2.0 if p == 1 else (6.0 if p == 2 else 24.0)))
                    ti = 0.0
                    ar, ai = tr, ti
                    for k in range(1, 16):
                        pr_ = tr * xr - ti * xi
                        pi_ = tr * xi + ti * xr
                        dv = 1.0 / (k + p + 1.0)
                        tr, ti = pr_ * dv, pi_ * dv
                        ar, ai = ar + tr, ai + ti
                    mr[p], mi[p] = ar, ai
            else:
                big_r, rat, scl = _cdiv_of(xr, xi)
                vr, vi = _cdiv(e_r - 1.0, e_i, big_r, rat, scl)
                mr[0], mi[0] = vr, vi
                for p in range(1, 4):
                    vr, vi = _cdiv(p * vr - 1.0, p * vi, big_r, rat, scl)
                    mr[p], mi[p] = vr, vi
            for p in range(4):
                mr[p] *= h
                mi[p] *= h
            for j in range(4):
                lr = 0.0
                li = 0.0
                hr = 0.0
                hi = 0.0
                for p in range(4):
                    lr += mr[p] * lag[j, p]
                    li += mi[p] * lag[j, p]
                    hr += mr[p] * her[j, p]
                    hi += mi[p] * her[j, p]
                wlr[n, i, j], wli[n, i, j], wcr[n, i, j], wci[n, i, j] = lr, li, hr, hi
            er[n, i], ei[n, i] = e_r, e_i
            s2r[n, i] = -zeta * om
            wd[n, i] = si
            tz[n, i] = 2 * zeta * om
            om2[n, i] = om**2
    return 0


# the functions compiled here carry "# pragma: no mutate block": numba cannot compile the
# trampolines of mutation testing (docs/testing.md); tests compare this path with the numpy one
if _numba is not None:
    _njit = _numba.njit(cache=True, error_model="numpy")
    _slider_rates = _njit(slider_guide_rates)
    _cdiv = _numba.njit(cache=True, error_model="numpy", inline="always")(_cdiv)
    _cdiv_of = _numba.njit(cache=True, error_model="numpy", inline="always")(_cdiv_of)
    _weights = _njit(_weights_py)
    _apply1 = _njit(_apply1_py)
    _coupling_at = _njit(_coupling_at_py)
    _start = _njit(_start_py)
    _propagate = _njit(_propagate_py)
    _buckles = _njit(_buckles_py)
    _kernel = _njit(_kernel_py)
else:  # pragma: no cover
    _slider_rates = _apply1 = _coupling_at = _start = _propagate = _kernel = _weights = _buckles = None


# ---------------------------------------------------------------------------------------------

def coupling_stack(bb, geometric, rotating):
    """The modal matrices whose per-node sum is the fused kernels' coupling, (k, mb, mb): the
    bending basis's geometric matrices (one per axial-force coefficient) when ``geometric``, then
    the identity of the rotating-frame term when ``rotating``; (0, mb, mb) for neither."""
    mb = bb.eigenvalues.size
    mats = []
    if geometric:
        mats.append(bb.geometric)
    if rotating:
        mats.append(np.eye(mb)[None])
    return np.ascontiguousarray(np.concatenate(mats)) if mats else np.zeros((0, mb, mb))


def propagation_arrays(w_all, zeta, h, compiled=False):
    """The exact modal propagation of :func:`~.modal.interval_weights` over a step ``h`` (s) for
    circular frequencies ``w_all`` (m, N) in rad/s, in the fused kernels' layout: eleven
    contiguous arrays, designs first, real and imaginary parts apart (frequencies, the step's
    exponentials, the load weights at the step's ends and centre, ``-zeta w``, the damped
    frequencies, ``2 zeta w``, ``w^2``).

    ``compiled`` computes them in one compiled pass per design (:func:`_weights_py`) instead of
    numpy's: the same formulas, equal to rounding (numpy's complex products and its BLAS
    matrix product use fused multiply-adds, the compiled pass does not), in a little over half
    the time at batch 1000. The uncoupled models, whose results are pinned bit for bit (the paper
    preset), keep numpy's."""
    if compiled and _numba is not None:
        wt = np.ascontiguousarray(w_all.T, dtype=float)
        n, m = wt.shape
        out = [wt] + [np.empty((n, m)) for _ in range(2)] + [np.empty((n, m, 4)) for _ in range(4)] + \
            [np.empty((n, m)) for _ in range(4)]
        _weights(wt, float(zeta), float(h), _LAGRANGE, _HERMITE, *out[1:])
        return tuple(out)
    s, e, wl, wc = interval_weights(w_all, zeta, h)
    c = np.ascontiguousarray
    T = np.transpose
    return (c(w_all.T), c(T(e.real)), c(T(e.imag)), c(wl.real.transpose(1, 0, 2)), c(wl.imag.transpose(1, 0, 2)),
            c(wc.real.transpose(1, 0, 2)), c(wc.imag.transpose(1, 0, 2)), c(T(-zeta * w_all)), c(T(s.imag)),
            c(T(2 * zeta * w_all)), c(T(w_all**2)))


def slider_crank_errors(X, t, targets, normalization="candidate", **options):
    """Validity, buckling and deflection ratios and Eq. 24 errors of slider-crank designs.

    The same results as :func:`~flexmech_problems.simulate_slider_crank` followed by
    :func:`~flexmech_problems.synthesis.error.normalized_rms` for each response in ``targets``,
    computed by one compiled pass per design without the response series.

    Parameters
    ----------
    X : array_like, shape (N, 6)
        Designs in the paper's units (mm, mm, kg/m^3, Pa, mm, mm).
    t : array_like or None
        Output times in s (uniform; default the paper's 121 points over 0.48 s).
    targets : dict
        ``{key: target series (n_t,)}`` in SI for keys among :data:`FUSED_KEYS`
        (``"rod_midpoint_deflection"`` in m, ``"slider_velocity"`` in m/s,
        ``"slider_acceleration"`` in m/s^2).
    normalization : {"candidate", "target"}
        Whose range divides the RMS difference (Eq. 24), as in ``normalized_rms``.
    **options
        Model options of :func:`~flexmech_problems.simulate_slider_crank`.

    Returns
    -------
    dict
        ``valid`` (N,) bool, ``rod_buckling_ratio`` and ``rod_deflection_ratio`` (N,) exactly as
        the simulator returns them (NaN where the design does not assemble), and ``errors``
        (N, len(targets)), dimensionless, in the order of ``targets``; rows that are not valid
        hold NaN.

    Examples
    --------
    >>> import numpy as np, flexmech_problems as fm
    >>> x = np.array([[50, 350, 2660, 71e9, 1.5, 24]])
    >>> ref = fm.simulate_slider_crank(x[0])
    >>> out = slider_crank_errors(x, None, {"slider_velocity": ref["slider_velocity"]})
    >>> float(out["errors"][0, 0])
    0.0
    """
    if _kernel is None:  # pragma: no cover
        raise RuntimeError("the fused slider-crank kernel needs numba")
    kw = dict(_DEFAULTS)
    unknown = set(options) - set(kw)
    if unknown:
        raise TypeError(f"unknown model options {sorted(unknown)}; allowed: {', '.join(kw)}")
    kw.update(options)
    x, _single, grid, t, opts, valid, reason, xs = _prepare(X, t, **kw)
    omega, m_s, zeta, n_el, slider, init, geometric, rotating = opts
    keys = tuple(targets)
    bad = [k for k in keys if k not in FUSED_KEYS]
    if bad:
        raise ValueError(f"the fused kernel computes errors of {', '.join(FUSED_KEYS)}; got {bad}")
    n_t = t.size
    tgt = np.zeros((3, n_t))
    trange = np.zeros(3)
    floor = np.zeros(3)
    for key in keys:
        j = FUSED_KEYS.index(key)
        g = np.asarray(targets[key], dtype=float).reshape(n_t)
        tgt[j] = g
        trange[j] = g.max() - g.min()
        floor[j] = 1e-12 * max(trange[j], np.finfo(float).tiny)
    sel = grid.output_nodes
    r, start = int(sel.step), int(sel.start)
    th2 = omega * grid.times  # the crank angle is the same for every design
    c2, s2 = np.cos(th2), np.sin(th2)

    n = xs.shape[0]
    err = np.empty((n, 3))
    dratio = np.empty(n)
    bratio = np.empty(n)
    finite = np.empty(n, dtype=np.bool_)
    buckles = np.zeros(n, dtype=np.bool_)
    gone = np.zeros(n, dtype=np.bool_)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for i in range(0, n, _CHUNK):
            sl = slice(i, min(i + _CHUNK, n))
            _chunk(xs[sl], grid, c2, s2, omega, m_s, zeta, n_el, slider, init, geometric, rotating,
                   r, start, n_t, tgt, normalization == "candidate", trange, floor,
                   err[sl], dratio[sl], bratio[sl], finite[sl], buckles[sl], gone[sl])

    # the masks of simulate_slider_crank and finish(), in the same order
    buckles &= valid
    assembles = valid
    if geometric:
        valid = valid & ~buckles
    valid, _ = too_deformed({"rod": dratio}, valid, reason)
    finite &= np.isfinite(bratio)
    overflow = valid & ~finite
    if overflow.any():
        valid = valid & finite
        assembles = assembles & finite
    bratio[~assembles] = np.nan
    dratio[~assembles] = np.nan
    errors = err[:, [FUSED_KEYS.index(k) for k in keys]]
    errors[~valid] = np.nan
    return {"valid": valid, "rod_buckling_ratio": bratio, "rod_deflection_ratio": dratio, "errors": errors}


def _chunk(x, grid, c2, s2, omega, m_s, zeta, n_el, slider, init, geometric, rotating, r, start, n_t,
           tgt, cand, trange, floor, err, dratio, bratio, finite, buckles, gone):
    # per-design quantities without a time axis, as in slider_crank._simulate_chunk
    l2, l3 = x[:, 0] * 1e-3, x[:, 1] * 1e-3
    rho, e_mod = x[:, 2], x[:, 3]
    area, inertia = rod_section(x[:, 4], x[:, 5])
    rho_a = rho * area
    rho_a_l = rho_a * l3
    n = x.shape[0]
    bb = beam.bending_basis(n_el)
    w_b = np.sqrt(bb.eigenvalues[:, None] * (e_mod * inertia / (rho_a * l3**4)))
    if slider == "elastic":
        mu_s = m_s / rho_a_l
        mu_eff = mu_s / np.sqrt(1.0 - (l2 / l3) ** 2)
        # beam.axial_modes_with_end_mass and the modal rows slider_crank takes from it, compiled
        # per design (numpy's batched LAPACK on 2 x 2 matrices cost more than the kernel's use)
        lam_a, aload, end_a, mid_a = end_mass_modes(n_el, mu_eff)
        lam_a = lam_a.T
    else:
        ab = beam.axial_basis_fixed(n_el)
        mu_s = np.zeros(n)
        lam_a = np.broadcast_to(ab.eigenvalues[:, None], (ab.eigenvalues.size, n))
        aload = np.ascontiguousarray(np.broadcast_to(ab.load[None], (n,) + ab.load.shape))
        end_a = np.zeros((n, ab.eigenvalues.size))
        mid_a = np.ascontiguousarray(np.broadcast_to(ab.midpoint[None], (n, ab.eigenvalues.size)))
    w_a = np.sqrt(lam_a * (e_mod * area / (rho_a * l3**2)))
    w_all = np.concatenate([w_b, w_a], axis=0)  # (m, N)

    g00 = np.ascontiguousarray(bb.geometric[:, 0, 0])
    wb0sq = np.ascontiguousarray(w_b[0] ** 2)
    # the kernel decides buckling itself (its node loop has every node's axial force)
    gm = coupling_stack(bb, geometric, rotating)
    c = np.ascontiguousarray
    _kernel(c2, s2, omega, m_s, grid.h, l2, l3, rho_a, rho_a_l, c(mu_s), c(bb.load), aload, end_a, mid_a,
            c(bb.midpoint), c(bb.shortening), c(bb.slope_half), gm, 3 if geometric else 0, rotating,
            slider == "elastic", init == "quasi-static", c(_D0), buckles,
            *propagation_arrays(w_all, zeta, grid.h, compiled=gm.shape[0] > 0), r, start, n_t, tgt, cand,
            trange, floor,
            g00, wb0sq, err, dratio, bratio, finite, gone)
