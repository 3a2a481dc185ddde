"""The paper's benchmark instances by name."""

from __future__ import annotations

import numpy as np

from ..synthesis import Target
from .four_bar import FOUR_BAR_TARGET, TERMS, FourBarMultiObjective, FourBarSynthesis
from .slider_crank import SLIDER_CRANK_TARGET, SliderCrankMultiObjective, SliderCrankSynthesis
from .four_bar_design import FourBarDesign
from .slider_crank_design import SliderCrankDesign

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.problem import Problem

    from ._base import SynthesisProblem

__all__ = ["get_problem", "list_problems", "list_design_problems", "PAPER_MODEL"]

#: The paper's model: two dyads per link, the slider on rigid kinematics (its velocity errors in
#: Table AII depend on no material parameter), a linear model without geometric stiffness nor the
#: rotating-frame term, the 121-point grid over 0.48 s. The damping is ours (the paper gives none).
PAPER_MODEL = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False}
_SC_PAPER = dict(PAPER_MODEL, slider="kinematic")

_REGISTRY: dict[str, tuple[type[SynthesisProblem], dict[str, Any], dict[str, Any]]] = {}
for _s in ("velocity", "acceleration", "displacement", "combined"):
    _REGISTRY[f"slider-crank-{_s}"] = (SliderCrankSynthesis, {"synthesis": _s}, _SC_PAPER)
_REGISTRY["slider-crank-multi"] = (SliderCrankMultiObjective, {}, _SC_PAPER)
_REGISTRY["four-bar-combined"] = (FourBarSynthesis, {"synthesis": "combined"}, PAPER_MODEL)
for _s in TERMS:
    _REGISTRY["four-bar-" + _s.replace("_", "-")] = (FourBarSynthesis, {"synthesis": _s}, PAPER_MODEL)
_REGISTRY["four-bar-multi"] = (FourBarMultiObjective, {}, PAPER_MODEL)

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


def get_problem(name: str, *, target_section: tuple[float, float] = (1.5, 24.0), **overrides: Any) -> Problem:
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
        (``docs/differences.md``). The four-bar uses h = 1.5 mm, a = 24 mm for every link.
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
    if isinstance(name, str) and name.startswith("suite-"):
        # the benchmark suite's instances (flexmech_problems.suite, imported lazily: it builds on
        # this module); fixed problems, cited by name and version, so no overrides
        from ..suite import get_instance

        inst = get_instance(name)
        if overrides or target_section != (1.5, 24.0):
            raise ValueError(f"{name} is a fixed benchmark instance ({inst.id}); it takes no options")
        return inst.problem
    if name not in _REGISTRY:
        raise ValueError(f"unknown problem {name!r}; choose one of {', '.join(list_problems() + list_design_problems())}")
    cls, args, model = _REGISTRY[name]
    kwargs: dict[str, Any] = dict(model, **args)
    kwargs.update(overrides)
    if "target" not in overrides:
        problem_keys = {"synthesis", "weights", "bounds", "normalization", "t", "objectives", "target"}
        model_options = {k: v for k, v in kwargs.items() if k not in problem_keys}
        if name.startswith("slider-crank"):
            design = SLIDER_CRANK_TARGET.copy()
            design[4:6] = np.asarray(target_section, dtype=float)
            kwargs["target"] = Target.from_design("slider-crank", design, kwargs.get("t"), **model_options)
        else:
            kwargs["target"] = Target.from_design("four-bar", FOUR_BAR_TARGET, kwargs.get("t"), **model_options)
    return cls(**kwargs)
