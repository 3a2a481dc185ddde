"""The fused kernels' coupled propagation of one design, each in one compiled function.

:func:`propagate_coupled` is the PECE step of :func:`._fused_slider_crank._propagate_py` (the
recurrences of :mod:`.modal`) for a design whose coupling coefficients are all finite: the
coupling matrix ``C = sum_j p_j G_j`` and its rate are built at every grid node and applied to
the predictor and the corrector with the same products summed in the same order as the
entry-by-entry route, so the results are the same bits
(``tests/mechanics/test_fused_slider_crank.py`` checks both routes against each other). That
route skips the zero entries of the modal matrices, this one adds their products: for a finite
coefficient ``p * 0`` is ``+-0``, and adding ``+-0`` to a sum that starts at ``+0.0`` leaves it
unchanged (the sum is never ``-0.0``), which is why the kernel takes this route only when every
coefficient is finite.
:func:`propagate_coupled_links` is the same for the four-bar's two links (a coupling block per
link, the rotating-frame term on the diagonal), the coupled route of
:func:`._fused_four_bar_kernel._propagate_py` (``tests/mechanics/test_fused_four_bar.py``).

Why a separate function written this way: calling small compiled helpers once or twice per step
passed about forty words of array descriptors each time, and per-mode loops over a dozen
separate arrays made LLVM version them behind run-time overlap checks on every step (with AVX-512
and six modes the vector body never ran). Here the per-mode weights and the state live in two
small local arrays, read and written field by field, and nothing is called inside the step loop.
"""

from __future__ import annotations

import numpy as np

__all__ = ["propagate_coupled", "propagate_coupled_links"]

try:
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]

# fields of the per-mode weight array: the step's exponential (2), the load weights at the four
# grid times (4 + 4), the coupling's Hermite weights (4 + 4), -zeta w, the damped frequency,
# 2 zeta w, w^2, and for propagate_coupled the damped frequency's reciprocal (q = Im z / w_d) and
# the coupling's Hermite weights that multiply a rate, times h (real, imaginary): h w_1, h w_3 and
# h (w_2 + w_3), the weight of h c'(0) in the predictor's c(0) + h c'(0) (bending modes; the
# axial modes, which no coupling reaches, multiply their zero rate by h)
_ER, _EI, _WLR, _WLI, _WCR, _WCI, _S2R, _WD, _TZ, _OM2, _IWD = 0, 1, 2, 6, 10, 14, 18, 19, 20, 21, 22
_W1H, _W3H, _W23H, _NW = 23, 25, 27, 29
# fields of the state array: z and the corrector's z (real, imaginary), q, q', the coupling at
# the step's start and end and their rates
_ZR, _ZI, _ZCR, _ZCI, _Q, _QD, _C0, _CD0, _C1, _CD1, _NS = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10


