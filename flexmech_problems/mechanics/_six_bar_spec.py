"""The flexible six-bar, declared (:class:`MechanismSpec`) from its linkage (:data:`SIX_BAR`).

The paper has no six-bar, so it has no Table I design and no bounds: the default target is the
example design ``[285, 100, 250, 250, 220, 240, 100, 400]`` mm (the issue's: the paper's Table I
four-bar with a dyad to F = (100, 400) mm) and the box below is ours, documented in
``docs/linkages.md`` ("Synthesising a linkage"), with the fraction of it that assembles
measured by ``tests/problems/test_six_bar.py``.
"""

from __future__ import annotations

from .linkage import SIX_BAR, simulate_six_bar
from .linkage._mechanism import linkage_mechanism

__all__ = ["SIX_BAR_BOUNDS", "SIX_BAR_COMBINED", "SIX_BAR_MECHANISM"]

#: the package's search box (mm) around the example design: each length within about 25-40 % of
#: it, F within 100 mm in x and y. 84 % of it assembles (2000 uniform draws, seed 0; the rest
#: mostly fails |C - F| > |l5 - l6| or the crank-rocker condition), measured by
#: tests/problems/test_six_bar.py; Table III's four-bar box would leave the crank-rocker
#: condition to chance
SIX_BAR_BOUNDS = {
    "l1": (200.0, 370.0), "l2": (60.0, 140.0), "l3": (180.0, 320.0), "l4": (180.0, 320.0),
    "l5": (150.0, 290.0), "l6": (170.0, 310.0), "x6": (0.0, 200.0), "y6": (300.0, 500.0),
}
#: the combined synthesis (Eq. 30's plain sum, weight 1 each): the path of E and the four
#: flexible links' midpoint deflections
SIX_BAR_COMBINED = ("joint_e_path", "coupler_deflection", "follower_deflection", "link5_deflection",
                    "link6_deflection")

SIX_BAR_MECHANISM = linkage_mechanism(
    SIX_BAR, name="six-bar", title="six-bar", aliases=("sixbar", "6-bar", "6bar"), combined=SIX_BAR_COMBINED,
    bounds=SIX_BAR_BOUNDS, simulator=simulate_six_bar,
    # simulate_six_bar's own defaults: aluminium links 1.5 mm x 24 mm as the four-bar's, and the
    # joints moving with the links' chord shortening (docs/linkages.md)
    parameters={"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0, "joint_shortening": True, "link_properties": None,
                "coupling": "substructured"})
