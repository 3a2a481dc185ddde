"""Flexible slider-crank: a rigid crank driving a flexible connecting rod and a slider.

Model (see ``docs/model.md`` for the derivation and ``docs/validation.md`` for the checks):

* Crank ``l2`` rigid, turning at ``omega`` from angle 0 at ``t = 0``; no gravity.
* Rod ``l3``: ``n_elements`` dyad (Euler-Bernoulli) elements in the rod's rigid chord frame
  (``A`` crank pin to ``B`` slider pin); section ``A = h a``, ``I = a h^3 / 12`` (bending in the
  mechanism plane about the thin dimension ``h``).
* Joints: ``w = 0`` at both pins (the pins sit on the chord), ``u = 0`` at the crank pin. With
  ``slider="elastic"`` the rod end slides with the slider: its axial DOF is free and carries the
  slider mass, and the slider's response includes the rod's axial compliance; with
  ``slider="kinematic"`` the end is held (the slider follows rigid kinematics, as the paper's
  tables imply).
* Inertial loading from the rigid-body accelerations (Eq. 17), modal damping (Eqs. 18-19),
  optional geometric stiffness from the rod's axial force (slider inertia and rod inertia).
"""

from __future__ import annotations

import numpy as np

from . import beam
from ._checks import (
    ELEMENTS_WHY,
    MAX_ELEMENTS,
    NUMERIC_RANGE,
    as_design_array,
    check_bool,
    check_choice,
    check_in_range,
    check_int,
    check_positive_scalar,
    check_time_grid,
    numeric_range_mask,
    warn_implausible,
)
from ._grid import finish, internal_grid
from ._link import (
    buckling_safety,
    axial_force_coefficients,
    buckling,
    combine,
    diverged,
    end_normal_force,
    initial_state,
    link_coupling,
    DIVERGENCE_SCALE,
    quadratic,
    too_deformed,
    without,
)
from .kinematics import slider_crank_kinematics
from ._options import ModelOptions, apply_options
from ._reference import table_i_design
from .modal import propagate_fast
from .responses import default_time_grid
from .sections import rod_section
from .stress import link_mass, link_stress
from ._tapered import check_rod_thickness, simulate_tapered_chunk

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

    from .responses import Responses

__all__ = ["simulate_slider_crank", "SLIDER_CRANK_VARIABLES", "SLIDER_CRANK_UNITS"]

SLIDER_CRANK_VARIABLES = ("l2", "l3", "rho", "E", "h", "a")
SLIDER_CRANK_UNITS = ("mm", "mm", "kg/m^3", "Pa", "mm", "mm")

_CHUNK = 128  # designs per pass: keeps the (time, modes, designs) arrays in cache
_PLACEHOLDER = np.array(table_i_design("slider-crank"))  # Table I, for masked rows


