"""The elastic slider of the slider-crank against a hand-derived quasi-static limit.

With ``slider="elastic"`` the slider mass ``M`` sits on the rod's free axial end. The guide
carries only vertical force, so the rod pushes the slider along x with ``M a`` (``a`` its rigid
acceleration): the rod's axial force from the slider is ``N = -M a / cos th3`` and, the rod's
first axial mode (about 5,300 rad/s with the Table I slider) being 200 times the crank speed,
its end shortens quasi-statically by ``N L / (E A)``. Along the guide that is

    delta_s = u_L / cos th3 = -M a L / (E A cos^2 th3),

the difference of the slider position with the slider mass and without it (the rod's own
inertia loads both runs alike). The reference below is computed from the closed-form
slider-crank geometry (``x_B = l2 cos th + sqrt(l3^2 - l2^2 sin^2 th)``) with Fourier-spectral
derivatives in the crank angle (exact to rounding for this smooth periodic function), not
from the package's kinematics.
"""

import numpy as np
import pytest

from flexmech_problems import simulate_slider_crank
from flexmech_problems.mechanics.slider_crank import slider_guide_rates

OMEGA = 26.18  # rad/s, the simulator's default (250 rpm)
N_FOURIER = 128
K = np.fft.fftfreq(N_FOURIER, 1.0 / N_FOURIER)
THETA = 2 * np.pi * np.arange(N_FOURIER) / N_FOURIER


def _d(f, n=1):
    """n-th derivative in the crank angle of a periodic sampled function (spectral)."""
    return np.real(np.fft.ifft((1j * K) ** n * np.fft.fft(f)))


def _at(f, angles):
    """Trigonometric interpolation of a periodic sampled function at arbitrary angles."""
    return np.real(np.exp(1j * np.outer(angles, K)) @ (np.fft.fft(f) / N_FOURIER))


def _quasi_static_slider_shift(l2, l3, e_mod, area, mass, angles):
    """delta_s and its first two time derivatives (m, m/s, m/s^2) at the given crank angles."""
    lam = l2 / l3
    cos3 = np.sqrt(1.0 - (lam * np.sin(THETA)) ** 2)
    x_b = l2 * np.cos(THETA) + l3 * cos3
    a = OMEGA**2 * _d(x_b, 2)
    ds = -mass * a * l3 / (e_mod * area * cos3**2)
    return _at(ds, angles), OMEGA * _at(_d(ds), angles), OMEGA**2 * _at(_d(ds, 2), angles)


@pytest.mark.parametrize("design", [[50, 350, 2660, 71e9, 1.5, 24], [80, 240, 7800, 200e9, 2.0, 12]],
                         ids=["table-I", "steel-short-rod"])
def test_slider_mass_shifts_the_slider_by_the_rods_quasi_static_compression(design):
    x = np.asarray(design, dtype=float)
    mass = 0.245
    # a 0.25 ms internal step: at the default 4 ms the stiff axial mode's acceleration is
    # resolved to only 1-4 % of this micro-scale elastic part (measured; 0.03 % at 0.25 ms)
    opts = dict(slider="elastic", geometric_stiffness=False, max_step=2.5e-4)
    with_mass = simulate_slider_crank(x, slider_mass=mass, **opts)
    massless = simulate_slider_crank(x, slider_mass=0.0, **opts)
    assert with_mass["valid"] and massless["valid"]
    ref = _quasi_static_slider_shift(x[0] * 1e-3, x[1] * 1e-3, x[3], x[4] * x[5] * 1e-6, mass,
                                     with_mass["crank_angle"])
    keys = ("slider_position", "slider_velocity", "slider_acceleration")
    sim = [with_mass[k] - massless[k] for k in keys]
    # the first 0.12 s hold the decaying start transient of the stiff axial mode (the
    # quasi-static start balances the load and its rate, not its second rate)
    late = with_mass["t"] >= 0.12
    # measured: position 1.6-2.1e-4, velocity 1.7-2.8e-4, acceleration 2.8-3.0e-4 of their ranges
    # (the (k omega / omega_axial)^2 dynamic correction); the rates of 1 / cos th3 are 1.5 % of
    # the acceleration, so a tolerance of 2e-3 sees them
    for name, s, r, tol in zip(keys, sim, ref, (1e-3, 1e-3, 2e-3)):
        scale = np.abs(r).max()
        assert scale > 0
        err = np.abs(s - r)[late].max() / scale
        assert err < tol, f"{name}: {err:.2e} of its range off the quasi-static limit"
    # the whole output, start transient included, for the position: it is set by the
    # load term alone (an error in M a / cos th3 changes it by up to 2 %)
    assert np.abs(sim[0] - ref[0]).max() < 1e-3 * np.abs(ref[0]).max()


def test_kinematic_slider_is_the_rigid_slider():
    # the guide's elastic displacement exists only with the elastic slider
    x = np.array([50, 350, 2660, 71e9, 1.5, 24.0])
    r = simulate_slider_crank(x, slider="kinematic")
    th = r["crank_angle"]
    l2, l3 = 0.05, 0.35
    x_b = l2 * np.cos(th) + np.sqrt(l3**2 - (l2 * np.sin(th)) ** 2)
    np.testing.assert_allclose(r["slider_position"], x_b, rtol=0, atol=1e-12)


def test_slider_guide_rates_are_the_time_derivatives_of_u_over_cos_th3():
    # an arbitrary smooth rod-end displacement and rod angle, periodic in a phase phi = w t:
    # s = u / cos th3 differentiated spectrally, against the closed-form rates
    w = 7.0  # rad/s
    u = 1e-5 * (1.0 + 0.3 * np.sin(THETA) + 0.2 * np.cos(3 * THETA))
    th3 = 0.4 * np.sin(THETA + 0.3) + 0.1 * np.cos(2 * THETA)
    ud, udd = w * _d(u), w**2 * _d(u, 2)
    w3, al3 = w * _d(th3), w**2 * _d(th3, 2)
    s, sd, sdd = slider_guide_rates(u, ud, udd, np.cos(th3), np.sin(th3), w3, al3)
    exact = u / np.cos(th3)
    np.testing.assert_allclose(s, exact, rtol=1e-13)
    np.testing.assert_allclose(sd, w * _d(exact), rtol=0, atol=1e-9 * np.abs(w * _d(exact)).max())
    np.testing.assert_allclose(sdd, w**2 * _d(exact, 2), rtol=0, atol=1e-9 * np.abs(w**2 * _d(exact, 2)).max())
