"""pymoo's PSO with its generation loop on numpy arrays (same runs, bit for bit).

:class:`ArrayPSO` is :class:`pymoo.algorithms.soo.nonconvex.pso.PSO` (same constructor, same
LHS initialisation and initial velocities) whose velocity update (pymoo's ``pso_equation``,
redrawn up to 20 times for particles out of the box, then ``repair_random_init``), perturbation
of the best personal best (a polynomial mutation with a random ``eta``), improvement replacement
and parameter adaptation run on arrays mirrored from the personal bests (``self.pop``) and the
particles (``self.particles``).
"""

from __future__ import annotations

import numpy as np
from pymoo.algorithms.soo.nonconvex.pso import PSO, pso_equation
from pymoo.core.population import Population
from pymoo.operators.crossover.dex import repair_random_init
from pymoo.operators.mutation.pm import PM
from pymoo.operators.repair.bounds_repair import is_out_of_bounds_by_problem

from ._array_base import ArrayLoopMixin
from ._array_steps import fitness_order, improved, infill_population, mutation_arrays, set_rank

__all__ = ["ArrayPSO"]


class ArrayPSO(ArrayLoopMixin, PSO):
    """pymoo's PSO, its loop on arrays; see :func:`~flexmech_problems.algorithms.get_algorithm`
    with ``implementation="array"``."""

    _particles_ref = None
    _PX = _PV = None
    _sbest_X = None

    def _particle_arrays(self):
        """``self.particles.get("X", "V")``, from the mirror unless the particles were set from
        outside."""
        if self._particles_ref is not self.particles:
            parts = self.particles
            n = len(parts)
            self._PX = np.array([ind.X for ind in parts]).reshape(n, -1)
            self._PV = np.array([ind.data.get("V") for ind in parts]).reshape(n, -1)
            self._particles_ref = parts
        return self._PX, self._PV

    def _initialize_advance(self, infills=None, **kwargs):
        super()._initialize_advance(infills=infills, **kwargs)  # pymoo's: the initial velocities
        self._sync()

    def _infill(self):
        self._sync()
        problem, rs = self.problem, self.random_state
        X, V = self._particle_arrays()
        P_X = self._X
        n = len(self.pop)
        # _social_best(): the optimum repeated once per personal best
        S_X = np.repeat(np.asarray(self.opt[0].X)[None, :], n, axis=0)
        Xp, Vp = pso_equation(X, P_X, S_X, V, self.V_max, self.w, self.c1, self.c2, random_state=rs)
        if problem.has_bounds():
            for _ in range(20):
                m = is_out_of_bounds_by_problem(problem, Xp)
                if len(m) == 0:
                    break
                Xp[m], Vp[m] = pso_equation(X[m], P_X[m], S_X[m], V[m], self.V_max, self.w, self.c1, self.c2,
                                            random_state=rs)
            Xp = repair_random_init(Xp, X, *problem.bounds(), random_state=rs)
        # Population.new(X=Xp, V=Vp) copies every row; the perturbed best's X is set afterwards
        Xoff = np.array(Xp, copy=True)
        if self.pertube_best:
            # FitnessSurvival().do(problem, pbest, n_survive=1, return_indices=True): ranks stored
            S = fitness_order(self._F[:, 0], self._cv)
            set_rank(self.pop, np.argsort(S))
            k = int(S[0])
            mut = PM(prob=0.9, eta=rs.uniform(5, 30), at_least_once=False)
            Xoff[k] = mutation_arrays(mut, problem, P_X[k:k + 1].copy(), rs)[0]
        self.sbest = Population([self.opt[0]] * n)  # what pymoo keeps; _adapt reads S_X
        self._sbest_X = S_X
        off = infill_population(Xoff, self.n_iter, V=Vp)
        self._next_particles = (off, Xoff, Vp)
        return off

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, ("This algorithms uses the AskAndTell interface thus 'infills' must to be "
                                     "provided.")
        self._sync()
        self.particles = infills
        pending = getattr(self, "_next_particles", None)
        if pending is not None and pending[0] is infills:
            self._PX, self._PV, self._particles_ref = pending[1], pending[2], infills
        self._next_particles = None
        Xo, Fo, cvo = self._arrays_of(infills)
        has_improved = improved(self.problem, self._F, self._cv, self._X, Fo, cvo, Xo, self._eps)
        self.pop[has_improved] = infills[has_improved]
        self._X[has_improved], self._F[has_improved], self._cv[has_improved] = (
            Xo[has_improved], Fo[has_improved], cvo[has_improved])
        if self.adaptive:
            self._adapt()

    def _adapt(self):
        """pymoo's ``PSO._adapt`` with the personal bests' ``X`` and the social best's from the
        arrays (``pop.get("X")``, ``sbest.get("X")``)."""
        from pymoo.algorithms.soo.nonconvex.pso import S1_exploration, S2_exploitation, S3_convergence, S4_jumping_out
        from pymoo.util.misc import norm_eucl_dist

        X = self._X
        w, c1, c2 = self.w, self.c1, self.c2
        D = norm_eucl_dist(self.problem, X, X)
        mD = D.sum(axis=1) / (len(self.pop) - 1)
        _min, _max = mD.min(), mD.max()
        g_D = norm_eucl_dist(self.problem, self._sbest_X, X).mean()
        f = (g_D - _min) / (_max - _min + 1e-32)
        S = np.array([S1_exploration(f), S2_exploitation(f), S3_convergence(f), S4_jumping_out(f)])
        strategy = S.argmax() + 1
        delta = 0.05 + (self.random_state.random() * 0.05)
        if strategy == 1:
            c1 += delta
            c2 -= delta
        elif strategy == 2:
            c1 += 0.5 * delta
            c2 -= 0.5 * delta
        elif strategy == 3:
            c1 += 0.5 * delta
            c2 += 0.5 * delta
        elif strategy == 4:
            c1 -= delta
            c2 += delta
        c1 = max(1.5, min(2.5, c1))
        c2 = max(1.5, min(2.5, c2))
        if c1 + c2 > 4.0:
            c1 = 4.0 * (c1 / (c1 + c2))
            c2 = 4.0 * (c2 / (c1 + c2))
        w = 1 / (1 + 1.5 * np.exp(-2.6 * f))
        self.f = f
        self.strategy = strategy
        self.c1 = c1
        self.c2 = c2
        self.w = w
