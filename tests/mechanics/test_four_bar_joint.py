"""The four-bar's quasi-static joint displacement at C against hand-derived elongations.

The links' axial modes are clamped at both ends; the joint C moves instead by the links'
quasi-static elongations ``delta = int_0^L N / (E A) ds``: its displacement ``d`` satisfies
``d . e3 = delta_coupler`` (B is on the rigid crank) and ``d . e4 = delta_follower`` (D is
fixed). Making one link axially rigid (E times 1e6, through ``link_properties``) leaves the
other's elongation alone, so ``d`` must be perpendicular to the rigid link, with the elastic
link's elongation along it.

The elongations are derived here from the links' rigid-body motion. The follower turns
about D: a point at ``s`` accelerates along the link by ``-w4^2 s``, so its axial force is
``N(s) = N(0) - rho A w4^2 s^2 / 2`` and ``int N ds = L (N(0) - rho A w4^2 L^2 / 6)``. A
coupler point accelerates along the link by ``a_B . e3 - w3^2 s``, so
``N(s) = N(0) + rho A (a_B . e3) s - rho A w3^2 s^2 / 2`` and
``int N ds = L N(0) + rho A L^2 (a_B . e3 / 2 - w3^2 L / 6)``. ``N(0)``, the axial force at the
link's start, is the simulator's ``*_axial_force`` (checked elsewhere); the geometry (C from the
two circles, the angles, their rates by Fourier-spectral differentiation in the crank angle)
is computed here from the lengths alone.
"""

import numpy as np
import pytest

from flexmech_problems import simulate_four_bar

OMEGA = 26.18  # rad/s, the simulator's default
N_FOURIER = 256
K = np.fft.fftfreq(N_FOURIER, 1.0 / N_FOURIER)
THETA = 2 * np.pi * np.arange(N_FOURIER) / N_FOURIER
RHO, E_MOD, H, A = 2660.0, 71e9, 1.5, 24.0  # the simulator's default links (kg/m^3, Pa, mm, mm)


def _at(f, angles):
    return np.real(np.exp(1j * np.outer(angles, K)) @ (np.fft.fft(f) / N_FOURIER))


def _rate(f):
    """d/dt of a periodic function of the crank angle (omega constant)."""
    return OMEGA * np.real(np.fft.ifft(1j * K * np.fft.fft(f)))


def _geometry(l1, l2, l3, l4, joint_c):
    """Rigid C, unit vectors e3 (B -> C), e4 (D -> C), w3, w4 and a_B . e3 at the output angles."""
    bx, by = l2 * np.cos(THETA), l2 * np.sin(THETA)
    dx, dy = l1 - bx, -by
    d = np.hypot(dx, dy)
    # C on both circles (|C - B| = l3, |C - D| = l4): the two intersections, both branches
    along = (l3**2 - l4**2 + d**2) / (2 * d)
    off = np.sqrt(l3**2 - along**2)
    branches = []
    for sign in (1.0, -1.0):
        cx = bx + (along * dx - sign * off * dy) / d
        cy = by + (along * dy + sign * off * dx) / d
        th3 = np.unwrap(np.arctan2(cy - by, cx - bx))
        th4 = np.unwrap(np.arctan2(cy, cx - l1))
        branches.append((cx, cy, th3, th4))
    return branches


