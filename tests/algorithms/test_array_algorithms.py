"""The array versions of pymoo's GA, DE and PSO reproduce pymoo's own runs bit for bit.

pymoo (0.6.2) is the reference: every test runs pymoo's class and the array class on the same
problem, options and seed and compares, generation by generation, the population (``X``, ``F``,
``G``, ``CV`` and the per-individual data pymoo stores: ``rank``, ``n_gen``, ``index``, ``V``),
the optimum, and at the end ``res.X``/``F``/``G``/``CV``, the evaluations and the campaign
tracker's history, all by ``tobytes`` (bit equality, NaN included). The problems include the
package's constrained syntheses and a small problem built to hit pymoo's corner cases:
objective and violation ties (the tournaments' random tie-breaks), NaN objectives (neither
smaller nor larger), infeasible generations and exact duplicates (duplicate elimination).
"""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.algorithms.soo.nonconvex.de import DE
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.algorithms.soo.nonconvex.pso import PSO
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.algorithms import BestSoFar, get_algorithm, run_lockstep
from flexmech_problems.algorithms._array_base import unsupported
from flexmech_problems.algorithms._array_de import ArrayDE
from flexmech_problems.algorithms._array_ga import ArrayGA
from flexmech_problems.algorithms._array_pso import ArrayPSO
from flexmech_problems.algorithms._evaluator import BulkEvaluator, get_array

PAIRS = {"GA": (GA, ArrayGA), "DE": (DE, ArrayDE), "PSO": (PSO, ArrayPSO)}


class Plateaus(Problem):
    """Quantised objective and constraint on ``[0, 1]^4``: many exact ties in F and in CV, an
    infeasible half (``G = floor(3 x0) / 3 - 0.5 > 0`` for ``x0 >= 2/3``), NaN objectives for
    ``x1 > 0.9`` (a failed evaluation), and a grid that makes exact duplicates likely."""

    def __init__(self, constrained=True):
        super().__init__(n_var=4, n_obj=1, n_ieq_constr=1 if constrained else 0, xl=np.zeros(4), xu=np.ones(4))

    def _evaluate(self, x, out, *args, **kwargs):
        f = np.floor(np.abs(x - 0.3).sum(axis=1) * 4.0) / 4.0
        out["F"] = np.where(x[:, 1] > 0.9, np.nan, f)
        if self.n_ieq_constr:
            out["G"] = (np.floor(x[:, 0] * 3.0) / 3.0 - 0.5)[:, None]


class Trace(Callback):
    """Every generation's population and optimum, as bytes."""

    def __init__(self):
        super().__init__()
        self.steps = []

    def notify(self, algorithm):
        pop = algorithm.pop
        opt = algorithm.opt
        data = [sorted((k, repr(v)) for k, v in ind.data.items()) for ind in pop]
        self.steps.append(tuple(get_array(pop, k).tobytes() for k in ("X", "F", "G", "CV"))
                          + (repr(data), None if opt is None else get_array(opt, "X").tobytes(),
                             int(algorithm.evaluator.n_eval)))


class Both(Callback):
    def __init__(self, *callbacks):
        super().__init__()
        self.callbacks = callbacks

    def notify(self, algorithm):
        for c in self.callbacks:
            c.notify(algorithm)


def _run(cls, problem, seed, n_evals, pop_size, options):
    trace, tracker = Trace(), BestSoFar()
    options = dict(options)
    if cls in (GA, ArrayGA):
        options.setdefault("eliminate_duplicates", True)
    algorithm = cls(pop_size=pop_size, evaluator=BulkEvaluator(), **options)
    res = minimize(problem, algorithm, ("n_evals", n_evals), seed=seed, callback=Both(trace, tracker))
    return res, trace, tracker


def _as_bytes(v):
    return None if v is None else np.asarray(v).tobytes()


def assert_same_runs(name, problem, seed, n_evals=400, pop_size=16, options=()):
    ref_cls, array_cls = PAIRS[name]
    ref, ref_trace, ref_tracker = _run(ref_cls, problem, seed, n_evals, pop_size, dict(options))
    new, new_trace, new_tracker = _run(array_cls, problem, seed, n_evals, pop_size, dict(options))
    what = f"{name} {type(problem).__name__} seed {seed} {dict(options)}"
    assert type(new.algorithm) is array_cls and type(ref.algorithm) is ref_cls
    assert len(new_trace.steps) == len(ref_trace.steps) > 2, what
    for gen, (a, b) in enumerate(zip(ref_trace.steps, new_trace.steps), start=1):
        assert a == b, f"{what}: generation {gen} differs"
    for key in ("X", "F", "G", "CV"):
        assert _as_bytes(getattr(new, key)) == _as_bytes(getattr(ref, key)), f"{what}: res.{key}"
    assert new.algorithm.evaluator.n_eval == ref.algorithm.evaluator.n_eval, what
    assert repr(new_tracker.history()) == repr(ref_tracker.history()), what  # NaN != NaN: by repr
    assert new_tracker.best.x.tobytes() == ref_tracker.best.x.tobytes(), what
    # the generators end in the same state: the same draws were made
    assert new.algorithm.random_state.bit_generator.state == ref.algorithm.random_state.bit_generator.state, what
    return ref, new


