"""``simulate_linkage``: checked inputs, masks, batches and the Responses container."""

from __future__ import annotations

import numpy as np

from .._checks import (
    ELEMENTS_WHY,
    MAX_ELEMENTS,
    NUMERIC_RANGE,
    design_rows,
    check_bool,
    check_choice,
    check_in_range,
    check_int,
    check_positive_scalar,
    check_time_grid,
    fmt,
    warn_implausible,
)
from .._grid import finish, internal_grid
from .._link import too_deformed
from ..responses import default_time_grid
from ._kinematics import linkage_assembly, resolve
from ._model import Linkage
from .._loop_iteration import MAX_PASSES
from ._coupled_model import check_coupled, simulate_chunk_coupled
from ._simulate import simulate_chunk

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

    from ..responses import Responses

__all__ = ["simulate_linkage", "check_designs"]

_CHUNK = 128  # designs per pass: keeps the (time, modes, designs) arrays in cache
_RANGE_KEY = {"length": "length", "section": "section", "density": "kg/m^3", "modulus": "Pa"}
_COORDINATE_LIMIT = NUMERIC_RANGE["length"][1]  # mm


def check_designs(linkage: Linkage, X, what="design"):
    """``(x, single)``: the designs as (N, n_var) floats, finite, > 0 except coordinates."""
    arr, single = design_rows(X, linkage.variable_names, what, label=f" ({linkage.name})")
    for j, v in enumerate(linkage.variables):
        col = arr[:, j]
        bad = ~np.isfinite(col) if v.kind == "coordinate" else (~np.isfinite(col) | (col <= 0))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            need = "finite" if v.kind == "coordinate" else "finite and > 0"
            raise ValueError(f"{v.name} ({v.unit}) must be {need}; got {fmt(col[i])} in {what} row {i}")
    return arr, single


def _computable(linkage, x):
    ok = np.ones(x.shape[0], dtype=bool)
    reason = np.full(x.shape[0], "", dtype=object)
    for j, v in enumerate(linkage.variables):
        lo, hi = ((-_COORDINATE_LIMIT, _COORDINATE_LIMIT) if v.kind == "coordinate"
                  else NUMERIC_RANGE[_RANGE_KEY[v.kind]])
        out = (x[:, j] < lo) | (x[:, j] > hi)
        for i in np.flatnonzero(out & ok):  # only the few rows masked: no loop in the hot path
            reason[i] = (f"{v.name} = {x[i, j]:g} {v.unit} is outside the range the model can compute "
                         f"({lo:g} to {hi:g} {v.unit})")
        ok &= ~out
    return ok, reason


