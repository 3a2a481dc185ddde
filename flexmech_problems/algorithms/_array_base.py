"""What the array versions of pymoo's GA, DE and PSO share: the population's numpy mirror, the
infill step without ``Population.set``, the optimum, and the check of what they reproduce.

An array algorithm keeps ``self._X`` (designs), ``self._F`` (objectives, 2-d) and ``self._cv``
(pymoo's ``CV[:, 0]``) in step with ``self.pop``: every population it makes itself comes with
its arrays (:meth:`ArrayLoopMixin._mirror`); one set from outside (``algorithm.pop = ...``
between steps) is read again on the next step (:meth:`ArrayLoopMixin._sync`, by identity).
"""

from __future__ import annotations

import numpy as np
from pymoo.core.population import Population

from ._array_steps import cv_eps, optimum_index, population_arrays

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.algorithm import Algorithm

__all__ = ["VERIFIED_PYMOO", "ArrayLoopMixin", "unsupported"]


def _plain_operator(op, base) -> bool:
    """An operator whose ``do`` and ``__call__`` are pymoo's ``base`` ones (only its array
    ``_do`` is its own), with no type cast or built-in repair after it."""
    from pymoo.core.operator import Operator

    return (isinstance(op, base) and type(op).do is base.do and type(op).__call__ is Operator.__call__
            and getattr(op, "vtype", None) is None and getattr(op, "repair", None) is None)


def _no_repair(repair) -> bool:
    from pymoo.core.repair import NoRepair

    return type(repair) is NoRepair


#: the pymoo versions whose GA, DE and PSO code the array versions were written from and
#: checked against, run for run (another version may draw or order differently: "auto" then
#: builds pymoo's own classes)
VERIFIED_PYMOO = ("0.6.2",)


def unsupported(algorithm: Algorithm) -> str | None:
    """Why the array version of ``algorithm`` (a pymoo GA, DE or PSO as configured) would not
    reproduce it, or None when it does.

    Reproduced: GA with pymoo's ``Mating`` of a tournament selection by ``comp_by_cv_and_fitness``,
    any crossover and mutation whose ``do`` is pymoo's (SBX, PM, ... with any parameters),
    ``FitnessSurvival`` and default or no duplicate elimination; DE with any ``Variant`` string
    (``DE/rand|best|target-to-best/1|2/bin|exp|line|hypercube``) and its fixed parameters
    (``NoParameterControl``); PSO with any of its own options. Everywhere: no repair, and
    pymoo's version one of :data:`VERIFIED_PYMOO`.
    """
    from pymoo.algorithms.soo.nonconvex.de import DE, Variant
    from pymoo.algorithms.soo.nonconvex.ga import GA, FitnessSurvival, comp_by_cv_and_fitness
    from pymoo.algorithms.soo.nonconvex.pso import PSO
    from pymoo.core.crossover import Crossover
    from pymoo.core.duplicate import DefaultDuplicateElimination, NoDuplicateElimination, default_attr
    from pymoo.core.mating import Mating
    from pymoo.core.mutation import Mutation
    from pymoo.operators.control import NoParameterControl
    from pymoo.operators.selection.tournament import TournamentSelection

    import pymoo

    if pymoo.__version__ not in VERIFIED_PYMOO:
        return f"pymoo {pymoo.__version__} (checked against {', '.join(VERIFIED_PYMOO)} only)"
    if isinstance(algorithm, GA):
        m = algorithm.mating
        if type(m) is not Mating:
            return f"mating {type(m).__name__} (pymoo's Mating only)"
        sel = m.selection
        if type(sel) is not TournamentSelection or sel.func_comp is not comp_by_cv_and_fitness:
            return "selection other than TournamentSelection(func_comp=comp_by_cv_and_fitness)"
        if not (isinstance(sel.pressure, (int, np.integer)) and sel.pressure >= 2):
            return f"tournament pressure {sel.pressure!r} (an integer >= 2 only)"
        if not _plain_operator(m.crossover, Crossover):
            return f"crossover {type(m.crossover).__name__} with its own do, a vtype or a repair"
        if not _plain_operator(m.mutation, Mutation):
            return f"mutation {type(m.mutation).__name__} with its own do, a vtype or a repair"
        if type(algorithm.survival) is not FitnessSurvival:
            return f"survival {type(algorithm.survival).__name__} (FitnessSurvival only)"
        ed = algorithm.eliminate_duplicates
        if m.eliminate_duplicates is not ed:
            return "a mating with its own duplicate elimination"
        if not (type(ed) is NoDuplicateElimination
                or (type(ed) is DefaultDuplicateElimination and ed.func is default_attr)):
            return f"duplicate elimination {type(ed).__name__} (default or none only)"
        if not (_no_repair(algorithm.repair) and _no_repair(m.repair)):
            return "a repair"
        return None
    if isinstance(algorithm, DE):
        v = algorithm.mating
        if type(v) is not Variant:
            return f"variant {type(v).__name__} (pymoo's Variant only)"
        if type(v.control) is not NoParameterControl or v.control.params:
            return f"parameter control {type(v.control).__name__} (fixed parameters only)"
        if not _plain_operator(v.mutation, Mutation):
            return f"mutation {type(v.mutation).__name__} with its own do, a vtype or a repair"
        if not (_no_repair(algorithm.repair) and _no_repair(v.repair)):
            return "a repair"
        return None
    if isinstance(algorithm, PSO):
        if not _no_repair(algorithm.repair):
            return "a repair"
        return None
    return f"{type(algorithm).__name__} (GA, DE and PSO only)"


