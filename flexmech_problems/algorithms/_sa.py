"""Simulated annealing (SA) with a population of independent Metropolis chains.

Pure update equations: :func:`propose`, :func:`metropolis_accept`,
:func:`initial_temperature`, :func:`corana_step_update` and
:func:`geometric_temperature`; :class:`SA` holds the chains.

References
----------
.. [KGV1983] S. Kirkpatrick, C. D. Gelatt, M. P. Vecchi, "Optimization by
   simulated annealing", Science 220 (1983) 671-680 (Metropolis acceptance,
   annealing schedule, initial temperature from an initial acceptance
   ratio ``chi0 ~ 0.8``). doi:10.1126/science.220.4598.671
.. [MRRTT1953] N. Metropolis, A. W. Rosenbluth, M. N. Rosenbluth, A. H.
   Teller, E. Teller, "Equation of state calculations by fast computing
   machines", J. Chem. Phys. 21 (1953) 1087-1092.
.. [BA2004] W. Ben-Ameur, "Computing the initial temperature of simulated
   annealing", Computational Optimization and Applications 29 (2004)
   369-385. doi:10.1023/B:COAP.0000044187.23143.bd
.. [CMMR1987] A. Corana, M. Marchesi, C. Martini, S. Ridella, "Minimizing
   multimodal functions of continuous variables with the 'simulated
   annealing' algorithm", ACM Transactions on Mathematical Software 13 (1987)
   262-280 (step-vector adjustment toward an acceptance ratio in
   [0.4, 0.6], geometric cooling ``r_T = 0.85``). doi:10.1145/29380.29864
"""

from __future__ import annotations

import numpy as np

from ._common import SingleObjectiveMetaheuristic
from ._evaluator import new_population

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

    from .._typing import BoolArray, FloatArray

__all__ = [
    "SA",
    "corana_step_update",
    "geometric_temperature",
    "initial_temperature",
    "metropolis_accept",
    "propose",
]


# ---------------------------------------------------------------------------
# Pure update equations
# ---------------------------------------------------------------------------


def propose(X: FloatArray, step: FloatArray | float, rng: np.random.Generator) -> FloatArray:
    """Trial points ``x' = x + r * v`` with ``r ~ U(-1, 1)`` per coordinate.

    This is the move of [CMMR1987]_ (uniform in ``[x_h - v_h, x_h + v_h]``)
    applied to all coordinates of every chain at once, so one generation is
    one trial per chain.

    Parameters
    ----------
    X : numpy.ndarray, shape (n_chains, D)
    step : numpy.ndarray, shape (n_chains, D)
        Step vector ``v`` of every chain.
    rng : numpy.random.Generator
    """
    return X + step * rng.uniform(-1.0, 1.0, size=X.shape)


def metropolis_accept(f_cur: npt.ArrayLike, cv_cur: npt.ArrayLike, f_new: npt.ArrayLike, cv_new: npt.ArrayLike,
                      T: float, T_cv: float, rng: np.random.Generator) -> BoolArray:
    """Feasibility-first Metropolis acceptance, one decision per chain.

    * both feasible: accept with probability ``min(1, exp(-(f_new - f_cur)/T))``
      (Metropolis criterion [MRRTT1953]_, [KGV1983]_);
    * trial feasible, current infeasible: always accept;
    * trial infeasible, current feasible: always reject;
    * both infeasible: Metropolis on the constraint violation,
      ``min(1, exp(-(cv_new - cv_cur)/T_cv))``.

    A uniform number is drawn for every chain (whether or not it is used), so
    the random stream does not depend on the outcomes.

    Returns
    -------
    numpy.ndarray of bool, shape (n_chains,)
    """
    f_cur, cv_cur = np.asarray(f_cur, float), np.asarray(cv_cur, float)
    f_new, cv_new = np.asarray(f_new, float), np.asarray(cv_new, float)
    u = rng.random(len(f_cur))
    cur_feas, new_feas = cv_cur <= 0.0, cv_new <= 0.0
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        df = f_new - f_cur
        dcv = cv_new - cv_cur
        acc_f = (df <= 0.0) | (u < np.exp(-df / T))
        acc_cv = (dcv <= 0.0) | (u < np.exp(-dcv / T_cv))
    return np.where(
        cur_feas & new_feas,
        acc_f,
        np.where(new_feas & ~cur_feas, True, np.where(cur_feas & ~new_feas, False, acc_cv)),
    )


