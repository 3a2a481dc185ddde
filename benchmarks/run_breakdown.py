"""Where a campaign run's CPU time goes: the model, the evaluator's bookkeeping, the tracker, the rest.

Run:  python benchmarks/run_breakdown.py [--problems slider-crank-combined,four-bar-combined]
                                         [--seeds 2] [--repeat 2] [--lockstep 1]
                                         [--implementations auto,pymoo]

For each of the paper's seven algorithms, whole runs of the campaign's budget (population 50,
12,500 evaluations) through the campaign's own runner (``campaigns.runner.run_one``, or
``campaigns.lockstep.run_cell`` for ``--lockstep K`` seeds together), timing on the process CPU
clock (``time.process_time``, so that other jobs on a shared machine inflate it less than the
wall clock):

* ``model``: inside ``problem.evaluate`` (checks, the fused kernel, errors, constraints);
* ``evaluator``: the evaluator's bookkeeping around it (storing F, G, E, CV in the individuals);
* ``tracker``: the best-so-far callback of the campaign record (``BestSoFar.notify``);
* ``algorithm``: the rest, the algorithm's own loop (for GA, DE and PSO, pymoo's code:
  mating, survival, its Population/Individual bookkeeping), termination and set-up.

``--implementations auto,pymoo`` times GA, DE and PSO with each ``get_algorithm``
implementation in turn (``auto``, what campaigns run: the array loops; ``pymoo``: pymoo's own),
interleaved repetition by repetition so that both see the same machine load; rows are labelled
``GA/auto``, ``GA/pymoo``. The other algorithms have one implementation.

Per run, the minimum over ``--repeat`` repetitions of the median over the seeds. The last line
extrapolates to the paper campaign (``studies/paper.toml``: 2,100 slider-crank and 700 four-bar
runs, each synthesis costing what its problem here costs) on two cores.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from _timing import best_time  # noqa: F401,E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402

from flexmech_problems.algorithms import BestSoFar  # noqa: E402
from flexmech_problems.algorithms._evaluator import BulkEvaluator  # noqa: E402
from flexmech_problems.campaigns.lockstep import run_cell  # noqa: E402
from flexmech_problems.campaigns.runner import RunSpec, run_one  # noqa: E402
from flexmech_problems.problems._base import SynthesisProblem  # noqa: E402

ALGORITHMS = ("GA", "SA", "DE", "PSO", "ICA", "ABC", "AC")
PARTS = ("model", "evaluator", "tracker")


class _Clock:
    """Exclusive process CPU time inside wrapped methods, by part: time inside a part called from
    another (the model from the evaluator) counts for the inner part only."""

    def __init__(self):
        self.spent = dict.fromkeys(PARTS, 0.0)
        self._stack = []
        self._mark = 0.0

    def wrap(self, cls, name, part):
        original = getattr(cls, name)
        clock = self

        def timed(*args, **kwargs):
            now = time.process_time()
            if clock._stack:
                clock.spent[clock._stack[-1]] += now - clock._mark
            clock._stack.append(part)
            clock._mark = now
            try:
                return original(*args, **kwargs)
            finally:
                now = time.process_time()
                clock.spent[clock._stack.pop()] += now - clock._mark
                clock._mark = now

        setattr(cls, name, timed)
        return original


def _measure(problem, algorithm, seeds, lockstep, implementation="auto"):
    specs = [RunSpec(campaign="bench", problem=problem, algorithm=algorithm, seed=s, pop_size=50, n_evals=12500,
                     algorithm_options={"implementation": implementation})
             for s in seeds]
    clock = _Clock()
    originals = [(cls, name, clock.wrap(cls, name, part)) for cls, name, part in
                 ((SynthesisProblem, "evaluate", "model"), (BulkEvaluator, "eval", "evaluator"),
                  (BestSoFar, "notify", "tracker"))]
    try:
        per_run = []
        step = max(lockstep, 1)
        for i in range(0, len(specs), step):
            cell = specs[i:i + step]
            before = dict(clock.spent)
            t0 = time.process_time()
            if step > 1:
                run_cell(cell)
            else:
                run_one(cell[0])
            total = (time.process_time() - t0) / len(cell)
            per_run.extend([(total, {k: (clock.spent[k] - before[k]) / len(cell) for k in PARTS})] * len(cell))
    finally:
        for cls, name, original in originals:
            setattr(cls, name, original)
    return per_run


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problems", default="slider-crank-combined,four-bar-combined")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS))
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--lockstep", type=int, default=1, help="seeds run together (campaign --lockstep K)")
    ap.add_argument("--implementations", default="auto",
                    help="get_algorithm implementations of GA, DE and PSO, timed in turn (e.g. auto,pymoo)")
    args = ap.parse_args(argv)
    impls = args.implementations.split(",")
    problems = args.problems.split(",")
    seeds = list(range(1, args.seeds + 1))
    run_one(RunSpec(campaign="warm", problem=problems[0], algorithm="DE", seed=1, pop_size=50, n_evals=500))
    print(f"population 50, 12,500 evaluations per run, {args.seeds} seeds, lockstep {args.lockstep}, best of "
          f"{args.repeat}; process CPU s per run; load average {os.getloadavg()[0]:.1f}")
    print(f"{'problem':24s} {'algorithm':9s} {'total':>6s} {'model':>6s} {'evaluator':>9s} {'tracker':>7s} "
          f"{'algorithm':>9s}")
    mean = {}
    for problem in problems:
        run_one(RunSpec(campaign="warm", problem=problem, algorithm="DE", seed=1, pop_size=50, n_evals=500))
        totals = []
        for algorithm in args.algorithms.split(","):
            labels = impls if algorithm.upper() in ("GA", "DE", "PSO") else ["auto"]
            best = {}
            for _ in range(args.repeat):
                for impl in labels:  # interleaved: every implementation once per repetition
                    runs = _measure(problem, algorithm, seeds, args.lockstep, impl)
                    med = statistics.median(r[0] for r in runs)
                    parts = {k: statistics.median(r[1][k] for r in runs) for k in PARTS}
                    if impl not in best or med < best[impl][0]:
                        best[impl] = (med, parts)
            for impl in labels:
                total, parts = best[impl]
                model, evaluator, tracker = parts["model"], parts["evaluator"], parts["tracker"]
                rest = total - model - evaluator - tracker
                if impl == labels[0]:  # the campaign's mean: the first implementation named
                    totals.append(total)
                name = algorithm if len(labels) == 1 else f"{algorithm}/{impl}"
                print(f"{problem:24s} {name:9s} {total:6.3f} {model:6.3f} {evaluator:9.3f} {tracker:7.3f} {rest:9.3f}")
        mean[problem] = float(np.mean(totals))
        print(f"{problem:24s} {'mean':9s} {mean[problem]:6.3f}  ({impls[0]} for GA, DE, PSO)")
    sc = mean.get("slider-crank-combined")
    fb = mean.get("four-bar-combined")
    if sc is not None and fb is not None:
        cpu = 2100 * sc + 700 * fb
        print(f"paper campaign (2,100 slider-crank and 700 four-bar runs at these means): {cpu:.0f} CPU s, "
              f"{cpu / 2 / 60:.1f} min on 2 cores (goal: 10 min)")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
