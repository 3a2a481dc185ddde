"""Writes flexmech_problems/mechanics/_fused_coupled_unrolled.py: propagate_coupled unrolled.

Run:  python docs/scripts/gen_unrolled_coupled.py

The unrolled route is :func:`._fused_coupled._propagate_coupled_py` for MB bending and MA axial
modes with every weight, state and coupling entry in a scalar local: the same floating-point
operations in the same order (each line below mirrors a line of the general route), so the same
bits (tests/mechanics/test_fused_coupled_unrolled.py checks it). The axial modes' coupling is the
literal 0.0 the general route's zeroed state holds.
"""

from __future__ import annotations

import pathlib

MB, MA = 4, 2
NAX = 2  # the four-bar's axial modes, both links together
M = MB + MA
NE = MB * MB
OUT = pathlib.Path(__file__).resolve().parents[2] / "flexmech_problems" / "mechanics" / "_fused_coupled_unrolled.py"


def body():
    L = []
    a = L.append
    for i in range(M):
        a(f"er{i} = er[n, {i}]")
        a(f"ei{i} = ei[n, {i}]")
        for j in range(4):
            a(f"wlr{i}_{j} = wlr[n, {i}, {j}]")
            a(f"wli{i}_{j} = wli[n, {i}, {j}]")
            a(f"wcr{i}_{j} = wcr[n, {i}, {j}]")
            a(f"wci{i}_{j} = wci[n, {i}, {j}]")
        for part in ("wcr", "wci") if i < MB else ():
            a(f"{part}{i}_1h = {part}{i}_1 * h")
            a(f"{part}{i}_3h = {part}{i}_3 * h")
            a(f"{part}{i}_23h = ({part}{i}_2 + {part}{i}_3) * h")
        a(f"s2r{i} = s2r[n, {i}]")
        a(f"wd{i} = wd[n, {i}]")
        a(f"tz{i} = tz[n, {i}]")
        a(f"om2{i} = om2[n, {i}]")
        a(f"iwd{i} = 1.0 / wd[n, {i}]")
    for i in range(M):
        a(f"zr{i} = qd0[{i}] - s2r{i} * q0[{i}]")
        a(f"zi{i} = wd{i} * q0[{i}]")
        a(f"qq{i} = q0[{i}]")
        a(f"qv{i} = qd0[{i}]")
    for i in range(MB):
        a(f"c0_{i} = 0.0")
        a(f"cd0_{i} = 0.0")
    a("peak = 0.0")
    a("nxt = start")
    a("o = 0")
    a("for k in range(n_out):")
    S = "    "
    for e in range(NE):
        a(S + f"g{e} = 0.0")
        a(S + f"h{e} = 0.0")
    a(S + "for jj in range(ncol):")
    a(S * 2 + "p, dp = pc[k + 1, jj], dpc[k + 1, jj]")
    for e in range(NE):
        a(S * 2 + f"g{e} += p * gt[jj, {e}]")
        a(S * 2 + f"h{e} += dp * gt[jj, {e}]")
    a(S + "if k > 0:")
    T = S * 2
    for i in range(M):
        a(T + f"g0_ = load[k - 1, {i}]")
        a(T + f"g1_ = load[k, {i}]")
        a(T + f"g2_ = load[k + 1, {i}]")
        a(T + f"g3_ = load[k + 2, {i}]")
        a(T + f"dr = wlr{i}_0 * g0_ + wlr{i}_1 * g1_ + wlr{i}_2 * g2_ + wlr{i}_3 * g3_")
        a(T + f"di = wli{i}_0 * g0_ + wli{i}_1 * g1_ + wli{i}_2 * g2_ + wli{i}_3 * g3_")
        if i < MB:
            a(T + f"zcr = er{i} * zr{i} - ei{i} * zi{i} + dr")
            a(T + f"zci = er{i} * zi{i} + ei{i} * zr{i} + di")
            a(T + f"zcr -= wcr{i}_0 * c0_{i} + wcr{i}_1h * cd0_{i}")
            a(T + f"zci -= wci{i}_0 * c0_{i} + wci{i}_1h * cd0_{i}")
            a(T + f"zcr{i} = zcr")
            a(T + f"zci{i} = zci")
            a(T + f"pr = zcr - wcr{i}_2 * c0_{i} - wcr{i}_23h * cd0_{i}")
            a(T + f"pi = zci - wci{i}_2 * c0_{i} - wci{i}_23h * cd0_{i}")
        else:  # the axial modes' zero coupling in the general route's form for them
            a(T + "a0 = 0.0")
            a(T + "a1 = h * 0.0")
            a(T + f"zcr = er{i} * zr{i} - ei{i} * zi{i} + dr")
            a(T + f"zci = er{i} * zi{i} + ei{i} * zr{i} + di")
            a(T + f"zcr -= wcr{i}_0 * a0 + wcr{i}_1 * a1")
            a(T + f"zci -= wci{i}_0 * a0 + wci{i}_1 * a1")
            a(T + f"zcr{i} = zcr")
            a(T + f"zci{i} = zci")
            a(T + f"pr = zcr - wcr{i}_2 * (a0 + a1) - wcr{i}_3 * a1")
            a(T + f"pi = zci - wci{i}_2 * (a0 + a1) - wci{i}_3 * a1")
        a(T + f"qq{i} = pi * iwd{i}")
        a(T + f"qv{i} = pr + s2r{i} * qq{i}")
    for r_ in range(MB):
        a(T + "c = 0.0")
        a(T + "cd = 0.0")
        for b in range(MB):
            e = b * MB + r_
            a(T + f"c += g{e} * qq{b}")
            a(T + f"cd += h{e} * qq{b} + g{e} * qv{b}")
        a(T + f"c1_{r_} = c")
        a(T + f"cd1_{r_} = cd")
    for i in range(M):
        if i < MB:
            a(T + f"zr{i} = zcr{i} - wcr{i}_2 * c1_{i} - wcr{i}_3h * cd1_{i}")
            a(T + f"zi{i} = zci{i} - wci{i}_2 * c1_{i} - wci{i}_3h * cd1_{i}")
        else:
            a(T + "b1 = h * 0.0")
            a(T + f"zr{i} = zcr{i} - wcr{i}_2 * 0.0 - wcr{i}_3 * b1")
            a(T + f"zi{i} = zci{i} - wci{i}_2 * 0.0 - wci{i}_3 * b1")
        a(T + f"qq{i} = zi{i} * iwd{i}")
        a(T + f"qv{i} = zr{i} + s2r{i} * qq{i}")
    for r_ in range(MB):
        a(S + "c = 0.0")
        a(S + "cd = 0.0")
        for b in range(MB):
            e = b * MB + r_
            a(S + f"c += g{e} * qq{b}")
            a(S + f"cd += h{e} * qq{b} + g{e} * qv{b}")
        a(S + f"c0_{r_} = c")
        a(S + f"cd0_{r_} = cd")
    for i in range(M):
        a(S + f"v = abs(qq{i})")
        a(S + "if v != v or peak != peak:")
        a(S * 2 + "peak = np.nan")
        a(S + "elif v > peak:")
        a(S * 2 + "peak = v")
    a(S + "if k == nxt and o < n_t:")
    for i in range(M):
        a(T + f"qs[o, {i}] = qq{i}")
    a(T + "if rates:")
    for i in range(M):
        a(T + S + f"qds[o, {i}] = qv{i}")
        c0 = f"c0_{i}" if i < MB else "0.0"
        a(T + S + f"qdds[o, {i}] = load[k + 1, {i}] - {c0} - tz{i} * qv{i} - om2{i} * qq{i}")
    a(T + "o += 1")
    a(T + "nxt += r")
    a("return peak")
    return L


