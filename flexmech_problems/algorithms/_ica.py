"""Imperialist Competitive Algorithm (ICA), Atashpaz-Gargari & Lucas (2007).

Pure update equations: :func:`normalized_power`, :func:`allocate_colonies`,
:func:`assimilate`, :func:`revolve`, :func:`empire_total_cost` and
:func:`imperialistic_competition`; :class:`ICA` does the per-empire
bookkeeping (which loops over empires -- a handful -- never over colonies).

References
----------
.. [AGL2007] E. Atashpaz-Gargari, C. Lucas, "Imperialist competitive
   algorithm: an algorithm for optimization inspired by imperialistic
   competition", 2007 IEEE Congress on Evolutionary Computation (CEC 2007),
   pp. 4661-4667. doi:10.1109/CEC.2007.4425083
.. [AGHRL2008] E. Atashpaz-Gargari, F. Hashemzadeh, R. Rajabioun, C. Lucas,
   "Colonial competitive algorithm: a novel approach for PID controller
   design in MIMO distillation column process", International Journal of
   Intelligent Computing and Cybernetics 1 (2008) 337-355 (revolution).
   doi:10.1108/17563780810893446
.. [ICAM] E. Atashpaz-Gargari, ICA MATLAB reference implementation (2008):
   ``NumOfCountries = 200``, ``NumOfInitialImperialists = 8``,
   ``RevolutionRate = 0.3``, ``DampRatio = 0.99``,
   ``AssimilationCoefficient = 2``, ``AssimilationAngleCoefficient = 0.5``,
   ``Zeta = 0.02``; revolution relocates ``round(RevolutionRate * N.C.)``
   random colonies of each empire to random positions; positions are
   clipped to the bounds.
"""

from __future__ import annotations

import numpy as np

from ._common import (
    SingleObjectiveMetaheuristic,
    feasibility_first_argsort,
    is_better,
    parameterless_cost,
)
from ._evaluator import new_population

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

    from .._typing import BoolArray, FloatArray, IndexArray

__all__ = [
    "ICA",
    "allocate_colonies",
    "assimilate",
    "empire_total_cost",
    "imperialistic_competition",
    "normalized_power",
    "revolve",
]


# ---------------------------------------------------------------------------
# Pure update equations
# ---------------------------------------------------------------------------


def normalized_power(cost: npt.ArrayLike) -> FloatArray:
    """Normalised power of imperialists / empires, eqs. (1)-(2) and (6)-(7) of [AGL2007]_.

    ``C_n = c_n - max_i c_i`` and ``p_n = |C_n / sum_i C_i|``.  If all costs
    are equal the power is uniform.  Non-finite costs (failed evaluations)
    are treated as the largest finite cost, i.e. zero power.
    """
    cost = np.asarray(cost, dtype=float)
    finite = np.isfinite(cost)
    if not finite.all():
        cost = np.where(finite, cost, cost[finite].max() if finite.any() else 0.0)
    C = cost - cost.max()
    s = C.sum()
    if s == 0.0 or not np.isfinite(s):
        return np.full(len(cost), 1.0 / len(cost))
    return np.abs(C / s)


def allocate_colonies(power: npt.ArrayLike, n_colonies: int, min_colonies: int = 1) -> IndexArray:
    """Initial number of colonies of every empire, eq. (3) of [AGL2007]_.

    ``N.C._n = round(p_n * N_col)``, implemented as largest-remainder
    apportionment so the counts add up to ``N_col`` exactly, with at least
    ``min_colonies`` per empire (with the paper's normalisation the weakest
    imperialist has zero power and would otherwise start without colonies,
    i.e. collapse immediately; the reference code avoids that too).
    """
    power = np.asarray(power, dtype=float)
    n_emp = len(power)
    base = np.full(n_emp, int(min_colonies))
    rest = int(n_colonies) - base.sum()
    if rest < 0:
        raise ValueError("not enough colonies for min_colonies per empire")
    share = power / power.sum() * rest if power.sum() > 0 else np.full(n_emp, rest / n_emp)
    counts = np.floor(share).astype(int)
    remainder = rest - counts.sum()
    if remainder > 0:
        order = np.argsort(-(share - counts), kind="stable")
        counts[order[:remainder]] += 1
    return base + counts