def simulate_slider_crank(
    X: npt.ArrayLike,
    t: npt.ArrayLike | None = None,
    *,
    omega: float = 26.18,
    slider_mass: float = 0.245,
    zeta: float = 0.02,
    n_elements: int = 2,
    slider: str = "elastic",
    initial_state: str = "quasi-static",
    geometric_stiffness: bool = True,
    rotating_frame: bool = True,
    max_step: float | None = 4e-3,
    options: ModelOptions | None = None,
    rod_thickness: npt.ArrayLike | None = None,
) -> Responses:
    """Simulate flexible slider-cranks for a whole population of designs at once.

    Parameters
    ----------
    X : array_like, shape (N, 6) or (6,)
        Designs in the paper's units (Table II order): crank ``l2`` (mm), rod ``l3`` (mm), rod
        density ``rho`` (kg/m^3), Young's modulus ``E`` (Pa), rod in-plane thickness ``h`` (mm)
        and width ``a`` (mm).
    t : array_like, optional
        Uniform output times in s, starting at 0 or a whole number of steps after it. Default: the
        paper's 121 points over 0.48 s.
    omega : float
        Crank angular velocity in rad/s (default 26.18).
    slider_mass : float
        Slider mass in kg (default 0.245).
    zeta : float
        Modal damping ratio of every mode, in [0, 1) (default 0.02; the paper gives none).
    n_elements : int
        Dyad elements in the rod (default 2, the paper's two dyads).
    slider : {"elastic", "kinematic"}
        ``"elastic"``: the slider mass sits on the rod end, whose axial motion is free;
        ``"kinematic"``: the slider follows rigid kinematics.
    initial_state : {"quasi-static", "undeformed"}
        ``"quasi-static"``: start from the elastic state balancing the ``t = 0`` inertial load (and
        its rate), so the stiff axial/slider mode is not rung up; ``"undeformed"``: zero elastic
        displacement and velocity at ``t = 0``.
    geometric_stiffness : bool
        Include the geometric (axial-load) stiffness of the rod (default True), from the axial
        force of the rigid-body motion (slider and rod inertia).
    rotating_frame : bool
        Include the centripetal term of the elastic field in the rod's rotating frame (the
        ``a_n`` of Eq. 1: a softening ``-omega_rod^2`` on every bending mode; default True). The
        paper drops it (Eq. 2).
    max_step : float
        Largest internal step in s (default 4e-3, the paper's output step; a coarser output grid
        is simulated on a refined grid and sampled).
    options : ModelOptions, optional
        Every model option above in one validated object (:class:`~flexmech_problems.ModelOptions`),
        instead of the keywords; a keyword that disagrees with it raises ``TypeError``.
    rod_thickness : array_like, shape (N, n_elements) or (n_elements,), optional
        A tapered (stepped) rod: one in-plane thickness in mm per rod element, from the crank pin
        to the slider pin, replacing ``X``'s ``h`` (the modes are then computed per design,
        :mod:`flexmech_problems.mechanics._tapered`). Default None: the uniform rod of ``X``.
        Supported with ``slider="kinematic"`` and ``geometric_stiffness=False`` (the paper's
        linear model); ``rod_mass`` is then ``rho L a mean(h_e)``.

    Returns
    -------
    Responses
        ``t`` (s); per design ``valid``, ``reason``; arrays (N, n_t) in SI: ``slider_position``
        (m), ``slider_velocity`` (m/s), ``slider_acceleration`` (m/s^2),
        ``rod_midpoint_deflection`` (m, transverse elastic displacement of the midpoint from the
        chord of the rod's ends), ``rod_midpoint_axial`` (m, longitudinal elastic displacement
        of the midpoint relative to the chord's midpoint), ``rod_midpoint`` (N, n_t, 2, m),
        ``crank_angle`` (rad), ``rod_axial_force`` (N, tension at the crank pin), natural
        frequencies (Hz) ``bending_frequencies`` (N, 2 n) and ``axial_frequencies``,
        ``rod_buckling_ratio`` (N,): the largest compression over the motion divided by the
        rod's buckling load, and ``rod_deflection_ratio`` (N,): the peak midpoint deflection
        divided by the rod's length. With ``geometric_stiffness`` a rod that buckles (ratio >= 1)
        is masked (``valid`` False): a linear model cannot follow it. In every model a rod whose
        deflection ratio exceeds 0.1 (the small-deformation range) is masked, and so is a
        design with a value outside the range the model can compute (e.g. ``l3 = 1e300`` mm).
        rod's buckling load. With ``geometric_stiffness`` a rod that buckles (ratio >= 1) is
        masked (``valid`` False): a linear model cannot follow it.
        Engineering responses (N,), SI: ``rod_mass`` (kg); ``rod_max_stress`` (Pa), the peak
        over the motion and along the rod of ``|P| / A + E (h / 2) |kappa|`` (axial force of
        the rigid-body motion plus bending, curvature from the element shape functions, see
        :mod:`flexmech_problems.mechanics.stress`; converged to ~0.8 / n_elements^2 relative,
        conservative); ``rod_stress_amplitude`` (Pa), the largest fully reversed amplitude
        ``(max_t sigma - min_t sigma) / 2`` at an outer fibre; ``rod_buckling_safety``,
        ``1 / rod_buckling_ratio``; ``rod_frequency_ratio``, the first bending frequency over the
        crank's rotation frequency ``omega / 2 pi``.
        A single design of shape (6,) gives arrays without the design axis.

    Warns
    -----
    ImplausibleInputWarning
        Once per call when a value lies far outside real links (E below 1e8 Pa, rho outside
        100-25,000 kg/m^3, lengths outside 1-10,000 mm, h or a outside 0.05-500 mm): most
        likely a unit slip, which the message names.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> r = fm.simulate_slider_crank([50, 350, 2660, 71e9, 1.5, 24])
    >>> r["slider_velocity"].shape
    (121,)
    >>> round(float(r["bending_frequencies"][0]), 1)   # first bending mode of the rod, Hz
    28.8
    """
    if options is not None:  # one object for every option (ModelOptions), or the keywords
        (omega, slider_mass, zeta, n_elements, slider, initial_state, geometric_stiffness, rotating_frame,
         max_step) = apply_options(options, dict(
            omega=omega, slider_mass=slider_mass, zeta=zeta, n_elements=n_elements, slider=slider,
            initial_state=initial_state, geometric_stiffness=geometric_stiffness, rotating_frame=rotating_frame,
            max_step=max_step), "simulate_slider_crank").values()
    x, single, grid, t, opts, valid, reason, xs = _prepare(
        X, t, omega=omega, slider_mass=slider_mass, zeta=zeta, n_elements=n_elements, slider=slider,
        initial_state=initial_state, geometric_stiffness=geometric_stiffness, rotating_frame=rotating_frame,
        max_step=max_step)
    geometric_stiffness = opts[6]
    if rod_thickness is None:
        def chunk(i):
            return _simulate_chunk(xs[i : i + _CHUNK], grid, *opts)
    else:  # a tapered rod: per-design modes (numpy path only)
        hs = check_rod_thickness(rod_thickness, xs.shape[0], opts[3], slider=slider,
                                 geometric_stiffness=geometric_stiffness)

        def chunk(i):
            return simulate_tapered_chunk(xs[i : i + _CHUNK], hs[i : i + _CHUNK], grid, *opts)
    # a design far outside real mechanisms can overflow (e.g. a crank fast enough for the
    # centripetal softening to exceed the rod's stiffness): its row is masked below as not
    # finite, and the other rows, computed independently, are unaffected
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        parts = [chunk(i) for i in range(0, xs.shape[0], _CHUNK)]
    buckles = np.concatenate([p.pop("_buckles") for p in parts]) & valid
    diverges = np.concatenate([p.pop("_diverges") for p in parts]) & buckles
    assembles = valid
    if geometric_stiffness:
        valid = valid & ~buckles
        reason = np.where(buckles, "rod buckles: its compressive axial force (slider and rod inertia) "
                          "reaches its buckling load; see rod_buckling_ratio", reason)
        reason = np.where(diverges, "rod diverges: its response grows without bound under its "
                          "oscillating axial force (a parametric instability below the static buckling "
                          "load)", reason)
    ratio = np.concatenate([p["rod_deflection_ratio"] for p in parts])
    valid, reason = too_deformed({"rod": ratio}, valid, reason)
    return finish(parts, t, valid, reason, x, single, assembles)


