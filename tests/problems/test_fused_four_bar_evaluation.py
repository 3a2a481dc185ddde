"""Four-bar problems evaluate through the fused kernel with the reference path's F, G and E."""

import numpy as np
import pytest

import flexmech_problems as fm


def _both(problem, x):
    fused = problem.evaluate(x, return_values_of=["F", "G", "E"], return_as_dictionary=True)
    problem.use_fused = False
    try:
        ref = problem.evaluate(x, return_values_of=["F", "G", "E"], return_as_dictionary=True)
    finally:
        problem.use_fused = True
    return fused, ref


def _close(fused, ref, what):
    for key in ("F", "G", "E"):
        assert np.all(np.isfinite(fused[key]))
        # errors of the target design itself are zero to rounding: compared absolutely there
        np.testing.assert_allclose(fused[key], ref[key], rtol=1e-12, atol=1e-15, err_msg=f"{what} {key}")


@pytest.mark.parametrize("normalization", ["candidate", "target"])
@pytest.mark.parametrize("preset", ["paper", "default"])
def test_problem_parity(preset, normalization):
    # the paper preset is get_problem's; the default model is the simulator's own defaults
    overrides = {} if preset == "paper" else {"geometric_stiffness": True, "rotating_frame": True,
                                              "initial_state": "quasi-static", "h": 0.9, "a": 10.0}
    problem = fm.get_problem("four-bar-combined", normalization=normalization, **overrides)
    rng = np.random.default_rng(21)
    x = problem.xl + (problem.xu - problem.xl) * rng.random((120, problem.n_var))
    x[0] = fm.problems.FOUR_BAR_TARGET if preset == "paper" else x[0]
    fused, ref = _both(problem, x)
    _close(fused, ref, preset)
    infeasible = np.any(ref["G"] > 0, axis=1)
    assert infeasible.any() and not infeasible.all()


def test_multiobjective_and_single_term_parity(monkeypatch):
    rng = np.random.default_rng(22)
    for name in ("four-bar-multi", "four-bar-coupler-path", "four-bar-follower-deflection"):
        problem = fm.get_problem(name)
        x = problem.xl + (problem.xu - problem.xl) * rng.random((40, problem.n_var))
        _close(*_both(problem, x), name)
    # the environment variable forces the reference path too
    problem = fm.get_problem("four-bar-combined")
    calls = []
    monkeypatch.setattr(problem, "simulate", lambda *a, **k: calls.append(1) or type(problem).simulate(*a, **k))
    problem.evaluate(x)
    assert not calls
    monkeypatch.setenv("FLEXMECH_FUSED", "0")
    problem.evaluate(x)
    assert calls