def _peak(a, modes, S, T):
    for i in modes:
        a(S + f"v = abs(qq{i})")
        a(S + "if v != v or peak != peak:")
        a(T + "peak = np.nan")
        a(S + "elif v > peak:")
        a(T + "peak = v")


def body_load_shares():
    # the four-bar's axial modes and the bending modes' load shares, once per design: the lines of
    # _fused_coupled._propagate_coupled_links_py that do not depend on the coupling (its axial
    # modes carry none: a0 = 0.0, a1 = h * 0.0 and a corrector with the literal 0.0 coupling, as
    # there; the axial predictor's q and q' feed nothing and are left out)
    ML = 2 * MB + NAX
    L = []
    a = L.append
    for i in range(ML):
        for j in range(4):
            a(f"wlr{i}_{j} = wlr[n, {i}, {j}]")
            a(f"wli{i}_{j} = wli[n, {i}, {j}]")
    for i in range(2 * MB, ML):
        a(f"er{i} = er[n, {i}]")
        a(f"ei{i} = ei[n, {i}]")
        for j in range(4):
            a(f"wcr{i}_{j} = wcr[n, {i}, {j}]")
            a(f"wci{i}_{j} = wci[n, {i}, {j}]")
        a(f"s2r{i} = s2r[n, {i}]")
        a(f"wd{i} = wd[n, {i}]")
    for i in range(2 * MB, ML):
        a(f"zr{i} = qd0[{i}] - s2r{i} * q0[{i}]")
        a(f"zi{i} = wd{i} * q0[{i}]")
        a(f"qq{i} = q0[{i}]")
    a("peak = 0.0")
    a("nxt = start")
    a("o = 0")
    a("for k in range(n_out):")
    S = "    "
    T = S * 2
    a(S + "if k > 0:")
    for i in range(ML):
        a(T + f"g0_ = load[k - 1, {i}]")
        a(T + f"g1_ = load[k, {i}]")
        a(T + f"g2_ = load[k + 1, {i}]")
        a(T + f"g3_ = load[k + 2, {i}]")
        a(T + f"dr = wlr{i}_0 * g0_ + wlr{i}_1 * g1_ + wlr{i}_2 * g2_ + wlr{i}_3 * g3_")
        a(T + f"di = wli{i}_0 * g0_ + wli{i}_1 * g1_ + wli{i}_2 * g2_ + wli{i}_3 * g3_")
        if i < 2 * MB:
            a(T + f"dld[k, {2 * i}] = dr")
            a(T + f"dld[k, {2 * i + 1}] = di")
            continue
        a(T + "a0 = 0.0")
        a(T + "a1 = h * 0.0")
        a(T + f"zcr = er{i} * zr{i} - ei{i} * zi{i} + dr")
        a(T + f"zci = er{i} * zi{i} + ei{i} * zr{i} + di")
        a(T + f"zcr -= wcr{i}_0 * a0 + wcr{i}_1 * a1")
        a(T + f"zci -= wci{i}_0 * a0 + wci{i}_1 * a1")
        a(T + "b1 = h * 0.0")
        a(T + f"zr{i} = zcr - wcr{i}_2 * 0.0 - wcr{i}_3 * b1")
        a(T + f"zi{i} = zci - wci{i}_2 * 0.0 - wci{i}_3 * b1")
        a(T + f"qq{i} = zi{i} / wd{i}")
    _peak(a, range(2 * MB, ML), S, T)
    a(S + "if k == nxt and o < n_t:")
    for i in range(2 * MB, ML):
        a(T + f"qs[o, {i}] = qq{i}")
    a(T + "o += 1")
    a(T + "nxt += r")
    a("return peak")
    return L


