"""BestSoFar against a brute-force record of every population it looked at (Deb's rules: the
lowest objective among feasible designs, else the lowest violation), with and without a
scalarising `objective_of`, on a constrained problem whose early generations are infeasible."""

import os
import sys

import numpy as np
from pymoo.core.callback import Callback
from pymoo.optimize import minimize

sys.path.insert(0, os.path.dirname(__file__))
from algo_problems import ConstrainedSphere  # noqa: E402

from flexmech_problems.algorithms import ABC, BestSoFar  # noqa: E402


class Record(Callback):
    def __init__(self):
        super().__init__()
        self.rows = []

    def notify(self, algorithm):
        for pop in (algorithm.opt, algorithm.pop):
            if pop is not None and len(pop):
                self.rows.append((pop.get("X").copy(), pop.get("F")[:, 0].copy(), pop.get("CV")[:, 0].copy(),
                                  pop.get("G").copy()))


class Both(Callback):
    def __init__(self, *cbs):
        super().__init__()
        self.cbs = cbs

    def notify(self, algorithm):
        for cb in self.cbs:
            cb.notify(algorithm)


def _deb_best(rows, scale=1.0):
    X, F, CV, G = (np.concatenate(v) for v in zip(*rows))
    F = scale * F
    feas = CV <= 0
    i = np.flatnonzero(feas)[np.argmin(F[feas])] if feas.any() else int(np.argmin(CV))
    return X[i], F[i], CV[i], G[i]


def test_best_so_far_is_debs_best_of_everything_seen():
    problem = ConstrainedSphere()
    for scale, objective_of in ((1.0, None), (2.0, lambda F: 2.0 * F[:, 0])):
        tracker, record = BestSoFar(objective_of=objective_of), Record()
        history = []
        minimize(problem, ABC(pop_size=10), ("n_evals", 300), seed=4, callback=Both(record, tracker))
        x, f, cv, g = _deb_best(record.rows, scale)
        b = tracker.best
        assert b.feasible and cv <= 0
        np.testing.assert_array_equal(b.x, x)
        assert b.f == f and b.cv == cv
        np.testing.assert_array_equal(b.g, g)
        # the running record never gets worse once feasible
        best_f = [v for v in tracker.best_f if v is not None]
        assert best_f and np.all(np.diff(best_f) <= 0)
        assert tracker.best_f[-1] == f
