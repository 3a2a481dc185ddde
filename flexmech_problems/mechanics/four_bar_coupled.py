"""The four-bar's closed loop coupled through joint C (``simulate_four_bar(coupling="coupled")``).

The substructured model (``four_bar.py``) simulates coupler and follower as pinned-pinned links
whose only coupling is the joint force at ``C`` (one extra pass) and a quasi-static axial motion
of ``C``. Here the loop is closed: ``C`` moves with both links' chord changes (axial elongation
and the second-order shortening of the bent links, ``_coupled.py``), both chords follow it as
rigid bodies, and that motion's acceleration loads both links and the joint force at every
instant. The joint force, the links' axial forces (hence geometric stiffness) and the joint's
motion depend on the response, so the model is a fixed point, found by iterating exact modal
propagations over the run (with Aitken relaxation, per design) until the joint acceleration a
pass returns matches the one it was loaded with to ``PASS_TOLERANCE``.

Measured against Exudyn and the substructured model in ``docs/validation.md``; the choice of
formulation in ``docs/model.md``.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ._four_bar_outputs import shared_outputs
from . import beam
from ._coupled import (LoopLink, chord_acceleration, chord_shortening, compliance_rates, compliance_time_scale,
                       joint_motion)
from ._field_axial import field_axial_load, field_axial_tensor
from ._field_inertia import link_loads
from . import _loop_iteration
from ._loop_iteration import MAX_PASSES, PASS_TOLERANCE, RELAX_LIMIT, iterate_loop  # the constants re-exported
from ._link import (
    DIVERGENCE_SCALE,
    axial_force_coefficients,
    extrapolated_to_all_nodes,
    combine,
    end_normal_force,
    initial_state,
    link_coupling,
    quadratic,
    rate,
    without,
)
from .kinematics import four_bar_kinematics
from .modal import propagate_fast
from .sections import link_sections
from .stress import link_mass, link_stress

__all__ = ["simulate_chunk_coupled", "PASS_TOLERANCE", "MAX_PASSES", "RELAX_LIMIT"]



def _loop_model(x, props, grid, omega, zeta, n_el, initial_state_kind, geometric_stiffness, rotating_frame):
    """Everything one pass of the coupled model needs for the designs ``x`` (a namespace): the
    rigid-body kinematics and loads, the links' bases, and the pass's three steps ``assemble``
    (loads and axial forces for given joint accelerations), ``solve`` (one exact propagation) and
    ``joint`` (the joint's motion from a modal state)."""
    l1, l2, l3, l4 = (x[:, j] * 1e-3 for j in range(4))
    rho, e_mod, h_m, area, inertia, rho_a = link_sections(props)
    h = grid.h
    k = four_bar_kinematics(l1, l2, l3, l4, omega, grid.times[:, None])  # (n_nodes, N)
    c3, s3, c4, s4 = k["c3"], k["s3"], k["c4"], k["s4"]
    abx, aby = k["aB"]
    zero = np.zeros_like(c4)
    lengths = (l3, l4)
    rigid = [dict(t0=-abx * s3 + aby * c3, t1=k["al3"] * l3, a0=abx * c3 + aby * s3, a1=-(k["w3"] ** 2) * l3),
             dict(t0=zero, t1=k["al4"] * l4, a0=zero, a1=-(k["w4"] ** 2) * l4)]
    # the loop: coupler from the driven crank pin B (no elastic motion) to C, follower from the
    # ground pivot D to C; C is joint 0
    loop = [LoopLink(-1, 0, c3, s3, k["w3"], k["al3"]), LoopLink(-1, 0, c4, s4, k["w4"], k["al4"])]
    bb = beam.bending_basis(n_el)
    ab = beam.axial_basis_fixed(n_el)
    mb, ma = bb.eigenvalues.size, ab.eigenvalues.size
    omegas_b = [np.sqrt(bb.eigenvalues[:, None] * (e_mod[j] * inertia[j] / (rho_a[j] * lengths[j] ** 4)))
                for j in range(2)]
    omegas_a = [np.sqrt(ab.eigenvalues[:, None] * (e_mod[j] * area[j] / (rho_a[j] * lengths[j] ** 2)))
                for j in range(2)]
    w_all = np.concatenate(omegas_b + omegas_a, axis=0)
    col = lambda v: v[None, :, None]  # noqa: E731  (m,) -> (1, m, 1)
    sin43 = s4 * c3 - c4 * s3
    geo = bb.geometric if geometric_stiffness else None
    scale = DIVERGENCE_SCALE * np.minimum(l3, l4)
    axial_tensor = field_axial_tensor(n_el)

    def end_forces(m_end):
        """Axial components (along each link) of the joint force at C from the normal end forces
        that balance each link's moment about its start pin."""
        fcx = (m_end[0] * c4 + m_end[1] * c3) / sin43
        fcy = (m_end[0] * s4 + m_end[1] * s3) / sin43
        return [fcx * c3 + fcy * s3, -(fcx * c4 + fcy * s4)]

    def elastic_moments(qdd):
        """Normal end forces of the links' elastic transverse inertia (modal accelerations qdd)."""
        return [extrapolated_to_all_nodes(rho_a[j] * lengths[j] * combine(bb.load[1], qdd[:, j * mb : (j + 1) * mb]))
                for j in range(2)]

    def assemble(extra, qdd, state=None):
        """Loads, axial forces and coupling for chord accelerations ``extra`` and the previous
        pass's elastic accelerations ``qdd`` (None in the first pass); ``state`` (the previous
        pass's ``q, qd``, or None) adds the geometric stiffness of the field's own axial inertia
        (``_field_axial``)."""
        acc = [{key: rigid[j][key] + extra[j][key] for key in rigid[j]} for j in range(2)]
        m_end = [end_normal_force(rho_a[j] * lengths[j], acc[j]["t0"], acc[j]["t1"]) for j in range(2)]
        if qdd is not None:  # the links' elastic transverse inertia adds to the joint force at C
            m_end = [m + r for m, r in zip(m_end, elastic_moments(qdd))]
        f_end = end_forces(m_end)
        loads_b = [-(acc[j]["t0"][:, None] * col(bb.load[0]) + acc[j]["t1"][:, None] * col(bb.load[1])) for j in range(2)]
        if state is not None:
            for j, (w, al) in enumerate(((k["w3"], k["al3"]), (k["w4"], k["al4"]))):
                sl = slice(j * mb, (j + 1) * mb)
                loads_b[j] = loads_b[j] + extrapolated_to_all_nodes(field_axial_load(
                    axial_tensor, state[0][:, sl], state[1][:, sl], w[1:-1], al[1:-1], lengths[j]))
        loads_a = [-(acc[j]["a0"][:, None] * col(ab.load[0]) + acc[j]["a1"][:, None] * col(ab.load[1])) for j in range(2)]
        axial = [axial_force_coefficients(rho_a[j] * lengths[j], acc[j]["a0"], acc[j]["a1"], f_end[j]) for j in range(2)]
        return np.concatenate(loads_b + loads_a, axis=1), axial

    def solve(load, p_links, unstable):
        coupling = link_coupling(
            [(0, geo, without(p_links[0], unstable), k["w3"] if rotating_frame else None),
             (mb, geo, without(p_links[1], unstable), k["w4"] if rotating_frame else None)], mb, h)
        q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
        last.update(load=load, coupling=coupling)
        return propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)

    last = {}

    def joint(q, qd, qdd, axial):
        compliant = compliance_rates_of(qdd) if geometric_stiffness else None
        b, bd, bdd = [], [], []
        for j in range(2):
            sl = slice(j * mb, (j + 1) * mb)
            short = [extrapolated_to_all_nodes(v) for v in chord_shortening(bb.geometric[0], q[:, sl], qd[:, sl], qdd[:, sl], lengths[j])]
            b.append(elongation(axial[j], j) - short[0])
            r1, r2 = delta_rates[j]
            if compliant is not None:
                r1, r2 = r1 + compliant[j][0], r2 + compliant[j][1]
            bd.append(r1 - short[1])
            bdd.append(r2 - short[2])
        return joint_motion(loop, 1, b, bd, bdd)

    def compliance_rates_of(qdd):
        """Per link the rates of its elongation under the elastic part of its axial force that
        the links' elastic transverse inertia ``qdd`` puts in the joint force at C (smoothed on
        ``time_scale``, ``_coupled.COMPLIANCE_BAND``): the joints' compliance."""
        _, with_inertia = assemble(no_extra, qdd)
        return [compliance_rates(elongation(with_inertia[j], j) - elongation(rigid_axial[j], j), time_scale, h)
                for j in range(2)]

    def p_of(axial_forces):  # N / (rho A L^2) per link, the propagator's axial-force coefficients
        return [axial_forces[j] / (rho_a[j] * lengths[j] ** 2) for j in range(2)]

    n_joints = 1

    def elongation(nn, j):  # delta = int N / (E A) dx for N = n0 + n1 x_hat + n2 x_hat^2
        return lengths[j] / (e_mod[j] * area[j]) * (nn[:, 0] + nn[:, 1] / 2 + nn[:, 2] / 3)

    no_extra = [{key: zero for key in rigid[j]} for j in range(2)]
    load, axial = assemble(no_extra, None)
    rigid_axial = axial
    # The elongation's rates are those of the rigid-body axial forces (closed-form kinematics,
    # smooth) plus, in ``joint``, those of the part the links' elastic transverse inertia adds to
    # the joint force (the joints' compliance: a link vibrating against a joint that gives way
    # through the other link's stretch), smoothed on ``time_scale``. The part the chords' own
    # elastic acceleration adds (the joint's mass on the links' axial stiffness, kHz) is left
    # out: differenced, it feeds that joint mode back into the joint, which the quasi-static
    # joint does not represent, and the fixed point diverges at small steps (measured at 0.25 ms,
    # docs/validation.md). The elongation is 0.2-0.4 um on FB1, its bending shortening 4-11 um
    # (docs/model.md)
    time_scale = compliance_time_scale([w[0] for w in omegas_b])
    delta_rates = []
    for j in range(2):
        rate1 = rate(elongation(axial[j], j), h)
        delta_rates.append((rate1, rate(rate1, h)))
    return SimpleNamespace(**{name: value for name, value in locals().items() if not name.startswith("_")})


