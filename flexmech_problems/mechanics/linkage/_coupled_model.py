"""The coupled closed-loop model of a linkage (``simulate_linkage(..., coupling="coupled")``).

The substructured model (``_simulate.py``) simulates every flexible link as a pinned-pinned
substructure whose joints move quasi-statically. Here the links are assembled through their
shared joints, as the four-bar's coupled model (``mechanics/four_bar_coupled.py``), with the
same loop algebra (``mechanics/_coupled.py``) and the same fixed-point iteration
(``mechanics/_loop_iteration.py``): every RRR dyad joint is a joint of the loop, every dyad link
(flexible or rigid) one loop equation ``e_j . (d_end - d_start) = delta_j - Delta_j`` (a rigid
link: 0), so that a compound joint (the six-bar's ``C``: coupler, follower and link5) moves with
every link that meets there and its motion loads all of them at every instant. The joint forces
(``pin_forces``, dyad by dyad, with the chords' extra accelerations and the flexible links'
elastic inertia), hence the axial forces and geometric stiffness, are those of the current pass.

The four-bar declared as a linkage (``FOUR_BAR_LINKAGE``) reproduces
``simulate_four_bar(coupling="coupled")`` to rounding (tests/mechanics/linkage/test_coupled_linkage.py).
RRP dyads (sliders) are not part of the loop algebra (an elastic slider's axial end is free):
a linkage with one is rejected with its name.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .. import beam
from .._coupled import LoopLink, chord_shortening, compliance_rates, compliance_time_scale, joint_motion
from .._link import (
    DIVERGENCE_SCALE,
    at_all_nodes,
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
from .._field_axial import field_axial_load, field_axial_tensor
from .._loop_iteration import iterate_loop
from ..modal import propagate_fast
from ..sections import rod_section
from ..stress import link_mass
from ._crank_torque import crank_torque
from ._dynamics import pin_forces
from ._kinematics import linkage_kinematics
from ._model import RRP, Linkage
from ._outputs import flexible_link_outputs, joint_outputs

__all__ = ["simulate_chunk_coupled", "check_coupled"]


def check_coupled(linkage: Linkage) -> None:
    """Raise a ValueError naming the dyad when ``linkage`` cannot be coupled (an RRP dyad)."""
    for d in linkage.dyads:
        if isinstance(d, RRP):
            raise ValueError(f"coupling = 'coupled' closes loops of RRR dyads; linkage {linkage.name!r} has the "
                             f"RRP dyad {d.joint!r} (a slider): use coupling = 'substructured'")


def _take(geo, rows):
    return {"length": {k: v[rows] for k, v in geo["length"].items()},
            "ground": {k: (v[0][rows], v[1][rows]) for k, v in geo["ground"].items()},
            "props": {k: v[rows] for k, v in geo["props"].items()}}


def _loop_model(linkage, geo, grid, omega, zeta, n_el, initial_state_kind, geometric_stiffness,
                rotating_frame):
    """The loop model of ``_loop_iteration`` for the designs of ``geo`` (see that module)."""
    h = grid.h
    k = linkage_kinematics(linkage, geo, grid.times[:, None], omega)  # (n_nodes, N)
    flex = linkage.flexible_links
    bb = beam.bending_basis(n_el)
    ab = beam.axial_basis_fixed(n_el)
    mb, ma = bb.eigenvalues.size, ab.eigenvalues.size
    col = lambda v: v[None, :, None]  # noqa: E731  (m,) -> (1, m, 1)
    correct = geometric_stiffness and linkage.joint_force_correction
    joints = [d.joint for d in linkage.dyads]  # every RRR joint moves elastically
    index = {name: i for i, name in enumerate(joints)}
    data, loop = {}, []
    for name in linkage.dyad_links:
        start, end = linkage.ends(name)
        kl = k["links"][name]
        L, c, s = kl["L"], kl["c"], kl["s"]
        asx, asy = k["joints"][start]["a"]
        props = geo["props"][name]
        area, inertia = rod_section(props[:, 2], props[:, 3])
        rho_a = props[:, 0] * area
        data[name] = dict(L=L, c=c, s=s, rho=props[:, 0], E=props[:, 1], h=props[:, 2] * 1e-3, area=area,
                          inertia=inertia, rho_a=rho_a, start=start, end=end,
                          rigid=dict(t0=-asx * s + asy * c, t1=kl["al"] * L, a0=asx * c + asy * s,
                                     a1=-(kl["w"] ** 2) * L))
        loop.append(LoopLink(index.get(start, -1), index[end], c, s, kl["w"], kl["al"]))
    n_joints = len(joints)
    omegas_b = [np.sqrt(bb.eigenvalues[:, None] * (data[nm]["E"] * data[nm]["inertia"]
                                                   / (data[nm]["rho_a"] * data[nm]["L"] ** 4))) for nm in flex]
    omegas_a = [np.sqrt(ab.eigenvalues[:, None] * (data[nm]["E"] * data[nm]["area"]
                                                   / (data[nm]["rho_a"] * data[nm]["L"] ** 2))) for nm in flex]
    w_all = np.concatenate(omegas_b + omegas_a, axis=0)
    geo_g = bb.geometric if geometric_stiffness else None
    scale = DIVERGENCE_SCALE * np.min([data[nm]["L"] for nm in flex], axis=0)
    zero = np.zeros_like(k["links"][linkage.dyad_links[0]]["c"])
    axial_tensor = field_axial_tensor(n_el)

    def assemble(extra, qdd, state=None):
        """Loads and axial forces of the flexible links for the chords' extra accelerations
        ``extra`` (per dyad link) and the last pass's elastic accelerations ``qdd`` (or None);
        ``state`` (the last pass's ``q, qd``, or None) adds the geometric stiffness of the
        field's own axial inertia (``_field_axial``)."""
        acc, moments, resultants = {}, {}, {}
        for j, nm in enumerate(linkage.dyad_links):
            lk = data[nm]
            a = {key: lk["rigid"][key] + extra[j][key] for key in lk["rigid"]}
            mass = lk["rho_a"] * lk["L"]
            moments[nm] = end_normal_force(mass, a["t0"], a["t1"])
            ae, an = a["a0"] + 0.5 * a["a1"], a["t0"] + 0.5 * a["t1"]  # the centre's acceleration
            resultants[nm] = (mass * (ae * lk["c"] - an * lk["s"]), mass * (ae * lk["s"] + an * lk["c"]))
            acc[nm] = a
        if qdd is not None and correct:  # the flexible links' elastic transverse inertia
            for j, nm in enumerate(flex):
                lk = data[nm]
                qb = qdd[:, j * mb : (j + 1) * mb]
                moments[nm] = moments[nm] + extrapolated_to_all_nodes(lk["rho_a"] * lk["L"] * combine(bb.load[1], qb))
                fn = extrapolated_to_all_nodes(lk["rho_a"] * lk["L"] * combine(bb.load[0], qb))
                rx, ry = resultants[nm]
                resultants[nm] = (rx - fn * lk["s"], ry + fn * lk["c"])
        f_end, _ = pin_forces(linkage, k, moments, resultants, {})
        loads_b, loads_a, axial = [], [], []
        for nm in flex:
            a, lk = acc[nm], data[nm]
            loads_b.append(-(a["t0"][:, None] * col(bb.load[0]) + a["t1"][:, None] * col(bb.load[1])))
            loads_a.append(-(a["a0"][:, None] * col(ab.load[0]) + a["a1"][:, None] * col(ab.load[1])))
            if state is not None:
                j, kl = flex.index(nm), k["links"][nm]
                sl = slice(j * mb, (j + 1) * mb)
                loads_b[-1] = loads_b[-1] + extrapolated_to_all_nodes(field_axial_load(
                    axial_tensor, state[0][:, sl], state[1][:, sl], kl["w"][1:-1], kl["al"][1:-1], lk["L"]))
            axial.append(axial_force_coefficients(lk["rho_a"] * lk["L"], a["a0"], a["a1"], f_end[nm]))
        return np.concatenate(loads_b + loads_a, axis=1), axial

    def p_of(axial_forces):  # N / (rho A L^2) per flexible link
        return [axial_forces[j] / (data[nm]["rho_a"] * data[nm]["L"] ** 2) for j, nm in enumerate(flex)]

    last = {}

    def solve(load, p_links, unstable):
        coupling = link_coupling(
            [(j * mb, geo_g, without(p_links[j], unstable), k["links"][nm]["w"] if rotating_frame else None)
             for j, nm in enumerate(flex)], mb, h)
        q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
        last.update(load=load, coupling=coupling)
        return propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)

    def elongation(nn, nm):  # delta = int N / (E A) dx for N = n0 + n1 x_hat + n2 x_hat^2
        lk = data[nm]
        return lk["L"] / (lk["E"] * lk["area"]) * (nn[:, 0] + nn[:, 1] / 2 + nn[:, 2] / 3)

    def joint(q, qd, qdd, axial_forces):
        # the joints' compliance: the elongation's rates add those of the elastic axial forces
        # that the links' elastic transverse inertia puts in the joint forces (smoothed, see
        # _coupled.COMPLIANCE_BAND); without geometric stiffness the joint forces are rigid-body
        compliant = compliance_rates_of(qdd) if correct else None
        b, bd, bdd = [], [], []
        for nm in linkage.dyad_links:
            if nm not in flex:  # a rigid link keeps its length
                z = np.zeros(q.shape[:1] + q.shape[2:])
                z = at_all_nodes(z)
                b.append(z)
                bd.append(z)
                bdd.append(z)
                continue
            j = flex.index(nm)
            sl = slice(j * mb, (j + 1) * mb)
            short = [extrapolated_to_all_nodes(v) for v in chord_shortening(bb.geometric[0], q[:, sl], qd[:, sl], qdd[:, sl],
                                                               data[nm]["L"])]
            b.append(elongation(axial_forces[j], nm) - short[0])
            r1, r2 = delta_rates[j]
            if compliant is not None:
                r1, r2 = r1 + compliant[j][0], r2 + compliant[j][1]
            bd.append(r1 - short[1])
            bdd.append(r2 - short[2])
        return joint_motion(loop, n_joints, b, bd, bdd)

    def compliance_rates_of(qdd):
        """Per flexible link the rates of its elongation under the elastic part of its axial
        force (the joint forces of the elastic transverse inertia ``qdd``)."""
        _, with_inertia = assemble(no_extra, qdd)
        return [compliance_rates(elongation(with_inertia[j], nm) - elongation(axial[j], nm), time_scale, h)
                for j, nm in enumerate(flex)]

    no_extra = [{key: zero for key in ("t0", "t1", "a0", "a1")} for _ in linkage.dyad_links]
    load, axial = assemble(no_extra, None)
    # the elongation's rates: those of the rigid-body axial forces (smooth, closed-form
    # kinematics) plus, in ``joint``, those of the elastic transverse inertia's part, smoothed
    # (four_bar_coupled says why the chords' own elastic acceleration is left out of them)
    time_scale = compliance_time_scale([w[0] for w in omegas_b])
    delta_rates = []
    for j, nm in enumerate(flex):
        rate1 = rate(elongation(axial[j], nm), h)
        delta_rates.append((rate1, rate(rate1, h)))
    return SimpleNamespace(k=k, data=data, loop=loop, n_joints=n_joints, joints=joints, bb=bb, ab=ab, mb=mb,
                           ma=ma, omegas_b=omegas_b, omegas_a=omegas_a, w_all=w_all, scale=scale, load=load,
                           axial=axial, assemble=assemble, p_of=p_of, solve=solve, joint=joint, last=last,
                           elongation=elongation, delta_rates=delta_rates, flex=flex)


