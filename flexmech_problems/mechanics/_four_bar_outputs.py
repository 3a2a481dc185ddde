"""The four-bar responses that the substructured and the coupled model build alike."""

from __future__ import annotations

import numpy as np

from ._link import buckling_safety

__all__ = ["shared_outputs"]


def shared_outputs(out, th2, l2, tr, cx, cy, shape, w_all, mb, ma, ratios, omega):
    """Add to ``out`` the crank midpoint, joint C, crank angle, the links' bending and axial
    frequencies (Hz), buckling ratios and safeties and frequency ratios.

    ``th2`` (n_t, 1) is the crank angle on the internal grid, ``l2`` the crank length (m), ``tr``
    the map from the internal grid to the output one, ``cx, cy`` joint C (m, rigid position plus
    its elastic displacement), ``shape`` the (designs, internal times) shape, ``w_all`` the
    circular frequencies (rad/s) of the coupler's ``mb`` bending, the follower's ``mb`` bending,
    then the ``ma`` axial modes of each; ``ratios`` each link's ``(buckling ratio, ...)``;
    ``omega`` the crank speed (rad/s).
    """
    out["crank_midpoint"] = np.stack([tr(0.5 * l2 * np.cos(th2)), tr(0.5 * l2 * np.sin(th2))], axis=-1)
    out["joint_C"] = np.stack([tr(cx), tr(cy)], axis=-1)
    out["crank_angle"] = tr(np.broadcast_to(th2, shape))
    freq = w_all.T / (2 * np.pi)
    out["coupler_bending_frequencies"] = freq[:, :mb]
    out["follower_bending_frequencies"] = freq[:, mb : 2 * mb]
    out["coupler_axial_frequencies"] = freq[:, 2 * mb : 2 * mb + ma]
    out["follower_axial_frequencies"] = freq[:, 2 * mb + ma :]
    out["coupler_buckling_ratio"], out["follower_buckling_ratio"] = ratios[0][0], ratios[1][0]
    crank_hz = omega / (2 * np.pi)
    for name, ratio, f in (("coupler", ratios[0][0], freq[:, 0]), ("follower", ratios[1][0], freq[:, mb])):
        out[f"{name}_buckling_safety"] = buckling_safety(ratio)
        out[f"{name}_frequency_ratio"] = f / crank_hz
