"""Whole-mechanism energy balance of the coupled model: work of the driving torque against the
change of kinetic + strain energy (docs/validation.md, section 6).

Run from the repository root:  python docs/scripts/mechanism_energy.py

For one undamped design at a time (zeta = 0, 2 elements, quasi-static start) the coupled model's
own kinematics of every flexible link, material point ``x_hat`` of its chord frame::

    r = r_s + d_s + x_hat (L e + d_e - d_s) + (u + u2) e + w n,
    u2(x_hat) = (x_hat S(1) - S(x_hat)) / (2 L),   S(x) = int_0^x (dw/dx_hat)^2 dx_hat,

(rigid start joint ``r_s``, the joints' elastic displacements ``d``, the axial modes ``u``, the
second-order axial shift ``u2`` of the bent link relative to its moved chord, the bending field
``w``) give the kinetic energy ``T = 1/2 rho A int |r'|^2 dx`` exactly (Gauss quadrature, 8
points per element, every term of the velocity, the Coriolis-like ``omega (u n - w e)`` too), the
strain energy ``U = 1/2 rho A L (sum omega_b^2 q^2 + sum omega_a^2 q_a^2)``, and the driving power
``P = F_B . v_B``, the force of the crank pin on the coupler (the model's own pin forces:
rigid-body, the chords' extra accelerations and the links' elastic transverse inertia) times the
pin's velocity. The script prints ``int P dt - (T + U)|_0^t_end`` relative to the range of ``T``
and to the range of the elastic energy, for the rigid limit (E x 1e6: a check of the script's
own arithmetic) and the flexible designs, at two steps, and with the inertia of the elastic
field's frame terms added to the pin forces (``frame_terms``).
"""

from __future__ import annotations

from pathlib import Path
from unittest import mock

import numpy as np

from flexmech_problems.mechanics import _loop_iteration, beam
from flexmech_problems.mechanics._checks import check_time_grid
from flexmech_problems.mechanics._coupled import chord_acceleration
from flexmech_problems.mechanics._grid import internal_grid
from flexmech_problems.mechanics._link import combine, end_normal_force
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, SIX_BAR
from flexmech_problems.mechanics.linkage._coupled_model import simulate_chunk_coupled
from flexmech_problems.mechanics.linkage._dynamics import pin_forces
from flexmech_problems.mechanics.linkage._kinematics import resolve
from flexmech_problems.mechanics.responses import default_time_grid

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
N_EL = 2
GX, GW = np.polynomial.legendre.leggauss(8)
GX, GW = 0.5 * (GX + 1.0), 0.5 * GW


def _quadrature(n_el):
    """Points x_hat, weights, bending rows Psi (g, m), slope rows dPsi (g, m), axial rows X (g, ma)
    and the modal S(x_hat) matrices (g, m, m) of a link of n_el elements."""
    bb, ab = beam.bending_basis(n_el), beam.axial_basis_fixed(n_el)
    lm = beam.link_matrices(n_el)
    le = 1.0 / n_el
    xs, ws, psi, dpsi, ax, smat = [], [], [], [], [], []
    for e in range(n_el):
        _, tr = beam.element_shape_functions(GX, le)
        for g, xi in enumerate(GX):
            row = np.zeros(bb.shapes.shape[0])
            drow = np.zeros_like(row)
            row[2 * e : 2 * e + 4] = tr[0, g]
            drow[2 * e : 2 * e + 4] = tr[1, g]
            x_hat = (e + xi) * le
            xs.append(x_hat)
            ws.append(GW[g] * le)
            psi.append(row @ bb.shapes)
            dpsi.append(drow @ bb.shapes)
            ax.append(lm.axial_at(x_hat) @ ab.shapes)
            smat.append(bb.shapes.T @ beam._slope_square_integral(n_el, x_hat) @ bb.shapes)
    return (np.array(xs), np.array(ws), np.array(psi), np.array(dpsi), np.array(ax), np.array(smat),
            bb.shapes.T @ lm.geometric[0] @ bb.shapes)


