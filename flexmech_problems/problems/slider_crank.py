"""Slider-crank syntheses (Eqs. 25-29) as vectorised pymoo problems."""

from __future__ import annotations

import numpy as np

from ..mechanics import SLIDER_CRANK_UNITS, SLIDER_CRANK_VARIABLES, get_mechanism, simulate_slider_crank
from ..mechanics import fused as _fsc
from ._base import SynthesisProblem

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds
    from ..mechanics import Responses
    from ..synthesis import Target

__all__ = ["SliderCrankSynthesis", "SliderCrankMultiObjective", "PAPER_WEIGHTS", "SLIDER_CRANK_TARGET"]

#: Eq. (29): alpha (displacement), beta (velocity), gamma (acceleration), from the mechanism's spec
PAPER_WEIGHTS = dict(get_mechanism("slider-crank").weights)
#: Table I design with the rod section 1.5 mm x 24 mm (Table I gives only the area, 0.36e-4 m^2;
#: the optima of Table AIV match this split and not 1.2 mm x 30 mm, see docs/differences.md),
#: read from package data through the mechanism's spec
SLIDER_CRANK_TARGET = get_mechanism("slider-crank").reference_design("table_I")
SYNTHESES = ("velocity", "acceleration", "displacement", "combined")


class _SliderCrankBase(SynthesisProblem):
    mechanism = "slider-crank"
    variables = SLIDER_CRANK_VARIABLES
    units = SLIDER_CRANK_UNITS
    bounds_table = "table_II_bounds_slider_crank"
    default_design = SLIDER_CRANK_TARGET
    constraint_names = ("l2 < l3 (Eq. 25)", "rod buckling")

    @staticmethod
    def simulate(X: npt.ArrayLike, t: npt.ArrayLike | None, **options: Any) -> Responses:
        """The responses (SI) of designs ``X`` (paper units) at times ``t`` (s): :func:`simulate_slider_crank`."""
        return simulate_slider_crank(X, t, **options)

    def _fused(self, X):
        if not _fsc.available():  # pragma: no cover - numba is a declared dependency
            return None
        keys = [self.catalog[name].key for name in self.error_names]
        out = _fsc.slider_crank_errors(X, self.t, {k: self._target_on_grid[k] for k in keys},
                                         self.normalization, **self.model_options)
        return out, out.pop("errors")

    def _constraints(self, X, r):
        # Eq. (25): the crank must be shorter than the rod (normalised by the rod length)
        g = [X[:, 0] / X[:, 1] - 1.0]
        if self._buckling:
            # the rod must not buckle under the slider's and its own inertia: ratio - 1 <= 0
            g.append(np.nan_to_num(r["rod_buckling_ratio"], nan=1e3) - 1.0)
        return np.column_stack(g)


