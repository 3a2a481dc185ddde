"""Flexible four-bar: a rigid crank driving a flexible coupler and a flexible follower.

Model (derivation in ``docs/model.md``, checks in ``docs/validation.md``):

* Crank pivot ``O`` at the origin, follower pivot ``D = (l1, 0)``; rigid crank ``l2`` turning at
  ``omega`` from angle 0 at ``t = 0``; open assembly; no gravity.
* Coupler ``B -> C`` and follower ``D -> C``: ``n_elements`` dyad elements each, in their rigid
  chord frames, same material and section (``A = h a``, ``I = a h^3/12``).
* Joints: every joint is a pin on the chord (``w = 0``, rotation free). Axially each link is held
  at both ends in the dynamic model; the coupler-follower joint ``C`` then moves quasi-statically
  with the links' axial compliance (its displacement solves ``e3 . d_C = delta_3``,
  ``e4 . d_C = delta_4`` with ``delta`` the links' elongations under their axial forces), which is
  added to the midpoint paths. ``C`` carries no mass, so its own dynamics are those of the links'
  axial modes (kHz), far above the load.
* Inertial loading from the rigid-body accelerations (Eq. 17), modal damping (Eqs. 18-19),
  optional geometric stiffness from each link's axial force.
"""

from __future__ import annotations

import numpy as np

from . import beam
from ._checks import (
    ELEMENTS_WHY,
    MAX_ELEMENTS,
    NUMERIC_RANGE,
    as_design_array,
    check_bool,
    check_choice,
    check_in_range,
    check_int,
    check_positive_scalar,
    check_time_grid,
    numeric_range_mask,
    warn_implausible,
)
from ._grid import finish, internal_grid
from ._link import (
    at_all_nodes,
    axial_force_coefficients,
    buckling,
    combine,
    diverged,
    end_normal_force,
    initial_state,
    link_coupling,
    DIVERGENCE_SCALE,
    quadratic,
    too_deformed,
    without,
)
from ._four_bar_outputs import shared_outputs
from .four_bar_coupled import MAX_PASSES, simulate_chunk_coupled
from .kinematics import four_bar_assembly, four_bar_kinematics
from ._options import ModelOptions, apply_options
from ._reference import table_i_design
from .modal import propagate_fast
from .responses import default_time_grid
from .sections import link_sections
from .stress import link_mass, link_stress

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

    from .responses import Responses

__all__ = ["simulate_four_bar", "FOUR_BAR_VARIABLES", "FOUR_BAR_UNITS"]

FOUR_BAR_VARIABLES = ("l1", "l2", "l3", "l4")
FOUR_BAR_UNITS = ("mm", "mm", "mm", "mm")
_TABLE_I = np.array(table_i_design("four-bar"))  # placeholder geometry for masked rows
_CHUNK = 128  # designs per pass: keeps the (time, modes, designs) arrays in cache


