"""The fused four-bar kernel against the numpy path and a minimal fused loop, on one core.

Run:  python benchmarks/fused_four_bar.py [--repeat 7] [--batch 1000] [--memory 100000] [--clock cpu]

Prints the machine and, at one batch size, the designs/s of

* ``reference``: ``simulate_four_bar`` followed by ``normalized_rms`` for the five responses of
  Eq. 30 (the numpy path a problem takes with ``FLEXMECH_FUSED=0``);
* ``fused``: ``four_bar_errors`` (the compiled kernel, its numpy set-up and the masks);
* ``problem.evaluate``: ``get_problem("four-bar-combined").evaluate(X)`` (pymoo's bookkeeping,
  constraints and masks on top of the fused kernel), and the same through the reference path;
* ``minimal loop``: the paper preset's operations written here as one bare compiled loop, one
  design per iteration: closed-form kinematics (with the simulator's ``arctan2``/``arccos``),
  modal loads of 2 x 4 bending and 2 axial modes, the axial forces and the joint force at ``C``,
  the exact (uncoupled) propagation from the quasi-static start, the joint displacement, the
  three midpoint paths (with the second-order shortening) and both deflections, and the five
  Eq. 24 errors. Its modal weights come from the same numpy ``interval_weights`` call, inside the
  timing. No input checks, no masks, no buckling or finiteness tests: the yardstick of issue 15.
  It runs the designs of the batch that assemble (as the kernel does; about a third of the
  Table III box is not Grashof), and its designs/s count the whole batch. It is timed in both
  rounds (paper preset and default model), each ratio against the loop of its own round.

for the paper preset (no geometric stiffness, no rotating-frame term; what ``get_problem``
uses) and the default full model, with the ratios. ``--memory N`` also evaluates N designs
through the problem in a fresh process and prints its peak resident memory (``ru_maxrss``).
Timings are minima over interleaved repeats in one process; on a shared machine read the ratios.
"""

from __future__ import annotations

import argparse

import _timing  # noqa: E402,F401  (pins the thread pools to one thread)

import os  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numba  # noqa: E402
import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics import beam  # noqa: E402
from flexmech_problems.mechanics._fused_four_bar import FUSED_KEYS, four_bar_errors  # noqa: E402
from flexmech_problems.mechanics.modal import interval_weights  # noqa: E402
from flexmech_problems.synthesis import normalized_rms  # noqa: E402

from fused import _cpu  # noqa: E402

PAPER = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False}
DEFAULT = {"geometric_stiffness": True, "rotating_frame": True, "initial_state": "quasi-static"}