def slider_guide_rates(u, ud, udd, c3, s3, w3, al3):  # pragma: no mutate block (numba compiles it)
    """The slider's elastic x displacement ``s = u_L / cos(th3)`` and its first two rates.

    ``u, ud, udd``: the rod end's axial elastic displacement (m) and its rates; ``c3, s3``: the
    rod angle's cosine and sine; ``w3, al3``: its angular velocity (rad/s) and acceleration
    (rad/s^2). The rates of ``1 / cos(th3)`` are included. Plain arithmetic, so the numpy path
    calls it on arrays and the fused kernel compiles it for scalars: one formula for both.
    """
    f = 1.0 / c3
    fd = s3 * w3 / c3**2
    fdd = (c3 * w3**2 + s3 * al3) / c3**2 + 2.0 * s3**2 * w3**2 / c3**3
    return u * f, ud * f + u * fd, udd * f + 2 * ud * fd + u * fdd


_safety = buckling_safety  # 1 / ratio, +inf for a rod never in compression (shared with the tapered rod)


def _prepare(X, t, *, omega, slider_mass, zeta, n_elements, slider, initial_state, geometric_stiffness,
             rotating_frame, max_step, rod_thickness=None):
    """Checked inputs, internal grid and the rows masked before any simulation (shared with the
    fused kernel, so that both paths refuse and mask exactly the same designs)."""
    if rod_thickness is not None:
        # simulate_slider_crank handles a tapered rod itself (and passes None here); the fused
        # kernel, which reads this signature's options, has no tapered path
        raise ValueError("rod_thickness (a tapered rod) is simulated by simulate_slider_crank's numpy path "
                         "only; the fused kernel does not apply to it")
    x, single = as_design_array(X, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS)
    omega = check_in_range(omega, "omega", "rad/s", *NUMERIC_RANGE["rad/s"])
    m_s = check_positive_scalar(slider_mass, "slider_mass", "kg", allow_zero=True, upper=NUMERIC_RANGE["kg"][1])
    zeta = check_positive_scalar(zeta, "zeta", "-", allow_zero=True, upper=1.0)
    n_el = check_int(n_elements, "n_elements", 2, MAX_ELEMENTS, ELEMENTS_WHY)
    check_choice(slider, "slider", ("elastic", "kinematic"))
    check_choice(initial_state, "initial_state", ("quasi-static", "undeformed"))
    geometric_stiffness = check_bool(geometric_stiffness, "geometric_stiffness")
    rotating_frame = check_bool(rotating_frame, "rotating_frame")
    max_step = check_positive_scalar(max_step, "max_step", "s")
    t, dt, n_pre = check_time_grid(default_time_grid() if t is None else t)
    grid = internal_grid(dt, n_pre, t.size, max_step)
    warn_implausible(x, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS, stacklevel=4)

    # rows the model cannot compute at all are masked and simulated on a placeholder geometry
    computable, reason = numeric_range_mask(x, SLIDER_CRANK_VARIABLES, SLIDER_CRANK_UNITS)
    xs = np.where(computable[:, None], x, _PLACEHOLDER)
    valid = computable & (xs[:, 1] > xs[:, 0] * (1.0 + 1e-9))
    reason = np.where(computable & ~valid, "rod not longer than crank (l3 <= l2): the crank cannot turn fully",
                      reason)
    xs[~valid, 0] = 0.5 * xs[~valid, 1]  # placeholder geometry, overwritten by NaN below

    opts = (omega, m_s, zeta, n_el, slider, initial_state, geometric_stiffness, rotating_frame)
    return x, single, grid, t, opts, valid, reason, xs