def prepare_inputs(X, t, *, rho, E, h, a, omega, zeta, n_elements, initial_state, coupling, geometric_stiffness,
                   rotating_frame, max_step, link_properties, stacklevel):
    """The checks and masks of :func:`simulate_four_bar` before any simulation, in its order (the
    numpy path and the fused kernel give the same messages for the same bad input).

    Returns ``x`` (N, 4) mm, ``single``, the checked output times ``t`` (s) and internal ``grid``,
    ``opts = (omega, zeta, n_elements, initial_state, geometric_stiffness, rotating_frame)``,
    ``valid`` and ``reason`` (N,) (assembly and computability), ``xs`` (the designs with a
    placeholder geometry where invalid) and ``props`` (N, 2, 4) per-link ``(rho, E, h, a)``.
    ``stacklevel`` is that of the implausible-input warning as seen from the caller.
    """
    x, single = as_design_array(X, FOUR_BAR_VARIABLES, FOUR_BAR_UNITS)
    rho = check_in_range(rho, "rho", "kg/m^3", *NUMERIC_RANGE["kg/m^3"])
    e_mod = check_in_range(E, "E", "Pa", *NUMERIC_RANGE["Pa"])
    h_mm = check_in_range(h, "h", "mm", *NUMERIC_RANGE["section"])
    a_mm = check_in_range(a, "a", "mm", *NUMERIC_RANGE["section"])
    omega = check_in_range(omega, "omega", "rad/s", *NUMERIC_RANGE["rad/s"])
    zeta = check_positive_scalar(zeta, "zeta", "-", allow_zero=True, upper=1.0)
    n_el = check_int(n_elements, "n_elements", 2, MAX_ELEMENTS, ELEMENTS_WHY)
    check_choice(initial_state, "initial_state", ("quasi-static", "undeformed"))
    check_choice(coupling, "coupling", ("substructured", "coupled"))
    geometric_stiffness = check_bool(geometric_stiffness, "geometric_stiffness")
    rotating_frame = check_bool(rotating_frame, "rotating_frame")
    max_step = check_positive_scalar(max_step, "max_step", "s")
    t, dt, n_pre = check_time_grid(default_time_grid() if t is None else t)
    grid = internal_grid(dt, n_pre, t.size, max_step)
    warn_implausible(np.column_stack([x, np.broadcast_to([rho, e_mod, h_mm, a_mm], (x.shape[0], 4))]),
                     FOUR_BAR_VARIABLES + ("rho", "E", "h", "a"), FOUR_BAR_UNITS + ("kg/m^3", "Pa", "mm", "mm"),
                     stacklevel=stacklevel + 1)

    # rows the model cannot compute at all are masked and simulated on a placeholder geometry
    computable, why = numeric_range_mask(x, FOUR_BAR_VARIABLES, FOUR_BAR_UNITS)
    xs = np.where(computable[:, None], x, _TABLE_I)
    valid, reason = four_bar_assembly(*xs.T)
    valid &= computable
    reason = np.where(computable, reason, why)
    xs[~valid] = _TABLE_I  # placeholder geometry, overwritten by NaN below
    props = _link_properties(link_properties, x.shape[0], (rho, e_mod, h_mm, a_mm))
    opts = (omega, zeta, n_el, initial_state, geometric_stiffness, rotating_frame)
    return x, single, t, grid, opts, valid, reason, xs, props


