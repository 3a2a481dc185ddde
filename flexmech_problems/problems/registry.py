"""The paper's benchmark instances by name."""

from __future__ import annotations

import numpy as np

from pathlib import Path

from ..mechanics import MODEL_PRESETS, TARGET_SECTION, ModelOptions, get_mechanism, list_mechanisms, register_mechanism
from ..mechanics.linkage import Linkage, linkage_mechanism, load_linkage
from ..synthesis import Target
from .four_bar import FourBarMultiObjective, FourBarSynthesis
from .linkage import LinkageMultiObjective, LinkageSynthesis
from .six_bar import SixBarMultiObjective, SixBarSynthesis
from .slider_crank import SliderCrankMultiObjective, SliderCrankSynthesis
from .four_bar_design import FourBarDesign
from .slider_crank_design import SliderCrankDesign

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from typing import Any

    from pymoo.core.problem import Problem

    from ._base import SynthesisProblem

__all__ = ["get_problem", "list_problems", "list_design_problems", "paper_model", "register_linkage",
           "register_problems", "register_problem_provider", "PAPER_MODEL", "BUILT_IN"]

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

#: problem name -> (class, its arguments, mechanism); the names come from the mechanism's spec
#: ("<mechanism>-<term>", "-combined", "-multi")
_REGISTRY: dict[str, tuple[type[SynthesisProblem], dict[str, Any], str]] = {}
#: the mechanisms whose problems :func:`list_problems` lists by default (the paper's benchmark)
_PAPER: set[str] = set()
#: mechanisms a linkage file may not replace (the package's own)
BUILT_IN = ("slider-crank", "four-bar", "six-bar")
#: the names registered from linkage files in this process (these may be registered again)
_FROM_FILES: set[str] = set()


def paper_model(mechanism: str) -> dict[str, Any]:
    """The paper's model options (``ModelOptions.preset("paper")``) that ``mechanism`` accepts."""
    spec = get_mechanism(mechanism)
    return {k: v for k, v in MODEL_PRESETS["paper"].items() if k in spec.options}


def register_problems(mechanism: str, single: type[SynthesisProblem], multi: type[SynthesisProblem], *,
                      paper: bool = False, arguments: dict[str, Any] | None = None) -> None:
    """Register the syntheses of a registered mechanism under ``"<mechanism>-<term>"`` (each of
    its spec's terms, ``_`` written ``-``), ``"<mechanism>-combined"`` and ``"<mechanism>-multi"``.

    ``single(synthesis=..., target=..., **model_options)`` and ``multi(target=...,
    **model_options)`` are :class:`SynthesisProblem` subclasses for that mechanism; ``arguments``
    are passed to both as well (e.g. ``{"mechanism": name}`` for :class:`LinkageSynthesis`).
    ``paper``: the instances belong to the paper's benchmark (listed by :func:`list_problems`
    without ``everything``).
    """
    spec = get_mechanism(mechanism)
    for key in [k for k, v in _REGISTRY.items() if v[2] == spec.name]:  # a linkage registered again
        del _REGISTRY[key]
    extra = dict(arguments or {})
    for term in spec.term_names + ("combined",):
        _REGISTRY[f"{spec.name}-{term.replace('_', '-')}"] = (single, {**extra, "synthesis": term}, spec.name)
    _REGISTRY[f"{spec.name}-multi"] = (multi, extra, spec.name)
    if paper:
        _PAPER.add(spec.name)


register_problems("slider-crank", SliderCrankSynthesis, SliderCrankMultiObjective, paper=True)
register_problems("four-bar", FourBarSynthesis, FourBarMultiObjective, paper=True)
register_problems("six-bar", SixBarSynthesis, SixBarMultiObjective)


