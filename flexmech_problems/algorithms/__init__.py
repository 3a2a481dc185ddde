"""Population-based metaheuristics as first-class pymoo algorithms.

pymoo ships GA, DE and PSO; this subpackage adds the other methods compared in
the paper -- simulated annealing (:class:`SA`), the imperialist competitive
algorithm (:class:`ICA`), the artificial bee colony (:class:`ABC`) and ant
colony optimization for continuous domains (:class:`ACOR`) -- as subclasses
of :class:`pymoo.core.algorithm.Algorithm`.  They work with
``pymoo.optimize.minimize``, pymoo terminations, callbacks,
``save_history``, ``verbose`` and ask-and-tell, draw all random numbers from
the algorithm's ``random_state`` (reproducible with ``seed``), handle
constraints with Deb's feasibility-first rules and keep their update
equations in pure module-level functions (``_ica``, ``_abc``, ``_acor``,
``_sa``).

:func:`get_algorithm` builds any of ``GA, SA, DE, PSO, ICA, ABC, AC`` (and
``NSGA2, NSGA3, MOEAD``) by name with comparable evaluation budgets; :func:`run_lockstep` runs
one algorithm for several seeds together, their populations evaluated in one call per generation.
:class:`ArrayGA`, :class:`ArrayDE` and :class:`ArrayPSO` are pymoo's GA, DE and PSO with their
generation loops on numpy arrays, the same runs bit for bit (``get_algorithm(...,
implementation="array")``; campaigns use them).
"""

from ._abc import (
    ABC,
    abc_fitness,
    greedy_selection,
    neighbour_solutions,
    onlooker_probabilities,
    select_scouts,
)
from ._acor import ACOR, acor_sigma, acor_weights, sample_ants, update_archive
from ._array_de import ArrayDE
from ._array_ga import ArrayGA
from ._array_pso import ArrayPSO
from ._common import (
    SingleObjectiveMetaheuristic,
    feasibility_first_argsort,
    is_better,
    parameterless_cost,
    repair_bounds,
)
from ._ica import (
    ICA,
    allocate_colonies,
    assimilate,
    empire_total_cost,
    imperialistic_competition,
    normalized_power,
    revolve,
)
from ._lockstep import run_lockstep
from ._registry import ALGORITHM_NAMES, ALIASES, canonical_algorithm, get_algorithm, list_algorithms
from ._tracking import Best, BestSoFar, best_index, minimize_tracked
from ._sa import (
    SA,
    corana_step_update,
    geometric_temperature,
    initial_temperature,
    metropolis_accept,
    propose,
)

__all__ = [
    # algorithms
    "ABC",
    "ACOR",
    "ICA",
    "SA",
    "SingleObjectiveMetaheuristic",
    # pymoo's GA, DE and PSO, their loops on arrays (bit-identical runs)
    "ArrayDE",
    "ArrayGA",
    "ArrayPSO",
    # factory
    "ALGORITHM_NAMES",
    "ALIASES",
    "Best",
    "BestSoFar",
    "best_index",
    "minimize_tracked",
    "canonical_algorithm",
    "get_algorithm",
    "list_algorithms",
    # several seeds of one cell advanced together, one evaluation call per generation
    "run_lockstep",
    # shared helpers
    "feasibility_first_argsort",
    "is_better",
    "parameterless_cost",
    "repair_bounds",
    # ICA equations
    "allocate_colonies",
    "assimilate",
    "empire_total_cost",
    "imperialistic_competition",
    "normalized_power",
    "revolve",
    # ABC equations
    "abc_fitness",
    "greedy_selection",
    "neighbour_solutions",
    "onlooker_probabilities",
    "select_scouts",
    # ACO_R equations
    "acor_sigma",
    "acor_weights",
    "sample_ants",
    "update_archive",
    # SA equations
    "corana_step_update",
    "geometric_temperature",
    "initial_temperature",
    "metropolis_accept",
    "propose",
]
