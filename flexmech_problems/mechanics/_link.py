"""What every flexible link shares: its modal loads, axial force and the quasi-static start.

A link is described in its *chord frame*: origin at its start joint, axis ``e`` along the rigid
link towards its end joint, normal ``n = e`` turned by +90 degrees. A material point at
``x_hat = x / L`` of the rigid link accelerates with (Eq. 17's ``U_r''``)::

    a . n = a_t0 + a_t1 x_hat,      a_t0 = a_start . n,  a_t1 = alpha L
    a . e = a_a0 + a_a1 x_hat,      a_a0 = a_start . e,  a_a1 = -omega^2 L

(``omega``, ``alpha``: the link's angular velocity and acceleration). The elastic field is small
and superposed on this motion; its own relative acceleration is the only other term of Eq. (1)
kept in the inertia (the paper's Eq. 2). The normal, Coriolis and tangential terms of the elastic
field are dropped: they scale with ``omega_link^2 / omega_1^2`` and ``alpha_link / omega_1^2``
(below 0.3 % for the paper's designs), see ``docs/model.md``.
"""

from __future__ import annotations

import numpy as np

from .modal import Coupling

__all__ = [
    "end_normal_force",
    "axial_force_coefficients",
    "initial_state",
    "rate",
    "combine",
    "quadratic",
    "buckling",
    "link_coupling",
    "at_all_nodes",
    "extrapolated_to_all_nodes",
    "diverged",
    "without",
    "DIVERGENCE_SCALE",
    "SMALL_DEFORMATION",
    "too_deformed",
]

#: largest elastic midpoint deflection of a flexible link, as a fraction of its length, inside
#: the small-deformation range of the linear model. At w / L = 0.1 the first mode's end slope is
#: pi w / L = 0.31 rad: the small-rotation error (theta - sin theta) / theta = theta^2 / 6 is
#: 1.6 % and the second-order shortening (pi^2 / 4)(w / L)^2 is 2.5 % of L, the size of the
#: model's other neglected terms; beyond it the linear model no longer describes the link and
#: the design is masked (docs/model.md). Every design of the paper's slider-crank box stays
#: below it (at most 5.8 % in the paper's model, at the slenderest corner, 7 % in the full one);
#: the four-bar's paper model without geometric stiffness reaches tens of link lengths near its
#: resonances, which this mask removes.
SMALL_DEFORMATION = 0.10
#: modal amplitude, as a fraction of the link length, beyond which a response has diverged
#: (a parametric instability under the axial force: see diverged)
DIVERGENCE_SCALE = 0.05

# derivative at u = 0 of the cubic through u = -1, 0, 1, 2 (one-sided, third order)
_D0 = np.array([-2.0, -3.0, 6.0, -1.0]) / 6.0


def end_normal_force(rho_a_l, a_t0, a_t1):
    """Normal force at the end joint (N) that balances the link's moment about its start pin.

    ``L (e x F_end) = integral rho A s a_t(s) ds`` gives ``F_end . n = rho A L (a_t0/2 + a_t1/3)``.
    """
    return rho_a_l * (0.5 * a_t0 + a_t1 / 3.0)


def axial_force_coefficients(rho_a_l, a_a0, a_a1, f_end_e):
    """Tension ``N(x_hat) = n0 + n1 x_hat + n2 x_hat^2`` (N) of a link from rigid-body dynamics.

    ``f_end_e`` is the axial component (along ``e``) of the force the end joint applies to the link.
    The segment ``[x, L]`` gives ``N(x) = F_end . e - rho A integral_x^L a_a ds``.
    """
    n1 = rho_a_l * a_a0
    n2 = 0.5 * rho_a_l * a_a1
    n0 = f_end_e - n1 - n2
    return np.stack([n0, n1, n2], axis=-2)  # (..., 3, N): coefficient before the design axis


def combine(coeffs, modal):
    """``sum_i coeffs[i] * modal[:, i]`` for modal states (n_t, m, N), in a fixed order.

    An explicit sum (rather than BLAS) so a design's result does not depend on the batch it was
    simulated in: a population evaluates bit for bit like its rows one by one.
    """
    acc = coeffs[0] * modal[:, 0]
    for i in range(1, modal.shape[1]):
        acc = acc + coeffs[i] * modal[:, i]
    return acc


