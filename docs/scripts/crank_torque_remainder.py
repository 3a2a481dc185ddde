"""What is left of the whole-mechanism energy balance of the reported ``crank_torque``
(docs/validation.md, section 6, "What is left"). Experiments, not the model.

Run from the repository root:  python docs/scripts/crank_torque_remainder.py

For FB3, FB4 and SB2 (2 elements, undamped, quasi-static start, 0.25 ms, the fixed point to
1e-10) it prints the imbalance (work of the torque less the change of T + U, over the range of
T; T and U as tests/mechanics/linkage/test_crank_torque_energy.py computes them) of

* the reported torque;
* the torque of the field's exact acceleration, every term taken pointwise at the Gauss points
  (``exact_torque``: what the reported torque leaves out, the axial modes' and u2's part of the
  lever, the joints' part of the lever's axial acceleration, the arm ``u e``, put back);
* the work of the frame terms the modal equations drop (``residual_powers``);
* the reported torque of runs with the joints' compliance left out or unsmoothed, and with the
  reported torque's terms in the fixed point's joint forces too (``consistent_fixed_point``).

Its figures (docs/validation.md) are of the model before issue #18's fix (the field's own axial
inertia in the geometric stiffness, the exact crank_torque), commit 5740e4f; the switch
``_loop_iteration.FIELD_AXIAL_INERTIA`` is turned off below to run that model.
"""

from __future__ import annotations

import sys
from pathlib import Path
from unittest import mock

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from flexmech_problems.mechanics import _loop_iteration  # noqa: E402
from flexmech_problems.mechanics._checks import check_time_grid  # noqa: E402
from flexmech_problems.mechanics._field_inertia import field_inertia, moved_chord  # noqa: E402
from flexmech_problems.mechanics._grid import internal_grid  # noqa: E402
from flexmech_problems.mechanics._link import at_all_nodes  # noqa: E402
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, SIX_BAR, _coupled_model  # noqa: E402
from flexmech_problems.mechanics.linkage._crank_torque import crank_torque  # noqa: E402
from flexmech_problems.mechanics.linkage._dynamics import pin_forces  # noqa: E402
from flexmech_problems.mechanics.linkage._kinematics import resolve  # noqa: E402
from flexmech_problems.mechanics.responses import default_time_grid  # noqa: E402
from tests.mechanics.linkage import test_crank_torque_energy as te  # noqa: E402

# the model before issue #18's fix, whose figures these are (the docstring)
_loop_iteration.FIELD_AXIAL_INERTIA = False

STEP = 2.5e-4


def run(linkage, x, ms=STEP):
    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, ms)
    geo = resolve(linkage, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    diag = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_loop_iteration, "PASS_TOLERANCE", 1e-10)
        _coupled_model.simulate_chunk_coupled(linkage, geo, grid, te.OMEGA, 0.0, te.N_EL, "elastic",
                                              "quasi-static", True, True, diag)
    return grid, diag


def simpson(h, v):
    n = (v.size - 1) // 2 * 2
    return h / 3 * (v[0] + 4 * v[1:n:2].sum() + 2 * v[2:n - 1:2].sum() + v[n]), n


def imbalance(grid, diag, linkage, torque):
    work, n = simpson(grid.h, te.OMEGA * torque)
    kinetic, strain = te.field_energy(linkage, diag)
    return (work - (kinetic[n] + strain[n] - kinetic[0] - strain[0])) / np.ptp(kinetic)


