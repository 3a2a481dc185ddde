"""Kineto-elastodynamic simulation of any linkage: designs -> Responses (SI).

The model of each flexible link is the package's (``mechanics/_link.py``, ``beam.py``,
``modal.py``; derivation in ``docs/model.md``): Euler-Bernoulli dyad elements in the link's rigid
chord frame, pins on the chord, the inertial load of the rigid-body motion (Eq. 17), modal damping
(Eqs. 18-19), optional geometric stiffness from the axial force of the rigid-body inverse dynamics
(corrected for the links' elastic inertia when the linkage asks for it) and the rotating-frame
term. Axially a link is held at both ends, except the link of an RRP dyad with
``slider="elastic"``, whose end is free and carries the slider's mass (the slider-crank's model).
Joints carry no mass; they move quasi-statically with the links' elongations.
"""

from __future__ import annotations

import numpy as np

from .. import beam
from .._coupled import chord_shortening
from .._link import (
    DIVERGENCE_SCALE,
    at_all_nodes,
    axial_force_coefficients,
    buckling,
    combine,
    diverged,
    end_normal_force,
    initial_state,
    link_coupling,
    quadratic,
    without,
)
from ..modal import propagate_fast
from ..sections import rod_section
from ..slider_crank import slider_guide_rates
from ..stress import link_mass
from ._dynamics import joint_accelerations, joint_displacements, pin_forces
from ._kinematics import linkage_kinematics
from ._model import RRP, Linkage
from ._outputs import flexible_link_outputs, joint_outputs

__all__ = ["simulate_chunk"]

_AVERAGE_SAMPLES = 256  # crank angles of the turn average of an elastic slider's mass
# Picard steps of the elastic joint-force correction: one, as simulate_four_bar, so that the
# general path reproduces it (measured on the six-bar against Exudyn, without joint shortening: a
# second step moves the deflection errors by up to 2e-3 in the Eq. 24 measure, either way, and a
# third by at most 1e-4). Of the joint-shortening load: three (the fixed point: on the six-bar and
# the four-bar against Exudyn the third step's figures are within 4e-5 of the sixth's; one step
# leaves up to 2.5e-3)
_CORRECTION_PASSES = 1
_SHORTENING_PASSES = 3


def _slider_dyads(linkage, slider):
    """RRP dyads whose flexible link carries its slider elastically (axial end free)."""
    if slider != "elastic":
        return {}
    return {d.link: d for d in linkage.dyads if isinstance(d, RRP) and linkage.link(d.link).flexible}


