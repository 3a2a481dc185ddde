"""Four-bar syntheses (Eqs. 30-31) as vectorised pymoo problems."""

from __future__ import annotations

import numpy as np

from ..mechanics import FOUR_BAR_UNITS, FOUR_BAR_VARIABLES, get_mechanism, simulate_four_bar
from ..mechanics.fused import four_bar_available, four_bar_errors, four_bar_kernel_options
from ..synthesis import FOUR_BAR_RESPONSES
from ._base import SynthesisProblem, combined_weights

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds
    from ..mechanics import Responses
    from ..synthesis import Target

__all__ = ["FourBarSynthesis", "FourBarMultiObjective", "FOUR_BAR_TARGET"]

#: Table I four-bar (mm), read from package data through the mechanism's spec
FOUR_BAR_TARGET = get_mechanism("four-bar").reference_design("table_I")
TERMS = tuple(FOUR_BAR_RESPONSES)


class _FourBarBase(SynthesisProblem):
    mechanism = "four-bar"
    variables = FOUR_BAR_VARIABLES
    units = FOUR_BAR_UNITS
    bounds_table = "table_III_bounds_four_bar"
    default_design = FOUR_BAR_TARGET
    constraint_names = ("l2 + l4 < l1 + l3", "l2 + l3 < l1 + l4", "l1 + l2 < l3 + l4", "link buckling")

    @staticmethod
    def simulate(X: npt.ArrayLike, t: npt.ArrayLike | None, **options: Any) -> Responses:
        """The responses (SI) of designs ``X`` (paper units) at times ``t`` (s): :func:`simulate_four_bar`."""
        return simulate_four_bar(X, t, **options)

    def _fused(self, X):
        # the compiled kernel computes every option of simulate_four_bar it knows; an option added
        # since (kernel_options gives None) takes the numpy path
        if not four_bar_available() or four_bar_kernel_options(self.model_options) is None:
            return None
        keys = [self.catalog[name].key for name in self.error_names]
        out = four_bar_errors(X, self.t, {k: self._target_on_grid[k] for k in keys},
                                   self.normalization, **self.model_options)
        return out, out.pop("errors")

    def _constraints(self, X, r):
        l1, l2, l3, l4 = X.T
        scale = l1 + l2 + l3 + l4
        # Eq. (31), normalised by the total length: the crank turns fully in the open assembly
        g = [(l2 + l4 - l1 - l3) / scale, (l2 + l3 - l1 - l4) / scale, (l1 + l2 - l3 - l4) / scale]
        if self._buckling:
            worst = np.fmax(r["coupler_buckling_ratio"], r["follower_buckling_ratio"])
            g.append(np.nan_to_num(worst, nan=1e3) - 1.0)
        return np.column_stack(g)


class FourBarSynthesis(_FourBarBase):
    """Flexible four-bar synthesis (Eqs. 30-31) as a single-objective pymoo problem.

    Parameters
    ----------
    synthesis : str
        ``"combined"`` (Eq. 30: the sum of the five errors) or one of ``"crank_path"``,
        ``"coupler_path"``, ``"follower_path"`` (midpoint paths, x and y), ``"coupler_deflection"``,
        ``"follower_deflection"`` (midpoint deflections).
    target : Target, optional
        Default: the Table I four-bar simulated with the same model options.
    weights : dict, optional
        Weights of the combined sum (default 1 for each of the five terms, as in Eq. 30).
    bounds : dict, optional
        ``{name: (low, high)}`` in mm overriding Table III.
    normalization, t
        As for :class:`SliderCrankSynthesis`.
    **model_options
        Passed to :func:`flexmech_problems.simulate_four_bar` (``rho``, ``E``, ``h``, ``a``,
        ``zeta``, ``n_elements``, ``initial_state``, ``geometric_stiffness``, ...).

    Notes
    -----
    Constraints (``G <= 0``): the three inequalities of Eq. (31) divided by ``l1 + l2 + l3 + l4``
    and, with geometric stiffness, the larger link buckling ratio minus 1.

    ``evaluate`` runs a fused compiled kernel that computes the errors without the response
    series (the same ``F``, ``G``, ``E`` as :func:`~flexmech_problems.simulate_four_bar`
    followed by Eq. 24, to rounding; ``docs/performance.md``); ``problem.use_fused = False`` or
    the environment variable ``FLEXMECH_FUSED=0`` selects that numpy path.
    """

    def __init__(self, synthesis: str = "combined", *, target: Target | None = None,
                 weights: Mapping[str, float] | None = None, bounds: Bounds | None = None,
                 normalization: str = "candidate", t: npt.ArrayLike | None = None,
                 **model_options: Any) -> None:
        if synthesis != "combined" and synthesis not in TERMS:
            raise ValueError(f"synthesis must be 'combined' or one of {', '.join(TERMS)}; got {synthesis!r}")
        if weights is not None and synthesis != "combined":
            raise ValueError(f"weights apply to the combined synthesis only; got synthesis={synthesis!r}")
        self.synthesis = synthesis
        if synthesis == "combined":
            self.weights = combined_weights(weights, TERMS, {n: 1.0 for n in TERMS})
        else:
            self.weights = {synthesis: 1.0}
        super().__init__(terms=tuple(self.weights), n_obj=1, target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.weighted_sum(errors, self.weights)


class FourBarMultiObjective(_FourBarBase):
    """The four-bar synthesis with the terms of Eq. (30) as separate objectives.

    Parameters
    ----------
    objectives : sequence of str
        At least two of the five terms (default: all five).
    target, bounds, normalization, t, **model_options
        As for :class:`FourBarSynthesis`.
    """

    def __init__(self, objectives: Iterable[str] = TERMS, *, target: Target | None = None,
                 bounds: Bounds | None = None, normalization: str = "candidate",
                 t: npt.ArrayLike | None = None, **model_options: Any) -> None:
        objectives = tuple(objectives)
        bad = [o for o in objectives if o not in TERMS]
        if bad or len(objectives) < 2 or len(set(objectives)) != len(objectives):
            raise ValueError(f"objectives must be 2 to 5 distinct names among {', '.join(TERMS)}; got {objectives}")
        self.objectives = objectives
        super().__init__(terms=objectives, n_obj=len(objectives), target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.error_terms(errors, self.objectives)
