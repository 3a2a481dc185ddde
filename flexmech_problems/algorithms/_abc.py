"""Artificial Bee Colony (ABC), Karaboga & Basturk (2007), as a pymoo algorithm.

The pure update equations are the module-level functions
:func:`abc_fitness`, :func:`onlooker_probabilities`, :func:`neighbour_solutions`,
:func:`greedy_selection` and :func:`select_scouts`; :class:`ABC` only keeps the
state machine (employed phase -> onlooker phase -> scouts -> employed ...).

References
----------
.. [KB2007] D. Karaboga, B. Basturk, "A powerful and efficient algorithm for
   numerical function optimization: artificial bee colony (ABC) algorithm",
   Journal of Global Optimization 39 (2007) 459-471.
   doi:10.1007/s10898-007-9149-x
.. [KB2008] D. Karaboga, B. Basturk, "On the performance of artificial bee
   colony (ABC) algorithm", Applied Soft Computing 8 (2008) 687-697
   (``limit = SN * D``). doi:10.1016/j.asoc.2007.05.007
.. [KA2011] D. Karaboga, B. Akay, "A modified Artificial Bee Colony (ABC)
   algorithm for constrained optimization problems", Applied Soft Computing 11
   (2011) 3021-3031 (Deb's rules, onlooker probabilities of infeasible
   sources). doi:10.1016/j.asoc.2010.12.001
"""

from __future__ import annotations

import numpy as np

from ._common import SingleObjectiveMetaheuristic, feasibility_first_argsort, is_better
from ._evaluator import new_population

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

    from .._typing import FloatArray, IndexArray

__all__ = [
    "ABC",
    "abc_fitness",
    "greedy_selection",
    "neighbour_solutions",
    "onlooker_probabilities",
    "select_scouts",
]


# ---------------------------------------------------------------------------
# Pure update equations
# ---------------------------------------------------------------------------


def abc_fitness(f: npt.ArrayLike) -> FloatArray:
    """ABC fitness of objective values [KB2007]_, eq. (2).

    ``fit_i = 1 / (1 + f_i)`` if ``f_i >= 0`` and ``1 + |f_i|`` otherwise.
    """
    f = np.asarray(f, dtype=float)
    with np.errstate(invalid="ignore", over="ignore"):
        fit = np.where(f >= 0.0, 1.0 / (1.0 + np.abs(f)), 1.0 + np.abs(f))
    # a failed (NaN) evaluation gets zero fitness
    return np.where(np.isnan(f), 0.0, fit)


def onlooker_probabilities(f: npt.ArrayLike, cv: npt.ArrayLike) -> FloatArray:
    """Probability that an onlooker chooses each food source.

    Unconstrained (all ``cv == 0``): ``p_i = fit_i / sum_n fit_n``, eq. (1) of
    [KB2007]_.  With infeasible sources present, the rule of [KA2011]_ eq. (6)
    is used: ``0.5 + 0.5 * fit_i / sum(fit of feasible)`` for feasible sources
    and ``0.5 * (1 - cv_i / sum(cv of infeasible))`` for infeasible ones, so
    that feasible sources are always at least as attractive as infeasible
    ones.  The result is normalised to sum to one for roulette selection.
    """
    f = np.asarray(f, dtype=float)
    cv = np.maximum(np.asarray(cv, dtype=float), 0.0)
    fit = abc_fitness(f)
    feas = cv <= 0.0
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if feas.all():
            p = fit / fit.sum()
        else:
            p = np.empty_like(fit)
            if feas.any():
                p[feas] = 0.5 + 0.5 * fit[feas] / fit[feas].sum()
            p[~feas] = 0.5 * (1.0 - cv[~feas] / cv[~feas].sum())
        p = np.where(np.isfinite(p) & (p > 0), p, 0.0)
    s = p.sum()
    if not np.isfinite(s) or s <= 0.0:
        return np.full(len(f), 1.0 / len(f))
    return p / s