def _simulate_chunk(x, grid, omega, m_s, zeta, n_el, slider, initial_state_kind, geometric_stiffness,
                    rotating_frame):
    # layout: time first, design last, (n_nodes, N) or (n_nodes, m, N), so that the compiled
    # propagator vectorises across designs
    l2, l3 = x[:, 0] * 1e-3, x[:, 1] * 1e-3
    rho, e_mod = x[:, 2], x[:, 3]
    area, inertia = rod_section(x[:, 4], x[:, 5])
    rho_a = rho * area
    rho_a_l = rho_a * l3
    n = x.shape[0]
    h = grid.h

    k = slider_crank_kinematics(l2, l3, omega, grid.times[:, None])  # (n_nodes, N)
    c3, s3 = k["c3"], k["s3"]
    a_ax, a_ay = k["aA"]
    a_t0 = -a_ax * s3 + a_ay * c3
    a_t1 = k["al3"] * l3
    a_a0 = a_ax * c3 + a_ay * s3
    a_a1 = -(k["w3"] ** 2) * l3

    bb = beam.bending_basis(n_el)
    w_b = np.sqrt(bb.eigenvalues[:, None] * (e_mod * inertia / (rho_a * l3**4)))
    g_b = -(a_t0[:, None, :] * bb.load[0][None, :, None] + a_t1[:, None, :] * bb.load[1][None, :, None])

    lm = beam.link_matrices(n_el)
    if slider == "elastic":
        # slider mass on the rod's axial end DOF. The guide makes the slider's x motion
        # s = u_L / cos(th3), so its kinetic energy is m_s u_L'^2 / (2 cos^2 th3): we keep its
        # cycle average m_s / sqrt(1 - (l2/l3)^2) in the (time-invariant) mass matrix, and the
        # exact virtual work of the slider's inertial force -m_s x_B'' in the load
        mu_s = m_s / rho_a_l
        mu_eff = mu_s / np.sqrt(1.0 - (l2 / l3) ** 2)
        lam_a, phi_a = beam.axial_modes_with_end_mass(n_el, mu_eff)  # (N, m_a), (N, n+1, m_a)
        p_a = np.einsum("ki,nim->kmn", lm.axial_load, phi_a)  # (2, m_a, N)
        end_a = phi_a[:, -1, :].T  # (m_a, N)
        g_a = -(a_a0[:, None, :] * p_a[0] + a_a1[:, None, :] * p_a[1]
                + (mu_s * k["a"] / c3)[:, None, :] * end_a)
        mid_a = ((lm.axial_at(0.5) @ phi_a) - 0.5 * phi_a[:, -1, :]).T  # relative to chord midpoint
        lam_a = lam_a.T
    else:
        ab = beam.axial_basis_fixed(n_el)
        lam_a = np.broadcast_to(ab.eigenvalues[:, None], (ab.eigenvalues.size, n))
        g_a = -(a_a0[:, None, :] * ab.load[0][None, :, None] + a_a1[:, None, :] * ab.load[1][None, :, None])
        end_a = None
        mid_a = np.broadcast_to(ab.midpoint[:, None], lam_a.shape)
    w_a = np.sqrt(lam_a * (e_mod * area / (rho_a * l3**2)))

    mb = w_b.shape[0]
    w_all = np.concatenate([w_b, w_a], axis=0)
    load = np.concatenate([g_b, g_a], axis=1)

    # axial force in the rod from rigid-body dynamics: the slider's inertia and the rod's own
    f_n = end_normal_force(rho_a_l, a_t0, a_t1)
    f_e = (-m_s * k["a"] + f_n * s3) / c3
    ncoef = axial_force_coefficients(rho_a_l, a_a0, a_a1, f_e)  # (n_nodes, 3, N)
    p = ncoef / (rho_a * l3**2)
    buckling_ratio, buckles = buckling(w_b, p, bb.geometric, check=geometric_stiffness)
    geo = bb.geometric if geometric_stiffness else None

    def solve(p_rod):
        coupling = link_coupling([(0, geo, without(p_rod, buckles), k["w3"] if rotating_frame else None)], mb, h)
        q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
        return propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)

    # The rod's elastic inertia also changes its axial force, but only through the pin force at
    # B times tan(th3) <= l2 / l3: a second pass with it (as the four-bar does) changes the
    # Exudyn comparison by less than 4e-4 (docs/validation.md), so it is left out here.
    q, qd, qdd = solve(p)
    diverges = np.zeros(n, dtype=bool)
    if geometric_stiffness:
        gone = diverged(q, DIVERGENCE_SCALE * l3) & ~buckles
        diverges = gone
        if gone.any():  # parametrically unstable under its axial force: masked, rerun bounded
            buckles = buckles | gone
            q, qd, qdd = solve(p)
    sel = grid.output_nodes  # output indices into the propagator's nodes
    q, qd, qdd = q[sel], qd[sel], qdd[sel]  # (n_t, m, N)
    node = slice(sel.start + 1, sel.stop + 1, sel.step)  # kinematics arrays start at t = -h

    qb, qa = q[:, :mb], q[:, mb:]
    defl = combine(bb.midpoint, qb)  # (n_t, N)
    # longitudinal: the axial field plus the second-order shortening of the bent rod
    shortening, slope_half = quadratic((bb.shortening, bb.slope_half), qb)
    u_lin = combine(mid_a, qa)
    axial_mid = u_lin + shortening / l3
    c3o, s3o = c3[node], s3[node]
    x_r, v_r, a_r = k["x"][node], k["v"][node], k["a"][node]
    if end_a is not None:
        # slider x displacement s = u_L / c3 and its rates, including the rate of 1/c3
        u = combine(end_a, qa)
        ud = combine(end_a, qd[:, mb:])
        udd = combine(end_a, qdd[:, mb:])
        s_el, sd_el, sdd_el = slider_guide_rates(u, ud, udd, c3o, s3o, k["w3"][node], k["al3"][node])
        u_end = u
    else:
        s_el = sd_el = sdd_el = u_end = 0.0
    # rod midpoint: rigid midpoint + chord-frame elastic displacement; the end moves along the
    # guide, so in the chord frame it is (u_L, -u_L tan th3) and the chord midpoint takes half
    th2 = k["th2"][node]  # (n_t, 1): the same for every design
    mx_r = 0.5 * (l2 * np.cos(th2) + x_r)
    my_r = 0.5 * l2 * np.sin(th2)
    u_m = u_lin + 0.5 * u_end - 0.5 * slope_half / l3
    w_m = defl - 0.5 * u_end * s3o / c3o
    freq = w_all.T / (2 * np.pi)
    stress = link_stress(qb, bb.shapes, n_el, l3, e_mod, x[:, 4] * 1e-3, area, ncoef[node])
    tr = np.transpose
    return {
        "rod_mass": link_mass(rho, area, l3),
        "rod_max_stress": stress["max_stress"],
        "rod_stress_amplitude": stress["stress_amplitude"],
        "rod_buckling_safety": _safety(buckling_ratio),
        "rod_frequency_ratio": freq[:, 0] / (omega / (2 * np.pi)),
        "slider_position": tr(x_r + s_el),
        "slider_velocity": tr(v_r + sd_el),
        "slider_acceleration": tr(a_r + sdd_el),
        "rod_midpoint_deflection": tr(defl),
        "rod_midpoint_axial": tr(axial_mid),
        "rod_midpoint": np.stack([tr(mx_r + c3o * u_m - s3o * w_m), tr(my_r + s3o * u_m + c3o * w_m)], -1),
        "crank_angle": tr(np.broadcast_to(th2, defl.shape)),
        "rod_axial_force": tr(ncoef[node, 0]),
        "bending_frequencies": freq[:, :mb],
        "axial_frequencies": freq[:, mb:],
        "rod_buckling_ratio": buckling_ratio,
        "rod_deflection_ratio": np.abs(defl).max(axis=0) / l3,
        "_buckles": buckles,
        "_diverges": diverges,
    }