@numba.njit(cache=True, error_model="numpy")
def _loop(c2, s2, cth, sth, omega, h, x, rho_a, ea, bl, al, bmid, amid, slope, om2m, er, ei, wlr, wli,
          s2r, wd, n_t, tgt, out):
    # one design per iteration; its loads (n_nodes, m) and kinematics stay in a few kB
    n = x.shape[0]
    m = er.shape[1]
    mb = bl.shape[1]
    ma = al.shape[1]
    n_nodes = n_t + 2
    load = np.empty((n_nodes, m))
    kin = np.empty((n_nodes, 10))
    z = np.empty((m, 2))
    q = np.empty(m)
    ser = np.empty(8)
    hi = np.empty(8)
    lo = np.empty(8)
    ss = np.empty(8)
    om2 = omega * omega
    for j in range(n):
        l1, l2, l3, l4 = x[j, 0], x[j, 1], x[j, 2], x[j, 3]
        ral3, ral4 = rho_a[j, 0] * l3, rho_a[j, 1] * l4
        for k in range(n_nodes):
            bx, by = l2 * c2[k], l2 * s2[k]
            dx, dy = l1 - bx, -by
            d2 = dx * dx + dy * dy
            cosb = (l3 * l3 + d2 - l4 * l4) / (2.0 * l3 * np.sqrt(d2))
            th3 = np.arctan2(dy, dx) + np.arccos(min(max(cosb, -1.0), 1.0))
            c3, s3 = np.cos(th3), np.sin(th3)
            cx, cy = bx + l3 * c3, by + l3 * s3
            c4, s4 = (cx - l1) / l4, cy / l4
            vbx, vby = -l2 * omega * s2[k], l2 * omega * c2[k]
            sin43 = s4 * c3 - c4 * s3
            w3 = -(vbx * c4 + vby * s4) / (l3 * sin43)
            w4 = -(vbx * c3 + vby * s3) / (l4 * sin43)
            abx, aby = -l2 * om2 * c2[k], -l2 * om2 * s2[k]
            cos43 = c4 * c3 + s4 * s3
            al3 = (-(abx * c4 + aby * s4) + l3 * w3 * w3 * cos43 - l4 * w4 * w4) / (l3 * sin43)
            al4 = ((abx * c3 + aby * s3) - l3 * w3 * w3 + l4 * w4 * w4 * cos43) / (-l4 * sin43)
            t0, t1, a0, a1 = -abx * s3 + aby * c3, al3 * l3, abx * c3 + aby * s3, -w3 * w3 * l3
            f1, b1 = al4 * l4, -w4 * w4 * l4
            for i in range(mb):
                load[k, i] = -(t0 * bl[0, i] + t1 * bl[1, i])
                load[k, mb + i] = -(f1 * bl[1, i])
            for i in range(ma):
                load[k, 2 * mb + i] = -(a0 * al[0, i] + a1 * al[1, i])
                load[k, 2 * mb + ma + i] = -(b1 * al[1, i])
            m3 = ral3 * (0.5 * t0 + t1 / 3.0)
            m4 = ral4 * (f1 / 3.0)
            fcx, fcy = (m3 * c4 + m4 * c3) / sin43, (m3 * s4 + m4 * s3) / sin43
            # the links' elongations int N / (E A) dx and the joint displacement they give
            n3 = (fcx * c3 + fcy * s3) - ral3 * a0 - 0.5 * ral3 * a1
            d3 = l3 / ea[j, 0] * (n3 + ral3 * a0 / 2 + 0.5 * ral3 * a1 / 3)
            n4 = -(fcx * c4 + fcy * s4) - 0.5 * ral4 * b1
            d4 = l4 / ea[j, 1] * (n4 + 0.5 * ral4 * b1 / 3)
            kin[k, 0], kin[k, 1], kin[k, 2], kin[k, 3], kin[k, 4] = c3, s3, c4, s4, bx
            kin[k, 5], kin[k, 6], kin[k, 7] = by, cx, cy
            kin[k, 8], kin[k, 9] = (d3 * s4 - d4 * s3) / sin43, (c3 * d4 - c4 * d3) / sin43
        for r_ in range(8):
            hi[r_], lo[r_], ss[r_] = -np.inf, np.inf, 0.0
        for k in range(n_t):
            for i in range(m):
                if k == 0:  # quasi-static start
                    g0, g1, g2, g3 = load[0, i], load[1, i], load[2, i], load[3, i]
                    qv = g1 / om2m[j, i]
                    qd = (-2.0 * g0 - 3.0 * g1 + 6.0 * g2 - g3) / 6.0 / h / om2m[j, i]
                    z[i, 0] = qd - s2r[j, i] * qv
                    z[i, 1] = wd[j, i] * qv
                else:
                    g0, g1, g2, g3 = load[k - 1, i], load[k, i], load[k + 1, i], load[k + 2, i]
                    dr = wlr[j, i, 0] * g0 + wlr[j, i, 1] * g1 + wlr[j, i, 2] * g2 + wlr[j, i, 3] * g3
                    di = wli[j, i, 0] * g0 + wli[j, i, 1] * g1 + wli[j, i, 2] * g2 + wli[j, i, 3] * g3
                    a = er[j, i] * z[i, 0] - ei[j, i] * z[i, 1] + dr
                    z[i, 1] = er[j, i] * z[i, 1] + ei[j, i] * z[i, 0] + di
                    z[i, 0] = a
                q[i] = z[i, 1] / wd[j, i]
            nd = k + 1
            c3, s3, c4, s4, bx = kin[nd, 0], kin[nd, 1], kin[nd, 2], kin[nd, 3], kin[nd, 4]
            by, cx, cy, dcx, dcy = kin[nd, 5], kin[nd, 6], kin[nd, 7], kin[nd, 8], kin[nd, 9]
            ser[0], ser[1] = 0.5 * l2 * cth[k], 0.5 * l2 * sth[k]
            for lk in range(2):
                ob, oa = lk * mb, 2 * mb + lk * ma
                w = 0.0
                for i in range(mb):
                    w += bmid[i] * q[ob + i]
                u = 0.0
                for i in range(ma):
                    u += amid[i] * q[oa + i]
                sl = 0.0
                for a_ in range(mb):
                    for b_ in range(mb):
                        sl += slope[a_, b_] * q[ob + a_] * q[ob + b_]
                u -= 0.5 * sl / (l3 if lk == 0 else l4)
                co, so = (c3, s3) if lk == 0 else (c4, s4)
                sx, sy = (bx, by) if lk == 0 else (l1, 0.0)
                ser[2 + 2 * lk] = 0.5 * (sx + cx) + co * u - so * w + 0.5 * dcx
                ser[3 + 2 * lk] = 0.5 * (sy + cy) + so * u + co * w + 0.5 * dcy
                ser[6 + lk] = w
            for r_ in range(8):
                d = ser[r_] - tgt[r_, k]
                ss[r_] += d * d
                hi[r_] = max(hi[r_], ser[r_])
                lo[r_] = min(lo[r_], ser[r_])
        for t_ in range(5):
            c0 = 2 * t_ if t_ < 3 else t_ + 3
            e2 = ss[c0] / (hi[c0] - lo[c0]) ** 2
            if t_ < 3:
                e2 += ss[c0 + 1] / (hi[c0 + 1] - lo[c0 + 1]) ** 2
            out[j, t_] = np.sqrt(e2 / n_t)
    return 0


