"""The fused slider-crank kernel against the numpy path and a minimal fused loop, on one core.

Run:  python benchmarks/fused.py [--repeat 7] [--batch 1000] [--memory 100000] [--clock cpu]

Prints the machine (CPU model, cores) and, at one batch size, the designs/s of

* ``reference``: ``simulate_slider_crank`` followed by ``normalized_rms`` for the three responses
  (the readable numpy path a problem takes with ``FLEXMECH_FUSED=0``);
* ``fused``: ``slider_crank_errors`` (the compiled kernel and its numpy set-up and masks);
* ``problem``: ``get_problem("slider-crank-combined").evaluate(X)`` (pymoo's bookkeeping,
  constraints and masks on top of the fused kernel), and the same with the reference path;
* ``minimal loop``: the paper preset's operations written here as one bare compiled loop
  (closed-form kinematics, modal loads of 4 bending and 2 axial modes, exact propagation, the
  midpoint deflection, slider velocity and acceleration, three Eq. 24 errors), in two layouts:
  designs innermost (vectorisable across designs) and one design per iteration. Its modal
  weights come from the same numpy ``interval_weights`` call, inside the timing. No input checks,
  no masks: the yardstick of issue 15. It is timed in both rounds (paper preset and default
  model), each ratio against the loops of its own round.

for the paper preset (kinematic slider, no geometric stiffness, no rotating-frame term) and the
default full model, with the ratios. ``--memory N`` also evaluates N designs through the problem
in a subprocess (chunks of 10,000) and prints its peak resident memory (``ru_maxrss``).
Timings are minima over repeats in one process; on a shared machine compare the ratios.
"""

from __future__ import annotations

import argparse

# one core: pin every thread pool before numpy / numba load
from _timing import best_time  # noqa: E402

import os  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numba  # noqa: E402
import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics import beam  # noqa: E402
from flexmech_problems.mechanics._link import _D0  # noqa: E402
from flexmech_problems.mechanics._fused_slider_crank import slider_crank_errors  # noqa: E402
from flexmech_problems.mechanics.modal import interval_weights  # noqa: E402
from flexmech_problems.synthesis import normalized_rms  # noqa: E402

KEYS = ("rod_midpoint_deflection", "slider_velocity", "slider_acceleration")
PAPER = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False, "slider": "kinematic"}


def _cpu():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


