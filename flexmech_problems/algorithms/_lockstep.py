"""Lockstep runs: several runs on one problem advanced together, one evaluation call per step.

:func:`run_lockstep` runs the runs of one (problem, algorithm) cell of a campaign (one per seed)
generation by generation together: every run is asked for its infill population, all of them
are evaluated in one ``problem.evaluate`` call (one kernel call), and each run is told its own
rows through its own evaluator, then advanced. The fixed cost of an evaluation call (input
checks, grid, weights, pymoo's bookkeeping) is then paid once per generation for all seeds.

Results are bit-identical to independent ``pymoo.optimize.minimize`` runs with the same seeds:
each run keeps its own algorithm object, random generator, evaluator and termination, and the
problems evaluate a design bit for bit the same in any batch (tested for both mechanisms and
both evaluation paths). Any pymoo algorithm that follows the infill/advance scheme (ours and
pymoo's GA, DE, PSO, ...) is batched; one that evaluates inside its own ``advance`` still runs,
those evaluations unbatched.
"""

from __future__ import annotations

import copy

import numpy as np

from ._evaluator import get_array

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from typing import Any

    from pymoo.core.algorithm import Algorithm
    from pymoo.core.problem import Problem
    from pymoo.core.result import Result

__all__ = ["run_lockstep"]


class _View:
    """The problem as one run's evaluator sees it: the rows prepared for it, else the problem."""

    def __init__(self, problem):
        self._problem = problem
        self._pending = None

    def __getattr__(self, name):
        return getattr(self._problem, name)

    def evaluate(self, X, *args, return_values_of="auto", return_as_dictionary=False, **kwargs):
        pending, self._pending = self._pending, None
        if (pending is not None and return_as_dictionary and not args
                and list(pending[0]) == list(return_values_of) and np.array_equal(pending[1], X)):
            return pending[2]
        # not what was prepared (an algorithm evaluating inside its advance): evaluate as is
        return self._problem.evaluate(X, *args, return_values_of=return_values_of,
                                      return_as_dictionary=return_as_dictionary, **kwargs)


def _requested(algorithm, pop):
    """The designs (rows of X) and values the run's evaluator will ask for: the individuals not
    evaluated yet, as ``pymoo.core.evaluator.Evaluator.eval`` selects them."""
    ev = algorithm.evaluator
    keys = tuple(ev.evaluate_values_of)
    if ev.skip_already_evaluated:
        idx = [i for i, ind in enumerate(pop) if not ind.evaluated.issuperset(keys)]
    else:
        idx = list(range(len(pop)))
    return keys, get_array(pop[idx], "X") if idx else None


def run_lockstep(problem: Problem, algorithms: Sequence[Algorithm], termination: Any,
                 seeds: Sequence[int], *, callbacks: Sequence[Any] | None = None,
                 **setup: Any) -> list[Result]:
    """Run one algorithm per seed on ``problem`` in lockstep; one evaluation call per generation.

    Parameters
    ----------
    problem : pymoo Problem
        Evaluated on the stacked populations of all runs (a problem of this package evaluates
        every design independently of its batch).
    algorithms : sequence of pymoo Algorithm
        One per seed (copied, as ``minimize`` copies its algorithm), e.g.
        ``[get_algorithm("ICA", pop_size=50) for _ in seeds]``.
    termination : tuple or pymoo Termination
        As for ``minimize`` (e.g. ``("n_evals", 12500)``), copied for every run.
    seeds : sequence of int
        One seed per run.
    callbacks : sequence of pymoo Callback, optional
        One per run (a callback keeps state, so runs do not share one).
    **setup
        Further arguments of ``Algorithm.setup`` (``verbose``, ``callback``, ...), the same for
        every run.

    Returns
    -------
    list of pymoo Result
        One per seed, in order, each equal to ``minimize(problem, algorithm, termination,
        seed=seed, **setup)``; ``result.algorithm`` is the run's algorithm.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> p = fm.get_problem("four-bar-combined")
    >>> runs = run_lockstep(p, [fm.get_algorithm("DE", pop_size=10) for _ in range(3)], ("n_gen", 3), [1, 2, 3])
    >>> [r.algorithm.evaluator.n_eval for r in runs]
    [30, 30, 30]
    """
    if len(algorithms) != len(seeds):
        raise ValueError(f"run_lockstep needs one algorithm per seed; got {len(algorithms)} algorithms "
                         f"and {len(seeds)} seeds")
    if callbacks is not None and len(callbacks) != len(seeds):
        raise ValueError(f"run_lockstep needs one callback per seed; got {len(callbacks)} for {len(seeds)} seeds")
    runs = []
    for j, (algorithm, seed) in enumerate(zip(algorithms, seeds)):
        algorithm = copy.deepcopy(algorithm)
        extra = {} if callbacks is None else {"callback": callbacks[j]}
        algorithm.setup(problem, termination=copy.deepcopy(termination), seed=seed, **setup, **extra)
        runs.append((algorithm, _View(problem)))
    active = list(range(len(runs)))
    while True:
        active = [i for i in active if runs[i][0].has_next()]
        if not active:
            break
        infills = {i: runs[i][0].infill() for i in active}
        # one evaluation call per set of requested values (in practice one for the whole cell)
        groups: dict = {}
        for i, pop in infills.items():
            if pop is not None:
                keys, x = _requested(runs[i][0], pop)
                if x is not None:
                    groups.setdefault(keys, []).append((i, x))
        for keys, members in groups.items():
            out = problem.evaluate(np.concatenate([x for _, x in members]), return_values_of=list(keys),
                                   return_as_dictionary=True)
            start = 0
            for i, x in members:
                rows = slice(start, start + x.shape[0])
                start += x.shape[0]
                runs[i][1]._pending = (keys, x, {k: (v[rows] if v is not None else None) for k, v in out.items()})
        for i in active:
            algorithm, view = runs[i]
            pop = infills[i]
            if pop is None:
                algorithm.advance()
            else:
                algorithm.evaluator.eval(view, pop, algorithm=algorithm)
                algorithm.advance(infills=pop)
            view._pending = None
    results = []
    for algorithm, _ in runs:
        res = algorithm.result()
        res.algorithm = algorithm
        results.append(res)
    return results
