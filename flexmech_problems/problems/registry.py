"""The paper's benchmark instances by name."""

from __future__ import annotations

import numpy as np

from ..mechanics import MODEL_PRESETS, TARGET_SECTION, ModelOptions, get_mechanism
from ..synthesis import Target
from .four_bar import FourBarMultiObjective, FourBarSynthesis
from .slider_crank import SliderCrankMultiObjective, SliderCrankSynthesis
from .four_bar_design import FourBarDesign
from .slider_crank_design import SliderCrankDesign

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.problem import Problem

    from ._base import SynthesisProblem

__all__ = ["get_problem", "list_problems", "list_design_problems", "paper_model", "register_problems",
           "register_problem_provider", "PAPER_MODEL"]

#: name prefix -> factory(name, *, overrides, options, target_section) of problems declared by a
#: package above this one (register_problem_provider)
_PROVIDERS: dict[str, Any] = {}


def register_problem_provider(prefix: str, factory: Any) -> None:
    """Let :func:`get_problem` build every problem whose name starts with ``prefix`` by calling
    ``factory(name, *, overrides, options, target_section)``.

    How a package above the problems layer (the benchmark suite, ``"suite-"``) makes its problems
    reachable by name without this module importing it.
    """
    if not isinstance(prefix, str) or not prefix:
        raise ValueError(f"prefix must be a non-empty string; got {prefix!r}")
    _PROVIDERS[prefix] = factory

#: The paper's model: two dyads per link, the slider on rigid kinematics (its velocity errors in
#: Table AII depend on no material parameter), a linear model without geometric stiffness nor the
#: rotating-frame term, the 121-point grid over 0.48 s. The damping is ours (the paper gives none).
#: These are the options every mechanism shares; :func:`paper_model` adds the slider's.
PAPER_MODEL = {k: v for k, v in MODEL_PRESETS["paper"].items() if k != "slider"}

#: per mechanism: the single-objective and the multi-objective synthesis class; the problems'
#: names come from the mechanism's spec ("<mechanism>-<term>", "-combined", "-multi")
_CLASSES: dict[str, tuple[type[SynthesisProblem], type[SynthesisProblem]]] = {}
_REGISTRY: dict[str, tuple[type[SynthesisProblem], dict[str, Any], str]] = {}


def paper_model(mechanism: str) -> dict[str, Any]:
    """The paper's model options (``ModelOptions.preset("paper")``) that ``mechanism`` accepts."""
    spec = get_mechanism(mechanism)
    return {k: v for k, v in MODEL_PRESETS["paper"].items() if k in spec.options}


def register_problems(mechanism: str, single: type[SynthesisProblem], multi: type[SynthesisProblem]) -> None:
    """Register the syntheses of a registered mechanism under ``"<mechanism>-<term>"`` (each of
    its spec's terms, ``_`` written ``-``), ``"<mechanism>-combined"`` and ``"<mechanism>-multi"``.

    ``single(synthesis=..., target=..., **model_options)`` and ``multi(target=...,
    **model_options)`` are :class:`SynthesisProblem` subclasses for that mechanism.
    """
    spec = get_mechanism(mechanism)
    _CLASSES[spec.name] = (single, multi)
    for term in spec.term_names + ("combined",):
        _REGISTRY[f"{spec.name}-{term.replace('_', '-')}"] = (single, {"synthesis": term}, spec.name)
    _REGISTRY[f"{spec.name}-multi"] = (multi, {}, spec.name)


register_problems("slider-crank", SliderCrankSynthesis, SliderCrankMultiObjective)
register_problems("four-bar", FourBarSynthesis, FourBarMultiObjective)

#: design problems (a catalogue material, strength limits; full model, docs/well_posed.md):
#: name -> (class, kind); they build their own target (Table I with their model)
_DESIGN = {"slider-crank-design": (SliderCrankDesign, "error"),
           "slider-crank-error-mass": (SliderCrankDesign, "error-mass"),
           "slider-crank-lightest": (SliderCrankDesign, "lightest"),
           "four-bar-design": (FourBarDesign, "error"),
           "four-bar-error-mass": (FourBarDesign, "error-mass")}


def list_problems() -> list[str]:
    """Names of the paper's instances accepted by :func:`get_problem` (see also
    :func:`list_design_problems`)."""
    return sorted(_REGISTRY)


def list_design_problems() -> list[str]:
    """Names of the design problems accepted by :func:`get_problem` (a catalogue material and
    strength limits, unique answers: ``docs/well_posed.md``); :func:`list_problems` lists the
    paper's instances."""
    return sorted(_DESIGN)


def get_problem(name: str, *, target_section: tuple[float, float] = TARGET_SECTION,
                options: ModelOptions | None = None, **overrides: Any) -> Problem:
    """A synthesis problem configured as in the paper.

    Parameters
    ----------
    name : str
        One of :func:`list_problems`, e.g. ``"slider-crank-combined"``, ``"four-bar-combined"``,
        ``"slider-crank-multi"``, or a design problem (``"slider-crank-design"``,
        ``"slider-crank-error-mass"``, ``"slider-crank-lightest"``, ``"four-bar-design"``,
        ``"four-bar-error-mass"``: see :class:`SliderCrankDesign` and :class:`FourBarDesign`;
        ``target_section`` does not apply to them).
    target_section : (float, float)
        Slider-crank target rod section ``(h, a)`` in mm. Table I gives only the area
        (0.36e-4 m^2); the paper's Table AIV optima match 1.5 x 24 and not 1.2 x 30
        (``docs/differences.md``). The four-bar uses h = 1.5 mm, a = 24 mm for every link. It
        sets the ``h`` and ``a`` of any mechanism whose design vector has them.
    options : ModelOptions, optional
        The model in one object, replacing the paper's (its fields the mechanism accepts);
        ``overrides`` still apply on top.
    **overrides
        Model options or problem arguments replacing the paper's (e.g.
        ``geometric_stiffness=True``, ``normalization="target"``, ``bounds={...}``).

    Examples
    --------
    >>> p = get_problem("slider-crank-combined")
    >>> p.n_var, p.n_obj, p.n_ieq_constr
    (6, 1, 2)
    >>> float(p.pareto_front()[0, 0])
    0.0
    """
    if name in _DESIGN:
        cls, kind = _DESIGN[name]
        return cls(kind, **overrides)
    for prefix, factory in _PROVIDERS.items():
        if isinstance(name, str) and name.startswith(prefix):
            # problems another package declares by name (the benchmark suite's "suite-" instances);
            # it registers itself from above this layer, so this module never imports it
            return factory(name, overrides=overrides, options=options, target_section=target_section)
    if name not in _REGISTRY:
        raise ValueError(f"unknown problem {name!r}; choose one of {', '.join(list_problems() + list_design_problems())}")
    cls, args, mechanism = _REGISTRY[name]
    spec = get_mechanism(mechanism)
    model = paper_model(mechanism) if options is None else spec.keywords(options)
    kwargs: dict[str, Any] = dict(model, **args)
    kwargs.update(overrides)
    if "target" not in overrides:
        problem_keys = {"synthesis", "weights", "bounds", "normalization", "t", "objectives", "target"}
        model_options = {k: v for k, v in kwargs.items() if k not in problem_keys}
        design = spec.reference_design("table_I")
        names = spec.variable_names
        if "h" in names and "a" in names:
            design[[names.index("h"), names.index("a")]] = np.asarray(target_section, dtype=float)
        kwargs["target"] = Target.from_design(mechanism, design, kwargs.get("t"), **model_options)
    return cls(**kwargs)
