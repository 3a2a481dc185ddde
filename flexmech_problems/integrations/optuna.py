"""Optuna integration: every synthesis problem as an Optuna objective, study and benchmark.

Optuna is imported only when a function of this module runs (importing it is free); Optuna 4
and Optuna 5 are both supported (constraints through ``Trial.set_constraint`` on Optuna 5,
through the samplers' ``constraints_func`` on Optuna 4). See ``docs/optuna.md``.

- :func:`make_objective`: ``objective(trial)`` for ``study.optimize``: suggests the design
  variables by name, reports constraints and error terms, returns the objective(s).
- :func:`optimize_batched`: batched ask-and-tell, one vectorised evaluation per batch.
- :class:`OptunaProblem`, :func:`get_optuna_problem`: optunahub-style benchmark problems
  (``search_space``, ``directions``, ``evaluate``, ``evaluate_constraints``).
- :func:`create_problem_study`, :func:`make_sampler`: seeded studies, in memory or persistent
  and resumable (``create_study`` is its deprecated former name).
- :func:`constraints_func`, :func:`trial_constraints`, :func:`is_feasible`: reading constraints.

Examples
--------
>>> from flexmech_problems import get_problem
>>> from flexmech_problems.integrations.optuna import create_problem_study, make_objective
>>> problem = get_problem("slider-crank-combined")
>>> study = create_problem_study(problem, sampler="tpe", seed=0)   # in memory; storage="run.log" to keep it
>>> study.optimize(make_objective(problem), n_trials=50)
>>> study.best_trial.params
"""

from __future__ import annotations

from typing import Any

from ._optuna._batched import optimize_batched
from ._optuna._benchmark import OptunaProblemBase, get_optuna_problem, optuna_problem_class
from ._optuna._compat import constraints_func, is_feasible, supports_set_constraint, trial_constraints
from ._optuna._objective import INFEASIBLE_VALUE, Objective, make_objective
from ._optuna._objective import _Evaluation
from ._optuna._space import LOG_RANGE_RATIO, log_scales, params_to_design, search_space, suggest_design
from ._optuna._study import (
    SAMPLERS,
    FlockLock,
    create_problem_study,
    create_study,
    default_study_name,
    journal_storage,
    make_sampler,
)

__all__ = [
    "FlockLock",
    "INFEASIBLE_VALUE",
    "LOG_RANGE_RATIO",
    "Objective",
    "ProblemEvaluation",
    "OptunaProblem",
    "OptunaProblemBase",
    "SAMPLERS",
    "constraints_func",
    "create_problem_study",
    "create_study",
    "default_study_name",
    "get_optuna_problem",
    "is_feasible",
    "journal_storage",
    "log_scales",
    "make_objective",
    "make_sampler",
    "optimize_batched",
    "optuna_problem_class",
    "params_to_design",
    "search_space",
    "suggest_design",
    "supports_set_constraint",
    "trial_constraints",
]


class ProblemEvaluation(_Evaluation):
    """What a pymoo problem gives Optuna: variable names, log scales, the batched evaluation of
    designs (paper units) and the per-trial report of objectives and constraints.

    Parameters
    ----------
    problem : pymoo Problem
        With ``n_var``, ``n_obj``, ``xl``, ``xu`` and ``evaluate`` (e.g. ``fm.get_problem(...)``).
    log : bool, sequence of str or None
        Which variables are sampled on a log scale (None: those spanning more than
        ``LOG_RANGE_RATIO``), as in :func:`search_space`.
    """

    def __init__(self, problem: Any, log: Any = None) -> None:
        super().__init__(problem, log)


def __getattr__(name):
    # OptunaProblem derives from optunahub.benchmarks.BaseProblem when optunahub is installed;
    # the class is built on first access so that importing this module stays free.
    if name == "OptunaProblem":
        cls = optuna_problem_class()
        globals()["OptunaProblem"] = cls
        return cls
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | {"OptunaProblem"})