def _propagate_coupled_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, mb, q0, qd0, h,
                          r, start, n_t, rates, qs, qds, qdds):  # pragma: no mutate block (numba)
    # design n's propagation from (q0, qd0) at grid index 1; keeps q (and, with rates, q' and q'')
    # at the output steps and returns the peak |q| over every step (NaN if any is NaN)
    m = q0.shape[0]
    n_out = load.shape[0] - 2
    ne = mb * mb
    w = np.empty((m, _NW))
    _weights(n, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, h, w)
    st = np.zeros((m, _NS))  # the coupling is zero on the axial modes (offset mb and up)
    cc = np.empty((ne, 2))  # C and C' at the step's end node, transposed and flat (cc[b * mb + a] is C[a, b])
    for i in range(m):
        st[i, _ZR] = qd0[i] - w[i, _S2R] * q0[i]
        st[i, _ZI] = w[i, _WD] * q0[i]
        st[i, _Q] = q0[i]
        st[i, _QD] = qd0[i]
    peak = 0.0
    nxt = start  # next output step and its index (no integer division in the loop)
    o = 0
    for k in range(n_out):
        # C and C' at node k + 1: the start's coupling (k = 0), then the predictor's and the
        # corrector's of the step that ends there; each entry summed over j ascending from 0.0
        for e in range(ne):
            cc[e, 0] = 0.0
            cc[e, 1] = 0.0
        for jj in range(gt.shape[0]):
            p, dp = pc[k + 1, jj], dpc[k + 1, jj]
            for e in range(ne):
                cc[e, 0] += p * gt[jj, e]
                cc[e, 1] += dp * gt[jj, e]
        if k > 0:
            # predict with the start's coupling, as modal._kernel_py
            for i in range(m):
                g0 = load[k - 1, i]
                g1 = load[k, i]
                g2 = load[k + 1, i]
                g3 = load[k + 2, i]
                dr = w[i, _WLR] * g0 + w[i, _WLR + 1] * g1 + w[i, _WLR + 2] * g2 + w[i, _WLR + 3] * g3
                di = w[i, _WLI] * g0 + w[i, _WLI + 1] * g1 + w[i, _WLI + 2] * g2 + w[i, _WLI + 3] * g3
                zr = st[i, _ZR]
                zi = st[i, _ZI]
                a0 = st[i, _C0]
                zcr = w[i, _ER] * zr - w[i, _EI] * zi + dr
                zci = w[i, _ER] * zi + w[i, _EI] * zr + di
                if i < mb:
                    cd = st[i, _CD0]
                    zcr -= w[i, _WCR] * a0 + w[i, _W1H] * cd
                    zci -= w[i, _WCI] * a0 + w[i, _W1H + 1] * cd
                    pr = zcr - w[i, _WCR + 2] * a0 - w[i, _W23H] * cd
                    pi = zci - w[i, _WCI + 2] * a0 - w[i, _W23H + 1] * cd
                else:
                    # an axial mode: its coupling is the zeroed state's 0.0, in the form the
                    # unrolled route measured fastest for it (the rate times h, not the weights)
                    a1 = h * st[i, _CD0]
                    zcr -= w[i, _WCR] * a0 + w[i, _WCR + 1] * a1
                    zci -= w[i, _WCI] * a0 + w[i, _WCI + 1] * a1
                    pr = zcr - w[i, _WCR + 2] * (a0 + a1) - w[i, _WCR + 3] * a1
                    pi = zci - w[i, _WCI + 2] * (a0 + a1) - w[i, _WCI + 3] * a1
                st[i, _ZCR] = zcr
                st[i, _ZCI] = zci
                q = pi * w[i, _IWD]
                st[i, _Q] = q
                st[i, _QD] = pr + w[i, _S2R] * q
            for a in range(mb):
                c = 0.0
                cd = 0.0
                for b in range(mb):
                    c += cc[b * mb + a, 0] * st[b, _Q]
                    cd += cc[b * mb + a, 1] * st[b, _Q] + cc[b * mb + a, 0] * st[b, _QD]
                st[a, _C1] = c
                st[a, _CD1] = cd
            # correct with the predicted end's coupling
            for i in range(m):
                if i < mb:
                    zr = st[i, _ZCR] - w[i, _WCR + 2] * st[i, _C1] - w[i, _W3H] * st[i, _CD1]
                    zi = st[i, _ZCI] - w[i, _WCI + 2] * st[i, _C1] - w[i, _W3H + 1] * st[i, _CD1]
                else:
                    b1 = h * st[i, _CD1]
                    zr = st[i, _ZCR] - w[i, _WCR + 2] * st[i, _C1] - w[i, _WCR + 3] * b1
                    zi = st[i, _ZCI] - w[i, _WCI + 2] * st[i, _C1] - w[i, _WCI + 3] * b1
                st[i, _ZR] = zr
                st[i, _ZI] = zi
                q = zi * w[i, _IWD]
                st[i, _Q] = q
                st[i, _QD] = zr + w[i, _S2R] * q
        # the coupling at the step's end from the corrected state: the next step's start
        for a in range(mb):
            c = 0.0
            cd = 0.0
            for b in range(mb):
                c += cc[b * mb + a, 0] * st[b, _Q]
                cd += cc[b * mb + a, 1] * st[b, _Q] + cc[b * mb + a, 0] * st[b, _QD]
            st[a, _C0] = c
            st[a, _CD0] = cd
        for i in range(m):
            v = abs(st[i, _Q])
            if v != v or peak != peak:
                peak = np.nan
            elif v > peak:
                peak = v
        if k == nxt and o < n_t:
            for i in range(m):
                qs[o, i] = st[i, _Q]
            if rates:  # the slider's elastic rates need them; the rest reads q only
                for i in range(m):
                    qds[o, i] = st[i, _QD]
                    qdds[o, i] = load[k + 1, i] - st[i, _C0] - w[i, _TZ] * st[i, _QD] - w[i, _OM2] * st[i, _Q]
            o += 1
            nxt += r
    return peak