def body_bending(rotating_only):
    # _fused_coupled._propagate_coupled_links_py's two bending blocks (offsets 0 and MB), the load
    # shares read from body_load_shares' dld. rotating_only: every geometric coefficient is 0.0, so
    # the general route's entries are +0.0 off the diagonal and 0.0 + p on it, its rows
    # 0.0 + C_aa q_a and 0.0 + (C'_aa q_a + C_aa q'_a) (adding +-0 changes neither a nonzero sum
    # nor +0.0) as long as q and q' are finite: fv sums q' * 0.0, and a non-finite q' or q (the
    # peak) returns NaN, for the caller to take the dense route
    ML = 2 * MB
    L = []
    a = L.append
    for i in range(ML):
        a(f"er{i} = er[n, {i}]")
        a(f"ei{i} = ei[n, {i}]")
        for j in range(4):
            a(f"wcr{i}_{j} = wcr[n, {i}, {j}]")
            a(f"wci{i}_{j} = wci[n, {i}, {j}]")
        a(f"s2r{i} = s2r[n, {i}]")
        a(f"wd{i} = wd[n, {i}]")
        if not rotating_only:
            a(f"tz{i} = tz[n, {i}]")
            a(f"om2{i} = om2[n, {i}]")
    if not rotating_only:
        for i in range(MB):
            a(f"wb{i} = bl1[{i}]")
    for i in range(ML):
        a(f"zr{i} = qd0[{i}] - s2r{i} * q0[{i}]")
        a(f"zi{i} = wd{i} * q0[{i}]")
        a(f"qq{i} = q0[{i}]")
        a(f"qv{i} = qd0[{i}]")
    for i in range(ML):
        a(f"c0_{i} = 0.0")
        a(f"cd0_{i} = 0.0")
    a("peak = 0.0")
    if rotating_only:
        a("fv = 0.0")
    a("nxt = start")
    a("o = 0")
    a("for k in range(n_out):")
    S = "    "
    T = S * 2
    for lk in range(2):
        if rotating_only:
            for r_ in range(MB):
                e = r_ * MB + r_
                a(S + f"g{lk}_{e} = 0.0 + pc[k + 1, {lk}, n_geo]")
                a(S + f"h{lk}_{e} = 0.0 + dpc[k + 1, {lk}, n_geo]")
            continue
        for e in range(NE):
            a(S + f"g{lk}_{e} = 0.0")
            a(S + f"h{lk}_{e} = 0.0")
        a(S + "for jj in range(n_geo):")
        a(T + f"p, dp = pc[k + 1, {lk}, jj], dpc[k + 1, {lk}, jj]")
        for e in range(NE):
            a(T + f"g{lk}_{e} += p * gt[jj, {e}]")
            a(T + f"h{lk}_{e} += dp * gt[jj, {e}]")
        a(S + "if rot:")
        for r_ in range(MB):
            e = r_ * MB + r_
            a(T + f"g{lk}_{e} += pc[k + 1, {lk}, n_geo]")
            a(T + f"h{lk}_{e} += dpc[k + 1, {lk}, n_geo]")

    def apply(ind, fc, fcd):
        for lk in range(2):
            for r_ in range(MB):
                j = lk * MB + r_
                if rotating_only:
                    e = r_ * MB + r_
                    a(ind + f"{fc}{j} = 0.0 + g{lk}_{e} * qq{j}")
                    a(ind + f"{fcd}{j} = 0.0 + (h{lk}_{e} * qq{j} + g{lk}_{e} * qv{j})")
                    continue
                a(ind + "c = 0.0")
                a(ind + "cd = 0.0")
                for b in range(MB):
                    e = b * MB + r_
                    a(ind + f"c += g{lk}_{e} * qq{lk * MB + b}")
                    a(ind + f"cd += h{lk}_{e} * qq{lk * MB + b} + g{lk}_{e} * qv{lk * MB + b}")
                a(ind + f"{fc}{j} = c")
                a(ind + f"{fcd}{j} = cd")

    a(S + "if k > 0:")
    for i in range(ML):
        a(T + f"dr = dld[k, {2 * i}]")
        a(T + f"di = dld[k, {2 * i + 1}]")
        a(T + f"a0 = c0_{i}")
        a(T + f"a1 = h * cd0_{i}")
        a(T + f"zcr = er{i} * zr{i} - ei{i} * zi{i} + dr")
        a(T + f"zci = er{i} * zi{i} + ei{i} * zr{i} + di")
        a(T + f"zcr -= wcr{i}_0 * a0 + wcr{i}_1 * a1")
        a(T + f"zci -= wci{i}_0 * a0 + wci{i}_1 * a1")
        a(T + f"zcr{i} = zcr")
        a(T + f"zci{i} = zci")
        a(T + f"pr = zcr - wcr{i}_2 * (a0 + a1) - wcr{i}_3 * a1")
        a(T + f"pi = zci - wci{i}_2 * (a0 + a1) - wci{i}_3 * a1")
        a(T + f"qq{i} = pi / wd{i}")
        a(T + f"qv{i} = pr + s2r{i} * qq{i}")
        if rotating_only:
            a(T + f"fv += qv{i} * 0.0")
    apply(T, "c1_", "cd1_")
    for i in range(ML):
        a(T + f"b1 = h * cd1_{i}")
        a(T + f"zr{i} = zcr{i} - wcr{i}_2 * c1_{i} - wcr{i}_3 * b1")
        a(T + f"zi{i} = zci{i} - wci{i}_2 * c1_{i} - wci{i}_3 * b1")
        a(T + f"qq{i} = zi{i} / wd{i}")
        a(T + f"qv{i} = zr{i} + s2r{i} * qq{i}")
        if rotating_only:
            a(T + f"fv += qv{i} * 0.0")
    apply(S, "c0_", "cd0_")
    _peak(a, range(ML), S, T)
    if not rotating_only:
        a(S + "if keep_r:")
        for lk in range(2):
            for i in range(MB):
                j = lk * MB + i
                a(T + f"qdd = load[k + 1, {j}] - c0_{j} - tz{j} * qv{j} - om2{j} * qq{j}")
                a(T + (f"acc = wb{i} * qdd" if i == 0 else f"acc = acc + wb{i} * qdd"))
            a(T + f"racc[{lk}, k] = acc")
    a(S + "if k == nxt and o < n_t:")
    for i in range(ML):
        a(T + f"qs[o, {i}] = qq{i}")
    a(T + "o += 1")
    a(T + "nxt += r")
    a("return peak" if not rotating_only else "return peak if fv == 0.0 else np.nan")
    return L


