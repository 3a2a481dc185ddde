"""Rigid-body inverse dynamics of a linkage and the joints' quasi-static elastic displacements.

Assur dyads are statically determinate, so the pin forces follow dyad by dyad from the last to the
first: for each dyad a 2x2 linear system per time step and design (solved in closed form, batched),
fed by the forces the later dyads put on its joint. A link's moment balance about its outer joint
gives the normal component of the force its inner joint applies (``end_normal_force``); a massless
pin balances the forces of every link on it (compound joints), and a slider's balance along its
guide closes an RRP. Conventions (chord frames, ``n = e`` turned +90 degrees) as in ``_link.py``.
"""

from __future__ import annotations

import numpy as np

from ._model import RRR, Linkage

__all__ = ["pin_forces", "joint_displacements", "joint_accelerations"]


def pin_forces(linkage: Linkage, kin: dict, moments: dict, resultants: dict, slider_forces: dict,
               joint_loads: dict | None = None):
    """Force of each dyad's joint on its links, from the links' loads (batched over time and design).

    Parameters
    ----------
    moments : dict link -> ndarray
        The normal force (N) the link's end joint must apply to balance the link's moment about its
        start joint (``end_normal_force`` of its inertia).
    resultants : dict link -> (fx, fy)
        The total force (N) the link needs (its mass times the acceleration of its centre, plus any
        other inertia): start force + end force = resultant.
    slider_forces : dict joint -> ndarray
        The force (N) a slider needs along its guide (its mass times its acceleration there).

    Returns
    -------
    axial : dict link -> ndarray
        Axial component (along the chord) of the force the end joint applies to the link, N.
    force : dict joint -> (fx, fy)
        The force of the dyad's joint on its first link (N).

    ``joint_loads``, a dict, receives per joint the force (N) that the links starting there
    apply to it (the crank pin's: minus the force the crank drives them with).
    """
    ext: dict[str, list] = {}
    axial, force = {}, {}

    def push(joint, fx, fy):
        if joint in ext:
            ext[joint] = [ext[joint][0] + fx, ext[joint][1] + fy]
        else:
            ext[joint] = [fx, fy]

    for d in reversed(linkage.dyads):
        ex, ey = ext.get(d.joint, (0.0, 0.0))
        if isinstance(d, RRR):
            a, b = kin["links"][d.first_link], kin["links"][d.second_link]
            ca, sa, cb, sb = a["c"], a["s"], b["c"], b["s"]
            ra = moments[d.first_link]
            # the pin balances both links and the later ones: F_b = ext - F_a, and F_b . n_b = m_b
            rb = (ex * (-sb) + ey * cb) - moments[d.second_link]
            det = sb * ca - cb * sa
            fx = (ra * cb - ca * rb) / det
            fy = (sb * ra - sa * rb) / det
            gx, gy = ex - fx, ey - fy
            axial[d.first_link] = fx * ca + fy * sa
            axial[d.second_link] = gx * cb + gy * sb
            for name, start, (px, py) in ((d.first_link, d.first, (fx, fy)), (d.second_link, d.second, (gx, gy))):
                rx, ry = resultants[name]
                push(start, px - rx, py - ry)  # the link's force on its start joint
        else:
            a = kin["links"][d.link]
            ca, sa = a["c"], a["s"]
            ux, uy = kin["sliders"][d.joint]["u"]
            ra = moments[d.link]
            # the slider: (ext - F) . u = m s''  (the guide takes the normal force)
            r2 = (ex * ux + ey * uy) - slider_forces.get(d.joint, 0.0)
            det = -sa * uy - ca * ux
            fx = (ra * uy - ca * r2) / det
            fy = (-sa * r2 - ux * ra) / det
            axial[d.link] = fx * ca + fy * sa
            rx, ry = resultants[d.link]
            push(d.first, fx - rx, fy - ry)
        force[d.joint] = (fx, fy)
    if joint_loads is not None:
        joint_loads.update(ext)
    return axial, force


