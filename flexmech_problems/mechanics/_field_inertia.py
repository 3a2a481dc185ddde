"""The elastic field's inertia in a link's joint forces, consistent with its kinetic energy.

A flexible link of the coupled model moves as (chord frame of ``_link.py``, rigid ``e``, ``n``;
``x_hat`` the material point's place on the rigid link)::

    r = r_s + d_s + x_hat (L e + dd) + (u + u2) e + w n,    dd = d_e - d_s,

with the joints' elastic displacements ``d``, the axial modes ``u``, the bent link's second-order
axial shift relative to its chord ``u2 = (x_hat S(1) - S(x_hat)) / (2 L)``,
``S(x_hat) = int_0^x_hat (dw/dx_hat)^2``, and the bending field ``w``. The joint forces that
make the work of the driving torque equal the change of the kinetic energy of this field plus
its strain energy (docs/validation.md, section 6, "Whole-mechanism balance") are the
resultant ``int a dm`` and the moment about the start pin ``int (r - r_s) x a dm`` of its exact
acceleration ``a``. The coupled model's fixed point assembles the rigid-body part, the chords'
elastic motion and the bending field's own acceleration ``w'' n`` (the links' elastic
transverse inertia); this module adds what that leaves out, all first order in the elastic
field or second order where the balance needs them (measured there):

* the frame terms of the elastic field: ``(-omega^2 w + 2 omega u' + alpha u) n`` and
  ``(u'' - omega^2 u - 2 omega w' - alpha w) e`` (``u`` with ``u2``);
* the moment of the axial inertia about the bent shape, ``-int w a_e dm`` (the lever arm
  ``x_hat L e + w n``), with ``a_e`` the rigid link's axial acceleration and the bending field's
  Coriolis and tangential terms;
* the moved chord: the moment arm ``x_hat dd`` of the rigid-body inertia, and the end force's
  arm ``L e + dd`` (:func:`moved_chord`).

Modal integrals only (the bases' load vectors and geometric matrices): ``int_0^1 w dx_hat =
load[0] . q``, ``int_0^1 x_hat w = load[1] . q``, ``int_0^1 w^2 = |q|^2`` (mass-normalised
modes), ``int_0^1 u2 = q^T (G1 - G0 / 2) q / (2 L)``, ``int_0^1 x_hat u2 = q^T (G2 / 2 - G0 / 6)
q / (2 L)`` with ``G_k = int x_hat^k psi' psi'``.
"""

from __future__ import annotations

import numpy as np

from ._coupled import chord_shortening
from ._field_lever import exact_moment, lever_tables
from ._link import combine

__all__ = ["field_inertia", "moved_chord", "link_loads"]


def _foreshortening(bb, qb, qdb, qddb, length):
    """``int_0^1 x_hat^k u2 dx_hat`` (k = 0, 1) and their first two rates (m, m/s, m/s^2).

    ``q^T F q / (2 L)`` and its rates ``q^T F q' / L``, ``(q'^T F q' + q^T F q'') / L`` are what
    ``_coupled.chord_shortening`` computes for the form ``F`` (compiled, batch-independent)."""
    g0, g1, g2 = bb.geometric
    return [chord_shortening(form, qb, qdb, qddb, length) for form in (g1 - 0.5 * g0, 0.5 * g2 - g0 / 6.0)]


def field_inertia(mass, length, omega, alpha, acc, bending, axial, bb, ab, with_terms=False):
    """What the elastic field's inertia adds to a link's joint forces beyond ``w'' n``.

    Parameters
    ----------
    mass, length : ndarray (N,)
        ``rho A L`` (kg) and ``L`` (m).
    omega, alpha : ndarray (n_t, N)
        The rigid link's angular velocity (rad/s) and acceleration (rad/s^2).
    acc : dict
        ``a0, a1`` (n_t, N): the rigid link's axial acceleration ``a0 + a1 x_hat`` (m/s^2), the
        lever's ``a_e``. (The joints' elastic part of it, the chord's shortening's acceleration
        on the bent shape, is left out: in an experiment it moved FB3's whole balance from
        -1.1e-6 to -6.1e-6 of the kinetic energy's range, docs/validation.md section 6.)
    bending, axial : tuple of ndarray (n_t, m, N)
        ``(q, q', q'')`` of the bending and the axial modes (m, m/s, m/s^2).
    bb, ab : the bending and axial bases (``beam.bending_basis``, ``beam.axial_basis_fixed``).

    Returns
    -------
    moment, fn, fe : ndarray (n_t, N)
        ``moment``: the added moment about the start pin divided by ``L`` (N), to add to
        ``end_normal_force``; ``fn``, ``fe``: the added resultant along ``n`` and ``e`` (N).
        The moved chord's arm of the rigid-body inertia is :func:`moved_chord`'s. With
        ``with_terms`` also the integrals ``(w0, w1, wd1, a0, a1, an1, add1)`` that
        ``_field_lever.exact_moment`` takes.
    """
    qb, qdb, qddb = bending
    qa, qda, qdda = axial
    (u0, u0d, u0dd), (u1, u1d, u1dd) = _foreshortening(bb, qb, qdb, qddb, length)
    w0, w1 = combine(bb.load[0], qb), combine(bb.load[1], qb)
    wd0, wd1 = combine(bb.load[0], qdb), combine(bb.load[1], qdb)
    # int x_hat^k u dx_hat of the axial modes plus u2
    a0 = combine(ab.load[0], qa) + u0
    a1 = combine(ab.load[1], qa) + u1
    ad0 = combine(ab.load[0], qda) + u0d
    ad1 = combine(ab.load[1], qda) + u1d
    add0 = combine(ab.load[0], qdda) + u0dd
    om2 = omega**2
    an0 = -om2 * w0 + 2.0 * omega * ad0 + alpha * a0
    an1 = -om2 * w1 + 2.0 * omega * ad1 + alpha * a1
    ae0 = add0 - om2 * a0 - 2.0 * omega * wd0 - alpha * w0
    # the lever: int w a_e dx_hat, a_e = a0 + a1 x_hat - 2 omega w' - alpha w (mass-normalised
    # modes: int w w' = q . q'); the axial modes' and u2's part of a_e on w is left out (FB3's
    # balance -1.06e-6 without, -0.93e-6 with them in an experiment, docs/validation.md section 6)
    ww, wwd = qb[:, 0] * qb[:, 0], qb[:, 0] * qdb[:, 0]
    for i in range(1, qb.shape[1]):  # in a fixed order (a design's result does not depend on its batch)
        ww, wwd = ww + qb[:, i] * qb[:, i], wwd + qb[:, i] * qdb[:, i]
    lever = acc["a0"] * w0 + acc["a1"] * w1 - 2.0 * omega * wwd - alpha * ww
    moment = mass * (an1 - lever / length)
    if with_terms:
        add1 = combine(ab.load[1], qdda) + u1dd
        return moment, mass * an0, mass * ae0, (w0, w1, wd1, a0, a1, an1, add1)
    return moment, mass * an0, mass * ae0


