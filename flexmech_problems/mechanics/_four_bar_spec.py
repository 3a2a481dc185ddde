"""The flexible four-bar, declared (:class:`MechanismSpec`): the paper's second mechanism."""

from __future__ import annotations

import numpy as np

from ._reference import paper_bounds, table_i_design
from ._spec import DesignVariable, MechanismSpec, PlotPanel, ResponseInfo, SynthesisTerm
from .four_bar import FOUR_BAR_UNITS, FOUR_BAR_VARIABLES, simulate_four_bar
from .kinematics import four_bar_assembly, four_bar_kinematics

__all__ = ["FOUR_BAR"]


def _assembles(X):
    x = np.atleast_2d(np.asarray(X, dtype=float))
    return four_bar_assembly(*x.T)


def _design_error(x):
    ok, reason = four_bar_assembly(*np.asarray(x, dtype=float))
    return None if bool(ok) else f"this four-bar cannot turn its crank fully (Eq. 31): {reason}"


#: Eq. (31) as margins that must be > 0: (text, coefficients on l1..l4)
_EQ31 = (
    ("l2 + l4 < l1 + l3", (1.0, -1.0, 1.0, -1.0)),
    ("l2 + l3 < l1 + l4", (1.0, -1.0, -1.0, 1.0)),
    ("l1 + l2 < l3 + l4", (-1.0, -1.0, 1.0, 1.0)),
)


def _check_box(box):
    names = ("l1", "l2", "l3", "l4")
    lo = np.array([box[n][0] for n in names])
    hi = np.array([box[n][1] for n in names])
    tol = 1e-9 * float(hi.sum())
    for text, coef in _EQ31:
        c = np.array(coef)
        corner = np.where(c > 0, hi, lo)  # the box's best corner for this inequality
        margin = float(c @ corner)
        if margin <= tol:
            up = [n for n, k in zip(names, c) if k > 0]
            down = [n for n, k in zip(names, c) if k < 0]
            where = ", ".join(f"{n}={v:g}" for n, v in zip(names, corner))
            raise ValueError(
                f"bounds: no four-bar in the box can turn its crank fully: Eq. (31) needs {text}, which fails even "
                f"at the box's best corner ({where} mm) by {abs(margin):g} mm; raise the high bound of "
                f"{' or '.join(up)} or lower the low bound of {' or '.join(down)}")
    # all three together: maximise the smallest margin over the box (a linear programme)
    from scipy.optimize import linprog

    A = np.array([list(-np.array(c)) + [1.0] for _, c in _EQ31])  # s - c.l <= 0
    res = linprog(c=[0, 0, 0, 0, -1.0], A_ub=A, b_ub=np.zeros(3),
                  bounds=[(a, b) for a, b in zip(lo, hi)] + [(None, None)], method="highs")
    if res.status == 0 and -res.fun <= tol:
        x = res.x[:4]
        margins = [float(np.array(c) @ x) for _, c in _EQ31]
        worst = int(np.argmin(margins))
        where = ", ".join(f"{n}={v:.4g}" for n, v in zip(names, x))
        raise ValueError(
            f"bounds: no four-bar in the box meets the three conditions of Eq. (31) together (each holds somewhere, "
            f"never all at once): the best compromise ({where} mm) still misses {_EQ31[worst][0]} by "
            f"{abs(margins[worst]):.4g} mm; the crank l2 must stay shorter than the other links, so lower l2's bounds "
            f"or raise those of l1, l3 and l4")


def _rigid(x, t, omega):
    # closed-form kinematics of the rigid mechanism (SI): what the figures draw as a reference
    l1, l2, l3, l4 = (float(v) * 1e-3 for v in x)
    k = four_bar_kinematics(l1, l2, l3, l4, omega, t)
    B, C = np.column_stack(k["B"]), np.column_stack(k["C"])
    D = np.array([l1, 0.0])
    return {"crank_midpoint": B / 2, "coupler_midpoint": (B + C) / 2, "follower_midpoint": (D + C) / 2,
            "joint_C": C}


_BOUNDS = paper_bounds("four-bar")
_LINKS = ("coupler", "follower")

FOUR_BAR = MechanismSpec(
    name="four-bar",
    title="four-bar",
    aliases=("fourbar", "4-bar", "4bar"),
    variables=tuple(DesignVariable(n, u, _BOUNDS[n], d) for n, u, d in
                    zip(FOUR_BAR_VARIABLES, FOUR_BAR_UNITS, ("frame length", "crank length", "coupler length",
                                                             "follower length"))),
    responses=(
        ResponseInfo("crank_midpoint", "m", "path"),
        ResponseInfo("coupler_midpoint", "m", "path"),
        ResponseInfo("follower_midpoint", "m", "path"),
        ResponseInfo("joint_C", "m", "path"),
        ResponseInfo("crank_angle", "rad"),
        *(ResponseInfo(f"{k}_midpoint_deflection", "m", description="transverse, from the link's chord") for k in _LINKS),
        *(ResponseInfo(f"{k}_midpoint_axial", "m", description="longitudinal, relative to the chord midpoint")
          for k in _LINKS),
        *(ResponseInfo(f"{k}_axial_force", "N", description="tension at the link's start") for k in _LINKS),
        *(ResponseInfo(f"{k}_{kind}_frequencies", "Hz", "frequencies") for k in _LINKS for kind in ("bending", "axial")),
        *(ResponseInfo(f"{k}_{what}", unit, "per-design") for k in _LINKS
          for what, unit in (("buckling_ratio", "-"), ("deflection_ratio", "-"), ("mass", "kg"), ("max_stress", "Pa"),
                             ("stress_amplitude", "Pa"), ("buckling_safety", "-"), ("frequency_ratio", "-"))),
    ),
    simulator=simulate_four_bar,
    options=("omega", "zeta", "n_elements", "initial_state", "geometric_stiffness", "rotating_frame", "max_step"),
    # the links' material and section (Table I: aluminium, the target's 1.5 mm x 24 mm), or per link
    parameters={"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0, "link_properties": None, "coupling": "substructured"},
    terms=(
        SynthesisTerm("crank_path", "crank_midpoint", "crank midpoint path"),
        SynthesisTerm("coupler_path", "coupler_midpoint", "coupler midpoint path"),
        SynthesisTerm("follower_path", "follower_midpoint", "follower midpoint path"),
        SynthesisTerm("coupler_deflection", "coupler_midpoint_deflection", "coupler midpoint deflection"),
        SynthesisTerm("follower_deflection", "follower_midpoint_deflection", "follower midpoint deflection"),
    ),
    # Eq. (30): the plain sum of the five errors
    weights={"crank_path": 1.0, "coupler_path": 1.0, "follower_path": 1.0, "coupler_deflection": 1.0,
             "follower_deflection": 1.0},
    assembles=_assembles,
    design_error=_design_error,
    check_box=_check_box,
    reference_designs={"table_I": table_i_design("four-bar")},
    plot_panels=(
        PlotPanel(("crank_midpoint", "coupler_midpoint", "follower_midpoint", "joint_C"), "m", "paths"),
        PlotPanel(("coupler_midpoint_deflection",), "m", "coupler midpoint deflection"),
        PlotPanel(("follower_midpoint_deflection",), "m", "follower midpoint deflection"),
        PlotPanel(("coupler_axial_force", "follower_axial_force"), "N", "axial force (tension)"),
    ),
    rigid=_rigid,
)
