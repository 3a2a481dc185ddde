"""FB4's remainder named: the geometric stiffness's axial force lacks the bending field's own
axial inertia (docs/validation.md, section 6, "FB4's remainder named"). Experiments on the
model's own runs, not the model.

Run from the repository root:  python docs/scripts/fb4_geometric_axial.py   (about 1 min of CPU)

The model's bending equations carry the geometric stiffness of the fixed point's axial force
``N = n0 + n1 x_hat + n2 x_hat^2``, which holds the rigid link's and the chords' axial inertia
but not that of the elastic field, ``a_e = u'' - 2 omega w' - alpha w - omega^2 u`` (``u`` the
axial modes plus the bent link's shift ``u2``), which the exact pointwise torque
(``crank_torque_remainder.exact_torque``) does hold. The missing tension
``dN(x_hat) = -rho A L int_x_hat^1 a_e`` does the work ``int dN d/dt(s(x_hat)) dx_hat``
(``s(x_hat) = int_0^x_hat (dw/dx_hat)^2 / (2 L)``, the shortening up to ``x_hat``; by parts
``-rho A L int a_e s'``) that the bending equations miss: a power of non-zero cycle mean.

It prints

* in the damped periodic state (zeta = 0.1, revolutions 3-8, 0.25 ms) the work per revolution
  of each product of the joints' elastic motion with the fields: the links' end tension on the
  joint's elongation rate the model uses (the rigid-body rates plus the compliance's, smoothed)
  against the true one, the compliance filter's phase lag and the rate the joint leaves out;
* there, the leak of the reported and the exact torque and the work of ``dN`` on the shortening
  rate, the end force's part (the reported torque's end force less the fixed point's) and each
  term of ``a_e``;
* the exact torque's leak against the field part of dN's work at E x 1 and x 2;
* the whole-mechanism balance of all six designs (undamped, 2 revolutions, 0.25 ms, as the
  tests) and FB4's periodic leak with ``dN``'s geometric stiffness added to the fixed point as a
  modal load from the previous pass's state (``consistent_axial``): the experiment that shows
  it is the term; FB4's again at 0.125 ms.

Its figures (docs/validation.md) are of the model before issue #18's fix (the field's own axial
inertia in the geometric stiffness, the exact crank_torque), commit 5740e4f; the switch
``_loop_iteration.FIELD_AXIAL_INERTIA`` is turned off below to run that model.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs" / "scripts"))

import crank_torque_remainder as remainder  # noqa: E402
from flexmech_problems.mechanics import _loop_iteration  # noqa: E402
from flexmech_problems.mechanics._checks import check_time_grid  # noqa: E402
from flexmech_problems.mechanics._coupled import compliance_rates, compliance_time_scale  # noqa: E402
from flexmech_problems.mechanics._grid import internal_grid  # noqa: E402
from flexmech_problems.mechanics._link import extrapolated_to_all_nodes  # noqa: E402
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, SIX_BAR, _coupled_model  # noqa: E402
from flexmech_problems.mechanics.linkage import _crank_torque  # noqa: E402
from flexmech_problems.mechanics.linkage._kinematics import resolve  # noqa: E402
from tests.mechanics.linkage import test_crank_torque_energy as te  # noqa: E402

# the model before issue #18's fix, whose figures these are (the docstring)
_loop_iteration.FIELD_AXIAL_INERTIA = False

INNER = slice(1, -1)
ORIGINAL = _coupled_model._loop_model
CONSISTENT = [False]  # consistent_axial's switch


def field_axial(linkage, m, q, qd, qdd, j):
    """The link's field axial acceleration ``a_e`` split by term, and ``s'`` (the shortening up
    to each Gauss point's rate, m/s), at the Gauss points (n_t, g); with the quadrature."""
    nm = linkage.flexible_links[j]
    xs, ws, psi, axr, smat, sfull = te._quadrature(te.N_EL)
    length, mb, ma = m.data[nm]["L"][0], m.mb, m.ma
    om, al = m.k["links"][nm]["w"][INNER, :1], m.k["links"][nm]["al"][INNER, :1]
    qb, qdb, qddb = (v[:, j * mb:(j + 1) * mb, 0] for v in (q, qd, qdd))
    off = len(linkage.flexible_links) * mb + j * ma
    qa, qdda = q[:, off:off + ma, 0], qdd[:, off:off + ma, 0]
    w, wd = qb @ psi.T, qdb @ psi.T

    def sx(a, b):
        return np.einsum("ta,gab,tb->tg", a, smat, b)

    def s1(a, b):
        return np.einsum("ta,ab,tb->t", a, sfull, b)[:, None]

    u2 = (xs * s1(qb, qb) - sx(qb, qb)) / (2 * length)
    u2dd = (xs * (s1(qdb, qdb) + s1(qb, qddb)) - sx(qdb, qdb) - sx(qb, qddb)) / length
    um, umdd = qa @ axr.T, qdda @ axr.T
    terms = {"axial modes u''": umdd, "u2''": u2dd, "-2 omega w'": -2 * om * wd, "-alpha w": -al * w,
             "-omega^2 u (modes)": -(om**2) * um, "-omega^2 u2": -(om**2) * u2}
    return terms, sx(qb, qdb) / length, (ws, smat, qb)


def delta_stiffness_q(linkage, m, q, qd, qdd, j):
    """``dK q`` (m/s^2, (n_t, mb)): the bending modes' geometric stiffness of ``dN`` on the state,
    ``int dN psi' psi' q / (rho A L^2)`` = ``-rho A L int a_e S(x_hat) q / (rho A L^2)``."""
    terms, _, (ws, smat, qb) = field_axial(linkage, m, q, qd, qdd, j)
    lk = m.data[linkage.flexible_links[j]]
    ae = sum(terms.values())
    return -np.einsum("g,tg,gab,tb->ta", ws, ae, smat, qb) / lk["L"][0]


def consistent_axial(*args):
    """``_coupled_model._loop_model`` whose propagation adds ``-dK q`` of the previous pass's
    state to the bending modes' loads (when ``CONSISTENT[0]``): the fixed point converges to the
    model with ``dN`` in its geometric stiffness."""
    m = ORIGINAL(*args)
    linkage, plain, prev = args[0], m.solve, {}

    def solve(load, p_links, unstable):
        if CONSISTENT[0] and prev:
            load = load.copy()
            for j in range(len(linkage.flexible_links)):
                dk = delta_stiffness_q(linkage, m, prev["q"], prev["qd"], prev["qdd"], j)
                load[:, j * m.mb:(j + 1) * m.mb, 0] -= extrapolated_to_all_nodes(dk)
        out = plain(load, p_links, unstable)
        prev.update(q=out[0], qd=out[1], qdd=out[2])
        return out

    m.solve = solve
    return m


def run(linkage, x, zeta, revs, e_factor=1.0, step=2.5e-4):
    t, dt, n_pre = check_time_grid(np.linspace(0.0, 0.24 * revs, 60 * revs + 1))
    grid = internal_grid(dt, n_pre, t.size, step)
    geo = resolve(linkage, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9 * e_factor, "h": 1.5, "a": 24.0})
    diag = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_loop_iteration, "PASS_TOLERANCE", 1e-10)
        mp.setattr(_coupled_model, "_loop_model", consistent_axial)
        _coupled_model.simulate_chunk_coupled(linkage, geo, grid, te.OMEGA, zeta, te.N_EL, "elastic",
                                              "quasi-static", True, True, diag)
    return grid, diag


