"""Closed-loop coupling of flexible links through their shared joints (batched over designs).

Each flexible link is simulated in its rigid-body *chord frame* (``_link.py``) with pinned-pinned
bending modes and fixed-fixed axial modes. In a closed loop the joints the links share are not
fixed in those frames: a joint moves when the links' chords change length, by

* the axial elongation ``delta = integral N / (E A) dx`` under the link's axial force, and
* the second-order shortening of the bent link, ``Delta = (1/2) integral w'^2 dx``
  (``q^T G_0 q / (2 L)`` in the link's modal coordinates, ``G_0`` its modal geometric matrix
  of a uniform force),

which the other links of the loop must follow as rigid-body motion of their chords. Every link
``j`` from joint ``s`` to joint ``e`` gives one equation for the joints' elastic displacements
``d`` (2 components each, global frame)::

    e_j . (d_e - d_s) = b_j,        b_j = delta_j - Delta_j

(a driven or ground pin has ``d = 0``). A kinematically determinate loop has as many links as
free joint coordinates: the four-bar's coupler and follower fix the two components of ``C``; the
six-bar's four flexible links fix ``C`` and ``E``. The joints' accelerations follow exactly from
the frames' rotation (``e' = omega n``, ``e'' = alpha n - omega^2 e``)::

    e_j . dd_j' = b_j' - omega_j n_j . dd_j
    e_j . dd_j'' = b_j'' - 2 omega_j n_j . dd_j' - (alpha_j n_j - omega_j^2 e_j) . dd_j

with ``dd_j = d_e - d_s``. The joints' motion then moves each link's chord as a rigid body
(linear interpolation ``(1 - x_hat) d_s + x_hat d_e``), whose acceleration adds to the rigid-body
inertial load of the link (``a_t0, a_t1, a_a0, a_a1`` of ``_link.py``) and to the joint forces.
Because ``Delta`` depends on the response, the coupled model is solved by a fixed-point
iteration over the whole run (module ``four_bar_coupled``); each pass is an exact modal
propagation.

The joint coordinates are condensed quasi-statically: their own dynamics are those of the links'
axial modes (kHz, above the loading by two decades), which the links' fixed-fixed axial modes
keep. ``docs/model.md`` compares this with the substructured model and gives the measured
accuracy and cost.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LoopLink", "chord_shortening", "chord_shortening_numpy", "joint_motion", "chord_acceleration",
           "COMPLIANCE_BAND", "compliance_time_scale", "compliance_rates"]

#: the joints' elastic compliance (the links' elongation under their elastic axial forces) moves
#: the joints with the response below ``COMPLIANCE_BAND`` times the highest first bending
#: frequency of the loop's links: its rates are taken from the elongation smoothed by a Gaussian
#: of ``sigma = 1 / (COMPLIANCE_BAND * omega_1)`` (``compliance_rates``), which passes 97 % of it
#: at ``omega_1``, 61 % at ``4 omega_1`` and 1 % at ``12 omega_1``. Why: the quasi-static joint
#: has no mass, so what it gives the upper bending modes (kHz) of an undamped run comes back
#: through the links' inertia and the fixed point diverges once the grid resolves them (measured:
#: unsmoothed it stops settling at 0.125 ms on FB1, FB2, SB1, SB2); with 4 it settles in 6-8
#: passes at every step from 4 ms down to 0.125 ms (docs/validation.md, section 6; 0.0625 ms
#: measured on FB3, SB1 and SB2 too)
COMPLIANCE_BAND = 4.0


@dataclass(frozen=True)
class LoopLink:
    """One flexible link of a closed loop: its joints and its chord frame over time.

    Parameters
    ----------
    start, end : int
        Indices of the joints at its start and end in the loop's joint list; ``-1`` for a pin
        that does not move elastically (a ground pivot or a rigid driven crank pin).
    c, s : ndarray, shape (n_nodes, N)
        Cosine and sine of the chord angle (rigid-body kinematics), per grid time and design.
    omega, alpha : ndarray, shape (n_nodes, N)
        The chord's angular velocity (rad/s) and acceleration (rad/s^2).
    """

    start: int
    end: int
    c: np.ndarray
    s: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray


def chord_shortening(g0, q, qd, qdd, length):
    """Second-order chord shortening ``Delta`` (m) of a bent link and its first two rates.

    Parameters
    ----------
    g0 : ndarray, shape (mb, mb)
        Modal geometric matrix of a uniform unit axial force (``integral phi_a' phi_b' dx_hat``).
    q, qd, qdd : ndarray, shape (n_t, mb, N)
        Bending modal coordinates (m) and their rates.
    length : ndarray, shape (N,)
        Link length in m.

    Returns
    -------
    tuple of ndarray, shape (n_t, N)
        ``Delta = q^T G q / (2 L)``, ``Delta' = q^T G q' / L`` and
        ``Delta'' = (q'^T G q' + q^T G q'') / L`` (m, m/s, m/s^2), summed in a fixed order so a
        design's result does not depend on its batch (compiled; :func:`chord_shortening_numpy`
        is the numpy reference, tests check they agree to rounding).
    """
    if _kernel is None:  # pragma: no cover - numba is a declared dependency
        return chord_shortening_numpy(g0, q, qd, qdd, length)
    c = np.ascontiguousarray
    shape = (q.shape[0], q.shape[2])
    d0, d1, d2 = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    _kernel(c(g0, dtype=float), c(q, dtype=float), c(qd, dtype=float), c(qdd, dtype=float), d0, d1, d2)
    return 0.5 * d0 / length, d1 / length, d2 / length


def chord_shortening_numpy(g0, q, qd, qdd, length):
    """Numpy reference of :func:`chord_shortening` (same arguments and results)."""
    mb = q.shape[1]
    d0 = np.zeros_like(q[:, 0])
    d1 = np.zeros_like(d0)
    d2 = np.zeros_like(d0)
    for a in range(mb):
        ga_q = np.zeros_like(d0)
        ga_qd = np.zeros_like(d0)
        ga_qdd = np.zeros_like(d0)
        for b in range(mb):
            gab = g0[a, b]
            if gab != 0.0:
                ga_q = ga_q + gab * q[:, b]
                ga_qd = ga_qd + gab * qd[:, b]
                ga_qdd = ga_qdd + gab * qdd[:, b]
        d0 = d0 + q[:, a] * ga_q
        d1 = d1 + q[:, a] * ga_qd
        d2 = d2 + qd[:, a] * ga_qd + q[:, a] * ga_qdd
    return 0.5 * d0 / length, d1 / length, d2 / length


def _shortening_py(g0, q, qd, qdd, d0, d1, d2):  # pragma: no mutate block (compiled by numba)
    # the same sums as chord_shortening_numpy, in the same order per design (design innermost
    # and contiguous, so the compiler vectorises across designs)
    n_t, mb, n = q.shape
    ga_q = np.empty(n)
    ga_qd = np.empty(n)
    ga_qdd = np.empty(n)
    for t in range(n_t):
        for a in range(mb):
            for j in range(n):
                ga_q[j] = 0.0
                ga_qd[j] = 0.0
                ga_qdd[j] = 0.0
            for b in range(mb):
                gab = g0[a, b]
                if gab == 0.0:
                    continue
                for j in range(n):
                    ga_q[j] += gab * q[t, b, j]
                    ga_qd[j] += gab * qd[t, b, j]
                    ga_qdd[j] += gab * qdd[t, b, j]
            for j in range(n):
                d0[t, j] += q[t, a, j] * ga_q[j]
                d1[t, j] += q[t, a, j] * ga_qd[j]
                d2[t, j] += qd[t, a, j] * ga_qd[j] + q[t, a, j] * ga_qdd[j]
    return 0


try:  # the compiled fast path; the numpy reference above gives the same numbers
    import numba as _numba
except ImportError:  # pragma: no cover - numba is a declared dependency
    _numba = None  # type: ignore[assignment]
_kernel = _numba.njit(cache=True)(_shortening_py) if _numba is not None else None


def _rows(links, n_joints, shape):
    """The loop's matrix ``A`` (..., n_links, 2 n_joints): row j is ``e_j`` at its end joint minus
    ``e_j`` at its start joint."""
    a = np.zeros(shape + (len(links), 2 * n_joints))
    for j, lk in enumerate(links):
        for joint, sign in ((lk.end, 1.0), (lk.start, -1.0)):
            if joint >= 0:
                a[..., j, 2 * joint] += sign * lk.c
                a[..., j, 2 * joint + 1] += sign * lk.s
    return a


def _relative(links, x):
    """``d_e - d_s`` per link, (..., n_links, 2), from joint displacements x (..., 2 n_joints)."""
    out = np.zeros(x.shape[:-1] + (len(links), 2))
    for j, lk in enumerate(links):
        if lk.end >= 0:
            out[..., j, :] += x[..., 2 * lk.end : 2 * lk.end + 2]
        if lk.start >= 0:
            out[..., j, :] -= x[..., 2 * lk.start : 2 * lk.start + 2]
    return out


def joint_motion(links, n_joints, b, bd, bdd):
    """Elastic displacement of the loop's joints, and its rates, from the links' chord changes.

    Parameters
    ----------
    links : sequence of LoopLink
        The loop's flexible links; as many as free joint coordinates (``2 * n_joints``).
    n_joints : int
        Number of joints that move elastically.
    b, bd, bdd : sequence of ndarray, shape (n_nodes, N)
        Per link: its chord's elongation ``delta - Delta`` (m) and its first two time rates.

    Returns
    -------
    d, dd, ddd : ndarray, shape (n_nodes, N, n_joints, 2)
        Joint displacements (m, global frame), velocities (m/s) and accelerations (m/s^2).
        A design whose loop is singular at some instant (a link pair aligned: transmission
        angle 0) gets NaN there; such a design does not assemble and is masked upstream.
    """
    if len(links) != 2 * n_joints:
        raise ValueError(f"a kinematically determinate loop needs one flexible link per free joint "
                         f"coordinate: {len(links)} links for {n_joints} joints (2 coordinates each)")
    shape = links[0].c.shape
    a = _rows(links, n_joints, shape)
    normals = [np.stack([-lk.s, lk.c], axis=-1) for lk in links]
    tangents = [np.stack([lk.c, lk.s], axis=-1) for lk in links]

    if n_joints == 1:  # one joint (a four-bar): Cramer's rule, elementwise (no per-matrix LAPACK call)
        det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_det = np.where(det != 0.0, 1.0 / det, np.nan)

        def solve(rhs):
            r0, r1 = rhs[..., 0], rhs[..., 1]
            return np.stack([(a[..., 1, 1] * r0 - a[..., 0, 1] * r1) * inv_det,
                             (a[..., 0, 0] * r1 - a[..., 1, 0] * r0) * inv_det], axis=-1)
    else:
        def solve(rhs):
            try:
                return np.linalg.solve(a, rhs[..., None])[..., 0]
            except np.linalg.LinAlgError:
                out = np.full(rhs.shape, np.nan)
                ok = np.abs(np.linalg.det(a)) > 0
                out[ok] = np.linalg.solve(a[ok], rhs[ok][..., None])[..., 0]
                return out

    x = solve(np.stack(b, axis=-1))
    rel = _relative(links, x)
    rhs = [bd[j] - links[j].omega * (normals[j] * rel[..., j, :]).sum(-1) for j in range(len(links))]
    xd = solve(np.stack(rhs, axis=-1))
    reld = _relative(links, xd)
    rhs = []
    for j, lk in enumerate(links):
        curv = lk.alpha[..., None] * normals[j] - (lk.omega**2)[..., None] * tangents[j]
        rhs.append(bdd[j] - 2 * lk.omega * (normals[j] * reld[..., j, :]).sum(-1)
                   - (curv * rel[..., j, :]).sum(-1))
    xdd = solve(np.stack(rhs, axis=-1))
    return (x.reshape(shape + (n_joints, 2)), xd.reshape(shape + (n_joints, 2)),
            xdd.reshape(shape + (n_joints, 2)))


def compliance_time_scale(first_bending):
    """The smoothing time scale (s) of the joints' compliance, per design.

    Parameters
    ----------
    first_bending : sequence of ndarray, shape (N,)
        Each flexible link's first bending angular frequency (rad/s).

    Returns
    -------
    ndarray, shape (N,)
        ``1 / (COMPLIANCE_BAND * max_j first_bending[j])`` in s.

    Examples
    --------
    >>> float(compliance_time_scale([np.array([100.0]), np.array([250.0])])[0])
    0.001
    """
    return 1.0 / (COMPLIANCE_BAND * np.max(np.stack(first_bending), axis=0))


def _smooth(values, sigma):
    """``values`` (n_t, N) smoothed along axis 0 by a Gaussian of ``sigma`` (N,) samples, per design.

    The kernel is cut at 4 sigma and normalised per design, and the edges repeat the end value;
    the shifts are summed in a fixed order with zero weight past a design's own radius, so that
    a design's result does not depend on its batch."""
    sigma = np.maximum(np.asarray(sigma, dtype=float), 1e-12)
    radius = np.ceil(4.0 * sigma).astype(np.int64)
    n_t = values.shape[0]
    big = min(int(radius.max()), n_t - 1)
    shifts = np.arange(-big, big + 1)
    weights = np.exp(-0.5 * (shifts[:, None] / sigma[None, :]) ** 2) * (np.abs(shifts)[:, None] <= radius[None, :])
    total = np.zeros_like(sigma)
    for w in weights:  # in order, not numpy's pairwise sum (whose grouping depends on the batch)
        total = total + w
    out = np.zeros_like(values)
    rows = np.arange(n_t)
    for i, k in enumerate(shifts):
        out = out + (weights[i] / total) * values[np.clip(rows + k, 0, n_t - 1)]
    return out