def simulate_chunk_coupled(x, props, grid, omega, zeta, n_el, initial_state_kind, geometric_stiffness,
                           rotating_frame, diagnostics=None):
    """Coupled four-bar for one chunk of designs; the same outputs as ``four_bar._simulate_chunk``.

    Parameters are those of ``four_bar._simulate_chunk`` (designs ``x`` (N, 4) in mm, per-link
    properties ``props`` (N, 2, 4), the internal grid and the model options); see
    :func:`flexmech_problems.simulate_four_bar` for the outputs, plus ``coupling_passes`` (N,),
    the number of propagations each design needed. ``diagnostics``, a dict, receives the last
    propagation's modal state at every grid time (``q``, ``qd``, ``qdd`` (n_out, m, N)), its
    load (n_nodes, m, N), coupling, frequencies ``omega`` (m, N) and the joint's displacement
    ``d`` (n_nodes, N, 1, 2) (for the energy-balance test).
    """
    def build(rows):
        return _loop_model(x[rows], props[rows], grid, omega, zeta, n_el, initial_state_kind,
                           geometric_stiffness, rotating_frame)

    fp = iterate_loop(build, x.shape[0], grid.n_nodes, geometric_stiffness)
    m0, q, axial, d, unstable, ratios = fp.model, fp.q, fp.axial, fp.d, fp.unstable, fp.ratios
    if diagnostics is not None:
        diagnostics.update(fp.last, q=q, qd=fp.qd, qdd=fp.qdd, omega=m0.w_all, d=d)
    k, bb, ab, mb, ma, w_all = m0.k, m0.bb, m0.ab, m0.mb, m0.ma, m0.w_all
    lengths, rho, e_mod, h_m, area = m0.lengths, m0.rho, m0.e_mod, m0.h_m, m0.area
    l1, l2 = x[:, 0] * 1e-3, x[:, 1] * 1e-3
    c3, s3, c4, s4 = k["c3"], k["s3"], k["c4"], k["s4"]
    sel = grid.output_nodes
    q = q[sel]
    node = slice(sel.start + 1, sel.stop + 1, sel.step)
    dcx, dcy = d[node, :, 0, 0], d[node, :, 0, 1]

    tr = np.transpose
    out = {}
    bx, by = (v[node] for v in k["B"])
    cx, cy = (v[node] for v in k["C"])
    starts = {"coupler": (bx, by), "follower": (l1 + 0 * bx, 0 * bx)}
    chords = {"coupler": (c3[node], s3[node]), "follower": (c4[node], s4[node])}
    for j, name in enumerate(("coupler", "follower")):
        qb = q[:, j * mb : (j + 1) * mb]
        w_mid = combine(bb.midpoint, qb)
        u_lin = combine(ab.midpoint, q[:, 2 * mb + j * ma : 2 * mb + (j + 1) * ma])
        length = lengths[j]
        co, so = chords[name]
        sx, sy = starts[name]
        shortening, = quadratic((bb.shortening,), qb)
        # midpoint of the moved chord, plus the midpoint's own motion relative to it
        u_rel = u_lin + shortening / length
        px = 0.5 * (sx + cx + dcx) + co * u_rel - so * w_mid
        py = 0.5 * (sy + cy + dcy) + so * u_rel + co * w_mid
        nn = axial[j][node]
        out[f"{name}_midpoint"] = np.stack([tr(px), tr(py)], axis=-1)
        out[f"{name}_midpoint_deflection"] = tr(w_mid)
        out[f"{name}_midpoint_axial"] = tr(u_rel)
        out[f"{name}_axial_force"] = tr(nn[:, 0])
        out[f"{name}_deflection_ratio"] = np.abs(w_mid).max(axis=0) / length
        stress = link_stress(qb, bb.shapes, n_el, length, e_mod[j], h_m[j], area[j], nn)
        out[f"{name}_mass"] = link_mass(rho[j], area[j], length)
        out[f"{name}_max_stress"] = stress["max_stress"]
        out[f"{name}_stress_amplitude"] = stress["stress_amplitude"]
    shared_outputs(out, k["th2"][node], l2, tr, cx + dcx, cy + dcy, bx.shape, w_all, mb, ma, ratios, omega)
    out["crank_torque"] = tr(crank_torque(m0, fp.q, fp.qd, np.where(unstable, 0.0, fp.qdd), axial,
                                          joints=(fp.d, fp.dd, fp.ddd))[sel])
    out["coupling_passes"] = fp.passes
    out["_buckles"] = unstable
    out["_diverges"] = unstable & ~fp.statically
    out["_unconverged"] = ~fp.converged & ~unstable
    return out