def initial_temperature(e_before: npt.ArrayLike, e_after: npt.ArrayLike, chi0: float = 0.8, tol: float = 1e-3,
                        max_iter: int = 100) -> float:
    """Initial temperature giving an acceptance ratio ``chi0`` of uphill moves.

    Uses the iterative method of Ben-Ameur (2004) [BA2004]_: for a sample of
    positive transitions with energies ``E_before < E_after``,
    ``chi(T) = sum exp(-E_after/T) / sum exp(-E_before/T)`` and
    ``T <- T * (ln chi(T) / ln chi0)`` until ``|chi(T) - chi0| < tol``.  It
    starts from Kirkpatrick's rule ``T = -mean(dE) / ln(chi0)`` [KGV1983]_.

    Parameters
    ----------
    e_before, e_after : array_like, shape (n,)
        Energies (costs) before and after each sampled *uphill* move.
    chi0 : float, default 0.8
        Desired initial acceptance probability of uphill moves.

    Returns
    -------
    float
        ``T0 > 0`` (``nan`` if the sample is empty).
    """
    e_before = np.asarray(e_before, float)
    e_after = np.asarray(e_after, float)
    ok = np.isfinite(e_before) & np.isfinite(e_after) & (e_after > e_before)
    e_before, e_after = e_before[ok], e_after[ok]
    if len(e_before) == 0:
        return float("nan")
    shift = e_before.min()  # numerical stabilisation, does not change chi
    eb, ea = e_before - shift, e_after - shift
    ln_chi0 = np.log(chi0)
    T = -np.mean(ea - eb) / ln_chi0
    for _ in range(max_iter):
        num = np.exp(-ea / T).sum()
        den = np.exp(-eb / T).sum()
        chi = num / den if den > 0 else 0.0
        if abs(chi - chi0) < tol or chi <= 0.0:
            break
        T = T * (np.log(chi) / ln_chi0)
    return float(T)


def corana_step_update(step: FloatArray, accept_ratio: npt.ArrayLike, c: float = 2.0, low: float = 0.4,
                       high: float = 0.6) -> FloatArray:
    """Step-vector adjustment of Corana et al. (1987) [CMMR1987]_, eq. (5).

    ``v <- v * (1 + c (a - high) / low)`` if the acceptance ratio ``a > high``,
    ``v <- v / (1 + c (low - a) / low)`` if ``a < low``, unchanged otherwise
    (the paper uses ``c = 2``, ``high = 0.6``, ``low = 0.4``), i.e. the step is
    steered so that about 40-60 % of the trials are accepted.

    Parameters
    ----------
    step : numpy.ndarray, shape (n_chains, D)
    accept_ratio : numpy.ndarray, shape (n_chains,)
    """
    a = np.asarray(accept_ratio, float)[:, None]
    up = 1.0 + c * (a - high) / low
    down = 1.0 + c * (low - a) / low
    return np.where(a > high, step * up, np.where(a < low, step / down, step))


def geometric_temperature(T0: float, stage: int, alpha: float) -> float:
    """Geometric cooling ``T_k = T0 * alpha^k`` [KGV1983]_, [CMMR1987]_."""
    return float(T0 * alpha**stage)


# ---------------------------------------------------------------------------
# The algorithm
# ---------------------------------------------------------------------------