class Periodic:
    """Work per revolution (J) over revolutions 3 .. revs of a damped run, and its leak."""

    def __init__(self, linkage, did, zeta=0.1, revs=8, e_factor=1.0):
        self.linkage, self.revs = linkage, revs
        self.grid, self.diag = run(linkage, np.load(te.DATA / f"exudyn_{did}.npz")["design"], zeta, revs, e_factor)
        h, m, qd = self.grid.h, self.diag["model"], self.diag["qd"]
        period = 2 * np.pi / te.OMEGA / h
        self.first, self.last = int(round(2 * period)), int(round(revs * period))
        modes = np.concatenate(m.omegas_b + m.omegas_a, axis=0)[:, 0]
        mass = np.concatenate([np.full(size, m.data[nm]["rho_a"][0] * m.data[nm]["L"][0])
                               for size in (m.mb, m.ma) for nm in linkage.flexible_links])
        lost = self.per_revolution((2 * zeta * modes * mass * qd[:, :, 0] ** 2).sum(axis=1))
        kinetic, strain = te.field_energy(linkage, self.diag)
        total = kinetic + strain
        self.offset = lost + (total[self.last] - total[self.first]) / (revs - 2)

    def per_revolution(self, power):
        work = np.concatenate([[0.0], np.cumsum(0.5 * self.grid.h * (power[1:] + power[:-1]))])
        return (work[self.last] - work[self.first]) / (self.revs - 2)

    def leak(self, torque):
        return self.per_revolution(te.OMEGA * torque) - self.offset

    def torques(self):
        d = self.diag
        reported = _crank_torque.crank_torque(self.linkage, d["model"], d["q"], d["qd"], d["qdd"], d["axial"])[:, 0]
        return reported, remainder.exact_torque(self.linkage, d)


