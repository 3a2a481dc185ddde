"""Whole-mechanism energy balance of the coupled model: work of the driving torque against the
change of kinetic + strain energy (docs/validation.md, section 6).

Run from the repository root:  python docs/scripts/mechanism_energy.py [--reported]

First the balance of the model's reported ``crank_torque`` (``--reported`` prints only that
table: per design and step, the rigid limit, FB3 at stiffer moduli; U there includes the chords'
mean axial strain energy E A delta^2 / (2 L)); then the experiment below that found the terms it
takes.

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
own arithmetic) and the flexible designs, at two steps, and with terms the model's pin forces
leave out added to them: the inertia of the elastic field's frame terms (``frame_terms``), the
moment of the links' axial inertia about the bent shape, ``-int w a_e dm`` (``LEVER``), both in
the model's own fixed point and its links' equations too (``consistent``, ``_consistent_frame``),
and the inertia of the bent link's second-order axial shift (``FORESHORTENING``). Last, a table
of the coupled model against Exudyn (8 elements, 1 ms, undeformed, zeta = 0) with and without
the first two in its fixed point (``exudyn_table``).
"""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path
from unittest import mock

import numpy as np

from flexmech_problems.mechanics import _loop_iteration, beam
from flexmech_problems.mechanics._checks import check_time_grid
from flexmech_problems.mechanics._coupled import chord_acceleration
from flexmech_problems.mechanics._grid import internal_grid
from flexmech_problems.mechanics._link import combine, end_normal_force
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, SIX_BAR
from flexmech_problems.mechanics.linkage import _coupled_model
from flexmech_problems.mechanics.linkage._coupled_model import simulate_chunk_coupled
from flexmech_problems.mechanics.linkage._crank_torque import crank_torque
from flexmech_problems.mechanics.linkage._dynamics import pin_forces
from flexmech_problems.mechanics.linkage._kinematics import resolve
from flexmech_problems.mechanics.responses import default_time_grid

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))  # coupled_six_bar_validation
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


def _frame_fields(m, state, quad):
    """Per flexible link the elastic field at the Gauss points of the state ``q, qd, qdd`` (n_t, m, 1)
    and the link's rate of rotation, for the frame terms."""
    xs, ws, psi, dpsi, axr, smat, sfull = quad
    q, qd, qdd = state
    mb, ma, flex = m.mb, m.ma, m.flex
    out = {}
    for j, nm in enumerate(flex):
        off = len(flex) * mb + j * ma
        qb, qdb, qddb = (v[:, j * mb : (j + 1) * mb, 0] for v in (q, qd, qdd))
        out[nm] = _with_foreshortening(dict(w=qb @ psi.T, wd=qdb @ psi.T, u=q[:, off : off + ma, 0] @ axr.T,
                                            ud=qd[:, off : off + ma, 0] @ axr.T,
                                            udd=qdd[:, off : off + ma, 0] @ axr.T),
                                       qb, qdb, qddb, quad, float(m.data[nm]["L"][0]))
    return out


#: the experiment's third option: the moment of the links' axial inertia about the bent link's
#: lateral offset w (the lever arm x e + w n of the moment balance about the start pin)
LEVER = [False]


def _lever(f, lk, inner, xs, ws):
    """int (w / L) a_e dx_hat with a_e the rigid-body axial acceleration plus the elastic one."""
    a_e = (lk["rigid"]["a0"][inner][:, :1] + lk["rigid"]["a1"][inner][:, :1] * xs + f["udd"])
    return ((f["w"] / lk["L"][0]) * a_e) @ ws


#: the experiment's second option: the bent link's second-order axial shift relative to its chord
#: (u2, in the kinetic energy) also in the frame inertia of the pin forces
FORESHORTENING = [False]


def _with_foreshortening(f, qb, qdb, qddb, quad, length):
    if not FORESHORTENING[0]:
        return f
    xs, ws, psi, dpsi, axr, smat, sfull = quad
    s_x = np.einsum("ta,gab,tb->tg", qb, smat, qb)
    s_xd = 2 * np.einsum("ta,gab,tb->tg", qb, smat, qdb)
    s_xdd = 2 * (np.einsum("ta,gab,tb->tg", qdb, smat, qdb) + np.einsum("ta,gab,tb->tg", qb, smat, qddb))
    s1 = np.einsum("ta,ab,tb->t", qb, sfull, qb)[:, None]
    s1d = 2 * np.einsum("ta,ab,tb->t", qb, sfull, qdb)[:, None]
    s1dd = 2 * (np.einsum("ta,ab,tb->t", qdb, sfull, qdb) + np.einsum("ta,ab,tb->t", qb, sfull, qddb))[:, None]
    f = dict(f)
    f["u"] = f["u"] + (xs * s1 - s_x) / (2 * length)
    f["ud"] = f["ud"] + (xs * s1d - s_xd) / (2 * length)
    f["udd"] = f["udd"] + (xs * s1dd - s_xdd) / (2 * length)
    return f


