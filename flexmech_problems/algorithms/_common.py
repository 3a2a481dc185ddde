"""Shared helpers for the single-objective metaheuristics in this package.

The helpers in this module are *pure* numpy functions (no pymoo state), plus a
thin :class:`SingleObjectiveMetaheuristic` base class that wires them into
:class:`pymoo.core.algorithm.Algorithm`.

Constraint handling
-------------------
All four algorithms (ICA, ABC, ACO_R, SA) handle constraints with the
*feasibility-first* rules of Deb (2000), the same semantics as pymoo's
:class:`pymoo.core.replacement.ImprovementReplacement` and
:class:`pymoo.algorithms.soo.nonconvex.ga.FitnessSurvival`:

1. a feasible solution beats an infeasible one,
2. two infeasible solutions are compared by their constraint violation (CV),
3. two feasible solutions are compared by their objective value (F).

``CV`` is pymoo's aggregated constraint violation (``pop.get("CV")``), which is
``0`` for feasible solutions and positive otherwise; no penalty coefficient is
involved anywhere.  When an algorithm needs a *scalar* cost (ICA's empire
power, for instance) the parameter-less fitness of Deb (2000) is used, which
preserves the three rules above exactly (every infeasible solution is worse
than every feasible one).

References
----------
.. [Deb2000] K. Deb, "An efficient constraint handling method for genetic
   algorithms", Computer Methods in Applied Mechanics and Engineering 186
   (2000) 311-338. doi:10.1016/S0045-7825(99)00389-8
"""

from __future__ import annotations

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.initialization import Initialization
from pymoo.core.population import Population
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.util.display.single import SingleObjectiveOutput

from ._evaluator import BulkEvaluator, get_array

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

    from .._typing import BoolArray, FloatArray, IndexArray

__all__ = [
    "BOUND_REPAIRS",
    "SingleObjectiveMetaheuristic",
    "feasibility_first_argsort",
    "flat_cv",
    "flat_f",
    "is_better",
    "parameterless_cost",
    "repair_bounds",
]

#: the bound-repair methods accepted by :func:`repair_bounds`
BOUND_REPAIRS = ("clip", "reflect")


# ---------------------------------------------------------------------------
# Feasibility-first comparison (Deb's rules)
# ---------------------------------------------------------------------------


def flat_cv(CV: FloatArray) -> FloatArray:
    """Return pymoo's ``CV`` column as a 1-d float array, clipped at ``0``.

    A NaN violation (failed evaluation) becomes ``+inf``: worst possible.
    """
    cv = np.asarray(CV, dtype=float).reshape(len(CV), -1)[:, 0] if len(CV) else np.zeros(0)
    return np.where(np.isnan(cv), np.inf, np.maximum(cv, 0.0))


def flat_f(F: FloatArray) -> FloatArray:
    """Return a single-objective ``F`` column as a 1-d float array.

    A NaN objective (failed evaluation, e.g. a simulation that did not
    converge) becomes ``+inf``, so it loses every comparison.
    """
    f = np.asarray(F, dtype=float).reshape(len(F), -1)[:, 0] if len(F) else np.zeros(0)
    return np.where(np.isnan(f), np.inf, f)


def is_better(f_new: npt.ArrayLike, cv_new: npt.ArrayLike, f_old: npt.ArrayLike,
              cv_old: npt.ArrayLike) -> BoolArray:
    """Element-wise Deb comparison: is ``new`` strictly better than ``old``?

    Parameters
    ----------
    f_new, cv_new, f_old, cv_old : array_like, shape (n,)
        Objective values and (non-negative) constraint violations.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        ``True`` where ``new`` wins under the feasibility-first rules: feasible
        beats infeasible; two infeasible compare by CV; two feasible by F.
        Ties are *not* improvements (as in ``ImprovementReplacement``).
    """
    f_new, cv_new = np.asarray(f_new, float), np.asarray(cv_new, float)
    f_old, cv_old = np.asarray(f_old, float), np.asarray(cv_old, float)
    new_feas, old_feas = cv_new <= 0.0, cv_old <= 0.0
    both_feas = new_feas & old_feas
    both_infeas = ~new_feas & ~old_feas
    return (
        (both_feas & (f_new < f_old))
        | (new_feas & ~old_feas)
        | (both_infeas & (cv_new < cv_old))
    )


