"""Lockstep runs equal independent runs with the same seeds, bit for bit, with fewer calls."""

import numpy as np
import pytest
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.algorithms._lockstep import run_lockstep


def _same(a, b, what):
    np.testing.assert_array_equal(a.X, b.X, err_msg=what)
    np.testing.assert_array_equal(a.F, b.F, err_msg=what)
    assert a.algorithm.evaluator.n_eval == b.algorithm.evaluator.n_eval, what
    assert a.algorithm.n_gen == b.algorithm.n_gen, what
    for key in ("X", "F", "G"):
        np.testing.assert_array_equal(a.pop.get(key), b.pop.get(key), err_msg=f"{what} pop {key}")


@pytest.mark.parametrize("name", ["ICA", "ABC", "AC", "SA", "DE", "GA", "PSO"])
def test_lockstep_equals_independent_runs(name):
    # the evaluation budget ends the runs at different generations for ICA (its colonies vary)
    problem = fm.get_problem("four-bar-combined")
    seeds = [1, 2, 3]
    calls = []
    evaluate = problem.evaluate

    def counted(*a, **k):
        calls.append(1)
        return evaluate(*a, **k)

    alone = [minimize(problem, fm.get_algorithm(name, pop_size=12), ("n_evals", 150), seed=s) for s in seeds]
    independent_calls = sum(r.algorithm.n_gen for r in alone)
    problem.evaluate = counted
    try:
        together = run_lockstep(problem, [fm.get_algorithm(name, pop_size=12) for _ in seeds], ("n_evals", 150), seeds)
    finally:
        del problem.evaluate
    for s, a, b in zip(seeds, together, alone):
        _same(a, b, f"{name} seed {s}")
    # one call per generation for the whole cell, not one per run and generation
    assert len(calls) <= max(r.algorithm.n_gen for r in alone) < independent_calls


def test_lockstep_on_the_slider_crank_and_its_checks():
    problem = fm.get_problem("slider-crank-combined")
    together = run_lockstep(problem, [fm.get_algorithm("DE", pop_size=10)] * 2, ("n_gen", 4), [7, 8])
    for s, a in zip((7, 8), together):
        _same(a, minimize(problem, fm.get_algorithm("DE", pop_size=10), ("n_gen", 4), seed=s), f"DE seed {s}")
    with pytest.raises(ValueError, match="one algorithm per seed"):
        run_lockstep(problem, [fm.get_algorithm("DE")], ("n_gen", 2), [1, 2])