def quadratic(forms, modal):
    """``[sum_ab F[a, b] q_a q_b for F in forms]`` for modal states (n_t, m, N), fixed order.

    The forms are symmetric: each product ``q_a q_b`` (a <= b) is formed once and shared.
    """
    m = modal.shape[1]
    acc = [np.zeros_like(modal[:, 0]) for _ in forms]
    for a in range(m):
        for b in range(a, m):
            prod = modal[:, a] * modal[:, b]
            for i, f in enumerate(forms):
                c = f[a, b] if a == b else f[a, b] + f[b, a]
                if c != 0.0:
                    acc[i] = acc[i] + c * prod
    return acc


def buckling(omega_b, p, g, check=True):
    """Compressive load ratio and whether the link buckles under its rigid-body axial force.

    Parameters
    ----------
    omega_b : ndarray (mb, N)
        Bending circular frequencies (rad/s) without axial load.
    p : ndarray (n_nodes, 3, N)
        Axial-force coefficients divided by ``rho A L^2`` (see :func:`axial_force_coefficients`).
    g : ndarray (3, mb, mb)
        Modal geometric stiffness matrices.

    Returns
    -------
    ratio : ndarray (N,)
        Largest compressive load over the motion relative to the link's first buckling load, from
        the first mode's Rayleigh quotient (for a uniform force: ``P / P_Euler`` of the mesh).
    buckles : ndarray of bool (N,)
        Whether the modal stiffness ``diag(omega^2) + sum_j p_j G_j`` loses positive definiteness
        at the instant of largest compression (checked with all bending modes); all False
        when ``check`` is False (a model without geometric stiffness cannot buckle).
    """
    quotient = np.einsum("tjn,j->tn", p, g[:, 0, 0]) / omega_b[0] ** 2  # (n_nodes, N)
    worst = np.argmin(quotient, axis=0)
    ratio = np.maximum(-quotient[worst, np.arange(p.shape[2])], 0.0)
    if not check:
        return ratio, np.zeros(ratio.shape, dtype=bool)
    pw = p[worst, :, np.arange(p.shape[2])]  # (N, 3)
    k = np.einsum("nj,jab->nab", pw, g)
    idx = np.arange(g.shape[1])
    k[:, idx, idx] += (omega_b**2).T
    lowest = np.full(k.shape[0], np.nan)
    finite = np.isfinite(k).all(axis=(1, 2))  # an overflowed row is masked later as not finite
    lowest[finite] = np.linalg.eigvalsh(k[finite])[:, 0]
    return ratio, (lowest <= 0.0) | (ratio >= 1.0)


def link_coupling(links, mb, h):
    """Assemble the modal coupling of several links, or ``None`` when it is empty.

    ``links`` is a list of ``(offset, geometric, p, angular_velocity)``, one per link: where its
    ``mb`` bending modes start in the modal vector; its modal geometric matrices (3, mb, mb) and
    axial-force coefficients ``N / (rho A L^2)`` (n_nodes, 3, N), or ``None`` to leave geometric
    stiffness out; and its angular velocity (n_nodes, N) for the centripetal term of the elastic
    field (``-omega^2`` on every mass-normalised bending mode), or ``None``.
    """
    ps, gs, offs = [], [], []
    for offset, geometric, p, w in links:
        if geometric is not None:
            ps.append(p)
            gs.append(geometric)
            offs += [offset] * geometric.shape[0]
        if w is not None:
            ps.append(-(w**2)[:, None, :])
            gs.append(np.eye(mb)[None])
            offs.append(offset)
    if not ps:
        return None
    p = np.concatenate(ps, axis=1)
    return Coupling(p, rate(p, h), np.concatenate(gs), np.array(offs, dtype=np.int64))


def at_all_nodes(values):
    """Extend per-output-node values (n_out, ...) to the grid's nodes (n_out + 2, ...).

    The propagator's outputs are the grid times ``0 .. (n_out - 1) h``; the grid also has one
    node before and one after, which take their neighbours' values.
    """
    return np.concatenate([values[:1], values, values[-1:]], axis=0)


def extrapolated_to_all_nodes(values):
    """Extend per-output-node values (n_out, ...) to the grid's nodes (n_out + 2, ...) by the
    quadratic through the three nearest outputs (n_out >= 3).

    The coupled models' differenced signals (the elastic part of the axial forces, hence of the
    coupling's rate, and the chord shortening in the joints' rates) need it: with
    :func:`at_all_nodes`'s repeated value the central difference at the first and last output
    is one-sided, an end error of one step that made the undamped elastic energy balance over
    the whole run fall only as h (docs/validation.md, section 6).
    """
    first = 3.0 * values[0] - 3.0 * values[1] + values[2]
    last = 3.0 * values[-1] - 3.0 * values[-2] + values[-3]
    return np.concatenate([first[None], values, last[None]], axis=0)