def register_linkage(linkage: Linkage | str | os.PathLike[str], **spec_options: Any) -> str:
    """Register a linkage as a mechanism with its problems; returns the mechanism's name.

    After it, :func:`~flexmech_problems.get_mechanism`, ``Target.from_design``,
    :func:`get_problem` (``"<name>-combined"``, ``"<name>-multi"``, ``"<name>-<term>"``, built on
    :class:`LinkageSynthesis` and :class:`LinkageMultiObjective`) and the ``flexmech`` workflow
    know it. A name registered from a linkage before is replaced (a file edited and read again);
    the package's own mechanisms (:data:`BUILT_IN`) and others registered by code are not.

    Parameters
    ----------
    linkage : Linkage or path
        A :class:`~flexmech_problems.mechanics.linkage.Linkage`, or a TOML file
        (:func:`~flexmech_problems.mechanics.linkage.load_linkage`).
    **spec_options
        Passed to :func:`~flexmech_problems.mechanics.linkage.linkage_mechanism` (``name``,
        ``combined``, ``bounds``, ...).

    Raises
    ------
    ValueError
        For a file that does not describe a linkage (the message names key and value), a linkage
        without a reference design, or a name taken by another mechanism.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> name = register_linkage("studies/linkages/four_bar_slider.toml")
    >>> name, fm.get_problem(f"{name}-combined").n_var
    ('four-bar-slider', 5)
    """
    if not isinstance(linkage, Linkage):
        linkage = load_linkage(Path(linkage))
    spec = linkage_mechanism(linkage, **spec_options)
    if spec.name in BUILT_IN or (spec.name in list_mechanisms() and spec.name not in _FROM_FILES):
        raise ValueError(f"the linkage's name {spec.name!r} is a registered mechanism already; rename the linkage "
                         f"(e.g. name = \"my-{spec.name}\" in its file) or use the registered one")
    register_mechanism(spec, replace=True)
    _FROM_FILES.add(spec.name)
    register_problems(spec.name, LinkageSynthesis, LinkageMultiObjective, arguments={"mechanism": spec.name})
    return spec.name

#: design problems (a catalogue material, strength limits; full model, docs/well_posed.md):
#: name -> (class, kind); they build their own target (Table I with their model)
_DESIGN = {"slider-crank-design": (SliderCrankDesign, "error"),
           "slider-crank-error-mass": (SliderCrankDesign, "error-mass"),
           "slider-crank-lightest": (SliderCrankDesign, "lightest"),
           "four-bar-design": (FourBarDesign, "error"),
           "four-bar-error-mass": (FourBarDesign, "error-mass")}


def list_problems(*, everything: bool = False) -> list[str]:
    """Names of the paper's instances accepted by :func:`get_problem` (see also
    :func:`list_design_problems`); with ``everything``, also those of the other registered
    mechanisms (the six-bar's, a registered linkage's).

    Examples
    --------
    >>> "six-bar-combined" in list_problems(), "six-bar-combined" in list_problems(everything=True)
    (False, True)
    """
    return sorted(k for k, v in _REGISTRY.items() if everything or v[2] in _PAPER)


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
        raise ValueError(f"unknown problem {name!r}; choose one of "
                         f"{', '.join(list_problems(everything=True) + list_design_problems())}")
    cls, args, mechanism = _REGISTRY[name]
    spec = get_mechanism(mechanism)
    model = paper_model(mechanism) if options is None else spec.keywords(options)
    kwargs: dict[str, Any] = dict(model, **args)
    kwargs.update(overrides)
    if "target" not in overrides:
        problem_keys = {"synthesis", "weights", "bounds", "normalization", "t", "objectives", "target", "mechanism"}
        model_options = {k: v for k, v in kwargs.items() if k not in problem_keys}
        design = spec.reference_design()  # Table I for the paper's two
        names = spec.variable_names
        if "h" in names and "a" in names:
            design[[names.index("h"), names.index("a")]] = np.asarray(target_section, dtype=float)
        kwargs["target"] = Target.from_design(mechanism, design, kwargs.get("t"), **model_options)
    return cls(**kwargs)
