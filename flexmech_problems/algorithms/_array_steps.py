"""pymoo 0.6.2's GA, DE and PSO steps on numpy arrays: the same numbers, the same random draws.

pymoo's operators do their arithmetic on arrays already (``cross_sbx``, ``mut_pm``,
``de_differential``, ``pso_equation``); what costs is the bookkeeping around them:
``Population.get``/``set`` and ``Individual.get``/``set`` per individual and key, a Python loop
over tournaments (``comp_by_cv_and_fitness``), ``Individual`` objects built and read back between
crossover and mutation. The functions here are those wrappers written on arrays: each calls
pymoo's own array functions with the same arguments, draws from the algorithm's
``random_state`` in the same order with the same calls, and returns what pymoo's wrapper puts
into its individuals. The array algorithms (``_array_ga``, ``_array_de``, ``_array_pso``) use
them; their runs are bit-identical to pymoo's (``tests/algorithms/test_array_algorithms.py``).

Values are pymoo's raw ones: ``f`` is ``F[:, 0]`` and ``cv`` is ``CV[:, 0]`` as the individuals
hold them (NaN kept: pymoo's comparisons treat a NaN as neither smaller nor larger, and so do
these).
"""

from __future__ import annotations

import math

import numpy as np
from pymoo.core.individual import Individual
from pymoo.core.population import Population
from pymoo.core.variable import get
from pymoo.util.misc import cdist, random_permutations, where_is_what

from ._evaluator import get_array

__all__ = ["cv_eps", "crossover_arrays", "duplicate_rows", "eliminate_duplicates", "fitness_order",
           "groups", "improved", "infill_population", "mutation_arrays", "optimum_index", "population_arrays",
           "set_rank", "tournament_by_cv_and_fitness"]


def cv_eps() -> float:
    """The violation up to which pymoo's ``Individual.FEAS`` counts a design feasible (0.0)."""
    return float(Individual.default_config().get("cv_eps", 0.0))


def population_arrays(pop: Population) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(X, F, cv)`` of an evaluated population: ``pop.get("X")``, ``pop.get("F")`` (2-d) and
    ``pop.get("CV")[:, 0]``, the same values, read without ``Individual.get``'s lookups."""
    n = len(pop)
    X = get_array(pop, "X").reshape(n, -1)
    F = get_array(pop, "F").reshape(n, -1)
    cv = get_array(pop, "CV").reshape(n, -1)[:, 0]
    return X, F, cv


def infill_population(X: np.ndarray, n_iter: int, **data: np.ndarray) -> Population:
    """The individuals ``Algorithm.infill`` returns for designs ``X``: ``Population.new(X=X)``
    (each ``X`` a copy of its row) with ``n_gen`` and ``n_iter`` set, and the per-row ``data``
    (e.g. ``V``, ``index``) stored as ``Population.set`` stores them."""
    inds = []
    for i, row in enumerate(X):
        ind = Individual()
        ind.X = row.copy()
        for key, values in data.items():
            v = values[i]
            ind.data[key] = v.copy() if isinstance(v, np.ndarray) else v
        ind.data["n_gen"] = n_iter
        ind.data["n_iter"] = n_iter
        inds.append(ind)
    return Population.__new__(Population, inds)


def groups(*columns: np.ndarray) -> dict:
    """pymoo's ``where_is_what(zip(*columns))`` (``where_is_what(columns[0])`` for one column):
    each distinct value (tuple) mapped to the list of its positions, in order of first
    appearance; a Python loop over the rows only when the columns are not constant (with fixed
    parameters they always are)."""
    n = len(columns[0])
    if n and all(np.all(c == c[0]) for c in columns):
        key = columns[0][0] if len(columns) == 1 else tuple(c[0] for c in columns)
        return {key: list(range(n))}
    return where_is_what(columns[0] if len(columns) == 1 else zip(*columns))


def set_rank(inds, rank: np.ndarray) -> None:
    """``pop.set("rank", rank)``: each individual's ``data["rank"]`` (a numpy integer)."""
    for ind, r in zip(inds, rank):
        ind.data["rank"] = r


def fitness_order(f: np.ndarray, cv: np.ndarray) -> np.ndarray:
    """``S`` of pymoo's ``FitnessSurvival``: ``np.lexsort([F[:, 0], cv])`` (by violation, then
    objective); the ranks it stores are ``np.argsort(S)``."""
    return np.lexsort([f, cv])


def optimum_index(f: np.ndarray, cv: np.ndarray, eps: float) -> int:
    """The individual ``filter_optimum(pop, least_infeasible=True)`` returns for one objective:
    the first smallest ``f`` among the feasible (``cv <= eps``), else the first smallest ``cv``."""
    feas = cv <= eps
    if feas.any():
        idx = np.flatnonzero(feas)
        return int(idx[np.argmin(f[idx])])
    return int(np.argmin(cv))


def tournament_by_cv_and_fitness(f: np.ndarray, cv: np.ndarray, n_select: int, n_parents: int,
                                 pressure: int, random_state: np.random.Generator) -> np.ndarray:
    """``TournamentSelection(func_comp=comp_by_cv_and_fitness)._do``: parent indices
    ``(n_select, n_parents)``.

    The permutations are pymoo's ``random_permutations``; each tournament ``(a, b)`` compares the
    violations when either is infeasible (``cv > 0``), else the objectives, the smaller winning;
    a tie (neither smaller, NaN included) is decided by ``random_state.choice([a, b])``, called
    for the tied tournaments in their order, as pymoo's loop calls it.
    """
    n = len(f)
    n_random = n_select * n_parents * pressure
    n_perms = math.ceil(n_random / n)
    P = random_permutations(n_perms, n, random_state=random_state)[:n_random]
    P = np.reshape(P, (n_select * n_parents, pressure))
    a, b = P[:, 0], P[:, 1]
    infeasible = (cv[a] > 0.0) | (cv[b] > 0.0)
    va = np.where(infeasible, cv[a], f[a])
    vb = np.where(infeasible, cv[b], f[b])
    smaller, larger = va < vb, va > vb
    S = np.where(smaller, a, b)
    for i in np.flatnonzero(~smaller & ~larger):
        S[i] = random_state.choice([a[i], b[i]])
    return np.reshape(S.astype(int), (n_select, n_parents))


