"""Ant Colony Optimization for continuous domains (ACO_R), Socha & Dorigo (2008).

Pure update equations: :func:`acor_weights`, :func:`acor_sigma`,
:func:`sample_ants` and :func:`update_archive`; :class:`ACOR` holds the
solution archive.

References
----------
.. [SD2008] K. Socha, M. Dorigo, "Ant colony optimization for continuous
   domains", European Journal of Operational Research 185 (2008) 1155-1173.
   doi:10.1016/j.ejor.2006.06.046
"""

from __future__ import annotations

import numpy as np
from pymoo.core.population import Population

from ._common import SingleObjectiveMetaheuristic, feasibility_first_argsort
from ._evaluator import new_population

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

    from .._typing import FloatArray, IndexArray

__all__ = ["ACOR", "acor_sigma", "acor_weights", "sample_ants", "update_archive"]


# ---------------------------------------------------------------------------
# Pure update equations
# ---------------------------------------------------------------------------


def acor_weights(k: int, q: float) -> FloatArray:
    """Rank-based kernel weights, eq. (7) of [SD2008]_.

    ``w_l = exp(-(l - 1)^2 / (2 q^2 k^2)) / (q k sqrt(2 pi))`` for ranks
    ``l = 1..k`` (rank 1 is the best solution of the archive).
    """
    l = np.arange(1, k + 1, dtype=float)
    qk = q * k
    return np.exp(-((l - 1.0) ** 2) / (2.0 * qk**2)) / (qk * np.sqrt(2.0 * np.pi))


def acor_sigma(S: FloatArray, xi: float) -> FloatArray:
    """Standard deviations of all Gaussian kernels, eq. (9) of [SD2008]_.

    ``sigma_l^i = xi * sum_e |s_e^i - s_l^i| / (k - 1)`` for every archive
    member ``l`` and dimension ``i``.

    Parameters
    ----------
    S : numpy.ndarray, shape (k, D)
        Solution archive.
    xi : float
        Pheromone evaporation-like speed of convergence parameter.

    Returns
    -------
    numpy.ndarray, shape (k, D)
    """
    S = np.asarray(S, dtype=float)
    k = len(S)
    return xi * np.abs(S[None, :, :] - S[:, None, :]).sum(axis=1) / (k - 1)


def sample_ants(S: FloatArray, weights: FloatArray, xi: float, n_ants: int,
                rng: np.random.Generator) -> FloatArray:
    """Construct ``n_ants`` solutions from the Gaussian-kernel PDF, Sect. 3.3 of [SD2008]_.

    Each ant chooses one kernel ``l`` with probability ``p_l = w_l / sum_r w_r``
    (eq. 8) and uses it for *all* dimensions ("in practice ... the choice of
    the l-th Gaussian function is done only once per ant"), then samples
    ``x^i ~ N(s_l^i, sigma_l^i)`` for every dimension ``i``.

    Parameters
    ----------
    S : numpy.ndarray, shape (k, D)
        Archive sorted best-first.
    weights : numpy.ndarray, shape (k,)
        Output of :func:`acor_weights`.
    xi : float
    n_ants : int
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray, shape (n_ants, D)
    """
    S = np.asarray(S, dtype=float)
    k, D = S.shape
    p = weights / weights.sum()
    chosen = rng.choice(k, size=n_ants, p=p)
    # only the chosen kernels need a sigma
    sigma = xi * np.abs(S[None, :, :] - S[chosen][:, None, :]).sum(axis=1) / (k - 1)
    return S[chosen] + sigma * rng.standard_normal((n_ants, D))


def update_archive(f: npt.ArrayLike, cv: npt.ArrayLike, k: int) -> IndexArray:
    """Indices of the ``k`` best of archive + new ants (Deb's rules), best-first."""
    return feasibility_first_argsort(f, cv)[:k]


# ---------------------------------------------------------------------------
# The algorithm
# ---------------------------------------------------------------------------