HEAD = f'''"""The fused kernels' coupled steps unrolled for the default 2 elements ({MB} bending modes per rod).

GENERATED by docs/scripts/gen_unrolled_coupled.py: edit that, not this.
:func:`propagate_coupled_{M}` is :func:`._fused_coupled.propagate_coupled` (same arguments) for the
slider-crank's {MB} bending and {MA} axial modes. For the four-bar's two links ({MB} bending modes each,
then {NAX} axial), :func:`._fused_coupled.propagate_coupled_links` is split in two:
:func:`four_bar_load_shares_{2 * MB + NAX}` does, once per design, what does not depend on the coupling
(the {NAX} axial modes' propagation, which the coupling never reaches, and every step's load share
of the bending modes, kept in ``dld``); :func:`propagate_coupled_bending_{2 * MB}` then propagates the two
bending blocks, in every pass of the design (the joint-force correction's second pass and the
rerun of a diverging design change the coupling, not the loads), and
:func:`propagate_rotating_bending_{2 * MB}` does so when every geometric coefficient is 0.0 (the
rotating-frame term alone: a design screened as buckling, or its rerun), with the diagonal
products only. Every weight, modal state and entry of the coupling matrices and their rates is a
scalar local: no arrays, no index arithmetic, no loops in the step but the sum over the coupling
matrices. The floating-point operations are the general route's, in the same order, so the
results are the same bits (tests/mechanics/test_fused_coupled_unrolled.py; the diagonal route
leaves out the general route's products with the +0.0 entries, whose +-0 change no sum while q
and q' are finite, and returns NaN when they are not). The axial modes carry
no coupling: their ``C q`` is the 0.0 the general route's zeroed state holds, kept as a literal
so that ``w * 0.0`` and ``x - 0.0`` round and sign their zeros as there. The slider-crank's
step multiplies by the damped frequencies' reciprocals (``iwd``) and, on the bending modes, takes
the Hermite weights of the coupling's rates already times h (``wcr1h``, ``wcr3h``, ``wcr23h``), as
its general route does (the axial modes keep the zero rate times h: the weights' form there
measured 6 % slower).
Why: the general step spends instructions on addressing its per-mode arrays; here every operand
is a fixed register or stack slot (the ~130 weights do not fit the registers, LLVM spills them to
fixed slots). The kernels run 17-20 % faster (docs/performance.md, "Fused evaluation"); the
four-bar's split saves the work its later passes would repeat (the same section).
"""

from __future__ import annotations

import numpy as np

__all__ = ["MB", "MA", "NAX", "propagate_coupled_{M}", "four_bar_load_shares_{2 * MB + NAX}",
           "propagate_coupled_bending_{2 * MB}", "propagate_rotating_bending_{2 * MB}"]

MB, MA = {MB}, {MA}
NAX = {NAX}  # the four-bar's axial modes (both links) after its two bending blocks

try:
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]


def _propagate_coupled_{M}_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, mb, q0, qd0, h,
                          r, start, n_t, rates, qs, qds, qdds):  # noqa: C901 # pragma: no mutate block (numba)
    n_out = load.shape[0] - 2
    ncol = gt.shape[0]
'''

