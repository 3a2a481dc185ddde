"""The scalable instances: a slider-crank whose rod has one thickness per element."""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from ..problems import SliderCrankSynthesis
from ..problems.registry import PAPER_MODEL

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy.typing as npt

    from ..mechanics import Responses

__all__ = ["TaperedRodSynthesis", "TAPER_FIXED", "TAPER_BOX"]

#: Table I's rod material and width (aluminium, rho 2660 kg/m^3, E 71 GPa, a = 24 mm: the
#: paper's Table I and docs/differences.md), fixed: only lengths and thicknesses are variables
TAPER_FIXED = {"rho": 2660.0, "E": 71e9, "a": 24.0}
#: l2, l3 as Table II (mm); each element thickness in [0.5, 3] mm (Table II's 1-2 mm, widened so
#: that a tapered rod can thin its ends and thicken its middle)
TAPER_BOX = {"l2": (20.0, 80.0), "l3": (200.0, 500.0), "h": (0.5, 3.0)}


class TaperedRodSynthesis(Problem):
    """Eq. 29's combined synthesis with a tapered rod plus a mass term: a scalable instance.

    Variables (paper units): ``l2``, ``l3`` (mm) and ``h_1 .. h_n`` (mm), the rod's in-plane
    thickness per element from the crank pin to the slider pin, so ``n_var = n_elements + 2``.
    Material and width are Table I's (:data:`TAPER_FIXED`); the model is the paper's
    (``PAPER_MODEL``, kinematic slider) on ``n_elements`` elements.

    Objective: ``F = e_29 + mass_weight * m / m_ref``, with ``e_29`` the combined error (Eq. 29,
    weights 0.4, 0.3, 0.3) against the Table I design simulated with the same model and a
    uniform 1.5 mm rod, ``m`` the rod mass (kg) and ``m_ref`` the Table I rod's (0.03352 kg).
    The uniform Table I rod scores ``mass_weight``; a lighter rod that still matches the
    target's deflection scores less, so the optimum is a tapered rod (thin ends, where the
    bending moment is small) and it is unique, unlike the paper's instances.

    Constraints (``G <= 0``): ``l2 / l3 - 1`` (Eq. 25) and the model-validity constraint of
    every problem (peak rod deflection <= 10 % of its length).

    Parameters
    ----------
    n_elements : int
        Rod elements, >= 2 (the suite uses 4, 8 and 16).
    mass_weight : float
        Weight of the mass term (default 0.05).

    Examples
    --------
    >>> p = TaperedRodSynthesis(n_elements=4)
    >>> p.n_var
    6
    >>> round(float(p.evaluate([[50, 350, 1.5, 1.5, 1.5, 1.5]])[0][0]), 6)   # the target itself
    0.05
    """

    def __init__(self, *, n_elements: int = 4, mass_weight: float = 0.05) -> None:
        if isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)) or not 2 <= n_elements <= 64:
            raise ValueError(f"n_elements must be an integer in [2, 64]; got {n_elements!r}")
        mass_weight = float(mass_weight)
        if not (np.isfinite(mass_weight) and mass_weight >= 0):
            raise ValueError(f"mass_weight must be finite and >= 0; got {mass_weight!r}")
        self.n_elements = int(n_elements)
        self.mass_weight = mass_weight
        self.model_options: dict[str, Any] = dict(PAPER_MODEL, slider="kinematic", n_elements=self.n_elements)
        # the synthesis problem holds the target (uniform Table I rod, same model) and Eq. 24
        self.synthesis_problem = SliderCrankSynthesis("combined", **self.model_options)
        self.error_names = self.synthesis_problem.error_names
        self.variables = ("l2", "l3") + tuple(f"h_{i + 1}" for i in range(self.n_elements))
        self.units = ("mm",) * len(self.variables)
        self.constraint_names = ("l2 < l3 (Eq. 25)", "model validity")
        self.m_ref = float(TAPER_FIXED["rho"] * 0.350 * 1.5e-3 * TAPER_FIXED["a"] * 1e-3)
        xl = np.array([TAPER_BOX["l2"][0], TAPER_BOX["l3"][0]] + [TAPER_BOX["h"][0]] * self.n_elements)
        xu = np.array([TAPER_BOX["l2"][1], TAPER_BOX["l3"][1]] + [TAPER_BOX["h"][1]] * self.n_elements)
        super().__init__(n_var=len(self.variables), n_obj=1, n_ieq_constr=2, xl=xl, xu=xu)

    def designs(self, X: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The slider-crank designs (N, 6) (paper units, ``h`` the mean thickness) and the
        per-element thicknesses (N, n_elements) in mm of rows ``X`` (N, n_var)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.ndim != 2 or X.shape[1] != self.n_var:
            raise ValueError(f"designs must have shape (N, {self.n_var}) with columns {', '.join(self.variables)}; "
                             f"got shape {X.shape}")
        h = X[:, 2:]
        d = np.column_stack([X[:, 0], X[:, 1], np.full(len(X), TAPER_FIXED["rho"]), np.full(len(X), TAPER_FIXED["E"]),
                             h.mean(axis=1), np.full(len(X), TAPER_FIXED["a"])])
        return d, h

    def responses(self, X: npt.ArrayLike) -> Responses:
        """All responses (SI) of rows ``X`` (paper units), simulated as the problem does."""
        from ..mechanics import simulate_slider_crank

        d, h = self.designs(X)
        return simulate_slider_crank(d, self.synthesis_problem.t, rod_thickness=h, **self.model_options)

    def _evaluate(self, X, out, *args: Any, **kwargs: Any):
        X = np.asarray(X, dtype=float)
        r = self.responses(X)
        sp = self.synthesis_problem
        errors = sp.response_errors(r)
        valid = np.asarray(r["valid"], dtype=bool) & np.isfinite(errors).all(axis=1)
        e29 = sp._objectives(errors)[:, 0]
        mass = np.asarray(r["rod_mass"], dtype=float)
        f = np.where(valid, e29 + self.mass_weight * mass / self.m_ref, 1e3)
        g = np.column_stack([X[:, 0] / X[:, 1] - 1.0])
        out["E"] = errors
        out["F"] = f[:, None]
        out["G"] = np.column_stack([g, sp._validity(r, valid, g)])