def reported(linkage, diag):
    return crank_torque(linkage, diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"])[:, 0]


def exact_torque(linkage, diag, drop=()):
    m0, q, qd, qdd, axial = diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"]
    k, data, mb, ma, flex = m0.k, m0.data, m0.mb, m0.ma, linkage.flexible_links
    inner = slice(1, -1)
    d_all, dd_all, ddd_all = m0.joint(q, qd, qdd, axial)
    xs, ws, psi, axr, smat, sfull = te._quadrature(te.N_EL)
    z = np.zeros(q.shape[:1] + q.shape[2:])
    disp = {n: (z, z) for n in linkage.joints}; acc = {n: (z, z) for n in linkage.joints}
    for i, name in enumerate(m0.joints):
        disp[name] = (d_all[inner, :, i, 0], d_all[inner, :, i, 1])
        acc[name] = (ddd_all[inner, :, i, 0], ddd_all[inner, :, i, 1])
    chords, moments, resultants = {}, {}, {}
    for nm in linkage.dyad_links:
        lk = data[nm]; L = lk["L"][0]
        c, s = lk["c"][inner, :1], lk["s"][inner, :1]
        om, al = k["links"][nm]["w"][inner, :1], k["links"][nm]["al"][inner, :1]
        asx, asy = (v[inner, :1] for v in k["joints"][lk["start"]]["a"])
        (dsx, dsy), (dex, dey) = disp[lk["start"]], disp[lk["end"]]
        (Asx, Asy), (Aex, Aey) = acc[lk["start"]], acc[lk["end"]]
        if nm in flex:
            j = flex.index(nm)
            qb, qdb, qddb = (v[:, j * mb:(j + 1) * mb, 0] for v in (q, qd, qdd))
            off = len(flex) * mb + j * ma
            qa, qda, qdda = (v[:, off:off + ma, 0] for v in (q, qd, qdd))
            w, wd, wdd = qb @ psi.T, qdb @ psi.T, qddb @ psi.T
            sx = lambda a, b: np.einsum("ta,gab,tb->tg", a, smat, b)
            s1 = lambda a, b: np.einsum("ta,ab,tb->t", a, sfull, b)[:, None]
            u2 = (xs * s1(qb, qb) - sx(qb, qb)) / (2 * L)
            u2d = 2 * (xs * s1(qb, qdb) - sx(qb, qdb)) / (2 * L)
            u2dd = 2 * (xs * (s1(qdb, qdb) + s1(qb, qddb)) - sx(qdb, qdb) - sx(qb, qddb)) / (2 * L)
            if "u2" in drop:
                u2 = u2d = u2dd = 0 * u2
            u, ud, udd = qa @ axr.T + u2, qda @ axr.T + u2d, qdda @ axr.T + u2dd
        else:
            w = wd = wdd = u = ud = udd = np.zeros((q.shape[0], xs.size))
        # rigid chord accel + joints' elastic accel (global) at Gauss points
        ax_ = asx + Asx + xs * (-L * al * s - L * om**2 * c + (Aex - Asx))
        ay_ = asy + Asy + xs * (L * al * c - L * om**2 * s + (Aey - Asy))
        ae = udd - 2 * om * wd - al * w - om**2 * u
        an = wdd + 2 * om * ud + al * u - om**2 * w
        ax_ = ax_ + ae * c - an * s
        ay_ = ay_ + ae * s + an * c
        mass = lk["rho_a"][0] * L
        rx, ry = mass * (ax_ @ ws), mass * (ay_ @ ws)
        ddx, ddy = dex - dsx, dey - dsy
        px = xs * (L * c + ddx) + u * c - w * s
        py = xs * (L * s + ddy) + u * s + w * c
        if "arm_u" in drop:
            px, py = xs * (L * c + ddx) - w * s, xs * (L * s + ddy) + w * c
        mom = mass * ((px * ay_ - py * ax_) @ ws)
        cx, cy = L * c + ddx, L * s + ddy
        lm = np.sqrt(cx**2 + cy**2)
        chords[nm] = {"c": cx / lm, "s": cy / lm}
        moments[nm] = mom[:, None] / lm
        resultants[nm] = (rx[:, None], ry[:, None])
    loads = {}
    pin_forces(linkage, {"links": chords, "sliders": {}}, moments, resultants, {}, loads)
    ck = linkage.crank
    fx, fy = loads[ck.joint]
    bx, by = (v[inner] for v in k["joints"][ck.joint]["p"])
    ax0, ay0 = (v[inner] for v in k["joints"][ck.pivot]["p"])
    return -((bx - ax0) * fy - (by - ay0) * fx)[:, 0]


def residual_powers(linkage, diag):
    """Power of the terms the modal equations drop, on the model's own trajectory (W, (n_t,)):
    P1 bending eqs' 2 om u' + al u (u = axial modes + u2), P2 axial modes' -2 om w' - al w - om^2 u,
    P3 the u2 virtual work of the elastic axial acceleration (u'' - 2 om w' - al w - om^2 u)."""
    m0, q, qd, qdd = diag["model"], diag["q"], diag["qd"], diag["qdd"]
    k, data, mb, ma, flex = m0.k, m0.data, m0.mb, m0.ma, linkage.flexible_links
    inner = slice(1, -1)
    xs, ws, psi, axr, smat, sfull = te._quadrature(te.N_EL)
    out = np.zeros((3, q.shape[0]))
    for j, nm in enumerate(flex):
        lk = data[nm]; L = lk["L"][0]; mass = lk["rho_a"][0] * L
        om, al = k["links"][nm]["w"][inner, :1], k["links"][nm]["al"][inner, :1]
        qb, qdb, qddb = (v[:, j * mb:(j + 1) * mb, 0] for v in (q, qd, qdd))
        off = len(flex) * mb + j * ma
        qa, qda, qdda = (v[:, off:off + ma, 0] for v in (q, qd, qdd))
        w, wd = qb @ psi.T, qdb @ psi.T
        sx = lambda a, b: np.einsum("ta,gab,tb->tg", a, smat, b)
        s1 = lambda a, b: np.einsum("ta,ab,tb->t", a, sfull, b)[:, None]
        u2 = (xs * s1(qb, qb) - sx(qb, qb)) / (2 * L)
        u2d = 2 * (xs * s1(qb, qdb) - sx(qb, qdb)) / (2 * L)
        u2dd = 2 * (xs * (s1(qdb, qdb) + s1(qb, qddb)) - sx(qdb, qdb) - sx(qb, qddb)) / (2 * L)
        um, umd, umdd = qa @ axr.T, qda @ axr.T, qdda @ axr.T
        u, ud = um + u2, umd + u2d
        out[0] += mass * ((wd * (2 * om * ud + al * u)) @ ws)
        out[1] += mass * ((umd * (-2 * om * wd - al * w - om**2 * u)) @ ws)
        out[2] += mass * ((u2d * (umdd + u2dd - 2 * om * wd - al * w - om**2 * u)) @ ws)
    return out


#: the consistent fixed point: the reported torque's terms in the fixed point's joint forces
#: (from the previous pass's state; the chords moved by its joint displacement)
ACTIVE = []
BUSY = [False]


def patched_model(*args):
    m = ORIG(*args)
    plain_solve = m.solve
    m.prev = {}

    def solve(load, ps, unstable):
        out = plain_solve(load, ps, unstable)
        m.prev.update(q=out[0], qd=out[1], qdd=out[2])
        return out
    m.solve = solve
    ACTIVE.append(m)
    return m


ORIG = _coupled_model._loop_model
plain_pin = pin_forces


def pin_cons(linkage, kin, moments, resultants, sliders, joint_loads=None):
    if BUSY[0] or not ACTIVE or not ACTIVE[-1].prev or kin is not ACTIVE[-1].k:
        return plain_pin(linkage, kin, moments, resultants, sliders, joint_loads)
    m = ACTIVE[-1]
    p = m.prev
    q, qd, qdd = p["q"], p["qd"], p["qdd"]
    if q.shape[2] != moments[linkage.dyad_links[0]].shape[1]:
        return plain_pin(linkage, kin, moments, resultants, sliders, joint_loads)
    BUSY[0] = True
    try:
        d_all, _, _ = m.joint(q, qd, qdd, m.axial)
    finally:
        BUSY[0] = False
    flex = linkage.flexible_links
    disp = {n: (0.0, 0.0) for n in linkage.joints}
    for i, name in enumerate(m.joints):
        disp[name] = (d_all[:, :, i, 0], d_all[:, :, i, 1])
    chords, moms, res = {}, dict(moments), dict(resultants)
    for nm in linkage.dyad_links:
        lk, kl = m.data[nm], m.k["links"][nm]
        c, s = lk["c"], lk["s"]
        (dsx, dsy), (dex, dey) = disp[lk["start"]], disp[lk["end"]]
        ddx, ddy = dex - dsx, dey - dsy
        rel = (ddx * c + ddy * s, -ddx * s + ddy * c)
        mass = lk["rho_a"] * lk["L"]
        if nm in flex:
            j = flex.index(nm)
            mb, ma = m.mb, m.ma
            sb, sa = slice(j * mb, (j + 1) * mb), slice(len(flex) * mb + j * ma, len(flex) * mb + (j + 1) * ma)
            pad = at_all_nodes
            dm, dfn, dfe = field_inertia(mass, lk["L"], kl["w"][1:-1], kl["al"][1:-1],
                                         {key: lk["rigid"][key][1:-1] for key in ("a0", "a1")},
                                         (q[:, sb], qd[:, sb], qdd[:, sb]), (q[:, sa], qd[:, sa], qdd[:, sa]), m.bb, m.ab)
            dm, dfn, dfe = pad(dm), pad(dfn), pad(dfe)
            moms[nm] = moms[nm] + dm
            rx, ry = res[nm]
            res[nm] = (rx + dfe * c - dfn * s, ry + dfe * s + dfn * c)
        # the moved chord's arm of the rigid-body inertia only (the joints' part is a pass behind)
        acc = lk["rigid"]
        c2, s2, moms[nm] = moved_chord(mass, lk["L"], c, s, acc, rel, moms[nm])
        chords[nm] = {"c": c2, "s": s2}
    return plain_pin(linkage, {"links": chords, "sliders": {}}, moms, res, sliders, joint_loads)


def main():
    print("| design | reported | exact acceleration, pointwise | dropped frame terms' work | "
          "no compliance | unsmoothed compliance | terms in the fixed point too |")
    print("|---|---|---|---|---|---|---|")
    for did, lk in (("FB3", FOUR_BAR_LINKAGE), ("FB4", FOUR_BAR_LINKAGE), ("SB2", SIX_BAR)):
        x = np.load(te.DATA / f"exudyn_{did}.npz")["design"]
        grid, diag = run(lk, x)
        cells = [imbalance(grid, diag, lk, reported(lk, diag)), imbalance(grid, diag, lk, exact_torque(lk, diag))]
        kinetic, _ = te.field_energy(lk, diag)
        cells.append(sum(simpson(grid.h, p)[0] for p in residual_powers(lk, diag)) / np.ptp(kinetic))
        variants = (mock.patch.object(_coupled_model, "compliance_rates", lambda e, ts, h: (0 * e, 0 * e)),
                    mock.patch.object(_coupled_model, "compliance_time_scale", lambda f: 0 * f[0] + 1e-30))
        for ctx in variants:
            with ctx:
                grid2, diag2 = run(lk, x)
                cells.append(imbalance(grid2, diag2, lk, reported(lk, diag2)))
        ACTIVE.clear()
        with mock.patch.object(_coupled_model, "_loop_model", patched_model), \
                mock.patch.object(_coupled_model, "pin_forces", pin_cons):
            grid2, diag2 = run(lk, x)
        ACTIVE.clear()
        cells.append(imbalance(grid2, diag2, lk, reported(lk, diag2)))
        print(f"| {did} | " + " | ".join(f"{c:.2e}" for c in cells) + " |", flush=True)


if __name__ == "__main__":
    main()
