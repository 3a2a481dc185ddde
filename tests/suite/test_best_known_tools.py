"""The tools behind the suite's best-known values (`feasible_best`, `polish`, `reference_front`)
on small analytic problems whose answers are known in closed form, so that they are checked
without the slow reruns of every recipe."""

import numpy as np
import pytest
from pymoo.core.problem import Problem

from flexmech_problems.suite._best_known import feasible_best, polish, reference_front


class Disc(Problem):
    """min (x - 2.2)^2 + (y - 2.6)^2 s.t. x + y <= 4.4 on [1, 3]^2: the optimum is the projection
    of (2.2, 2.6) on the line, (2.0, 2.4), f = 0.08. Counts its evaluations by point."""

    def __init__(self, variables=None):
        super().__init__(n_var=2, n_obj=1, n_ieq_constr=1, xl=[1.0, 1.0], xu=[3.0, 3.0])
        self.points = []
        if variables:
            self.variables = variables

    def _evaluate(self, X, out, *args, **kwargs):
        self.points.extend(map(tuple, X))
        out["F"] = ((X[:, 0] - 2.2) ** 2 + (X[:, 1] - 2.6) ** 2)[:, None]
        out["G"] = (X[:, 0] + X[:, 1] - 4.4)[:, None]


class Free(Problem):
    def __init__(self):
        super().__init__(n_var=2, n_obj=1, xl=[1.0, 1.0], xu=[3.0, 3.0])

    def _evaluate(self, X, out, *args, **kwargs):
        out["F"] = ((X[:, 0] - 2.2) ** 2 + (X[:, 1] - 2.6) ** 2)[:, None]


def test_feasible_best_skips_infeasible_and_non_finite_rows():
    p = Disc()
    X = np.array([[2.2, 2.6], [2.0, 2.4], [1.5, 1.5], [2.1, 2.3]])  # the first is infeasible (x + y = 4.8)
    f, x = feasible_best(p, X)
    assert f == pytest.approx(0.08) and x.tolist() == [2.0, 2.4]
    assert feasible_best(p, np.array([[3.0, 3.0], [2.5, 2.5]])) == (None, None)
    # several constraint columns: a row must meet all of them
    class Two(Disc):
        def __init__(self):
            Problem.__init__(self, n_var=2, n_obj=1, n_ieq_constr=2, xl=[1.0, 1.0], xu=[3.0, 3.0])

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = X[:, :1]
            out["G"] = np.column_stack([X[:, 0] - 2.0, X[:, 1] - 2.0])
    f, x = feasible_best(Two(), np.array([[1.0, 2.5], [1.5, 1.5], [2.5, 1.0]]))
    assert f == 1.5 and x.tolist() == [1.5, 1.5]
    f, x = feasible_best(Free(), np.array([[np.nan, 2.0], [2.2, 2.6]]))
    assert f == 0.0


def test_polish_reaches_the_constrained_optimum_and_counts_distinct_evaluations():
    p = Disc()
    f, x, n = polish(p, [1.5, 1.5])
    assert f == pytest.approx(0.08, abs=1e-8)
    np.testing.assert_allclose(x, [2.0, 2.4], atol=1e-5)
    assert x[0] + x[1] <= 4.4 + 1e-9
    # SLSQP ends on the line x + y = 4.4, where rounding leaves G = +9e-16: polish steps back
    # towards the start until feasible instead of discarding the optimum
    # the count: the minimiser's evaluations of distinct points (cached), fewer than all the
    # problem saw (the feasibility checks of the start and the end come on top)
    # start check (1) + the minimiser's n + end check (1) + at most 4 steps back
    assert len(p.points) - 6 <= n <= len(p.points) - 2 and n >= 3
    assert len(set(p.points[1:1 + n])) == n  # each point evaluated once (the cache)


def test_polish_without_constraints_and_when_it_cannot_improve():
    f, x, _ = polish(Free(), [1.2, 2.9])
    np.testing.assert_allclose(x, [2.2, 2.6], atol=1e-5)
    # from the optimum: the start comes back unchanged
    p = Disc()
    f0, x0, _ = polish(p, [2.0, 2.4])
    assert f0 == pytest.approx(0.08) and x0.tolist() == [2.0, 2.4]
    # an infeasible start whose polish stays infeasible: inf and the start
    class Never(Disc):
        def _evaluate(self, X, out, *args, **kwargs):
            super()._evaluate(X, out)
            out["G"] = np.ones((len(X), 1))
    f, x, _ = polish(Never(), [1.5, 1.5])
    assert f == np.inf and x.tolist() == [1.5, 1.5]


def test_polish_keeps_the_material_column_in_its_interval():
    p = Disc(variables=("material", "y"))
    f, x, _ = polish(p, [1.5, 1.5])  # material interval [1, 2): x stays below 2
    assert 1.0 < x[0] < 2.0 and x[0] == pytest.approx(2.0, abs=1e-6)
    assert x[1] == pytest.approx(2.4, abs=1e-5)  # the constraint binds at x = 2


def test_reference_front_is_sorted_non_dominated_with_its_reference_point():
    class Bi(Problem):
        """f1 = x, f2 = 1 - sqrt(x) + y^2 on [0, 1]^2: the front is y = 0, f2 = 1 - sqrt(f1)."""

        def __init__(self):
            super().__init__(n_var=2, n_obj=2, xl=[0.0, 0.0], xu=[1.0, 1.0])

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = np.column_stack([X[:, 0], 1.0 - np.sqrt(X[:, 0]) + X[:, 1] ** 2])

    ref = reference_front(Bi(), seeds=[0, 1], n_evals=600, pop_size=20)
    F = np.array(ref["front"])
    assert F.ndim == 2 and F.shape[1] == 2 and len(F) >= 10
    assert np.all(np.diff(F[:, 0]) > 0) and np.all(np.diff(F[:, 1]) < 0)  # sorted, non-dominated, unique
    np.testing.assert_allclose(F[:, 1], 1 - np.sqrt(F[:, 0]), atol=0.05)  # near the true front
    np.testing.assert_allclose(ref["ref_point"], 1.1 * F.max(axis=0))
    from pymoo.indicators.hv import HV

    assert ref["hypervolume"] == pytest.approx(HV(ref_point=np.array(ref["ref_point"]))(F))
    assert 0.0 < ref["hypervolume"] < float(np.prod(ref["ref_point"]))
