"""The bulk evaluator stores what pymoo's Evaluator stores, in the same individuals, to the bit."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.core.evaluator import Evaluator
from pymoo.core.individual import Individual, calc_cv
from pymoo.core.population import Population
from pymoo.core.problem import Problem

from flexmech_problems import get_problem
from flexmech_problems.algorithms import get_algorithm
from flexmech_problems.algorithms._evaluator import BulkEvaluator, get_array


class Mixed(Problem):
    """Two objectives, three inequality and two equality constraints, an extra ``E`` column and
    a per-design scalar ``S``: every kind of value an evaluator stores. The constraint values
    span many magnitudes, so that a sum in another order than pymoo's would round differently."""

    def __init__(self):
        super().__init__(n_var=3, n_obj=2, n_ieq_constr=3, n_eq_constr=2, xl=-1.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x.sum(axis=1), (x**2).sum(axis=1)])
        out["G"] = np.column_stack([1e16 * x[:, 0], x[:, 1] - 0.1, 3.0 * x[:, 2] ** 3 + 1e-7])
        out["H"] = np.column_stack([x[:, 0] - x[:, 1], 1e8 * x[:, 2]])
        out["E"] = x[:, :2] * 7.0
        out["S"] = x[:, 2] + 1.0


def _fields(ind):
    """Everything an individual holds, arrays as (dtype, shape, bytes, owns its data)."""
    def norm(v):
        if isinstance(v, np.ndarray):
            return ("array", v.dtype.str, v.shape, v.tobytes(), bool(v.flags["OWNDATA"]))
        if isinstance(v, np.generic):
            return ("scalar", v.dtype.str, v.tobytes())
        return v
    cv = norm(ind.CV)  # pymoo computes it on first access: read it before the cache is compared
    d = {k: norm(v) for k, v in ind.__dict__.items() if k not in ("data", "config")}
    d["data"] = {k: norm(v) for k, v in ind.data.items()}
    d["CV"] = cv
    return d


def _evaluated(evaluator, problem, X):
    pop = Population.new("X", X)
    evaluator.eval(problem, pop)
    return pop


@pytest.mark.parametrize("make", [Mixed, lambda: get_problem("slider-crank-combined"),
                                  lambda: get_problem("four-bar-combined")], ids=["mixed", "slider-crank", "four-bar"])
def test_same_individuals_as_pymoo(make):
    problem = make()
    rng = np.random.default_rng(5)
    X = problem.xl + rng.random((40, problem.n_var)) * (problem.xu - problem.xl)
    X[::4, 0] = 1.5 * X[::4, 1]  # infeasible ones among them (a crank longer than the rod, ...)
    a, b = _evaluated(Evaluator(), problem, X), _evaluated(BulkEvaluator(), problem, X)
    for ia, ib in zip(a, b):
        assert _fields(ia) == _fields(ib)
    assert get_array(a, "CV").tobytes() == get_array(b, "CV").tobytes()
    assert (get_array(b, "CV") > 0).any()


def test_cv_is_pymoos_own_on_adversarial_rows():
    """Rows whose sum depends on the order of the additions: the cached CV equals calc_cv's."""
    rng = np.random.default_rng(0)
    for k in (1, 2, 3, 5, 8, 9, 17):
        G = rng.standard_normal((200, k)) * 10.0 ** rng.integers(-8, 17, (200, k))

        class P(Problem):
            def __init__(self):
                super().__init__(n_var=1, n_obj=1, n_ieq_constr=k, xl=0.0, xu=1.0)

            def _evaluate(self, x, out, *args, **kwargs):
                out["F"] = x[:, :1]
                out["G"] = G

        pop = _evaluated(BulkEvaluator(), P(), np.zeros((200, 1)))
        for ind, g in zip(pop, G):
            assert ind.CV.tobytes() == np.array([calc_cv(G=g, H=np.zeros(0))]).tobytes()


def test_counts_and_skips_like_pymoo():
    problem = Mixed()
    X = np.random.default_rng(1).uniform(-1, 1, (10, 3))
    ev = BulkEvaluator()
    pop = _evaluated(ev, problem, X)
    assert ev.n_eval == 10
    more = Population.merge(pop, Population.new("X", X[:3] * 0.5))
    ev.eval(problem, more)
    assert ev.n_eval == 13  # the ten evaluated ones are skipped
    ind = ev.eval(problem, Individual(X=X[0] * 0.1))
    assert isinstance(ind, Individual) and ind.F.shape == (2,) and ev.n_eval == 14


def test_a_cached_cv_is_kept_as_pymoo_keeps_it():
    """Re-evaluating with skip_already_evaluated=False: pymoo keeps an individual's cached CV
    (its G setter does not reset it), and so does the bulk evaluator."""
    problem = Mixed()
    X = np.random.default_rng(2).uniform(-1, 1, (6, 3))
    pops = []
    for ev in (Evaluator(skip_already_evaluated=False), BulkEvaluator(skip_already_evaluated=False)):
        pop = _evaluated(ev, problem, X)
        cached = [ind.CV for ind in pop]
        for ind in pop:
            ind.X = -ind.X
        ev.eval(problem, pop)
        assert all(ind.CV is c for ind, c in zip(pop, cached))
        pops.append(pop)
    for ia, ib in zip(*pops):
        assert _fields(ia) == _fields(ib)


def test_other_cv_settings_stay_lazy():
    ind = Individual(config=dict(Individual.default_config(), cv_ieq=dict(scale=None, eps=0.5, pow=2, func=np.mean)))
    ind.X = np.array([0.9, 0.9, 0.9])
    pop = Population.create(ind)
    BulkEvaluator().eval(Mixed(), pop)
    assert ind._CV is None  # left to pymoo's Individual.CV, which reads the individual's settings
    assert ind.CV.tobytes() == np.array([calc_cv(G=ind.G, H=ind.H, config=ind.config)]).tobytes()


@pytest.mark.parametrize("name", ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC", "NSGA2"])
def test_every_algorithm_gets_it(name):
    assert type(get_algorithm(name, pop_size=10, n_obj=2 if name == "NSGA2" else None).evaluator) is BulkEvaluator


def test_a_users_evaluator_is_kept():
    class Mine(Evaluator):
        pass

    mine = Mine()
    assert get_algorithm("DE", pop_size=10, evaluator=mine).evaluator is mine
    assert get_algorithm("ICA", pop_size=10, evaluator=mine).evaluator is mine


def test_a_result_of_the_wrong_length_is_refused_as_pymoo_refuses_it():
    class Short(Mixed):
        def _evaluate(self, x, out, *args, **kwargs):
            super()._evaluate(x, out, *args, **kwargs)
            out["E"] = out["E"][:-1]

    X = np.random.default_rng(3).uniform(-1, 1, (5, 3))
    for ev in (Evaluator(), BulkEvaluator()):
        with pytest.raises(Exception, match="Number of values and population size do not match"):
            _evaluated(ev, Short(), X)
