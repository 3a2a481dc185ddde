"""A slider-crank rod whose thickness varies per element (a tapered, stepped rod).

:func:`simulate_slider_crank` shares one nondimensional modal basis between every design because
a uniform rod's modes do not depend on its section (``beam.py``). A rod with one thickness
``h_e`` per element breaks that: its mass and stiffness matrices are
``M = rho L sum_e A_e M_e`` and ``K = E / L^3 sum_e I_e K_e`` (``A_e = h_e a``,
``I_e = a h_e^3 / 12``, ``M_e``, ``K_e`` the nondimensional element matrices), so each design
gets its own modes, from one batched generalised eigenproblem (a Cholesky factor of ``M``, as
:func:`beam.axial_modes_with_end_mass` does). Everything else is the uniform rod's model, with
the element sums in place of the uniform factors: the inertial load ``-rho A(x) a(x)`` per
element, the rigid-body axial force ``N(x)`` piecewise quadratic (one set of coefficients per
element, exact for a piecewise-constant section), the stress with each point's own thickness and
area, the mass ``rho L mean(A_e)``.

Scope (checked by :func:`check_rod_thickness`): the kinematic slider and no geometric
stiffness, i.e. the paper's linear model (``PAPER_MODEL``); the rotating-frame term is
supported. With a uniform thickness the results equal the uniform rod's to rounding
(``tests/mechanics/test_tapered.py``: 1e-12 relative); the first bending frequency of a stepped
rod is checked against an independent Rayleigh-Ritz sine-series solution.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import beam
from ._link import buckling_safety as _safety
from ._link import combine, initial_state, link_coupling
from .modal import propagate_fast
from .stress import curvature_rows

__all__ = ["check_rod_thickness", "element_matrices", "tapered_bending_modes", "simulate_tapered_chunk"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def check_rod_thickness(rod_thickness, n_rows, n_elements, *, slider, geometric_stiffness):
    """The per-element rod thickness as an (N, n_elements) float array in mm, checked.

    Raises ``ValueError`` naming the parameter, its value and what is allowed: a shape that does
    not match ``(N, n_elements)`` or ``(n_elements,)``, a value not finite or outside
    0.05-500 mm, or a model option the tapered rod does not support.
    """
    if slider != "kinematic" or geometric_stiffness:
        raise ValueError(
            "rod_thickness (a per-element rod thickness) is supported with slider='kinematic' and "
            f"geometric_stiffness=False (the paper's linear model); got slider={slider!r}, "
            f"geometric_stiffness={geometric_stiffness!r}")
    try:
        h = np.asarray(rod_thickness, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"rod_thickness must be a real array of thicknesses in mm; got {rod_thickness!r}") from None
    if h.ndim == 1:
        h = np.broadcast_to(h, (n_rows, h.size))
    if h.ndim != 2 or h.shape != (n_rows, n_elements):
        raise ValueError(
            f"rod_thickness must have shape ({n_rows}, {n_elements}) or ({n_elements},): one thickness "
            f"(mm) per rod element and design, with n_elements = {n_elements}; got shape {np.shape(rod_thickness)}")
    bad = ~(np.isfinite(h) & (h >= 0.05) & (h <= 500.0))
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise ValueError(f"rod_thickness[{i}, {j}] = {float(h[i, j])!r} mm: every element thickness must be finite "
                         "and in [0.05, 500] mm")
    return np.ascontiguousarray(h)


@lru_cache(maxsize=64)
def element_matrices(n_elements: int):
    """Nondimensional matrices of each element of a link of ``n_elements``, in the link's DOFs.

    Returns a dict of arrays with a leading element axis (their sums over it are
    :func:`beam.link_matrices`'s): ``mass``, ``stiffness`` (n, nb, nb); ``geometric``
    (n, 3, nb, nb); ``bending_load`` (n, 2, nb); ``axial_mass``, ``axial_stiffness`` (n, na, na);
    ``axial_load`` (n, 2, na); ``moments`` (n, 3): ``int x_hat^k`` over each element, k = 0..2.
    """
    n = int(n_elements)
    le = 1.0 / n
    ax, tr = beam.element_shape_functions(_GAUSS_X, le)
    phi, dphi, ddphi = tr
    nb, na = 2 * (n + 1), n + 1
    out = {k: np.zeros((n,) + s) for k, s in (("mass", (nb, nb)), ("stiffness", (nb, nb)),
                                                ("geometric", (3, nb, nb)), ("bending_load", (2, nb)),
                                                ("axial_mass", (na, na)), ("axial_stiffness", (na, na)),
                                                ("axial_load", (2, na)))}
    dax = np.array([-1.0, 1.0]) / le
    w = _GAUSS_W * le
    for e in range(n):
        xg = (e + _GAUSS_X) * le
        sl = slice(2 * e, 2 * e + 4)
        sa = slice(e, e + 2)
        out["mass"][e][sl, sl] = np.einsum("g,gi,gj->ij", w, phi, phi)
        out["stiffness"][e][sl, sl] = np.einsum("g,gi,gj->ij", w, ddphi, ddphi)
        for k in range(3):
            out["geometric"][e, k][sl, sl] = np.einsum("g,gi,gj->ij", w * xg**k, dphi, dphi)
        for k in range(2):
            out["bending_load"][e, k, sl] = np.einsum("g,gi->i", w * xg**k, phi)
            out["axial_load"][e, k, sa] = np.einsum("g,gi->i", w * xg**k, ax)
        out["axial_mass"][e][sa, sa] = np.einsum("g,gi,gj->ij", w, ax, ax)
        out["axial_stiffness"][e][sa, sa] = np.outer(dax, dax) * le
    a, b = np.arange(n) * le, np.arange(1, n + 1) * le
    out["moments"] = np.stack([b - a, (b**2 - a**2) / 2, (b**3 - a**3) / 3], axis=-1)
    for v in out.values():
        v.setflags(write=False)
    return out


def _generalised_modes(m, k):
    """Batched ``K v = lam M v`` (symmetric, M positive definite): ``(lam (N, f), v (N, f, f))``,
    ``v`` mass-normalised, eigenvalues ascending."""
    chol = np.linalg.cholesky(m)
    linv = np.linalg.inv(chol)
    a = linv @ k @ np.swapaxes(linv, -1, -2)
    a = 0.5 * (a + np.swapaxes(a, -1, -2))  # symmetric to rounding: eigh reads one triangle
    vals, y = np.linalg.eigh(a)
    return vals, np.swapaxes(linv, -1, -2) @ y


def tapered_bending_modes(r_area, r_inertia):
    """Pinned-pinned bending modes of rods with per-element area and inertia ratios.

    Parameters
    ----------
    r_area, r_inertia : ndarray, shape (N, n_elements)
        ``A_e / A_ref`` and ``I_e / I_ref`` (dimensionless).

    Returns
    -------
    eigenvalues : ndarray, shape (N, 2 n_elements)
        Nondimensional; ``omega^2 = eigenvalues * E I_ref / (rho A_ref L^4)``.
    shapes : ndarray, shape (N, 2 (n_elements + 1), 2 n_elements)
        Mass-normalised with respect to ``sum_e r_area_e M_e`` (zero rows at the pinned DOFs).
    """
    n_el = r_area.shape[1]
    em = element_matrices(n_el)
    nb = 2 * (n_el + 1)
    free = np.setdiff1d(np.arange(nb), [0, nb - 2])
    mf = em["mass"][:, free][:, :, free]
    kf = em["stiffness"][:, free][:, :, free]
    f = mf.shape[1]
    m = (r_area @ mf.reshape(n_el, -1)).reshape(-1, f, f)
    k = (r_inertia @ kf.reshape(n_el, -1)).reshape(-1, f, f)
    vals, vecs = _generalised_modes(m, k)
    shapes = np.zeros((r_area.shape[0], nb, vals.shape[1]))
    shapes[:, free] = vecs
    return vals, shapes


def _axial_modes_fixed(r_area):
    """Axial modes with both ends held, per design (kinematic slider): (N, n-1), (N, na, n-1)."""
    n_el = r_area.shape[1]
    em = element_matrices(n_el)
    na = n_el + 1
    free = np.arange(1, na - 1)
    m = np.einsum("ne,eij->nij", r_area, em["axial_mass"][:, free][:, :, free])
    k = np.einsum("ne,eij->nij", r_area, em["axial_stiffness"][:, free][:, :, free])
    vals, vecs = _generalised_modes(m, k)
    shapes = np.zeros((r_area.shape[0], na, vals.shape[1]))
    shapes[:, free] = vecs
    return vals, shapes


def _quadratic(forms, modal):
    """``[sum_ab F[n, a, b] q_a q_b]`` for per-design forms (N, m, m) and states (n_t, m, N).

    Each design's value is reduced over its own modes only (einsum's fixed loop order), so it
    does not depend on the batch it is simulated in."""
    return [np.einsum("tan,nab,tbn->tn", modal, f, modal) for f in forms]


def _element_axial_force(rho_l, area_e, a_a0, a_a1, f_end_e, moments):
    """Tension per element ``N_e(x_hat) = c0 + c1 x_hat + c2 x_hat^2`` (N), shape (n_nodes, n, 3, N).

    ``N(x) = F_end . e - rho L int_x^1 A(s) (a_a0 + a_a1 s) ds`` with ``A`` constant per element
    (``rho_l``: ``rho L`` (N,); ``area_e`` (N, n)); ``moments`` (n, 3) from :func:`element_matrices`.
    """
    n = area_e.shape[1]
    b = np.arange(1, n + 1) / n  # element ends
    ra = (rho_l[:, None] * area_e).T  # (n, N)
    # force of the elements beyond e: sum_{e' > e} rho L A_e' (a_a0 int 1 + a_a1 int s)
    per = ra[None] * (a_a0[:, None, :] * moments[None, :, 0, None] + a_a1[:, None, :] * moments[None, :, 1, None])
    beyond = np.cumsum(per[:, ::-1], axis=1)[:, ::-1] - per  # (n_nodes, n, N)
    c1 = ra[None] * a_a0[:, None, :]
    c2 = 0.5 * ra[None] * a_a1[:, None, :]
    c0 = f_end_e[:, None, :] - beyond - c1 * b[None, :, None] - c2 * b[None, :, None] ** 2
    return np.stack([c0, c1, c2], axis=2)


def simulate_tapered_chunk(x, h_el, grid, omega, m_s, zeta, n_el, slider, initial_state_kind, geometric_stiffness,
                           rotating_frame):
    """The slider-crank chunk of ``slider_crank._simulate_chunk`` for per-element thicknesses.

    ``x`` (N, 6) paper units (its ``h`` column is not used), ``h_el`` (N, n_el) in mm; the other
    arguments as ``_simulate_chunk``'s (kinematic slider, no geometric stiffness). Returns the
    same dict of arrays.
    """
    from .kinematics import slider_crank_kinematics

    l2, l3 = x[:, 0] * 1e-3, x[:, 1] * 1e-3
    rho, e_mod = x[:, 2], x[:, 3]
    width = x[:, 5] * 1e-3
    h_m = h_el * 1e-3
    area_e = h_m * width[:, None]  # (N, n)
    inertia_e = width[:, None] * h_m**3 / 12.0
    area_ref = area_e.mean(axis=1)
    inertia_ref = inertia_e.mean(axis=1)
    rho_a = rho * area_ref
    n = x.shape[0]
    h = grid.h
    em = element_matrices(n_el)

    k = slider_crank_kinematics(l2, l3, omega, grid.times[:, None])
    c3, s3 = k["c3"], k["s3"]
    a_ax, a_ay = k["aA"]
    a_t0 = -a_ax * s3 + a_ay * c3
    a_t1 = k["al3"] * l3
    a_a0 = a_ax * c3 + a_ay * s3
    a_a1 = -(k["w3"] ** 2) * l3

    r_area = area_e / area_ref[:, None]
    lam_b, shapes = tapered_bending_modes(r_area, inertia_e / inertia_ref[:, None])
    w_b = np.sqrt(lam_b.T * (e_mod * inertia_ref / (rho_a * l3**4)))  # (mb, N)
    bload = np.einsum("ne,eki->nki", r_area, em["bending_load"])  # (N, 2, nb)
    load_b = np.einsum("nki,nim->kmn", bload, shapes)  # (2, m, N)
    g_b = -(a_t0[:, None, :] * load_b[0][None] + a_t1[:, None, :] * load_b[1][None])

    lam_a, shapes_a = _axial_modes_fixed(r_area)
    aload = np.einsum("ne,eki->nki", r_area, em["axial_load"])
    load_a = np.einsum("nki,nim->kmn", aload, shapes_a)
    g_a = -(a_a0[:, None, :] * load_a[0][None] + a_a1[:, None, :] * load_a[1][None])
    lm = beam.link_matrices(n_el)
    mid_a = (lm.axial_at(0.5) @ shapes_a).T  # (m_a, N)
    w_a = np.sqrt(lam_a.T * (e_mod / (rho * l3**2)))

    mb = w_b.shape[0]
    w_all = np.concatenate([w_b, w_a], axis=0)
    load = np.concatenate([g_b, g_a], axis=1)

    # rigid-body axial force, per element: the slider's inertia and the rod's own
    mom = em["moments"]
    rho_l = rho * l3
    f_n = rho_l * ((area_e @ mom[:, 1])[None] * a_t0 + (area_e @ mom[:, 2])[None] * a_t1)
    f_e = (-m_s * k["a"] + f_n * s3) / c3
    coef = _element_axial_force(rho_l, area_e, a_a0, a_a1, f_e, mom)  # (n_nodes, n, 3, N)
    # first-mode Rayleigh quotient of the compression (buckling ratio, reported; the model has no
    # geometric stiffness here): sum_e sum_j c_ej phi1^T G_ej phi1 / (rho A_ref L^2 omega_1^2)
    phi1 = shapes[:, :, 0]
    g00 = np.einsum("ni,ekij,nj->ekn", phi1, em["geometric"], phi1)  # (n, 3, N)
    quotient = np.einsum("tejn,ejn->tn", coef, g00) / (rho_a * l3**2) / w_b[0] ** 2
    buckling_ratio = np.maximum(-quotient.min(axis=0), 0.0)
    buckles = np.zeros(n, dtype=bool)

    coupling = link_coupling([(0, None, None, k["w3"] if rotating_frame else None)], mb, h)
    q0, qd0 = initial_state(initial_state_kind, w_all, load, coupling, h)
    q, qd, qdd = propagate_fast(w_all, zeta, h, load, q0, qd0, coupling)
    sel = grid.output_nodes
    q = q[sel]
    node = slice(sel.start + 1, sel.stop + 1, sel.step)

    qb, qa = q[:, :mb], q[:, mb:]
    mid_b = np.einsum("i,nim->mn", lm.bending_at(0.5), shapes)  # (mb, N)
    defl = combine(mid_b, qb)
    from .beam import _slope_square_integral

    s_half_hat = _slope_square_integral(n_el, 0.5)
    st = np.swapaxes(shapes, 1, 2)
    s_half = st @ s_half_hat @ shapes  # (N, mb, mb) quadratic forms per design
    s_full = st @ lm.geometric[0] @ shapes
    shortening, slope_half = _quadratic((-0.5 * s_half + 0.25 * s_full, s_half), qb)
    u_lin = combine(mid_a, qa)
    axial_mid = u_lin + shortening / l3
    c3o, s3o = c3[node], s3[node]
    x_r, v_r, a_r = k["x"][node], k["v"][node], k["a"][node]
    th2 = k["th2"][node]
    mx_r = 0.5 * (l2 * np.cos(th2) + x_r)
    my_r = 0.5 * l2 * np.sin(th2)
    u_m = u_lin - 0.5 * slope_half / l3
    w_m = defl
    freq = w_all.T / (2 * np.pi)
    stress = _stress(qb, shapes, n_el, l3, e_mod, h_m, area_e, coef[node])
    tr = np.transpose
    return {
        "rod_mass": rho * area_ref * l3,
        "rod_max_stress": stress["max_stress"],
        "rod_stress_amplitude": stress["stress_amplitude"],
        "rod_buckling_safety": _safety(buckling_ratio),
        "rod_frequency_ratio": freq[:, 0] / (omega / (2 * np.pi)),
        "slider_position": tr(x_r),
        "slider_velocity": tr(v_r),
        "slider_acceleration": tr(a_r),
        "rod_midpoint_deflection": tr(defl),
        "rod_midpoint_axial": tr(axial_mid),
        "rod_midpoint": np.stack([tr(mx_r + c3o * u_m - s3o * w_m), tr(my_r + s3o * u_m + c3o * w_m)], -1),
        "crank_angle": tr(np.broadcast_to(th2, defl.shape)),
        "rod_axial_force": tr(coef[node, 0, 0]),
        "bending_frequencies": freq[:, :mb],
        "axial_frequencies": freq[:, mb:],
        "rod_buckling_ratio": buckling_ratio,
        "rod_deflection_ratio": np.abs(defl).max(axis=0) / l3,
        "_buckles": buckles,
        "_diverges": np.zeros(n, dtype=bool),
    }


def _stress(qb, shapes, n_el, length, e_mod, h_e, area_e, coef):
    """Peak and alternating outer-fibre stress (Pa) of a stepped rod, as :func:`stress.link_stress`
    with each sample point's own element thickness, area and axial-force coefficients."""
    from .stress import POINTS_PER_ELEMENT

    x_hat, rows = curvature_rows(int(n_el), POINTS_PER_ELEMENT)
    elem = np.repeat(np.arange(n_el), POINTS_PER_ELEMENT)  # element of each sample point
    cm = np.einsum("pi,nim->mpn", rows, shapes)  # (mb, n_pts, N)
    bending = cm[None, 0] * qb[:, None, 0, :]
    tmp = np.empty_like(bending)
    for i in range(1, qb.shape[1]):  # in place, a fixed order over the modes
        np.multiply(cm[None, i], qb[:, None, i, :], out=tmp)
        bending += tmp
    bending *= (e_mod * 0.5 * h_e[:, elem].T / length**2)[None]
    xh = x_hat[None, :, None]
    c = coef[:, elem]  # (n_t, n_pts, 3, N)
    axial = (c[:, :, 0] + (c[:, :, 1] + c[:, :, 2] * xh) * xh) / area_e[:, elem].T[None]
    upper = axial + bending
    lower = axial - bending
    amp = np.maximum(np.ptp(upper, axis=0), np.ptp(lower, axis=0)).max(axis=0) / 2
    peak = np.maximum(np.abs(upper), np.abs(lower))
    return {"max_stress": peak.max(axis=(0, 1)), "stress_amplitude": amp}