def _minimal(x, target, p, omega=26.18, zeta=0.02, rho=2660.0, e_mod=71e9, h_mm=1.5, a_mm=24.0):
    """The paper preset through the minimal loop on the paper's grid (output step = internal step),
    modal weights from numpy's ``interval_weights`` as the package computes them."""
    xm = np.ascontiguousarray(x * 1e-3)
    area, inertia = h_mm * a_mm * 1e-6, a_mm * h_mm**3 * 1e-12 / 12.0
    rho_a = np.full((x.shape[0], 2), rho * area)
    ea = np.full((x.shape[0], 2), e_mod * area)
    bb, ab = beam.bending_basis(2), beam.axial_basis_fixed(2)
    ws = []
    for L in (xm[:, 2], xm[:, 3]):
        ws.append(np.sqrt(bb.eigenvalues[:, None] * (e_mod * inertia / (rho * area * L**4))))
    for L in (xm[:, 2], xm[:, 3]):
        ws.append(np.sqrt(ab.eigenvalues[:, None] * (e_mod * area / (rho * area * L**2))))
    w = np.concatenate(ws)
    s, e, wl, _ = interval_weights(w, zeta, p.t[1] - p.t[0])
    c = np.ascontiguousarray
    n_t = p.t.size
    th2 = omega * (p.t[1] - p.t[0]) * np.arange(-1, n_t + 1)
    out = np.empty((x.shape[0], 5))
    _loop(np.cos(th2), np.sin(th2), np.cos(th2[1:-1]), np.sin(th2[1:-1]), omega, p.t[1] - p.t[0], xm, rho_a, ea,
          c(bb.load), c(ab.load), c(bb.midpoint), c(ab.midpoint), c(bb.slope_half), c((w * w).T), c(e.real.T),
          c(e.imag.T), c(wl.real.transpose(1, 0, 2)), c(wl.imag.transpose(1, 0, 2)), c((-zeta * w).T),
          c(s.imag.T), n_t, target, out)
    return out


def _interleaved(runs, n, repeat, clock):
    """designs/s of each of ``runs``: the best of ``repeat`` rounds, each round timing every
    callable once in turn (all see the same load), on the wall clock or the process's CPU clock
    (which a machine shared with other jobs disturbs less: time slices lost to them do not count)."""
    best = {name: float("inf") for name in runs}
    for _ in range(repeat):
        for name, f in runs.items():
            t0 = clock()
            f()
            best[name] = min(best[name], clock() - t0)
    return {name: n / b for name, b in best.items()}