def joints_table(p):
    """The joints' elongation rates: the links' end tension E A delta / L on the rate the joint
    uses (rigid-body rates plus the smoothed compliance's) less the true rate of delta."""
    m, h, diag = p.diag["model"], p.grid.h, p.diag
    zero = np.zeros_like(m.k["links"][FOUR_BAR_LINKAGE.dyad_links[0]]["c"])
    no_extra = [{key: zero for key in ("t0", "t1", "a0", "a1")} for _ in FOUR_BAR_LINKAGE.dyad_links]
    _, with_inertia = m.assemble(no_extra, diag["qdd"])
    scale = compliance_time_scale([w[0] for w in m.omegas_b])
    print("| link | N x (used - true rate) | N x (smoothed - raw compliance rate): the filter's lag | "
          "N x the rate the joint leaves out (the chords' own acceleration's) |")
    print("|---|---|---|---|")
    for j, nm in enumerate(FOUR_BAR_LINKAGE.flexible_links):
        lk = m.data[nm]
        delta = m.elongation(diag["axial"][j], nm)[:, 0]
        tension = lk["E"][0] * lk["area"][0] / lk["L"][0] * delta
        true = np.gradient(delta, h, edge_order=2)
        elastic = m.elongation(with_inertia[j], nm) - m.elongation(m.axial[j], nm)
        smoothed = compliance_rates(elastic, scale, h)[0][:, 0]
        raw = np.gradient(elastic[:, 0], h, edge_order=2)
        used = m.delta_rates[j][0][:, 0] + smoothed
        cells = [tension * (used - true), tension * (smoothed - raw), -tension * (true - used + smoothed - raw)]
        print(f"| {nm} | " + " | ".join(f"{p.per_revolution(c[INNER]):+.2e}" for c in cells) + " |")
    print()


def field_work(p):
    """The work per revolution (J) of the field's part of ``dN`` on the shortening rate, both links."""
    d, m, total = p.diag, p.diag["model"], 0.0
    for j, nm in enumerate(p.linkage.flexible_links):
        terms, s_rate, (ws, _, _) = field_axial(p.linkage, m, d["q"], d["qd"], d["qdd"], j)
        mass = m.data[nm]["rho_a"][0] * m.data[nm]["L"][0]
        total += p.per_revolution(-mass * ((sum(terms.values()) * s_rate) @ ws))
    return total


def scaling_table():
    """The identity at E x 1 and x 2 (both links): the exact torque's leak against dN's field work."""
    print("| E (both links) | leak, reported torque (J/rev) | leak, exact torque | dN's field work | exact + field work |")
    print("|---|---|---|---|---|")
    for f in (1.0, 2.0):
        p = Periodic(FOUR_BAR_LINKAGE, "FB4", e_factor=f)
        reported, exact = p.torques()
        work = field_work(p)
        print(f"| x {f:g} | {p.leak(reported):+.3e} | {p.leak(exact):+.3e} | {work:+.3e} | {p.leak(exact) + work:+.1e} |")
    print()