class ArrayLoopMixin:
    """Mixed in before pymoo's GA, DE or PSO: the numpy mirror of ``self.pop`` and the steps
    every array algorithm shares."""

    _pop_ref = None
    _X = _F = _cv = None

    def _setup(self, problem, **kwargs):
        reason = unsupported(self)
        if reason is not None:
            raise ValueError(f"{type(self).__name__}: the array loop does not reproduce pymoo with {reason}; "
                             "use implementation='pymoo'")
        if problem.n_obj != 1:
            raise ValueError(f"{type(self).__name__} is single-objective; the problem has n_obj={problem.n_obj}")
        self._eps = cv_eps()
        ed = getattr(self, "eliminate_duplicates", None)
        self._dedup_eps = getattr(ed, "epsilon", None)  # None: no duplicate elimination
        self._pop_ref = None
        return super()._setup(problem, **kwargs)

    # -- the mirror -----------------------------------------------------------

    @staticmethod
    def _arrays_of(pop):
        return population_arrays(pop)

    def _mirror(self, pop, X, F, cv):
        """Make ``pop`` the population, with its arrays."""
        self.pop = pop
        self._X, self._F, self._cv = X, F, cv
        self._pop_ref = pop

    def _sync(self):
        """Read the arrays again if ``self.pop`` is not the population they mirror."""
        if self._pop_ref is not self.pop:
            pop = self.pop
            self._mirror(pop, *population_arrays(pop))

    # -- pymoo hooks ----------------------------------------------------------

    def infill(self) -> Population | None:
        """``Algorithm.infill``: the array algorithms' own infills carry ``n_gen``/``n_iter``
        already (:func:`~._array_steps.infill_population`), so only the first is set here."""
        alg: Any = self  # a mixin: the attributes are pymoo's Algorithm's
        if alg.problem is None:
            raise Exception("Please call `setup(problem)` before calling next().")
        if not alg.is_initialized:
            alg._initialize()
            infills = alg._initialize_infill()
            if infills is not None:
                infills.set("n_gen", alg.n_iter)
                infills.set("n_iter", alg.n_iter)
            return infills
        return alg._infill()

    def _set_optimum(self):
        """``filter_optimum(self.pop, least_infeasible=True)`` for one objective."""
        self._sync()
        if self.pop is None or len(self.pop) == 0:
            self.opt = None
            return
        self.opt = Population.create(self.pop[optimum_index(self._F[:, 0], self._cv, self._eps)])
