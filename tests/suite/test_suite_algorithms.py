"""The suite's own algorithms on a constrained problem: what reaches Optuna's study (constraints,
error terms, objective) is what pymoo evaluated, the population size is the one asked, and
pymoo's CMA-ES keeps the real objectives of infeasible designs."""

import warnings

import numpy as np
import pytest
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.integrations._optuna._objective import CONSTRAINTS_ATTR
from flexmech_problems.suite._algorithms import OptunaSamplerAlgorithm, suite_algorithm

pytest.importorskip("optuna")


@pytest.fixture(scope="module")
def problem():
    # the four-bar: a third of its box is not Grashof, so many trials violate a constraint
    return fm.get_problem("four-bar-combined")


@pytest.mark.parametrize("sampler", ["tpe", "cmaes"])
def test_the_study_records_what_pymoo_evaluated(problem, sampler):
    if sampler == "cmaes":
        pytest.importorskip("cmaes")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning escapes (CmaEsSampler's are silenced on purpose)
        res = minimize(problem, OptunaSamplerAlgorithm(sampler, pop_size=8), ("n_evals", 24), seed=3)
    study = res.algorithm.study
    trials = study.trials
    assert len(trials) == 24
    X = np.array([[t.params[n] for n in problem.variables] for t in trials])
    out = problem.evaluate(X, return_values_of=["F", "G", "E"], return_as_dictionary=True)
    G = np.array([t.user_attrs[CONSTRAINTS_ATTR] for t in trials])
    np.testing.assert_allclose(G, np.nan_to_num(out["G"], nan=1e3, posinf=1e3, neginf=-1e3), rtol=1e-12)
    assert np.any(G.max(axis=1) > 0)  # some trials infeasible: the check is not vacuous
    F = np.array([t.value for t in trials])
    np.testing.assert_allclose(F, np.where(np.isfinite(out["F"][:, 0]), out["F"][:, 0], 1e3), rtol=1e-12)
    for j, name in enumerate(problem.error_names):
        got = np.array([t.user_attrs[name] for t in trials])
        np.testing.assert_allclose(got, out["E"][:, j], rtol=1e-12, equal_nan=True)


def test_suite_algorithms_take_the_population_size():
    assert suite_algorithm("TPE", pop_size=7).pop_size == 7
    assert suite_algorithm("OPTUNA-CMAES", pop_size=9).pop_size == 9
    assert suite_algorithm("cmaes", pop_size=6).options["popsize"] == 6
    with pytest.raises(ValueError, match="unknown suite algorithm 'nope'"):
        suite_algorithm("nope", pop_size=5)


def test_cmaes_keeps_the_objectives_of_infeasible_designs(problem):
    seen = []

    def record(algorithm):
        pop = algorithm.pop
        seen.append((pop.get("X").copy(), pop.get("F")[:, 0].copy(), pop.get("CV")[:, 0].copy()))

    minimize(problem, suite_algorithm("CMAES", pop_size=10), ("n_evals", 60), seed=2, callback=record)
    X, F, CV = (np.concatenate(v) for v in zip(*seen))
    assert np.any(CV > 0)  # infeasible designs were evaluated: the check is not vacuous
    assert np.all(np.isfinite(F))  # cma was told inf, the population keeps the real objectives
    np.testing.assert_allclose(F, problem.evaluate(X, return_values_of=["F"])[:, 0], rtol=1e-12)
