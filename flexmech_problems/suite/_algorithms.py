"""The suite's algorithms besides the paper's seven: pymoo's CMA-ES and Optuna's TPE and CMA-ES
samplers, as pymoo algorithms that campaigns run like any other.

The Optuna samplers go through the package's batched ask-and-tell integration
(:mod:`flexmech_problems.integrations.optuna`): each generation asks ``pop_size`` trials (each
suggests its design with ``suggest_design``), pymoo evaluates the whole batch in one vectorised
call, and each trial is told its objective after its constraints and error terms are reported
exactly as ``optimize_batched`` reports them (Optuna 5 ``set_constraint``). The sampler is
seeded from the run's seed, so a run is reproducible; TPE samples with ``constant_liar`` so
that a batch stays diverse.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.population import Population

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

__all__ = ["SUITE_ALGORITHMS", "OptunaSamplerAlgorithm", "suite_algorithm"]

#: canonical names -> what they are (campaign TOMLs may name them beside the paper's seven)
SUITE_ALGORITHMS = {
    "CMAES": "pymoo CMAES (the cma package), sigma 0.25 of the normalised box, restarts until the budget ends",
    "TPE": "Optuna TPESampler(multivariate=True, constant_liar=True), batched ask-and-tell",
    "OPTUNA-CMAES": "Optuna CmaEsSampler (the cmaes package), batched ask-and-tell",
}


class OptunaSamplerAlgorithm(Algorithm):
    """An Optuna sampler as a pymoo algorithm: one batch of ``pop_size`` trials per generation.

    Parameters
    ----------
    sampler : {"tpe", "cmaes"}
        Optuna's ``TPESampler`` (multivariate, constant liar) or ``CmaEsSampler``.
    pop_size : int
        Trials per generation (the batch evaluated in one call).

    Examples
    --------
    >>> from pymoo.optimize import minimize
    >>> import flexmech_problems as fm
    >>> res = minimize(fm.get_problem("slider-crank-combined"), OptunaSamplerAlgorithm("tpe", pop_size=10),
    ...                ("n_evals", 30), seed=1)
    >>> res.algorithm.evaluator.n_eval
    30
    """

    def __init__(self, sampler: str = "tpe", *, pop_size: int = 20, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if sampler not in ("tpe", "cmaes"):
            raise ValueError(f"sampler must be 'tpe' or 'cmaes'; got {sampler!r}")
        if isinstance(pop_size, bool) or not isinstance(pop_size, (int, np.integer)) or pop_size < 1:
            raise ValueError(f"pop_size must be a positive integer; got {pop_size!r}")
        self.sampler_name = sampler
        self.pop_size = int(pop_size)
        self._trials: list = []

    def _setup(self, problem, **kwargs):
        import optuna

        from ..integrations.optuna import ProblemEvaluation, create_problem_study

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        seed = None if self.seed is None else int(self.seed)
        if self.sampler_name == "tpe":
            sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True)
        else:
            import warnings

            try:
                import cmaes  # type: ignore[import-untyped]  # noqa: F401 -- Optuna imports it only when sampling
            except ImportError as err:
                raise ImportError("OPTUNA-CMAES needs the cmaes package: pip install \"flexmech-problems[suite]\"") from err
            sampler = optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
            # CmaEsSampler ignores constraints (it says so once per study): its infeasible trials
            # still count against the budget, and the best-so-far keeps Deb's rules
            warnings.filterwarnings("ignore", message="Constraints have been set, but CmaEsSampler")
        self.study = create_problem_study(problem, sampler=sampler)
        self._evaluation = ProblemEvaluation(problem, None)

    def _initialize_infill(self):
        return self._infill()

    def _initialize_advance(self, infills=None, **kwargs):
        self._advance(infills=infills)

    def _infill(self):
        from ..integrations.optuna import suggest_design

        n = self.pop_size
        if self.termination is not None and hasattr(self.termination, "n_max_evals"):
            left = int(self.termination.n_max_evals) - int(self.evaluator.n_eval)
            n = max(1, min(n, left))
        self._trials = [self.study.ask() for _ in range(n)]
        X = np.array([suggest_design(t, self.problem, self._evaluation.log_scales) for t in self._trials])
        return Population.new(X=X)

    def _advance(self, infills=None, **kwargs):
        F = np.asarray(infills.get("F"), dtype=float)
        G = infills.get("G")
        G = np.zeros((len(F), 0)) if G is None else np.asarray(G, dtype=float).reshape(len(F), -1)
        E = infills.get("E")
        E = np.zeros((len(F), 0)) if E is None or self._evaluation.error_names == () else \
            np.asarray(E, dtype=float).reshape(len(F), -1)
        F = np.where(np.isfinite(F), F, 1e3)
        G = np.nan_to_num(G, nan=1e3, posinf=1e3, neginf=-1e3)
        for i, trial in enumerate(self._trials):
            self.study.tell(trial, self._evaluation.report(trial, F[i], G[i], E[i] if E.size else []))
        self._trials = []
        self.pop = infills


def suite_algorithm(name: str, *, pop_size: int, **options: Any) -> Algorithm:
    """A suite algorithm by canonical name (:data:`SUITE_ALGORITHMS`), sized by ``pop_size``.

    ``"CMAES"``: pymoo's CMA-ES with ``popsize = pop_size`` (one generation costs ``pop_size``
    evaluations, as the paper's algorithms), initial step 0.25 of the normalised box, restarts
    (same population) until the budget is spent, infeasible designs told to cma as ``inf``
    without changing their stored objective; ``"TPE"``, ``"OPTUNA-CMAES"``: :class:`OptunaSamplerAlgorithm`.
    """
    key = str(name).strip().upper()
    if key == "CMAES":
        # restarts so that CMA-ES spends the whole budget like the others instead of stopping at
        # its own tolerances; the population stays pop_size (incpopsize 1: no IPOP doubling),
        # so that its last generation overshoots the budget by at most pop_size, as the others'
        opts = {"sigma": 0.25, "restarts": 100, "incpopsize": 1}
        opts.update(options)
        return _cmaes_class()(popsize=int(pop_size), **opts)
    if key == "TPE":
        return OptunaSamplerAlgorithm("tpe", pop_size=pop_size, **options)
    if key == "OPTUNA-CMAES":
        return OptunaSamplerAlgorithm("cmaes", pop_size=pop_size, **options)
    raise ValueError(f"unknown suite algorithm {name!r}; choose one of {', '.join(SUITE_ALGORITHMS)}")


def _cmaes_class():
    """pymoo's CMAES, except that the objective values it overwrites with ``inf`` for infeasible
    designs (its way of telling cma about constraints) are restored afterwards: the
    population then keeps its real objectives, which the best-so-far record and reports read."""
    from pymoo.algorithms.soo.nonconvex.cmaes import CMAES

    class _CMAES(CMAES):
        def _advance(self, infills=None, **kwargs):
            saved = None if infills is None else [ind.F.copy() for ind in infills]
            super()._advance(infills=infills, **kwargs)
            if saved is not None:
                for ind, f in zip(infills, saved):
                    ind.F[:] = f

    return _CMAES