def _link_properties(value, n, names):
    m = len(names)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"link_properties must be numbers of shape (N, {m}, 4) or ({m}, 4): per link "
                         f"({', '.join(names)}) rho [kg/m^3], E [Pa], h [mm], a [mm]") from None
    if arr.shape == (m, 4):
        arr = np.broadcast_to(arr, (n, m, 4))
    if arr.shape != (n, m, 4):
        raise ValueError(f"link_properties must have shape ({n}, {m}, 4) or ({m}, 4) (per link {', '.join(names)}: "
                         f"rho [kg/m^3], E [Pa], h [mm], a [mm]); got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError("link_properties must be finite and > 0 (rho [kg/m^3], E [Pa], h [mm], a [mm])")
    return arr


def simulate_linkage(
    linkage: Linkage,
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
    slider: str = "elastic",
    initial_state: str = "quasi-static",
    geometric_stiffness: bool = True,
    rotating_frame: bool = True,
    joint_shortening: bool | None = None,
    max_step: float | None = 4e-3,
    link_properties: npt.ArrayLike | None = None,
    coupling: str = "substructured",
) -> Responses:
    """Simulate a flexible linkage for a whole population of designs at once.

    Parameters
    ----------
    linkage : Linkage
        The mechanism (see :class:`Linkage`; :func:`load_linkage` reads one from TOML).
    X : array_like, shape (N, n_var) or (n_var,)
        Designs in the variables' units (lengths and coordinates mm, density kg/m^3, modulus Pa,
        section mm), in ``linkage.variables`` order.
    t : array_like, optional
        Uniform output times in s (default: 121 points over 0.48 s).
    rho, E, h, a : float
        Density (kg/m^3), Young's modulus (Pa), in-plane thickness and width (mm) of every dyad
        link that does not declare its own (defaults 2660, 71e9, 1.5, 24).
    omega : float
        Crank angular velocity in rad/s (default 26.18).
    zeta : float
        Modal damping ratio in [0, 1) (default 0.02).
    n_elements : int
        Dyad elements per flexible link (default 2).
    slider : {"elastic", "kinematic"}
        For RRP dyads with a flexible link: the slider mass on the link's free axial end, or the
        slider on rigid kinematics (see :func:`simulate_slider_crank`).
    initial_state : {"quasi-static", "undeformed"}
        See :func:`simulate_slider_crank`.
    geometric_stiffness, rotating_frame : bool
        See :func:`simulate_four_bar` (defaults True).
    joint_shortening : bool, optional
        Default: the linkage's ``joint_shortening`` (False for the paper's two, True for the
        six-bar). Move the joints with the flexible links' second-order chord shortening
        ``(1/2) int w'^2 dx`` and load the links hung from them with its acceleration (three
        Picard steps to its fixed point). A coupler bending at ``f`` shortens at ``2 f`` and
        shakes what hangs from its joints: against Exudyn it brings the six-bar's deflections
        within 2 % (from up to 5.1 %) and the four-bar's followers from 1.16 % and 1.73 % to
        0.26 % and 0.58 % (docs/linkages.md).
    max_step : float
        Largest internal step in s (default 4e-3).
    link_properties : array_like, shape (N, n_links, 4) or (n_links, 4), optional
        Per design and dyad link (``linkage.dyad_links`` order): ``(rho, E, h, a)`` in kg/m^3, Pa,
        mm, mm; replaces every link's material and section.
    coupling : {"substructured", "coupled"}
        ``"substructured"`` (default): each flexible link is a pinned-pinned substructure whose
        joints move quasi-statically (and, with ``joint_shortening``, with its chord
        shortening). ``"coupled"``: the closed loops assembled through their shared joints
        (module ``linkage._coupled_model``, the four-bar's ``coupling="coupled"`` for any
        linkage of RRR dyads): every joint moves with the elongation and second-order chord
        shortening of every link that meets there, and its acceleration loads all of them and
        the joint forces at every instant, solved to a fixed point; the joints' motion always
        includes the chord shortening (``joint_shortening`` False is refused). Adds
        ``crank_torque`` (N, n_t), the torque (N*m) that drives the crank: the moment about its
        pivot of the crank pin's force on the links, from the inertia of the model's whole
        kinematic field (``linkage._crank_torque``; undamped, its work equals the change of the
        field's kinetic plus strain energy, docs/validation.md section 6), and
        ``coupling_passes`` (N,), the propagations each design needed; a design whose fixed
        point does not settle is masked with its reason. Validated against Exudyn in
        docs/validation.md (section 6); a linkage with an RRP dyad raises ValueError.

    Returns
    -------
    Responses
        ``t`` (s), ``valid``, ``reason``, ``design``, ``crank_angle`` (rad), the crank's
        ``<crank>_midpoint``; per dyad joint ``J``: ``joint_J`` (N, n_t, 2) path in m (with the
        links' quasi-static elongation) and ``joint_J_force`` (N, n_t, 2), the rigid-body force of
        the pin on the dyad's first link in N; per slider ``J``: ``J_position`` (m, along the
        guide from its pivot), ``J_velocity`` (m/s), ``J_acceleration`` (m/s^2); per flexible link
        as for :func:`simulate_four_bar`'s coupler: ``_midpoint`` (m), ``_midpoint_deflection``,
        ``_midpoint_axial`` (m), ``_axial_force`` (N), ``_bending_frequencies``,
        ``_axial_frequencies`` (Hz), ``_buckling_ratio``, ``_buckling_safety``,
        ``_deflection_ratio``, ``_frequency_ratio``, ``_mass`` (kg), ``_max_stress``,
        ``_stress_amplitude`` (Pa); per rigid dyad link ``_midpoint``, ``_axial_force``,
        ``_mass``. Designs that do not assemble, buckle, diverge or deflect beyond the
        small-deformation range are masked (``valid`` False, NaN responses, ``reason`` says why).

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import SIX_BAR, simulate_linkage
    >>> r = simulate_linkage(SIX_BAR, [285, 100, 250, 250, 220, 240, 100, 400])
    >>> r["joint_E"].shape
    (121, 2)
    """
    if not isinstance(linkage, Linkage):
        raise ValueError(f"linkage must be a Linkage (see load_linkage); got {type(linkage).__name__}")
    x, single = check_designs(linkage, X)
    options = {"rho": check_in_range(rho, "rho", "kg/m^3", *NUMERIC_RANGE["kg/m^3"]),
               "E": check_in_range(E, "E", "Pa", *NUMERIC_RANGE["Pa"]),
               "h": check_in_range(h, "h", "mm", *NUMERIC_RANGE["section"]),
               "a": check_in_range(a, "a", "mm", *NUMERIC_RANGE["section"])}
    omega = check_in_range(omega, "omega", "rad/s", *NUMERIC_RANGE["rad/s"])
    zeta = check_positive_scalar(zeta, "zeta", "-", allow_zero=True, upper=1.0)
    n_el = check_int(n_elements, "n_elements", 2, MAX_ELEMENTS, ELEMENTS_WHY)
    check_choice(slider, "slider", ("elastic", "kinematic"))
    check_choice(initial_state, "initial_state", ("quasi-static", "undeformed"))
    geometric_stiffness = check_bool(geometric_stiffness, "geometric_stiffness")
    rotating_frame = check_bool(rotating_frame, "rotating_frame")
    check_choice(coupling, "coupling", ("substructured", "coupled"))
    if coupling == "coupled":
        check_coupled(linkage)
        if joint_shortening is not None and not check_bool(joint_shortening, "joint_shortening"):
            raise ValueError("joint_shortening = False is an option of coupling = 'substructured'; the coupled "
                             "model always moves the joints with the links' chord shortening: leave it unset "
                             "(None) or True")
        joint_shortening = False  # of the substructured model only
    joint_shortening = check_bool(linkage.joint_shortening if joint_shortening is None else joint_shortening,
                                  "joint_shortening")
    max_step = check_positive_scalar(max_step, "max_step", "s")
    t, dt, n_pre = check_time_grid(default_time_grid() if t is None else t)
    grid = internal_grid(dt, n_pre, t.size, max_step)
    plain = [j for j, v in enumerate(linkage.variables) if v.kind != "coordinate"]
    warn_implausible(np.column_stack([x[:, plain], np.broadcast_to(list(options.values()), (x.shape[0], 4))]),
                     tuple(linkage.variable_names[j] for j in plain) + ("rho", "E", "h", "a"),
                     tuple(linkage.units[j] for j in plain) + ("kg/m^3", "Pa", "mm", "mm"))

    computable, why = _computable(linkage, x)
    valid, reason = np.zeros(x.shape[0], bool), why
    if computable.any():
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            ok, because = linkage_assembly(linkage, resolve(linkage, x[computable], options))
        valid[computable] = ok
        reason = reason.copy()
        reason[computable] = because
    # rows that do not assemble are simulated on a placeholder (a valid row, else the linkage's
    # first reference design), their responses overwritten by NaN in finish
    if valid.any():
        placeholder = x[np.flatnonzero(valid)[0]]
    elif linkage.reference_designs:
        placeholder = np.array(next(iter(linkage.reference_designs.values())))
    else:
        raise ValueError(f"no design assembles ({reason[0]}) and linkage {linkage.name!r} has no reference "
                         "design to stand in for them")
    xs = np.where(valid[:, None], x, placeholder)
    geo = resolve(linkage, xs, options)
    if link_properties is not None:
        props = _link_properties(link_properties, x.shape[0], linkage.dyad_links)
        geo["props"] = {nm: props[:, j] for j, nm in enumerate(linkage.dyad_links)}
    opts = (omega, zeta, n_el, slider, initial_state, geometric_stiffness, rotating_frame)
    if coupling == "substructured":
        chunk, opts = simulate_chunk, opts + (joint_shortening,)
    else:
        chunk = simulate_chunk_coupled
    # a design far outside real mechanisms can overflow: its row is masked below as not finite
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        parts = [chunk(linkage, _rows(geo, slice(i, i + _CHUNK)), grid, *opts)
                 for i in range(0, xs.shape[0], _CHUNK)]
    if coupling == "coupled":  # a design whose fixed point did not settle is masked, with the reason
        unconverged = np.concatenate([p.pop("_unconverged") for p in parts]) & valid
        valid = valid & ~unconverged
        reason = np.where(unconverged, "the coupled model's fixed-point iteration did not settle in "
                          f"{MAX_PASSES} passes", reason)
    buckles = np.concatenate([p.pop("_buckles") for p in parts]) & valid
    diverges = np.concatenate([p.pop("_diverges") for p in parts]) & buckles
    assembles = valid
    flex = linkage.flexible_links
    if geometric_stiffness:
        valid = valid & ~buckles
        reason = np.where(buckles, "a link buckles: its compressive axial force reaches its buckling load; see "
                          + ", ".join(f"{nm}_buckling_ratio" for nm in flex), reason)
        reason = np.where(diverges, "a link diverges: its response grows without bound under its oscillating "
                          "axial force (a parametric instability below the static buckling load)", reason)
    ratios = {nm: np.concatenate([p[f"{nm}_deflection_ratio"] for p in parts]) for nm in flex}
    valid, reason = too_deformed(ratios, valid, reason)
    return finish(parts, t, valid, reason, x, single, assembles)


def _rows(geo, sl):
    return {"length": {k: v[sl] for k, v in geo["length"].items()},
            "ground": {k: (v[0][sl], v[1][sl]) for k, v in geo["ground"].items()},
            "props": {k: v[sl] for k, v in geo["props"].items()}}