def simulate_four_bar(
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
    max_step: float | None = 4e-3,
    link_properties: npt.ArrayLike | None = None,
    coupling: str = "substructured",
    options: ModelOptions | None = None,
) -> Responses:
    """Simulate flexible four-bars for a whole population of designs at once.

    Parameters
    ----------
    X : array_like, shape (N, 4) or (4,)
        Designs in mm (Table III order): frame ``l1``, crank ``l2``, coupler ``l3``, follower
        ``l4``.
    t : array_like, optional
        Uniform output times in s (default: 121 points over 0.48 s).
    rho : float
        Density of coupler and follower in kg/m^3 (default 2660).
    E : float
        Young's modulus in Pa (default 71e9).
    h, a : float
        In-plane thickness and width of the links' section in mm (defaults 1.5 and 24).
    omega : float
        Crank angular velocity in rad/s (default 26.18).
    zeta : float
        Modal damping ratio in [0, 1) (default 0.02).
    n_elements : int
        Dyad elements per flexible link (default 2).
    initial_state : {"quasi-static", "undeformed"}
        See :func:`simulate_slider_crank`.
    geometric_stiffness : bool
        Include each link's geometric (axial-load) stiffness (default True), with the axial
        forces of the rigid-body motion corrected for the links' elastic inertia at the joint.
    rotating_frame : bool
        Include the centripetal term of the elastic field in each link's rotating frame (the
        ``a_n`` of Eq. 1, a softening ``-omega_link^2`` on every bending mode; default True). The
        paper drops it (Eq. 2).
    max_step : float
        Largest internal step in s (default 4e-3).
    link_properties : array_like, shape (N, 2, 4) or (2, 4), optional
        Per design (optional axis) and per link (coupler, follower): ``(rho, E, h, a)`` in
        kg/m^3, Pa, mm, mm; replaces ``rho``, ``E``, ``h``, ``a`` (design problems choose each
        link's material and section).
    coupling : {"substructured", "coupled"}
        ``"substructured"`` (default): coupler and follower are pinned-pinned links coupled by
        the joint force at ``C`` (one extra pass) and a quasi-static axial motion of ``C``.
        ``"coupled"``: the closed loop through ``C`` (module ``mechanics.four_bar_coupled``):
        ``C`` moves with both links' elongation and bending shortening, both chords follow it
        and its acceleration loads both links at every instant, solved as a fixed point; adds
        ``crank_torque`` (N, n_t), the driving torque (N*m) of the model's whole kinematic field
        (``four_bar_coupled.crank_torque``, docs/validation.md section 6), and
        ``coupling_passes`` (N,), the propagations each design needed. Closer to a geometrically
        exact code and 4-6 times the cost at 8 elements, 6-11 at 2 (``docs/model.md``,
        ``benchmarks/coupled.py``).
    options : ModelOptions, optional
        The model options above (``omega`` ... ``max_step``) in one validated object
        (:class:`~flexmech_problems.ModelOptions`; its slider fields do not apply here); a
        keyword that disagrees with it raises ``TypeError``.

    Returns
    -------
    Responses
        ``t`` (s), ``valid``, ``reason`` and, in SI: ``crank_midpoint``, ``coupler_midpoint``,
        ``follower_midpoint``, ``joint_C`` (N, n_t, 2) paths in m;
        ``coupler_midpoint_deflection``, ``follower_midpoint_deflection`` (m, transverse from
        each link's chord), ``coupler_midpoint_axial``, ``follower_midpoint_axial`` (m,
        longitudinal, relative to the chord midpoint); ``coupler_axial_force``,
        ``follower_axial_force`` (N, tension at the link's start); ``crank_angle`` (rad);
        natural frequencies in Hz ``coupler_bending_frequencies``,
        ``follower_bending_frequencies``, ``coupler_axial_frequencies``,
        ``follower_axial_frequencies``; ``coupler_buckling_ratio`` and
        ``follower_buckling_ratio`` (N,), the largest compression over the motion divided by the
        link's buckling load (a design that buckles is masked when ``geometric_stiffness``);
        ``coupler_deflection_ratio`` and ``follower_deflection_ratio`` (N,), the peak midpoint
        deflection divided by the link's length (above 0.1, the small-deformation range, the
        design is masked in every model). A design with a length outside the range the model
        can compute (e.g. 1e300 mm) is masked; material and section values outside it
        (``NUMERIC_RANGE``) raise a ``ValueError``.

    Warns
    -----
    ImplausibleInputWarning
        Once per call when a value lies far outside real links (see
        :func:`simulate_slider_crank`): most likely a unit slip, which the message names.
        link's buckling load (a design that buckles is masked when ``geometric_stiffness``).
        Engineering responses per link (N,), SI, as for :func:`simulate_slider_crank`'s rod:
        ``coupler_mass``, ``follower_mass`` (kg); ``coupler_max_stress``,
        ``follower_max_stress`` (Pa, peak of ``|P| / A + E (h / 2) |kappa|``);
        ``coupler_stress_amplitude``, ``follower_stress_amplitude`` (Pa);
        ``coupler_buckling_safety``, ``follower_buckling_safety`` (``1 / ratio``);
        ``coupler_frequency_ratio``, ``follower_frequency_ratio`` (first bending frequency over
        the crank's rotation frequency).

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> r = fm.simulate_four_bar([285, 100, 250, 250])
    >>> r["coupler_midpoint"].shape
    (121, 2)
    """
    if options is not None:  # one object for every option (ModelOptions), or the keywords
        omega, zeta, n_elements, initial_state, geometric_stiffness, rotating_frame, max_step = apply_options(
            options, dict(omega=omega, zeta=zeta, n_elements=n_elements, initial_state=initial_state,
                          geometric_stiffness=geometric_stiffness, rotating_frame=rotating_frame, max_step=max_step),
            "simulate_four_bar").values()
    x, single, t, grid, opts, valid, reason, xs, props = prepare_inputs(
        X, t, rho=rho, E=E, h=h, a=a, omega=omega, zeta=zeta, n_elements=n_elements, initial_state=initial_state,
        coupling=coupling, geometric_stiffness=geometric_stiffness, rotating_frame=rotating_frame,
        max_step=max_step, link_properties=link_properties, stacklevel=3)
    geometric_stiffness = opts[4]  # the checked flag (a bool)
    # a design far outside real mechanisms can overflow (e.g. a crank fast enough for the
    # centripetal softening to exceed the rod's stiffness): its row is masked below as not
    # finite, and the other rows, computed independently, are unaffected
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        chunk = _simulate_chunk if coupling == "substructured" else simulate_chunk_coupled
        parts = [chunk(xs[i : i + _CHUNK], props[i : i + _CHUNK], grid, *opts)
                 for i in range(0, xs.shape[0], _CHUNK)]
    if coupling == "coupled":  # a design whose fixed point did not settle is masked, with the reason
        unconverged = np.concatenate([p.pop("_unconverged") for p in parts]) & valid
        valid = valid & ~unconverged
        reason = np.where(unconverged, "the coupled model's fixed-point iteration did not settle in "
                          f"{MAX_PASSES} passes", reason)
    buckles = np.concatenate([p.pop("_buckles") for p in parts]) & valid
    diverges = np.concatenate([p.pop("_diverges") for p in parts]) & buckles
    assembles = valid
    if geometric_stiffness:
        valid = valid & ~buckles
        reason = np.where(buckles, "a link buckles: its compressive axial force reaches its buckling "
                          "load; see coupler_buckling_ratio and follower_buckling_ratio", reason)
        reason = np.where(diverges, "a link diverges: its response grows without bound under its "
                          "oscillating axial force (a parametric instability below the static buckling "
                          "load)", reason)
    ratios = {name: np.concatenate([p[f"{name}_deflection_ratio"] for p in parts]) for name in ("coupler", "follower")}
    valid, reason = too_deformed(ratios, valid, reason)
    return finish(parts, t, valid, reason, x, single, assembles)


