"""The flexible slider-crank, declared (:class:`MechanismSpec`): the paper's first mechanism."""

from __future__ import annotations

import numpy as np

from ._reference import paper_bounds, paper_weights, table_i_design
from ._spec import DesignVariable, MechanismSpec, PlotPanel, ResponseInfo, SynthesisTerm
from .kinematics import slider_crank_kinematics
from .slider_crank import SLIDER_CRANK_UNITS, SLIDER_CRANK_VARIABLES, simulate_slider_crank

__all__ = ["SLIDER_CRANK"]

_DESCRIPTIONS = ("crank length", "rod length", "rod density", "rod Young's modulus", "rod in-plane thickness",
                 "rod width")
#: relative margin of l3 > l2, as the simulator masks (a rod equal to the crank cannot turn)
_MARGIN = 1e-9


def _assembles(X):
    x = np.atleast_2d(np.asarray(X, dtype=float))
    ok = x[:, 1] > x[:, 0] * (1.0 + _MARGIN)
    reason = np.where(ok, "", "rod not longer than crank (l3 <= l2): the crank cannot turn fully").astype(object)
    return ok, reason


def _design_error(x):
    x = np.asarray(x, dtype=float)
    if x[0] < x[1]:
        return None
    return (f"the crank l2 = {x[0]:g} mm is not shorter than the rod l3 = {x[1]:g} mm, so the crank cannot turn "
            f"fully (Eq. 25); choose l2 < l3")


def _check_box(box):
    l2, l3 = box["l2"], box["l3"]
    if l2[0] >= l3[1]:
        raise ValueError(
            f"bounds l2={l2[0]:g}:{l2[1]:g} mm and l3={l3[0]:g}:{l3[1]:g} mm: the crank is never shorter than "
            f"the rod (Eq. 25 needs l2 < l3), so no design in the box can turn fully; make l2's low bound "
            f"smaller than l3's high bound (e.g. l2={l2[0]:g}:{l2[1]:g} with "
            f"l3={l3[0]:g}:{max(l3[1], 1.5 * l2[0]):g})")


def _rigid(x, t, omega):
    # closed-form kinematics of the rigid mechanism (SI): what the figures draw as a reference
    k = slider_crank_kinematics(x[0] * 1e-3, x[1] * 1e-3, omega, t)
    return {"slider_velocity": k["v"], "slider_acceleration": k["a"]}


_BOUNDS = paper_bounds("slider-crank")

SLIDER_CRANK = MechanismSpec(
    name="slider-crank",
    title="slider-crank",
    aliases=("slidercrank",),
    variables=tuple(DesignVariable(n, u, _BOUNDS[n], d)
                    for n, u, d in zip(SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS, _DESCRIPTIONS)),
    responses=(
        ResponseInfo("slider_position", "m"),
        ResponseInfo("slider_velocity", "m/s"),
        ResponseInfo("slider_acceleration", "m/s^2"),
        ResponseInfo("rod_midpoint_deflection", "m", description="transverse, from the chord of the rod's ends"),
        ResponseInfo("rod_midpoint_axial", "m", description="longitudinal, relative to the chord's midpoint"),
        ResponseInfo("rod_midpoint", "m", "path"),
        ResponseInfo("crank_angle", "rad"),
        ResponseInfo("rod_axial_force", "N", description="tension at the crank pin"),
        ResponseInfo("bending_frequencies", "Hz", "frequencies"),
        ResponseInfo("axial_frequencies", "Hz", "frequencies"),
        ResponseInfo("rod_buckling_ratio", "-", "per-design"),
        ResponseInfo("rod_deflection_ratio", "-", "per-design"),
        ResponseInfo("rod_mass", "kg", "per-design"),
        ResponseInfo("rod_max_stress", "Pa", "per-design"),
        ResponseInfo("rod_stress_amplitude", "Pa", "per-design"),
        ResponseInfo("rod_buckling_safety", "-", "per-design"),
        ResponseInfo("rod_frequency_ratio", "-", "per-design"),
    ),
    simulator=simulate_slider_crank,
    options=("omega", "slider_mass", "zeta", "n_elements", "slider", "initial_state", "geometric_stiffness",
             "rotating_frame", "max_step"),
    # a tapered rod: one thickness (mm) per element, replacing the design's h (the benchmark suite's
    # scalable instances); None: the uniform rod of the design vector
    parameters={"rod_thickness": None},
    terms=(
        SynthesisTerm("displacement", "rod_midpoint_deflection", "rod midpoint deflection (Eq. 28)"),
        SynthesisTerm("velocity", "slider_velocity", "slider velocity (Eq. 27)"),
        SynthesisTerm("acceleration", "slider_acceleration", "slider acceleration (Eq. 26)"),
    ),
    weights=paper_weights(),
    assembles=_assembles,
    design_error=_design_error,
    check_box=_check_box,
    reference_designs={"table_I": table_i_design("slider-crank"),
                       "table_I_as_printed": table_i_design("slider-crank", as_printed=True)},
    plot_panels=(
        PlotPanel(("slider_velocity",), "m/s", "slider velocity"),
        PlotPanel(("slider_acceleration",), "m/s^2", "slider acceleration"),
        PlotPanel(("rod_midpoint_deflection",), "m", "rod midpoint deflection"),
        PlotPanel(("rod_axial_force",), "N", "rod axial force (tension)"),
    ),
    rigid=_rigid,
)
