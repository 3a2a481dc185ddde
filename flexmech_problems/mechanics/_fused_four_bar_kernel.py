"""The compiled per-design loops of the fused four-bar kernel (see :mod:`._fused_four_bar`).

Plain Python functions, compiled with numba when it is importable: :func:`_kernel_py` takes one
block of designs as flat per-design arrays (lengths, section constants, modal frequencies and
one-step weights, the coupler angle on the grid) and writes, per design, the errors, the
buckling and deflection ratios, the finiteness test and the buckling mask. It reads nothing
else, so another back end (e.g. one GPU thread per design) can take the same arrays.
"""

from __future__ import annotations

import numpy as np

from ._fused_coupled import propagate_coupled_links as _propagate_coupled_links
from ._fused_coupled_unrolled import MB as _UNROLLED_MB
from ._fused_coupled_unrolled import NAX as _UNROLLED_NAX
from ._fused_coupled_unrolled import four_bar_load_shares_10 as _load_shares_10
from ._fused_coupled_unrolled import propagate_coupled_bending_8 as _bending_8
from ._fused_coupled_unrolled import propagate_rotating_bending_8 as _rotating_bending_8
from ._fused_linalg import _not_pd, _solve
from ._link import DIVERGENCE_SCALE

__all__ = ["kernel", "available"]

try:
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]


def available() -> bool:
    """Whether the compiled kernel can run (numba importable)."""
    return _numba is not None


def _coupling_at_py(pc, dpc, gt, n_geo, mb, node, cm, cdm):  # pragma: no mutate block (numba)
    # per link block (coupler, follower) C = sum_j p_j G_j at a grid node, and its rate; each
    # entry summed over j in ascending order (the order of Coupling.matrix): the dense geometric
    # matrices without a branch, the rotating-frame identity (the last column, if any) on the
    # diagonal only. Stored transposed and flat (cm[lk, b * mb + a] is C[a, b]; gt[jj] is G_jj so) and
    # built with the entries innermost, so that this loop and _apply2's vectorise (SIMD across
    # entries and rows): every entry adds the same products in the same order from 0.0 as the
    # entry-by-entry sum did, so the results are bit-identical to it
    ne = gt.shape[1]
    rot = gt.shape[0] > n_geo
    for lk in range(2):
        for e in range(ne):
            cm[lk, e] = 0.0
            cdm[lk, e] = 0.0
        for jj in range(n_geo):
            p, dp = pc[node, lk, jj], dpc[node, lk, jj]
            for e in range(ne):
                cm[lk, e] += p * gt[jj, e]
                cdm[lk, e] += dp * gt[jj, e]
        if rot:
            for a in range(mb):
                cm[lk, a * mb + a] += pc[node, lk, n_geo]
                cdm[lk, a * mb + a] += dpc[node, lk, n_geo]


def _apply2_py(cm, cdm, mb, q, qd, c, cd):  # pragma: no mutate block (numba)
    # c = C q and c' = C' q + C q' on both bending blocks (offsets 0 and mb); zero elsewhere.
    # Rows innermost on the transposed matrices (vectorisable); each row still adds its products
    # in column order from 0.0
    for i in range(c.shape[0]):
        c[i] = 0.0
        cd[i] = 0.0
    for lk in range(2):
        o = lk * mb
        for b in range(mb):
            qb = q[o + b]
            qdb = qd[o + b]
            for a in range(mb):
                c[o + a] += cm[lk, b * mb + a] * qb
                cd[o + a] += cdm[lk, b * mb + a] * qb + cm[lk, b * mb + a] * qdb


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
    _block_matrix(pc, gm, mb, om2, amat, True)
    for i in range(m):
        tmp[i] = load[1, i]
    _solve(amat, tmp, q0)
    _block_matrix(dpc, gm, mb, om2, amat, False)
    for i in range(m):
        acc = 0.0
        for j in range(m):
            acc += amat[i, j] * q0[j]
        tmp[i] = rhs[i] - acc
    _block_matrix(pc, gm, mb, om2, amat, True)  # the first solve overwrote it
    _solve(amat, tmp, qd0)