def neighbour_solutions(X: FloatArray, sources: IndexArray, rng: np.random.Generator,
                        modification_rate: float | None = None) -> FloatArray:
    """Candidate food sources ``v_ij = x_ij + phi_ij (x_ij - x_kj)``, eq. (3) of [KB2007]_.

    For every bee ``b`` exploiting source ``i = sources[b]``, one dimension
    ``j ~ U{0..D-1}``, one partner ``k ~ U{0..SN-1} \\ {i}`` and
    ``phi ~ U(-1, 1)`` are drawn; only coordinate ``j`` changes.

    With ``modification_rate = MR`` (Karaboga & Akay 2011 [KA2011]_, eq. 5)
    every coordinate ``j`` changes with probability ``MR`` (with its own
    ``phi_ij``, same partner ``k``); coordinate ``j`` above always changes, so
    at least one does.

    Parameters
    ----------
    X : numpy.ndarray, shape (SN, D)
        Current food sources.
    sources : numpy.ndarray of int, shape (m,)
        The source each of the ``m`` bees works on.
    rng : numpy.random.Generator
    modification_rate : float or None, default None
        ``None``: basic ABC (one coordinate).  Otherwise the ``MR`` of
        [KA2011]_.

    Returns
    -------
    V : numpy.ndarray, shape (m, D)
        Candidate solutions (not yet bound-repaired).
    """
    X = np.asarray(X, dtype=float)
    sources = np.asarray(sources, dtype=int)
    SN, D = X.shape
    m = len(sources)
    k = rng.integers(0, SN - 1, size=m)
    k = k + (k >= sources)  # uniform over the SN-1 other sources
    j = rng.integers(0, D, size=m)
    rows = np.arange(m)
    Xi = X[sources]
    if modification_rate is None:
        phi = rng.uniform(-1.0, 1.0, size=m)
        V = Xi.copy()
        V[rows, j] = Xi[rows, j] + phi * (Xi[rows, j] - X[k, j])
        return V
    phi = rng.uniform(-1.0, 1.0, size=(m, D))
    change = rng.random((m, D)) < modification_rate
    change[rows, j] = True
    return np.where(change, Xi + phi * (Xi - X[k]), Xi)


def greedy_selection(f_src: FloatArray, cv_src: FloatArray, f_cand: FloatArray, cv_cand: FloatArray,
                     sources: IndexArray) -> tuple[IndexArray, IndexArray, IndexArray]:
    """Greedy selection between each source and the candidates generated from it.

    Several onlookers may work on the same source within one batch; the best
    of them (Deb's rules) competes with the source.  Returns the improved
    sources, the winning candidate for each, and the number of (failed)
    trials to add to every source's counter.

    Parameters
    ----------
    f_src, cv_src : numpy.ndarray, shape (SN,)
        Objective and constraint violation of the current sources.
    f_cand, cv_cand : numpy.ndarray, shape (m,)
        Objective and constraint violation of the candidates.
    sources : numpy.ndarray of int, shape (m,)
        Source index each candidate was generated from.

    Returns
    -------
    improved_src : numpy.ndarray of int
        Sources that are replaced.
    winner : numpy.ndarray of int
        Index (into the candidates) of the replacement of each improved source.
    failed : numpy.ndarray of int, shape (SN,)
        For sources that were *not* improved, the number of candidates that
        tried them (0 elsewhere): trial counters grow by this amount, and are
        reset to 0 for improved sources, as in the sequential algorithm.
    """
    sources = np.asarray(sources, dtype=int)
    SN = len(f_src)
    if len(sources) == 0:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(SN, int)
    # sort candidates by source, then best-first by Deb's rules
    inner = feasibility_first_argsort(f_cand, cv_cand)
    order = inner[np.argsort(sources[inner], kind="stable")]
    s_sorted = sources[order]
    first = np.r_[True, s_sorted[1:] != s_sorted[:-1]]
    best = order[first]
    best_src = sources[best]
    ok = is_better(f_cand[best], cv_cand[best], f_src[best_src], cv_src[best_src])
    counts = np.bincount(sources, minlength=SN)
    failed = counts.copy()
    failed[best_src[ok]] = 0
    return best_src[ok], best[ok], failed