def simulate_chunk_coupled(linkage: Linkage, geo: dict, grid, omega, zeta, n_el, slider, initial_state_kind,
                           geometric_stiffness, rotating_frame, diagnostics=None):
    """One batch of designs of the coupled model; the outputs of ``_simulate.simulate_chunk`` plus
    ``coupling_passes`` (N,), the propagations each design needed. ``slider`` is unused (no RRP
    dyad is coupled). ``diagnostics``, a dict, receives the last propagation's state, load,
    coupling, frequencies, the joints' displacement, the loop model and the axial forces."""
    n = next(iter(geo["length"].values())).shape[0]

    def build(rows):
        return _loop_model(linkage, _take(geo, rows), grid, omega, zeta, n_el, initial_state_kind,
                           geometric_stiffness, rotating_frame)

    fp = iterate_loop(build, n, grid.n_nodes, geometric_stiffness)
    m0 = fp.model
    if diagnostics is not None:
        diagnostics.update(fp.last, q=fp.q, qd=fp.qd, qdd=fp.qdd, omega=m0.w_all, d=fp.d, model=m0, axial=fp.axial)
    k, data, bb, ab, mb, ma = m0.k, m0.data, m0.bb, m0.ab, m0.mb, m0.ma
    flex = linkage.flexible_links
    sel = grid.output_nodes
    q = fp.q[sel]
    node = slice(sel.start + 1, sel.stop + 1, sel.step)  # kinematics arrays start at t = -h
    zero = np.zeros(q.shape[:1] + q.shape[2:])
    disp = {name: (zero, zero) for name in linkage.joints}
    for i, name in enumerate(m0.joints):
        disp[name] = (fp.d[node, :, i, 0], fp.d[node, :, i, 1])
    # the rigid-body pin forces (as the substructured model reports them)
    rigid_m, rigid_r = {}, {}
    for nm, lk in data.items():
        a, mass = lk["rigid"], lk["rho_a"] * lk["L"]
        rigid_m[nm] = end_normal_force(mass, a["t0"], a["t1"])
        ae, an = a["a0"] + 0.5 * a["a1"], a["t0"] + 0.5 * a["t1"]
        rigid_r[nm] = (mass * (ae * lk["c"] - an * lk["s"]), mass * (ae * lk["s"] + an * lk["c"]))
    rigid_axial, forces = pin_forces(linkage, k, rigid_m, rigid_r, {})

    tr = np.transpose
    out = {}
    for nm in linkage.dyad_links:
        lk = data[nm]
        co, so = lk["c"][node], lk["s"][node]
        sx, sy = k["joints"][lk["start"]]["p"]
        ex, ey = k["joints"][lk["end"]]["p"]
        (dsx, dsy), (dex, dey) = disp[lk["start"]], disp[lk["end"]]
        # the midpoint of the moved chord
        mx = 0.5 * (sx[node] + ex[node] + dsx + dex)
        my = 0.5 * (sy[node] + ey[node] + dsy + dey)
        if nm not in flex:
            out[f"{nm}_midpoint"] = np.stack([tr(mx), tr(my)], axis=-1)
            a = lk["rigid"]
            nn = axial_force_coefficients(lk["rho_a"] * lk["L"], a["a0"], a["a1"], rigid_axial[nm])
            out[f"{nm}_axial_force"] = tr(nn[node, 0])
            out[f"{nm}_mass"] = link_mass(lk["rho"], lk["area"], lk["L"])
            continue
        i = flex.index(nm)
        qb = q[:, i * mb : (i + 1) * mb]
        w_mid = combine(bb.midpoint, qb)
        u_lin = combine(ab.midpoint, q[:, len(flex) * mb + i * ma : len(flex) * mb + (i + 1) * ma])
        shortening, = quadratic((bb.shortening,), qb)
        # the midpoint's own motion relative to the moved chord (four_bar_coupled)
        u_rel = u_lin + shortening / lk["L"]
        px = mx + co * u_rel - so * w_mid
        py = my + so * u_rel + co * w_mid
        out[f"{nm}_midpoint"] = np.stack([tr(px), tr(py)], axis=-1)
        flexible_link_outputs(out, nm, lk, qb, w_mid, u_rel, fp.axial[i][node], bb, n_el, m0.omegas_b[i],
                              m0.omegas_a[i], fp.ratios[i][0], omega)
    joint_outputs(out, linkage, k, node, disp, forces, n)
    # the driving torque of the whole kinematic field (docs/validation.md, section 6)
    out["crank_torque"] = tr(crank_torque(linkage, m0, fp.q, fp.qd, np.where(fp.unstable, 0.0, fp.qdd), fp.axial,
                                          joints=(fp.d, fp.dd, fp.ddd))[sel])
    out["coupling_passes"] = fp.passes
    out["_buckles"] = fp.unstable
    out["_diverges"] = fp.unstable & ~fp.statically
    out["_unconverged"] = ~fp.converged & ~fp.unstable
    return out