def _block_matrix_py(src, gm, mb, om2, amat, diag):  # pragma: no mutate block (numba)
    # the coupling (or its rate) at grid index 1 as an (m, m) matrix, as Coupling.matrix
    m = amat.shape[0]
    for i in range(m):
        for j in range(m):
            amat[i, j] = 0.0
    for lk in range(2):
        o = lk * mb
        for jj in range(gm.shape[0]):
            for a in range(mb):
                for b in range(mb):
                    amat[o + a, o + b] += src[1, lk, jj] * gm[jj, a, b]
    if diag:
        for i in range(m):
            amat[i, i] += om2[i]


def _propagate_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo, has_c, q0, qd0, h,
                  r, start, n_t, bl1, racc, qs, zr, zi, zcr, zci, qk, qdk, c0, cd0, c1, cd1, cm, cdm, keep_r):  # pragma: no mutate block (numba)
    # one design's PECE propagation (the recurrences of modal._kernel_py, the coupling from one
    # matrix per link and node): the kernel's route without coupling, and the step-by-step
    # reference of the coupled one (_step); keeps q at the output times and, per link, the elastic
    # transverse inertia sum_i load1_i qdd_i at every step (racc); returns the peak |q| over
    # every step (NaN if any is NaN)
    m = q0.shape[0]
    mb = gm.shape[1]
    n_out = load.shape[0] - 2
    peak = 0.0
    nxt = start
    o = 0
    for i in range(m):
        zr[i] = qd0[i] - s2r[n, i] * q0[i]
        zi[i] = wd[n, i] * q0[i]
        qk[i] = q0[i]
        qdk[i] = qd0[i]
        c0[i] = 0.0
        cd0[i] = 0.0
    if has_c:
        _coupling_at(pc, dpc, gt, n_geo, mb, 1, cm, cdm)
        _apply2(cm, cdm, mb, qk, qdk, c0, cd0)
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
                    a1 = h * cd0[i]
                    zcr[i] -= wcr[n, i, 0] * a0 + wcr[n, i, 1] * a1
                    zci[i] -= wci[n, i, 0] * a0 + wci[n, i, 1] * a1
                    pr = zcr[i] - wcr[n, i, 2] * (a0 + a1) - wcr[n, i, 3] * a1
                    pi = zci[i] - wci[n, i, 2] * (a0 + a1) - wci[n, i, 3] * a1
                    qk[i] = pi / wd[n, i]
                    qdk[i] = pr + s2r[n, i] * qk[i]
                _coupling_at(pc, dpc, gt, n_geo, mb, k + 1, cm, cdm)
                _apply2(cm, cdm, mb, qk, qdk, c1, cd1)
                for i in range(m):
                    b1 = h * cd1[i]
                    zr[i] = zcr[i] - wcr[n, i, 2] * c1[i] - wcr[n, i, 3] * b1
                    zi[i] = zci[i] - wci[n, i, 2] * c1[i] - wci[n, i, 3] * b1
                    qk[i] = zi[i] / wd[n, i]
                    qdk[i] = zr[i] + s2r[n, i] * qk[i]
                _apply2(cm, cdm, mb, qk, qdk, c0, cd0)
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
        # combine(load1, qdd) per link, in the order of mechanics._link.combine (only the pass
        # whose accelerations correct the axial forces needs it)
        for lk in range(2 if keep_r else 0):
            o_ = lk * mb
            acc = 0.0
            for i in range(mb):
                qdd = load[k + 1, o_ + i] - c0[o_ + i] - tz[n, o_ + i] * qdk[o_ + i] - om2[n, o_ + i] * qk[o_ + i]
                acc = bl1[i] * qdd if i == 0 else acc + bl1[i] * qdd
            racc[lk, k] = acc
        if k == nxt and o < n_t:
            for i in range(m):
                qs[o, i] = qk[i]
            o += 1
            nxt += r
    return peak