class SA(SingleObjectiveMetaheuristic):
    """Simulated annealing with ``pop_size`` independent Metropolis chains.

    Each generation every chain proposes one trial point
    ``x' = x + r * v`` (``r ~ U(-1,1)`` per coordinate, ``v`` the chain's step
    vector) and the ``pop_size`` trials are evaluated as one batch; each is
    accepted by the Metropolis criterion at the common temperature ``T``.

    * **Initial temperature**: unless ``T0`` is given, it is computed from the
      first batch of trial moves (no extra evaluations): the uphill moves
      ``f(x') > f(x)`` of that batch give ``T0`` with the acceptance ratio
      ``chi0`` by Ben-Ameur's (2004) iteration, started from Kirkpatrick's
      (1983) ``T0 = -mean(df+) / ln(chi0)``.  If the batch has no uphill move,
      ``T0`` is the standard deviation of the initial costs (or 1).
    * **Cooling**: a temperature stage lasts ``stage_length`` generations;
      after each stage ``T <- alpha * T`` (geometric schedule), or
      ``T = cooling(T0, stage)`` if ``cooling`` is a callable.  With the
      default ``alpha=None`` the factor is fitted to the budget when the
      termination is a fixed ``("n_gen", k)`` or ``("n_evals", k)``:
      ``alpha = final_temperature_ratio ** (1 / K)`` for the ``K`` stages of
      the run, so ``T`` falls from ``T0`` to ``final_temperature_ratio * T0``
      at the end (the usual way of choosing a geometric schedule for a given
      number of stages); for any other termination ``alpha = 0.85``
      (Corana et al.'s ``r_T``).
    * **Adaptive step**: at the end of every stage each chain's step vector
      is adjusted with Corana et al.'s (1987) rule from the chain's
      acceptance ratio over the stage, toward 40-60 % acceptance (``c = 2``).
      Steps are capped at the box width.
    * **Constraints**: feasibility-first Metropolis (see
      :func:`metropolis_accept`); the CV "temperature" ``T_cv`` is set and
      cooled like ``T`` from infeasible-to-more-infeasible moves.
    * The current chain states are ``self.pop`` (``res.pop``); the best
      solution ever visited is ``self.opt`` (``res.X``, ``res.F``).

    Evaluations: ``pop_size`` per generation, the first one included.

    Parameters
    ----------
    pop_size : int, default 50
        Number of independent chains (= evaluations per generation).
    T0 : float or None, default None
        Initial temperature; ``None`` derives it from ``chi0`` as above.
    chi0 : float, default 0.8
        Initial uphill acceptance probability [KGV1983]_, [BA2004]_.
    alpha : float or None, default None
        Geometric cooling factor per stage; ``None`` fits it to the budget
        (see above), falling back to 0.85 (Corana's ``r_T``).
    final_temperature_ratio : float, default 1e-6
        ``T_final / T0`` targeted by the budget-fitted ``alpha``.
    stage_length : int, default 10
        Generations (trials per chain) per temperature stage and between
        step adjustments.  Corana et al. use ``N_S = 20`` trials per
        coordinate between step adjustments and ``N_T = max(100, 5 D)``
        adjustments per temperature, tuned for serial runs of 1e5-1e6
        evaluations; ``stage_length = 10`` with one adjustment per stage suits
        budgets of 1e2-1e3 trials per chain.
    step0 : float, default 0.1
        Initial step vector as a fraction of the box width ``xu - xl``.
    step_c : float, default 2.0
        Corana's step-adjustment coefficient ``c``.
    cooling : callable or None, default None
        Optional schedule ``T = cooling(T0, stage)`` replacing the geometric
        one.
    sampling : pymoo Sampling, optional
        Initial chain states; uniform in the box by default.
    bound_repair : {"reflect", "clip"}, default "reflect"
        Trial points leaving the box are reflected back into it (keeps the
        random walk symmetric at the bounds).
    **kwargs
        Passed to :class:`pymoo.core.algorithm.Algorithm`.
    """

    default_bound_repair = "reflect"

    def __init__(self, pop_size: int = 50, T0: float | None = None, chi0: float = 0.8,
                 alpha: float | None = None, stage_length: int = 10, final_temperature_ratio: float = 1e-6,
                 step0: float = 0.1, step_c: float = 2.0, cooling: str | None = None, sampling: Any = None,
                 bound_repair: str | None = None, **kwargs: Any) -> None:
        super().__init__(sampling=sampling, bound_repair=bound_repair, **kwargs)
        if pop_size < 1:
            raise ValueError("SA needs pop_size >= 1")
        if not 0.0 < chi0 < 1.0:
            raise ValueError("chi0 must be in (0, 1)")
        self.pop_size = int(pop_size)
        self.T0 = T0
        self.chi0 = float(chi0)
        self.alpha = None if alpha is None else float(alpha)
        self.final_temperature_ratio = float(final_temperature_ratio)
        self.stage_length = int(stage_length)
        self.step0 = float(step0)
        self.step_c = float(step_c)
        self.cooling = cooling
        # state
        self.alpha_ = None
        self.T = None
        self.T_cv = None
        self.T0_ = None
        self.T0_cv_ = None
        self.stage = 0
        self.step = None
        self.n_accepted = None
        self.n_trials = 0

    @property
    def evals_per_generation(self) -> int:
        """Solutions evaluated per generation (``pop_size``)."""
        return self.pop_size

    def _setup(self, problem, **kwargs):
        super()._setup(problem, **kwargs)
        self.alpha_ = self.alpha if self.alpha is not None else self._fitted_alpha()

    def _fitted_alpha(self, fallback=0.85):
        """Cooling factor reaching ``final_temperature_ratio`` at the end of the budget."""
        from pymoo.termination.max_eval import MaximumFunctionCallTermination
        from pymoo.termination.max_gen import MaximumGenerationTermination

        term = self.termination
        if isinstance(term, MaximumGenerationTermination):
            n_moves = term.n_max_gen - 1
        elif isinstance(term, MaximumFunctionCallTermination):
            n_moves = int(np.ceil((term.n_max_evals - self.pop_size) / self.pop_size))
        else:
            return fallback
        n_stages = n_moves / self.stage_length
        if not np.isfinite(n_stages) or n_stages < 1:
            return fallback
        return float(self.final_temperature_ratio ** (1.0 / n_stages))

    def _initialize_infill(self):
        return self._sample(self.pop_size)

    def _initialize_advance(self, infills=None, **kwargs):
        self._cache_pop()
        n = len(self.pop)
        width = self.xu - self.xl
        self.step = np.tile(self.step0 * width, (n, 1))
        self.n_accepted = np.zeros(n, dtype=int)
        self.n_trials = 0
        self.stage = 0
        if self.T0 is not None:
            self.T0_ = float(self.T0)
            self.T = self.T0_

    def _infill(self):
        X = propose(self._X, self.step, self.random_state)
        return new_population(self._repair(X))

    def _first_temperatures(self, f_cur, cv_cur, f_new, cv_new):
        feas = (cv_cur <= 0) & (cv_new <= 0)
        up = feas & (f_new > f_cur)
        T0 = self.T0_ if self.T0_ is not None else initial_temperature(
            f_cur[up], f_new[up], self.chi0)
        if not np.isfinite(T0) or T0 <= 0:
            s = np.std(f_cur[np.isfinite(f_cur)]) if np.isfinite(f_cur).any() else 0.0
            T0 = float(s) if s > 0 else 1.0
        inf = (cv_cur > 0) & (cv_new > 0) & (cv_new > cv_cur)
        T0_cv = initial_temperature(cv_cur[inf], cv_new[inf], self.chi0)
        if not np.isfinite(T0_cv) or T0_cv <= 0:
            s = np.std(cv_cur)
            T0_cv = float(s) if s > 0 else 1.0
        self.T0_, self.T0_cv_ = T0, T0_cv
        self.T, self.T_cv = T0, T0_cv

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, "SA uses ask-and-tell: 'infills' must be provided"
        arrays = self._arrays(infills)
        f_cur, cv_cur = self._F, self._CV
        _, f_new, cv_new = arrays
        if self.T_cv is None:
            self._first_temperatures(f_cur, cv_cur, f_new, cv_new)

        acc = metropolis_accept(f_cur, cv_cur, f_new, cv_new, self.T, self.T_cv,
                                self.random_state)
        rows = np.flatnonzero(acc)
        self._replace(rows, infills, rows, arrays)
        self.n_accepted += acc
        self.n_trials += 1

        if self.n_trials >= self.stage_length:
            ratio = self.n_accepted / self.n_trials
            self.step = np.minimum(
                corana_step_update(self.step, ratio, c=self.step_c),
                self.xu - self.xl,
            )
            self.step = np.maximum(self.step, 1e-300)
            self.n_accepted[:] = 0
            self.n_trials = 0
            self.stage += 1
            if self.cooling is None:
                self.T = geometric_temperature(self.T0_, self.stage, self.alpha_)
            else:
                self.T = float(self.cooling(self.T0_, self.stage))
            self.T_cv = self.T0_cv_ * (self.T / self.T0_)
