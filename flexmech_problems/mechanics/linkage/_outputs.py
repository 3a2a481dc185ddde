"""The per-link responses that the substructured and the coupled linkage models build alike."""

from __future__ import annotations

import numpy as np

from ..stress import link_mass, link_stress

__all__ = ["flexible_link_outputs", "joint_outputs"]


def flexible_link_outputs(out, nm, lk, qb, w_mid, u_mid, nn, bb, n_el, omega_b, omega_a, ratio, omega):
    """Add a flexible link's responses other than its midpoint path to ``out``.

    ``lk`` holds the link's ``L`` (m), ``rho`` (kg/m^3), ``E`` (Pa), ``h`` (m) and ``area``
    (m^2); ``qb`` its bending modal state (n_t, mb, N) on the output grid, ``w_mid`` and
    ``u_mid`` its midpoint's transverse deflection and axial displacement from the chord (m,
    (n_t, N)), ``nn`` its axial-force coefficients (n_t, 3, N) in N, ``bb`` the bending basis,
    ``omega_b``, ``omega_a`` its bending and axial circular frequencies (m, N) in rad/s,
    ``ratio`` (N,) its buckling ratio, ``omega`` the crank speed in rad/s.
    """
    tr = np.transpose
    length = lk["L"]
    out[f"{nm}_midpoint_deflection"] = tr(w_mid)
    out[f"{nm}_midpoint_axial"] = tr(u_mid)
    out[f"{nm}_axial_force"] = tr(nn[:, 0])
    out[f"{nm}_deflection_ratio"] = np.abs(w_mid).max(axis=0) / length
    stress = link_stress(qb, bb.shapes, n_el, length, lk["E"], lk["h"], lk["area"], nn)
    out[f"{nm}_mass"] = link_mass(lk["rho"], lk["area"], length)
    out[f"{nm}_max_stress"] = stress["max_stress"]
    out[f"{nm}_stress_amplitude"] = stress["stress_amplitude"]
    freq_b = omega_b.T / (2 * np.pi)
    out[f"{nm}_bending_frequencies"] = freq_b
    out[f"{nm}_axial_frequencies"] = omega_a.T / (2 * np.pi)
    out[f"{nm}_buckling_ratio"] = ratio
    with np.errstate(divide="ignore"):
        out[f"{nm}_buckling_safety"] = np.where(ratio > 0, 1.0 / np.maximum(ratio, 1e-300), np.inf)
    out[f"{nm}_frequency_ratio"] = freq_b[:, 0] / (omega / (2 * np.pi))


def joint_outputs(out, linkage, k, node, disp, forces, n):
    """Add the crank midpoint's path, every dyad joint's path and pin force and the crank angle to
    ``out`` ((N, n_t, ...) arrays, m, N and rad).

    ``k`` is the rigid kinematics of :func:`~._kinematics.linkage_kinematics`, ``node`` the
    output grid's indices into it, ``disp`` and ``forces`` per joint the elastic displacement
    (m, on the output grid) and the pin force (N) as ``(x, y)`` pairs, ``n`` the number of designs.
    """
    tr = np.transpose
    ck = linkage.crank
    th2 = k["th2"][node]  # (n_t, 1): the same for every design
    pvx, pvy = k["joints"][ck.pivot]["p"]
    cpx, cpy = k["joints"][ck.joint]["p"]
    out[f"{ck.link}_midpoint"] = np.stack([tr(0.5 * (pvx[node] + cpx[node])), tr(0.5 * (pvy[node] + cpy[node]))], -1)
    for d in linkage.dyads:
        jx, jy = k["joints"][d.joint]["p"]
        dx, dy = disp[d.joint]
        out[f"joint_{d.joint}"] = np.stack([tr(jx[node] + dx), tr(jy[node] + dy)], axis=-1)
        fx, fy = forces[d.joint]
        out[f"joint_{d.joint}_force"] = np.stack([tr(fx[node]), tr(fy[node])], axis=-1)
    out["crank_angle"] = tr(np.broadcast_to(th2, (th2.shape[0], n)))
