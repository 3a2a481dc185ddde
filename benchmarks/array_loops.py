"""The loops alone: pymoo's GA, DE and PSO against their array versions, and where the rest goes.

Run:  python benchmarks/array_loops.py [--repeat 3] [--evals 12500]

A problem that costs next to nothing (10 variables in [0, 1], a quadratic objective, 3 linear
inequality constraints, some designs infeasible) isolates the algorithms' own cost: whole
``minimize`` runs at population 50 with the campaign's tracker (``BestSoFar``), for pymoo's GA,
DE and PSO (``implementation="pymoo"``), their array versions (``"array"``, the same runs bit for
bit) and our ABC, interleaved repetition by repetition, on the process CPU clock (the minimum
over ``--repeat``). Then one run of each array version with its steps timed (exclusive of
nothing: a step's time includes what it calls): pymoo's operator arithmetic (``SBX._do``,
``PM._do``), the array bookkeeping, the evaluator's storing and the tracker.
"""

from __future__ import annotations

import argparse
import os
import time

from _timing import best_time  # noqa: F401,E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.algorithms import BestSoFar  # noqa: E402


class Cheap(Problem):
    """``sum (x - 0.3)^2`` on ``[0, 1]^10`` with ``x0 <= 0.8``, ``x1 <= 0.9``, ``x2 >= 0.1``."""

    def __init__(self):
        super().__init__(n_var=10, n_obj=1, n_ieq_constr=3, xl=np.zeros(10), xu=np.ones(10))

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = ((x - 0.3) ** 2).sum(axis=1)
        out["G"] = np.stack([x[:, 0] - 0.8, x[:, 1] - 0.9, 0.1 - x[:, 2]], axis=1)


def _run(problem, name, implementation, evals, seed=1):
    algorithm = fm.get_algorithm(name, pop_size=50, implementation=implementation)
    t0 = time.process_time()
    minimize(problem, algorithm, ("n_eval", evals), seed=seed, callback=BestSoFar())
    return time.process_time() - t0


def _parts(problem, name, evals):
    """One array run with its steps timed: {step: CPU s}."""
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM

    from flexmech_problems.algorithms import _array_de, _array_ga, _array_pso
    from flexmech_problems.algorithms._evaluator import BulkEvaluator

    spent: dict[str, float] = {}
    patched = []

    def wrap(owner, attr, label):
        original = getattr(owner, attr)

        def timed(*a, **k):
            t0 = time.process_time()
            try:
                return original(*a, **k)
            finally:
                spent[label] = spent.get(label, 0.0) + time.process_time() - t0

        setattr(owner, attr, timed)
        patched.append((owner, attr, original))

    module = {"GA": _array_ga, "DE": _array_de, "PSO": _array_pso}[name]
    steps = ("tournament_by_cv_and_fitness", "crossover_arrays", "mutation_arrays", "eliminate_duplicates",
             "improved", "infill_population", "fitness_order", "set_rank")
    try:
        for step in steps:
            if hasattr(module, step):
                wrap(module, step, step)
        wrap(SBX, "_do", "SBX._do (pymoo)")
        wrap(PM, "_do", "PM._do (pymoo)")
        wrap(BulkEvaluator, "eval", "evaluator")
        wrap(BestSoFar, "notify", "tracker")
        total = _run(problem, name, "array", evals)
    finally:
        for owner, attr, original in reversed(patched):
            setattr(owner, attr, original)
    return total, spent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--evals", type=int, default=12500)
    args = ap.parse_args(argv)
    problem = Cheap()
    _run(problem, "DE", "array", 500)
    cases = [(n, i) for n in ("GA", "DE", "PSO") for i in ("pymoo", "array")] + [("ABC", "pymoo")]
    best = {}
    for _ in range(args.repeat):
        for case in cases:  # interleaved
            best[case] = min(best.get(case, np.inf), _run(problem, *case, args.evals))
    print(f"a 10-variable problem of next to no cost, population 50, {args.evals} evaluations, best of "
          f"{args.repeat}; process CPU s per run; load average {os.getloadavg()[0]:.1f}")
    for name in ("GA", "DE", "PSO"):
        p, a = best[(name, "pymoo")], best[(name, "array")]
        print(f"{name:4s} pymoo {p:6.3f}  array {a:6.3f}  array/pymoo {a / p:5.2f}")
    print(f"ABC        {best[('ABC', 'pymoo')]:6.3f}")
    for name in ("GA", "DE", "PSO"):
        total, spent = _parts(problem, name, args.evals)
        inside = ", ".join(f"{k} {v:.3f}" for k, v in sorted(spent.items(), key=lambda kv: -kv[1]))
        print(f"{name}/array {total:.3f} s: {inside}")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