def feasibility_first_argsort(f: npt.ArrayLike, cv: npt.ArrayLike) -> IndexArray:
    """Indices that sort solutions best-first under Deb's rules.

    Feasible solutions (``cv == 0``) come first, ordered by ``f``; infeasible
    ones follow, ordered by ``cv`` (ties broken by ``f``).  The sort is stable,
    so equal solutions keep their input order.
    """
    f, cv = np.asarray(f, float), np.maximum(np.asarray(cv, float), 0.0)
    return np.lexsort((f, cv))


def parameterless_cost(f: npt.ArrayLike, cv: npt.ArrayLike) -> FloatArray:
    """Deb's (2000) parameter-less fitness, a scalar cost respecting Deb's rules.

    ``cost = f`` for feasible solutions and ``cost = f_worst_feasible + cv`` for
    infeasible ones, where ``f_worst_feasible`` is the largest objective among
    the feasible solutions of the set (``0`` when none is feasible).  Hence every
    infeasible solution costs more than every feasible one, and infeasible
    solutions are ordered by CV, with no penalty coefficient.
    """
    f, cv = np.asarray(f, float), np.maximum(np.asarray(cv, float), 0.0)
    feas = cv <= 0.0
    if feas.all():
        return f.copy()
    f_worst = f[feas].max() if feas.any() else 0.0
    with np.errstate(invalid="ignore"):
        return np.where(feas, f, f_worst + cv)


# ---------------------------------------------------------------------------
# Bounds
# ---------------------------------------------------------------------------


def repair_bounds(X: npt.ArrayLike, xl: npt.ArrayLike, xu: npt.ArrayLike, method: str = "clip") -> FloatArray:
    """Bring every row of ``X`` back into the box ``[xl, xu]``.

    Parameters
    ----------
    X : numpy.ndarray, shape (n, n_var)
    xl, xu : numpy.ndarray, shape (n_var,)
    method : {"clip", "reflect"}
        ``"clip"`` sets out-of-bounds coordinates to the violated bound (what
        the reference implementations of ICA, ABC and ACO_R do).
        ``"reflect"`` mirrors the overshoot back into the box (periodically, so
        arbitrarily large overshoots also land inside); it avoids piling
        probability mass on the bounds, which suits random-walk methods (SA).

    Returns
    -------
    numpy.ndarray
        A new array with ``xl <= X <= xu``.
    """
    X = np.asarray(X, dtype=float)
    xl = np.asarray(xl, dtype=float)
    xu = np.asarray(xu, dtype=float)
    if method == "clip":
        return np.clip(X, xl, xu)
    if method == "reflect":
        width = xu - xl
        safe = np.where(width > 0, width, 1.0)
        y = np.mod(X - xl, 2.0 * safe)
        y = np.where(y > safe, 2.0 * safe - y, y)
        out = xl + np.where(width > 0, y, 0.0)
        # guard against round-off at the upper bound
        return np.clip(out, xl, xu)
    raise ValueError(f"unknown bound repair {method!r}; use one of {BOUND_REPAIRS}")


# ---------------------------------------------------------------------------
# Base class
# ---------------------------------------------------------------------------