def _link_properties(value, n, defaults):
    """(N, 2, 4) per-design, per-link (rho kg/m^3, E Pa, h mm, a mm), checked."""
    if value is None:
        return np.broadcast_to(np.array(defaults, dtype=float), (n, 2, 4))
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("link_properties must be numbers of shape (N, 2, 4) or (2, 4): per link "
                         "(coupler, follower) rho [kg/m^3], E [Pa], h [mm], a [mm]") from None
    if arr.shape == (2, 4):
        arr = np.broadcast_to(arr, (n, 2, 4))
    if arr.shape != (n, 2, 4):
        raise ValueError(f"link_properties must have shape ({n}, 2, 4) or (2, 4) (per link: rho [kg/m^3], "
                         f"E [Pa], h [mm], a [mm]); got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError("link_properties must be finite and > 0 (rho [kg/m^3], E [Pa], h [mm], a [mm])")
    return arr


def _simulate_chunk(x, props, grid, omega, zeta, n_el, initial_state_kind, geometric_stiffness, rotating_frame):
    # layout: time first, design last (see slider_crank._simulate_chunk)
    l1, l2, l3, l4 = (x[:, j] * 1e-3 for j in range(4))
    # per link (coupler, follower) and design: density, modulus, section
    rho, e_mod, h_m, area, inertia, rho_a = link_sections(props)
    h = grid.h
    k = four_bar_kinematics(l1, l2, l3, l4, omega, grid.times[:, None])  # (n_nodes, N)
    c3, s3, c4, s4 = k["c3"], k["s3"], k["c4"], k["s4"]
    abx, aby = k["aB"]
    zero = np.zeros_like(c4)
    # chord-frame rigid accelerations of both links (the follower starts at the fixed pivot)
    links = {
        "coupler": dict(L=l3, t0=-abx * s3 + aby * c3, t1=k["al3"] * l3,
                        a0=abx * c3 + aby * s3, a1=-(k["w3"] ** 2) * l3, c=c3, s=s3),
        "follower": dict(L=l4, t0=zero, t1=k["al4"] * l4, a0=zero, a1=-(k["w4"] ** 2) * l4, c=c4, s=s4),
    }
    bb = beam.bending_basis(n_el)
    ab = beam.axial_basis_fixed(n_el)
    mb, ma = bb.eigenvalues.size, ab.eigenvalues.size

    # joint force on the coupler at C from the two moment balances (about B and about D)
    m3 = end_normal_force(rho_a[0] * l3, links["coupler"]["t0"], links["coupler"]["t1"])
    m4 = end_normal_force(rho_a[1] * l4, links["follower"]["t0"], links["follower"]["t1"])
    sin43 = s4 * c3 - c4 * s3
    fcx = (m3 * c4 + m4 * c3) / sin43
    fcy = (m3 * s4 + m4 * s3) / sin43
    links["coupler"]["fe"] = fcx * c3 + fcy * s3
    links["follower"]["fe"] = -(fcx * c4 + fcy * s4)

    col = lambda v: v[None, :, None]  # noqa: E731  (m,) -> (1, m, 1)
    omegas_b, omegas_a, loads_b, loads_a, ps = [], [], [], [], []
    for j, lk in enumerate(links.values()):
        L = lk["L"]
        lk.update(rho=rho[j], E=e_mod[j], h=h_m[j], area=area[j], rho_a=rho_a[j])
        omegas_b.append(np.sqrt(bb.eigenvalues[:, None] * (e_mod[j] * inertia[j] / (rho_a[j] * L**4))))
        omegas_a.append(np.sqrt(ab.eigenvalues[:, None] * (e_mod[j] * area[j] / (rho_a[j] * L**2))))
        loads_b.append(-(lk["t0"][:, None] * col(bb.load[0]) + lk["t1"][:, None] * col(bb.load[1])))
        loads_a.append(-(lk["a0"][:, None] * col(ab.load[0]) + lk["a1"][:, None] * col(ab.load[1])))
        lk["N"] = axial_force_coefficients(rho_a[j] * L, lk["a0"], lk["a1"], lk["fe"])  # (T, 3, N)
        ps.append(lk["N"] / (rho_a[j] * L**2))
    w_all = np.concatenate(omegas_b + omegas_a, axis=0)
    load = np.concatenate(loads_b + loads_a, axis=1)
    ratios = [buckling(wb, pl, bb.geometric, check=geometric_stiffness) for wb, pl in zip(omegas_b, ps)]
    geo = bb.geometric if geometric_stiffness else None
    unstable = (ratios[0][1] | ratios[1][1]) if geometric_stiffness else np.zeros(x.shape[0], bool)
    scale = DIVERGENCE_SCALE * np.minimum(l3, l4)  # beyond this the small-deformation model does not hold

    def solve(p_links):
        coupling = link_coupling(
            [(0, geo, without(p_links[0], unstable), k["w3"] if rotating_frame else None),
             (mb, geo, without(p_links[1], unstable), k["w4"] if rotating_frame else None)], mb, h)
        q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
        return propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)

    q, _, qdd = solve(ps)
    if geometric_stiffness:
        unstable = unstable | diverged(q, scale)
        qdd = np.where(unstable, 0.0, qdd)
        # The links' elastic transverse inertia adds to the joint force at C, and through the
        # joint's geometry (1 / sin of the transmission angle) to both links' axial forces; a
        # second pass feeds the first pass's accelerations into the geometric stiffness
        # (one Picard step on a small correction: see docs/validation.md)
        r3 = at_all_nodes(rho_a[0] * l3 * combine(bb.load[1], qdd[:, :mb]))
        r4 = at_all_nodes(rho_a[1] * l4 * combine(bb.load[1], qdd[:, mb : 2 * mb]))
        dfx, dfy = (r3 * c4 + r4 * c3) / sin43, (r3 * s4 + r4 * s3) / sin43
        for lk, dfe in ((links["coupler"], dfx * c3 + dfy * s3), (links["follower"], -(dfx * c4 + dfy * s4))):
            lk["N"] = lk["N"].copy()
            lk["N"][:, 0] += dfe
        ps = [lk["N"] / (lk["rho_a"] * lk["L"] ** 2) for lk in links.values()]
        q = solve(ps)[0]
        tipped = diverged(q, scale) & ~unstable
        if tipped.any():  # designs the correction tipped over: rerun without their axial force
            unstable = unstable | tipped
            q = solve(ps)[0]
    sel = grid.output_nodes
    q = q[sel]  # (n_t, m, N)
    node = slice(sel.start + 1, sel.stop + 1, sel.step)  # kinematics arrays start at t = -h

    # quasi-static joint displacement from the links' elongations delta = int N / (E A) dx
    delta = [lk["L"] / (lk["E"] * lk["area"]) * (lk["N"][:, 0] + lk["N"][:, 1] / 2 + lk["N"][:, 2] / 3)
             for lk in links.values()]
    dcx = ((delta[0] * s4 - delta[1] * s3) / sin43)[node]
    dcy = ((c3 * delta[1] - c4 * delta[0]) / sin43)[node]

    tr = np.transpose
    out = {}
    bx, by = (v[node] for v in k["B"])
    cx, cy = (v[node] for v in k["C"])
    starts = {"coupler": (bx, by), "follower": (l1 + 0 * bx, 0 * bx)}
    for j, (name, lk) in enumerate(links.items()):
        qb = q[:, j * mb : (j + 1) * mb]
        w_mid = combine(bb.midpoint, qb)
        u_lin = combine(ab.midpoint, q[:, 2 * mb + j * ma : 2 * mb + (j + 1) * ma])
        length = lk["L"]
        co, so = lk["c"][node], lk["s"][node]
        sx, sy = starts[name]
        # the bent link's midpoint also moves back by (1/2) int_0^(L/2) w'^2 (second order)
        shortening, slope_half = quadratic((bb.shortening, bb.slope_half), qb)
        u_abs = u_lin - 0.5 * slope_half / length
        px = 0.5 * (sx + cx) + co * u_abs - so * w_mid + 0.5 * dcx
        py = 0.5 * (sy + cy) + so * u_abs + co * w_mid + 0.5 * dcy
        out[f"{name}_midpoint"] = np.stack([tr(px), tr(py)], axis=-1)
        out[f"{name}_midpoint_deflection"] = tr(w_mid)
        out[f"{name}_midpoint_axial"] = tr(u_lin + shortening / length)
        out[f"{name}_axial_force"] = tr(lk["N"][node, 0])
        out[f"{name}_deflection_ratio"] = np.abs(w_mid).max(axis=0) / length
        stress = link_stress(qb, bb.shapes, n_el, length, lk["E"], lk["h"], lk["area"], lk["N"][node])
        out[f"{name}_mass"] = link_mass(lk["rho"], lk["area"], length)
        out[f"{name}_max_stress"] = stress["max_stress"]
        out[f"{name}_stress_amplitude"] = stress["stress_amplitude"]
    shared_outputs(out, k["th2"][node], l2, tr, cx + dcx, cy + dcy, bx.shape, w_all, mb, ma, ratios, omega)
    out["_buckles"] = unstable
    out["_diverges"] = unstable & ~(ratios[0][1] | ratios[1][1])
    return out