def assimilate(X_col: FloatArray, X_imp: FloatArray, beta: float, gamma: float,
               rng: np.random.Generator) -> FloatArray:
    """Move colonies toward their imperialist (assimilation policy), Sect. 3.3 of [AGL2007]_.

    Each colony moves a distance ``x ~ U(0, beta * d)``, ``d = ||imp - col||``,
    along the direction to its imperialist deviated by an angle
    ``theta ~ U(-gamma, gamma)``.

    The paper draws the deviation in 2-D.  In ``D`` dimensions the deviated
    direction is ``cos(theta) u + sin(theta) p``, where ``u`` is the unit
    vector toward the imperialist and ``p`` a random unit vector
    perpendicular to ``u`` (a standard-normal vector with its ``u``-component
    removed, then normalised).  This is the rotation by ``theta`` of ``u`` in
    a uniformly random 2-plane containing ``u``; for ``D = 2`` it is exactly
    the paper's construction, for ``D = 1`` there is no perpendicular and the
    colony moves along ``u``.

    Parameters
    ----------
    X_col, X_imp : numpy.ndarray, shape (n, D)
        Colony positions and the position of each colony's imperialist.
    beta : float
        Assimilation coefficient (``beta > 1`` lets colonies overshoot and
        approach from both sides; 2 in [AGL2007]_).
    gamma : float
        Maximum deviation angle in radians (``pi/4`` in [AGL2007]_).
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray, shape (n, D)
        New colony positions (not bound-repaired).
    """
    X_col = np.asarray(X_col, dtype=float)
    X_imp = np.asarray(X_imp, dtype=float)
    n, D = X_col.shape
    diff = X_imp - X_col
    d = np.linalg.norm(diff, axis=1)
    x = rng.uniform(0.0, 1.0, size=n) * beta * d
    theta = rng.uniform(-gamma, gamma, size=n)
    g = rng.standard_normal((n, D))
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(d[:, None] > 0, diff / d[:, None], 0.0)
        p = g - (g * u).sum(axis=1, keepdims=True) * u
        pn = np.linalg.norm(p, axis=1)
        ok = pn > 1e-12 * np.maximum(1.0, np.linalg.norm(g, axis=1))
        p = np.where(ok[:, None], p / np.where(ok, pn, 1.0)[:, None], 0.0)
    direction = np.where(
        ok[:, None], np.cos(theta)[:, None] * u + np.sin(theta)[:, None] * p, u
    )
    return X_col + x[:, None] * direction


def revolve(X: FloatArray, rate: float, xl: FloatArray, xu: FloatArray,
            rng: np.random.Generator) -> tuple[FloatArray, BoolArray]:
    """Revolution: each colony is replaced by a random country with probability ``rate``.

    Revolution was added to ICA after [AGL2007]_ ([AGHRL2008]_, [ICAM]_); the
    reference code relocates ``round(rate * N.C.)`` random colonies of every
    empire to random positions.  Here every colony revolts independently
    with probability ``rate`` (same expected number, vectorised).

    Returns
    -------
    X_new : numpy.ndarray
        Copy of ``X`` with revolted rows replaced.
    mask : numpy.ndarray of bool
        Which rows revolted.
    """
    X = np.array(X, dtype=float, copy=True)
    n, D = X.shape
    mask = rng.random((n,)) < rate  # a shape tuple: the same draws, typed as an array
    U = rng.random((n, D))  # drawn for all rows: stream independent of the mask
    X[mask] = xl + U[mask] * (xu - xl)
    return X, mask


def empire_total_cost(imp_cost: npt.ArrayLike, col_cost: npt.ArrayLike, col_empire: npt.ArrayLike,
                      n_empires: int, xi: float) -> FloatArray:
    """Total cost of every empire, eq. (5) of [AGL2007]_.

    ``T.C._n = cost(imperialist_n) + xi * mean(cost(colonies of empire n))``;
    an empire without colonies has ``T.C._n = cost(imperialist_n)``.
    """
    imp_cost = np.asarray(imp_cost, dtype=float)
    col_cost = np.asarray(col_cost, dtype=float)
    col_empire = np.asarray(col_empire, dtype=int)
    with np.errstate(invalid="ignore"):
        sums = np.bincount(col_empire, weights=col_cost, minlength=n_empires)
        counts = np.bincount(col_empire, minlength=n_empires)
        mean = np.divide(sums, counts, out=np.zeros(n_empires), where=counts > 0)
        return imp_cost + xi * mean


