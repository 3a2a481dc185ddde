"""Dyad kinematics against finite differences; the dyad-by-dyad inverse dynamics against one global
Newton-Euler solve of the whole linkage (every pin force unknown at once)."""

from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.mechanics.linkage import RRP, SIX_BAR, linkage_kinematics, load_linkage, simulate_linkage
from flexmech_problems.mechanics.linkage._kinematics import resolve
from flexmech_problems.mechanics.sections import rod_section

ROOT = Path(__file__).resolve().parents[3]
USER = load_linkage(ROOT / "studies" / "linkages" / "four_bar_slider.toml")
CASES = {"six-bar": (SIX_BAR, [[285, 100, 250, 250, 220, 240, 100, 400], [260, 80, 280, 220, 250, 200, 350, 300]]),
         "four-bar-slider": (USER, [[285, 100, 250, 250, 300], [260, 80, 280, 220, 320]])}
OPTS = dict(rho=2660.0, E=71e9, h=1.5, a=24.0)
OMEGA = 26.18


@pytest.mark.parametrize("case", CASES)
def test_kinematics_against_finite_differences(case):
    lk, X = CASES[case]
    geo = resolve(lk, np.array(X, float), OPTS)
    t = np.linspace(0.0, 0.48, 40)[:, None]
    h = 1e-5
    ks = [linkage_kinematics(lk, geo, t + dt, OMEGA) for dt in (-h, 0.0, h)]
    for j in lk.joints:
        p = [np.stack(k["joints"][j]["p"]) for k in ks]
        v, a = (p[2] - p[0]) / (2 * h), (p[2] - 2 * p[1] + p[0]) / h**2
        scale_v, scale_a = max(np.abs(v).max(), 1e-3), max(np.abs(a).max(), 1e-3)
        assert np.abs(np.stack(ks[1]["joints"][j]["v"]) - v).max() < 1e-6 * scale_v, j
        assert np.abs(np.stack(ks[1]["joints"][j]["a"]) - a).max() < 1e-5 * scale_a, j
    for name in lk.dyad_links:
        th = [np.unwrap(np.arctan2(k["links"][name]["s"], k["links"][name]["c"]), axis=0) for k in ks]
        w, al = (th[2] - th[0]) / (2 * h), (th[2] - 2 * th[1] + th[0]) / h**2
        assert np.abs(ks[1]["links"][name]["w"] - w).max() < 1e-6 * np.abs(w).max(), name
        assert np.abs(ks[1]["links"][name]["al"] - al).max() < 1e-5 * np.abs(al).max(), name


def _global_pin_forces(lk, x, t):
    """Solve every link's three Newton-Euler equations, every pin's and slider's balance, at once.

    Unknowns: the force of each joint on each dyad link at both its ends, and each slider's guide
    reaction. Returns {(link, joint): (fx, fy)} of shape (n_t, N) each."""
    geo = resolve(lk, x, OPTS)
    k = linkage_kinematics(lk, geo, t, OMEGA)
    links = lk.dyad_links
    unknown = {}
    for name in links:
        for j in lk.ends(name):
            unknown[(name, j)] = len(unknown)
    sliders = [d for d in lk.dyads if isinstance(d, RRP)]
    for d in sliders:
        unknown[("guide", d.joint)] = len(unknown)
    n_u = 2 * len([u for u in unknown if u[0] != "guide"]) + len(sliders)
    col = {}
    c = 0
    for key in unknown:
        col[key] = c
        c += 1 if key[0] == "guide" else 2
    T, N = k["th2"].shape[0], x.shape[0]
    A = np.zeros((T, N, n_u, n_u))
    b = np.zeros((T, N, n_u))
    row = 0
    for name in links:
        s, e = lk.ends(name)
        kl = k["links"][name]
        L, ca, sa, w, al = kl["L"], kl["c"], kl["s"], kl["w"], kl["al"]
        props = geo["props"][name]
        area, _ = rod_section(props[:, 2], props[:, 3])
        m = props[:, 0] * area * L
        asx, asy = k["joints"][s]["a"]
        # centre acceleration of a uniform bar: a_s + alpha k x (L/2 e) - w^2 L/2 e
        acx = asx - al * L / 2 * sa - w**2 * L / 2 * ca
        acy = asy + al * L / 2 * ca - w**2 * L / 2 * sa
        for comp, acc in ((0, acx), (1, acy)):
            for j in (s, e):
                A[:, :, row, col[(name, j)] + comp] = 1.0
            b[:, :, row] = m * acc
            row += 1
        # moments about the centre: r x F for the ends at -L/2 e and +L/2 e, = (m L^2 / 12) alpha
        for j, sign in ((s, -1.0), (e, 1.0)):
            A[:, :, row, col[(name, j)]] = -sign * L / 2 * sa
            A[:, :, row, col[(name, j)] + 1] = sign * L / 2 * ca
        b[:, :, row] = m * L**2 / 12 * al
        row += 1
    grounds = {g.name for g in lk.grounds} | {lk.crank.joint}
    for d in lk.dyads:
        j = d.joint
        on = [name for name in links if j in lk.ends(name)]
        for comp in (0, 1):
            for name in on:
                A[:, :, row, col[(name, j)] + comp] = 1.0  # the pin's forces on its links ...
            if isinstance(d, RRP):  # ... balance the slider: -sum F + N n_guide = m a
                ux, uy = k["sliders"][j]["u"]
                A[:, :, row, col[("guide", j)]] = -(-uy if comp == 0 else ux)
                b[:, :, row] = -d.slider_mass * k["joints"][j]["a"][comp]
            row += 1
    assert row == n_u and not (grounds & {d.joint for d in lk.dyads})
    sol = np.linalg.solve(A, b[..., None])[..., 0]
    return {key: (sol[..., col[key]], sol[..., col[key] + 1]) for key in unknown if key[0] != "guide"}, k