def _weights_py(n, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, h, w):  # pragma: no mutate block (numba)
    # design n's per-mode weights into the local array w (fields _ER ... _W23H)
    for i in range(w.shape[0]):
        w[i, _ER] = er[n, i]
        w[i, _EI] = ei[n, i]
        for j in range(4):
            w[i, _WLR + j] = wlr[n, i, j]
            w[i, _WLI + j] = wli[n, i, j]
            w[i, _WCR + j] = wcr[n, i, j]
            w[i, _WCI + j] = wci[n, i, j]
        w[i, _S2R] = s2r[n, i]
        w[i, _WD] = wd[n, i]
        w[i, _TZ] = tz[n, i]
        w[i, _OM2] = om2[n, i]
        w[i, _IWD] = 1.0 / wd[n, i]
        w[i, _W1H] = wcr[n, i, 1] * h
        w[i, _W1H + 1] = wci[n, i, 1] * h
        w[i, _W3H] = wcr[n, i, 3] * h
        w[i, _W3H + 1] = wci[n, i, 3] * h
        w[i, _W23H] = (wcr[n, i, 2] + wcr[n, i, 3]) * h
        w[i, _W23H + 1] = (wci[n, i, 2] + wci[n, i, 3]) * h


def _propagate_coupled_links_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, mb,
                                q0, qd0, h, r, start, n_t, bl1, racc, qs, keep_r):  # pragma: no mutate block (numba)
    # design n's propagation from (q0, qd0) at grid index 1, the links' bending blocks at offsets
    # 0 and mb; keeps q at the output steps and, with keep_r, each link's elastic transverse
    # inertia sum_i load1_i qdd_i at every step (racc); returns the peak |q| (NaN if any is NaN)
    m = q0.shape[0]
    n_out = load.shape[0] - 2
    ne = mb * mb
    rot = gt.shape[0] > n_geo
    w = np.empty((m, _NW))
    _weights(n, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, h, w)
    st = np.zeros((m, _NS))  # the coupling is zero on the axial modes (offset 2 mb and up)
    # per link (columns 2 lk, 2 lk + 1) C and C' at the step's end node, transposed and flat
    cc = np.empty((ne, 4))
    for i in range(m):
        st[i, _ZR] = qd0[i] - w[i, _S2R] * q0[i]
        st[i, _ZI] = w[i, _WD] * q0[i]
        st[i, _Q] = q0[i]
        st[i, _QD] = qd0[i]
    peak = 0.0
    nxt = start
    o = 0
    for k in range(n_out):
        # as _fused_four_bar_kernel._coupling_at: the dense geometric matrices summed over j
        # ascending from 0.0, then the rotating-frame identity on the diagonal
        for lk in range(2):
            for e in range(ne):
                cc[e, 2 * lk] = 0.0
                cc[e, 2 * lk + 1] = 0.0
            for jj in range(n_geo):
                p, dp = pc[k + 1, lk, jj], dpc[k + 1, lk, jj]
                for e in range(ne):
                    cc[e, 2 * lk] += p * gt[jj, e]
                    cc[e, 2 * lk + 1] += dp * gt[jj, e]
            if rot:
                for a in range(mb):
                    cc[a * mb + a, 2 * lk] += pc[k + 1, lk, n_geo]
                    cc[a * mb + a, 2 * lk + 1] += dpc[k + 1, lk, n_geo]
        if k > 0:
            for i in range(m):
                g0 = load[k - 1, i]
                g1 = load[k, i]
                g2 = load[k + 1, i]
                g3 = load[k + 2, i]
                dr = w[i, _WLR] * g0 + w[i, _WLR + 1] * g1 + w[i, _WLR + 2] * g2 + w[i, _WLR + 3] * g3
                di = w[i, _WLI] * g0 + w[i, _WLI + 1] * g1 + w[i, _WLI + 2] * g2 + w[i, _WLI + 3] * g3
                zr = st[i, _ZR]
                zi = st[i, _ZI]
                a0 = st[i, _C0]
                a1 = h * st[i, _CD0]
                zcr = w[i, _ER] * zr - w[i, _EI] * zi + dr
                zci = w[i, _ER] * zi + w[i, _EI] * zr + di
                zcr -= w[i, _WCR] * a0 + w[i, _WCR + 1] * a1
                zci -= w[i, _WCI] * a0 + w[i, _WCI + 1] * a1
                st[i, _ZCR] = zcr
                st[i, _ZCI] = zci
                pr = zcr - w[i, _WCR + 2] * (a0 + a1) - w[i, _WCR + 3] * a1
                pi = zci - w[i, _WCI + 2] * (a0 + a1) - w[i, _WCI + 3] * a1
                q = pi / w[i, _WD]
                st[i, _Q] = q
                st[i, _QD] = pr + w[i, _S2R] * q
            _apply_links(cc, mb, st, _C1, _CD1)
            for i in range(m):
                b1 = h * st[i, _CD1]
                zr = st[i, _ZCR] - w[i, _WCR + 2] * st[i, _C1] - w[i, _WCR + 3] * b1
                zi = st[i, _ZCI] - w[i, _WCI + 2] * st[i, _C1] - w[i, _WCI + 3] * b1
                st[i, _ZR] = zr
                st[i, _ZI] = zi
                q = zi / w[i, _WD]
                st[i, _Q] = q
                st[i, _QD] = zr + w[i, _S2R] * q
        _apply_links(cc, mb, st, _C0, _CD0)
        for i in range(m):
            v = abs(st[i, _Q])
            if v != v or peak != peak:
                peak = np.nan
            elif v > peak:
                peak = v
        # combine(load1, qdd) per link, in the order of mechanics._link.combine
        for lk in range(2 if keep_r else 0):
            o_ = lk * mb
            acc = 0.0
            for i in range(mb):
                qdd = (load[k + 1, o_ + i] - st[o_ + i, _C0] - w[o_ + i, _TZ] * st[o_ + i, _QD]
                       - w[o_ + i, _OM2] * st[o_ + i, _Q])
                acc = bl1[i] * qdd if i == 0 else acc + bl1[i] * qdd
            racc[lk, k] = acc
        if k == nxt and o < n_t:
            for i in range(m):
                qs[o, i] = st[i, _Q]
            o += 1
            nxt += r
    return peak