def moved_chord(mass, length, c, s, acc, rel, moment):
    """The moment equation of a link on its moved chord ``L e + dd``.

    ``moment`` (n_t, N) is the link's moment about its start pin divided by ``L`` (N) on the
    rigid chord; ``acc`` its chord's acceleration coefficients ``t0, t1, a0, a1`` (m/s^2),
    ``rel`` ``(dd . e, dd . n)`` (m). Returns ``(c', s', moment')``: the moved chord's direction
    and the moment divided by its length ``L'``, with the rigid-body inertia's arm
    ``x_hat dd`` added, so that the joint-force balance ``F_end . n' = moment'`` is the moment
    balance ``(L e + dd) x F_end = M`` (``linkage._dynamics.pin_forces`` on ``c', s'``).
    """
    de, dn = rel
    arm = mass * (de * (0.5 * acc["t0"] + acc["t1"] / 3.0) - dn * (0.5 * acc["a0"] + acc["a1"] / 3.0))
    cx, cy = length * c + de * c - dn * s, length * s + de * s + dn * c
    moved = np.sqrt(cx * cx + cy * cy)
    return cx / moved, cy / moved, (length * moment + arm) / moved


def link_loads(mass, length, c, s, omega, alpha, acc, rigid, bending, axial, rel, bb, ab, consistent=True,
               exact=False):
    """A link's inertia as ``pin_forces`` takes it: ``(c', s', moment, (rx, ry))``.

    ``acc`` the chord's acceleration coefficients ``t0, t1, a0, a1`` (rigid body and joints'
    motion, m/s^2, (n_t, N)); ``bending``, ``axial`` the link's modal states ``(q, q', q'')``
    (n_t, m, N), or None for a rigid link; ``rel`` ``(dd . e, dd . n)`` (m). ``moment`` (N) is
    the moment about the start pin divided by the chord's length, ``(rx, ry)`` the resultant
    (N) and ``c', s'`` the chord's direction: with ``consistent`` the moved chord's and every
    term of :func:`field_inertia`; without, the rigid chord and the model's own terms (rigid
    body, joints' motion, ``w'' n``), as the fixed point assembles them. ``rigid`` holds the
    rigid link's ``a0, a1`` (the lever's, :func:`field_inertia`). ``exact`` (with
    ``consistent``) adds what the exact pointwise moment adds (``_field_lever``), the torque
    consistent with the geometric stiffness of the field's own axial inertia (``_field_axial``).
    """
    moment = mass * (0.5 * acc["t0"] + acc["t1"] / 3.0)
    fn = mass * (acc["t0"] + 0.5 * acc["t1"])
    fe = mass * (acc["a0"] + 0.5 * acc["a1"])
    if bending is not None:
        moment = moment + mass * combine(bb.load[1], bending[2])
        fn = fn + mass * combine(bb.load[0], bending[2])
        if consistent and exact:
            dm, dfn, dfe, terms = field_inertia(mass, length, omega, alpha, rigid, bending, axial, bb, ab, True)
            n_el = bb.shapes.shape[0] // 2 - 1
            dm = dm + mass * exact_moment(lever_tables(n_el), length, omega, alpha, acc, rigid, bending, axial, rel,
                                          terms, bb, ab) / length
            moment, fn, fe = moment + dm, fn + dfn, fe + dfe
        elif consistent:
            dm, dfn, dfe = field_inertia(mass, length, omega, alpha, rigid, bending, axial, bb, ab)
            moment, fn, fe = moment + dm, fn + dfn, fe + dfe
    resultant = (fe * c - fn * s, fe * s + fn * c)
    if consistent:
        c, s, moment = moved_chord(mass, length, c, s, acc, rel, moment)
    return c, s, moment, resultant