def _consistent_frame(build, quad):
    """A loop model whose links' equations and pin forces both take the elastic field's frame
    inertia that the model leaves out (an experiment, not the model): the Coriolis and tangential
    accelerations along each link (-2 om w' - al w) and its axial centripetal term (-om^2 u) load
    its axial modes, 2 om u' + al u its bending modes (the bending centripetal term is the model's
    rotating_frame), and the whole frame inertia enters the pin forces (as ``frame_terms``); both
    from the previous pass's state, so they converge with the fixed point."""
    xs, ws, psi, dpsi, axr, smat, sfull = quad

    def patched(linkage, geo, grid, *args):
        m = build(linkage, geo, grid, *args)
        plain_solve = m.solve
        prev = {}
        inner = slice(1, -1)

        def solve(load, ps, unstable):
            load = load.copy()
            if prev:
                fields = _frame_fields(m, (prev["q"], prev["qd"], prev["qdd"]), quad)
                for j, nm in enumerate(m.flex):
                    f = fields[nm]
                    om, al = m.k["links"][nm]["w"][inner][:, :1], m.k["links"][nm]["al"][inner][:, :1]
                    a_n = 2 * om * f["ud"] + al * f["u"]
                    a_e = -(om**2) * f["u"] - 2 * om * f["wd"] - al * f["w"]
                    off = len(m.flex) * m.mb + j * m.ma
                    load[inner, j * m.mb : (j + 1) * m.mb, 0] -= (a_n * ws) @ psi
                    load[inner, off : off + m.ma, 0] -= (a_e * ws) @ axr
            out = plain_solve(load, ps, unstable)
            prev.update(q=out[0], qd=out[1], qdd=out[2])
            return out

        def frame_pin(lk_, kin, moments, resultants, sliders):
            if prev:
                fields = _frame_fields(m, (prev["q"], prev["qd"], prev["qdd"]), quad)
                moments, resultants = dict(moments), dict(resultants)
                for nm in m.flex:
                    f, lk = fields[nm], m.data[nm]
                    om, al = m.k["links"][nm]["w"][inner][:, :1], m.k["links"][nm]["al"][inner][:, :1]
                    a_n = -(om**2) * f["w"] + 2 * om * f["ud"] + al * f["u"]
                    a_e = f["udd"] - om**2 * f["u"] - 2 * om * f["wd"] - al * f["w"]
                    mass = lk["rho_a"] * lk["L"]
                    pad = lambda v: np.concatenate([v[:1], v, v[-1:]], axis=0)  # noqa: E731 (all nodes)
                    fn2, fe2 = pad(mass * (a_n @ ws)[:, None]), pad(mass * (a_e @ ws)[:, None])
                    ss, cc = lk["s"], lk["c"]
                    moments[nm] = moments[nm] + pad(mass * (a_n @ (ws * xs))[:, None])
                    if LEVER[0]:
                        moments[nm] = moments[nm] - pad(mass * _lever(f, lk, inner, xs, ws)[:, None])
                    rx_, ry_ = resultants[nm]
                    resultants[nm] = (rx_ - fn2 * ss + fe2 * cc, ry_ + fn2 * cc + fe2 * ss)
            return pin_forces(lk_, kin, moments, resultants, sliders)

        m.solve = solve
        m._frame_pin = frame_pin
        _ACTIVE.append(m)
        return m
    return patched


_ACTIVE = []


def _pin_forces_of_active(*args):
    # the loop model's first assembly (inside its build, no state yet) takes the plain pin forces
    return _ACTIVE[-1]._frame_pin(*args) if _ACTIVE else pin_forces(*args)