class SliderCrankSynthesis(_SliderCrankBase):
    """Flexible slider-crank synthesis (Eqs. 25-29) as a single-objective pymoo problem.

    Parameters
    ----------
    synthesis : {"velocity", "acceleration", "displacement", "combined"}
        Which error to minimise: Eq. (27) slider velocity, Eq. (26) slider acceleration,
        Eq. (28) rod midpoint deflection, or Eq. (29) their weighted sum.
    target : Target, optional
        Target responses; default: the Table I design (1.5 mm x 24 mm rod) simulated with the
        same model options.
    weights : dict or sequence of 3 floats, optional
        Eq. (29) weights ``{"displacement": alpha, "velocity": beta, "acceleration": gamma}``
        (default 0.4, 0.3, 0.3); only for ``"combined"``.
    bounds : dict, optional
        ``{name: (low, high)}`` overriding Table II (paper units: mm, kg/m^3, Pa, mm).
    normalization : {"candidate", "target"}
        Range that normalises Eq. (24): the candidate's own (the paper's) or the target's.
    t : array_like, optional
        Time grid in s (default: 121 points over 0.48 s).
    **model_options
        Passed to :func:`flexmech_problems.simulate_slider_crank` (``zeta``, ``n_elements``,
        ``slider``, ``initial_state``, ``geometric_stiffness``, ``rotating_frame``, ...).

    Notes
    -----
    ``F`` is the chosen error; ``out["E"]`` holds every error the target allows, in the order
    of ``problem.error_names``, readable as ``res.pop.get("E")``. Constraints (``G <= 0``):
    ``l2 / l3 - 1`` (Eq. 25) and, when the model has geometric stiffness, the rod's buckling
    ratio minus 1. Designs that cannot be simulated get ``F = E = 1e3`` and a violated ``G``.

    ``evaluate`` runs a fused compiled kernel that computes the errors without the response
    series (the same ``F``, ``G``, ``E`` as :func:`~flexmech_problems.simulate_slider_crank`
    followed by Eq. 24, to rounding; ``docs/performance.md``); ``problem.use_fused = False`` or
    the environment variable ``FLEXMECH_FUSED=0`` selects that numpy path.

    Examples
    --------
    >>> from pymoo.algorithms.soo.nonconvex.de import DE
    >>> from pymoo.optimize import minimize
    >>> problem = SliderCrankSynthesis(synthesis="velocity")
    >>> res = minimize(problem, DE(pop_size=20), ("n_gen", 5), seed=1)
    >>> res.F.shape
    (1,)
    """

    def __init__(self, synthesis: str = "combined", *, target: Target | None = None,
                 weights: Mapping[str, float] | None = None, bounds: Bounds | None = None,
                 normalization: str = "candidate", t: npt.ArrayLike | None = None,
                 **model_options: Any) -> None:
        if synthesis not in SYNTHESES:
            raise ValueError(f"synthesis must be one of {', '.join(SYNTHESES)}; got {synthesis!r}")
        if weights is not None and synthesis != "combined":
            raise ValueError(f"weights apply to the combined synthesis only; got synthesis={synthesis!r}")
        self.synthesis = synthesis
        self.weights = _weights(weights) if synthesis == "combined" else {synthesis: 1.0}
        super().__init__(terms=tuple(self.weights), n_obj=1, target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.weighted_sum(errors, self.weights)


class SliderCrankMultiObjective(_SliderCrankBase):
    """The slider-crank synthesis with the error terms as separate objectives (no weights).

    Parameters
    ----------
    objectives : sequence of str
        Error terms to minimise together, among ``"displacement"``, ``"velocity"`` and
        ``"acceleration"`` (default: all three).
    target, bounds, normalization, t, **model_options
        As for :class:`SliderCrankSynthesis`.

    Notes
    -----
    Solve with NSGA-II, NSGA-III or MOEA/D; the weighted syntheses of Eq. (29) are points of
    this front (``docs/pareto.md``). ``F`` holds the chosen errors and ``out["E"]`` all of them.
    """

    def __init__(self, objectives: Iterable[str] = ("displacement", "velocity", "acceleration"), *,
                 target: Target | None = None, bounds: Bounds | None = None, normalization: str = "candidate",
                 t: npt.ArrayLike | None = None, **model_options: Any) -> None:
        objectives = tuple(objectives)
        bad = [o for o in objectives if o not in PAPER_WEIGHTS]
        if bad or len(objectives) < 2 or len(set(objectives)) != len(objectives):
            raise ValueError(
                f"objectives must be 2 or 3 distinct names among {', '.join(PAPER_WEIGHTS)}; got {objectives}"
            )
        self.objectives = objectives
        super().__init__(terms=objectives, n_obj=len(objectives), target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.error_terms(errors, self.objectives)


def _weights(weights):
    if weights is None:
        return dict(PAPER_WEIGHTS)
    if isinstance(weights, dict):
        w = {k: float(v) for k, v in weights.items()}
        bad = [k for k in w if k not in PAPER_WEIGHTS]
        if bad:
            raise ValueError(f"unknown weight names {bad}; use {', '.join(PAPER_WEIGHTS)}")
    else:
        vals = list(weights)
        if len(vals) != 3:
            raise ValueError(f"weights must be (alpha, beta, gamma) for (displacement, velocity, acceleration); got {weights!r}")
        w = dict(zip(PAPER_WEIGHTS, (float(v) for v in vals)))
    if any(not np.isfinite(v) or v < 0 for v in w.values()) or sum(w.values()) <= 0:
        raise ValueError(f"weights must be finite, >= 0 and not all 0; got {w}")
    return {k: v for k, v in w.items() if v > 0}
