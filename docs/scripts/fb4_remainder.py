"""Where FB4's whole-mechanism imbalance comes from (docs/validation.md, section 6, "FB4's
remainder"). Experiments on the model's own runs, not the model.

Run from the repository root:  python docs/scripts/fb4_remainder.py

FB4, 2 elements, undamped, quasi-static start, the fixed point to 1e-10; the imbalance is the
work of the reported ``crank_torque`` less the change of T + U (T and U as
tests/mechanics/linkage/test_crank_torque_energy.py computes them), over the range of T. It prints

* the running imbalance per eighth of a revolution (0.125 ms; the trapezoid's running work with
  its Euler-Maclaurin end correction h^2 / 12 (P'(t) - P'(0)), so the running value is O(h^4)
  and does not swing with the power's high-frequency content) with the coupler's axial force
  over its Euler load and its first bending mode's amplitude there;
* one link made (nearly) rigid, E x 1e4 on that link alone (which link carries it);
* the moduli of both links scaled (E x 0.9 - 4) with the coupler's first bending frequency over
  the crank's, the change of that mode's energy over the run, and the imbalance in J (does it
  follow a resonance or a power of the elastic field);
* the imbalance after each of 8 revolutions (FB4, FB3, FB1; 0.25 ms), undamped and with modal
  damping zeta = 0.02 and 0.1 (its dissipated work taken out of the torque's): a leak per
  revolution or a periodic error sampled at the run's end, and one of the free vibration or of
  the periodic forced response;
* FB4 at 2, 3, 4 and 8 elements per link (0.25 ms);
* the kinetic energy split by order in the elastic field (rigid-body and joints R, first-order
  field 1, the foreshortening u2 of second order 2): the change over the run of each product;
* the linearised loop's second-order term (the chords' length error) and its work, with the
  transmission angle;
* the joints' elastic speed and its kinetic energy at E x 1 and x 2 (the one quantity found that
  scales as the imbalance does);
* the coupler's geometric stiffness energy and parametric powers against the running imbalance;
* in the damped periodic state, the leak per revolution of the reported and the exact pointwise
  torque, and the work per revolution of the frame terms the modal equations drop.

Its figures (docs/validation.md) are of the model before issue #18's fix (the field's own axial
inertia in the geometric stiffness, the exact crank_torque), commit 5740e4f; the switch
``_loop_iteration.FIELD_AXIAL_INERTIA`` left on runs today's model (FB4 then closes).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.mechanics.linkage import test_crank_torque_energy as te  # noqa: E402
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE as FB  # noqa: E402
from flexmech_problems.mechanics.linkage._crank_torque import crank_torque  # noqa: E402

X = np.load(te.DATA / "exudyn_FB4.npz")["design"]
INNER = slice(1, -1)


def run(ms, e_links=None):
    grid, diag = te.simulate(FB, X, ms, link_e_factor=e_links)
    power = te.OMEGA * crank_torque(FB, diag["model"], diag["q"], diag["qd"], diag["qdd"], diag["axial"])[:, 0]
    kinetic, strain = te.field_energy(FB, diag)
    return grid, diag, power, kinetic, strain


def end_imbalance(h, power, kinetic, strain):
    """(J, over the range of T) at the last even output, Simpson's rule as the test."""
    n = (power.size - 1) // 2 * 2
    work = h / 3 * (power[0] + 4 * power[1:n:2].sum() + 2 * power[2:n - 1:2].sum() + power[n])
    j = work - (kinetic[n] + strain[n] - kinetic[0] - strain[0])
    return j, j / np.ptp(kinetic), n


def running(h, power, kinetic, strain):
    work = np.concatenate([[0.0], np.cumsum(0.5 * h * (power[1:] + power[:-1]))])
    dp = np.gradient(power, h)
    work -= h * h / 12 * (dp - dp[0])
    return (work - (kinetic + strain - kinetic[0] - strain[0])) / np.ptp(kinetic)


def mode1_energy(diag, link):
    m, q, qd = diag["model"], diag["q"], diag["qd"]
    j = FB.flexible_links.index(link)
    lk = m.data[link]
    om = m.omegas_b[j][0, 0]
    return 0.5 * lk["rho_a"][0] * lk["L"][0] * (qd[:, j * m.mb, 0] ** 2 + om**2 * q[:, j * m.mb, 0] ** 2), om