def _same_bits_py(a, b):  # pragma: no mutate block (numba)
    # a and b the same float, signed zeros told apart (NaN never the same: recompute)
    return a == b and np.copysign(1.0, a) == np.copysign(1.0, b)


def _split_step_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, mb, q0, qd0, h, r,
                   start, n_t, bl1, racc, qs, keep_r, dld, ax, diag):  # pragma: no mutate block (numba)
    # propagate_coupled_links for the default 2 elements, split (_fused_coupled_unrolled): the axial
    # modes and the bending modes' load shares depend on the design's loads and start only, not on
    # the coupling, so they are computed in its first pass and kept (qs's axial columns, dld, ax[5]
    # their peak) for the later passes (the joint-force correction's, a diverging design's rerun),
    # which propagate the bending blocks alone. ax[0] says whether they are there, ax[1:5] the axial
    # start they were computed from: a later pass whose start differs (only a non-finite solve can
    # make it) recomputes them. diag: every geometric coefficient is 0.0 (the rotating-frame term
    # alone), the diagonal route then, the dense one if q or q' leaves the finite range
    o = 2 * mb
    same = ax[0] == 1.0
    for i in range(2):
        same = same and _same_bits(ax[1 + i], q0[o + i]) and _same_bits(ax[3 + i], qd0[o + i])
    if not same:
        ax[5] = _load_shares_10(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, q0, qd0, h, r, start, n_t, qs, dld)
        ax[0] = 1.0
        ax[1], ax[2], ax[3], ax[4] = q0[o], q0[o + 1], qd0[o], qd0[o + 1]
    peak = np.nan
    if diag:
        peak = _rotating_bending_8(n, load, dld, er, ei, wcr, wci, s2r, wd, pc, dpc, n_geo, q0, qd0, h, r, start, n_t,
                                   qs)
    if not peak < np.inf:  # not taken, or not finite: the dense route (the general route's bits)
        peak = _bending_8(n, load, dld, er, ei, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, q0, qd0, h, r, start,
                          n_t, bl1, racc, qs, keep_r)
    # the peak over all modes: NaN if either part is, else the larger (the max is order-free)
    if peak != peak or ax[5] != ax[5]:
        return np.nan
    return max(peak, ax[5])


def _step_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo, has_c, q0, qd0, h,
             r, start, n_t, bl1, racc, qs, zr, zi, zcr, zci, qk, qdk, c0, cd0, c1, cd1, cm, cdm, keep_r, dld, ax,
             diag):  # pragma: no mutate block (numba)
    # the coupled model through _fused_coupled.propagate_coupled_links (one function, no calls in
    # the step; the same bits as _propagate's coupled route, which the tests compare it with)
    if has_c and gm.shape[1] == _UNROLLED_MB and q0.shape[0] == 2 * _UNROLLED_MB + _UNROLLED_NAX:
        # the default 2 elements: the same step unrolled into scalar locals and split (same bits)
        return _split_step(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, gm.shape[1], q0,
                           qd0, h, r, start, n_t, bl1, racc, qs, keep_r, dld, ax, diag)
    if has_c:
        return _propagate_coupled_links(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo,
                                        gm.shape[1], q0, qd0, h, r, start, n_t, bl1, racc, qs, keep_r)
    return _propagate(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo, has_c, q0, qd0,
                      h, r, start, n_t, bl1, racc, qs, zr, zi, zcr, zci, qk, qdk, c0, cd0, c1, cd1, cm, cdm, keep_r)