@pytest.mark.parametrize("name", ["GA", "DE", "PSO"])
@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_corner_cases_problem(name, seed):
    assert_same_runs(name, Plateaus(), seed)


@pytest.mark.parametrize("name", ["GA", "DE", "PSO"])
@pytest.mark.parametrize("seed", [1, 2])
def test_unconstrained_problem(name, seed):
    assert_same_runs(name, Plateaus(constrained=False), seed, n_evals=300)


@pytest.mark.parametrize("name", ["GA", "DE", "PSO"])
@pytest.mark.parametrize("problem, seed", [("slider-crank-combined", 1), ("slider-crank-velocity", 2),
                                           ("slider-crank-displacement", 3), ("four-bar-combined", 4)])
def test_syntheses(name, problem, seed):
    assert_same_runs(name, fm.get_problem(problem), seed, n_evals=300, pop_size=12)


@pytest.mark.parametrize("options", [
    {"eliminate_duplicates": False},
    {"n_offsprings": 7},
    {"n_offsprings": 30},
    {"pop_size": 9},  # odd: the last mating's second child truncated
])
def test_ga_options(options):
    options = dict(options)
    pop_size = options.pop("pop_size", 16)
    for seed in (1, 2):
        assert_same_runs("GA", Plateaus(), seed, pop_size=pop_size, options=options)


@pytest.mark.parametrize("variant", ["DE/rand/1/bin", "DE/best/2/exp", "DE/target-to-best/1/bin",
                                     "DE/rand/1/line", "DE/best/1/hypercube"])
def test_de_variants(variant):
    for seed in (1, 2):
        assert_same_runs("DE", Plateaus(), seed, options={"variant": variant, "CR": 0.7, "F": 0.6})


@pytest.mark.parametrize("options", [{"jitter": True}, {"n_offsprings": 10}, {"variant": "DE/rand/1/bin",
                                                                            "n_offsprings": 5}])
def test_de_options(options):
    assert_same_runs("DE", Plateaus(), 3, options=options)


@pytest.mark.parametrize("options", [{"adaptive": False}, {"pertube_best": False}, {"initial_velocity": "zero"},
                                     {"w": 0.5, "c1": 1.0, "c2": 3.0, "max_velocity_rate": 0.5}])
def test_pso_options(options):
    for seed in (1, 2):
        assert_same_runs("PSO", Plateaus(), seed, options=options)


def test_the_corner_cases_happen(monkeypatch):
    """The corner-case problem does make the paths the comparisons are meant to cover happen:
    random tie-breaks in the tournaments, NaN objectives, violation ties among infeasible
    designs, and offspring refilled after duplicate elimination."""
    from pymoo.algorithms.soo.nonconvex import ga as ga_module

    from flexmech_problems.algorithms import _array_ga

    ties, rounds, evaluated = [], [], []
    compare = ga_module.compare

    def counting(a, a_val, b, b_val, method, return_random_if_equal=False, random_state=None):
        if not (a_val < b_val or a_val > b_val):
            ties.append(1)
        return compare(a, a_val, b, b_val, method=method, return_random_if_equal=return_random_if_equal,
                       random_state=random_state)

    mutation = _array_ga.mutation_arrays

    def counted(*args, **kwargs):
        rounds.append(1)
        return mutation(*args, **kwargs)

    class Recorded(Plateaus):
        def _evaluate(self, x, out, *args, **kwargs):
            super()._evaluate(x, out, *args, **kwargs)
            evaluated.append((np.ravel(out["F"]), np.ravel(out["G"])))

    monkeypatch.setattr(ga_module, "compare", counting)
    monkeypatch.setattr(_array_ga, "mutation_arrays", counted)
    ref, new = assert_same_runs("GA", Recorded(), 1)
    assert len(ties) > 50  # tournaments decided by random_state.choice
    F = np.concatenate([f for f, _ in evaluated])
    G = np.concatenate([g for _, g in evaluated])
    assert np.isnan(F).sum() > 10
    assert (G > 0).sum() > 10 and len(np.unique(G[G > 0])) < (G > 0).sum()  # violation ties
    assert len(rounds) > new.algorithm.n_gen  # some generations needed a second mating round


def test_ask_and_tell_and_a_population_set_from_outside():
    """The mirror follows a population replaced between steps (it is read again)."""
    problem = Plateaus()
    runs = []
    for cls in (DE, ArrayDE):
        algorithm = cls(pop_size=10, evaluator=BulkEvaluator())
        algorithm.setup(problem, termination=("n_gen", 12), seed=5)
        while algorithm.has_next():
            pop = algorithm.ask()
            algorithm.evaluator.eval(problem, pop)
            algorithm.tell(infills=pop)
            if algorithm.n_gen == 6:  # reorder the population from outside
                algorithm.pop = algorithm.pop[::-1].copy()
        res = algorithm.result()
        runs.append((res.X.tobytes(), res.F.tobytes(), get_array(algorithm.pop, "X").tobytes()))
    assert runs[0] == runs[1]