def select_scouts(trials: npt.ArrayLike, limit: int, max_scouts: int = 1) -> IndexArray:
    """Food sources abandoned by their employed bee (scout phase).

    A source whose trial counter reached ``limit`` is abandoned.  As in the
    basic ABC of [KB2007]_ at most ``max_scouts`` (default one, the source with
    the largest counter) are abandoned per cycle; ``max_scouts=None`` abandons
    all of them.
    """
    trials = np.asarray(trials)
    cand = np.flatnonzero(trials >= limit)
    if max_scouts is not None and len(cand) > max_scouts:
        # largest counters first, ties by index
        order = np.argsort(-trials[cand], kind="stable")
        cand = np.sort(cand[order[:max_scouts]])
    return cand


# ---------------------------------------------------------------------------
# The algorithm
# ---------------------------------------------------------------------------


class ABC(SingleObjectiveMetaheuristic):
    """Artificial Bee Colony algorithm (Karaboga & Basturk 2007).

    The colony of ``pop_size`` bees is half employed and half onlooker bees,
    so there are ``SN = pop_size // 2`` food sources (the population
    ``self.pop``, i.e. ``res.pop``).  A cycle of the paper is split into two
    pymoo generations, each one evaluation batch of ``SN`` candidates:

    * ``phase == "employed"``: every employed bee produces one neighbour
      ``v_ij = x_ij + phi (x_ij - x_kj)`` of its source (eq. 3) and greedy
      selection (Deb's rules) keeps the better one;
    * ``phase == "onlooker"``: ``SN`` onlookers choose sources by roulette on
      ``p_i = fit_i / sum fit`` (eq. 1, ``fit = 1/(1+f)`` for ``f >= 0`` and
      ``1 + |f|`` otherwise, eq. 2), produce a neighbour each, greedy
      selection; then the scout phase marks the source whose trial counter
      reached ``limit`` (at most ``max_scouts`` per cycle).

    The abandoned source is replaced by a uniformly random position, which is
    evaluated *inside the next employed batch* (in place of that source's
    neighbour) and accepted unconditionally with its counter reset; every
    generation therefore evaluates exactly ``SN`` solutions, the same number
    of evaluations per cycle as the sequential algorithm.  The phase is
    explicit state (``self.phase``), so ``ask()`` always returns one batch and
    the object can be pickled between any two generations.

    Parameters
    ----------
    pop_size : int, default 50
        Colony size ``CS`` (employed + onlooker bees).  ``SN = pop_size // 2``
        food sources; each generation evaluates ``SN`` solutions (the initial
        one too).  Use ``pop_size = 2 * n`` for ``n`` evaluations per
        generation (what :func:`~flexmech_problems.algorithms.get_algorithm`
        does).
    limit : int or None, default None
        Abandonment limit (trials without improvement before a source is
        abandoned); ``None`` means ``SN * D``, the setting recommended by
        Karaboga & Basturk ([KB2008]_).
    max_scouts : int or None, default 1
        Maximum number of sources abandoned per cycle (1 in the basic ABC).
    modification_rate : float or None, default None
        ``None`` is the basic ABC of [KB2007]_ (one coordinate per
        neighbour).  A value ``MR`` in (0, 1] changes every coordinate with
        probability ``MR`` as in Karaboga & Akay's constrained ABC
        [KA2011]_ (they use ``MR = 0.8``), which helps when the optimum lies
        on a constraint boundary that is not axis-aligned.
    sampling : pymoo Sampling, optional
        Initial food sources; uniform in the box by default (eq. 5 of
        [KB2008]_).
    bound_repair : {"clip", "reflect"}, default "clip"
        Out-of-bounds candidate coordinates are clipped to the bound, as in
        Karaboga's reference C code.
    **kwargs
        Passed to :class:`pymoo.core.algorithm.Algorithm`.

    Notes
    -----
    Constraints: greedy selection uses Deb's feasibility-first rules and the
    onlooker probabilities of infeasible sources follow Karaboga & Akay
    (2011) [KA2011]_; that paper's modification-rate operator is available
    as ``modification_rate`` (off by default).  When several onlookers pick the same source in one batch
    they all start from the same source position (the sequential algorithm
    would let later onlookers see earlier improvements); the best of them
    competes with the source; its counter is reset if it wins and increases
    by the number of onlookers otherwise.

    References
    ----------
    D. Karaboga, B. Basturk, J. Global Optim. 39 (2007) 459-471,
    doi:10.1007/s10898-007-9149-x; D. Karaboga, B. Basturk, Appl. Soft
    Comput. 8 (2008) 687-697; D. Karaboga, B. Akay, Appl. Soft Comput. 11
    (2011) 3021-3031.
    """

    default_bound_repair = "clip"

    def __init__(self, pop_size: int = 50, limit: int | None = None, max_scouts: int = 1,
                 modification_rate: float | None = None, sampling: Any = None, bound_repair: str | None = None,
                 **kwargs: Any) -> None:
        super().__init__(sampling=sampling, bound_repair=bound_repair, **kwargs)
        if pop_size < 4:
            raise ValueError("ABC needs pop_size >= 4 (at least two food sources)")
        self.pop_size = int(pop_size)
        self.n_sources = self.pop_size // 2
        self.limit = limit
        self.max_scouts = max_scouts
        if modification_rate is not None and not 0.0 < modification_rate <= 1.0:
            raise ValueError("modification_rate must be None or in (0, 1]")
        self.modification_rate = modification_rate
        self.phase = None
        self.trials = None
        self._sources = None
        self._scouts = np.zeros(0, dtype=int)

    @property
    def evals_per_generation(self) -> int:
        """Solutions evaluated in every generation (``SN = pop_size // 2``)."""
        return self.n_sources

    def _setup(self, problem, **kwargs):
        super()._setup(problem, **kwargs)
        self.limit_ = int(self.limit) if self.limit is not None else self.n_sources * problem.n_var

    def _initialize_infill(self):
        return self._sample(self.n_sources)

    def _initialize_advance(self, infills=None, **kwargs):
        self._cache_pop()
        self.n_sources = len(self.pop)
        self.trials = np.zeros(self.n_sources, dtype=int)
        self._scouts = np.zeros(0, dtype=int)
        self.phase = "employed"

    def _infill(self):
        X = self._X
        rng = self.random_state
        if self.phase == "employed":
            sources = np.arange(self.n_sources)
        elif self.phase == "onlooker":
            p = onlooker_probabilities(self._F, self._CV)
            sources = rng.choice(self.n_sources, size=self.n_sources, p=p)
        else:  # pragma: no cover - defensive
            raise RuntimeError(f"unknown ABC phase {self.phase!r}")
        V = neighbour_solutions(X, sources, rng, self.modification_rate)
        if self.phase == "employed" and len(self._scouts) > 0:
            V[self._scouts] = self._random_uniform(len(self._scouts))
        self._sources = sources
        return new_population(self._repair(V))

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, "ABC uses ask-and-tell: 'infills' must be provided"
        sources = self._sources
        arrays = self._arrays(infills)
        _, f_new, cv_new = arrays

        cand = np.arange(len(infills))
        if self.phase == "employed" and len(self._scouts) > 0:
            # scouts: the random source replaces the abandoned one unconditionally
            self._replace(self._scouts, infills, self._scouts, arrays)
            self.trials[self._scouts] = 0
            keep = np.ones(len(infills), dtype=bool)
            keep[self._scouts] = False
            cand = cand[keep]

        improved, winner, failed = greedy_selection(
            self._F, self._CV, f_new[cand], cv_new[cand], sources[cand]
        )
        if self.phase == "employed" and len(self._scouts) > 0:
            failed[self._scouts] = 0
        self.trials += failed
        self.trials[improved] = 0
        self._replace(improved, infills, cand[winner], arrays)

        if self.phase == "employed":
            self._scouts = np.zeros(0, dtype=int)
            self.phase = "onlooker"
        else:
            self._scouts = select_scouts(self.trials, self.limit_, self.max_scouts)
            self.phase = "employed"
        self._sources = None