@numba.njit(cache=True, error_model="numpy")
def _loop_designs_inner(c2, s2, omega, h, l2v, l3v, bl, al, bmid, d0, om2m, er, ei, wlr, wli, s2r, wd,
                        n_t, tgt, trng, out):
    # state (m, N); rings of the last four nodal loads (4, m, N) and slider kinematics (4, 2, N);
    # running error sums (3, N). Grid: outputs 0 .. n_t - 1 at the nodes 1 .. n_t (stride 1)
    m, n = er.shape
    mb = bl.shape[1]
    ring = np.empty((4, m, n))
    kin = np.empty((4, 2, n))
    zr = np.empty((m, n))
    zi = np.empty((m, n))
    hi = np.full((3, n), -np.inf)
    lo = np.full((3, n), np.inf)
    ss = np.zeros((3, n))
    om2 = omega * omega
    for k in range(n_t + 2):
        slot = k % 4
        for j in range(n):
            l2, l3 = l2v[j], l3v[j]
            s3 = -(l2 / l3) * s2[k]
            c3 = np.sqrt(1.0 - s3 * s3)
            w3 = -l2 * omega * c2[k] / (l3 * c3)
            al3 = (l2 * om2 * s2[k] + l3 * w3 * w3 * s3) / (l3 * c3)
            ax, ay = -l2 * om2 * c2[k], -l2 * om2 * s2[k]
            t0, t1 = -ax * s3 + ay * c3, al3 * l3
            a0, a1 = ax * c3 + ay * s3, -w3 * w3 * l3
            for i in range(mb):
                ring[slot, i, j] = -(t0 * bl[0, i] + t1 * bl[1, i])
            for i in range(m - mb):
                ring[slot, mb + i, j] = -(a0 * al[0, i] + a1 * al[1, i])
            kin[slot, 0, j] = -l2 * omega * s2[k] - l3 * w3 * s3
            kin[slot, 1, j] = -l2 * om2 * c2[k] - l3 * al3 * s3 - l3 * w3 * w3 * c3
        if k < 3:
            continue
        for j in range(n):
            first = k == 3
            for o in range(2 if first else 1):
                # o == 0 on the first pass: the quasi-static start at output 0 (node 1)
                start = first and o == 0
                defl = 0.0
                for i in range(m):
                    g0 = ring[(k - 3) % 4, i, j]
                    g1 = ring[(k - 2) % 4, i, j]
                    g2 = ring[(k - 1) % 4, i, j]
                    g3 = ring[slot, i, j]
                    if start:
                        q = g1 / om2m[i, j]
                        zr[i, j] = (d0[0] * g0 + d0[1] * g1 + d0[2] * g2 + d0[3] * g3) / h / om2m[i, j] \
                            - s2r[i, j] * q
                        zi[i, j] = wd[i, j] * q
                        b = zi[i, j]
                    else:
                        dr = wlr[0, i, j] * g0 + wlr[1, i, j] * g1 + wlr[2, i, j] * g2 + wlr[3, i, j] * g3
                        di = wli[0, i, j] * g0 + wli[1, i, j] * g1 + wli[2, i, j] * g2 + wli[3, i, j] * g3
                        a = er[i, j] * zr[i, j] - ei[i, j] * zi[i, j] + dr
                        b = er[i, j] * zi[i, j] + ei[i, j] * zr[i, j] + di
                        zr[i, j] = a
                        zi[i, j] = b
                    if i < mb:
                        defl += bmid[i] * (b / wd[i, j])
                node = (k - 2) % 4 if start else (k - 1) % 4
                out_i = k - 3 if start else k - 2
                for r_ in range(3):
                    val = defl if r_ == 0 else kin[node, r_ - 1, j]
                    d = val - tgt[r_, out_i]
                    ss[r_, j] += d * d
                    hi[r_, j] = max(hi[r_, j], val)
                    lo[r_, j] = min(lo[r_, j], val)
    for r_ in range(3):
        for j in range(n):
            out[j, r_] = np.sqrt(ss[r_, j] / n_t) / max(hi[r_, j] - lo[r_, j], 1e-12 * trng[r_])
    return 0


@numba.njit(cache=True, error_model="numpy")
def _loop_design_outer(c2, s2, omega, h, l2v, l3v, bl, al, bmid, d0, om2m, er, ei, wlr, wli, s2r, wd,
                       n_t, tgt, trng, out):
    # the same operations, one design per iteration (state and rings in a few small arrays)
    m, n = er.shape
    mb = bl.shape[1]
    ring = np.empty((4, m))
    kin = np.empty((4, 2))
    zr = np.empty(m)
    zi = np.empty(m)
    hi = np.empty(3)
    lo = np.empty(3)
    ss = np.empty(3)
    om2 = omega * omega
    for j in range(n):
        l2, l3 = l2v[j], l3v[j]
        for r_ in range(3):
            hi[r_], lo[r_], ss[r_] = -np.inf, np.inf, 0.0
        for k in range(n_t + 2):
            slot = k % 4
            s3 = -(l2 / l3) * s2[k]
            c3 = np.sqrt(1.0 - s3 * s3)
            w3 = -l2 * omega * c2[k] / (l3 * c3)
            al3 = (l2 * om2 * s2[k] + l3 * w3 * w3 * s3) / (l3 * c3)
            ax, ay = -l2 * om2 * c2[k], -l2 * om2 * s2[k]
            t0, t1 = -ax * s3 + ay * c3, al3 * l3
            a0, a1 = ax * c3 + ay * s3, -w3 * w3 * l3
            for i in range(mb):
                ring[slot, i] = -(t0 * bl[0, i] + t1 * bl[1, i])
            for i in range(m - mb):
                ring[slot, mb + i] = -(a0 * al[0, i] + a1 * al[1, i])
            kin[slot, 0] = -l2 * omega * s2[k] - l3 * w3 * s3
            kin[slot, 1] = -l2 * om2 * c2[k] - l3 * al3 * s3 - l3 * w3 * w3 * c3
            if k < 3:
                continue
            first = k == 3
            for o in range(2 if first else 1):
                start = first and o == 0
                defl = 0.0
                for i in range(m):
                    g0 = ring[(k - 3) % 4, i]
                    g1 = ring[(k - 2) % 4, i]
                    g2 = ring[(k - 1) % 4, i]
                    g3 = ring[slot, i]
                    if start:
                        q = g1 / om2m[i, j]
                        zr[i] = (d0[0] * g0 + d0[1] * g1 + d0[2] * g2 + d0[3] * g3) / h / om2m[i, j] \
                            - s2r[i, j] * q
                        zi[i] = wd[i, j] * q
                        b = zi[i]
                    else:
                        dr = wlr[0, i, j] * g0 + wlr[1, i, j] * g1 + wlr[2, i, j] * g2 + wlr[3, i, j] * g3
                        di = wli[0, i, j] * g0 + wli[1, i, j] * g1 + wli[2, i, j] * g2 + wli[3, i, j] * g3
                        a = er[i, j] * zr[i] - ei[i, j] * zi[i] + dr
                        b = er[i, j] * zi[i] + ei[i, j] * zr[i] + di
                        zr[i] = a
                        zi[i] = b
                    if i < mb:
                        defl += bmid[i] * (b / wd[i, j])
                node = (k - 2) % 4 if start else (k - 1) % 4
                out_i = k - 3 if start else k - 2
                for r_ in range(3):
                    val = defl if r_ == 0 else kin[node, r_ - 1]
                    d = val - tgt[r_, out_i]
                    ss[r_] += d * d
                    hi[r_] = max(hi[r_], val)
                    lo[r_] = min(lo[r_], val)
        for r_ in range(3):
            out[j, r_] = np.sqrt(ss[r_] / n_t) / max(hi[r_] - lo[r_], 1e-12 * trng[r_])
    return 0


