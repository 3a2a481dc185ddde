"""Rod cross-section properties and the paper's material."""

from __future__ import annotations

import numpy as np

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["rod_section", "link_sections", "ALUMINIUM"]

#: Table I material of every flexible link: density (kg/m^3) and Young's modulus (Pa).
ALUMINIUM = {"rho": 2660.0, "E": 71e9}


def rod_section(h_mm: npt.ArrayLike,
                a_mm: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Area (m^2) and second moment (m^4) of a rectangular rod section.

    Parameters
    ----------
    h_mm : array_like
        In-plane thickness in mm: the mechanism bends the rod about this thin dimension.
    a_mm : array_like
        Width (out of plane) in mm.

    Returns
    -------
    area, inertia : ndarray
        ``A = h a`` in m^2 and ``I = a h^3 / 12`` in m^4.

    Examples
    --------
    >>> rod_section(1.5, 24)[0]
    3.6e-05
    """
    h = np.asarray(h_mm, dtype=float) * 1e-3
    a = np.asarray(a_mm, dtype=float) * 1e-3
    return h * a, a * h**3 / 12.0


def link_sections(props: npt.ArrayLike) -> tuple[list, list, list, list, list, list]:
    """Per link, lists of (N,) arrays: density (kg/m^3), modulus (Pa), in-plane thickness h (m),
    area (m^2), second moment of area (m^4) and mass per length (kg/m), from the (N, n_links, 4)
    link properties ``rho, E, h, a`` (kg/m^3, Pa, mm, mm), e.g. the four-bar's coupler and follower.
    """
    props = np.asarray(props)
    links = range(props.shape[1])
    rho = [props[:, j, 0] for j in links]
    e_mod = [props[:, j, 1] for j in links]
    h_m = [props[:, j, 2] * 1e-3 for j in links]
    sections = [rod_section(props[:, j, 2], props[:, j, 3]) for j in links]
    area = [sc[0] for sc in sections]
    inertia = [sc[1] for sc in sections]
    rho_a = [rho[j] * area[j] for j in links]
    return rho, e_mod, h_m, area, inertia, rho_a
