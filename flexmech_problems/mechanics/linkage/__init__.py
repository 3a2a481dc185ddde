"""General planar linkages with flexible links: a driven crank and a sequence of RRR/RRP dyads.

Physics only (numpy/scipy/numba). Describe a linkage in Python (:class:`Linkage`) or in a TOML
file (:func:`load_linkage`), simulate it with :func:`simulate_linkage`; the six-bar
(:func:`simulate_six_bar`) and the paper's two mechanisms (:data:`SLIDER_CRANK_LINKAGE`,
:data:`FOUR_BAR_LINKAGE`) are built this way. See ``docs/linkages.md``.
"""

from ._kinematics import linkage_assembly, linkage_kinematics
from ._mechanism import linkage_margins, linkage_mechanism, linkage_terms
from ._model import KINDS, RRP, RRR, Crank, Ground, Link, Linkage, Variable
from ._paper import FOUR_BAR_LINKAGE, SLIDER_CRANK_LINKAGE, as_four_bar_responses, as_slider_crank_responses
from ._run import simulate_linkage
from ._spec import MODEL_OPTIONS, LinkageSpec, linkage_spec, response_table
from ._toml import linkage_from_dict, load_linkage
from .six_bar import SIX_BAR, SIX_BAR_UNITS, SIX_BAR_VARIABLES, simulate_six_bar

__all__ = [
    "Crank",
    "FOUR_BAR_LINKAGE",
    "Ground",
    "KINDS",
    "Link",
    "LinkageSpec",
    "MODEL_OPTIONS",
    "Linkage",
    "RRP",
    "RRR",
    "SIX_BAR",
    "SIX_BAR_UNITS",
    "SIX_BAR_VARIABLES",
    "SLIDER_CRANK_LINKAGE",
    "Variable",
    "as_four_bar_responses",
    "as_slider_crank_responses",
    "linkage_assembly",
    "linkage_from_dict",
    "linkage_kinematics",
    "linkage_margins",
    "linkage_mechanism",
    "linkage_spec",
    "linkage_terms",
    "load_linkage",
    "response_table",
    "simulate_linkage",
    "simulate_six_bar",
]
