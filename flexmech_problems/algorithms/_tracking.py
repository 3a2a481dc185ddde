"""Run an algorithm on a problem while tracking the best design so far (Deb's rules).

The one implementation behind ``flexmech synthesize`` (``runs/``) and the campaigns
(``studies/``): :class:`BestSoFar` is a pymoo callback that, after every generation, picks the
best individual of the populations it watches (feasible first, then the smallest objective;
else the smallest violation) and keeps it when it beats the best so far under
:func:`~flexmech_problems.algorithms.is_better`; :func:`minimize_tracked` runs pymoo's
``minimize`` with it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pymoo.core.callback import Callback

from ._common import is_better

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from typing import Any

    from pymoo.core.algorithm import Algorithm
    from pymoo.core.problem import Problem

__all__ = ["Best", "BestSoFar", "best_index", "minimize_tracked"]


def best_index(f: np.ndarray, cv: np.ndarray) -> int:
    """Index of the best individual: the smallest ``f`` among the feasible (``cv <= 0``), else the
    smallest violation ``cv``."""
    feas = cv <= 0
    return int(np.flatnonzero(feas)[np.argmin(f[feas])]) if feas.any() else int(np.argmin(cv))


@dataclass(frozen=True)
class Best:
    """One tracked design: objective ``f`` (after ``objective_of``), violation ``cv`` (pymoo's
    ``CV``, not clipped), design ``x`` (paper units), error terms ``errors`` (``E``, or None) and
    constraints ``g`` (``G``, or an empty array)."""

    f: float
    cv: float
    x: np.ndarray
    errors: np.ndarray | None
    g: np.ndarray

    @property
    def feasible(self) -> bool:
        """Whether the design violates no constraint (``cv <= 0``)."""
        return self.cv <= 0


class BestSoFar(Callback):
    """pymoo callback: the best design so far and a per-generation history.

    Parameters
    ----------
    objective_of : callable, optional
        ``F (n, n_obj) -> (n,)`` scalar objective (e.g. a weighted sum of a front's objectives);
        default the first column.
    sources : sequence of {"opt", "pop"}
        The algorithm's populations looked at after each generation, in order (default both).
    running : bool
        True: keep the best ever seen (Deb's rules, ties are no improvement); False: the best
        of the latest generation (a front's pick).
    on_generation : callable, optional
        Called with the tracker after each generation (progress reports).

    Attributes
    ----------
    best : Best or None
    n_gen, n_evals : list of int
        Generation number and evaluations so far, one entry per generation.
    best_f : list of float or None
        The best feasible objective so far per generation (None before the first feasible one).
    """

    def __init__(self, objective_of: Callable[[np.ndarray], np.ndarray] | None = None, *,
                 sources: Sequence[str] = ("opt", "pop"), running: bool = True,
                 on_generation: Callable[[BestSoFar], None] | None = None) -> None:
        super().__init__()
        bad = [s for s in sources if s not in ("opt", "pop")]
        if bad or not sources:
            raise ValueError(f"sources must name 'opt' and/or 'pop'; got {list(sources)}")
        self.objective_of = objective_of
        self.sources = tuple(sources)
        self.running = running
        self.on_generation = on_generation
        self.best: Best | None = None
        self.n_gen: list[int] = []
        self.n_evals: list[int] = []
        self.best_f: list[float | None] = []

    def _candidate(self, pop) -> Best:
        F = np.atleast_2d(np.asarray(pop.get("F"), dtype=float))
        f = F[:, 0] if self.objective_of is None else np.asarray(self.objective_of(F), dtype=float)
        CV = pop.get("CV")
        cv = np.zeros(len(f)) if CV is None else np.asarray(CV, dtype=float).reshape(len(f), -1)[:, 0]
        i = best_index(f, cv)
        E, G = pop.get("E"), pop.get("G")
        # one row per individual also when a problem gives one error or constraint as a scalar
        errors = None if E is None else np.array(np.asarray(E, dtype=float).reshape(len(f), -1)[i])
        g = np.array(np.asarray(G, dtype=float).reshape(len(f), -1)[i]) if G is not None and np.size(G) else np.zeros(0)
        return Best(float(f[i]), float(cv[i]), np.array(pop.get("X")[i], dtype=float), errors, g)

    def notify(self, algorithm: Algorithm) -> None:
        """Look at this generation's populations, then record the history entry."""
        for source in self.sources:
            pop = getattr(algorithm, source)
            if pop is None or len(pop) == 0:
                continue
            cand = self._candidate(pop)
            if not self.running or self.best is None or bool(is_better(cand.f, max(cand.cv, 0.0), self.best.f,
                                                                         max(self.best.cv, 0.0))):
                self.best = cand
        self.n_gen.append(int(algorithm.n_iter))
        self.n_evals.append(int(algorithm.evaluator.n_eval))
        b = self.best
        self.best_f.append(b.f if b is not None and b.feasible else None)
        if self.on_generation is not None:
            self.on_generation(self)

    def history(self) -> dict[str, list[Any]]:
        """``{"n_gen", "n_evals", "best_f"}`` lists, one entry per generation."""
        return {"n_gen": list(self.n_gen), "n_evals": list(self.n_evals), "best_f": list(self.best_f)}


def minimize_tracked(problem: Problem, algorithm: Algorithm, termination: Any, *, seed: int,
                     tracker: BestSoFar | None = None) -> tuple[Any, BestSoFar]:
    """pymoo's ``minimize`` with a :class:`BestSoFar` callback (a fresh one by default).

    Returns ``(result, tracker)``. The one way the command line's syntheses and the campaigns
    run an algorithm, so that both report the same best design for the same seed.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> res, best = minimize_tracked(fm.get_problem("slider-crank-velocity"), fm.get_algorithm("DE", pop_size=8),
    ...                              ("n_eval", 16), seed=1)
    >>> best.n_evals[-1], best.best.feasible
    (16, True)
    """
    from pymoo.optimize import minimize

    tracker = BestSoFar() if tracker is None else tracker
    res = minimize(problem, algorithm, termination, seed=seed, callback=tracker, verbose=False, save_history=False)
    return res, tracker
