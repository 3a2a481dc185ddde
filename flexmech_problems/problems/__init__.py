"""pymoo problems: the paper's syntheses, their constraints and the benchmark registry."""

from ._base import INFEASIBLE_ERROR, SynthesisProblem
from ._identifiability import undetermined_summary
from .examples import conflicting_slider_crank_target
from .four_bar_design import FourBarDesign
from .four_bar import FOUR_BAR_TARGET, FourBarMultiObjective, FourBarSynthesis
from .linkage import LinkageMultiObjective, LinkageSynthesis
from .registry import (
    PAPER_MODEL,
    get_problem,
    list_design_problems,
    list_problems,
    paper_model,
    register_linkage,
    register_problem_provider,
    register_problems,
)
from .six_bar import SIX_BAR_TARGET, SixBarMultiObjective, SixBarSynthesis
from .slider_crank_design import DESIGN_BOUNDS, DESIGN_LIMITS, DESIGN_MODEL, SliderCrankDesign
from .slider_crank import PAPER_WEIGHTS, SLIDER_CRANK_TARGET, SliderCrankMultiObjective, SliderCrankSynthesis

__all__ = [
    "DESIGN_BOUNDS",
    "DESIGN_LIMITS",
    "DESIGN_MODEL",
    "FOUR_BAR_TARGET",
    "FourBarDesign",
    "FourBarMultiObjective",
    "FourBarSynthesis",
    "INFEASIBLE_ERROR",
    "LinkageMultiObjective",
    "LinkageSynthesis",
    "PAPER_MODEL",
    "PAPER_WEIGHTS",
    "SIX_BAR_TARGET",
    "SLIDER_CRANK_TARGET",
    "SixBarMultiObjective",
    "SixBarSynthesis",
    "SliderCrankDesign",
    "SliderCrankMultiObjective",
    "SliderCrankSynthesis",
    "SynthesisProblem",
    "conflicting_slider_crank_target",
    "get_problem",
    "list_design_problems",
    "register_problem_provider",
    "list_problems",
    "paper_model",
    "register_linkage",
    "register_problems",
    "undetermined_summary",
]
