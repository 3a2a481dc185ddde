"""The paper's slider-crank and the package's four-bar, declared as linkages.

Simulated through :func:`simulate_linkage` they reproduce :func:`simulate_slider_crank` and
:func:`simulate_four_bar` (tests/mechanics/linkage/test_paper_parity.py); the specialised
simulators stay the fast paths (``benchmarks/linkage.py`` measures the difference).
Bounds: Tables II and III of the paper (``data/paper_tables.json``); reference designs: Table I.
"""

from __future__ import annotations

from ...data import paper_tables
from ._model import RRP, RRR, Crank, Ground, Link, Linkage, Variable

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..responses import Responses

__all__ = ["FOUR_BAR_LINKAGE", "SLIDER_CRANK_LINKAGE", "as_slider_crank_responses", "as_four_bar_responses"]

_TABLES = paper_tables()
_T1 = _TABLES["table_I_target"]
_SC_BOUNDS = _TABLES["table_II_bounds_slider_crank"]
_FB_BOUNDS = _TABLES["table_III_bounds_four_bar"]

FOUR_BAR_LINKAGE = Linkage(
    name="four-bar",
    description="The package's flexible four-bar: crank O-B, flexible coupler B-C and follower D-C, open assembly.",
    variables=tuple(Variable(name=n, kind="length", bounds=tuple(_FB_BOUNDS[n])) for n in ("l1", "l2", "l3", "l4")),
    grounds=(Ground(name="O", x=0.0, y=0.0), Ground(name="D", x="l1", y=0.0)),
    crank=Crank(joint="B", pivot="O", length="l2"),
    dyads=(RRR(joint="C", first="B", second="D", first_length="l3", second_length="l4",
               first_link="coupler", second_link="follower", branch="left"),),
    reference_designs={"table_I": tuple(float(_T1["four_bar"][n]) for n in ("l1", "l2", "l3", "l4"))},
)

SLIDER_CRANK_LINKAGE = Linkage(
    name="slider-crank",
    description="The paper's flexible slider-crank: crank O-A, flexible rod A-slider, slider on the x axis.",
    variables=(Variable(name="l2", kind="length", bounds=tuple(_SC_BOUNDS["l2"])),
               Variable(name="l3", kind="length", bounds=tuple(_SC_BOUNDS["l3"])),
               Variable(name="rho", kind="density", bounds=tuple(_SC_BOUNDS["rho"])),
               Variable(name="E", kind="modulus", bounds=tuple(_SC_BOUNDS["E"])),
               Variable(name="h", kind="section", bounds=tuple(_SC_BOUNDS["h"])),
               Variable(name="a", kind="section", bounds=tuple(_SC_BOUNDS["a"]))),
    grounds=(Ground(name="O", x=0.0, y=0.0),),
    crank=Crank(joint="A", pivot="O", length="l2"),
    # slider mass: Table I (0.245 kg), the default of simulate_slider_crank
    dyads=(RRP(joint="slider", first="A", length="l3", link="rod", guide="O", guide_angle=0.0, branch="ahead",
               slider_mass=float(_T1["slider_crank"]["slider_mass_kg"])),),
    links=(Link(name="rod", rho="rho", E="E", h="h", a="a"),),
    joint_force_correction=False,
    reference_designs={"table_I": tuple(float(_T1["slider_crank"][n]) for n in ("l2", "l3", "rho", "E", "h", "a"))},
)

_SC_NAMES = {"rod_bending_frequencies": "bending_frequencies", "rod_axial_frequencies": "axial_frequencies"}
_SC_DROP = ("joint_slider", "joint_slider_force", "crank_midpoint")


def as_slider_crank_responses(r: Responses) -> Responses:
    """The general path's responses of :data:`SLIDER_CRANK_LINKAGE` under the names of
    :func:`simulate_slider_crank` (the same Responses object, renamed in place)."""
    for old, new in _SC_NAMES.items():
        r[new] = r.pop(old)
    for k in _SC_DROP:
        r.pop(k, None)
    return r


def as_four_bar_responses(r: Responses) -> Responses:
    """The general path's responses of :data:`FOUR_BAR_LINKAGE` under the names of
    :func:`simulate_four_bar` (the pin force at ``C`` is dropped)."""
    r.pop("joint_C_force", None)
    return r