def balance(linkage, x, max_step, e_factor=1.0, frame_terms=False, consistent=False, reported=None):
    """(imbalance / range of T, imbalance / range of the elastic energy, range of T (J), range of
    the elastic energy (J)) of one design. ``frame_terms`` adds to the pin forces the inertia of
    own), which the model leaves out of them (and, but for the centripetal term, of its links).
    ``reported`` (True / False) takes the driving power from the model's ``crank_torque``
    (``linkage._crank_torque``; False: its ``consistent=False`` variant, the fixed point's own
    joint forces) instead of the pin forces assembled here, and adds to U the strain energy of
    the chords' mean axial strain, ``E A delta^2 / (2 L)`` (the rows before it left it out)."""
    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, max_step)
    geo = resolve(linkage, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9 * e_factor, "h": 1.5, "a": 24.0})
    diag = {}
    with contextlib.ExitStack() as stack:
        stack.enter_context(mock.patch.object(_loop_iteration, "PASS_TOLERANCE", 1e-10))  # to rounding
        if consistent:
            frame_terms = True
            stack.enter_context(mock.patch.object(_coupled_model, "_loop_model",
                                                  _consistent_frame(_coupled_model._loop_model, _quadrature(N_EL))))
            stack.enter_context(mock.patch.object(_coupled_model, "pin_forces", _pin_forces_of_active))
        simulate_chunk_coupled(linkage, geo, grid, 26.18, 0.0, N_EL, "elastic", "quasi-static", True, True, diag)
        _ACTIVE.clear()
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
            fields[nm] = _with_foreshortening(dict(w=wf, wd=wd, u=qa @ axr.T, ud=qda @ axr.T, udd=qdda @ axr.T),
                                              qb, qdb, qdd[:, j * mb : (j + 1) * mb, 0],
                                              (xs, ws, psi, dpsi, axr, smat, sfull), float(L[0]))
            s_x = np.einsum("ta,gab,tb->tg", qb, smat, qb)
            s_xd = 2 * np.einsum("ta,gab,tb->tg", qb, smat, qdb)
            s_1, s_1d = np.einsum("ta,ab,tb->t", qb, sfull, qb), 2 * np.einsum("ta,ab,tb->t", qb, sfull, qdb)
            u = qa @ axr.T + (xs * s_1[:, None] - s_x) / (2 * L[0])
            ud = qda @ axr.T + (xs * s_1d[:, None] - s_xd) / (2 * L[0])
            om_b, om_a = m0.omegas_b[j][:, 0], m0.omegas_a[j][:, 0]
            strain += 0.5 * lk["rho_a"][0] * L[0] * ((om_b**2 * qb**2).sum(1) + (om_a**2 * qa**2).sum(1))
            if reported is not None:  # the mean axial strain's energy, EA delta^2 / (2 L)
                delta = m0.elongation(axial[j], nm)[inner][:, 0]
                strain += 0.5 * lk["E"][0] * lk["area"][0] / L[0] * delta**2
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
                if LEVER[0]:
                    moments[nm] = moments[nm] - mass * _lever(f, lk, inner, xs, ws)[:, None]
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
    if reported is not None:
        power = 26.18 * crank_torque(linkage, m0, q, qd, qdd, axial, consistent=reported)[:, 0]
    h = grid.h
    n = (q.shape[0] - 1) // 2 * 2
    work = h / 3 * (power[0] + 4 * power[1:n:2].sum() + 2 * power[2:n - 1:2].sum() + power[n])
    energy = kinetic + strain
    imbalance = work - (energy[n] - energy[0])
    return imbalance / np.ptp(kinetic), imbalance / np.ptp(strain), np.ptp(kinetic), np.ptp(strain)


def reported_table():
    """The balance of the model's reported ``crank_torque`` (docs/validation.md, section 6): per
    design and step, its rigid limit, and FB3 and FB4 at stiffer moduli (the remainder's order)."""
    cases = [(did, FOUR_BAR_LINKAGE if did.startswith("FB") else SIX_BAR, np.load(DATA / f"exudyn_{did}.npz")["design"])
             for did in ("FB1", "FB2", "FB3", "FB4", "SB1", "SB2")]
    print("| design | E | torque | max_step (ms) | imbalance / range of T | imbalance / range of U |")
    print("|---|---|---|---|---|---|")
    for did, linkage, x in cases:
        rows = [(1.0, "71 GPa", "fixed point's own", False, 2.5e-4)]
        rows += [(1.0, "71 GPa", "crank_torque", True, ms) for ms in (1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)]
        rows += [(1e6, "x 1e6 (rigid)", "crank_torque", True, 2.5e-4)]
        if did in ("FB3", "FB4"):
            rows += [(f, f"x {f:g}", "crank_torque", True, 2.5e-4) for f in (2.0, 4.0, 16.0)]
        for factor, label, name, rep, ms in rows:
            r_t, r_u, _, _ = balance(linkage, x, ms, factor, reported=rep)
            print(f"| {did} | {label} | {name} | {ms * 1e3:g} | {r_t:.2e} | {r_u:.2e} |", flush=True)
    print()


