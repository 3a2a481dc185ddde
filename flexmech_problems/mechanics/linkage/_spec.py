"""What a mechanism registry needs from a linkage, in one plain adapter.

:func:`linkage_spec` gathers a linkage's design variables (names, units, bounds), its responses
(names, units, shapes), ``simulate``, the assembly check with reasons, its reference designs and
what plotting needs (the paths and deflections), so that a registry can declare any linkage as a
mechanism without reading its internals.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ._kinematics import linkage_assembly, resolve
from ._model import RRP, Linkage
from ._run import _computable, check_designs, simulate_linkage

__all__ = ["LinkageSpec", "linkage_spec", "response_table", "MODEL_OPTIONS"]

#: the keyword options of :func:`simulate_linkage` (besides the time grid)
MODEL_OPTIONS = ("rho", "E", "h", "a", "omega", "zeta", "n_elements", "slider", "initial_state",
                 "geometric_stiffness", "rotating_frame", "joint_shortening", "max_step", "link_properties",
                 "coupling")


def response_table(linkage: Linkage) -> tuple[tuple[str, str, str], ...]:
    """``(name, unit, shape)`` of every response of :func:`simulate_linkage` for this linkage;
    shapes name ``N`` (designs), ``n_t`` (times) and ``n_modes``."""
    rows = [("crank_angle", "rad", "(N, n_t)"), (f"{linkage.crank.link}_midpoint", "m", "(N, n_t, 2)")]
    for d in linkage.dyads:
        rows += [(f"joint_{d.joint}", "m", "(N, n_t, 2)"), (f"joint_{d.joint}_force", "N", "(N, n_t, 2)")]
        if isinstance(d, RRP):
            rows += [(f"{d.joint}_position", "m", "(N, n_t)"), (f"{d.joint}_velocity", "m/s", "(N, n_t)"),
                     (f"{d.joint}_acceleration", "m/s^2", "(N, n_t)")]
    for nm in linkage.dyad_links:
        rows += [(f"{nm}_midpoint", "m", "(N, n_t, 2)"), (f"{nm}_axial_force", "N", "(N, n_t)"),
                 (f"{nm}_mass", "kg", "(N,)")]
        if nm in linkage.flexible_links:
            rows += [(f"{nm}_midpoint_deflection", "m", "(N, n_t)"), (f"{nm}_midpoint_axial", "m", "(N, n_t)"),
                     (f"{nm}_bending_frequencies", "Hz", "(N, n_modes)"),
                     (f"{nm}_axial_frequencies", "Hz", "(N, n_modes)"),
                     (f"{nm}_buckling_ratio", "-", "(N,)"), (f"{nm}_buckling_safety", "-", "(N,)"),
                     (f"{nm}_deflection_ratio", "-", "(N,)"), (f"{nm}_frequency_ratio", "-", "(N,)"),
                     (f"{nm}_max_stress", "Pa", "(N,)"), (f"{nm}_stress_amplitude", "Pa", "(N,)")]
    return tuple(rows)


@dataclass(frozen=True, kw_only=True)
class LinkageSpec:
    """A linkage as a registry declares a mechanism.

    Attributes
    ----------
    name : str
    variables : tuple of (name, unit, bounds or None)
        The design vector's columns; bounds in the unit, where declared.
    responses : tuple of (name, unit, shape)
    simulate : callable ``(X, t=None, **options) -> Responses``
        :func:`simulate_linkage` bound to the linkage (designs in the variables' units).
    assembles : callable ``(X, **options) -> (ok, reason)``
        The assembly check of every design over a crank turn, with a reason where it fails.
    reference_designs : dict of str to tuple of float
    model_options : tuple of str
        The keyword options ``simulate`` accepts.
    paths : tuple of str
        The path responses ((N, n_t, 2), m) a plot draws: joints and link midpoints.
    deflections : tuple of str
        The flexible links' midpoint deflections ((N, n_t), m).
    linkage : Linkage
    """

    name: str
    variables: tuple
    responses: tuple
    simulate: Callable[..., Any]
    assembles: Callable[..., Any]
    reference_designs: dict
    model_options: tuple
    paths: tuple
    deflections: tuple
    linkage: Linkage


def linkage_spec(linkage: Linkage) -> LinkageSpec:
    """Everything a mechanism spec needs from ``linkage``.

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import SIX_BAR, linkage_spec
    >>> spec = linkage_spec(SIX_BAR)
    >>> spec.variables[6]
    ('x6', 'mm', None)
    >>> bool(spec.assembles(spec.reference_designs["example"])[0])
    True
    """
    if not isinstance(linkage, Linkage):
        raise ValueError(f"linkage must be a Linkage; got {type(linkage).__name__}")

    def simulate(X, t=None, **options):
        return simulate_linkage(linkage, X, t, **options)

    def assembles(X, **options):
        x, single = check_designs(linkage, X)
        ok, reason = _computable(linkage, x)
        if ok.any():
            opts = {k: options.get(k, v) for k, v in (("rho", 2660.0), ("E", 71e9), ("h", 1.5), ("a", 24.0))}
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                good, why = linkage_assembly(linkage, resolve(linkage, x[ok], opts))
            reason = reason.copy()
            reason[ok] = why
            ok = ok.copy()
            ok[ok] = good
        return (ok[0], reason[0]) if single else (ok, reason)

    rows = response_table(linkage)
    return LinkageSpec(
        name=linkage.name,
        variables=tuple((v.name, v.unit, v.bounds) for v in linkage.variables),
        responses=rows,
        simulate=simulate,
        assembles=assembles,
        reference_designs=dict(linkage.reference_designs),
        model_options=MODEL_OPTIONS,
        paths=tuple(n for n, u, s in rows if s == "(N, n_t, 2)" and u == "m"),
        deflections=tuple(n for n, _, _ in rows if n.endswith("_midpoint_deflection")),
        linkage=linkage,
    )
