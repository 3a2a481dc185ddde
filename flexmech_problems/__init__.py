"""flexmech_problems: synthesis of flexible mechanisms as pymoo and Optuna problems.

Design variables are in the paper's units (mm, kg/m^3, Pa, mm); every response is SI.

Layers (lowest first): ``mechanics`` (physics), ``synthesis`` (errors and targets), ``problems``
(pymoo problems), ``algorithms`` (ICA, ABC, ACO_R, SA and the registry of the paper's seven).
"""

from . import algorithms
from .algorithms import get_algorithm, list_algorithms
from .mechanics import (
    FOUR_BAR_UNITS,
    FOUR_BAR_VARIABLES,
    SLIDER_CRANK_UNITS,
    ImplausibleInputWarning,
    MechanismSpec,
    ModelOptions,
    SLIDER_CRANK_VARIABLES,
    Responses,
    default_time_grid,
    get_material,
    get_mechanism,
    list_materials,
    list_mechanisms,
    simulate_four_bar,
    simulate_slider_crank,
)
from .problems import (
    PAPER_WEIGHTS,
    FourBarDesign,
    FourBarMultiObjective,
    FourBarSynthesis,
    SliderCrankDesign,
    SliderCrankMultiObjective,
    SliderCrankSynthesis,
    get_problem,
    list_design_problems,
    list_problems,
)
from .synthesis import Target, normalized_rms
from . import suite
from .suite import benchmark_suite

from ._version import __version__

__all__ = [
    "FOUR_BAR_UNITS",
    "FOUR_BAR_VARIABLES",
    "FourBarDesign",
    "FourBarMultiObjective",
    "FourBarSynthesis",
    "ImplausibleInputWarning",
    "MechanismSpec",
    "ModelOptions",
    "PAPER_WEIGHTS",
    "Responses",
    "SLIDER_CRANK_UNITS",
    "SLIDER_CRANK_VARIABLES",
    "SliderCrankDesign",
    "SliderCrankMultiObjective",
    "SliderCrankSynthesis",
    "Target",
    "__version__",
    "algorithms",
    "benchmark_suite",
    "default_time_grid",
    "get_algorithm",
    "get_material",
    "get_mechanism",
    "get_problem",
    "list_algorithms",
    "list_design_problems",
    "list_materials",
    "list_mechanisms",
    "list_problems",
    "normalized_rms",
    "simulate_four_bar",
    "simulate_slider_crank",
    "suite",
]
