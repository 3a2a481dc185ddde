"""The whole-mechanism energy balance of the undamped coupled model (issue #18): the work of the
reported ``crank_torque`` against the change of the kinetic energy of the model's whole
kinematic field plus its strain energy (docs/validation.md, section 6, "Whole-mechanism
balance").

The reference is independent of the torque's assembly: the kinetic energy is integrated by
Gauss quadrature (8 points per element) from the field's velocity written out point by point
(rigid-body motion, the joints' elastic motion carrying each chord, the axial modes, the bent
link's second-order axial shift relative to its chord, the bending field and the frame's
rotation of the elastic field), where the torque takes modal integrals of the accelerations.

The model holds the geometric stiffness of the bending field's own axial inertia
(``mechanics._field_axial``) and reports the exact pointwise torque (``mechanics._field_lever``);
without the former the balance of that torque misses by 7-9e-6 of T's range (FB3, FB4), which
a test below checks (docs/validation.md, section 6, "FB4's remainder named").
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.mechanics import _loop_iteration, beam
from flexmech_problems.mechanics._checks import check_time_grid
from flexmech_problems.mechanics._grid import internal_grid
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, SIX_BAR
from flexmech_problems.mechanics.linkage._coupled_model import simulate_chunk_coupled
from flexmech_problems.mechanics.linkage._crank_torque import crank_torque
from flexmech_problems.mechanics.linkage._kinematics import resolve
from flexmech_problems.mechanics.responses import default_time_grid

DATA = Path(__file__).resolve().parents[2] / "data"
OMEGA = 26.18  # rad/s, the crank speed of every run here
N_EL = 2
GX, GW = np.polynomial.legendre.leggauss(8)
GX, GW = 0.5 * (GX + 1.0), 0.5 * GW


def _quadrature(n_el):
    """Gauss points x_hat, weights, bending rows Psi (g, m), axial rows (g, ma), S(x_hat) (g, m, m)
    and S(1) (m, m) of a link of n_el elements."""
    bb, ab = beam.bending_basis(n_el), beam.axial_basis_fixed(n_el)
    lm = beam.link_matrices(n_el)
    le = 1.0 / n_el
    xs, ws, psi, ax, smat = [], [], [], [], []
    for e in range(n_el):
        _, tr = beam.element_shape_functions(GX, le)
        for g, xi in enumerate(GX):
            row = np.zeros(bb.shapes.shape[0])
            row[2 * e : 2 * e + 4] = tr[0, g]
            x_hat = (e + xi) * le
            xs.append(x_hat)
            ws.append(GW[g] * le)
            psi.append(row @ bb.shapes)
            ax.append(lm.axial_at(x_hat) @ ab.shapes)
            smat.append(bb.shapes.T @ beam._slope_square_integral(n_el, x_hat) @ bb.shapes)
    return (np.array(xs), np.array(ws), np.array(psi), np.array(ax), np.array(smat),
            bb.shapes.T @ lm.geometric[0] @ bb.shapes)


def link_fields(linkage, diag):
    """Per dyad link of design 0 of a coupled run's diagnostics, the pieces of its velocity field
    at the Gauss points (``field_energy`` sums them; docs/scripts/fb4_remainder.py splits them by
    order): the chord's start velocity ``ax_, ay_`` and its rate along x_hat ``bx_, by_``, the
    bending field ``wf, wd``, the axial modes ``u1, ud1`` and the bent link's shift ``u2, ud2``
    (m, m/s; zeros on a rigid link), and the frame ``c, s, w``, the link's data ``lk``, its
    flexible index ``j`` (None when rigid) and the quadrature ``quad``."""
    m0, q, qd, qdd, axial = diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"]
    k, data, mb, ma, flex = m0.k, m0.data, m0.mb, m0.ma, linkage.flexible_links
    inner = slice(1, -1)
    _, dd_all, _ = m0.joint(q, qd, qdd, axial)
    dd = dd_all[inner]
    quad = _quadrature(N_EL)
    xs, ws, psi, axr, smat, sfull = quad
    zero = np.zeros(q.shape[:1] + q.shape[2:])
    vel = {name: (zero, zero) for name in linkage.joints}
    for i, name in enumerate(m0.joints):
        vel[name] = (dd[:, :, i, 0], dd[:, :, i, 1])
    for nm in linkage.dyad_links:
        lk = data[nm]
        length, c, s, w = lk["L"][0], lk["c"][inner, :1], lk["s"][inner, :1], k["links"][nm]["w"][inner, :1]
        vsx, vsy = (v[inner, :1] for v in k["joints"][lk["start"]]["v"])
        (dsx, dsy), (dex, dey) = vel[lk["start"]], vel[lk["end"]]
        f = dict(lk=lk, length=length, c=c, s=s, w=w, quad=quad, j=None,
                 ax_=vsx + dsx, ay_=vsy + dsy,  # the chord's start
                 bx_=-length * w * s + dex - dsx, by_=length * w * c + dey - dsy)  # its rate along x_hat
        if nm in flex:
            j = flex.index(nm)
            qb, qdb = q[:, j * mb : (j + 1) * mb, 0], qd[:, j * mb : (j + 1) * mb, 0]
            off = len(flex) * mb + j * ma
            qa, qda = q[:, off : off + ma, 0], qd[:, off : off + ma, 0]
            s_x = np.einsum("ta,gab,tb->tg", qb, smat, qb)
            s_xd = 2 * np.einsum("ta,gab,tb->tg", qb, smat, qdb)
            s_1, s_1d = np.einsum("ta,ab,tb->t", qb, sfull, qb), 2 * np.einsum("ta,ab,tb->t", qb, sfull, qdb)
            f.update(j=j, qb=qb, qa=qa, wf=qb @ psi.T, wd=qdb @ psi.T, u1=qa @ axr.T, ud1=qda @ axr.T,
                     u2=(xs * s_1[:, None] - s_x) / (2 * length), ud2=(xs * s_1d[:, None] - s_xd) / (2 * length))
        else:
            none = np.zeros((q.shape[0], xs.size))
            f.update(wf=none, wd=none, u1=none, ud1=none, u2=none, ud2=none)
        yield nm, f


def field_energy(linkage, diag):
    """Kinetic and strain energy (J, (n_out,)) of design 0 of a coupled run's diagnostics."""
    m0, q, axial = diag["model"], diag["q"], diag["axial"]
    inner = slice(1, -1)
    kinetic, strain = np.zeros(q.shape[0]), np.zeros(q.shape[0])
    for nm, f in link_fields(linkage, diag):
        lk, length, c, s, w, xs, ws = f["lk"], f["length"], f["c"], f["s"], f["w"], f["quad"][0], f["quad"][1]
        if f["j"] is not None:
            j, qb, qa = f["j"], f["qb"], f["qa"]
            om_b, om_a = m0.omegas_b[j][:, 0], m0.omegas_a[j][:, 0]
            strain += 0.5 * lk["rho_a"][0] * length * ((om_b**2 * qb**2).sum(1) + (om_a**2 * qa**2).sum(1))
            # the mean axial strain delta / L of the chord's elongation under the axial force
            # (the axial strain is delta / L + u', and int u' = 0 for fixed-fixed axial modes)
            delta = m0.elongation(axial[j], nm)[inner, 0]
            strain += 0.5 * lk["E"][0] * lk["area"][0] / length * delta**2
        u, ud = f["u1"] + f["u2"], f["ud1"] + f["ud2"]  # axial modes + u2
        ee, en = ud - w * f["wf"], f["wd"] + w * u  # the elastic field's velocity along e and n
        vx = f["ax_"] + xs * f["bx_"] + ee * c - en * s
        vy = f["ay_"] + xs * f["by_"] + ee * s + en * c
        kinetic += 0.5 * lk["rho_a"][0] * length * ((vx**2 + vy**2) @ ws)
    return kinetic, strain


