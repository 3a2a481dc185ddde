"""Four-bar design problems: link lengths plus a catalogue material and section per flexible link.

Target and model: the Table I four-bar (285, 100, 250, 250 mm; aluminium rho = 2660 kg/m^3,
E = 71 GPa, 1.5 mm x 24 mm links) simulated with the full model of
:func:`flexmech_problems.simulate_four_bar` on 8 elements per link; the objective is Eq. (30)'s
sum of the five errors. Each of the coupler and the follower gets its own material and section
(``link_properties`` of the simulator) and must meet the limits of
:class:`~flexmech_problems.problems.slider_crank_design.SliderCrankDesign`.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from ..data import paper_tables
from ..mechanics import get_material, list_materials, material_table, simulate_four_bar
from .four_bar import FourBarSynthesis
from .slider_crank_design import DESIGN_BOUNDS, margins, parse_box, parse_limits

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds, FloatArray
    from ..mechanics import Responses
    from ..synthesis import Target

__all__ = ["FourBarDesign", "FOUR_BAR_DESIGN_VARIABLES", "FOUR_BAR_DESIGN_MODEL"]

LINKS = ("coupler", "follower")
FOUR_BAR_DESIGN_VARIABLES = ("l1", "l2", "l3", "l4", "coupler_material", "coupler_h", "coupler_a",
                             "follower_material", "follower_h", "follower_a")
FOUR_BAR_DESIGN_MODEL = {"n_elements": 8, "geometric_stiffness": True, "rotating_frame": True}
_MATERIAL_COLS = (4, 7)


class FourBarDesign(Problem):
    """Four-bar design: lengths, and per flexible link a catalogue material and its section.

    Parameters
    ----------
    kind : {"error", "error-mass"}
        ``"error"``: minimise Eq. (30)'s error (``"four-bar-design"``); ``"error-mass"``: the error
        and the mass of coupler plus follower in kg (``"four-bar-error-mass"``).
    materials : sequence of str, optional
        Catalogue names to choose from (default all).
    target, weights, normalization, t
        As for :class:`FourBarSynthesis` (default target: Table I with this problem's model).
    bounds : dict, optional
        ``{name: (low, high)}`` in mm for ``l1`` .. ``l4`` (default Table III) and the sections
        ``coupler_h``, ``coupler_a``, ``follower_h``, ``follower_a`` (default as
        :data:`~flexmech_problems.problems.slider_crank_design.DESIGN_BOUNDS`).
    yield_safety, fatigue_safety, buckling_safety, frequency_ratio : float, optional
        Design limits, applied to each link (defaults
        :data:`~flexmech_problems.problems.slider_crank_design.DESIGN_LIMITS`).
    **model_options
        Passed to :func:`flexmech_problems.simulate_four_bar` (default
        :data:`FOUR_BAR_DESIGN_MODEL`).

    Notes
    -----
    Ten variables (``problem.vars``: ``Real`` lengths and sections in mm, ``Choice`` materials);
    the continuous encoding is an (N, 10) array whose material columns ``m`` select material
    ``floor(m)``. Constraints (``G <= 0``): Eq. (31)'s three Grashof conditions, then for the
    coupler and the follower: stress, fatigue amplitude, buckling safety and first bending
    frequency, each normalised by its limit as in :class:`SliderCrankDesign`.

    The four-bar's responses, stresses and buckling ratios do not depend on a link's width ``a``
    (its inertia and stiffness both scale with it and no slider mass breaks the scaling), nor on
    ``rho`` and ``E`` at a fixed ``E / rho`` (``docs/well_posed.md``): with ``"error"`` alone the
    widths are undetermined; ``"error-mass"`` drives them to their lower bound.

    Examples
    --------
    >>> p = FourBarDesign()
    >>> p.n_var, p.n_ieq_constr
    (10, 11)
    """

    def __init__(self, kind: str = "error", *, materials: Sequence[str] | None = None,
                 target: Target | None = None, weights: Mapping[str, float] | None = None,
                 normalization: str = "candidate", t: npt.ArrayLike | None = None, bounds: Bounds | None = None,
                 yield_safety: float | None = None, fatigue_safety: float | None = None,
                 buckling_safety: float | None = None, frequency_ratio: float | None = None,
                 **model_options: Any) -> None:
        from pymoo.core.variable import Choice, Real

        if kind not in ("error", "error-mass"):
            raise ValueError(f"kind must be 'error' or 'error-mass'; got {kind!r}")
        self.kind = kind
        self.materials = tuple(list_materials() if materials is None else materials)
        if not self.materials:
            raise ValueError("materials must name at least one catalogue material")
        for m in self.materials:
            get_material(m)
        self._props = material_table(self.materials)
        self.limits = parse_limits(dict(yield_safety=yield_safety, fatigue_safety=fatigue_safety,
                                        buckling_safety=buckling_safety, frequency_ratio=frequency_ratio))
        self.limits.pop("epsilon")
        lengths = {k: tuple(float(v) for v in b) for k, b in paper_tables()["table_III_bounds_four_bar"].items()}
        sections = {f"{lk}_{s}": DESIGN_BOUNDS[s] for lk in LINKS for s in ("h", "a")}
        self.box = parse_box(bounds, {**lengths, **sections})
        options: dict[str, Any] = dict(FOUR_BAR_DESIGN_MODEL, **model_options)
        for k in ("rho", "E", "h", "a", "link_properties"):
            if k in options:
                raise ValueError(f"{k!r} is a design variable of this problem, not a model option")
        self.synthesis_problem = FourBarSynthesis("combined", target=target, weights=weights,
                                                  normalization=normalization, t=t, **options)
        sp = self.synthesis_problem
        self.model_options, self.target, self.error_names = sp.model_options, sp.target, sp.error_names
        self.variables = FOUR_BAR_DESIGN_VARIABLES
        self.units = ("mm",) * 4 + ("-", "mm", "mm") * 2
        self.constraint_names = ("l2 + l4 < l1 + l3", "l2 + l3 < l1 + l4", "l1 + l2 < l3 + l4") + tuple(
            f"{lk} {c}" for lk in LINKS for c in ("stress <= yield / SF", "amplitude <= fatigue / SF",
                                                   "buckling safety", "first bending frequency"))
        self.objective_names = ("error",) if kind == "error" else ("error", "link mass (kg)")
        vars_ = {}
        for name in FOUR_BAR_DESIGN_VARIABLES:
            vars_[name] = Choice(options=list(self.materials)) if name.endswith("material") else Real(bounds=self.box[name])
        n_m = len(self.materials)
        xl = np.array([0.0 if n.endswith("material") else self.box[n][0] for n in FOUR_BAR_DESIGN_VARIABLES])
        xu = np.array([n_m - 1e-9 if n.endswith("material") else self.box[n][1] for n in FOUR_BAR_DESIGN_VARIABLES])
        super().__init__(vars=vars_, n_obj=len(self.objective_names), n_ieq_constr=len(self.constraint_names),
                         xl=xl, xu=xu)
        self.n_var = len(FOUR_BAR_DESIGN_VARIABLES)
        self.choices = {n: list(self.materials) for n in FOUR_BAR_DESIGN_VARIABLES if n.endswith("material")}

    def _decode(self, X):
        """(N, 10) floats with material indices (as floats) from either encoding."""
        if isinstance(X, dict):
            X = [X]
        X = np.asarray(X, dtype=object) if not isinstance(X, np.ndarray) else X
        if X.dtype == object and all(isinstance(r, dict) for r in X.reshape(-1)):
            rows = []
            for r in X.reshape(-1):
                try:
                    rows.append([float(self.materials.index(r[n])) if n.endswith("material") else float(r[n])
                                 for n in FOUR_BAR_DESIGN_VARIABLES])
                except KeyError as exc:
                    raise ValueError(f"a design dict lacks the variable {exc.args[0]!r}; the variables are "
                                     f"{', '.join(FOUR_BAR_DESIGN_VARIABLES)}") from None
                except ValueError:
                    raise ValueError(f"unknown material in {r}; choose among {', '.join(self.materials)}") from None
            X = np.array(rows)
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.ndim != 2 or X.shape[1] != len(FOUR_BAR_DESIGN_VARIABLES):
            raise ValueError(f"designs must have 10 columns ({', '.join(FOUR_BAR_DESIGN_VARIABLES)}); got {X.shape}")
        m = X[:, _MATERIAL_COLS]
        if not np.all(np.isfinite(m)) or np.any(m < 0) or np.any(m >= len(self.materials)):
            raise ValueError(f"the material columns must lie in [0, {len(self.materials)})")
        X = X.copy()
        X[:, _MATERIAL_COLS] = np.floor(m)
        return X

    def link_properties(self, X: npt.ArrayLike) -> tuple[FloatArray, FloatArray, npt.NDArray[np.int_]]:
        """(N, 4) lengths (mm), (N, 2, 4) per-link (rho, E, h, a) and (N, 2) material indices."""
        X = self._decode(X)
        idx = X[:, _MATERIAL_COLS].astype(int)
        props = np.stack([np.column_stack([self._props[0][idx[:, j]], self._props[1][idx[:, j]],
                                           X[:, 5 + 3 * j], X[:, 6 + 3 * j]]) for j in range(2)], axis=1)
        return X[:, :4], props, idx

    def responses(self, X: npt.ArrayLike) -> Responses:
        """All responses (SI) of designs ``X`` (either encoding), simulated as this problem does."""
        lengths, props, _ = self.link_properties(X)
        sp = self.synthesis_problem
        return simulate_four_bar(lengths, sp.t, link_properties=props, **sp.model_options)

    def _evaluate(self, X, out, *args, **kwargs):
        lengths, props, idx = self.link_properties(X)
        sp = self.synthesis_problem
        r = simulate_four_bar(lengths, sp.t, link_properties=props, **sp.model_options)
        valid = np.asarray(r["valid"], dtype=bool)
        errors = sp.response_errors(r)
        err = sp._objectives(errors)[:, 0]
        # link masses (kg): exact from the variables, also for designs that do not assemble
        mass = sum(props[:, j, 0] * props[:, j, 2] * props[:, j, 3] * lengths[:, 2 + j] * 1e-9 for j in range(2))
        l1, l2, l3, l4 = lengths.T
        scale = l1 + l2 + l3 + l4
        g = [(l2 + l4 - l1 - l3) / scale, (l2 + l3 - l1 - l4) / scale, (l1 + l2 - l3 - l4) / scale]
        for j, link in enumerate(LINKS):
            g += margins(r, link, self._props, idx[:, j], self.limits)
        bad = 1e3
        G = np.column_stack([np.nan_to_num(v, nan=bad, posinf=bad) for v in g])
        G[~valid, 3:] = np.maximum(G[~valid, 3:], bad)
        out["E"] = errors
        out["G"] = G
        out["F"] = err[:, None] if self.kind == "error" else np.column_stack([err, mass])
