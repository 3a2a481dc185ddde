"""Syntheses of any registered linkage mechanism, built from its spec: the six-bar's and a user's.

:class:`LinkageSynthesis` (one objective: one term, or the combined sum of Eq. 30 with the spec's
weights) and :class:`LinkageMultiObjective` (the terms as separate objectives) read everything
from the mechanism's :class:`~flexmech_problems.MechanismSpec`: variables, default box, simulator,
terms, weights and the assembly margins. :func:`~flexmech_problems.problems.register_linkage`
registers a linkage (a :class:`~flexmech_problems.mechanics.linkage.Linkage` or a TOML file) as a
mechanism with these problems in one call, which is what ``flexmech synthesize --mechanism
PATH.toml`` does.
"""

from __future__ import annotations

import numpy as np

from ..mechanics import get_mechanism, list_mechanisms
from ._base import SynthesisProblem, combined_weights

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds
    from ..mechanics import MechanismSpec, Responses
    from ..synthesis import Target

__all__ = ["LinkageSynthesis", "LinkageMultiObjective"]


class _LinkageBase(SynthesisProblem):
    """What both linkage problems share: the mechanism from the spec, its margins as constraints."""

    bounds_table = ""  # no paper table: the spec's box

    def _setup(self, mechanism: str) -> MechanismSpec:
        spec = get_mechanism(mechanism)
        if spec.margins is None:
            raise ValueError(f"the {spec.title} declares no assembly margins; a linkage problem needs a mechanism "
                             f"built by linkage_mechanism (registered: {', '.join(list_mechanisms())})")
        self.spec = spec
        self.mechanism = spec.name
        self.variables = spec.variable_names
        self.units = spec.units
        self.default_design = spec.reference_design()
        # the assembly margins, the buckling constraint last (dropped without geometric stiffness)
        self.constraint_names = tuple(spec.margin_names) + ("link buckling",)
        self._buckling_keys = tuple(r.key for r in spec.responses if r.key.endswith("_buckling_ratio"))
        return spec

    def simulate(self, X: npt.ArrayLike, t: npt.ArrayLike | None, **options: Any) -> Responses:
        """The responses (SI) of designs ``X`` (paper units) at times ``t`` (s): the spec's simulator."""
        return self.spec.simulator(X, t, **options)

    def _constraints(self, X, r):
        g = [self.spec.margins(X)]
        if self._buckling and self._buckling_keys:
            worst = np.fmax.reduce([np.asarray(r[k], dtype=float) for k in self._buckling_keys])
            g.append((np.nan_to_num(worst, nan=1e3) - 1.0)[:, None])
        elif self._buckling:  # no flexible link: nothing can buckle
            g.append(np.full((X.shape[0], 1), -1.0))
        return np.hstack(g)


class LinkageSynthesis(_LinkageBase):
    """Single-objective synthesis of a registered linkage mechanism (the six-bar, a user's).

    Parameters
    ----------
    mechanism : str
        A mechanism registered from a linkage (``"six-bar"``, or one of :func:`register_linkage`).
    synthesis : str
        ``"combined"`` (the sum of the terms the spec weights, 1 each as in Eq. 30) or one term of
        the spec (``spec.term_names``: ``"<link>_path"``, ``"joint_<j>_path"``,
        ``"<link>_deflection"``).
    target : Target, optional
        Default: the spec's default reference design simulated with the same model options.
    weights : dict, optional
        Weights of the combined sum, replacing the spec's (terms with weight 0 are left out).
    bounds : dict, optional
        ``{name: (low, high)}`` in the variables' units (mm, kg/m^3, Pa) overriding the spec's box;
        coordinates may be negative.
    normalization, t
        As for :class:`SliderCrankSynthesis`.
    **model_options
        Passed to the mechanism's simulator (e.g. :func:`simulate_six_bar`: ``rho``, ``E``, ``h``,
        ``a``, ``zeta``, ``n_elements``, ``geometric_stiffness``, ...).

    Notes
    -----
    Constraints (``G <= 0``): the assembly margins of the spec (per RRR dyad the reach and fold
    conditions over the crank turn, normalised by the two links' sum; see
    :func:`~flexmech_problems.mechanics.linkage.linkage_margins`), with geometric stiffness the
    largest link buckling ratio minus 1, and the model-validity constraint every problem has.

    Examples
    --------
    >>> from flexmech_problems.problems import LinkageSynthesis
    >>> p = LinkageSynthesis("six-bar", n_elements=2, geometric_stiffness=False, rotating_frame=False)
    >>> p.n_var, p.n_obj, p.n_ieq_constr
    (8, 1, 6)
    """

    def __init__(self, mechanism: str, synthesis: str = "combined", *, target: Target | None = None,
                 weights: Mapping[str, float] | None = None, bounds: Bounds | None = None,
                 normalization: str = "candidate", t: npt.ArrayLike | None = None,
                 **model_options: Any) -> None:
        spec = self._setup(mechanism)
        terms = spec.term_names
        if synthesis != "combined" and synthesis not in terms:
            raise ValueError(f"synthesis must be 'combined' or one of {', '.join(terms)}; got {synthesis!r}")
        if weights is not None and synthesis != "combined":
            raise ValueError(f"weights apply to the combined synthesis only; got synthesis={synthesis!r}")
        self.synthesis = synthesis
        if synthesis == "combined":
            self.weights = combined_weights(weights, terms, spec.weights)
        else:
            self.weights = {synthesis: 1.0}
        super().__init__(terms=tuple(self.weights), n_obj=1, target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.weighted_sum(errors, self.weights)


class LinkageMultiObjective(_LinkageBase):
    """The terms of a linkage mechanism's synthesis as separate objectives.

    Parameters
    ----------
    mechanism : str
        As for :class:`LinkageSynthesis`.
    objectives : sequence of str, optional
        At least two distinct terms; default: those of the combined synthesis (the spec's
        weights > 0).
    target, bounds, normalization, t, **model_options
        As for :class:`LinkageSynthesis`.
    """

    def __init__(self, mechanism: str, objectives: Iterable[str] | None = None, *, target: Target | None = None,
                 bounds: Bounds | None = None, normalization: str = "candidate",
                 t: npt.ArrayLike | None = None, **model_options: Any) -> None:
        spec = self._setup(mechanism)
        terms = spec.term_names
        objectives = tuple(k for k in terms if spec.weights[k] > 0) if objectives is None else tuple(objectives)
        bad = [o for o in objectives if o not in terms]
        if bad or len(objectives) < 2 or len(set(objectives)) != len(objectives):
            raise ValueError(f"objectives must be at least 2 distinct names among {', '.join(terms)}; got {objectives}")
        self.objectives = objectives
        super().__init__(terms=objectives, n_obj=len(objectives), target=target, bounds=bounds,
                         normalization=normalization, t=t, model_options=model_options)

    def _objectives(self, errors):
        return self.error_terms(errors, self.objectives)