def main():
    if "--reported" in sys.argv:
        reported_table()
        return
    reported_table()
    cases = [("FB3 (four-bar)", FOUR_BAR_LINKAGE, np.load(DATA / "exudyn_FB3.npz")["design"]),
             ("SB1 (six-bar)", SIX_BAR, np.load(DATA / "exudyn_SB1.npz")["design"]),
             ("SB2 (six-bar)", SIX_BAR, np.load(DATA / "exudyn_SB2.npz")["design"])]
    print("| design | E | pin forces | max_step (ms) | imbalance / range of T | imbalance / range of U | "
          "range of T (J) | range of U (J) |")
    print("|---|---|---|---|---|---|---|---|")
    rows = ((1e6, "x 1e6 (rigid)", "the model's", {}, (2.5e-4,)),
            (1.0, "71 GPa", "the model's", {}, (2.5e-4, 6.25e-5)),
            (1.0, "71 GPa", "the model's + frame inertia", dict(frame_terms=True), (2.5e-4,)),
            (1e6, "x 1e6 (rigid)", "+ frame inertia + lever", dict(frame_terms=True, lever=True), (2.5e-4,)),
            (1.0, "71 GPa", "+ frame inertia + lever", dict(frame_terms=True, lever=True), (2.5e-4, 6.25e-5)),
            (1.0, "71 GPa", "+ frame inertia + lever, in the fixed point and the links",
             dict(consistent=True, lever=True), (2.5e-4,)),
            (1.0, "71 GPa", "+ frame inertia + lever + foreshortening",
             dict(frame_terms=True, lever=True, foreshortening=True), (2.5e-4,)))
    for name, linkage, x in cases:
        for factor, label, forces, options, steps in rows:
            for ms in steps:
                kw = dict(options)
                LEVER[0], FORESHORTENING[0] = kw.pop("lever", False), kw.pop("foreshortening", False)
                r_t, r_u, span_t, span_u = balance(linkage, x, ms, factor, **kw)
                print(f"| {name} | {label} | {forces} | {ms * 1e3:g} | {r_t:.2e} | {r_u:.2e} | {span_t:.3e} | "
                      f"{span_u:.3e} |")
    LEVER[0] = FORESHORTENING[0] = False
    print()
    exudyn_table()


def exudyn_table():
    """The two pin-force terms (and the links' frame terms) in the model's fixed point against
    Exudyn: 8 elements, 1 ms, undeformed start, zeta = 0 (the references of docs/validation.md)."""
    from coupled_six_bar_validation import LINKS, UNDEFORMED, nrmse

    from flexmech_problems.mechanics.linkage import simulate_linkage

    print("| design | the model (coupler, follower[, link5, link6]) | + frame inertia + lever | passes |")
    print("|---|---|---|---|")
    for did in ("FB1", "FB2", "FB3", "FB4", "SB1", "SB2"):
        d = np.load(DATA / f"exudyn_{did}.npz")
        linkage, links = (SIX_BAR, LINKS) if did.startswith("SB") else (FOUR_BAR_LINKAGE, LINKS[:2])
        cells, passes = [], []
        for consistent in (False, True):
            with contextlib.ExitStack() as stack:
                if consistent:
                    LEVER[0] = True
                    stack.enter_context(mock.patch.object(_coupled_model, "_loop_model", _consistent_frame(
                        _coupled_model._loop_model, _quadrature(8))))
                    stack.enter_context(mock.patch.object(_coupled_model, "pin_forces", _pin_forces_of_active))
                r = simulate_linkage(linkage, d["design"], n_elements=8, max_step=1e-3, coupling="coupled",
                                     **UNDEFORMED)
                _ACTIVE.clear()
                LEVER[0] = False
            cells.append(", ".join(f"{nrmse(r[f'{nm}_midpoint_deflection'], d[f'{nm}_midpoint_deflection']):.2e}"
                                   for nm in links))
            passes.append(str(r["coupling_passes"]))
        print(f"| {did} | {cells[0]} | {cells[1]} | {' / '.join(passes)} |")


if __name__ == "__main__":
    main()
