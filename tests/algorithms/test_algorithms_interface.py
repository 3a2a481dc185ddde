"""pymoo integration of ICA, ABC, ACOR and SA.

Reproducibility, bounds, ask-and-tell, history, callbacks, pickling mid-run,
verbose display, extra evaluated attributes, and the registry.
"""

from __future__ import annotations

import os
import pickle
import sys

import numpy as np
import pytest
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from pymoo.problems import get_problem
from pymoo.problems.static import StaticProblem

sys.path.insert(0, os.path.dirname(__file__))
from algo_problems import ConstrainedSphere, Rastrigin, Sphere  # noqa: E402

from flexmech_problems.algorithms import (  # noqa: E402
    ABC,
    ACOR,
    ICA,
    SA,
    get_algorithm,
    list_algorithms,
)

OURS = {
    "ICA": lambda: ICA(pop_size=20, n_imperialists=4),
    "ABC": lambda: ABC(pop_size=20),
    "ACOR": lambda: ACOR(archive_size=20, n_ants=10),
    "SA": lambda: SA(pop_size=10),
}
N_GEN = 25


def run(name, problem, seed, n_gen=N_GEN, **kwargs):
    return minimize(problem, OURS[name](), ("n_gen", n_gen), seed=seed, **kwargs)


def pop_X(res):
    return res.pop.get("X")


@pytest.fixture(params=sorted(OURS))
def name(request):
    return request.param


@pytest.fixture(params=["unconstrained", "constrained"])
def problem(request):
    return Rastrigin(4) if request.param == "unconstrained" else ConstrainedSphere(4)


# ---------------------------------------------------------------------------
# reproducibility
# ---------------------------------------------------------------------------


def test_same_seed_bit_identical(name, problem):
    a, b = run(name, problem, 7), run(name, problem, 7)
    assert np.array_equal(a.X, b.X)
    assert np.array_equal(a.F, b.F)
    assert np.array_equal(pop_X(a), pop_X(b))
    assert np.array_equal(a.pop.get("F"), b.pop.get("F"))
    assert a.algorithm.evaluator.n_eval == b.algorithm.evaluator.n_eval


def test_different_seeds_differ(name, problem):
    a, b = run(name, problem, 1), run(name, problem, 2)
    assert not np.array_equal(pop_X(a), pop_X(b))
    assert not np.array_equal(a.X, b.X)


def test_global_numpy_state_not_used(name):
    """Results depend on ``seed`` only, not on numpy's global RNG."""
    np.random.seed(0)
    a = run(name, Sphere(3), 5, n_gen=10)
    np.random.seed(123)
    b = run(name, Sphere(3), 5, n_gen=10)
    assert np.array_equal(pop_X(a), pop_X(b))


# ---------------------------------------------------------------------------
# bounds
# ---------------------------------------------------------------------------


class RecordingBoxProblem(Problem):
    """Sphere with its optimum (the origin) outside the box ``[1, 3] x [-2, -1] x [0.5, 4]``.

    Records every evaluated point, so the tests can check the bounds.
    """

    def __init__(self):
        super().__init__(n_var=3, n_obj=1, xl=np.array([1.0, -2.0, 0.5]),
                         xu=np.array([3.0, -1.0, 4.0]), vtype=float)
        self.seen = []

    def _evaluate(self, x, out, *args, **kwargs):
        self.seen.append(np.array(x, copy=True))
        out["F"] = (x**2).sum(axis=1)


def test_bounds_respected(name):
    problem = RecordingBoxProblem()
    res = minimize(problem, OURS[name](), ("n_gen", 40), seed=3, copy_algorithm=False)
    X = np.vstack(res.problem.seen)
    assert X.shape[0] == res.algorithm.evaluator.n_eval
    assert np.all(X >= problem.xl) and np.all(X <= problem.xu)
    # the optimum is the box corner closest to the origin
    np.testing.assert_allclose(res.X, [1.0, -1.0, 0.5], atol=0.3)


@pytest.mark.parametrize("repair", ["clip", "reflect"])
def test_bound_repair_options(name, repair):
    problem = RecordingBoxProblem()
    algorithm = OURS[name]()
    algorithm.bound_repair = repair
    minimize(problem, algorithm, ("n_gen", 10), seed=0, copy_algorithm=False)
    X = np.vstack(problem.seen)
    assert np.all(X >= problem.xl) and np.all(X <= problem.xu)


def test_unbounded_or_multiobjective_rejected(name):
    with pytest.raises(ValueError, match="single-objective"):
        minimize(get_problem("zdt1"), OURS[name](), ("n_gen", 2), seed=0)
    unbounded = Problem(n_var=2, n_obj=1)
    with pytest.raises(ValueError, match="bounds"):
        OURS[name]().setup(unbounded, termination=("n_gen", 2), seed=0)