def simulate(linkage, x, max_step, e_factor=1.0, link_e_factor=None, field_axial=True):
    """(grid, diagnostics) of one undamped coupled run, the fixed point to rounding; E (Pa) is
    71 GPa x ``e_factor``, and x ``link_e_factor[name]`` more on the links it names;
    ``field_axial=False`` leaves the field's own axial inertia out of the geometric stiffness."""
    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, max_step)
    geo = resolve(linkage, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9 * e_factor, "h": 1.5, "a": 24.0})
    for name, factor in (link_e_factor or {}).items():
        geo["props"][name][:, 1] *= factor  # column 1 is E
    diag = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_loop_iteration, "PASS_TOLERANCE", 1e-10)  # the fixed point to rounding
        mp.setattr(_loop_iteration, "FIELD_AXIAL_INERTIA", field_axial)
        simulate_chunk_coupled(linkage, geo, grid, OMEGA, 0.0, N_EL, "elastic", "quasi-static", True, True, diag)
    return grid, diag


def balance(linkage, x, max_step, e_factor=1.0, consistent=True, link_e_factor=None, field_axial=True):
    """(work of the crank torque - change of T + U, range of T) in J, for one undamped design;
    ``field_axial=False``: of the model's torque on a run without the field's axial inertia in
    the geometric stiffness."""
    grid, diag = simulate(linkage, x, max_step, e_factor, link_e_factor, field_axial)
    power = OMEGA * crank_torque(linkage, diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"],
                                 consistent=consistent)[:, 0]
    n = (power.size - 1) // 2 * 2
    work = grid.h / 3 * (power[0] + 4 * power[1:n:2].sum() + 2 * power[2:n - 1:2].sum() + power[n])
    kinetic, strain = field_energy(linkage, diag)
    energy = kinetic + strain
    return work - (energy[n] - energy[0]), np.ptp(kinetic)


