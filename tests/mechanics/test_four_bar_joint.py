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
