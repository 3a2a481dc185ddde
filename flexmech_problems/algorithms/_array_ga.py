"""pymoo's GA with its generation loop on numpy arrays (same runs, bit for bit).

:class:`ArrayGA` is :class:`pymoo.algorithms.soo.nonconvex.ga.GA` (same constructor, same
operator objects, same initialisation) whose mating (binary tournaments by violation and
fitness, SBX, polynomial mutation, duplicate elimination, refilled up to ``n_max_iterations``
times) and fitness survival run on arrays mirrored from its population (``_array_steps``).
Its populations still hold pymoo's ``Individual`` objects with the same contents (``X``, ``F``,
``G``, ``CV``, ``rank``, ``n_gen``), so callbacks, ``res.pop`` and ``res.opt`` read as they do
from pymoo's GA.
"""

from __future__ import annotations

import math

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import GA

from ._array_base import ArrayLoopMixin
from ._array_steps import (
    crossover_arrays,
    eliminate_duplicates,
    fitness_order,
    infill_population,
    mutation_arrays,
    set_rank,
    tournament_by_cv_and_fitness,
)

__all__ = ["ArrayGA"]


class ArrayGA(ArrayLoopMixin, GA):
    """pymoo's GA, its loop on arrays; see :func:`~flexmech_problems.algorithms.get_algorithm`
    with ``implementation="array"``. Raises ``ValueError`` at ``setup`` for an operator it does
    not reproduce (:func:`~flexmech_problems.algorithms._array_base.unsupported`)."""

    def _mate(self):
        """``self.mating.do(problem, pop, n_offsprings)`` as the offspring's ``X``."""
        problem, rs, mating = self.problem, self.random_state, self.mating
        X, F, cv = self._X, self._F, self._cv
        f = F[:, 0]
        n_offsprings = self.n_offsprings
        dedup = self._dedup_eps is not None
        off = np.empty((0, problem.n_var))
        n_infills = 0
        while len(off) < n_offsprings:
            n_remaining = n_offsprings - len(off)
            n_matings = math.ceil(n_remaining / mating.crossover.n_offsprings)
            parents = tournament_by_cv_and_fitness(f, cv, n_matings, mating.crossover.n_parents,
                                                   mating.selection.pressure, rs)
            _off = crossover_arrays(mating.crossover, problem, X, parents, rs)
            _off = mutation_arrays(mating.mutation, problem, _off, rs)
            if dedup:
                _off = _off[eliminate_duplicates(_off, [X, off], self._dedup_eps)]
            if len(off) + len(_off) > n_offsprings:
                _off = _off[:n_offsprings - len(off)]
            off = _off if len(off) == 0 else (off if len(_off) == 0 else np.concatenate([off, _off]))
            n_infills += 1
            if n_infills >= mating.n_max_iterations:
                break
        return off

    def _infill(self):
        self._sync()
        off = self._mate()
        if len(off) == 0:
            self.termination.force_termination = True
            return None
        if len(off) < self.n_offsprings and self.verbose:
            print("WARNING: Mating could not produce the required number of (unique) offsprings!")
        return infill_population(off, self.n_iter)

    def _advance(self, infills=None, **kwargs):
        self._sync()
        pop = self.pop
        X, F, cv = self._X, self._F, self._cv
        if infills is not None:
            Xo, Fo, cvo = self._arrays_of(infills)
            pop = type(pop).merge(pop, infills)
            if len(infills):
                X, F, cv = (np.concatenate([X, Xo]), np.concatenate([F, Fo]), np.concatenate([cv, cvo]))
        if len(pop) == 0:
            return
        n_survive = min(self.pop_size, len(pop))
        S = fitness_order(F[:, 0], cv)
        set_rank(pop, np.argsort(S))
        keep = S[:n_survive]
        self._mirror(pop[keep], X[keep], F[keep], cv[keep])