def crossover_arrays(crossover, problem, X: np.ndarray, parents: np.ndarray,
                     random_state: np.random.Generator) -> np.ndarray:
    """``Crossover.do(problem, pop[parents])`` as the offspring's ``X`` (rows in pymoo's order:
    the first child of every mating, then the second)."""
    n_parents, n_offsprings = crossover.n_parents, crossover.n_offsprings
    Xs = np.swapaxes(X[parents], 0, 1)  # (n_parents, n_matings, n_var), as pymoo stacks them
    n_matings, n_var = Xs.shape[1], Xs.shape[2]
    Xp = np.empty(shape=(n_offsprings, n_matings, n_var), dtype=Xs.dtype)
    prob = get(crossover.prob, size=n_matings)
    cross = random_state.random(n_matings) < prob
    if np.any(cross):
        Q = crossover._do(problem, Xs, random_state=random_state)
        assert Q.shape == (n_offsprings, n_matings, problem.n_var), "Shape is incorrect of crossover impl."
        Xp[:, cross] = Q[:, cross]
    for k in np.flatnonzero(~cross):
        if n_offsprings < n_parents:
            s = random_state.choice(np.arange(n_parents), size=n_offsprings, replace=False)
        elif n_offsprings == n_parents:
            s = np.arange(n_parents)
        else:
            s = []
            while len(s) < n_offsprings:
                s.extend(random_state.permutation(n_parents))
            s = s[:n_offsprings]
        Xp[:, k] = np.copy(Xs[s, k])
    return Xp.reshape(-1, Xs.shape[-1])


def mutation_arrays(mutation, problem, X: np.ndarray, random_state: np.random.Generator) -> np.ndarray:
    """``Mutation.do(problem, Population.new(X=X))`` as the mutated ``X`` (a new array): the
    operator's ``_do`` on all rows, then each row kept mutated with probability ``prob``."""
    n = len(X)
    Xm = mutation._do(problem, X, random_state=random_state)
    prob = get(mutation.prob, size=n)
    mut = random_state.random(size=n) <= prob
    out = np.array(X, copy=True)
    out[mut] = Xm[mut]
    return out


_TRIU: dict[int, np.ndarray] = {}


def _upper_triangle(n: int) -> np.ndarray:
    """Boolean mask of the entries ``np.triu_indices(n)`` names (diagonal included), cached."""
    mask = _TRIU.get(n)
    if mask is None:
        mask = np.zeros((n, n), dtype=bool)
        mask[np.triu_indices(n)] = True
        mask.setflags(write=False)
        if len(_TRIU) < 64:
            _TRIU[n] = mask
    return mask


def duplicate_rows(X: np.ndarray, other: np.ndarray | None, epsilon: float) -> np.ndarray:
    """``DefaultDuplicateElimination._do``: rows of ``X`` within ``epsilon`` (Euclidean) of an
    earlier row of ``X`` (``other`` None) or of any row of ``other``; NaN distances never match."""
    if other is None:
        D = cdist(X, X)
        D[_upper_triangle(len(X))] = np.inf  # np.triu_indices(len(X)) as a cached mask
    else:
        D = cdist(X, other)
    D[np.isnan(D)] = np.inf
    return np.any(D <= epsilon, axis=1)


def eliminate_duplicates(X: np.ndarray, others, epsilon: float) -> np.ndarray:
    """Indices of the rows ``DefaultDuplicateElimination(epsilon).do(pop, *others)`` keeps:
    duplicates within ``X`` removed, then those of each non-empty array of ``others``."""
    keep = np.arange(len(X))
    if len(X) == 0:
        return keep
    keep = keep[~duplicate_rows(X, None, epsilon)]
    for other in others:
        if len(other) > 0:
            if len(keep) == 0:
                break
            keep = keep[~duplicate_rows(X[keep], other, epsilon)]
    return keep


def improved(problem, F_old: np.ndarray, cv_old: np.ndarray, X_old: np.ndarray, F_new: np.ndarray,
             cv_new: np.ndarray, X_new: np.ndarray, eps: float) -> np.ndarray:
    """``ImprovementReplacement()._do(problem, old, new)``: where the new individual replaces the
    old one (Deb's rules, ties no improvement), except new ones that duplicate another new one
    or any old one exactly (distance 0)."""
    ret = np.full((len(F_old), 1), False)
    old_feas, new_feas = (cv_old <= eps)[:, None], (cv_new <= eps)[:, None]
    if problem.has_constraints() > 0:
        ret[(~old_feas & ~new_feas) & (cv_new[:, None] < cv_old[:, None])] = True
        ret[~old_feas & new_feas] = True
        ret[(old_feas & new_feas) & (F_new < F_old)] = True
    else:
        ret[F_new < F_old] = True
    is_duplicate = np.ones(len(X_new), dtype=bool)
    is_duplicate[eliminate_duplicates(X_new, [X_old], 0.0)] = False
    ret[is_duplicate] = False
    return ret[:, 0]