# ---------------------------------------------------------------------------
# ask and tell, termination, history, callbacks, display
# ---------------------------------------------------------------------------


def test_ask_and_tell_equals_minimize(name, problem):
    ref = run(name, problem, 11)

    algorithm = OURS[name]()
    algorithm.setup(problem, termination=("n_gen", N_GEN), seed=11)
    while algorithm.has_next():
        pop = algorithm.ask()
        # evaluate "outside" the algorithm, then hand the values back
        out = problem.evaluate(pop.get("X"), return_as_dictionary=True)
        algorithm.evaluator.eval(StaticProblem(problem, **out), pop)
        algorithm.tell(infills=pop)
    res = algorithm.result()

    assert np.array_equal(res.X, ref.X)
    assert np.array_equal(res.F, ref.F)
    assert np.array_equal(pop_X(res), pop_X(ref))
    assert algorithm.evaluator.n_eval == ref.algorithm.evaluator.n_eval


def test_n_evals_termination(name):
    res = minimize(Sphere(3), OURS[name](), ("n_evals", 300), seed=0)
    n_eval = res.algorithm.evaluator.n_eval
    assert 300 <= n_eval < 300 + 20  # stops after the batch that reaches the budget


def test_save_history(name):
    res = run(name, Sphere(3), 0, n_gen=12, save_history=True)
    assert len(res.history) == 12
    gens = [h.n_gen for h in res.history]
    assert gens == list(range(1, 13))
    n_evals = [h.evaluator.n_eval for h in res.history]
    assert all(np.diff(n_evals) > 0)
    # elitist optimum: never gets worse
    best = [h.opt[0].F[0] for h in res.history]
    assert all(np.diff(best) <= 0)
    assert best[-1] == res.F[0]


class CountingCallback(Callback):
    def __init__(self):
        super().__init__()
        self.data["n_gen"] = []
        self.data["n_eval"] = []

    def notify(self, algorithm):
        self.data["n_gen"].append(algorithm.n_gen)
        self.data["n_eval"].append(algorithm.evaluator.n_eval)


def test_callback_called_every_generation(name):
    callback = CountingCallback()
    res = minimize(Sphere(3), OURS[name](), ("n_gen", 9), seed=0, callback=callback,
                   copy_algorithm=False)
    cb = res.algorithm.callback
    assert cb.data["n_gen"] == list(range(1, 10))
    assert cb.data["n_eval"][-1] == res.algorithm.evaluator.n_eval


def test_verbose_display(name, capsys):
    run(name, ConstrainedSphere(3), 0, n_gen=4, verbose=True)
    out = capsys.readouterr().out
    for column in ("n_gen", "n_eval", "cv_min", "f_min"):
        assert column in out
    assert len([line for line in out.splitlines() if line.strip().startswith("4 |")]) == 1


# ---------------------------------------------------------------------------
# pickling mid-run
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("stop_after", [1, 6, 7])
def test_pickle_mid_run_and_continue(name, problem, stop_after):
    ref = run(name, problem, 21)

    algorithm = OURS[name]()
    algorithm.setup(problem, termination=("n_gen", N_GEN), seed=21)
    for _ in range(stop_after):
        algorithm.next()
    if name == "ABC":
        assert algorithm.phase == ("onlooker" if stop_after % 2 == 0 else "employed")
    clone = pickle.loads(pickle.dumps(algorithm))
    res = clone.run()

    assert np.array_equal(res.X, ref.X)
    assert np.array_equal(res.F, ref.F)
    assert np.array_equal(pop_X(res), pop_X(ref))


# ---------------------------------------------------------------------------
# pymoo result objects and extra evaluated attributes
# ---------------------------------------------------------------------------


def test_result_fields_and_extra_attributes(name):
    problem = ConstrainedSphere(4)
    res = run(name, problem, 0, n_gen=30)
    assert res.X.shape == (4,)
    assert res.F.shape == (1,)
    assert res.CV.shape == (1,) and res.CV[0] == 0.0
    assert len(res.opt) == 1
    np.testing.assert_array_equal(res.opt.get("X")[0], res.X)
    # the per-individual error term written by the problem is carried through
    E, F = res.pop.get("E", "F")
    np.testing.assert_allclose(np.ravel(E), F[:, 0] - problem.f_opt)
    np.testing.assert_allclose(np.ravel(res.opt.get("E"))[0], res.F[0] - problem.f_opt)
    # res.opt is the best solution in the final population or better
    f_pop, cv_pop = res.pop.get("F", "CV")
    feasible = cv_pop[:, 0] <= 0
    assert res.F[0] <= f_pop[feasible, 0].min()