def crank_torque(m0, q, qd, qdd, axial, joints=None):
    """Driving torque (N*m, (n_out, N)) of the loop model ``m0`` for its converged modal state at
    the propagator's outputs: the moment about the crank pivot A (the origin) of the force of the
    crank pin B on the coupler, from both links' inertia on their moved chords
    (``_field_inertia.link_loads``; the linkage engine's ``linkage._crank_torque`` in closed form).
    ``joints``: the joint's ``(d, dd, ddd)`` of that state (``m0.joint``'s, computed when None)."""
    inner = slice(1, -1)
    d, _, ddd = m0.joint(q, qd, qdd, axial) if joints is None else joints
    k, mb, ma = m0.k, m0.mb, m0.ma
    dcx, dcy = d[inner, :, 0, 0], d[inner, :, 0, 1]  # both links end at C, start at an unmoved pin
    loads = []
    for j, (w, al) in enumerate(((k["w3"], k["al3"]), (k["w4"], k["al4"]))):
        lp, rigid = m0.loop[j], m0.rigid[j]
        extra = chord_acceleration(lp, ddd)
        acc = {key: rigid[key][inner] + extra[key][inner] for key in rigid}
        c, s = lp.c[inner], lp.s[inner]
        sb, sa = slice(j * mb, (j + 1) * mb), slice(2 * mb + j * ma, 2 * mb + (j + 1) * ma)
        loads.append(link_loads(m0.rho_a[j] * m0.lengths[j], m0.lengths[j], c, s, w[inner], al[inner], acc,
                                {key: rigid[key][inner] for key in ("a0", "a1")}, (q[:, sb], qd[:, sb], qdd[:, sb]),
                                (q[:, sa], qd[:, sa], qdd[:, sa]), (dcx * c + dcy * s, -dcx * s + dcy * c), m0.bb,
                                m0.ab, exact=_loop_iteration.FIELD_AXIAL_INERTIA))
    (c3, s3, m3, (r3x, r3y)), (c4, s4, m4, _) = loads
    sin43 = s4 * c3 - c4 * s3
    fcx = (m3 * c4 + m4 * c3) / sin43  # the joint force at C on the coupler (end_forces on the moved chords)
    fcy = (m3 * s4 + m4 * s3) / sin43
    bx, by = (v[inner] for v in k["B"])
    return bx * (r3y - fcy) - by * (r3x - fcx)