def compliance_rates(elastic_elongation, time_scale, h):
    """First two rates of the links' elastic elongation, smoothed on the compliance's time scale.

    Parameters
    ----------
    elastic_elongation : ndarray, shape (n_nodes, N)
        A link's elongation (m) under its axial force less that under the rigid-body one.
    time_scale : ndarray, shape (N,)
        :func:`compliance_time_scale` (s).
    h : float
        The grid's step (s).

    Returns
    -------
    tuple of ndarray, shape (n_nodes, N)
        The rates (m/s, m/s^2) of the smoothed elongation (2nd-order differences, as the
        rigid-body part's).

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 1001)[:, None]
    >>> r1, r2 = compliance_rates(t**2, np.array([1e-4]), 1e-3)
    >>> bool(np.allclose(r2[5:-5], 2.0))
    True
    """
    smooth = _smooth(elastic_elongation, time_scale / h)
    r1 = np.gradient(smooth, h, axis=0, edge_order=2)
    return r1, np.gradient(r1, h, axis=0, edge_order=2)


def chord_acceleration(link, ddd):
    """Acceleration of a link's chord moved rigidly by its joints, in the link's frame.

    The chord's points ``(1 - x_hat) d_s + x_hat d_e`` accelerate by ``a0 + a1 x_hat`` with
    ``a0 = d_s''`` and ``a1 = d_e'' - d_s''`` (global, exact: no frame terms), which this returns
    projected on the link's normal and axis.

    Parameters
    ----------
    link : LoopLink
    ddd : ndarray, shape (n_nodes, N, n_joints, 2)
        Joint accelerations from :func:`joint_motion` (m/s^2).

    Returns
    -------
    dict
        ``t0, t1`` (normal) and ``a0, a1`` (axial) coefficients in m/s^2, each (n_nodes, N), to
        add to the link's rigid-body ``a_t0, a_t1, a_a0, a_a1``.
    """
    zero = np.zeros(ddd.shape[:-2] + (2,))
    start = ddd[..., link.start, :] if link.start >= 0 else zero
    end = ddd[..., link.end, :] if link.end >= 0 else zero
    slope = end - start
    n = np.stack([-link.s, link.c], axis=-1)
    e = np.stack([link.c, link.s], axis=-1)
    return dict(t0=(start * n).sum(-1), t1=(slope * n).sum(-1),
                a0=(start * e).sum(-1), a1=(slope * e).sum(-1))