SHARES_HEAD = f'''

def _four_bar_load_shares_{2 * MB + NAX}_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, q0, qd0, h, r, start, n_t, qs,
                             dld):  # noqa: C901 # pragma: no mutate block (numba)
    # design n from (q0, qd0) at grid index 1: the axial modes' q at the output steps (into qs) and
    # every step's load share of the bending modes (dld[k, 2 i] real, dld[k, 2 i + 1] imaginary);
    # returns the axial modes' peak |q| over every step (NaN if any is NaN)
    n_out = load.shape[0] - 2
'''

BENDING_HEAD = f'''

def _propagate_coupled_bending_{2 * MB}_py(n, load, dld, er, ei, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, q0, qd0,
                                h, r, start, n_t, bl1, racc, qs, keep_r):  # noqa: C901 # pragma: no mutate block (numba)
    # the bending modes of propagate_coupled_links from (q0, qd0), the load shares from dld; keeps
    # their q at the output steps and (keep_r) racc; returns their peak |q| (NaN if any is NaN)
    n_out = load.shape[0] - 2
    rot = gt.shape[0] > n_geo
'''

ROTATING_HEAD = f'''

def _propagate_rotating_bending_{2 * MB}_py(n, load, dld, er, ei, wcr, wci, s2r, wd, pc, dpc, n_geo, q0, qd0, h, r, start,
                                 n_t, qs):  # noqa: C901 # pragma: no mutate block (numba)
    # propagate_coupled_bending_{2 * MB} without racc when the coupling is the rotating-frame term
    # alone (column n_geo; the geometric columns all 0.0): the same bits while q and q' stay
    # finite; NaN (the caller then takes the dense route) otherwise
    n_out = load.shape[0] - 2
'''