def axial_table(p):
    """The work per revolution of ``dN`` on the shortening rate, by term of ``a_e``, and of the
    end force's difference (the reported torque's pin forces less the fixed point's)."""
    d, m = p.diag, p.diag["model"]
    ends = {}
    plain = _crank_torque.pin_forces
    for tag, consistent in (("reported", True), ("fixed point", False)):
        def capture(*args, _tag=tag, **kw):
            out = plain(*args, **kw)
            ends[_tag] = out[0]
            return out
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(_crank_torque, "pin_forces", capture)
            _crank_torque.crank_torque(p.linkage, m, d["q"], d["qd"], d["qdd"], d["axial"], consistent=consistent)
    reported, exact = p.torques()
    print(f"FB4, zeta = 0.1, revolutions 3-{p.revs}: leak per revolution of the reported torque "
          f"{p.leak(reported):+.3e} J, of the exact pointwise torque {p.leak(exact):+.3e} J")
    print("| link | term of dN | its work on the shortening rate per revolution (J) |")
    print("|---|---|---|")
    total = 0.0
    for j, nm in enumerate(p.linkage.flexible_links):
        terms, s_rate, (ws, _, qb) = field_axial(p.linkage, m, d["q"], d["qd"], d["qdd"], j)
        lk = m.data[nm]
        mass = lk["rho_a"][0] * lk["L"][0]
        for name, term in terms.items():
            work = p.per_revolution(-mass * ((term * s_rate) @ ws))
            total += work
            print(f"| {nm} | rho A L int {name} | {work:+.2e} |")
        g0_rate = np.einsum("ta,ab,tb->t", qb, m.bb.geometric[0], d["qd"][:, j * m.mb:(j + 1) * m.mb, 0]) / lk["L"][0]
        work = p.per_revolution((ends["reported"][nm][:, 0] - ends["fixed point"][nm][:, 0]) * g0_rate)
        total += work
        print(f"| {nm} | end force (reported torque's less the fixed point's) | {work:+.2e} |")
    field = field_work(p)
    print(f"the field's part {field:+.3e} J (exact torque's leak + it {p.leak(exact) + field:+.2e} J); with the end "
          f"forces' {total:+.3e} J ({p.leak(exact) + total:+.2e} J)")
    print()


def consistent_table(step=2.5e-4, designs=None):
    print(f"max_step {step * 1e3:g} ms")
    print("| design | dN in the geometric stiffness | reported torque / range of T | exact pointwise torque / range of T |")
    print("|---|---|---|---|")
    for did, linkage in designs or [(f"FB{i}", FOUR_BAR_LINKAGE) for i in range(1, 5)] + [("SB1", SIX_BAR), ("SB2", SIX_BAR)]:
        for on in (False, True):
            CONSISTENT[0] = on
            try:
                grid, diag = run(linkage, np.load(te.DATA / f"exudyn_{did}.npz")["design"], 0.0, 2, step=step)
            finally:
                CONSISTENT[0] = False
            kinetic, strain = te.field_energy(linkage, diag)
            reported = _crank_torque.crank_torque(linkage, diag["model"], diag["q"], diag["qd"], diag["qdd"],
                                                  diag["axial"])[:, 0]
            cells = []
            for torque in (reported, remainder.exact_torque(linkage, diag)):
                work, n = remainder.simpson(grid.h, te.OMEGA * torque)
                cells.append((work - (kinetic[n] + strain[n] - kinetic[0] - strain[0])) / np.ptp(kinetic))
            print(f"| {did} | {'yes' if on else 'no'} | {cells[0]:+.2e} | {cells[1]:+.2e} |", flush=True)
    if designs:
        return
    CONSISTENT[0] = True
    try:
        p = Periodic(FOUR_BAR_LINKAGE, "FB4")
    finally:
        CONSISTENT[0] = False
    reported, exact = p.torques()
    print(f"FB4, zeta = 0.1, dN in the geometric stiffness: leak per revolution of the reported torque "
          f"{p.leak(reported):+.3e} J, of the exact pointwise torque {p.leak(exact):+.3e} J")


def main():
    p = Periodic(FOUR_BAR_LINKAGE, "FB4")
    joints_table(p)
    axial_table(p)
    scaling_table()
    consistent_table()
    consistent_table(1.25e-4, [("FB4", FOUR_BAR_LINKAGE)])


if __name__ == "__main__":
    main()