def _rates_py(pc, dpc, h, n_col):  # pragma: no mutate block (numba)
    # time derivatives as numpy.gradient(edge_order=2) along the grid (mechanics._link.rate), of
    # the first n_col columns
    n_nodes = pc.shape[0]
    two_h = 2.0 * h
    for lk in range(pc.shape[1]):
        for jj in range(n_col):
            for k in range(1, n_nodes - 1):
                dpc[k, lk, jj] = (pc[k + 1, lk, jj] - pc[k - 1, lk, jj]) / two_h
            dpc[0, lk, jj] = -1.5 / h * pc[0, lk, jj] + 2.0 / h * pc[1, lk, jj] + -0.5 / h * pc[2, lk, jj]
            dpc[n_nodes - 1, lk, jj] = (0.5 / h * pc[n_nodes - 3, lk, jj] + -2.0 / h * pc[n_nodes - 2, lk, jj]
                                        + 1.5 / h * pc[n_nodes - 1, lk, jj])


def _fill_geo_py(pc, ncoef, den, geo_on, n_geo):  # pragma: no mutate block (numba)
    # the first n_geo geometric columns of the coupling: N / (rho A L^2), or zero for a link set
    # free of it
    for k in range(pc.shape[0]):
        for lk in range(2):
            for j in range(n_geo):
                pc[k, lk, j] = ncoef[k, lk, j] / den[lk] if geo_on else 0.0