def imperialistic_competition(total_cost: npt.ArrayLike, rng: np.random.Generator) -> tuple[int, int]:
    """Pick the weakest empire and the empire that takes its weakest colony.

    Sect. 3.6 of [AGL2007]_: ``N.T.C._n = T.C._n - max_i T.C._i``, possession
    probabilities ``P_n = |N.T.C._n / sum_i N.T.C._i|`` (eqs. 6-7); with
    ``R ~ U(0, 1)^N_imp`` the winner is ``argmax(D)``, ``D = P - R``
    (eqs. 8-10), a roulette without cumulative sums.  The weakest empire
    itself (``P = 0``) is excluded from winning.

    Returns
    -------
    weakest, winner : int
    """
    total_cost = np.asarray(total_cost, dtype=float)
    P = normalized_power(total_cost)
    R = rng.random(len(P))
    weakest = int(np.argmax(total_cost))
    D = P - R
    D[weakest] = -np.inf
    return weakest, int(np.argmax(D))


# ---------------------------------------------------------------------------
# The algorithm
# ---------------------------------------------------------------------------


class ICA(SingleObjectiveMetaheuristic):
    """Imperialist Competitive Algorithm (Atashpaz-Gargari & Lucas 2007).

    ``pop_size`` countries (``self.pop``/``res.pop``) are evaluated; the
    ``n_imperialists`` best become imperialists and the others are dealt out
    as colonies in proportion to the imperialists' normalised power.  Each
    generation ("decade"):

    1. **assimilation**: every colony moves ``x ~ U(0, beta d)`` toward its
       imperialist with a deviation ``theta ~ U(-gamma, gamma)``
       (:func:`assimilate`; n-D deviation as a random perpendicular
       component);
    2. **revolution**: every colony is relocated to a random position with
       probability ``revolution_rate`` (damped by ``damp_ratio`` each decade);
    3. the moved colonies -- all of them, one batch -- are evaluated;
    4. **exchange**: if an empire's best colony is better than its
       imperialist (Deb's rules) they swap roles;
    5. **total cost** ``T.C. = cost(imp) + xi * mean(cost(colonies))``;
    6. **imperialistic competition**: the weakest colony of the weakest
       empire goes to the empire picked by ``argmax(P - U)``;
    7. **elimination**: an empire without colonies collapses and its
       imperialist becomes a colony of the winner.

    With one empire left the algorithm keeps assimilating/revolving (pymoo's
    termination decides when to stop; the paper stops there).

    Evaluations: ``pop_size`` in the first generation; afterwards one per
    colony, i.e. ``pop_size - (number of surviving empires)`` -- between
    ``pop_size - n_imperialists`` and ``pop_size - 1`` (imperialists do not
    move and are not re-evaluated).

    Parameters
    ----------
    pop_size : int, default 50
        Number of countries ``N_pop``.
    n_imperialists : int, default 8
        ``N_imp`` (8 in the reference code [ICAM]_); reduced to
        ``pop_size // 2`` if larger, so each empire starts with a colony.
    beta : float, default 2.0
        Assimilation coefficient ([AGL2007]_: "beta = 2").
    gamma : float, default pi/4
        Assimilation deviation bound in radians ([AGL2007]_: "gamma = pi/4";
        the reference code uses 0.5).
    xi : float, default 0.1
        Weight of the colonies in the empire's total cost ([AGL2007]_:
        "xi = 0.1"; the reference code uses 0.02).
    revolution_rate : float, default 0.3
        Revolution probability per colony; 0.3 is the reference code's value
        [ICAM]_ (revolution is not in [AGL2007]_; 0 disables it).
    damp_ratio : float, default 0.99
        Revolution rate multiplier per decade [ICAM]_ (1 keeps it constant);
        applied after each decade (the reference code applies it at the
        start of each decade, one decade earlier).
    sampling : pymoo Sampling, optional
        Initial countries; uniform in the box by default.
    bound_repair : {"clip", "reflect"}, default "clip"
        Colonies leaving the box are clipped to it, as in [ICAM]_.
    **kwargs
        Passed to :class:`pymoo.core.algorithm.Algorithm`.

    Notes
    -----
    The weakest empire is excluded from winning its own colony in the
    competition (its possession probability is zero anyway, but ``P - U``
    could still be maximal there).

    Constraints: all comparisons (choice of imperialists, exchange, weakest
    colony) use Deb's feasibility-first rules, and the power/total-cost
    computations use Deb's parameter-less cost (``f`` if feasible,
    ``f_worst_feasible + CV`` otherwise), so an infeasible country never
    outranks a feasible one.  The reference code's extra "unite similar
    empires" step is not part of [AGL2007]_ and is not implemented.
    """

    default_bound_repair = "clip"

    def __init__(self, pop_size: int = 50, n_imperialists: int = 8, beta: float = 2.0, gamma: float = np.pi / 4,
                 xi: float = 0.1, revolution_rate: float = 0.3, damp_ratio: float = 0.99, sampling: Any = None,
                 bound_repair: str | None = None, **kwargs: Any) -> None:
        super().__init__(sampling=sampling, bound_repair=bound_repair, **kwargs)
        if pop_size < 2:
            raise ValueError("ICA needs pop_size >= 2")
        self.pop_size = int(pop_size)
        self.n_imperialists = int(n_imperialists)
        self.beta = float(beta)
        self.gamma = float(gamma)
        self.xi = float(xi)
        self.revolution_rate = float(revolution_rate)
        self.damp_ratio = float(damp_ratio)
        # state
        self.imperialists = None  # (n_empires,) indices into self.pop
        self.empire = None  # (N,) empire of every country (imperialists too)
        self.revolution_rate_ = None
        self._colonies = None

    @property
    def n_empires(self) -> int:
        """Number of surviving empires."""
        return 0 if self.imperialists is None else len(self.imperialists)

    @property
    def evals_per_generation(self) -> int:
        """Solutions evaluated in the next generation (current number of colonies)."""
        if self.imperialists is None:
            return self.pop_size
        return len(self.pop) - len(self.imperialists)

    # -- helpers -------------------------------------------------------------

    def _colony_indices(self):
        mask = np.ones(len(self.pop), dtype=bool)
        mask[self.imperialists] = False
        return np.flatnonzero(mask)

    # -- pymoo hooks ---------------------------------------------------------

    def _initialize_infill(self):
        return self._sample(self.pop_size)

    def _initialize_advance(self, infills=None, **kwargs):
        self._cache_pop()
        N = len(self.pop)
        n_imp = max(1, min(self.n_imperialists, N // 2))
        f, cv = self._F, self._CV
        order = feasibility_first_argsort(f, cv)
        imps = order[:n_imp]
        cols = order[n_imp:]
        cost = parameterless_cost(f, cv)
        counts = allocate_colonies(normalized_power(cost[imps]), len(cols))
        cols = self.random_state.permutation(cols)
        empire = np.empty(N, dtype=int)
        empire[imps] = np.arange(n_imp)
        empire[cols] = np.repeat(np.arange(n_imp), counts)
        self.imperialists = np.asarray(imps, dtype=int)
        self.empire = empire
        self.revolution_rate_ = self.revolution_rate

    def _infill(self):
        rng = self.random_state
        cols = self._colony_indices()
        X = self._X
        X_imp = X[self.imperialists[self.empire[cols]]]
        Xn = assimilate(X[cols], X_imp, self.beta, self.gamma, rng)
        Xn, _ = revolve(Xn, self.revolution_rate_, self.xl, self.xu, rng)
        self._colonies = cols
        return new_population(self._repair(Xn))

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, "ICA uses ask-and-tell: 'infills' must be provided"
        cols = self._colonies
        # colonies always move (no greedy selection in ICA)
        self._replace(cols, infills, np.arange(len(cols)), self._arrays(infills))
        f, cv = self._F, self._CV

        # 4. exchange positions of imperialist and its best colony
        for e in range(len(self.imperialists)):
            members = cols[self.empire[cols] == e]
            if len(members) == 0:
                continue
            best = members[feasibility_first_argsort(f[members], cv[members])[0]]
            imp = self.imperialists[e]
            if is_better(f[best:best + 1], cv[best:best + 1], f[imp:imp + 1], cv[imp:imp + 1])[0]:
                self.imperialists[e] = best
        cols = self._colony_indices()

        # 5.-7. total cost, competition, elimination
        if len(self.imperialists) > 1:
            cost = parameterless_cost(f, cv)
            tc = empire_total_cost(cost[self.imperialists], cost[cols], self.empire[cols],
                                   len(self.imperialists), self.xi)
            weakest, winner = imperialistic_competition(tc, self.random_state)
            members = cols[self.empire[cols] == weakest]
            if len(members) > 0:
                worst = members[feasibility_first_argsort(f[members], cv[members])[-1]]
                self.empire[worst] = winner
                members = members[members != worst]
            if len(members) == 0:
                # the empire collapses: its imperialist joins the winner
                self.empire[self.imperialists[weakest]] = winner
                self.imperialists = np.delete(self.imperialists, weakest)
                # renumber empires > weakest
                self.empire[self.empire > weakest] -= 1

        self.revolution_rate_ *= self.damp_ratio
        self._colonies = None