def balance(linkage, x, max_step, e_factor=1.0, frame_terms=False):
    """(imbalance / range of T, imbalance / range of the elastic energy, range of T (J), range of
    the elastic energy (J)) of one design. ``frame_terms`` adds to the pin forces the inertia of
    the elastic field's centripetal, Coriolis and tangential accelerations (and the axial modes'
    own), which the model leaves out of them (and, but for the centripetal term, of its links)."""
    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, max_step)
    geo = resolve(linkage, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9 * e_factor, "h": 1.5, "a": 24.0})
    diag = {}
    with mock.patch.object(_loop_iteration, "PASS_TOLERANCE", 1e-10):  # the fixed point to rounding
        simulate_chunk_coupled(linkage, geo, grid, 26.18, 0.0, N_EL, "elastic", "quasi-static", True, True, diag)
    m0, q, qd, qdd, axial = diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"]
    k, data, mb, ma = m0.k, m0.data, m0.mb, m0.ma
    flex = linkage.flexible_links
    inner = slice(1, -1)  # the propagator's outputs are the grid's nodes 1 .. n - 2
    _, dd_all, ddd_all = m0.joint(q, qd, qdd, axial)
    dd = dd_all[inner]
    xs, ws, psi, dpsi, axr, smat, sfull = _quadrature(N_EL)
    zero = np.zeros(q.shape[:1] + q.shape[2:])
    vel = {name: (zero, zero) for name in linkage.joints}
    for i, name in enumerate(m0.joints):
        vel[name] = (dd[:, :, i, 0], dd[:, :, i, 1])
    kinetic = np.zeros(q.shape[0])
    strain = np.zeros(q.shape[0])
    fields = {}
    for nm in linkage.dyad_links:
        lk = data[nm]
        kl = k["links"][nm]
        L, c, s, w = lk["L"], lk["c"][inner], lk["s"][inner], kl["w"][inner]
        vsx, vsy = (v[inner] for v in k["joints"][lk["start"]]["v"])
        (dsx, dsy), (dex, dey) = vel[lk["start"]], vel[lk["end"]]
        ax_, ay_ = vsx + dsx, vsy + dsy  # the chord's start
        bx_, by_ = -L * w * s + dex - dsx, L * w * c + dey - dsy  # its rate along x_hat
        if nm in flex:
            j = flex.index(nm)
            qb, qdb = q[:, j * mb : (j + 1) * mb, 0], qd[:, j * mb : (j + 1) * mb, 0]
            off = len(flex) * mb + j * ma
            qa, qda = q[:, off : off + ma, 0], qd[:, off : off + ma, 0]
            wf, wd = qb @ psi.T, qdb @ psi.T  # (n_t, g)
            qdda = qdd[:, off : off + ma, 0]
            fields[nm] = dict(w=wf, wd=wd, u=qa @ axr.T, ud=qda @ axr.T, udd=qdda @ axr.T)
            s_x = np.einsum("ta,gab,tb->tg", qb, smat, qb)
            s_xd = 2 * np.einsum("ta,gab,tb->tg", qb, smat, qdb)
            s_1, s_1d = np.einsum("ta,ab,tb->t", qb, sfull, qb), 2 * np.einsum("ta,ab,tb->t", qb, sfull, qdb)
            u = qa @ axr.T + (xs * s_1[:, None] - s_x) / (2 * L[0])
            ud = qda @ axr.T + (xs * s_1d[:, None] - s_xd) / (2 * L[0])
            om_b, om_a = m0.omegas_b[j][:, 0], m0.omegas_a[j][:, 0]
            strain += 0.5 * lk["rho_a"][0] * L[0] * ((om_b**2 * qb**2).sum(1) + (om_a**2 * qa**2).sum(1))
        else:
            wf = wd = u = ud = np.zeros((q.shape[0], xs.size))
        ce, se, we = c[:, :1], s[:, :1], w[:, :1]
        ee = ud - we * wf  # along e
        en = wd + we * u  # along n
        vx = ax_[:, :1] + xs * bx_[:, :1] + ee * ce - en * se
        vy = ay_[:, :1] + xs * by_[:, :1] + ee * se + en * ce
        kinetic += 0.5 * lk["rho_a"][0] * L[0] * ((vx**2 + vy**2) @ ws)
    # the driving power: the model's pin forces with the converged state's accelerations
    moments, resultants = {}, {}
    extra = [{key: v[inner] for key, v in chord_acceleration(lp, ddd_all).items()} for lp in m0.loop]
    bb = m0.bb
    for i, nm in enumerate(linkage.dyad_links):
        lk = data[nm]
        a = {key: lk["rigid"][key][inner] + extra[i][key] for key in lk["rigid"]}
        mass = lk["rho_a"] * lk["L"]
        moments[nm] = end_normal_force(mass, a["t0"], a["t1"])
        ae, an = a["a0"] + 0.5 * a["a1"], a["t0"] + 0.5 * a["t1"]
        cc, ss = lk["c"][inner], lk["s"][inner]
        resultants[nm] = (mass * (ae * cc - an * ss), mass * (ae * ss + an * cc))
        if nm in flex:
            j = flex.index(nm)
            qb = qdd[:, j * mb : (j + 1) * mb]
            moments[nm] = moments[nm] + mass * combine(bb.load[1], qb)
            fn = mass * combine(bb.load[0], qb)
            resultants[nm] = (resultants[nm][0] - fn * ss, resultants[nm][1] + fn * cc)
            if frame_terms:
                # eps = u e + w n accelerates by (u'' - om^2 u - 2 om w' - al w) e
                #                                 + (w'' - om^2 w + 2 om u' + al u) n
                f = fields[nm]
                om, al = k["links"][nm]["w"][inner][:, :1], k["links"][nm]["al"][inner][:, :1]
                a_n = -(om**2) * f["w"] + 2 * om * f["ud"] + al * f["u"]
                a_e = f["udd"] - om**2 * f["u"] - 2 * om * f["wd"] - al * f["w"]
                fn2, fe2 = mass * (a_n @ ws)[:, None], mass * (a_e @ ws)[:, None]
                moments[nm] = moments[nm] + mass * (a_n @ (ws * xs))[:, None]
                rx_, ry_ = resultants[nm]
                resultants[nm] = (rx_ - fn2 * ss + fe2 * cc, ry_ + fn2 * cc + fe2 * ss)
    kin_inner = {"links": {nm: {key: (v[inner] if np.ndim(v) == 2 else v) for key, v in kl.items()}
                           for nm, kl in k["links"].items()}, "sliders": {}}
    _, forces = pin_forces(linkage, kin_inner, moments, resultants, {})
    first = linkage.dyads[0]  # the dyad on the crank pin; its first link is the coupler
    fx, fy = forces[first.joint]
    rx, ry = resultants[first.first_link]
    vbx, vby = (v[inner] for v in k["joints"][linkage.crank.joint]["v"])
    power = ((rx - fx) * vbx + (ry - fy) * vby)[:, 0]
    h = grid.h
    n = (q.shape[0] - 1) // 2 * 2
    work = h / 3 * (power[0] + 4 * power[1:n:2].sum() + 2 * power[2:n - 1:2].sum() + power[n])
    energy = kinetic + strain
    imbalance = work - (energy[n] - energy[0])
    return imbalance / np.ptp(kinetic), imbalance / np.ptp(strain), np.ptp(kinetic), np.ptp(strain)


def main():
    cases = [("FB3 (four-bar)", FOUR_BAR_LINKAGE, np.load(DATA / "exudyn_FB3.npz")["design"]),
             ("SB1 (six-bar)", SIX_BAR, np.load(DATA / "exudyn_SB1.npz")["design"]),
             ("SB2 (six-bar)", SIX_BAR, np.load(DATA / "exudyn_SB2.npz")["design"])]
    print("| design | E | pin forces | max_step (ms) | imbalance / range of T | imbalance / range of U | "
          "range of T (J) | range of U (J) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, linkage, x in cases:
        for factor, label, frame, steps in ((1e6, "x 1e6 (rigid)", False, (2.5e-4,)),
                                            (1.0, "71 GPa", False, (2.5e-4, 6.25e-5)),
                                            (1.0, "71 GPa", True, (2.5e-4,))):
            for ms in steps:
                r_t, r_u, span_t, span_u = balance(linkage, x, ms, factor, frame)
                forces = "the model's + frame inertia" if frame else "the model's"
                print(f"| {name} | {label} | {forces} | {ms * 1e3:g} | {r_t:.2e} | {r_u:.2e} | {span_t:.3e} | "
                      f"{span_u:.3e} |")


if __name__ == "__main__":
    main()
