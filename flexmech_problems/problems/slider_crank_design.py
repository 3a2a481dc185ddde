"""Slider-crank design problems with unique answers: a real material, a section that survives.

The paper's synthesis picks density and Young's modulus independently and its responses fix only
a few groups of the six variables (``docs/well_posed.md``), so its optima are arbitrary points of a
set. Here the designer picks a *material* from the catalogue (:func:`fm.list_materials`), the
crank and rod lengths and the rod's section, and the rod must survive: stress below yield, the
alternating stress below the fatigue strength, a margin against buckling and a first bending mode
well above the crank's frequency.

Target and model (every design problem): the Table I design (l2 = 50 mm, l3 = 350 mm, rho = 2660
kg/m^3, E = 71 GPa, 1.5 mm x 24 mm rod) simulated with the *full* model of
:func:`flexmech_problems.simulate_slider_crank` (elastic slider, geometric stiffness, rotating
frame) on 8 elements per rod (stress converged to ~1 %, ``tests/mechanics/test_stress.py``). With
the paper's reduced model the material and width would again drop out of the responses.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from ..mechanics import get_material, list_materials, material_table
from .slider_crank import SliderCrankSynthesis

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds, FloatArray
    from ..mechanics import Responses
    from ..synthesis import Target

__all__ = [
    "SliderCrankDesign",
    "DESIGN_MODEL",
    "DESIGN_BOUNDS",
    "DESIGN_LIMITS",
    "DESIGN_VARIABLES",
    "LIGHTEST_WEIGHTS",
    "parse_box",
    "parse_limits",
    "margins",
]

#: Model of the design problems: the full model on 8 elements per rod (the stress needs a
#: converged mesh; 2 elements overestimate it by ~16 %).
DESIGN_MODEL = {"n_elements": 8, "slider": "elastic", "geometric_stiffness": True, "rotating_frame": True}
DESIGN_VARIABLES = ("l2", "l3", "material", "h", "a")
DESIGN_UNITS = ("mm", "mm", "-", "mm", "mm")
#: l2 and l3 as in Table II; the section wider than Table II's 1-2 mm x 20-30 mm, since a
#: steel or magnesium rod needs another section than aluminium to match the same target.
DESIGN_BOUNDS = {"l2": (20.0, 80.0), "l3": (200.0, 500.0), "h": (0.5, 4.0), "a": (5.0, 40.0)}
#: Default design limits (configurable by keyword): safety factors on yield and on fatigue
#: strength, the smallest buckling safety factor, the smallest first bending frequency in
#: multiples of the crank frequency, and the epsilon of "slider-crank-lightest".
DESIGN_LIMITS = {"yield_safety": 2.0, "fatigue_safety": 2.0, "buckling_safety": 3.0,
                 "frequency_ratio": 5.0, "epsilon": 1e-3}
KINDS = ("error", "error-mass", "lightest")
#: Default error of "slider-crank-lightest": the slider's motion (Eq. 29 with alpha = 0, beta =
#: gamma = 1/2). With the rod-deflection term as well (Eq. 29's weights), the target fixes the
#: rod's mass through the slider-to-rod mass ratio: every catalogue material then reaches the same
#: lightest mass (0.03160 kg to 0.03 %, measured with DE per material), so the material is not
#: determined; against the slider's motion alone the rod's mass is free and the strength,
#: buckling and frequency limits choose it (docs/well_posed.md).
LIGHTEST_WEIGHTS = {"velocity": 0.5, "acceleration": 0.5}


def parse_limits(given):
    """:data:`DESIGN_LIMITS` updated with the given (not None) values, each finite and > 0."""
    limits = dict(DESIGN_LIMITS)
    for k, v in given.items():
        if v is not None:
            v = float(v)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{k} must be finite and > 0; got {v!r}")
            limits[k] = v
    return limits


def parse_box(bounds, defaults):
    """``defaults`` ``{name: (low, high)}`` (mm) updated with ``bounds``, checked."""
    box = dict(defaults)
    if bounds is None:
        return box
    if not isinstance(bounds, dict) or any(k not in box for k in bounds):
        raise ValueError(f"bounds must be a dict with names among {', '.join(box)}; got {bounds!r}")
    for k, pair in bounds.items():
        try:
            lo, hi = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise ValueError(f"bounds[{k!r}] must be a pair (low, high) in mm; got {pair!r}") from None
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"bounds[{k!r}] = ({lo:g}, {hi:g}) mm: need 0 < low < high, finite")
        box[k] = (lo, hi)
    return box


def margins(r, link, props, idx, limits):
    """The four strength/stiffness constraints (G <= 0) of one link from its responses."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return [r[f"{link}_max_stress"] * limits["yield_safety"] / props[2][idx] - 1.0,
                r[f"{link}_stress_amplitude"] * limits["fatigue_safety"] / props[3][idx] - 1.0,
                limits["buckling_safety"] * r[f"{link}_buckling_ratio"] - 1.0,
                limits["frequency_ratio"] / r[f"{link}_frequency_ratio"] - 1.0]