def test_lockstep_with_the_array_algorithms():
    problem = fm.get_problem("slider-crank-combined")
    seeds = [4, 5]
    for name in ("GA", "DE", "PSO"):
        together = run_lockstep(problem, [get_algorithm(name, pop_size=10, implementation="array") for _ in seeds],
                                ("n_evals", 120), seeds)
        for s, a in zip(seeds, together):
            b = minimize(problem, get_algorithm(name, pop_size=10), ("n_evals", 120), seed=s)
            assert type(a.algorithm).__name__ == "Array" + name and type(b.algorithm).__name__ == name
            assert a.X.tobytes() == b.X.tobytes() and a.F.tobytes() == b.F.tobytes(), (name, s)
            assert get_array(a.pop, "X").tobytes() == get_array(b.pop, "X").tobytes(), (name, s)


def test_get_algorithm_implementations():
    assert type(get_algorithm("GA")) is GA
    assert type(get_algorithm("DE", implementation="array")) is ArrayDE
    assert type(get_algorithm("PSO", implementation="auto")) is ArrayPSO
    assert type(get_algorithm("GA", implementation="auto", eliminate_duplicates=False)) is ArrayGA
    # this package's own algorithms have one implementation, on arrays already
    assert type(get_algorithm("ABC", implementation="array")).__name__ == "ABC"
    with pytest.raises(ValueError, match="implementation must be one of 'pymoo', 'array', 'auto'; got 'numpy'"):
        get_algorithm("GA", implementation="numpy")


def test_unreproduced_configurations_are_refused_or_fall_back():
    from pymoo.core.repair import Repair
    from pymoo.operators.selection.rnd import RandomSelection

    class Clip(Repair):
        def _do(self, problem, X, **kwargs):
            return np.clip(X, problem.xl, problem.xu)

    with pytest.raises(ValueError, match="GA: implementation='array' does not reproduce pymoo with selection other"):
        get_algorithm("GA", implementation="array", selection=RandomSelection())
    with pytest.raises(ValueError, match="PSO: implementation='array' does not reproduce pymoo with a repair"):
        get_algorithm("PSO", implementation="array", repair=Clip())
    # "auto" builds pymoo's own class then, which runs as before
    assert type(get_algorithm("GA", implementation="auto", selection=RandomSelection())) is GA
    assert type(get_algorithm("PSO", implementation="auto", repair=Clip())) is PSO
    assert unsupported(get_algorithm("NSGA2")) == "NSGA2 (GA, DE and PSO only)"
    # an array class set up for a configuration it does not reproduce says so
    algorithm = ArrayGA(pop_size=10, selection=RandomSelection())
    with pytest.raises(ValueError, match="ArrayGA: the array loop does not reproduce pymoo with selection"):
        algorithm.setup(Plateaus(), termination=("n_gen", 2), seed=1)


def test_another_pymoo_version_falls_back(monkeypatch):
    import pymoo

    monkeypatch.setattr(pymoo, "__version__", "0.7.0")
    assert type(get_algorithm("DE", implementation="auto")) is DE
    with pytest.raises(ValueError, match=r"pymoo 0.7.0 \(checked against 0.6.2 only\)"):
        get_algorithm("DE", implementation="array")


def test_campaign_runs_use_the_array_loops():
    from flexmech_problems.campaigns.runner import RunSpec, _algorithm

    spec = RunSpec(campaign="c", problem="slider-crank-combined", algorithm="GA", seed=1, pop_size=10, n_evals=100)
    assert type(_algorithm(spec)) is ArrayGA
    spec = RunSpec(campaign="c", problem="slider-crank-combined", algorithm="PSO", seed=1, pop_size=10, n_evals=100,
                   algorithm_options={"implementation": "pymoo"})
    assert type(_algorithm(spec)) is PSO


@pytest.mark.parametrize("name", ["GA", "DE", "PSO"])
def test_save_history_and_verbose_output_are_pymoos(name, capsys):
    """pymoo's save_history (a deep copy of the algorithm per generation) and its verbose table
    (PSO's with w, c1, c2 and the strategy) come out the same."""
    out = []
    for cls in PAIRS[name]:
        res = minimize(Plateaus(), cls(pop_size=10, evaluator=BulkEvaluator()), ("n_gen", 6), seed=7,
                       save_history=True, verbose=True)
        text = capsys.readouterr().out
        hist = [(get_array(h.pop, "X").tobytes(), get_array(h.opt, "F").tobytes()) for h in res.history]
        out.append((text, hist))
    assert len(out[0][1]) == 6 and out[0][0].count("\n") >= 6
    assert out[0] == out[1]
