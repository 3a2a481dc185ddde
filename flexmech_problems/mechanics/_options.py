"""Model options: one frozen, validated object instead of loose keywords.

:class:`ModelOptions` holds the choices of the kineto-elastodynamic model that are not design
variables (mesh, damping, which physical terms are kept, the crank speed, the slider). Every
simulator accepts ``options=ModelOptions(...)`` beside its historical keywords; problems,
targets, the command line and configurations read their defaults from here, so that there is one
source for them (the fused slider-crank kernel used to recover them from a signature).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ._checks import (
    ELEMENTS_WHY,
    MAX_ELEMENTS,
    NUMERIC_RANGE,
    check_bool,
    check_choice,
    check_in_range,
    check_int,
    check_positive_scalar,
)

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    from typing import Any

__all__ = ["ModelOptions", "MODEL_PRESETS", "SLIDERS", "INITIAL_STATES"]

SLIDERS = ("elastic", "kinematic")
INITIAL_STATES = ("quasi-static", "undeformed")

#: named presets: ``"full"`` is the package's physics (the defaults), ``"paper"`` the seed paper's
#: linear model as the problem registry configures its benchmark: two dyads per link, no
#: geometric stiffness nor rotating-frame term (its Eq. 2 drops them), the slider on rigid
#: kinematics (its Table AII velocity errors depend on no material parameter: docs/differences.md)
MODEL_PRESETS = {
    "full": {},
    "paper": {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False, "slider": "kinematic"},
}


@dataclass(frozen=True, kw_only=True)
class ModelOptions:
    """The model options of every simulator, validated on construction.

    Parameters
    ----------
    omega : float
        Crank angular velocity in rad/s (default 26.18, the paper's Table I: 250 rpm).
    zeta : float
        Modal damping ratio of every mode, in [0, 1) (default 0.02; the paper gives none).
    n_elements : int
        Dyad (Euler-Bernoulli) elements per flexible link, 2 to 64 (default 2, the paper's).
    slider : {"elastic", "kinematic"}
        Mechanisms with a slider only: ``"elastic"`` puts the slider mass on the rod's free axial
        end; ``"kinematic"`` makes the slider follow rigid kinematics.
    slider_mass : float
        Slider mass in kg, >= 0 (default 0.245, Table I); mechanisms with a slider only.
    initial_state : {"quasi-static", "undeformed"}
        Start balanced against the ``t = 0`` inertial load, or from rest undeformed.
    geometric_stiffness : bool
        Include the links' geometric (axial-load) stiffness (default True).
    rotating_frame : bool
        Include the centripetal term of the elastic field in each link's frame (default True).
    max_step : float
        Largest internal time step in s, > 0 (default 4e-3, the paper's output step).

    Raises
    ------
    ValueError
        Naming the option, its value and the allowed range or choices.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> fm.ModelOptions(n_elements=4).n_elements
    4
    >>> fm.ModelOptions.preset("paper").geometric_stiffness
    False
    >>> fm.ModelOptions(zeta=1.5)
    Traceback (most recent call last):
    ...
    ValueError: zeta (-) must be finite and in [0, 1); got 1.5
    """

    omega: float = 26.18
    zeta: float = 0.02
    n_elements: int = 2
    slider: str = "elastic"
    slider_mass: float = 0.245
    initial_state: str = "quasi-static"
    geometric_stiffness: bool = True
    rotating_frame: bool = True
    max_step: float = 4e-3

    def __post_init__(self) -> None:
        # the same checks (and messages) as the simulators', so either path refuses alike
        check_in_range(self.omega, "omega", "rad/s", *NUMERIC_RANGE["rad/s"])
        check_positive_scalar(self.zeta, "zeta", "-", allow_zero=True, upper=1.0)
        check_int(self.n_elements, "n_elements", 2, MAX_ELEMENTS, ELEMENTS_WHY)
        check_choice(self.slider, "slider", SLIDERS)
        check_positive_scalar(self.slider_mass, "slider_mass", "kg", allow_zero=True, upper=NUMERIC_RANGE["kg"][1])
        check_choice(self.initial_state, "initial_state", INITIAL_STATES)
        check_bool(self.geometric_stiffness, "geometric_stiffness")
        check_bool(self.rotating_frame, "rotating_frame")
        check_positive_scalar(self.max_step, "max_step", "s")

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Every option's name, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """``{name: default}`` of every option."""
        return {f.name: f.default for f in dataclasses.fields(cls)}

    @classmethod
    def preset(cls, name: str, **overrides: Any) -> ModelOptions:
        """The options of a named preset (:data:`MODEL_PRESETS`: ``"full"`` or ``"paper"``)
        with ``overrides`` on top."""
        if name not in MODEL_PRESETS:
            raise ValueError(f"model preset = {name!r}: choose one of {', '.join(MODEL_PRESETS)}")
        return cls.from_mapping({**MODEL_PRESETS[name], **overrides})

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any] | None) -> ModelOptions:
        """Options from a dict; an unknown key raises ``TypeError`` naming it and the allowed ones."""
        values = dict(values or {})
        unknown = sorted(set(values) - set(cls.names()))
        if unknown:
            raise TypeError(f"unknown model options {unknown}; allowed: {', '.join(cls.names())}")
        return cls(**values)

    def replace(self, **changes: Any) -> ModelOptions:
        """A copy with ``changes`` (validated)."""
        return dataclasses.replace(self, **changes)

    def as_dict(self, names: Iterable[str] | None = None) -> dict[str, Any]:
        """``{name: value}`` of the options in ``names`` (default: all), e.g. the options one
        mechanism accepts (:attr:`MechanismSpec.options`)."""
        keep = self.names() if names is None else tuple(names)
        return {n: getattr(self, n) for n in keep}


def apply_options(options: ModelOptions | None, keywords: dict[str, Any], where: str) -> dict[str, Any]:
    """The simulator keywords ``keywords`` (as passed) with ``options`` applied.

    ``options=None`` returns ``keywords`` unchanged (the historical keyword call). Given
    ``options``, a keyword that differs from its default raises ``TypeError``: the two ways of
    setting one option must not silently disagree.
    """
    if options is None:
        return keywords
    if not isinstance(options, ModelOptions):
        raise TypeError(f"{where}: options must be a ModelOptions; got {type(options).__name__}")
    defaults = ModelOptions.defaults()
    clash = [k for k, v in keywords.items() if not _same(v, defaults[k]) and not _same(v, getattr(options, k))]
    if clash:
        raise TypeError(f"{where}: give the model options either as options=ModelOptions(...) or as keywords, "
                        f"not both; got options= and {', '.join(f'{k}={keywords[k]!r}' for k in clash)}")
    return {k: getattr(options, k) for k in keywords}


def _same(a, b) -> bool:
    # True == 1 in Python: a bool and a number are different settings here
    return isinstance(a, bool) == isinstance(b, bool) and bool(a == b)