def _minimal(loop, x, target, grid_times, h, n_t, omega=26.18, zeta=0.02):
    """The paper preset through ``loop``: modal weights from numpy's ``interval_weights`` (as the
    package does), everything else in the loop, on the paper's grid (output step = internal step)."""
    l2, l3 = x[:, 0] * 1e-3, x[:, 1] * 1e-3
    area = x[:, 4] * x[:, 5] * 1e-6
    inertia = x[:, 5] * x[:, 4] ** 3 * 1e-12 / 12.0
    rho_a = x[:, 2] * area
    bb, ab = beam.bending_basis(2), beam.axial_basis_fixed(2)
    w = np.concatenate([np.sqrt(bb.eigenvalues[:, None] * (x[:, 3] * inertia / (rho_a * l3**4))),
                        np.sqrt(ab.eigenvalues[:, None] * (x[:, 3] * area / (rho_a * l3**2)))])
    s, e, wl, wc = interval_weights(w, zeta, h)
    c = np.ascontiguousarray
    th2 = omega * grid_times
    out = np.empty((x.shape[0], 3))
    loop(np.cos(th2), np.sin(th2), omega, h, l2, l3, c(bb.load), c(ab.load), c(bb.midpoint), _D0, c(w * w),
         c(e.real), c(e.imag), c(np.moveaxis(wl.real, -1, 0)), c(np.moveaxis(wl.imag, -1, 0)),
         c(-zeta * w), c(s.imag), n_t, target, np.ptp(target, axis=1), out)
    return out


def _interleaved(runs, n, repeat, clock=None):
    """designs/s of each of ``runs`` (name -> callable on n designs): the best of ``repeat`` rounds,
    each round timing every callable once in turn, so that all see the same load on a shared machine;
    on the wall clock (``clock`` None) or on ``clock`` (``time.process_time``: the process's CPU
    time, which time slices lost to other jobs do not disturb)."""
    best = {name: float("inf") for name in runs}
    for _ in range(repeat):
        for name, f in runs.items():
            if clock is None:
                b = best_time(f, 1)
            else:
                t0 = clock()
                f()
                b = clock() - t0
            best[name] = min(best[name], b)
    return {name: n / b for name, b in best.items()}