class SingleObjectiveMetaheuristic(Algorithm):
    """Common plumbing for the ICA, ABC, ACO_R and SA implementations.

    * random numbers come from ``self.random_state`` (the
      :class:`numpy.random.Generator` that pymoo 0.6.2 creates in
      :meth:`~pymoo.core.algorithm.Algorithm.setup` from ``seed``), exactly as
      pymoo's own GA/DE/PSO do;
    * the initial population is drawn with a pymoo ``Sampling`` (uniform
      :class:`~pymoo.operators.sampling.rnd.FloatRandomSampling` by default);
    * ``self.opt`` is *elitist*: the best solution ever evaluated (Deb's rules)
      is kept even if the algorithm's working population later loses it (SA
      chains, ICA colonies, ABC scouts), so ``res.X``/``res.F``/``res.CV`` are
      the best solution found;
    * pymoo's :class:`~pymoo.util.display.single.SingleObjectiveOutput` is the
      default ``verbose=True`` display;
    * a failed evaluation (NaN objective or constraint) counts as ``+inf``,
      so it loses every comparison and never becomes the optimum;
    * the population's ``X``, ``F`` and ``CV`` are mirrored in numpy arrays
      (``self._X``, ``self._F``, ``self._CV``, kept in step with ``self.pop``)
      so that the update equations never loop over individuals; the
      individuals themselves are always the evaluated ``Individual`` objects
      returned by the evaluator, so every attribute the problem wrote
      (``out["E"]`` ...) travels with them.

    Subclasses implement pymoo's ``_initialize_infill``, ``_initialize_advance``,
    ``_infill`` and ``_advance`` and keep their pure update equations in
    module-level functions.
    """

    #: default bound repair of the subclass, see :func:`repair_bounds`
    default_bound_repair = "clip"

    def __init__(self, sampling: Any = None, bound_repair: str | None = None, output: Any = None,
                 **kwargs: Any) -> None:
        if output is None:
            output = SingleObjectiveOutput()
        # pymoo's Evaluator stores the same values, one individual and key at a time
        kwargs.setdefault("evaluator", BulkEvaluator())
        super().__init__(output=output, **kwargs)
        if sampling is None:
            sampling = FloatRandomSampling()
        self.initialization = Initialization(sampling)
        if bound_repair is None:
            bound_repair = self.default_bound_repair
        if bound_repair not in BOUND_REPAIRS:
            raise ValueError(
                f"unknown bound_repair {bound_repair!r}; use one of {BOUND_REPAIRS}"
            )
        self.bound_repair = bound_repair

    # -- pymoo hooks -------------------------------------------------------

    def _setup(self, problem, **kwargs):
        if problem.n_obj != 1:
            raise ValueError(
                f"{type(self).__name__} is single-objective; the problem has "
                f"n_obj={problem.n_obj} (use NSGA2/NSGA3/MOEAD instead)"
            )
        xl, xu = problem.bounds()
        if (
            xl is None
            or xu is None
            or not np.all(np.isfinite(xl))
            or not np.all(np.isfinite(xu))
        ):
            raise ValueError(f"{type(self).__name__} needs finite bounds xl, xu")
        self.xl = np.asarray(xl, dtype=float)
        self.xu = np.asarray(xu, dtype=float)

    def _sample(self, n):
        """Initial population of ``n`` solutions from the sampling operator."""
        return self.initialization.do(
            self.problem, n, algorithm=self, random_state=self.random_state
        )

    def _random_uniform(self, n):
        """``n`` points drawn uniformly in the box (scouts, revolutions)."""
        u = self.random_state.random((n, self.problem.n_var))
        return self.xl + u * (self.xu - self.xl)

    def _repair(self, X):
        return repair_bounds(X, self.xl, self.xu, self.bound_repair)

    def _set_optimum(self):
        # elitist: best of (previous optimum, current population), Deb's rules;
        # equivalent to filter_optimum(merge(opt, pop), least_infeasible=True)
        if self._F is None or len(self._F) != len(self.pop):  # pop set from outside
            self._cache_pop()
        if len(self.pop) == 0:
            return
        b = int(feasibility_first_argsort(self._F, self._CV)[0])
        if self.opt is None or len(self.opt) == 0 or is_better(
            self._F[b:b + 1], self._CV[b:b + 1], self._opt_fcv[0:1], self._opt_fcv[1:2]
        )[0]:
            self.opt = Population.create(self.pop[b])
            self._opt_fcv = np.array([self._F[b], self._CV[b]])

    # -- numpy mirror of the population -------------------------------------

    _X = None
    _F = None
    _CV = None
    _opt_fcv = None

    def _cache_pop(self):
        """(Re)build the numpy mirror of ``self.pop``."""
        X, F, CV = (get_array(self.pop, k) for k in ("X", "F", "CV"))
        self._X = np.array(X, dtype=float).reshape(len(self.pop), -1)
        self._F, self._CV = flat_f(F), flat_cv(CV)

    @staticmethod
    def _arrays(pop):
        """``(X, f, cv)`` numpy arrays of an evaluated population (``pop.get``'s arrays, read
        without its per-key lookups)."""
        X, F, CV = (get_array(pop, k) for k in ("X", "F", "CV"))
        return np.array(X, dtype=float).reshape(len(pop), -1), flat_f(F), flat_cv(CV)

    def _replace(self, rows, infills, cand, arrays):
        """``self.pop[rows] = infills[cand]``, keeping the numpy mirror in step."""
        if len(rows) == 0:
            return
        X, f, cv = arrays
        self.pop[rows] = infills[cand]
        self._X[rows] = X[cand]
        self._F[rows] = f[cand]
        self._CV[rows] = cv[cand]

    def _select(self, pop, idx, arrays):
        """Make ``pop[idx]`` the population, with its mirror from ``arrays``."""
        X, f, cv = arrays
        self.pop = pop[idx]
        self._X, self._F, self._CV = X[idx], f[idx], cv[idx]
