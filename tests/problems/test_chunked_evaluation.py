"""A large population on the numpy path is simulated in chunks, with the one-call results."""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems import _base


@pytest.mark.parametrize("name", ["slider-crank-combined", "four-bar-multi"])
def test_chunks_give_the_one_call_results(name, monkeypatch):
    problem = fm.get_problem(name)
    problem.use_fused = False
    rng = np.random.default_rng(5)
    x = problem.xl + (problem.xu - problem.xl) * rng.random((23, problem.n_var))
    whole = problem.evaluate(x, return_values_of=["F", "G", "E"], return_as_dictionary=True)
    calls = []
    simulate = problem.simulate
    monkeypatch.setattr(problem, "simulate", lambda X, *a, **k: calls.append(len(X)) or simulate(X, *a, **k))
    monkeypatch.setattr(_base, "EVAL_CHUNK", 5)
    chunked = problem.evaluate(x, return_values_of=["F", "G", "E"], return_as_dictionary=True)
    assert calls == [5, 5, 5, 5, 3]
    for key in ("F", "G", "E"):
        np.testing.assert_array_equal(chunked[key], whole[key], err_msg=key)
