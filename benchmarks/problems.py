"""Overhead of a pymoo Problem evaluation over the bare engine, for a population of 1000.

Run:  python benchmarks/problems.py [--repeat 5] [--pop 1000] [--runs]

For each benchmark problem of the registry, times ``problem.evaluate(X)`` and the engine call
it makes (``simulate_*`` with the same options and grid, or for the slider-crank the fused kernel
that computes the errors directly, see ``benchmarks/fused.py``) on the same designs, and prints
both and the overhead (error computation, constraints, pymoo's bookkeeping). Minima over repeats.
"""

from __future__ import annotations

import argparse

# one core: pin every thread pool before numpy / numba load
from _timing import best_time  # noqa: E402

import time  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402


def _engine(p, x):
    """The engine call ``p.evaluate`` makes: the fused kernel where the problem has one."""
    return p._fused(x) or p.simulate(x, p.t, **p.model_options)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--pop", type=int, default=1000)
    ap.add_argument("--runs", action="store_true",
                    help="also time one 250-generation DE run (pop 50) per mechanism")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    print(f"{'problem':32s} {'evaluate (ms)':>14s} {'engine (ms)':>12s} {'overhead':>9s}")
    for name in ("slider-crank-combined", "slider-crank-multi", "four-bar-combined", "four-bar-multi"):
        p = fm.get_problem(name)
        x = p.xl + (p.xu - p.xl) * rng.random((args.pop, p.n_var))
        p.evaluate(x[:4])
        t_eval = best_time(lambda: p.evaluate(x, return_values_of=["F", "G", "E"]), args.repeat)
        t_sim = best_time(lambda: _engine(p, x), args.repeat)
        print(f"{name:32s} {t_eval * 1e3:14.3f} {t_sim * 1e3:12.3f} {t_eval / t_sim - 1:9.1%}")
    for opts in ({"geometric_stiffness": True, "rotating_frame": True},):
        p = fm.get_problem("slider-crank-combined", **opts, slider="elastic")
        x = p.xl + (p.xu - p.xl) * rng.random((args.pop, p.n_var))
        p.evaluate(x[:4])
        t_eval = best_time(lambda: p.evaluate(x, return_values_of=["F", "G", "E"]), args.repeat)
        t_sim = best_time(lambda: _engine(p, x), args.repeat)
        print(f"{'slider-crank-combined (full)':32s} {t_eval * 1e3:14.3f} {t_sim * 1e3:12.3f} {t_eval / t_sim - 1:9.1%}")
    if args.runs:
        from pymoo.algorithms.soo.nonconvex.de import DE
        from pymoo.optimize import minimize

        for name in ("slider-crank-combined", "four-bar-combined"):
            p = fm.get_problem(name)
            minimize(p, DE(pop_size=50), ("n_gen", 2), seed=1)  # compile outside the timing
            t0 = time.perf_counter()
            res = minimize(p, DE(pop_size=50), ("n_gen", 250), seed=1)
            print(f"DE pop 50 x 250 generations on {name}: {time.perf_counter() - t0:.2f} s, "
                  f"best error {res.F[0]:.3g}")
            # the evaluation's share: 250 evaluate calls of 50 random designs in the box
            xs = [p.xl + (p.xu - p.xl) * np.random.default_rng(i).random((50, p.n_var)) for i in range(250)]
            t0 = time.perf_counter()
            for x in xs:
                p.evaluate(x)
            print(f"    of which 250 evaluate calls of 50 designs take about {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    main()
