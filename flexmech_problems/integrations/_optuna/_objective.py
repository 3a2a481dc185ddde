"""One design per trial: suggest, evaluate with the problem, report constraints and errors."""

from __future__ import annotations

import numpy as np

from ._compat import CONSTRAINTS_ATTR, import_optuna, supports_set_constraint
from ._space import log_scales, search_space, suggest_design, variable_names

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt
    import optuna
    from pymoo.core.problem import Problem

    from ..._typing import LogScale

__all__ = ["INFEASIBLE_VALUE", "Objective", "make_objective"]

#: objective given to a design whose objective came out non-finite, and violation given to a
#: non-finite constraint (Optuna rejects NaN constraints and a NaN objective fails the trial);
#: the problems already give 1e3 to designs they cannot simulate.
INFEASIBLE_VALUE = 1e3


class _Evaluation:
    """What a problem gives Optuna: names, the batched evaluation and the per-trial report."""

    def __init__(self, problem, log):
        missing = [a for a in ("n_var", "n_obj", "xl", "xu", "evaluate") if not hasattr(problem, a)]
        if missing:
            raise TypeError(f"problem must be a pymoo Problem (with n_var, n_obj, xl, xu and evaluate), e.g. "
                            f"flexmech_problems.get_problem(...); got {type(problem).__name__} without "
                            f"{', '.join(missing)}")
        if getattr(problem, "n_eq_constr", 0):
            raise ValueError("equality constraints (n_eq_constr > 0) have no Optuna counterpart; "
                             "write them as two inequalities")
        self.problem = problem
        self.names = variable_names(problem)
        self.log_scales = log_scales(problem, log)
        self.n_obj = int(problem.n_obj)
        n_g = int(getattr(problem, "n_ieq_constr", 0))
        names = tuple(getattr(problem, "constraint_names", ()) or ())
        if len(names) != n_g or len(set(names)) != n_g:
            names = tuple(f"g{j}" for j in range(n_g))
        self.constraint_names = names
        self.error_names = tuple(getattr(problem, "error_names", ()) or ())
        if CONSTRAINTS_ATTR in self.error_names:
            raise ValueError(f"an error term may not be named {CONSTRAINTS_ATTR!r}")
        self.directions = ["minimize"] * self.n_obj

    def evaluate(self, X: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``F (N, n_obj)``, ``G (N, n_g)``, ``E (N, n_errors)`` of designs ``X``, all finite."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        n = X.shape[0]
        keys = ["F", "G", "E"] if self.error_names else ["F", "G"]
        out = self.problem.evaluate(X, return_values_of=keys, return_as_dictionary=True)
        F = np.asarray(out["F"], dtype=float).reshape(n, self.n_obj)
        broken = ~np.isfinite(F).all(axis=1)
        F = np.where(np.isfinite(F), F, INFEASIBLE_VALUE)
        if self.constraint_names:
            G = np.asarray(out["G"], dtype=float).reshape(n, len(self.constraint_names))
            G = np.nan_to_num(G, nan=INFEASIBLE_VALUE, posinf=INFEASIBLE_VALUE, neginf=-INFEASIBLE_VALUE)
            # a design whose objective was not finite never passes as a feasible trial
            G[broken] = np.maximum(G[broken], INFEASIBLE_VALUE)
        else:
            G = np.zeros((n, 0))
        if self.error_names:
            E = np.asarray(out["E"], dtype=float).reshape(n, len(self.error_names))
            E = np.where(np.isfinite(E), E, INFEASIBLE_VALUE)
        else:
            E = np.zeros((n, 0))
        return F, G, E

    def report(self, trial: optuna.trial.BaseTrial, f: Sequence[float], g: Sequence[float],
               e: Sequence[float]) -> float | tuple[float, ...]:
        """Record one design's constraints (first) and errors on ``trial``; its objective value(s)."""
        g = [float(v) for v in g]
        if supports_set_constraint(trial):  # Optuna 5: what every sampler reads
            for name, v in zip(self.constraint_names, g):
                trial.set_constraint(name, v)
        # Optuna 4 samplers read this through constraints_func; under Optuna 5 it is a readable copy
        trial.set_user_attr(CONSTRAINTS_ATTR, g)
        for name, v in zip(self.error_names, e):
            trial.set_user_attr(name, float(v))
        if self.n_obj == 1:
            return float(f[0])
        return tuple(float(v) for v in f)

    def check_study(self, study: optuna.Study) -> None:
        """Raise ``ValueError`` unless ``study`` minimises every objective of the problem."""
        optuna = import_optuna()
        want = [optuna.study.StudyDirection.MINIMIZE] * self.n_obj
        if list(study.directions) != want:
            raise ValueError(
                f"the study's directions {[d.name.lower() for d in study.directions]} do not match the "
                f"problem's {self.directions}; create it with directions={self.directions} "
                "(or with flexmech_problems.integrations.optuna.create_problem_study)"
            )


class Objective:
    """``objective(trial)`` for :meth:`optuna.study.Study.optimize`; see :func:`make_objective`.

    Attributes
    ----------
    problem : pymoo Problem
    directions : list of str
        ``["minimize"] * problem.n_obj``, for ``optuna.create_study(directions=...)``.
    log_scales : dict
        ``{name: bool}``, whether each variable is suggested on a log scale.
    search_space : dict
        ``{name: FloatDistribution}`` of the suggested parameters.
    """

    def __init__(self, problem: Problem, *, log: LogScale = None) -> None:
        self._evaluation = _Evaluation(problem, log)
        self.problem = problem
        self.directions = list(self._evaluation.directions)
        self.log_scales = dict(self._evaluation.log_scales)

    @property
    def search_space(self) -> dict[str, optuna.distributions.BaseDistribution]:
        """``{name: FloatDistribution}`` of the design variables, in ``problem.variables`` order."""
        return search_space(self.problem, log=self.log_scales)

    def __call__(self, trial: optuna.trial.BaseTrial) -> float | tuple[float, ...]:
        """Suggest, evaluate and report one design: the objective value(s) of ``trial``."""
        x = suggest_design(trial, self.problem, self.log_scales)
        F, G, E = self._evaluation.evaluate(x[None, :])
        return self._evaluation.report(trial, F[0], G[0], E[0])

    def __repr__(self):
        return f"Objective({type(self.problem).__name__}, n_obj={self._evaluation.n_obj})"


def make_objective(problem: Problem, *, log: LogScale = None) -> Objective:
    """An Optuna objective ``objective(trial)`` that evaluates one design of ``problem``.

    Each trial suggests every design variable by its name (``problem.variables``) within
    ``[problem.xl, problem.xu]`` in the paper's units, evaluates the design with the problem,
    then, in this order:

    1. reports every constraint (``G <= 0`` is feasible) with ``trial.set_constraint(name, g)``
       under Optuna 5, names from ``problem.constraint_names``;
    2. stores them as the user attribute ``"constraints"`` (a list, in the same order), which
       :func:`constraints_func` hands to Optuna 4 samplers;
    3. stores each error term as a user attribute named as in ``problem.error_names``;
    4. returns the objective: a float, or a tuple of ``problem.n_obj`` floats, all minimised.

    Designs the engine cannot simulate (a four-bar that does not assemble) come back with a
    finite objective (1e3 per error) and violated constraints: infeasible trials, never failed.

    Parameters
    ----------
    problem : pymoo Problem
        One of this package's problems (``get_problem(name)``) or any pymoo problem with
        bounds; ``variables``, ``constraint_names`` and ``error_names`` are used when present.
    log : None, bool, collection of names or dict
        Which variables are suggested on a log scale; see :func:`log_scales`. Default: linear
        for every variable of the paper's bounds (each spans less than a decade).

    Examples
    --------
    >>> import optuna
    >>> from flexmech_problems import get_problem
    >>> from flexmech_problems.integrations.optuna import make_objective
    >>> objective = make_objective(get_problem("slider-crank-combined"))
    >>> study = optuna.create_study(directions=objective.directions)
    >>> study.optimize(objective, n_trials=5)
    """
    return Objective(problem, log=log)