CASES = {"FB1": FOUR_BAR_LINKAGE, "FB2": FOUR_BAR_LINKAGE, "FB3": FOUR_BAR_LINKAGE, "FB4": FOUR_BAR_LINKAGE,
         "SB1": SIX_BAR, "SB2": SIX_BAR}
# measured (docs/validation.md, section 6; `python docs/scripts/mechanism_energy.py --reported`):
# the imbalance over the range of T at 0.125 ms FB1 2.5e-8, FB2 1.7e-8, FB3 8.0e-8, FB4 -1.9e-8,
# SB1 -2.5e-7, SB2 -2.0e-7 (0.0625 ms: 2.6e-8, 1.7e-8, 8.4e-8, -2.2e-8, -2.5e-7, -2.1e-7: the
# model's, not the step's); the fixed point's own joint forces 5.0e-4 to 1.6e-2
STEP = 1.25e-4
BOUND = 1e-6


@pytest.mark.parametrize("did", sorted(CASES))
def test_whole_mechanism_energy_balance_of_the_crank_torque_closes(did):
    x = np.load(DATA / f"exudyn_{did}.npz")["design"]
    imbalance, kinetic_range = balance(CASES[did], x, STEP)
    assert abs(imbalance) < BOUND * kinetic_range, (did, imbalance / kinetic_range)
    # the fixed point's own joint forces (rigid chords, no frame terms) miss it by far: the test
    # sees the terms the reported torque adds
    own, _ = balance(CASES[did], x, STEP, consistent=False)
    assert abs(own) > 100 * BOUND * kinetic_range, (did, own / kinetic_range)


def test_whole_mechanism_energy_balance_closes_in_the_rigid_limit():
    # E x 1e6: the elastic field vanishes and the torque is the rigid linkage's inverse dynamics;
    # measured 7.0e-10 (FB3), 2.8e-11 (SB1) of the kinetic energy's range at 0.25 ms
    for did in ("FB3", "SB1"):
        x = np.load(DATA / f"exudyn_{did}.npz")["design"]
        imbalance, kinetic_range = balance(CASES[did], x, 2.5e-4, e_factor=1e6)
        assert abs(imbalance) < 1e-8 * kinetic_range, (did, imbalance / kinetic_range)


@pytest.mark.parametrize("did", ["FB3", "FB4"])
def test_the_balance_needs_the_field_axial_inertia_in_the_geometric_stiffness(did):
    # the same torque on a run without the field's own axial inertia in the geometric stiffness
    # (main before issue #18's fix): measured -9.2e-6 (FB3), -6.8e-6 (FB4) of T's range at 0.25 ms
    x = np.load(DATA / f"exudyn_{did}.npz")["design"]
    imbalance, kinetic_range = balance(FOUR_BAR_LINKAGE, x, 2.5e-4, field_axial=False)
    assert abs(imbalance) > 5 * BOUND * kinetic_range, (did, imbalance / kinetic_range)
