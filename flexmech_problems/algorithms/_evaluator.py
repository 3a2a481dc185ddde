"""pymoo's evaluator with its per-individual bookkeeping done in bulk.

:class:`BulkEvaluator` stores exactly what :class:`pymoo.core.evaluator.Evaluator` stores in the
same ``Individual`` objects (``X`` read, ``F``/``G``/``H``/``E`` rows copied in, ``evaluated``
updated, the evaluation counter advanced), and fills each individual's cached constraint
violation ``CV`` with the value pymoo's ``Individual.CV`` would compute from it on first access,
by the same numpy operations on the same row. The difference is how: pymoo goes through
``Population.get``/``set`` and ``Individual.get``/``set`` (``hasattr``, ``getattr`` and a copy
check per individual and key) and computes ``CV`` lazily through three Python functions per
individual; at population 50 on the slider-crank that bookkeeping took about as long as the
compiled model itself (measured in ``docs/performance.md``, "Algorithm loop cost").

:func:`get_array` reads one attribute of every individual of a population as pymoo's
``Population.get`` does (the same array), without ``Individual.get``'s per-key lookups.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.evaluator import Evaluator
from pymoo.core.individual import Individual, default_config

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.population import Population
    from pymoo.core.problem import Problem

__all__ = ["BulkEvaluator", "get_array", "new_population"]

# the constraint-violation settings pymoo's Individual uses unless given others: CV is then
# sum(max(0, G)) + sum(max(0, |H| - 1e-4)); only these are computed in bulk
_DEFAULT_CONFIG = default_config()


def get_array(pop: Population, key: str) -> np.ndarray:
    """``pop.get(key)`` for an attribute every ``Individual`` has (``X``, ``F``, ``G``, ``H``,
    ``CV``) or a key of its ``data`` (``E``; None where absent), as the same numpy array.

    Examples
    --------
    >>> from pymoo.core.population import Population
    >>> get_array(Population.new("X", [[1.0, 2.0], [3.0, 4.0]]), "X").shape
    (2, 2)
    """
    if hasattr(Individual, key):
        return np.array([getattr(ind, key) for ind in pop])
    return np.array([ind.data.get(key) for ind in pop])


def new_population(X: np.ndarray) -> Population:
    """``Population.new(X=X)`` for a 2-d array of designs: the same individuals (each ``X`` a
    copy of its row), made without ``Population.set``'s per-individual checks.

    Examples
    --------
    >>> new_population(np.zeros((3, 2)))[0].X
    array([0., 0.])
    """
    from pymoo.core.population import Population

    if not (isinstance(X, np.ndarray) and X.ndim == 2):
        return Population.new(X=X)
    inds = [Individual() for _ in range(X.shape[0])]
    for ind, row in zip(inds, X):
        ind.X = row.copy()  # Population.set copies a view, and every row of X is one
    return Population.__new__(Population, inds)


def _rows(values, n):
    """The per-individual values of ``Population.set``: one item per individual, a view copied
    (pymoo copies views so that an individual does not keep the whole batch alive)."""
    if not (hasattr(values, "__len__") and not isinstance(values, str)):
        return [values] * n
    if len(values) != n:  # pymoo's own message
        raise Exception("Population Set Attribute Error: Number of values and population size do not match!")
    if isinstance(values, np.ndarray) and values.ndim >= 2:
        return [row.copy() for row in values]  # every row of a 2-d array is a view
    return [v.copy() if isinstance(v, np.ndarray) and not v.flags["OWNDATA"] else v for v in values]


class BulkEvaluator(Evaluator):
    """:class:`pymoo.core.evaluator.Evaluator` with the population bookkeeping in bulk.

    Same constructor, same results in the same individuals (and the same ``n_eval``); used by
    every algorithm :func:`~flexmech_problems.algorithms.get_algorithm` builds.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> from pymoo.core.population import Population
    >>> p = fm.get_problem("slider-crank-velocity")
    >>> pop = BulkEvaluator().eval(p, Population.new("X", [p.xl + 0.5 * (p.xu - p.xl)]))
    >>> pop[0].F.shape, pop[0].CV.shape
    ((1,), (1,))
    """

    def eval(self, problem: Problem, pop: Any, skip_already_evaluated: bool | None = None,
             evaluate_values_of: list[Any] | None = None, count_evals: bool = True, **kwargs: Any) -> Any:
        """Evaluate the individuals of ``pop`` not evaluated yet (as pymoo's ``Evaluator.eval``)."""
        from pymoo.core.population import Population

        values = self.evaluate_values_of if evaluate_values_of is None else evaluate_values_of
        skip = self.skip_already_evaluated if skip_already_evaluated is None else skip_already_evaluated
        is_individual = isinstance(pop, Individual)
        if is_individual:
            pop = Population().create(pop)
        if skip:
            I = np.array([i for i, ind in enumerate(pop) if not ind.evaluated.issuperset(values)])  # noqa: E741
        else:
            I = np.arange(len(pop))  # noqa: E741
        if len(I) > 0:
            self._eval(problem, pop[I], values, **kwargs)
        if count_evals:
            self.n_eval += len(I)
        if self.callback:
            self.callback(pop)
        return pop[0] if is_individual else pop

    def _eval(self, problem, pop, evaluate_values_of, **kwargs):
        inds = list(pop)
        n = len(inds)
        X = np.array([ind.X for ind in inds])
        out = problem.evaluate(X, return_values_of=evaluate_values_of, return_as_dictionary=True, **kwargs)
        for key, val in out.items():
            if val is None:
                continue
            rows = _rows(val, n)
            if hasattr(Individual, key):  # a property (F, G, H, ...): Individual.set uses setattr
                for ind, v in zip(inds, rows):
                    setattr(ind, key, v)
            else:
                for ind, v in zip(inds, rows):
                    if key in ind.__dict__:  # pragma: no cover - an instance attribute, as Individual.set
                        setattr(ind, key, v)
                    else:
                        ind.data[key] = v
        keys = out.keys()
        for ind in inds:
            ind.evaluated.update(keys)
        _fill_cv(inds, out.get("G"), out.get("H"))


def _violations(C, n, eps, absolute):
    """``np.maximum(0.0, C - eps)`` (of ``|C|`` for equalities) for a 2-d float array of n rows,
    else None (pymoo's lazy path then computes the violation)."""
    if not (isinstance(C, np.ndarray) and C.ndim == 2 and C.shape[0] == n and C.dtype == np.float64):
        return None
    return np.maximum(0.0, (np.abs(C) if absolute else C) - eps)


def _fill_cv(inds, G, H):
    """Cache each individual's ``CV`` as ``Individual.CV`` would compute it on first access.

    pymoo's ``calc_cv`` with the default settings is ``np.sum(np.maximum(0.0, G - 0.0))`` plus
    ``np.sum(np.maximum(0.0, |H| - 1e-4))`` (0.0 for an empty row), wrapped as
    ``np.array([np.array(ieq) + np.array(eq)])``. Here the same element-wise operations run on
    the whole batch and each row is summed by ``np.add.reduce`` along the rows, the reduction
    ``np.sum`` of one row makes (the same ufunc loop over the same contiguous row; equality with
    pymoo's own value on adversarial rows is tested in ``tests/algorithms/test_evaluator.py``).
    Individuals with other settings, or whose ``CV`` is already cached (pymoo keeps a cached
    one), are left alone.
    """
    n = len(inds)
    cieq = _violations(G, n, _DEFAULT_CONFIG["cv_ieq"]["eps"], False)
    ceq = (np.zeros((n, 0)) if H is None else _violations(H, n, _DEFAULT_CONFIG["cv_eq"]["eps"], True))
    if cieq is None or ceq is None:
        return
    ieq = np.add.reduce(cieq, axis=1) if cieq.shape[1] else np.zeros(n)
    cv = ieq + (np.add.reduce(ceq, axis=1) if ceq.shape[1] else np.zeros(n))
    ieq_cfg, eq_cfg = _DEFAULT_CONFIG["cv_ieq"], _DEFAULT_CONFIG["cv_eq"]
    for ind, v in zip(inds, cv.tolist()):  # Python floats: the same values, cheaper to wrap
        if ind.__dict__.get("_CV", 0) is not None:  # cached already (or a pymoo without the cache)
            continue
        cfg = ind.config
        if cfg.get("cache") and cfg.get("cv_ieq") == ieq_cfg and cfg.get("cv_eq") == eq_cfg:
            ind.CV = np.array([v])