def simulate_chunk(linkage: Linkage, geo: dict, grid, omega, zeta, n_el, slider, initial_state_kind,
                   geometric_stiffness, rotating_frame, joint_shortening=False):
    """One batch of designs (``geo`` from ``resolve``); returns named per-design arrays."""
    # layout: time first, design last (see slider_crank._simulate_chunk)
    h = grid.h
    k = linkage_kinematics(linkage, geo, grid.times[:, None], omega)  # (n_nodes, N)
    n = next(iter(geo["length"].values())).shape[0]
    flex = linkage.flexible_links
    elastic_sliders = _slider_dyads(linkage, slider)
    bb = beam.bending_basis(n_el)
    ab = beam.axial_basis_fixed(n_el)
    lm = beam.link_matrices(n_el)
    mb = bb.eigenvalues.size
    col = lambda v: v[None, :, None]  # noqa: E731  (m,) -> (1, m, 1)

    # every dyad link: chord-frame rigid accelerations, its inertia, the normal end force
    data = {}
    for name in linkage.dyad_links:
        start, end = linkage.ends(name)
        kl = k["links"][name]
        L, c, s = kl["L"], kl["c"], kl["s"]
        asx, asy = k["joints"][start]["a"]
        props = geo["props"][name]
        area, inertia = rod_section(props[:, 2], props[:, 3])
        rho_a = props[:, 0] * area
        lk = dict(L=L, c=c, s=s, t0=-asx * s + asy * c, t1=kl["al"] * L, a0=asx * c + asy * s,
                  a1=-(kl["w"] ** 2) * L, rho=props[:, 0], E=props[:, 1], h=props[:, 2] * 1e-3,
                  area=area, inertia=inertia, rho_a=rho_a, start=start, end=end)
        lk["m"] = end_normal_force(rho_a * L, lk["t0"], lk["t1"])
        mass = rho_a * L
        # the centre's acceleration: chord components at x_hat = 1/2
        ae, an = lk["a0"] + 0.5 * lk["a1"], lk["t0"] + 0.5 * lk["t1"]
        lk["R"] = (mass * (ae * c - an * s), mass * (ae * s + an * c))
        data[name] = lk
    slider_force = {d.joint: d.slider_mass * k["sliders"][d.joint]["sdd"] for d in linkage.dyads if isinstance(d, RRP)}
    axial, forces = pin_forces(linkage, k, {nm: lk["m"] for nm, lk in data.items()},
                               {nm: lk["R"] for nm, lk in data.items()}, slider_force)
    for name, lk in data.items():
        lk["fe"] = axial[name]
        lk["N"] = axial_force_coefficients(lk["rho_a"] * lk["L"], lk["a0"], lk["a1"], lk["fe"])  # (T, 3, N)

    # modal bases of the flexible links: every link's bending modes first, then the axial ones
    omegas_b, omegas_a, loads_b, loads_a, ps = [], [], [], [], []
    for name in flex:
        lk = data[name]
        L, rho_a = lk["L"], lk["rho_a"]
        omegas_b.append(np.sqrt(bb.eigenvalues[:, None] * (lk["E"] * lk["inertia"] / (rho_a * L**4))))
        loads_b.append(-(lk["t0"][:, None] * col(bb.load[0]) + lk["t1"][:, None] * col(bb.load[1])))
        if name in elastic_sliders:
            d = elastic_sliders[name]
            sl = k["sliders"][d.joint]
            # slider mass on the link's axial end DOF: the guide makes the slider's motion along it
            # s = u_L / cos(th - gamma); its kinetic energy m u_L'^2 / (2 cos^2) enters the
            # (time-invariant) mass matrix by its average over a crank turn, and the exact virtual
            # work of the slider's inertial force the load (see slider_crank._simulate_chunk)
            mu_s = d.slider_mass / (rho_a * L)
            mu_eff = mu_s * _turn_average_inverse_cos2(linkage, geo, d)
            lam_a, phi_a = beam.axial_modes_with_end_mass(n_el, mu_eff)  # (N, m_a), (N, n+1, m_a)
            p_a = np.einsum("ki,nim->kmn", lm.axial_load, phi_a)  # (2, m_a, N)
            end_a = phi_a[:, -1, :].T  # (m_a, N)
            loads_a.append(-(lk["a0"][:, None, :] * p_a[0] + lk["a1"][:, None, :] * p_a[1]
                             + (mu_s * sl["sdd"] / sl["cg"])[:, None, :] * end_a))
            lk["mid_a"] = ((lm.axial_at(0.5) @ phi_a) - 0.5 * phi_a[:, -1, :]).T
            lk["end_a"] = end_a
            lam_a = lam_a.T
        else:
            lam_a = np.broadcast_to(ab.eigenvalues[:, None], (ab.eigenvalues.size, n))
            loads_a.append(-(lk["a0"][:, None] * col(ab.load[0]) + lk["a1"][:, None] * col(ab.load[1])))
            lk["mid_a"] = np.broadcast_to(ab.midpoint[:, None], lam_a.shape)
            lk["end_a"] = None
        omegas_a.append(np.sqrt(lam_a * (lk["E"] * lk["area"] / (rho_a * L**2))))
        ps.append(lk["N"] / (rho_a * L**2))
    ma = [w.shape[0] for w in omegas_a]
    off_a = np.concatenate([[0], np.cumsum(ma)]) + len(flex) * mb
    w_all = np.concatenate(omegas_b + omegas_a, axis=0)
    base_load = np.concatenate(loads_b + loads_a, axis=1)
    extra_load = None
    ratios = [buckling(wb, pl, bb.geometric, check=geometric_stiffness) for wb, pl in zip(omegas_b, ps)]
    geo_g = bb.geometric if geometric_stiffness else None
    unstable = np.zeros(n, bool)
    if geometric_stiffness:
        for r in ratios:
            unstable = unstable | r[1]
    statically = unstable.copy()
    scale = DIVERGENCE_SCALE * np.min([data[nm]["L"] for nm in flex], axis=0)

    def solve(p_links):
        load = base_load if extra_load is None else base_load + extra_load
        coupling = link_coupling(
            [(j * mb, geo_g, without(p_links[j], unstable), k["links"][nm]["w"] if rotating_frame else None)
             for j, nm in enumerate(flex)], mb, h)
        q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
        return propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)

    q, qd, qdd = solve(ps)
    if geometric_stiffness:
        gone = diverged(q, scale) & ~unstable
        unstable = unstable | gone
        if linkage.joint_force_correction:
            # The links' elastic transverse inertia adds to the joint forces, and through the joints'
            # geometry to the links' axial forces; a further pass feeds the last pass's
            # accelerations into the geometric stiffness (Picard steps on the correction)
            rigid_n = {nm: data[nm]["N"] for nm in flex}
            for _ in range(_CORRECTION_PASSES):
                qdd = np.where(unstable, 0.0, qdd)
                moments, resultants = {}, {}
                for nm in linkage.dyad_links:
                    zero = 0.0 * data[nm]["m"]
                    moments[nm], resultants[nm] = zero, (zero, zero)
                for j, nm in enumerate(flex):
                    lk = data[nm]
                    qb = qdd[:, j * mb : (j + 1) * mb]
                    moments[nm] = at_all_nodes(lk["rho_a"] * lk["L"] * combine(bb.load[1], qb))
                    fn = at_all_nodes(lk["rho_a"] * lk["L"] * combine(bb.load[0], qb))
                    resultants[nm] = (-fn * lk["s"], fn * lk["c"])
                dfe, _ = pin_forces(linkage, k, moments, resultants, {})
                for nm in flex:
                    lk = data[nm]
                    lk["N"] = rigid_n[nm].copy()
                    lk["N"][:, 0] += dfe[nm]
                ps = [data[nm]["N"] / (data[nm]["rho_a"] * data[nm]["L"] ** 2) for nm in flex]
                q, qd, qdd = solve(ps)
                tipped = diverged(q, scale) & ~unstable
                if tipped.any():  # designs the correction tipped over: rerun without their axial force
                    unstable = unstable | tipped
                    q, qd, qdd = solve(ps)
        elif gone.any():  # parametrically unstable under its axial force: masked, rerun bounded
            q, qd, qdd = solve(ps)
    if joint_shortening:
        # A bent link's chord shortens by (1/2) int w'^2 dx (second order): the joints it holds
        # move, and a link hung from them feels their acceleration, e.g. the coupler's
        # shortening at twice its bending frequency shakes a dyad hung from C. Fed back as a
        # load on the dependent links' bending modes (Picard steps from the first pass's response,
        # see _SHORTENING_PASSES). The chord change also enters the joints' paths below
        for _ in range(_SHORTENING_PASSES):
            # chord change -c = -q.G.q / 2L and its rates, exact from the propagator's states
            # (a difference quotient on the output grid would blunt the 2 f drive)
            chord = {}
            for j, nm in enumerate(flex):
                sl_b = slice(j * mb, (j + 1) * mb)
                c0, c1, c2 = chord_shortening(bb.geometric[0], q[:, sl_b], qd[:, sl_b], qdd[:, sl_b], data[nm]["L"])
                chord[nm] = (-c0, -c1, -c2)
            moved = joint_accelerations(linkage, k, slice(1, 1 + q.shape[0]), chord)
            acc = {jn: tuple(at_all_nodes(np.broadcast_to(v, q[:, 0].shape)) for v in a_xy)
                   for jn, a_xy in moved.items()}
            extra = np.zeros_like(base_load)
            for j, nm in enumerate(flex):
                lk = data[nm]
                (asx, asy), (aex, aey) = acc[lk["start"]], acc[lk["end"]]
                dt0 = -asx * lk["s"] + asy * lk["c"]
                dt1 = -(aex - asx) * lk["s"] + (aey - asy) * lk["c"]
                extra[:, j * mb : (j + 1) * mb] = -(dt0[:, None] * col(bb.load[0]) + dt1[:, None] * col(bb.load[1]))
            extra_load = extra
            q, qd, qdd = solve(ps)
            if geometric_stiffness:
                tipped = diverged(q, scale) & ~unstable
                if tipped.any():  # the shaking tipped a design over: masked, rerun bounded
                    unstable = unstable | tipped
                    q, qd, qdd = solve(ps)
    sel = grid.output_nodes
    q, qd, qdd = q[sel], qd[sel], qdd[sel]  # (n_t, m, N)
    node = slice(sel.start + 1, sel.stop + 1, sel.step)  # kinematics arrays start at t = -h

    # elongations delta = int N / (E A) dx of links held at both ends; sliders' elastic shift
    elong: dict = {}
    shift: dict = {}
    for j, nm in enumerate(flex):
        lk = data[nm]
        if lk["end_a"] is None:
            elong[nm] = (lk["L"] / (lk["E"] * lk["area"]) * (lk["N"][:, 0] + lk["N"][:, 1] / 2 + lk["N"][:, 2] / 3))[node]
        else:
            d = elastic_sliders[nm]
            sl, kl = k["sliders"][d.joint], k["links"][nm]
            qa = slice(off_a[j], off_a[j + 1])
            u = combine(lk["end_a"], q[:, qa])
            ud = combine(lk["end_a"], qd[:, qa])
            udd = combine(lk["end_a"], qdd[:, qa])
            lk["u_end"] = u
            shift[d.joint] = slider_guide_rates(u, ud, udd, sl["cg"][node], sl["sg"][node], kl["w"][node],
                                                kl["al"][node])
    if joint_shortening:
        for j, nm in enumerate(flex):
            if nm in elong:
                sl_b = slice(j * mb, (j + 1) * mb)
                chord = chord_shortening(bb.geometric[0], q[:, sl_b], qd[:, sl_b], qdd[:, sl_b], data[nm]["L"])[0]
                elong[nm] = elong[nm] - chord
    disp = joint_displacements(linkage, k, node, elong, {j: r[0] for j, r in shift.items()})

    tr = np.transpose
    out = {}
    for j, nm in enumerate(linkage.dyad_links):
        lk = data[nm]
        length = lk["L"]
        co, so = lk["c"][node], lk["s"][node]
        sx, sy = k["joints"][lk["start"]]["p"]
        ex, ey = k["joints"][lk["end"]]["p"]
        (dsx, dsy), (dex, dey) = disp[lk["start"]], disp[lk["end"]]
        if nm not in flex:  # a rigid link: its midpoint rides on its moving joints
            px = 0.5 * (sx[node] + ex[node]) + 0.5 * (dsx + dex)
            py = 0.5 * (sy[node] + ey[node]) + 0.5 * (dsy + dey)
            out[f"{nm}_midpoint"] = np.stack([tr(px), tr(py)], axis=-1)
            out[f"{nm}_axial_force"] = tr(lk["N"][node, 0])
            out[f"{nm}_mass"] = link_mass(lk["rho"], lk["area"], length)
            continue
        i = flex.index(nm)
        qb = q[:, i * mb : (i + 1) * mb]
        w_mid = combine(bb.midpoint, qb)
        u_lin = combine(lk["mid_a"], q[:, off_a[i] : off_a[i + 1]])
        # the bent link's midpoint also moves back by (1/2) int_0^(L/2) w'^2 (second order)
        shortening, slope_half = quadratic((bb.shortening, bb.slope_half), qb)
        u_abs = u_lin - 0.5 * slope_half / length
        px = 0.5 * (sx[node] + ex[node]) + co * u_abs - so * w_mid + 0.5 * (dsx + dex)
        py = 0.5 * (sy[node] + ey[node]) + so * u_abs + co * w_mid + 0.5 * (dsy + dey)
        out[f"{nm}_midpoint"] = np.stack([tr(px), tr(py)], axis=-1)
        flexible_link_outputs(out, nm, lk, qb, w_mid, u_lin + shortening / length, lk["N"][node], bb, n_el,
                              omegas_b[i], omegas_a[i], ratios[i][0], omega)
    joint_outputs(out, linkage, k, node, disp, forces, n)
    for d in linkage.dyads:
        if isinstance(d, RRP):
            sl = k["sliders"][d.joint]
            s_el, sd_el, sdd_el = shift.get(d.joint, (0.0, 0.0, 0.0))
            out[f"{d.joint}_position"] = tr(sl["s"][node] + s_el)
            out[f"{d.joint}_velocity"] = tr(sl["sd"][node] + sd_el)
            out[f"{d.joint}_acceleration"] = tr(sl["sdd"][node] + sdd_el)
    out["_buckles"] = unstable
    out["_diverges"] = unstable & ~statically
    return out


def _turn_average_inverse_cos2(linkage, geo, d):
    """Average over a crank turn of ``1 / cos^2(th - gamma)`` of an RRP link (N,).

    The trapezoidal rule on a periodic analytic function converges geometrically: at
    :data:`_AVERAGE_SAMPLES` points it is exact to rounding (for the slider-crank it reproduces
    the closed form ``1 / sqrt(1 - (l2 / l3)^2)``; its error falls like ``q^(M/2)``,
    ``q = (1 - c) / (1 + c)``, ``c = sqrt(1 - (l2/l3)^2)``: below 1e-40 at l2 / l3 = 0.5).
    """
    theta = np.linspace(0.0, 2 * np.pi, _AVERAGE_SAMPLES, endpoint=False)[:, None]
    cg = linkage_kinematics(linkage, geo, theta, 1.0)["sliders"][d.joint]["cg"]
    return np.mean(1.0 / cg**2, axis=0)