def joint_displacements(linkage: Linkage, kin: dict, node, elongation: dict, slider_shift: dict):
    """Quasi-static displacement (m) of every joint from the links' elongations, dyad by dyad.

    An RRR joint moves so that each link's chord stretches by its elongation:
    ``e_a . (d_J - d_A) = delta_a``, ``e_b . (d_J - d_B) = delta_b``. A slider moves along its
    guide by ``slider_shift`` (its elastic coordinate, or 0 on rigid kinematics). Ground pivots and
    the crank pin do not move. ``node`` picks the output times of the kinematics arrays.
    """
    disp = {name: (0.0, 0.0) for name in linkage.joints[: len(linkage.grounds) + 1]}
    for d in linkage.dyads:
        if isinstance(d, RRR):
            a, b = kin["links"][d.first_link], kin["links"][d.second_link]
            ca, sa, cb, sb = a["c"][node], a["s"][node], b["c"][node], b["s"][node]
            (dax, day), (dbx, dby) = disp[d.first], disp[d.second]
            ra = elongation.get(d.first_link, 0.0) + (ca * dax + sa * day)
            rb = elongation.get(d.second_link, 0.0) + (cb * dbx + sb * dby)
            det = ca * sb - sa * cb
            disp[d.joint] = ((ra * sb - sa * rb) / det, (ca * rb - cb * ra) / det)
        else:
            ux, uy = kin["sliders"][d.joint]["u"]
            s = slider_shift.get(d.joint, 0.0)
            disp[d.joint] = (s * ux, s * uy)
    return disp


def joint_accelerations(linkage: Linkage, kin: dict, node, elongation: dict):
    """Acceleration (m/s^2) of every joint from the links' chord-length changes and their rates.

    ``elongation`` maps a link to ``(r, r', r'')`` (m, m/s, m/s^2). Differentiating
    ``e_a . (d_J - d_A) = r_a`` twice with ``e_a' = w_a n_a``, ``e_a'' = alpha_a n_a - w_a^2 e_a``
    gives, per RRR joint, the same 2x2 system for the displacement, its velocity and its
    acceleration (exact: no difference quotient of a fast signal). Sliders (guides fixed) and the
    joints that no link length places (ground, crank pin) do not move.
    """
    zero = (0.0, 0.0)
    state = {name: (zero, zero, zero) for name in linkage.joints[: len(linkage.grounds) + 1]}
    for d in linkage.dyads:
        if not isinstance(d, RRR):
            state[d.joint] = (zero, zero, zero)
            continue
        rows = []
        for link, start in ((d.first_link, d.first), (d.second_link, d.second)):
            kl = kin["links"][link]
            c, s, w, al = kl["c"][node], kl["s"][node], kl["w"][node], kl["al"][node]
            (px, py), (vx, vy), (ax, ay) = state[start]
            r, rd, rdd = elongation.get(link, (0.0, 0.0, 0.0))
            rows.append((c, s, w, al, (px, py), (vx, vy), (ax, ay), r, rd, rdd))

        (ca, sa, *_), (cb, sb, *_) = rows
        rhs = [row[7] + (row[0] * row[4][0] + row[1] * row[4][1]) for row in rows]
        p = _solve2(rhs[0], rhs[1], ca, sa, cb, sb)
        rhs = []
        for c, s, w, al, dp, dv, _, _, rd, _ in rows:
            rel = (p[0] - dp[0], p[1] - dp[1])
            rhs.append(rd + (c * dv[0] + s * dv[1]) - w * (-s * rel[0] + c * rel[1]))
        v = _solve2(rhs[0], rhs[1], ca, sa, cb, sb)
        rhs = []
        for c, s, w, al, dp, dv, da, _, _, rdd in rows:
            rel = (p[0] - dp[0], p[1] - dp[1])
            relv = (v[0] - dv[0], v[1] - dv[1])
            n_rel, e_rel = -s * rel[0] + c * rel[1], c * rel[0] + s * rel[1]
            rhs.append(rdd + (c * da[0] + s * da[1]) - (al * n_rel - w**2 * e_rel)
                       - 2 * w * (-s * relv[0] + c * relv[1]))
        state[d.joint] = (p, v, _solve2(rhs[0], rhs[1], ca, sa, cb, sb))
    return {name: st[2] for name, st in state.items()}


def _solve2(ra, rb, ca, sa, cb, sb):
    """``d`` with ``e_a . d = ra``, ``e_b . d = rb`` (Cramer; the dyad's rows e_a, e_b)."""
    det = ca * sb - sa * cb
    return (ra * sb - sa * rb) / det, (ca * rb - cb * ra) / det