def _elongation_checks(design, stiff):
    l1, l2, l3, l4 = (v * 1e-3 for v in design)
    props = np.array([[RHO, E_MOD, H, A], [RHO, E_MOD, H, A]])
    props[stiff, 1] *= 1e6
    r = simulate_four_bar(np.asarray(design, float), link_properties=props)
    assert r["valid"]
    ang = r["crank_angle"]
    jc = r["joint_C"]
    # the simulator's branch: the one whose rigid C is within a millimetre of its joint C
    for cx, cy, th3, th4 in _geometry(l1, l2, l3, l4, jc):
        cxo, cyo = _at(cx, ang), _at(cy, ang)
        if np.hypot(jc[:, 0] - cxo, jc[:, 1] - cyo).max() < 1e-3:
            break
    else:
        pytest.fail("joint_C is on neither assembly branch")
    w3, w4 = _rate(th3), _rate(th4)
    e3 = np.stack([np.cos(_at(th3, ang)), np.sin(_at(th3, ang))], -1)
    e4 = np.stack([np.cos(_at(th4, ang)), np.sin(_at(th4, ang))], -1)
    ab_e3 = -l2 * OMEGA**2 * np.cos(ang - _at(th3, ang))  # a_B = -l2 omega^2 (cos th2, sin th2)
    d = jc - np.stack([cxo, cyo], -1)
    area = H * A * 1e-6
    rho_a = RHO * area
    delta3 = (l3 * r["coupler_axial_force"] + rho_a * l3**2 * (ab_e3 / 2 - _at(w3, ang) ** 2 * l3 / 6)) / (E_MOD * area)
    delta4 = l4 * (r["follower_axial_force"] - rho_a * _at(w4, ang) ** 2 * l4**2 / 6) / (E_MOD * area)
    return d, e3, e4, delta3, delta4


@pytest.mark.parametrize("design", [[285, 100, 250, 250], [300, 80, 320, 200]], ids=["table-I", "other"])
def test_joint_c_moves_by_the_coupler_elongation_when_the_follower_is_rigid(design):
    d, e3, e4, delta3, _ = _elongation_checks(design, stiff=1)
    along3, along4 = np.sum(d * e3, -1), np.sum(d * e4, -1)
    scale = np.abs(delta3).max()
    assert scale > 1e-8  # micrometres: the joint force and the coupler's own inertia
    assert np.abs(along4).max() < 1e-5 * scale  # the rigid follower does not stretch
    np.testing.assert_allclose(along3, delta3, rtol=0, atol=1e-6 * scale)


@pytest.mark.parametrize("design", [[285, 100, 250, 250], [300, 80, 320, 200]], ids=["table-I", "other"])
def test_joint_c_moves_by_the_follower_elongation_when_the_coupler_is_rigid(design):
    d, e3, e4, _, delta4 = _elongation_checks(design, stiff=0)
    along3, along4 = np.sum(d * e3, -1), np.sum(d * e4, -1)
    scale = np.abs(delta4).max()
    assert scale > 1e-8
    assert np.abs(along3).max() < 1e-5 * scale
    np.testing.assert_allclose(along4, delta4, rtol=0, atol=1e-6 * scale)


def _branch(design, r):
    l1, l2, l3, l4 = (v * 1e-3 for v in design)
    for cx, cy, th3, th4 in _geometry(l1, l2, l3, l4, None):
        if np.hypot(r["joint_C"][:, 0] - _at(cx, r["crank_angle"]), r["joint_C"][:, 1] - _at(cy, r["crank_angle"])).max() < 1e-3:
            return th3, th4
    pytest.fail("joint_C is on neither assembly branch")