def diverged(q, scale):
    """Designs whose modal response is not finite or exceeds ``scale`` (m): the linear model has
    left its small-deformation range (a link that buckles under its dynamic axial force)."""
    with np.errstate(invalid="ignore", over="ignore"):
        peak = np.abs(q).max(axis=(0, 1))
    return ~np.isfinite(peak) | (peak > scale)


def too_deformed(ratios, valid, reason):
    """Mask the designs whose peak deflection ratio leaves the small-deformation range.

    ``ratios`` maps a link's name to its peak ``|midpoint deflection| / length`` (N,). Returns the
    updated ``(valid, reason)``; the reason names the link, its peak deflection in % of its
    length and the limit (:data:`SMALL_DEFORMATION`). Non-finite ratios are masked too.
    """
    valid = valid.copy()
    reason = reason.copy()
    for name, ratio in ratios.items():
        with np.errstate(invalid="ignore"):
            bad = valid & ~(ratio <= SMALL_DEFORMATION)
        for i in np.flatnonzero(bad):  # only the masked rows: no loop in the hot path
            if not np.isfinite(ratio[i]):
                reason[i] = (f"the {name}'s response grows without bound (it is not finite): the design "
                             "lies far outside the range of the linear model")
                continue
            reason[i] = (f"the {name} deflects by {100 * ratio[i]:.3g} % of its length (peak midpoint "
                         f"deflection), beyond the small-deformation range of the linear model "
                         f"({100 * SMALL_DEFORMATION:g} %); see {name}_deflection_ratio")
        valid &= ~bad
    return valid, reason


def without(p, mask):
    """Axial-force coefficients (n_nodes, 3, N) with the designs in ``mask`` set to zero: a design
    that buckles is masked anyway, and without its axial force its response stays bounded."""
    return np.where(mask, 0.0, p) if mask.any() else p


def rate(values, h):
    """Time derivative along axis 0 of samples on a uniform grid of step ``h`` (2nd order)."""
    return np.gradient(values, h, axis=0, edge_order=2)


def initial_state(kind, omega, load, coupling: Coupling | None, h):
    """Modal state (m, N) at ``t = 0`` (grid index 1): zero, or the quasi-static balance and rate.

    ``"quasi-static"`` solves ``(diag(omega^2) + C(0)) q0 = g(0)`` and
    ``(diag(omega^2) + C(0)) q0' = g'(0) - C'(0) q0``, so that no mode, the stiff axial one
    included, starts out of equilibrium with the load.
    """
    if kind == "undeformed":
        z = np.zeros_like(omega)
        return z, z.copy()
    # explicit sums (not BLAS), so that each design's start does not depend on the batch size
    gdot = (_D0[0] * load[0] + _D0[1] * load[1] + _D0[2] * load[2] + _D0[3] * load[3]) / h
    if coupling is None:
        return load[1] / omega**2, gdot / omega**2
    m = omega.shape[0]
    a = coupling.matrix(1, m)
    idx = np.arange(m)
    a[:, idx, idx] += omega.T**2
    q0 = _solve_rows(a, load[1].T)
    rhs = gdot.T - (coupling.matrix(1, m, rates=True) * q0[:, None, :]).sum(axis=-1)
    qd0 = _solve_rows(a, rhs)
    return np.ascontiguousarray(q0.T), np.ascontiguousarray(qd0.T)


def _solve_rows(a, b):
    """``solve(a[n], b[n])`` for every design ``n``; NaN (masked later) where a row is singular or
    not finite, so that one degenerate design never fails its whole batch."""
    try:
        return np.linalg.solve(a, b[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(b.shape, np.nan)
        for n in range(a.shape[0]):  # only after a failure: a design far outside real mechanisms
            try:
                out[n] = np.linalg.solve(a[n], b[n])
            except np.linalg.LinAlgError:
                pass
        return out


def buckling_safety(ratio):
    """Buckling safety factor ``1 / ratio`` (+inf for a link never in compression)."""
    with np.errstate(divide="ignore"):
        return np.where(ratio > 0, 1.0 / np.maximum(ratio, 1e-300), np.inf)
