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


def body_links():
    # _fused_coupled._propagate_coupled_links_py: two bending blocks (offsets 0 and MB), then NAX axial modes
    ML = 2 * MB + NAX
    L = []
    a = L.append
    for i in range(ML):
        a(f"er{i} = er[n, {i}]")
        a(f"ei{i} = ei[n, {i}]")
        for j in range(4):
            a(f"wlr{i}_{j} = wlr[n, {i}, {j}]")
            a(f"wli{i}_{j} = wli[n, {i}, {j}]")
            a(f"wcr{i}_{j} = wcr[n, {i}, {j}]")
            a(f"wci{i}_{j} = wci[n, {i}, {j}]")
        a(f"s2r{i} = s2r[n, {i}]")
        a(f"wd{i} = wd[n, {i}]")
        a(f"tz{i} = tz[n, {i}]")
        a(f"om2{i} = om2[n, {i}]")
    for i in range(MB):
        a(f"wb{i} = bl1[{i}]")
    for i in range(ML):
        a(f"zr{i} = qd0[{i}] - s2r{i} * q0[{i}]")
        a(f"zi{i} = wd{i} * q0[{i}]")
        a(f"qq{i} = q0[{i}]")
        a(f"qv{i} = qd0[{i}]")
    for i in range(2 * MB):
        a(f"c0_{i} = 0.0")
        a(f"cd0_{i} = 0.0")
    a("peak = 0.0")
    a("nxt = start")
    a("o = 0")
    a("for k in range(n_out):")
    S = "    "
    T = S * 2
    for lk in range(2):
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
                a(ind + "c = 0.0")
                a(ind + "cd = 0.0")
                for b in range(MB):
                    e = b * MB + r_
                    a(ind + f"c += g{lk}_{e} * qq{lk * MB + b}")
                    a(ind + f"cd += h{lk}_{e} * qq{lk * MB + b} + g{lk}_{e} * qv{lk * MB + b}")
                a(ind + f"{fc}{lk * MB + r_} = c")
                a(ind + f"{fcd}{lk * MB + r_} = cd")

    a(S + "if k > 0:")
    for i in range(ML):
        a(T + f"g0_ = load[k - 1, {i}]")
        a(T + f"g1_ = load[k, {i}]")
        a(T + f"g2_ = load[k + 1, {i}]")
        a(T + f"g3_ = load[k + 2, {i}]")
        a(T + f"dr = wlr{i}_0 * g0_ + wlr{i}_1 * g1_ + wlr{i}_2 * g2_ + wlr{i}_3 * g3_")
        a(T + f"di = wli{i}_0 * g0_ + wli{i}_1 * g1_ + wli{i}_2 * g2_ + wli{i}_3 * g3_")
        a(T + (f"a0 = c0_{i}" if i < 2 * MB else "a0 = 0.0"))
        a(T + (f"a1 = h * cd0_{i}" if i < 2 * MB else "a1 = h * 0.0"))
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
    apply(T, "c1_", "cd1_")
    for i in range(ML):
        a(T + (f"b1 = h * cd1_{i}" if i < 2 * MB else "b1 = h * 0.0"))
        c1 = f"c1_{i}" if i < 2 * MB else "0.0"
        a(T + f"zr{i} = zcr{i} - wcr{i}_2 * {c1} - wcr{i}_3 * b1")
        a(T + f"zi{i} = zci{i} - wci{i}_2 * {c1} - wci{i}_3 * b1")
        a(T + f"qq{i} = zi{i} / wd{i}")
        a(T + f"qv{i} = zr{i} + s2r{i} * qq{i}")
    apply(S, "c0_", "cd0_")
    for i in range(ML):
        a(S + f"v = abs(qq{i})")
        a(S + "if v != v or peak != peak:")
        a(T + "peak = np.nan")
        a(S + "elif v > peak:")
        a(T + "peak = v")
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
    a("return peak")
    return L


HEAD = f'''"""The fused kernels' coupled steps unrolled for the default 2 elements ({MB} bending modes per rod).

GENERATED by docs/scripts/gen_unrolled_coupled.py: edit that, not this.
:func:`propagate_coupled_{M}` is :func:`._fused_coupled.propagate_coupled` (same arguments) for the
slider-crank's {MB} bending and {MA} axial modes; :func:`propagate_coupled_links_{2 * MB + NAX}` is
:func:`._fused_coupled.propagate_coupled_links` for the four-bar's two links ({MB} bending modes each,
then {NAX} axial). Every weight, modal state and entry of the coupling matrices and their rates is a
scalar local: no arrays, no index arithmetic, no loops in the step but the sum over the coupling
matrices. The floating-point operations are the general route's, in the same order, so the
results are the same bits (tests/mechanics/test_fused_coupled_unrolled.py). The axial modes carry
no coupling: their ``C q`` is the 0.0 the general route's zeroed state holds, kept as a literal
so that ``w * 0.0`` and ``x - 0.0`` round and sign their zeros as there. The slider-crank's
step multiplies by the damped frequencies' reciprocals (``iwd``) and, on the bending modes, takes
the Hermite weights of the coupling's rates already times h (``wcr1h``, ``wcr3h``, ``wcr23h``), as
its general route does (the axial modes keep the zero rate times h: the weights' form there
measured 6 % slower).
Why: the general step spends instructions on addressing its per-mode arrays; here every operand
is a fixed register or stack slot (the ~130 weights do not fit the registers, LLVM spills them to
fixed slots). The kernels run 17-20 % faster (docs/performance.md, "Fused evaluation").
"""

from __future__ import annotations

import numpy as np

__all__ = ["MB", "MA", "NAX", "propagate_coupled_{M}", "propagate_coupled_links_{2 * MB + NAX}"]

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

LINKS_HEAD = f'''

def _propagate_coupled_links_{2 * MB + NAX}_py(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, n_geo, mb,
                                q0, qd0, h, r, start, n_t, bl1, racc, qs, keep_r):  # noqa: C901 # pragma: no mutate block (numba)
    n_out = load.shape[0] - 2
    rot = gt.shape[0] > n_geo
'''

TAIL = f'''

if _numba is not None:
    propagate_coupled_{M} = _numba.njit(cache=True, error_model="numpy")(_propagate_coupled_{M}_py)
    propagate_coupled_links_{2 * MB + NAX} = _numba.njit(cache=True, error_model="numpy")(
        _propagate_coupled_links_{2 * MB + NAX}_py)
else:  # pragma: no cover
    propagate_coupled_{M} = propagate_coupled_links_{2 * MB + NAX} = None
'''


def text():
    return (HEAD + "".join("    " + line + "\n" for line in body()) + LINKS_HEAD
            + "".join("    " + line + "\n" for line in body_links()) + TAIL)


def main():
    OUT.write_text(text())
    print(OUT)


if __name__ == "__main__":
    main()
