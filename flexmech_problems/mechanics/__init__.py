"""Physics only: dyad beam elements, rigid kinematics, modal propagation and the two simulators.

Nothing here imports pymoo or Optuna. Inputs are in the paper's units (mm, kg/m^3, Pa); every
response is SI.
"""

from ._checks import ImplausibleInputWarning
from ._link import SMALL_DEFORMATION
from ._options import MODEL_PRESETS, ModelOptions
from ._reference import TARGET_SECTION
from ._registry import MECHANISMS, canonical_mechanism, get_mechanism, list_mechanisms, register_mechanism
from ._spec import DesignVariable, MechanismSpec, PlotPanel, ResponseInfo, SynthesisTerm
from .four_bar import FOUR_BAR_UNITS, FOUR_BAR_VARIABLES, simulate_four_bar
from .materials import Material, get_material, list_materials, material_table
from .kinematics import four_bar_assembly, four_bar_kinematics, slider_crank_kinematics
from .responses import Responses, default_time_grid
from .sections import ALUMINIUM, rod_section
from .slider_crank import SLIDER_CRANK_UNITS, SLIDER_CRANK_VARIABLES, simulate_slider_crank

__all__ = [
    "ALUMINIUM",
    "DesignVariable",
    "FOUR_BAR_UNITS",
    "FOUR_BAR_VARIABLES",
    "ImplausibleInputWarning",
    "MECHANISMS",
    "MODEL_PRESETS",
    "Material",
    "MechanismSpec",
    "ModelOptions",
    "PlotPanel",
    "ResponseInfo",
    "Responses",
    "SLIDER_CRANK_UNITS",
    "SLIDER_CRANK_VARIABLES",
    "SMALL_DEFORMATION",
    "SynthesisTerm",
    "TARGET_SECTION",
    "canonical_mechanism",
    "default_time_grid",
    "four_bar_assembly",
    "four_bar_kinematics",
    "get_mechanism",
    "get_material",
    "list_materials",
    "list_mechanisms",
    "material_table",
    "register_mechanism",
    "rod_section",
    "simulate_four_bar",
    "simulate_slider_crank",
    "slider_crank_kinematics",
]