def test_returns_least_infeasible_when_asked(name):
    """A problem with no feasible point: res.opt follows pymoo's return_least_infeasible."""

    class Infeasible(Problem):
        def __init__(self):
            super().__init__(n_var=2, n_obj=1, n_ieq_constr=1, xl=-1.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = x[:, 0]
            out["G"] = 1.0 + (x**2).sum(axis=1)

    res = minimize(Infeasible(), OURS[name](), ("n_gen", 15), seed=0)
    assert res.X is None
    algorithm = OURS[name]()
    algorithm.return_least_infeasible = True
    res = minimize(Infeasible(), algorithm, ("n_gen", 15), seed=0)
    assert res.CV[0] == pytest.approx(1.0, abs=0.05)


# ---------------------------------------------------------------------------
# registry
# ---------------------------------------------------------------------------


SOO = ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"]


def test_list_algorithms():
    names = list_algorithms()
    assert names[:7] == SOO
    assert {"NSGA2", "NSGA3", "MOEAD"} <= set(names)
    assert "ACOR" in list_algorithms(include_aliases=True)


@pytest.mark.parametrize("alias,cls", [("ica", ICA), ("Abc", ABC), ("ac", ACOR), ("ACOR", ACOR),
                                       ("acor", ACOR), ("sa", SA)])
def test_get_algorithm_case_insensitive(alias, cls):
    assert isinstance(get_algorithm(alias), cls)


def test_get_algorithm_unknown_lists_names():
    with pytest.raises(ValueError) as err:
        get_algorithm("tabu")
    for name in SOO + ["NSGA2", "NSGA3", "MOEAD", "ACOR"]:
        assert name in str(err.value)


@pytest.mark.parametrize("name", SOO)
def test_evaluations_per_generation(name):
    """pop_size is the number of evaluations per generation (ICA: colonies <= pop_size)."""
    pop_size = 20
    kwargs = {"archive_size": 20} if name == "AC" else {}
    res = minimize(Sphere(4), get_algorithm(name, pop_size=pop_size, **kwargs), ("n_gen", 12),
                   seed=0, save_history=True)
    n_evals = np.array([h.evaluator.n_eval for h in res.history])
    per_gen = np.diff(np.r_[0, n_evals])
    if name == "ICA":
        assert per_gen[0] == pop_size
        n_emp = np.array([h.n_empires for h in res.history])
        np.testing.assert_array_equal(per_gen[1:], pop_size - n_emp[:-1])
    else:
        np.testing.assert_array_equal(per_gen, pop_size)


def test_multi_objective_entries():
    problem = get_problem("dtlz2", n_var=7, n_obj=3)
    with pytest.raises(ValueError, match="n_obj"):
        get_algorithm("NSGA3", pop_size=20)
    for name in ("NSGA2", "NSGA3", "MOEAD"):
        algorithm = get_algorithm(name, pop_size=20, n_obj=3)
        res = minimize(problem, algorithm, ("n_gen", 3), seed=0)
        assert res.F.shape[1] == 3
    nsga3 = get_algorithm("nsga3", pop_size=20, n_obj=3)
    assert len(nsga3.ref_dirs) <= 20 and nsga3.pop_size == 20
    moead = get_algorithm("moead", pop_size=20, n_obj=2)
    assert len(moead.ref_dirs) == 20


def test_kwargs_forwarded():
    assert get_algorithm("ABC", pop_size=10, limit=7).limit == 7
    assert get_algorithm("ABC", pop_size=10).n_sources == 10
    assert get_algorithm("AC", pop_size=10).n_ants == 10
    assert get_algorithm("AC", pop_size=10).archive_size == 50
    assert get_algorithm("ICA", beta=1.5).beta == 1.5
    assert get_algorithm("SA", pop_size=7, T0=3.0).T0 == 3.0


class SometimesFails(Problem):
    """Sphere whose evaluation 'fails' (NaN objective, NaN constraint) on part of the box."""

    def __init__(self, constrained):
        super().__init__(n_var=3, n_obj=1, n_ieq_constr=1 if constrained else 0, xl=-2.0, xu=2.0)

    def _evaluate(self, x, out, *args, **kwargs):
        f = ((x - 0.5) ** 2).sum(axis=1)
        bad = x[:, 0] < -0.5
        f[bad] = np.nan
        out["F"] = f
        if self.n_ieq_constr:
            g = 0.2 - x[:, 1]
            g[bad & (x[:, 2] > 0)] = np.nan
            out["G"] = g[:, None]


@pytest.mark.parametrize("constrained", [False, True])
def test_failed_evaluations_lose(name, constrained):
    """NaN objectives/constraints are treated as worst: no crash, no RuntimeWarning, finite result."""
    res = run(name, SometimesFails(constrained), 0, n_gen=30)
    assert np.isfinite(res.F[0]) and res.X[0] >= -0.5
    assert res.F[0] < 0.5


# -- issue 11: options and pop_size are checked by get_algorithm -----------------------------------
@pytest.mark.parametrize("name,kwargs,match", [
    ("ABC", dict(limmit=3), r"ABC: unknown option 'limmit' \(did you mean 'limit'\?\); valid options: .*limit"),
    ("ABC", dict(limit=-3), r"ABC: option limit must be an integer in \[1, inf\); got -3"),
    ("ICA", dict(beta=0), r"ICA: option beta must be a number in \(0, inf\); got 0"),
    ("SA", dict(chi0=1.5), "SA: option chi0"),
    ("DE", dict(CR=3.0), "DE: option CR"),
    ("DE", dict(variant="DE/x"), "DE: Please provide a valid variant"),
    ("DE", dict(eliminate_duplicates=True), "DE: unknown option 'eliminate_duplicates'"),
    ("AC", dict(archive_size=1), "AC: option archive_size"),
    ("GA", dict(popsize=10), "did you mean 'pop_size'"),
    ("ABC", dict(pop_size=1), r"ABC: pop_size \(food sources; the colony has 2 \* pop_size bees\) must be an "
                              r"integer in \[2, 1000000\]; got 1"),
    ("GA", dict(pop_size=0), r"GA: pop_size must be an integer in \[2,"),
    ("DE", dict(pop_size=-5), r"DE: pop_size must be an integer in \[4,"),
    ("GA", dict(pop_size=2.5), "got 2.5"),
    ("GA", dict(pop_size="10"), "got '10'"),
    ("PSO", dict(pop_size=True), "got True"),
    ("NSGA3", dict(n_obj=1), "n_obj must be >= 2"),
    ("NSGA3", dict(n_obj=0), r"n_obj must be an integer in \[1, 10\]"),
    (None, {}, "algorithm name must be a string"),
])
def test_get_algorithm_refuses_bad_options(name, kwargs, match):
    with pytest.raises(ValueError, match=match):
        get_algorithm(name, **kwargs)


def test_accepted_options_still_pass():
    assert get_algorithm("ABC", pop_size=2, limit=3).n_sources == 2  # the message's minimum is accepted
    assert get_algorithm("DE", pop_size=4, CR=0.9, F=0.6, variant="DE/rand/1/bin").pop_size == 4
    assert get_algorithm("ICA", pop_size=2, beta=1.5).pop_size == 2
    get_algorithm("GA", pop_size=np.int64(10), seed=1, verbose=False)


def test_moead_is_not_offered_for_constrained_problems():
    import flexmech_problems as fm
    from pymoo.optimize import minimize

    problem = fm.get_problem("slider-crank-multi")
    assert "MOEAD" not in fm.list_algorithms(problem=problem)
    assert fm.list_algorithms(problem=problem) == ["NSGA2", "NSGA3"]
    assert "MOEAD" not in fm.list_algorithms(problem=fm.get_problem("four-bar-combined"))
    with pytest.raises(ValueError, match="MOEAD .*does not handle constraints.*NSGA2 or NSGA3"):
        minimize(problem, get_algorithm("MOEAD", n_obj=3, pop_size=6), ("n_gen", 1), seed=1)


@pytest.mark.parametrize("make, message", [
    (lambda: ACOR(archive_size=1), "ACOR needs archive_size >= 2"),
    (lambda: ACOR(n_ants=0), "ACOR needs n_ants >= 1"),
    (lambda: ABC(pop_size=3), "ABC needs pop_size >= 4 (at least two food sources)"),
    (lambda: ABC(modification_rate=1.5), "modification_rate must be None or in (0, 1]"),
    (lambda: SA(pop_size=0), "SA needs pop_size >= 1"),
    (lambda: SA(chi0=1.0), "chi0 must be in (0, 1)"),
    (lambda: ICA(pop_size=1), "ICA needs pop_size >= 2"),
])
def test_bad_parameters_are_refused_with_their_range(make, message):
    with pytest.raises(ValueError) as info:
        make()
    assert str(info.value) == message


def test_the_smallest_allowed_settings_run():
    for algorithm in (ACOR(archive_size=2, n_ants=1), ABC(pop_size=4), SA(pop_size=1), ICA(pop_size=2)):
        res = minimize(Sphere(n_var=3), algorithm, ("n_evals", 40), seed=1)
        assert res.algorithm.evaluator.n_eval >= 40 and np.isfinite(res.F).all()