@pytest.mark.parametrize("case", CASES)
def test_inverse_dynamics_equals_a_global_solve(case):
    lk, X = CASES[case]
    x = np.array(X, float)
    r = simulate_linkage(lk, x, geometric_stiffness=False, **OPTS)  # rigid-body forces, no correction
    assert r.valid.all()
    forces, k = _global_pin_forces(lk, x, r["t"][:, None])
    for d in lk.dyads:
        first = d.links[0]
        fx, fy = forces[(first, d.joint)]
        ref = np.stack([fx.T, fy.T], axis=-1)
        scale = np.abs(ref).max()
        assert np.abs(r[f"joint_{d.joint}_force"] - ref).max() < 1e-9 * scale, d.joint
    for name in lk.dyad_links:
        s, _ = lk.ends(name)
        fx, fy = forces[(name, s)]
        kl = k["links"][name]
        tension_at_start = -(fx * kl["c"] + fy * kl["s"])
        scale = np.abs(tension_at_start).max()
        assert np.abs(r[f"{name}_axial_force"] - tension_at_start.T).max() < 1e-9 * scale, name


def test_joint_accelerations_equal_the_second_difference_of_the_displacements():
    # chord changes r(t) = eps sin(w t + phi) per link: the exact joint accelerations (the
    # dyads' rows differentiated twice) against a fine central difference of the displacements
    from flexmech_problems.mechanics.linkage._dynamics import joint_accelerations, joint_displacements

    lk = SIX_BAR
    x = np.array([[285, 100, 250, 250, 220, 240, 100, 400], [260, 80, 280, 220, 250, 200, 350, 300]], float)
    geo = resolve(lk, x, OPTS)
    freqs = {"coupler": 550.0, "follower": 480.0, "link5": 610.0, "link6": 700.0}  # rad/s, ~2 f
    eps = 1e-5

    def chords(t, order):
        out = {}
        for i, (name, w) in enumerate(freqs.items()):
            arg = w * t + i
            out[name] = eps * (np.sin(arg), w * np.cos(arg), -(w**2) * np.sin(arg))[order]
        return out

    t = np.linspace(0.0, 0.48, 37)[:, None] + 0 * x[:, 0]
    h = 1e-6
    disp = [joint_displacements(lk, linkage_kinematics(lk, geo, t + dt, OMEGA), slice(None), chords(t + dt, 0), {})
            for dt in (-h, 0.0, h)]
    kin = linkage_kinematics(lk, geo, t, OMEGA)
    exact = joint_accelerations(lk, kin, slice(None), {k: tuple(chords(t, o)[k] for o in range(3)) for k in freqs})
    for j in ("C", "E"):
        for c in (0, 1):
            fd = (disp[2][j][c] - 2 * disp[1][j][c] + disp[0][j][c]) / h**2
            assert np.abs(exact[j][c] - fd).max() < 1e-4 * np.abs(fd).max(), (j, c)