def _kernel_py(th3v, c2, s2, cth, sth, omega, h, l1v, l2v, l3v, l4v, rho_av, ea, e_mod, area, hh, geo, n_geo,
               rotating, quasi, d0, wv, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2,
               bload, aload, bmid, amid, shorten, slope, gmat, gm, r, start, n_t, tgt, want, cand, trange,
               floor, err, dratio, bratio, finite, buckles):  # pragma: no mutate block (numba)
    n_nodes = c2.shape[0]
    n_des, m = wv.shape
    mb = bload.shape[1]
    ma = aload.shape[1]
    ncol = gm.shape[0]
    has_c = ncol > 0
    om2c = omega**2
    n_out = n_nodes - 2
    load = np.empty((n_nodes, m))
    pc = np.zeros((n_nodes, 2, max(ncol, 1)))
    dpc = np.zeros((n_nodes, 2, max(ncol, 1)))
    ncoef = np.empty((n_nodes, 2, 3))
    kin = np.empty((n_nodes, 9))  # c3, s3, c4, s4, sin43, bx, by, cx, cy
    qs = np.empty((n_t, m))
    racc = np.empty((2, n_out))
    ser = np.empty((8, n_t))
    q0 = np.empty(m)
    qd0 = np.empty(m)
    amat = np.empty((m, m))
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
    cm = np.empty((2, mb * mb))
    cdm = np.empty((2, mb * mb))
    gt = np.empty((gm.shape[0], mb * mb))  # the coupling matrices transposed and flat, for _coupling_at
    for jj in range(gm.shape[0]):
        for a in range(mb):
            for b in range(mb):
                gt[jj, b * mb + a] = gm[jj, a, b]
    kmat = np.empty((mb, mb))
    dld = np.empty((n_nodes, 2 * m))  # the split route's load shares, per step (_split_step)
    ax = np.zeros(6)  # whether they are there, the axial start they are for, the axial peak
    den = np.empty(2)
    lens = np.empty(2)
    # the symmetric quadratic forms folded onto a <= b, as mechanics._link.quadratic
    slope2 = np.zeros((mb, mb))
    shorten2 = np.zeros((mb, mb))
    for a_ in range(mb):
        for b_ in range(a_, mb):
            slope2[a_, b_] = slope[a_, b_] if a_ == b_ else slope[a_, b_] + slope[b_, a_]
            shorten2[a_, b_] = shorten[a_, b_] if a_ == b_ else shorten[a_, b_] + shorten[b_, a_]
    for n in range(n_des):
        l1, l2, l3, l4 = l1v[n], l2v[n], l3v[n], l4v[n]
        lens[0] = l3
        lens[1] = l4
        ral3 = rho_av[n, 0] * l3
        ral4 = rho_av[n, 1] * l4
        den[0] = rho_av[n, 0] * l3**2
        den[1] = rho_av[n, 1] * l4**2
        ok = True
        ax[0] = 0.0  # a new design: no load shares yet
        for i in range(m):
            if not np.isfinite(wv[n, i]):
                ok = False
        qmin0 = 0.0
        qmin1 = 0.0
        w0 = 0
        w1 = 0
        nan0 = False
        nan1 = False
        # kinematics (kinematics.four_bar_kinematics), loads and axial forces at every grid node
        for k in range(n_nodes):
            bx = l2 * c2[k]
            by = l2 * s2[k]
            dx = l1 - bx
            dy = -by
            c3 = np.cos(th3v[n, k])
            s3 = np.sin(th3v[n, k])
            cx = bx + l3 * c3
            cy = by + l3 * s3
            c4 = (cx - l1) / l4
            s4 = cy / l4
            vbx = -l2 * omega * s2[k]
            vby = l2 * omega * c2[k]
            sin43 = s4 * c3 - c4 * s3
            w3 = -(vbx * c4 + vby * s4) / (l3 * sin43)
            w4 = -(vbx * c3 + vby * s3) / (l4 * sin43)
            abx = -l2 * om2c * c2[k]
            aby = -l2 * om2c * s2[k]
            cos43 = c4 * c3 + s4 * s3
            al3 = (-(abx * c4 + aby * s4) + l3 * w3**2 * cos43 - l4 * w4**2) / (l3 * sin43)
            al4 = ((abx * c3 + aby * s3) - l3 * w3**2 + l4 * w4**2 * cos43) / (-l4 * sin43)
            kin[k, 0], kin[k, 1], kin[k, 2], kin[k, 3], kin[k, 4] = c3, s3, c4, s4, sin43
            kin[k, 5], kin[k, 6], kin[k, 7], kin[k, 8] = bx, by, cx, cy
            # chord-frame rigid accelerations (the follower starts at the fixed pivot)
            t0_3 = -abx * s3 + aby * c3
            t1_3 = al3 * l3
            a0_3 = abx * c3 + aby * s3
            a1_3 = -(w3**2) * l3
            t1_4 = al4 * l4
            a1_4 = -(w4**2) * l4
            for i in range(mb):
                load[k, i] = -(t0_3 * bload[0, i] + t1_3 * bload[1, i])
                load[k, mb + i] = -(0.0 * bload[0, i] + t1_4 * bload[1, i])
            for i in range(ma):
                load[k, 2 * mb + i] = -(a0_3 * aload[0, i] + a1_3 * aload[1, i])
                load[k, 2 * mb + ma + i] = -(0.0 * aload[0, i] + a1_4 * aload[1, i])
            # joint force on the coupler at C from the moment balances about B and about D
            m3 = ral3 * (0.5 * t0_3 + t1_3 / 3.0)
            m4 = ral4 * (0.5 * 0.0 + t1_4 / 3.0)
            fcx = (m3 * c4 + m4 * c3) / sin43
            fcy = (m3 * s4 + m4 * s3) / sin43
            fe3 = fcx * c3 + fcy * s3
            fe4 = -(fcx * c4 + fcy * s4)
            n1 = ral3 * a0_3
            n2 = 0.5 * ral3 * a1_3
            ncoef[k, 0, 0], ncoef[k, 0, 1], ncoef[k, 0, 2] = fe3 - n1 - n2, n1, n2
            n1 = ral4 * 0.0
            n2 = 0.5 * ral4 * a1_4
            ncoef[k, 1, 0], ncoef[k, 1, 1], ncoef[k, 1, 2] = fe4 - n1 - n2, n1, n2
            # the first bending mode's buckling quotient (mechanics._link.buckling)
            # N_j / (rho A L^2): the coupling's geometric columns (kept unless the screening below
            # sets them free) and the buckling quotient's terms
            p0 = ncoef[k, 0, 0] / den[0]
            p1 = ncoef[k, 0, 1] / den[0]
            p2 = ncoef[k, 0, 2] / den[0]
            if n_geo > 0:
                pc[k, 0, 0], pc[k, 0, 1], pc[k, 0, 2] = p0, p1, p2
            quo = (p0 * gmat[0, 0, 0] + p1 * gmat[1, 0, 0] + p2 * gmat[2, 0, 0]) / wv[n, 0] ** 2
            if quo != quo:
                if not nan0:
                    w0 = k
                nan0 = True
            elif not nan0 and (k == 0 or quo < qmin0):
                qmin0 = quo
                w0 = k
            p0 = ncoef[k, 1, 0] / den[1]
            p1 = ncoef[k, 1, 1] / den[1]
            p2 = ncoef[k, 1, 2] / den[1]
            if n_geo > 0:
                pc[k, 1, 0], pc[k, 1, 1], pc[k, 1, 2] = p0, p1, p2
            quo = (p0 * gmat[0, 0, 0] + p1 * gmat[1, 0, 0] + p2 * gmat[2, 0, 0]) / wv[n, mb] ** 2
            if quo != quo:
                if not nan1:
                    w1 = k
                nan1 = True
            elif not nan1 and (k == 0 or quo < qmin1):
                qmin1 = quo
                w1 = k
            if rotating:
                pc[k, 0, n_geo] = -(w3**2)
                pc[k, 1, n_geo] = -(w4**2)
        bratio[n, 0] = np.nan if nan0 else max(-qmin0, 0.0)
        bratio[n, 1] = np.nan if nan1 else max(-qmin1, 0.0)
        unstable = False
        if geo:
            # the modal stiffness at the instant of largest compression loses definiteness
            for lk in range(2):
                wk = w0 if lk == 0 else w1
                for a in range(mb):
                    for b in range(mb):
                        kmat[a, b] = (ncoef[wk, lk, 0] / den[lk] * gmat[0, a, b]
                                      + ncoef[wk, lk, 1] / den[lk] * gmat[1, a, b]
                                      + ncoef[wk, lk, 2] / den[lk] * gmat[2, a, b])
                    kmat[a, a] += wv[n, lk * mb + a] ** 2
                if _not_pd(kmat) or bratio[n, lk] >= 1.0:
                    unstable = True
        if n_geo > 0 and unstable:
            _fill_geo(pc, ncoef, den, False, n_geo)
        if has_c:
            _rates(pc, dpc, h, ncol)
        scale = DIVERGENCE_SCALE * min(l3, l4)
        correct = geo and not unstable  # this pass's accelerations correct the axial forces
        rot_only = rotating and (unstable or n_geo == 0)  # the geometric columns all 0.0
        _start(quasi, has_c, load, om2[n], pc, dpc, gm, mb, h, d0, q0, qd0, amat, rhs, tmp)
        peak = _step(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo, has_c, q0,
                          qd0, h, r, start, n_t, bload[1], racc, qs, zr, zi, zcr, zci, qk, qdk, c0, cd0, c1, cd1,
                          cm, cdm, correct, dld, ax, rot_only)
        if geo and not unstable:
            rerun = False
            if not peak <= scale:  # diverges under its axial force: masked, rerun without it
                unstable = True
                rerun = True
            else:
                # the links' elastic transverse inertia adds to the joint force at C and so to
                # both links' axial forces; one more pass with the corrected forces
                for k in range(n_nodes):
                    kk = min(max(k - 1, 0), n_out - 1)  # mechanics._link.at_all_nodes
                    r3 = ral3 * racc[0, kk]
                    r4 = ral4 * racc[1, kk]
                    c3, s3, c4, s4, sin43 = kin[k, 0], kin[k, 1], kin[k, 2], kin[k, 3], kin[k, 4]
                    dfx = (r3 * c4 + r4 * c3) / sin43
                    dfy = (r3 * s4 + r4 * s3) / sin43
                    ncoef[k, 0, 0] += dfx * c3 + dfy * s3
                    ncoef[k, 1, 0] += -(dfx * c4 + dfy * s4)
                # only the constant term N_0 changed: its column and its rate
                _fill_geo(pc, ncoef, den, True, 1)
                _rates(pc, dpc, h, 1)
                _start(quasi, has_c, load, om2[n], pc, dpc, gm, mb, h, d0, q0, qd0, amat, rhs, tmp)
                peak = _step(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo,
                                  has_c, q0, qd0, h, r, start, n_t, bload[1], racc, qs, zr, zi, zcr, zci, qk, qdk,
                                  c0, cd0, c1, cd1, cm, cdm, False, dld, ax, False)
                if not peak <= scale:  # the correction tipped it over
                    unstable = True
                    rerun = True
            if rerun:
                _fill_geo(pc, ncoef, den, False, n_geo)
                _rates(pc, dpc, h, n_geo)  # the rotating-frame column is unchanged
                _start(quasi, has_c, load, om2[n], pc, dpc, gm, mb, h, d0, q0, qd0, amat, rhs, tmp)
                peak = _step(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo,
                                  has_c, q0, qd0, h, r, start, n_t, bload[1], racc, qs, zr, zi, zcr, zci, qk, qdk,
                                  c0, cd0, c1, cd1, cm, cdm, False, dld, ax, rotating)
        buckles[n] = unstable
        # responses at the output times (kinematics nodes are one ahead: they start at -h)
        dmax0 = 0.0
        dmax1 = 0.0
        dnan = False
        nf = 0.0
        full = not peak <= 1e100
        for o in range(n_t):
            node = start + o * r + 1
            c3, s3, c4, s4, sin43 = kin[node, 0], kin[node, 1], kin[node, 2], kin[node, 3], kin[node, 4]
            bx, by, cx, cy = kin[node, 5], kin[node, 6], kin[node, 7], kin[node, 8]
            # quasi-static joint displacement from the links' elongations int N / (E A) dx
            dl0 = lens[0] / ea[n, 0] * (ncoef[node, 0, 0] + ncoef[node, 0, 1] / 2 + ncoef[node, 0, 2] / 3)
            dl1 = lens[1] / ea[n, 1] * (ncoef[node, 1, 0] + ncoef[node, 1, 1] / 2 + ncoef[node, 1, 2] / 3)
            dcx = (dl0 * s4 - dl1 * s3) / sin43
            dcy = (c3 * dl1 - c4 * dl0) / sin43
            nf += dcx * 0.0 + dcy * 0.0 + ncoef[node, 0, 0] * 0.0 + ncoef[node, 1, 0] * 0.0
            ser[0, o] = 0.5 * l2 * cth[o]
            ser[1, o] = 0.5 * l2 * sth[o]
            for lk in range(2):
                ob = lk * mb
                oa = 2 * mb + lk * ma
                length = lens[lk]
                w_mid = bmid[0] * qs[o, ob]
                for i in range(1, mb):
                    w_mid = w_mid + bmid[i] * qs[o, ob + i]
                u_lin = amid[0] * qs[o, oa]
                for i in range(1, ma):
                    u_lin = u_lin + amid[i] * qs[o, oa + i]
                sh = 0.0
                sl = 0.0
                for a_ in range(mb):
                    for b_ in range(a_, mb):
                        prod = qs[o, ob + a_] * qs[o, ob + b_]
                        cl = slope2[a_, b_]
                        if cl != 0.0:
                            sl = sl + cl * prod
                        if full:
                            # the midpoint's axial shortening, a response nobody reads here: built
                            # only to see whether it is finite (with every |q| <= 1e100 it is)
                            cs = shorten2[a_, b_]
                            if cs != 0.0:
                                sh = sh + cs * prod
                u_abs = u_lin - 0.5 * sl / length
                if lk == 0:
                    co, so, sx, sy = c3, s3, bx, by
                else:
                    co, so, sx, sy = c4, s4, l1 + 0.0 * bx, 0.0 * bx
                px = 0.5 * (sx + cx) + co * u_abs - so * w_mid + 0.5 * dcx
                py = 0.5 * (sy + cy) + so * u_abs + co * w_mid + 0.5 * dcy
                ser[2 + 2 * lk, o] = px
                ser[3 + 2 * lk, o] = py
                ser[6 + lk, o] = w_mid
                nf += px * 0.0 + py * 0.0 + w_mid * 0.0 + (u_lin + sh / length) * 0.0
                ad = abs(w_mid)
                if ad != ad:
                    dnan = True
                elif lk == 0 and ad > dmax0:
                    dmax0 = ad
                elif lk == 1 and ad > dmax1:
                    dmax1 = ad
                if full:
                    # the link's stress (responses nobody reads here) is finite when its modal
                    # coordinates are: they enter it linearly with O(E h / L^2) coefficients
                    for i in range(mb):
                        nf += (e_mod[n, lk] * hh[n, lk] * qs[o, ob + i] / length**2) * 0.0
        dratio[n, 0] = np.nan if dnan else dmax0 / l3
        dratio[n, 1] = np.nan if dnan else dmax1 / l4
        # a link never in compression has buckling ratio 0 (safety +inf): a real value, which the
        # simulator keeps valid, as here; a NaN ratio is caught by the caller's finiteness test
        finite[n] = (ok and nf == 0.0 and np.isfinite(dratio[n, 0]) and np.isfinite(dratio[n, 1])
                     and np.isfinite(area[n, 0] * area[n, 1]))
        # Eqs. 24 and 30, as synthesis.error.normalized_rms (x and y terms summed inside the root)
        for j in range(5):
            if not want[j]:
                continue
            c_a = 0 if j == 0 else (2 if j == 1 else (4 if j == 2 else (6 if j == 3 else 7)))
            n_c = 2 if j < 3 else 1
            acc2 = 0.0
            rng0 = 0.0
            rng1 = 0.0
            for cc in range(n_c):
                col = c_a + cc
                if cand:
                    hi = ser[col, 0]
                    lo = ser[col, 0]
                    for o in range(1, n_t):
                        hi = max(hi, ser[col, o])
                        lo = min(lo, ser[col, o])
                    rng = hi - lo
                else:
                    rng = trange[col]
                rng = np.nan if rng != rng else max(rng, floor[col])
                if cc == 0:
                    rng0 = rng
                else:
                    rng1 = rng
            for o in range(n_t):
                d = (ser[c_a, o] - tgt[c_a, o]) / rng0
                s_ = d * d
                if n_c == 2:
                    d = (ser[c_a + 1, o] - tgt[c_a + 1, o]) / rng1
                    s_ = s_ + d * d
                acc2 += s_
            err[n, j] = np.sqrt(acc2 / n_t)
    return 0


if _numba is not None:
    _njit = _numba.njit(cache=True, error_model="numpy")
    _coupling_at = _njit(_coupling_at_py)
    _apply2 = _njit(_apply2_py)
    _block_matrix = _njit(_block_matrix_py)
    _start = _njit(_start_py)
    _propagate = _njit(_propagate_py)
    _same_bits = _njit(_same_bits_py)
    _split_step = _njit(_split_step_py)
    _step = _njit(_step_py)
    _rates = _njit(_rates_py)
    _fill_geo = _njit(_fill_geo_py)
    _kernel = _njit(_kernel_py)
else:  # pragma: no cover
    _coupling_at = _apply2 = _block_matrix = _start = _propagate = _step = _rates = _fill_geo = _kernel = None
    _same_bits = _split_step = None

kernel = _kernel