def kinetic_by_order(linkage, diag):
    """Per link the parts of T (J, (n_out,)): V = V_R + V_1 + V_2 (rigid body and joints; axial
    modes, bending and their frame rotation; the foreshortening u2 e and its rotation om u2 n);
    RR = |V_R|^2 / 2, R1 = V_R . V_1, 11, R2, 12, 22 alike (times rho A dx)."""
    n_t = diag["q"].shape[0]
    out = {key: {nm: np.zeros(n_t) for nm in linkage.dyad_links} for key in ("RR", "R1", "11", "R2", "12", "22")}
    for nm, f in te.link_fields(linkage, diag):
        lk, length, c, s, w, xs, ws = f["lk"], f["length"], f["c"], f["s"], f["w"], f["quad"][0], f["quad"][1]
        v_r = (f["ax_"] + xs * f["bx_"], f["ay_"] + xs * f["by_"])
        e1, n1 = f["ud1"] - w * f["wf"], f["wd"] + w * f["u1"]
        e2, n2 = f["ud2"], w * f["u2"]
        v1 = (e1 * c - n1 * s, e1 * s + n1 * c)
        v2 = (e2 * c - n2 * s, e2 * s + n2 * c)
        half = 0.5 * lk["rho_a"][0] * length
        def dot(a, b, half=half):
            return half * ((a[0] * b[0] + a[1] * b[1]) @ ws)
        for key, (a, b, twice) in {"RR": (v_r, v_r, 1), "R1": (v_r, v1, 2), "11": (v1, v1, 1),
                                   "R2": (v_r, v2, 2), "12": (v1, v2, 2), "22": (v2, v2, 1)}.items():
            out[key][nm] = twice * dot(a, b)
    return out


def where_table():
    grid, diag, power, kinetic, strain = run(1.25e-4)
    r = running(grid.h, power, kinetic, strain)
    m = diag["model"]
    lk = m.data["coupler"]
    ncr = np.pi**2 * lk["E"][0] * lk["inertia"][0] / lk["L"][0] ** 2
    nn = diag["axial"][0][INNER][:, :, 0]
    ratio = (nn[:, 0] + nn[:, 1] / 2 + nn[:, 2] / 3) / ncr  # mean tension over the Euler load
    theta = np.degrees(te.OMEGA * grid.h * np.arange(r.size))
    print(f"FB4, 0.125 ms: imbalance at the end {end_imbalance(grid.h, power, kinetic, strain)[1]:.2e} of T's range")
    print("| revolution | theta_2 (deg) | running imbalance gained | coupler N / N_cr | coupler |q_1| (m) |")
    print("|---|---|---|---|---|")
    edges = np.linspace(0, r.size - 1, 17).astype(int)
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        print(f"| {i // 8 + 1} | {theta[a] % 360:.0f}-{(theta[b] - 1e-9) % 360 + 1e-9:.0f} | {r[b] - r[a]:+.2e} | "
              f"{ratio[a:b].min():+.3f} .. {ratio[a:b].max():+.3f} | {np.abs(diag['q'][a:b, 0, 0]).max():.1e} |")
    print()
    return grid, diag, power, kinetic, strain


def link_table():
    print("| link made rigid (E x 1e4) | imbalance / range of T, 0.125 ms | 0.25 ms |")
    print("|---|---|---|")
    for link in ("coupler", "follower"):
        cells = []
        for ms in (1.25e-4, 2.5e-4):
            grid, _, power, kinetic, strain = run(ms, {link: 1e4})
            cells.append(f"{end_imbalance(grid.h, power, kinetic, strain)[1]:+.2e}")
        print(f"| {link} | " + " | ".join(cells) + " |", flush=True)
    print()


def modulus_table():
    print("| E (both links) | coupler f_1 / f_crank | coupler q_1(0) (m) | coupler mode-1 energy gained (J) | "
          "imbalance (J) | imbalance / range of T |")
    print("|---|---|---|---|---|---|")
    for f in (0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 4.0):
        grid, diag, power, kinetic, strain = run(2.5e-4, {nm: f for nm in FB.flexible_links})
        j, rel, n = end_imbalance(grid.h, power, kinetic, strain)
        e1, om = mode1_energy(diag, "coupler")
        print(f"| x {f:g} | {om / te.OMEGA:.3f} | {abs(diag['q'][0, 0, 0]):.3e} | {e1[n] - e1[0]:+.2e} | {j:+.2e} | "
              f"{rel:+.2e} |", flush=True)
    print()