TAIL = f'''

if _numba is not None:
    propagate_coupled_{M} = _numba.njit(cache=True, error_model="numpy")(_propagate_coupled_{M}_py)
    four_bar_load_shares_{2 * MB + NAX} = _numba.njit(cache=True, error_model="numpy")(
        _four_bar_load_shares_{2 * MB + NAX}_py)
    propagate_coupled_bending_{2 * MB} = _numba.njit(cache=True, error_model="numpy")(
        _propagate_coupled_bending_{2 * MB}_py)
    propagate_rotating_bending_{2 * MB} = _numba.njit(cache=True, error_model="numpy")(
        _propagate_rotating_bending_{2 * MB}_py)
else:  # pragma: no cover
    propagate_coupled_{M} = four_bar_load_shares_{2 * MB + NAX} = None
    propagate_coupled_bending_{2 * MB} = propagate_rotating_bending_{2 * MB} = None
'''


def text():
    def block(lines):
        return "".join("    " + line + "\n" for line in lines)
    return (HEAD + block(body()) + SHARES_HEAD + block(body_load_shares()) + BENDING_HEAD
            + block(body_bending(False)) + ROTATING_HEAD + block(body_bending(True)) + TAIL)


def main():
    OUT.write_text(text())
    print(OUT)


if __name__ == "__main__":
    main()