def _memory(n, reference=False):
    """Peak RSS (MB) of a fresh process evaluating n designs through the problem in one call, and
    its RSS before that call."""
    code = f"""
import resource, numpy as np, flexmech_problems as fm
p = fm.get_problem("four-bar-combined")
rng = np.random.default_rng(1)
x = p.xl + (p.xu - p.xl) * rng.random(({n}, p.n_var))
p.evaluate(x[:10])
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
out = p.evaluate(x, return_values_of=["F", "G", "E"])
print(base / 1024, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""
    env = dict(os.environ, FLEXMECH_FUSED="0" if reference else "1")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    return [float(v) for v in res.stdout.split()]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--memory", type=int, default=100000, help="designs for the memory check (0: skip)")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="time on the wall clock or the process's CPU time (on a shared machine)")
    args = ap.parse_args(argv)
    clock = time.perf_counter if args.clock == "wall" else time.process_time
    n = args.batch
    print(f"{_cpu()}, {os.cpu_count()} logical cores; python {platform.python_version()}, numpy "
          f"{np.__version__}, numba {numba.__version__}; threads pinned to 1; batch {n}; {args.clock} clock; "
          f"load average {os.getloadavg()[0]:.1f}")
    rng = np.random.default_rng(7)
    rate = {}
    base = fm.get_problem("four-bar-combined")
    x = base.xl + (base.xu - base.xl) * rng.random((n, base.n_var))  # the same designs in both rounds
    for label, opts in (("paper preset", {}), ("default model", DEFAULT)):
        p = fm.get_problem("four-bar-combined", **opts)
        tgt = {k: p._target_on_grid[k] for k in FUSED_KEYS}

        def reference():
            r = fm.simulate_four_bar(x, p.t, **p.model_options)
            v = r["valid"]
            return [normalized_rms(r[k][v], tgt[k]) for k in FUSED_KEYS]

        def fused():
            return four_bar_errors(x, p.t, tgt, **p.model_options)

        def evaluate():
            return p.evaluate(x, return_values_of=["F", "G", "E"])

        def evaluate_reference():
            p.use_fused = False
            try:
                return p.evaluate(x, return_values_of=["F", "G", "E"])
            finally:
                p.use_fused = True

        runs = {"reference": reference, "fused": fused, "problem.evaluate": evaluate,
                "problem.evaluate, reference path": evaluate_reference}
        if True:  # the yardstick in every round, so that each ratio is taken under the same load
            target = np.ascontiguousarray(np.concatenate(
                [tgt[k].reshape(p.t.size, -1).T for k in FUSED_KEYS]))
            # the loop simulates the designs that assemble, as the kernel does (the box holds
            # non-Grashof designs, which neither path simulates)
            ok = fm.mechanics.four_bar_assembly(*x.T)[0]
            xa = x[ok]

            def minimal():
                return _minimal(xa, target, p)
            if not opts:
                f = fused()
                v = f["valid"][ok]
                dev = np.max(np.abs(minimal()[v] - f["errors"][ok][v]) / np.abs(f["errors"][ok][v]))
                print(f"minimal loop: largest relative difference of its errors from the fused kernel's {dev:.1e} "
                      f"({v.sum()} valid designs; {ok.sum()} of {n} assemble)")
            runs["minimal loop, one design per iteration"] = minimal
        for g in runs.values():
            g()
        rate[label] = _interleaved(runs, n, args.repeat, clock)
    print(f"{'':40s} {'paper preset':>14s} {'default model':>14s}   (designs/s)")
    for name in rate["paper preset"]:
        cells = [f"{rate[lab][name]:14.0f}" if name in rate[lab] else f"{'':14s}" for lab in rate]
        print(f"{name:40s} {' '.join(cells)}")
    print("ratios (each against the minimal loop of the paper preset timed in the same round):")
    for lab, r in rate.items():
        yard = r["minimal loop, one design per iteration"]
        print(f"  {lab}: fused {r['fused'] / r['reference']:.2f}x faster than the reference; problem.evaluate "
              f"{r['problem.evaluate'] / r['problem.evaluate, reference path']:.2f}x faster than through the "
              f"reference path, takes {r['fused'] / r['problem.evaluate']:.2f}x the time of the fused call and "
              f"{yard / r['problem.evaluate']:.2f}x that of the minimal loop (paper preset); "
              f"{85e-3 * r['problem.evaluate']:.0f}x the paper's tool (85 ms per evaluation)")
    if args.memory:
        base, peak = _memory(args.memory)
        print(f"memory: {args.memory} designs in one get_problem('four-bar-combined').evaluate call: "
              f"peak RSS {peak:.0f} MB (before the call, imports and compiled kernels loaded: {base:.0f} MB)")


if __name__ == "__main__":
    main()