def order_table():
    grid, diag, power, kinetic, strain = run(2.5e-4)
    j, _, n = end_imbalance(grid.h, power, kinetic, strain)
    parts = kinetic_by_order(FB, diag)
    print(f"FB4, 0.25 ms: imbalance {j:+.2e} J; change over the run of each part of T (J):")
    print("| part | coupler | follower |")
    print("|---|---|---|")
    for key, d in parts.items():
        print(f"| {key} | " + " | ".join(f"{d[nm][n] - d[nm][0]:+.2e}" for nm in FB.flexible_links) + " |")
    print()


def revolutions_table(revs=8, zetas=(0.0,)):
    import pytest

    from flexmech_problems.mechanics import _loop_iteration
    from flexmech_problems.mechanics._checks import check_time_grid
    from flexmech_problems.mechanics._grid import internal_grid
    from flexmech_problems.mechanics.linkage import _coupled_model
    from flexmech_problems.mechanics.linkage._kinematics import resolve

    print(f"| design | zeta | imbalance / range of T after revolution 1 .. {revs} (0.25 ms) | largest change of U over "
          "the last revolution / range of U | dissipated / range of T |")
    print("|---|---|---|---|---|")
    period = 2 * np.pi / te.OMEGA
    for did, zeta in [(d, z) for d in ("FB4", "FB3", "FB1") for z in zetas]:
        x = np.load(te.DATA / f"exudyn_{did}.npz")["design"]
        t, dt, n_pre = check_time_grid(np.linspace(0.0, 0.24 * revs, 60 * revs + 1))
        grid = internal_grid(dt, n_pre, t.size, 2.5e-4)
        geo = resolve(FB, np.asarray(x, float)[None], {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
        diag = {}
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(_loop_iteration, "PASS_TOLERANCE", 1e-10)
            _coupled_model.simulate_chunk_coupled(FB, geo, grid, te.OMEGA, zeta, te.N_EL, "elastic", "quasi-static",
                                                  True, True, diag)
        m, qd = diag["model"], diag["qd"]
        power = te.OMEGA * crank_torque(FB, m, diag["q"], qd, diag["qdd"], diag["axial"])[:, 0]
        # the modal damping's power, 2 zeta omega_k rho A L qd_k^2 over every bending and axial mode
        # (the modes are mass-normalised to rho A L), taken out of the torque's work
        modes = np.concatenate(m.omegas_b + m.omegas_a, axis=0)[:, 0]
        mass = np.concatenate([np.full(size, m.data[nm]["rho_a"][0] * m.data[nm]["L"][0])
                               for size in (m.mb, m.ma) for nm in FB.flexible_links])
        dissipation = (2 * zeta * modes * mass * qd[:, :, 0] ** 2).sum(axis=1)
        kinetic, strain = te.field_energy(FB, diag)
        cells, ends = [], []
        for r in range(1, revs + 1):
            n = min(int(round(r * period / grid.h)), power.size - 1) // 2 * 2 + 1  # Simpson's end: odd length
            lost = end_imbalance(grid.h, dissipation[:n], 0 * kinetic[:n], 0 * strain[:n])[0]
            cells.append(end_imbalance(grid.h, power[:n], kinetic[:n], strain[:n])[1] - lost / np.ptp(kinetic[:n]))
            ends.append(n - 1)
        last = max(abs(strain[ends[-1] - k] - strain[ends[-2] - k]) for k in range(0, ends[-1] - ends[-2], 8))
        print(f"| {did} | {zeta:g} | " + ", ".join(f"{c:+.2e}" for c in cells) + f" | {last / np.ptp(strain):.1e} | "
              f"{lost / np.ptp(kinetic[:n]):.2e} |", flush=True)
    print()


def mesh_table():
    print("| elements per link | imbalance / range of T (FB4, 0.25 ms) |")
    print("|---|---|")
    plain = te.N_EL
    try:
        for n_el in (2, 3, 4, 8):
            te.N_EL = n_el  # the run's mesh and the energies' quadrature together
            grid, _, power, kinetic, strain = run(2.5e-4)
            print(f"| {n_el} | {end_imbalance(grid.h, power, kinetic, strain)[1]:+.2e} |", flush=True)
    finally:
        te.N_EL = plain
    print()


def power_fit_table():
    """The coupler's geometric-stiffness energy and parametric powers against the running
    imbalance: least-squares factor c of each running integral W(t) on I(t) and R^2."""
    grid, diag, power, kinetic, strain = run(1.25e-4)
    h = grid.h
    imbalance = running(h, power, kinetic, strain) * np.ptp(kinetic)  # J
    m, q, qd = diag["model"], diag["q"], diag["qd"]
    lk = m.data["coupler"]
    length, mass = lk["L"][0], lk["rho_a"][0] * lk["L"][0]
    om, al = m.k["links"]["coupler"]["w"][INNER, 0], m.k["links"]["coupler"]["al"][INNER, 0]
    nn = diag["axial"][0][INNER][:, :, 0]
    nnd = np.gradient(nn, h, axis=0)
    qb, qdb = q[:, : m.mb, 0], qd[:, : m.mb, 0]
    g = m.bb.geometric

    def form(a, b):
        return [np.einsum("ta,ab,tb->t", a, g[k], b) for k in range(3)]

    energy = sum(nn[:, k] * f for k, f in enumerate(form(qb, qb))) / (2 * length)
    n_end = (power.size - 1) // 2 * 2
    print(f"FB4, 0.125 ms: imbalance {imbalance[n_end]:+.2e} J; the coupler's geometric stiffness energy "
          f"changes by {energy[n_end] - energy[0]:+.2e} J")
    powers = {"n_k' q G_k q / 2L": sum(nnd[:, k] * f for k, f in enumerate(form(qb, qb))) / (2 * length),
              "n_k q G_k q' / L": sum(nn[:, k] * f for k, f in enumerate(form(qb, qdb))) / length,
              "rho A L om al |q|^2": mass * om * al * (qb**2).sum(1),
              "rho A L om^2 q . q'": mass * om**2 * (qb * qdb).sum(1)}
    print("| coupler's power | its work over the run (J) | c | R^2 |")
    print("|---|---|---|---|")
    for name, p in powers.items():
        w = np.concatenate([[0.0], np.cumsum(0.5 * h * (p[1:] + p[:-1]))])
        c = (w @ imbalance) / (w @ w)
        res = imbalance - c * w
        print(f"| {name} | {w[-1]:+.2e} | {c:+.3f} | {1 - (res @ res) / (imbalance @ imbalance):.2f} |")
    print()


def loop_table():
    """The linearised loop's second-order term: the chord's length |L e + dd| - L - e . dd
    (about (n . dd)^2 / (2 L)) that the model's e . dd = delta - S(1) / (2 L) leaves out, the
    work the link's end tension does on it, and the transmission angle over the cycle."""
    grid, diag, power, kinetic, strain = run(2.5e-4)
    j_imb, _, n = end_imbalance(grid.h, power, kinetic, strain)
    m = diag["model"]
    d = m.joint(diag["q"], diag["qd"], diag["qdd"], diag["axial"])[0][INNER]
    disp = {name: np.zeros((d.shape[0], 2)) for name in FB.joints}
    for i, name in enumerate(m.joints):
        disp[name] = d[:, 0, i, :]
    print(f"FB4, 0.25 ms: imbalance {j_imb:+.2e} J")
    print("| link | largest n . dd (m) | largest length error (m) | work of the end tension on it (J) |")
    print("|---|---|---|---|")
    dirs = {}
    for j, nm in enumerate(FB.flexible_links):
        lk = m.data[nm]
        length, c, s = lk["L"][0], lk["c"][INNER, 0], lk["s"][INNER, 0]
        dirs[nm] = (c, s)
        dd = disp[lk["end"]] - disp[lk["start"]]
        de, dn = dd[:, 0] * c + dd[:, 1] * s, -dd[:, 0] * s + dd[:, 1] * c
        err = np.sqrt((length + de) ** 2 + dn**2) - length - de
        tension = diag["axial"][j][INNER, :, 0].sum(axis=1)  # N at the end joint, x_hat = 1
        work = np.sum(0.5 * (tension[1:] + tension[:-1]) * np.diff(err))
        print(f"| {nm} | {np.abs(dn).max():.1e} | {np.abs(err).max():.1e} | {work:+.2e} |")
    (c1, s1), (c2, s2) = dirs["coupler"], dirs["follower"]
    mu = np.degrees(np.arccos(np.abs(c1 * c2 + s1 * s2)))
    theta = np.degrees(te.OMEGA * grid.h * np.arange(mu.size)) % 360
    print(f"transmission angle: {mu.min():.1f} deg at theta_2 = {theta[np.argmin(mu)]:.0f} deg, "
          f"{mu[(theta >= 315)].min():.1f}-{mu[(theta >= 315)].max():.1f} deg at 315-360 deg")
    print()


def joints_table():
    """The joints' elastic velocity (the chords' elongation and shortening) and the kinetic
    energy of the links' chords moving with it alone, at E x 1 and x 2: how it scales."""
    print("| E (both links) | imbalance (J) | largest joint elastic speed (m/s) | range of that kinetic energy, "
          "coupler, follower (J) |")
    print("|---|---|---|---|")
    for f in (1.0, 2.0):
        grid, diag, power, kinetic, strain = run(2.5e-4, {nm: f for nm in FB.flexible_links})
        j_imb = end_imbalance(grid.h, power, kinetic, strain)[0]
        m = diag["model"]
        dd = m.joint(diag["q"], diag["qd"], diag["qdd"], diag["axial"])[1][INNER]
        vel = {name: np.zeros((dd.shape[0], 2)) for name in FB.joints}
        for i, name in enumerate(m.joints):
            vel[name] = dd[:, 0, i, :]
        spans, speed = [], 0.0
        for nm in FB.flexible_links:
            lk = m.data[nm]
            vs, ve = vel[lk["start"]], vel[lk["end"]]
            dv = ve - vs  # int_0^1 |vs + x dv|^2 dx = |vs|^2 + vs . dv + |dv|^2 / 3
            energy = 0.5 * lk["rho_a"][0] * lk["L"][0] * ((vs**2).sum(1) + (vs * dv).sum(1) + (dv**2).sum(1) / 3)
            spans.append(np.ptp(energy))
            speed = max(speed, np.abs(np.r_[vs, ve]).max())
        print(f"| x {f:g} | {j_imb:+.2e} | {speed:.1e} | {spans[0]:.2e}, {spans[1]:.2e} |", flush=True)
    print()


def periodic_powers_table(revs=8, zeta=0.1):
    """In the damped, periodic state (revolutions 3 .. 8): the leak per revolution of the reported
    and of the exact pointwise torque (docs/scripts/crank_torque_remainder.py) and the work per
    revolution of the frame terms the modal equations drop (its ``residual_powers``)."""
    import pytest

    sys.path.insert(0, str(ROOT / "docs" / "scripts"))
    import crank_torque_remainder as remainder

    from flexmech_problems.mechanics import _loop_iteration
    from flexmech_problems.mechanics._checks import check_time_grid
    from flexmech_problems.mechanics._grid import internal_grid
    from flexmech_problems.mechanics.linkage import _coupled_model
    from flexmech_problems.mechanics.linkage._kinematics import resolve

    t, dt, n_pre = check_time_grid(np.linspace(0.0, 0.24 * revs, 60 * revs + 1))
    grid = internal_grid(dt, n_pre, t.size, 2.5e-4)
    geo = resolve(FB, X[None], {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    diag = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_loop_iteration, "PASS_TOLERANCE", 1e-10)
        _coupled_model.simulate_chunk_coupled(FB, geo, grid, te.OMEGA, zeta, te.N_EL, "elastic", "quasi-static",
                                              True, True, diag)
    h, m, qd = grid.h, diag["model"], diag["qd"]
    period = 2 * np.pi / te.OMEGA / h
    first, last = int(round(2 * period)), int(round(revs * period))

    def per_revolution(v):
        work = np.concatenate([[0.0], np.cumsum(0.5 * h * (v[1:] + v[:-1]))])
        return (work[last] - work[first]) / (revs - 2)

    modes = np.concatenate(m.omegas_b + m.omegas_a, axis=0)[:, 0]
    mass = np.concatenate([np.full(size, m.data[nm]["rho_a"][0] * m.data[nm]["L"][0])
                           for size in (m.mb, m.ma) for nm in FB.flexible_links])
    lost = per_revolution((2 * zeta * modes * mass * qd[:, :, 0] ** 2).sum(axis=1))
    kinetic, strain = te.field_energy(FB, diag)
    gained = ((kinetic + strain)[last] - (kinetic + strain)[first]) / (revs - 2)
    reported = te.OMEGA * crank_torque(FB, m, diag["q"], qd, diag["qdd"], diag["axial"])[:, 0]
    exact = te.OMEGA * remainder.exact_torque(FB, diag)
    print(f"FB4, zeta = {zeta:g}, revolutions 3-{revs}, per revolution (J): dissipated {lost:.3e}; leak of the "
          f"reported torque {per_revolution(reported) - lost - gained:+.2e}, of the exact pointwise torque "
          f"{per_revolution(exact) - lost - gained:+.2e}; the dropped frame terms' work "
          + ", ".join(f"{per_revolution(v):+.1e}" for v in remainder.residual_powers(FB, diag)))
    print()


def main():
    where_table()
    link_table()
    modulus_table()
    revolutions_table(zetas=(0.0, 0.02, 0.1))
    mesh_table()
    order_table()
    loop_table()
    joints_table()
    power_fit_table()
    periodic_powers_table()


if __name__ == "__main__":
    main()