def _memory(n, reference=False):
    """Peak RSS (MB) of a fresh process evaluating n designs through the problem in one call (the
    kernel works in chunks of a few thousand designs), and its RSS before that call."""
    code = f"""
import resource, numpy as np, flexmech_problems as fm
p = fm.get_problem("slider-crank-combined")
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
    ap.add_argument("--memory-reference", action="store_true",
                    help="also measure the memory of the numpy path (FLEXMECH_FUSED=0) on the same designs")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="time on the wall clock or the process's CPU time (on a shared machine)")
    args = ap.parse_args(argv)
    n = args.batch
    clock = None if args.clock == "wall" else time.process_time
    print(f"{_cpu()}, {os.cpu_count()} logical cores; python {platform.python_version()}, numpy "
          f"{np.__version__}, numba {numba.__version__}; threads pinned to 1 "
          f"(NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS')}); batch {n}; {args.clock} clock; "
          f"load average {os.getloadavg()[0]:.1f}")
    rng = np.random.default_rng(7)
    rate = {}
    for label, opts in (("paper preset", PAPER), ("default model", {})):
        p = fm.get_problem("slider-crank-combined", **({} if opts else {"geometric_stiffness": True,
                                                                      "rotating_frame": True,
                                                                      "slider": "elastic",
                                                                      "initial_state": "quasi-static"}))
        x = p.xl + (p.xu - p.xl) * rng.random((n, p.n_var))
        tgt = {k: p._target_on_grid[k] for k in KEYS}

        def reference():
            r = fm.simulate_slider_crank(x, p.t, **p.model_options)
            v = r["valid"]
            return [normalized_rms(r[k][v], tgt[k]) for k in KEYS]

        def fused():
            return slider_crank_errors(x, p.t, tgt, **p.model_options)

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
        if not opts:
            runs.pop("problem.evaluate, reference path")
        # the yardstick, the paper preset's operations, is timed in both rounds (on this round's
        # designs): each ratio is against the loop timed beside it, so that a shared machine's
        # changing speed between the rounds does not enter the ratio
        from flexmech_problems.mechanics._checks import check_time_grid
        from flexmech_problems.mechanics._grid import internal_grid

        t, dt, n_pre = check_time_grid(p.t)
        grid = internal_grid(dt, n_pre, t.size, 4e-3)
        target = np.ascontiguousarray(np.stack([tgt[k] for k in KEYS]))
        for name, loop in (("minimal loop, designs innermost", _loop_designs_inner),
                           ("minimal loop, one design per iteration", _loop_design_outer)):
            def minimal(loop=loop):
                return _minimal(loop, x, target, grid.times, grid.h, t.size)
            if opts is PAPER:
                # the yardstick does the same work: its errors are the kernel's to rounding
                dev = np.nanmax(np.abs(minimal() - fused()["errors"]) / np.abs(fused()["errors"]))
                print(f"{name}: largest relative difference of its errors from the fused kernel's {dev:.1e}")
            runs[name] = minimal
        for f in runs.values():
            f()
        row = _interleaved(runs, n, args.repeat, clock)
        # the numpy set-up the kernel and the minimal loops share: the modal weights of every design
        r0 = fm.simulate_slider_crank(x, p.t, **p.model_options)
        w = 2 * np.pi * np.concatenate([r0["bending_frequencies"], r0["axial_frequencies"]], axis=1).T
        w = np.where(np.isfinite(w), w, 1.0)
        row["modal weights alone (interval_weights)"] = n / best_time(lambda: interval_weights(w, 0.02, 4e-3),
                                                                      args.repeat)
        rate[label] = row
    print(f"{'':40s} {'paper preset':>14s} {'default model':>14s}   (designs/s)")
    names = list(rate["paper preset"])
    for name in names:
        cells = [f"{rate[lab][name]:14.0f}" if name in rate[lab] else f"{'':14s}" for lab in rate]
        print(f"{name:40s} {' '.join(cells)}")
    print("ratios (each against the fastest minimal loop, the paper preset's operations, timed in the same round):")
    for lab in rate:
        r = rate[lab]
        yard = max(r["minimal loop, designs innermost"], r["minimal loop, one design per iteration"])
        print(f"  {lab}: fused {r['fused'] / r['reference']:.2f}x faster than the reference; problem.evaluate "
              f"takes {r['fused'] / r['problem.evaluate']:.2f}x the time of the fused call and "
              f"{yard / r['problem.evaluate']:.2f}x that of the fastest minimal loop (paper preset)")
    if args.memory:
        base, peak = _memory(args.memory)
        print(f"memory: {args.memory} designs in one get_problem('slider-crank-combined').evaluate call: "
              f"peak RSS {peak:.0f} MB (before the call, imports and compiled kernels loaded: {base:.0f} MB)")
        if args.memory_reference:
            base, peak = _memory(args.memory, reference=True)
            print(f"        the same through the numpy path (FLEXMECH_FUSED=0): peak RSS {peak:.0f} MB "
                  f"(before the call {base:.0f} MB)")


if __name__ == "__main__":
    main()
