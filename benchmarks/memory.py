"""Memory of the engine and of the problems: bytes per design, and 100,000 designs evaluated.

Run:  python benchmarks/memory.py [--sizes 1000 2000 4000] [--evaluate 100000]

Each figure is the peak resident memory (``ru_maxrss``) of a fresh process, less its peak before
the measured call (imports, compiled kernels and the designs already loaded):

* ``simulate_slider_crank`` and ``simulate_four_bar`` returning every response for N designs, at
  each of ``--sizes``: the increments between sizes give the bytes per design (the engine works in
  chunks of 128 designs, so its memory is the returned responses plus one chunk's scratch);
* ``problem.evaluate`` of ``--evaluate`` designs of ``slider-crank-combined`` and
  ``four-bar-combined`` through the fused kernel and through the numpy path
  (``FLEXMECH_FUSED=0``, simulated in chunks of ``problems._base.EVAL_CHUNK`` designs).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys

_SIM = """
import resource, warnings, numpy as np, flexmech_problems as fm
p = fm.get_problem("{problem}")
x = p.xl + (p.xu - p.xl) * np.random.default_rng(1).random(({n}, p.n_var))
p.simulate(x[:10], None)
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
r = {call}
print(base / 1024, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def _peak(problem, n, call, fused=True):
    code = _SIM.format(problem=problem, n=n, call=call)
    env = dict(os.environ, FLEXMECH_FUSED="1" if fused else "0", OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    base, peak = (float(v) for v in out.stdout.split())
    return base, peak


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000, 4000])
    ap.add_argument("--evaluate", type=int, default=100000)
    args = ap.parse_args(argv)
    for problem, fn in (("slider-crank-combined", "simulate_slider_crank"), ("four-bar-combined", "simulate_four_bar")):
        rows = []
        for n in args.sizes:
            base, peak = _peak(problem, n, f"fm.{fn}(x)")
            rows.append((n, peak - base))
        cells = ", ".join(f"N={n}: +{mb:.0f} MB" for n, mb in rows)
        per = [(b[1] - a[1]) * 2**20 / (b[0] - a[0]) for a, b in zip(rows, rows[1:])]
        print(f"{fn} (every response, model of get_problem): {cells}; bytes per design between sizes "
              f"{', '.join(f'{v / 1e3:.1f} kB' for v in per)}")
    if args.evaluate:
        for problem in ("slider-crank-combined", "four-bar-combined"):
            for fused in (True, False):
                base, peak = _peak(problem, args.evaluate, 'p.evaluate(x, return_values_of=["F", "G", "E"])', fused)
                print(f"{problem}.evaluate of {args.evaluate} designs, {'fused kernel' if fused else 'numpy path'}: "
                      f"peak RSS {peak:.0f} MB, {peak - base:+.0f} MB over the {base:.0f} MB before the call")


if __name__ == "__main__":
    main()