@pytest.mark.parametrize("densities", [(2660.0, 2660.0), (7800.0, 1200.0), (900.0, 8000.0)])
def test_link_axial_forces_against_newton_euler_of_the_two_rigid_links(densities):
    # rigid-body dynamics of the two uniform links (no gravity), written here: the follower's
    # moment balance about D and the coupler's about B give the joint force F on the follower
    # at C; the axial forces at the links' starts (B and D) follow from each link's balance
    # along its axis. Different densities per link tell the links' masses apart.
    design = [285.0, 100.0, 250.0, 250.0]
    l1, l2, l3, l4 = (v * 1e-3 for v in design)
    props = np.array([[densities[0], E_MOD, H, A], [densities[1], E_MOD, H, A]])
    r = simulate_four_bar(np.asarray(design), link_properties=props, geometric_stiffness=False)
    th3, th4 = _branch(design, r)
    ang = r["crank_angle"]
    w3, w4 = _at(_rate(th3), ang), _at(_rate(th4), ang)
    al3, al4 = _at(_rate(_rate(th3)), ang), _at(_rate(_rate(th4)), ang)
    t3, t4 = _at(th3, ang), _at(th4, ang)
    e3 = np.stack([np.cos(t3), np.sin(t3)], -1)
    e4 = np.stack([np.cos(t4), np.sin(t4)], -1)
    a_b = -l2 * OMEGA**2 * np.stack([np.cos(ang), np.sin(ang)], -1)
    m3, m4 = (rho * H * A * 1e-6 * length for rho, length in zip(densities, (l3, l4)))
    cross = lambda u, v: u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]  # noqa: E731
    # follower about D:  l4 e4 x F = m4 l4^2 / 3 al4
    # coupler about B:  l3 e3 x (-F) = m3 l3^2 / 3 al3 + (m3 l3 / 2) e3 x a_B
    rhs = np.stack([m4 * l4 * al4 / 3, -(m3 * l3 * al3 / 3 + m3 / 2 * cross(e3, a_b))], -1)
    mat = np.stack([np.stack([-e4[:, 1], e4[:, 0]], -1), np.stack([-e3[:, 1], e3[:, 0]], -1)], 1)
    force = np.linalg.solve(mat, rhs[..., None])[..., 0]  # (n_t, 2), on the follower at C
    # follower: a point at s accelerates along it by -w4^2 s, so N(0) = F.e4 + m4 w4^2 l4 / 2
    n_d = np.sum(force * e4, -1) + m4 * w4**2 * l4 / 2
    # coupler: along it a point accelerates by a_B.e3 - w3^2 s, so N(0) = -F.e3 - m3 (a_B.e3 - w3^2 l3 / 2)
    n_b = -np.sum(force * e3, -1) - m3 * (np.sum(a_b * e3, -1) - w3**2 * l3 / 2)
    for name, ref in (("follower_axial_force", n_d), ("coupler_axial_force", n_b)):
        scale = np.abs(ref).max()
        assert scale > 0.05  # newtons
        np.testing.assert_allclose(r[name], ref, rtol=0, atol=1e-8 * scale, err_msg=name)


def test_link_midpoint_axial_displacement_is_that_of_a_clamped_bar_under_its_inertia():
    # axial field fixed at both ends under the distributed inertial force -rho A (a0 + a1 s / L)
    # (a0 = a_B . e3 for the coupler, 0 for the follower; a1 = -w^2 L): quasi-statically
    # u(L/2) = -(rho / E) L^2 (a0 / 8 + a1 / 16) (the fixed-fixed bar's Green's function). A
    # square 24 mm section keeps the second-order shortening of the bent link (also in
    # *_midpoint_axial; it falls as h^-4: measured 6e-3 / 5e-2 of the coupler's / follower's
    # field at h = 6 mm, 4e-5 / 2e-4 at 24 mm) out of the way; the axial modes are 2,500 times
    # the crank speed.
    design = [285.0, 100.0, 250.0, 250.0]
    l1, l2, l3, l4 = (v * 1e-3 for v in design)
    r = simulate_four_bar(np.asarray(design), h=24.0)
    th3, th4 = _branch(design, r)
    ang = r["crank_angle"]
    w3, w4 = _at(_rate(th3), ang), _at(_rate(th4), ang)
    ab_e3 = -l2 * OMEGA**2 * np.cos(ang - _at(th3, ang))
    refs = {"coupler_midpoint_axial": -(RHO / E_MOD) * l3**2 * (ab_e3 / 8 - w3**2 * l3 / 16),
            "follower_midpoint_axial": -(RHO / E_MOD) * l4**2 * (-(w4**2) * l4 / 16)}
    for name, ref in refs.items():
        scale = np.abs(ref).max()
        assert scale > 1e-9  # metres
        np.testing.assert_allclose(r[name], ref, rtol=0, atol=1e-3 * scale, err_msg=name)