class SliderCrankDesign(Problem):
    """Slider-crank design: lengths, a catalogue material and the rod section, with strength limits.

    Parameters
    ----------
    kind : {"error", "error-mass", "lightest"}
        ``"error"``: minimise the synthesis error (registered as ``"slider-crank-design"``);
        ``"error-mass"``: minimise the error and the rod mass (kg) together
        (``"slider-crank-error-mass"``); ``"lightest"``: minimise the rod mass subject to
        ``error <= epsilon`` (``"slider-crank-lightest"``).
    synthesis : {"combined", "velocity", "acceleration", "displacement"}
        The error: Eq. (29)'s weighted sum (default) or one term.
    materials : sequence of str, optional
        Catalogue names to choose from (default: all of :func:`fm.list_materials`).
    target : Target, optional
        Default: the Table I design simulated with this problem's model.
    weights : dict, optional
        Weights of the combined error (as for :class:`SliderCrankSynthesis`); default Eq. (29)'s
        ``0.4, 0.3, 0.3``, except for ``"lightest"``: :data:`LIGHTEST_WEIGHTS` (the slider's
        motion; pass ``weights=PAPER_WEIGHTS`` for Eq. 29, which leaves the material undetermined).
    normalization, t
        As for :class:`SliderCrankSynthesis`.
    bounds : dict, optional
        ``{name: (low, high)}`` for ``l2``, ``l3``, ``h``, ``a`` (mm); default
        :data:`DESIGN_BOUNDS`.
    yield_safety, fatigue_safety, buckling_safety, frequency_ratio, epsilon : float, optional
        Design limits (defaults :data:`DESIGN_LIMITS`): peak stress <= yield / yield_safety,
        stress amplitude <= fatigue strength / fatigue_safety, buckling safety factor >=
        buckling_safety, first bending frequency >= frequency_ratio x crank frequency, and for
        ``"lightest"`` error <= epsilon.
    **model_options
        Passed to :func:`flexmech_problems.simulate_slider_crank` (default :data:`DESIGN_MODEL`).

    Notes
    -----
    Variables ``l2``, ``l3`` (mm), ``material`` and ``h``, ``a`` (mm). Two encodings of one
    design are accepted by ``evaluate``:

    * mixed (``problem.vars``: pymoo ``Real`` and ``Choice``): rows are dicts, ``material`` a
      catalogue name; for ``MixedVariableGA`` and Optuna's ``suggest_categorical``;
    * continuous, an (N, 5) float array whose ``material`` column ``m`` in
      ``[0, n_materials)`` selects material ``floor(m)`` (equal intervals per material), inside
      ``problem.xl``/``problem.xu``: for any real-coded algorithm (the paper's seven).

    Constraints (``G <= 0``, each normalised by its limit): Eq. (25) ``l2 / l3 - 1``;
    ``sigma_max yield_safety / yield - 1``; ``sigma_a fatigue_safety / fatigue - 1``;
    ``buckling_safety x ratio - 1``; ``frequency_ratio / (f1 / f_crank) - 1``; and for
    ``"lightest"`` ``error / epsilon - 1``. The stress is the rod's outer-fibre
    ``|P| / A + E (h / 2) |kappa|`` (:mod:`flexmech_problems.mechanics.stress`). ``out["E"]``
    holds the error terms; designs the model cannot simulate get error 1e3 and violated
    constraints.

    Examples
    --------
    >>> from pymoo.core.mixed import MixedVariableGA
    >>> from pymoo.optimize import minimize
    >>> p = SliderCrankDesign()
    >>> res = minimize(p, MixedVariableGA(pop_size=10), ("n_evals", 30), seed=1)
    >>> sorted(res.X)
    ['a', 'h', 'l2', 'l3', 'material']
    """

    def __init__(self, kind: str = "error", *, synthesis: str = "combined",
                 materials: Sequence[str] | None = None, target: Target | None = None,
                 weights: Mapping[str, float] | None = None, normalization: str = "candidate",
                 t: npt.ArrayLike | None = None, bounds: Bounds | None = None,
                 yield_safety: float | None = None, fatigue_safety: float | None = None,
                 buckling_safety: float | None = None, frequency_ratio: float | None = None,
                 epsilon: float | None = None, **model_options: Any) -> None:
        from pymoo.core.variable import Choice, Real

        if kind not in KINDS:
            raise ValueError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}")
        self.kind = kind
        self.materials = tuple(list_materials() if materials is None else materials)
        if not self.materials:
            raise ValueError("materials must name at least one catalogue material")
        for m in self.materials:
            get_material(m)  # a clear error for an unknown name
        self._props = material_table(self.materials)
        self.limits = parse_limits(dict(yield_safety=yield_safety, fatigue_safety=fatigue_safety,
                                        buckling_safety=buckling_safety, frequency_ratio=frequency_ratio,
                                        epsilon=epsilon))
        box = parse_box(bounds, DESIGN_BOUNDS)
        self.box = box
        options: dict[str, Any] = dict(DESIGN_MODEL, **model_options)
        if kind == "lightest" and weights is None and synthesis == "combined":
            weights = dict(LIGHTEST_WEIGHTS)
        # the synthesis problem holds the target, the error definition and the engine options;
        # its own bounds (Table II) are not used
        self.synthesis_problem = SliderCrankSynthesis(synthesis, target=target, weights=weights,
                                                      normalization=normalization, t=t, **options)
        sp = self.synthesis_problem
        self.synthesis = synthesis
        self.model_options = sp.model_options
        self.target = sp.target
        self.error_names = sp.error_names
        self.variables = DESIGN_VARIABLES
        self.units = DESIGN_UNITS
        names = ["l2 < l3 (Eq. 25)", "stress <= yield / SF", "amplitude <= fatigue / SF",
                 "buckling safety", "first bending frequency"]
        if kind == "lightest":
            names.append("error <= epsilon")
        self.constraint_names = tuple(names)
        self.objective_names = {"error": ("error",), "error-mass": ("error", "rod mass (kg)"),
                                "lightest": ("rod mass (kg)",)}[kind]
        vars_ = {"l2": Real(bounds=box["l2"]), "l3": Real(bounds=box["l3"]),
                 "material": Choice(options=list(self.materials)),
                 "h": Real(bounds=box["h"]), "a": Real(bounds=box["a"])}
        xl = np.array([box["l2"][0], box["l3"][0], 0.0, box["h"][0], box["a"][0]])
        # the material interval's top is excluded by floor(); 1e-9 below keeps it inside
        xu = np.array([box["l2"][1], box["l3"][1], len(self.materials) - 1e-9, box["h"][1], box["a"][1]])
        super().__init__(vars=vars_, n_obj=len(self.objective_names), n_ieq_constr=len(names), xl=xl, xu=xu)
        self.n_var = len(DESIGN_VARIABLES)
        #: categorical variables for front ends that can sample them (Optuna): name -> options
        self.choices = {"material": list(self.materials)}

    # -- encodings ------------------------------------------------------------------------------
    def material_index(self, X: npt.ArrayLike) -> npt.NDArray[np.int_]:
        """Material indices (N,) of designs in either encoding (see the class notes)."""
        l2, l3, idx, h, a = self._decode(X)
        return idx

    def _decode(self, X):
        if isinstance(X, dict):
            X = [X]
        X = np.asarray(X, dtype=object) if not isinstance(X, np.ndarray) else X
        if X.dtype == object:
            rows = list(X.reshape(-1))
            if not all(isinstance(r, dict) for r in rows):
                X = np.asarray(X.tolist(), dtype=float)
            else:
                try:
                    num = np.array([[float(r[k]) for k in ("l2", "l3", "h", "a")] for r in rows], dtype=float)
                    idx = np.array([self._index_of(r["material"]) for r in rows], dtype=int)
                except KeyError as exc:
                    raise ValueError(f"a design dict lacks the variable {exc.args[0]!r}; the variables "
                                     f"are {', '.join(DESIGN_VARIABLES)}") from None
                return num[:, 0], num[:, 1], idx, num[:, 2], num[:, 3]
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.ndim != 2 or X.shape[1] != 5:
            raise ValueError(f"designs must have 5 columns ({', '.join(DESIGN_VARIABLES)}); got shape {X.shape}")
        m = X[:, 2]
        if not np.all(np.isfinite(m)) or np.any(m < 0) or np.any(m >= len(self.materials)):
            raise ValueError(f"the material column must lie in [0, {len(self.materials)}); got {m[~((m >= 0) & (m < len(self.materials)))][:3]}")
        return X[:, 0], X[:, 1], np.floor(m).astype(int), X[:, 3], X[:, 4]

    def _index_of(self, value):
        if isinstance(value, str):
            if value not in self.materials:
                raise ValueError(f"material {value!r} is not among this problem's: {', '.join(self.materials)}")
            return self.materials.index(value)
        v = float(value)
        if not (0 <= v < len(self.materials)):
            raise ValueError(f"material index {value!r} outside [0, {len(self.materials)})")
        return int(np.floor(v))

    def slider_crank_designs(self, X: npt.ArrayLike) -> FloatArray:
        """The (N, 6) slider-crank designs (Table II variables, paper units) of designs ``X``."""
        l2, l3, idx, h, a = self._decode(X)
        rho, e_mod = self._props[0][idx], self._props[1][idx]
        return np.column_stack([l2, l3, rho, e_mod, h, a])

    # -- evaluation -----------------------------------------------------------------------------
    def responses(self, X: npt.ArrayLike) -> Responses:
        """All responses (SI) of designs ``X`` in either encoding, simulated as this problem does."""
        return self.synthesis_problem.responses(self.slider_crank_designs(X))

    def _evaluate(self, X, out, *args, **kwargs):
        l2, l3, idx, h, a = self._decode(X)
        x6 = np.column_stack([l2, l3, self._props[0][idx], self._props[1][idx], h, a])
        sp = self.synthesis_problem
        r = sp.simulate(x6, sp.t, **sp.model_options)
        valid = np.asarray(r["valid"], dtype=bool)
        errors = sp.response_errors(r)
        err = sp._objectives(errors)[:, 0]
        mass = self._props[0][idx] * h * a * l3 * 1e-9  # kg: exact, also for designs not simulated
        lim = self.limits
        bad = 1e3  # violation given to a response the model could not compute
        g = [l2 / l3 - 1.0] + margins(r, "rod", self._props, idx, lim)
        if self.kind == "lightest":
            g.append(err / lim["epsilon"] - 1.0)
        G = np.column_stack([np.nan_to_num(v, nan=bad, posinf=bad) for v in g])
        G[~valid, 1:] = np.maximum(G[~valid, 1:], bad)
        out["E"] = errors
        out["G"] = G
        out["F"] = {"error": err[:, None], "error-mass": np.column_stack([err, mass]),
                    "lightest": mass[:, None]}[self.kind]

    def describe(self, x: npt.ArrayLike) -> str:
        """A readable report of one design (either encoding): material, section, errors, margins."""
        l2, l3, idx, h, a = self._decode(x if isinstance(x, dict) else np.atleast_2d(np.asarray(x, dtype=object)))
        row = np.array([[l2[0], l3[0], idx[0] + 0.5, h[0], a[0]]])  # the continuous encoding
        r = self.responses(row)
        res = self.evaluate(row, return_values_of=["F", "G", "E"], return_as_dictionary=True)
        mat = get_material(self.materials[idx[0]])
        lines = [f"material {mat.name} ({mat.label})",
                 f"l2 {l2[0]:.6g} mm, l3 {l3[0]:.6g} mm, rod h {h[0]:.6g} mm x a {a[0]:.6g} mm",
                 f"rod mass {r['rod_mass'][0]:.6g} kg",
                 f"peak stress {r['rod_max_stress'][0] / 1e6:.4g} MPa (yield {mat.yield_strength / 1e6:.4g} MPa)",
                 f"stress amplitude {r['rod_stress_amplitude'][0] / 1e6:.4g} MPa "
                 f"(fatigue {mat.fatigue_strength / 1e6:.4g} MPa)",
                 f"buckling safety factor {r['rod_buckling_safety'][0]:.4g}",
                 f"first bending frequency / crank frequency {r['rod_frequency_ratio'][0]:.4g}"]
        for j, n in enumerate(self.error_names):
            lines.append(f"error {n:22s} {res['E'][0, j]:.6g}")
        for j, n in enumerate(self.objective_names):
            lines.append(f"objective {n:18s} {res['F'][0, j]:.6g}")
        for j, n in enumerate(self.constraint_names):
            v = res["G"][0, j]
            lines.append(f"constraint {n:26s} {v:.6g} ({'ok' if v <= 0 else 'violated'})")
        return "\n".join(lines)