class ACOR(SingleObjectiveMetaheuristic):
    """ACO_R: ant colony optimization for continuous domains (Socha & Dorigo 2008).

    The pheromone model is a solution archive of ``archive_size`` (``k``)
    solutions sorted best-first (``self.pop``, i.e. ``res.pop``).  Every
    generation ``n_ants`` (``m``) ants each pick one Gaussian kernel by rank
    weight ``w_l = exp(-(l-1)^2 / (2 q^2 k^2)) / (q k sqrt(2 pi))`` and sample
    ``N(s_l, sigma_l)`` with ``sigma_l^i = xi * sum_e |s_e^i - s_l^i| / (k-1)``;
    the ``m`` new solutions are evaluated as one batch, added to the archive
    and the worst ``m`` are removed (the archive keeps the ``k`` best).

    Evaluations: ``k`` in the first generation (random archive), ``m`` in every
    later one.

    Parameters
    ----------
    archive_size : int, default 50
        ``k``; 50 in all experiments of [SD2008]_.
    n_ants : int, default 2
        ``m``, ants (new solutions, i.e. evaluations) per generation; 2 in
        [SD2008]_ (Table 3).  Raise it to get bigger batches per generation
        (:func:`~flexmech_problems.algorithms.get_algorithm` sets it to
        ``pop_size``).
    q : float, default 1e-4
        Locality of the search; the paper's value for the benchmark functions
        (Table 3).  With ``q k = 5e-3`` the weight of rank 2 is
        ``exp(-2e4)`` relative to rank 1, i.e. the ants effectively always
        sample around the best solution (strongly elitist, as intended in
        the paper); ``q = 0.1`` or so gives a more global search.
    xi : float, default 0.85
        Speed of convergence (pheromone-evaporation analogue), 0.85 in the
        paper.
    sampling : pymoo Sampling, optional
        Initial archive; uniform in the box by default.
    bound_repair : {"clip", "reflect"}, default "clip"
        Sampled coordinates outside the box are clipped (the paper does not
        discuss bounds; clipping is what common implementations do).
    **kwargs
        Passed to :class:`pymoo.core.algorithm.Algorithm`.

    Notes
    -----
    Constraints: the archive is ranked with Deb's feasibility-first rules
    (feasible by F, then infeasible by CV), so "rank" in the weight formula
    is that rank.  The optional rotation of the coordinate system used in
    [SD2008]_ for variable correlation handling is not implemented (all
    dimensions are sampled independently, as in the paper's basic
    description and in mealpy's ``OriginalACOR``).
    """

    default_bound_repair = "clip"

    def __init__(self, archive_size: int = 50, n_ants: int = 2, q: float = 1e-4, xi: float = 0.85,
                 sampling: Any = None, bound_repair: str | None = None, **kwargs: Any) -> None:
        super().__init__(sampling=sampling, bound_repair=bound_repair, **kwargs)
        if archive_size < 2:
            raise ValueError("ACOR needs archive_size >= 2")
        if n_ants < 1:
            raise ValueError("ACOR needs n_ants >= 1")
        self.archive_size = int(archive_size)
        self.n_ants = int(n_ants)
        self.q = float(q)
        self.xi = float(xi)
        self.weights = None

    @property
    def pop_size(self) -> int:
        """Archive size ``k`` (pymoo's notion of the population)."""
        return self.archive_size

    @property
    def evals_per_generation(self) -> int:
        """Solutions evaluated per generation after the first (``n_ants``)."""
        return self.n_ants

    def _initialize_infill(self):
        return self._sample(self.archive_size)

    def _initialize_advance(self, infills=None, **kwargs):
        arrays = self._arrays(self.pop)
        self._select(self.pop, update_archive(arrays[1], arrays[2], len(self.pop)), arrays)
        self.weights = acor_weights(len(self.pop), self.q)

    def _infill(self):
        X = sample_ants(self._X, self.weights, self.xi, self.n_ants, self.random_state)
        return new_population(self._repair(X))

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, "ACOR uses ask-and-tell: 'infills' must be provided"
        X, f, cv = self._arrays(infills)
        merged = Population.merge(self.pop, infills)
        arrays = (np.vstack([self._X, X]), np.r_[self._F, f], np.r_[self._CV, cv])
        self._select(merged, update_archive(arrays[1], arrays[2], len(self.pop)), arrays)
