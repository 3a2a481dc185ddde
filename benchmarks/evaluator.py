"""The evaluator's bookkeeping alone: pymoo's Evaluator against the package's BulkEvaluator.

Run:  python benchmarks/evaluator.py [--problem slider-crank-combined] [--pop 50] [--repeat 5]

Evaluates one population of ``--pop`` designs through each evaluator with the problem's results
computed once beforehand (a stand-in problem returns them), so only the bookkeeping is timed:
reading ``X``, storing ``F``, ``G``, ``H``, ``E`` into the individuals, the constraint violation
``CV`` (pymoo computes it on first access, the bulk evaluator stores it), and, for reference,
``Population.new`` (the individuals themselves). Process CPU time per call, the best of
``--repeat`` rounds of 300 calls.
"""

from __future__ import annotations

import argparse
import os
import time

from _timing import best_time  # noqa: F401,E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402
from pymoo.core.evaluator import Evaluator  # noqa: E402
from pymoo.core.population import Population  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.algorithms._evaluator import BulkEvaluator  # noqa: E402


def _cpu_us(fn, repeat, n=300):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        for _ in range(n):
            fn()
        best = min(best, (time.process_time() - t0) / n)
    return 1e6 * best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problem", default="slider-crank-combined")
    ap.add_argument("--pop", type=int, default=50)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    problem = fm.get_problem(args.problem)
    X = problem.xl + np.random.default_rng(1).random((args.pop, problem.n_var)) * (problem.xu - problem.xl)
    out = problem.evaluate(X, return_values_of=["F", "G", "H"], return_as_dictionary=True)

    class Stored:  # the problem's results, computed once: only the bookkeeping is timed
        def evaluate(self, X, **kwargs):
            return out

    stored = Stored()

    def with_cv(evaluator):
        pop = evaluator.eval(stored, Population.new("X", X))
        for ind in pop:
            ind.CV  # noqa: B018  (what every algorithm reads next; pymoo computes it here)

    new = _cpu_us(lambda: Population.new("X", X), args.repeat)
    model = _cpu_us(lambda: problem.evaluate(X, return_values_of=["F", "G", "H"], return_as_dictionary=True),
                    args.repeat, n=100)
    print(f"{args.problem}, population {args.pop}; process CPU us per call, best of {args.repeat}; load average "
          f"{os.getloadavg()[0]:.1f}")
    print(f"problem.evaluate (the model, for scale)      {model:8.0f}")
    print(f"Population.new (the individuals)             {new:8.0f}")
    for label, make in (("pymoo Evaluator, then CV read", Evaluator), ("BulkEvaluator, then CV read", BulkEvaluator)):
        print(f"{label:44s} {_cpu_us(lambda make=make: with_cv(make()), args.repeat) - new:8.0f}")


if __name__ == "__main__":
    main()
