"""pymoo's DE with its generation loop on numpy arrays (same runs, bit for bit).

:class:`ArrayDE` is :class:`pymoo.algorithms.soo.nonconvex.de.DE` (same constructor and
``Variant``) whose trial vectors (pymoo's ``Variant.do`` with the population read from arrays),
improvement replacement and ranking run on arrays mirrored from its population. Each step is
pymoo's code with ``pop.get``/``Population.new``/``pop.set`` replaced by the arrays they read and
write; the random draws are the same calls in the same order.
"""

from __future__ import annotations

import numpy as np
from pymoo.algorithms.soo.nonconvex.de import DE, de_differential
from pymoo.core.variable import get
from pymoo.operators.crossover.binx import mut_binomial
from pymoo.operators.crossover.expx import mut_exp
from pymoo.operators.repair.bounds_repair import repair_random_init
from pymoo.operators.selection.rnd import fast_fill_random

from ._array_base import ArrayLoopMixin
from ._array_steps import fitness_order, groups, improved, infill_population, mutation_arrays, set_rank

__all__ = ["ArrayDE"]


class ArrayDE(ArrayLoopMixin, DE):
    """pymoo's DE, its loop on arrays; see :func:`~flexmech_problems.algorithms.get_algorithm`
    with ``implementation="array"``."""

    _rank = None

    def _rank_pop(self):
        """``FitnessSurvival().do(problem, self.pop, return_indices=True)``: ranks stored."""
        rank = np.argsort(fitness_order(self._F[:, 0], self._cv))
        set_rank(self.pop, rank)
        self._rank = rank
        self._rank_ref = self.pop

    def _ranks(self):
        if getattr(self, "_rank_ref", None) is not self.pop:  # a population set from outside
            self._rank = np.array([ind.data.get("rank") for ind in self.pop])
            self._rank_ref = self.pop
        return self._rank

    def _initialize_advance(self, infills=None, **kwargs):
        self._sync()
        self._rank_pop()

    def _trials(self, n_offsprings):
        """``Variant.do(problem, pop, n_offsprings)`` as the trial vectors' ``X``."""
        v, problem, rs = self.mating, self.problem, self.random_state
        X = self._X
        n_pop = len(X)
        v.control.tell(pop=self.pop)
        # control.do(n_offsprings) sets nothing for NoParameterControl without parameters (the
        # only control reproduced, see _array_base.unsupported) and draws from a fresh generator
        # of its own, not the algorithm's: skipped
        sel, n_diffs = get(v.selection, v.n_diffs, size=n_offsprings)
        H = groups(sel, n_diffs)
        F, CR, jitter = get(v.F, v.CR, v.jitter, size=n_offsprings)
        donor = np.full((n_offsprings, problem.n_var), np.nan)
        for (sel_type, nd), targets in H.items():
            n_matings, n_parents = len(targets), 1 + 2 * nd
            P = np.full([n_matings, n_parents], -1)
            itself = np.array(targets)[:, None]

            def best():
                return rs.choice(np.where(self._ranks() == 0)[0], replace=True, size=n_matings)

            if sel_type == "rand":
                fast_fill_random(P, n_pop, columns=range(n_parents), Xp=itself, random_state=rs)
            elif sel_type == "best":
                P[:, 0] = best()
                fast_fill_random(P, n_pop, columns=range(1, n_parents), Xp=itself, random_state=rs)
            elif sel_type == "target-to-best":
                P[:, 0] = targets
                P[:, 1] = best()
                fast_fill_random(P, n_pop, columns=range(2, n_parents), Xp=itself, random_state=rs)
            else:
                raise Exception("Unknown selection method.")
            XX = np.swapaxes(X[P], 0, 1)
            Xp = de_differential(XX, F[targets], jitter[targets], random_state=rs)
            if problem.has_bounds():
                Xp = repair_random_init(Xp, XX[0], *problem.bounds(), random_state=rs)
            donor[targets] = Xp
        trial = np.full((n_offsprings, problem.n_var), np.nan)
        crossover = get(v.crossover, size=n_offsprings)
        for name, K in groups(crossover).items():
            _target, _donor, _CR = X[K], donor[K], CR[K]
            if name == "bin":
                M = mut_binomial(len(K), problem.n_var, _CR, at_least_once=True, random_state=rs)
                _trial = np.copy(_target)
                _trial[M] = _donor[M]
            elif name == "exp":
                M = mut_exp(len(K), problem.n_var, _CR, at_least_once=True, random_state=rs)
                _trial = np.copy(_target)
                _trial[M] = _donor[M]
            elif name == "line":
                w = rs.random((len(K), 1)) * _CR[:, None]
                _trial = _target + w * (_donor - _target)
            elif name == "hypercube":
                w = rs.random((len(K), _target.shape[1])) * _CR[:, None]
                _trial = _target + w * (_donor - _target)
            else:
                raise Exception(f"Unknown crossover variant: {name}")
            trial[K] = _trial
        # Population.new(X=trial), then the variant's mutation; its repair is NoRepair (checked)
        return mutation_arrays(v.mutation, problem, trial, rs)

    def _infill(self):
        self._sync()
        trial = self._trials(self.n_offsprings)
        index = np.arange(len(trial))
        if self.n_offsprings < self.pop_size:
            index = self.random_state.permutation(len(trial))[: self.n_offsprings]
            trial = trial[index]
        return infill_population(trial, self.n_iter, index=index)

    def _advance(self, infills=None, **kwargs):
        assert infills is not None, "This algorithms uses the AskAndTell interface thus infills must to be provided."
        self._sync()
        I = np.array([ind.data["index"] for ind in infills])  # noqa: E741
        Xo, Fo, cvo = self._arrays_of(infills)
        better = improved(self.problem, self._F[I], self._cv[I], self._X[I], Fo, cvo, Xo, self._eps)
        rows = I[better]
        # pymoo's self.pop[I] = ImprovementReplacement().do(...) writes into self.pop in place;
        # the arrays follow row for row
        self.pop[rows] = infills[better]
        self._X[rows], self._F[rows], self._cv[rows] = Xo[better], Fo[better], cvo[better]
        self._rank_pop()

    def _set_optimum(self, **kwargs):
        self._sync()
        self.opt = self.pop[self._ranks() == 0]
