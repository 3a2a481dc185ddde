"""The six-bar: the package's four-bar plus an RRR dyad hung from its coupler-follower joint.

Crank pivot ``O`` at the origin, follower pivot ``D = (l1, 0)``, rigid crank ``O -> B``, flexible
coupler ``B -> C`` and follower ``D -> C`` (open assembly: ``C`` on the left of ``B -> D``), then a
flexible ``link5`` from ``C`` to the new joint ``E`` and a flexible ``link6`` from the ground pivot
``F = (x6, y6)`` to ``E``, with ``E`` on the left of the directed line ``C -> F``. ``C`` is a
compound joint (coupler, follower and link5). Design vector ``[l1, l2, l3, l4, l5, l6, x6, y6]`` in
mm (l5 = C-E, l6 = E-F). It assembles when the four-bar is a Grashof crank-rocker (as
:func:`four_bar_assembly`) and ``|C - F|`` stays inside ``(|l5 - l6|, l5 + l6)`` over the turn.
"""

from __future__ import annotations

from ._model import RRR, Crank, Ground, Linkage, Variable
from ._paper import FOUR_BAR_LINKAGE
from ._run import simulate_linkage

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

    from ..responses import Responses

__all__ = ["SIX_BAR", "SIX_BAR_VARIABLES", "SIX_BAR_UNITS", "simulate_six_bar"]

SIX_BAR_VARIABLES = ("l1", "l2", "l3", "l4", "l5", "l6", "x6", "y6")
SIX_BAR_UNITS = ("mm",) * 8

#: the issue's example design (mm): the paper's Table I four-bar plus a dyad to F = (100, 400)
EXAMPLE = (285.0, 100.0, 250.0, 250.0, 220.0, 240.0, 100.0, 400.0)

SIX_BAR = Linkage(
    name="six-bar",
    description="A flexible six-bar: the four-bar O-B-C-D plus link5 C-E and link6 F-E (E left of C->F).",
    variables=FOUR_BAR_LINKAGE.variables + (
        Variable(name="l5", kind="length", description="link5, C-E"),
        Variable(name="l6", kind="length", description="link6, E-F"),
        Variable(name="x6", kind="coordinate", description="ground pivot F, x"),
        Variable(name="y6", kind="coordinate", description="ground pivot F, y")),
    grounds=(Ground(name="O", x=0.0, y=0.0), Ground(name="D", x="l1", y=0.0), Ground(name="F", x="x6", y="y6")),
    crank=Crank(joint="B", pivot="O", length="l2"),
    dyads=FOUR_BAR_LINKAGE.dyads + (
        RRR(joint="E", first="C", second="F", first_length="l5", second_length="l6",
            first_link="link5", second_link="link6", branch="left"),),
    joint_shortening=True,
    reference_designs={"example": EXAMPLE},
)


def simulate_six_bar(
    X: npt.ArrayLike,
    t: npt.ArrayLike | None = None,
    *,
    rho: float = 2660.0,
    E: float = 71e9,
    h: float = 1.5,
    a: float = 24.0,
    omega: float = 26.18,
    zeta: float = 0.02,
    n_elements: int = 2,
    initial_state: str = "quasi-static",
    geometric_stiffness: bool = True,
    rotating_frame: bool = True,
    joint_shortening: bool = True,
    max_step: float | None = 4e-3,
    link_properties: npt.ArrayLike | None = None,
    coupling: str = "substructured",
) -> Responses:
    """Simulate flexible six-bars for a whole population of designs at once.

    Parameters
    ----------
    X : array_like, shape (N, 8) or (8,)
        Designs in mm: ``l1`` (ground O-D), ``l2`` (crank), ``l3`` (coupler), ``l4`` (follower),
        ``l5`` (C-E), ``l6`` (E-F), ``x6``, ``y6`` (ground pivot F; any sign).
    t : array_like, optional
        Uniform output times in s (default: 121 points over 0.48 s).
    rho, E, h, a : float
        Density (kg/m^3), Young's modulus (Pa), in-plane thickness and width (mm) of the four
        flexible links (coupler, follower, link5, link6; defaults 2660, 71e9, 1.5, 24).
    omega, zeta, n_elements, initial_state, geometric_stiffness, rotating_frame, max_step
        As for :func:`simulate_four_bar`.
    joint_shortening : bool
        Of the substructured model: the joints move with the links' second-order chord
        shortening, whose acceleration loads the links hung from them (default True here, unlike
        the four-bar: a dyad hung from the coupler-follower joint is shaken by the coupler's
        shortening at twice its bending frequency; see :func:`simulate_linkage` and
        docs/linkages.md). The coupled model always includes it (False is refused there).
    link_properties : array_like, shape (N, 4, 4) or (4, 4), optional
        Per design and link (coupler, follower, link5, link6): ``(rho, E, h, a)`` in kg/m^3, Pa,
        mm, mm; replaces ``rho``, ``E``, ``h``, ``a``.
    coupling : {"substructured", "coupled"}
        ``"coupled"``: the two loops assembled through the shared joints ``C`` (coupler,
        follower, link5) and ``E`` (link5, link6), as :func:`simulate_linkage`; adds
        ``crank_torque`` (N, n_t) in N*m and ``coupling_passes`` (N,). Against Exudyn:
        docs/validation.md, section 6.

    Returns
    -------
    Responses
        As :func:`simulate_four_bar` (``crank_midpoint``, ``coupler_midpoint``,
        ``follower_midpoint``, ``joint_C``, the coupler's and follower's deflections, axial forces,
        frequencies, ratios, masses and stresses) plus ``link5_midpoint``, ``link6_midpoint``
        (N, n_t, 2) in m, ``link5_midpoint_deflection``, ``link6_midpoint_deflection`` (N, n_t) in
        m (transverse, from each link's chord; link6's chord runs F -> E), ``joint_E`` (N, n_t, 2)
        in m, the same per-link quantities for link5 and link6, and the rigid-body pin forces
        ``joint_C_force``, ``joint_E_force`` (N, n_t, 2) in N. See :func:`simulate_linkage`.

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import simulate_six_bar
    >>> r = simulate_six_bar([285, 100, 250, 250, 220, 240, 100, 400])
    >>> r["joint_E"].shape, bool(r.valid)
    ((121, 2), True)
    """
    return simulate_linkage(SIX_BAR, X, t, rho=rho, E=E, h=h, a=a, omega=omega, zeta=zeta, n_elements=n_elements,
                            initial_state=initial_state, geometric_stiffness=geometric_stiffness,
                            rotating_frame=rotating_frame, joint_shortening=joint_shortening, max_step=max_step,
                            link_properties=link_properties, coupling=coupling)
