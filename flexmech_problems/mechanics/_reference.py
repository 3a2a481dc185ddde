"""The paper's reference designs, read from package data (``data/paper_tables.json``).

One place for the Table I designs (they used to be typed into four modules). Plain data and no
simulator imports, so the simulators themselves can use them (as placeholder geometry for masked
rows) without an import circle.
"""

from __future__ import annotations

from ..data import paper_tables

__all__ = ["TARGET_SECTION", "table_i_design", "paper_weights", "paper_bounds"]

#: the slider-crank target's rod section (h, a) in mm. Table I gives only its area, 0.36e-4 m^2
#: (and lists 1.2 mm x 30 mm); the optima of Table AIV match 1.5 mm x 24 mm and not 1.2 x 30, so
#: the package's target uses 1.5 x 24 (docs/differences.md)
TARGET_SECTION = (1.5, 24.0)

_KEYS = {"slider-crank": ("slider_crank", ("l2", "l3", "rho", "E", "h", "a"), "table_II_bounds_slider_crank"),
         "four-bar": ("four_bar", ("l1", "l2", "l3", "l4"), "table_III_bounds_four_bar")}


def table_i_design(mechanism: str, *, as_printed: bool = False) -> tuple[float, ...]:
    """The paper's Table I design of ``mechanism`` in paper units (mm, kg/m^3, Pa, mm).

    For the slider-crank the rod section is :data:`TARGET_SECTION` unless ``as_printed``.

    Examples
    --------
    >>> table_i_design("slider-crank")
    (50.0, 350.0, 2660.0, 71000000000.0, 1.5, 24.0)
    """
    table, names, _ = _KEYS[mechanism]
    row = paper_tables()["table_I_target"][table]
    values = {n: float(row[n]) for n in names}
    if mechanism == "slider-crank" and not as_printed:
        values["h"], values["a"] = TARGET_SECTION
    return tuple(values[n] for n in names)


def paper_bounds(mechanism: str) -> dict[str, tuple[float, float]]:
    """Table II (slider-crank) or Table III (four-bar) bounds, ``{name: (low, high)}``, paper units."""
    _, names, key = _KEYS[mechanism]
    box = paper_tables()[key]
    return {n: (float(box[n][0]), float(box[n][1])) for n in names}


def paper_weights() -> dict[str, float]:
    """Eq. (29)'s weights of the combined slider-crank synthesis, in its order (displacement,
    velocity, acceleration)."""
    w = paper_tables()["weights_combined_slider_crank"]
    return {"displacement": float(w["alpha_displacement"]), "velocity": float(w["beta_velocity"]),
            "acceleration": float(w["gamma_acceleration"])}
