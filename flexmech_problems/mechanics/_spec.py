"""What a mechanism is, declared once: :class:`MechanismSpec` and its parts.

Every layer above the physics (targets, problems, the command line, configurations, reports,
plots) reads a mechanism's spec from :func:`~flexmech_problems.get_mechanism` instead of
branching on its name. The contract a new mechanism fulfils is in :class:`MechanismSpec`'s
docstring and in ``docs/architecture.md`` ("How to add a mechanism").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._options import ModelOptions

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping
    from typing import Any

    import numpy.typing as npt

    from .responses import Responses

__all__ = ["DesignVariable", "MechanismSpec", "PlotPanel", "ResponseInfo", "SynthesisTerm"]

#: the shapes a response may have, per design (``N`` designs, ``n_t`` times)
SHAPES = ("series", "path", "per-design", "frequencies")


@dataclass(frozen=True)
class DesignVariable:
    """One design variable: its name, unit (the paper's: mm, kg/m^3, Pa) and paper bounds.

    ``bounds`` is ``(low, high)`` in ``unit`` from the paper's Table II/III, or None where the
    paper gives none (a user's linkage); ``description`` is a short human-readable name;
    ``kind`` is a linkage variable's kind (``"length"``, ``"coordinate"``, ``"density"``,
    ``"modulus"``, ``"section"``; empty for the paper's two).
    """

    name: str
    unit: str
    bounds: tuple[float, float] | None = None
    description: str = ""
    kind: str = ""

    @property
    def signed(self) -> bool:
        """A coordinate (a ground pivot's x or y, mm): zero or negative allowed, where every
        other variable must be > 0."""
        return self.kind == "coordinate"


@dataclass(frozen=True)
class ResponseInfo:
    """One response of the simulator, in SI.

    ``shape`` is one of ``"series"`` ((N, n_t)), ``"path"`` ((N, n_t, 2), x and y),
    ``"per-design"`` ((N,)) or ``"frequencies"`` ((N, n_modes)); without the design axis for a
    single design.
    """

    key: str
    unit: str
    shape: str = "series"
    description: str = ""

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ValueError(f"ResponseInfo {self.key!r}: shape = {self.shape!r}; choose one of {', '.join(SHAPES)}")


@dataclass(frozen=True)
class SynthesisTerm:
    """One synthesisable response: the term ``name`` of an error (Eq. 24) on the response ``key``.

    ``label`` is what plots and tables call it (e.g. ``"slider velocity (Eq. 27)"``).
    """

    name: str
    key: str
    label: str


@dataclass(frozen=True)
class PlotPanel:
    """One panel of the simulation figure: the responses ``keys`` drawn in ``unit`` (SI) under
    the axis label ``label``."""

    keys: tuple[str, ...]
    unit: str
    label: str


@dataclass(frozen=True, kw_only=True)
class MechanismSpec:
    """A mechanism, declared: everything the layers above the physics need to know about it.

    The contract of a mechanism (what the registry, :func:`~flexmech_problems.get_mechanism`,
    relies on; ``docs/architecture.md`` walks through adding one):

    * ``name``: the registry name, lower case with hyphens (``"slider-crank"``); ``aliases``
      other spellings accepted by the command line (``"slidercrank"``); ``title`` how messages
      call it (``"slider-crank"`` in "for the slider-crank").
    * ``variables``: the design vector, in order, with units in the paper's convention (mm,
      kg/m^3, Pa) and the paper's bounds where they exist.
    * ``simulator``: ``simulator(X, t=None, *, <options>, <parameters>, options=None) ->
      Responses``, vectorised over designs ``X`` (N, n_var) or (n_var,), accepting every
      :class:`ModelOptions` field named in ``options`` as a keyword and ``options=ModelOptions``;
      invalid designs are masked (``valid``, ``reason``), never raised on.
    * ``responses``: the responses it returns (key, SI unit, shape); every key named by
      ``terms``, ``plot_panels`` and ``rigid`` is among them.
    * ``options``: the :class:`ModelOptions` fields it accepts; ``parameters``: its other keyword
      parameters with their defaults (e.g. the four-bar's material ``rho, E, h, a``), which
      configurations may also set.
    * ``terms``: the synthesisable responses, in the order of the combined synthesis;
      ``weights``: the combined synthesis's weight per term (the paper's Eq. 29 or 30).
    * ``assembles(X) -> (ok (N,), reason (N,))``: whether each design can run its whole motion;
      ``design_error(x) -> str | None``: for one design, the user-facing sentence saying why it
      cannot (None when it can); ``check_box(box)``: raise ``ValueError`` with a one-line fix
      when no design in ``{name: (low, high)}`` can assemble (or do nothing).
    * ``reference_designs``: named designs in paper units, read from package data; the default
      target is ``"table_I"`` where there is one (the paper's two), else the first (a linkage's
      example design); ``reference_design(name)`` returns a copy.
    * ``margin_names`` and ``margins(X) -> (N, len(margin_names))`` (optional): the assembly
      conditions as normalised margins, ``<= 0`` where a design meets them (a problem's
      constraints ``g <= 0``); the paper's two write theirs in their problems instead.
    * ``plot_panels``: the panels of the simulation figure; ``rigid(x, t, omega)``: the
      responses of the rigid mechanism (closed form), ``{key: array}`` in SI, drawn as a
      reference.

    Registering it is one line, :func:`~flexmech_problems.mechanics.register_mechanism` (the
    built-in mechanisms are registered in ``mechanics/_registry.py``); its problems register in
    ``problems/registry.py``.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> spec = fm.get_mechanism("four-bar")
    >>> spec.variable_names, spec.units
    (('l1', 'l2', 'l3', 'l4'), ('mm', 'mm', 'mm', 'mm'))
    >>> spec.reference_design("table_I")
    array([285., 100., 250., 250.])
    >>> r = spec.simulate(spec.reference_design(), fm.ModelOptions.preset("paper"))
    >>> r["coupler_midpoint"].shape
    (121, 2)
    """

    name: str
    title: str
    aliases: tuple[str, ...] = ()
    variables: tuple[DesignVariable, ...]
    responses: tuple[ResponseInfo, ...]
    simulator: Callable[..., Responses]
    options: tuple[str, ...]
    parameters: Mapping[str, Any] = field(default_factory=dict)
    terms: tuple[SynthesisTerm, ...]
    weights: Mapping[str, float]
    assembles: Callable[[npt.ArrayLike], tuple[np.ndarray, np.ndarray]]
    design_error: Callable[[np.ndarray], str | None]
    check_box: Callable[[Mapping[str, tuple[float, float]]], None]
    reference_designs: Mapping[str, tuple[float, ...]]
    plot_panels: tuple[PlotPanel, ...] = ()
    rigid: Callable[[np.ndarray, np.ndarray, float], dict[str, np.ndarray]] | None = None
    margin_names: tuple[str, ...] = ()
    margins: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        names = self.variable_names
        if len(set(names)) != len(names):
            raise ValueError(f"mechanism {self.name!r}: duplicate design variable names {names}")
        bad = [o for o in self.options if o not in ModelOptions.names()]
        if bad:
            raise ValueError(f"mechanism {self.name!r}: options {bad} are not ModelOptions fields "
                             f"({', '.join(ModelOptions.names())})")
        keys = {r.key for r in self.responses}
        used = [t.key for t in self.terms] + [k for p in self.plot_panels for k in p.keys]
        missing = sorted({k for k in used if k not in keys})
        if missing:
            raise ValueError(f"mechanism {self.name!r}: responses {missing} are used but not declared")
        if set(self.weights) != {t.name for t in self.terms}:
            raise ValueError(f"mechanism {self.name!r}: weights {sorted(self.weights)} must name every term "
                             f"{[t.name for t in self.terms]}")
        if not self.reference_designs:
            raise ValueError(f"mechanism {self.name!r}: reference_designs needs at least one design (the default target)")
        for key, design in self.reference_designs.items():
            if len(design) != len(names):
                raise ValueError(f"mechanism {self.name!r}: reference design {key!r} has {len(design)} values; "
                                 f"the design vector has {len(names)}")

    # -- derived views ------------------------------------------------------------------------
    @property
    def variable_names(self) -> tuple[str, ...]:
        """Names of the design variables, in design-vector order."""
        return tuple(v.name for v in self.variables)

    @property
    def units(self) -> tuple[str, ...]:
        """Units of the design variables (mm, kg/m^3, Pa), in design-vector order."""
        return tuple(v.unit for v in self.variables)

    @property
    def n_var(self) -> int:
        """Length of the design vector."""
        return len(self.variables)

    @property
    def bounds(self) -> dict[str, tuple[float, float]]:
        """``{name: (low, high)}`` of the variables the paper bounds (paper units)."""
        return {v.name: v.bounds for v in self.variables if v.bounds is not None}

    @property
    def term_names(self) -> tuple[str, ...]:
        """Names of the synthesisable responses, in the combined synthesis's order."""
        return tuple(t.name for t in self.terms)

    def response(self, key: str) -> ResponseInfo:
        """The declared response ``key``; ``KeyError`` names the declared ones."""
        for r in self.responses:
            if r.key == key:
                return r
        raise KeyError(f"the {self.title} has no response {key!r}; it has {', '.join(r.key for r in self.responses)}")

    @property
    def default_design_name(self) -> str:
        """The reference design that is the default target: ``"table_I"`` where the paper gives
        one, else the first declared."""
        return "table_I" if "table_I" in self.reference_designs else next(iter(self.reference_designs))

    def reference_design(self, name: str | None = None) -> np.ndarray:
        """A reference design (paper units) as a fresh float array; the default target
        (:attr:`default_design_name`: ``"table_I"`` for the paper's two) by default."""
        name = self.default_design_name if name is None else name
        if name not in self.reference_designs:
            raise ValueError(f"reference design = {name!r}: the {self.title} has {', '.join(self.reference_designs)}")
        return np.array(self.reference_designs[name], dtype=float)

    def keywords(self, options: ModelOptions | Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Simulator keywords from ``options``: a :class:`ModelOptions` gives the fields this
        mechanism accepts; a dict is passed through (the historical keyword form)."""
        if options is None:
            return {}
        if isinstance(options, ModelOptions):
            return options.as_dict(self.options)
        return dict(options)

    def simulate(self, X: npt.ArrayLike, options: ModelOptions | Mapping[str, Any] | None = None,
                 t: npt.ArrayLike | None = None, **parameters: Any) -> Responses:
        """Simulate designs ``X`` (N, n_var) in paper units with ``options`` at times ``t`` (s).

        ``options`` is a :class:`ModelOptions` (its fields this mechanism accepts are used) or a
        dict of simulator keywords; ``parameters`` are the mechanism's own keywords (e.g. the
        four-bar's ``rho``). Returns the simulator's :class:`Responses`, SI.
        """
        return self.simulator(X, t, **self.keywords(options), **parameters)
