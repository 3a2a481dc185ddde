"""Per-generation cost of the algorithms outside the evaluation, at population 50, on one core.

Run:  python benchmarks/loop_overhead.py [--problem four-bar-combined] [--gens 100] [--repeat 3]

For each of our ICA, ABC, AC (ACO_R) and SA and, in the same run, pymoo's DE, GA and PSO: one
``pymoo.optimize.minimize`` run of ``--gens`` generations at population 50 on a problem of
``get_problem`` (default the four-bar's combined synthesis, fused kernel), timing the whole run
and the time spent inside ``problem.evaluate`` (wrapped). ``outside`` is the difference per
generation: the algorithm's update code, pymoo's population bookkeeping, survival and
termination. The goal of issue 15: ``outside / evaluation <= 1`` for ICA, ABC, AC and SA.
pymoo's DE, GA and PSO run twice, interleaved repetition by repetition: pymoo's own classes
(``DE``) and their array versions (``DE/array``: ``get_algorithm(..., implementation="array")``,
the same runs bit for bit). Minima over ``--repeat`` runs (seed 1); on a shared machine read the
ratios.
"""

from __future__ import annotations

import argparse
import time

from _timing import best_time  # noqa: F401,E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

import flexmech_problems as fm  # noqa: E402

OURS = ("ICA", "ABC", "AC", "SA")
PYMOO = ("DE", "GA", "PSO")


def _run(problem, name, gens, seed=1, implementation="pymoo"):
    spent = [0.0]
    evaluate = problem.evaluate

    def timed(*a, **k):
        t0 = time.perf_counter()
        try:
            return evaluate(*a, **k)
        finally:
            spent[0] += time.perf_counter() - t0

    problem.evaluate = timed
    try:
        algorithm = fm.get_algorithm(name, pop_size=50, implementation=implementation)
        t0 = time.perf_counter()
        res = minimize(problem, algorithm, ("n_gen", gens), seed=seed, verbose=False)
        total = time.perf_counter() - t0
    finally:
        del problem.evaluate
    return total, spent[0], res.algorithm.n_gen, res.algorithm.evaluator.n_eval


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default="four-bar-combined")
    ap.add_argument("--gens", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    problem = fm.get_problem(args.problem)
    problem.evaluate(problem.xl[None] + 0.5 * (problem.xu - problem.xl))  # compile outside the timing
    import os

    print(f"{args.problem}, population 50, {args.gens} generations, best of {args.repeat}; load average "
          f"{os.getloadavg()[0]:.1f}")
    print(f"{'algorithm':10s} {'evals':>6s} {'run s':>7s} {'eval ms/gen':>12s} {'outside ms/gen':>15s} "
          f"{'outside/eval':>13s}")
    for name in OURS + PYMOO:
        impls = ("pymoo", "array") if name in PYMOO else ("pymoo",)
        best = {}
        for _ in range(args.repeat):
            for impl in impls:  # interleaved: both see the same load
                run = _run(problem, name, args.gens, implementation=impl)
                if impl not in best or run[0] < best[impl][0]:
                    best[impl] = run
        for impl in impls:
            total, ev, n_gen, n_eval = best[impl]
            out = (total - ev) / n_gen
            label = name if impl == "pymoo" else f"{name}/array"
            print(f"{label:10s} {n_eval:6d} {total:7.3f} {1e3 * ev / n_gen:12.2f} {1e3 * out:15.2f} "
                  f"{out / (ev / n_gen):13.2f}")

if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