def _apply_links_py(cc, mb, st, fc, fcd):  # pragma: no mutate block (numba)
    # c = C q and c' = C' q + C q' on both bending blocks into the state's fields fc, fcd; each
    # row adds its products in column order from 0.0, as _fused_four_bar_kernel._apply2
    for lk in range(2):
        o = lk * mb
        for a in range(mb):
            c = 0.0
            cd = 0.0
            for b in range(mb):
                c += cc[b * mb + a, 2 * lk] * st[o + b, _Q]
                cd += cc[b * mb + a, 2 * lk + 1] * st[o + b, _Q] + cc[b * mb + a, 2 * lk] * st[o + b, _QD]
            st[o + a, fc] = c
            st[o + a, fcd] = cd


# "# pragma: no mutate block": numba cannot compile the trampolines of mutation testing
if _numba is not None:
    _njit = _numba.njit(cache=True, error_model="numpy")
    # inlined in numba's IR: a compiled call would pass the arrays' descriptors on every step
    _inline = _numba.njit(cache=True, error_model="numpy", inline="always")
    _weights = _inline(_weights_py)
    _apply_links = _inline(_apply_links_py)
    propagate_coupled = _njit(_propagate_coupled_py)
    propagate_coupled_links = _njit(_propagate_coupled_links_py)
else:  # pragma: no cover
    propagate_coupled = propagate_coupled_links = _weights = _apply_links = None
