"""Run configurations: defaults, the mechanism-aware checks, and :func:`make_config`.

Parsing of single values is in ``_parsing.py``, the TOML file format in ``_toml.py``.

A configuration is a plain, JSON-serialisable dict. :func:`make_config` builds a complete and
checked one from a TOML file and/or settings (flags override the file); every problem it finds
raises :class:`InputError` with one line saying what is wrong and how to fix it.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from ..mechanics import MECHANISMS, ModelOptions, canonical_mechanism, get_mechanism, list_mechanisms
from ..problems import paper_model
from ..synthesis import NORMALIZATIONS, responses_of
from ._parsing import (
    ALGORITHMS_MULTI,
    ALGORITHMS_SINGLE,
    InputError,
    _algorithms,
    _bool,
    _choice_list,
    _int,
    _multi_algorithm,
    _number,
    _objectives,
    _parse_bounds,
    _positive,
    _synthesis,
    _tokens,
    _weights,
)
from ._toml import _INTERNAL_KEYS, CONFIG_KEYS, load_config, to_toml

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence
    from typing import Any

    from .._typing import Bounds, FloatArray

__all__ = [
    "ALGORITHMS_MULTI",
    "ALGORITHMS_SINGLE",
    "COMMANDS",
    "CONFIG_KEYS",
    "DEFAULT_BUDGET",
    "DEFAULT_MODEL",
    "FIGURE_FORMATS",
    "InputError",
    "MECHANISMS",
    "MODEL_PRESETS",
    "PAPER_BUDGET",
    "REPORT_FORMATS",
    "check_box",
    "load_config",
    "make_config",
    "mechanism_info",
    "model_options_for",
    "parse_design",
    "to_toml",
]


COMMANDS = ("simulate", "synthesize", "pareto")
#: default budget (pop_size, n_gen): all seven algorithms finish in seconds
DEFAULT_BUDGET = (30, 100)
#: the paper's budget
PAPER_BUDGET = (50, 250)
FIGURE_FORMATS = ("png", "svg", "pdf")
REPORT_FORMATS = ("html", "md")
MODEL_PRESETS = ("paper", "full")
#: the model every command uses unless --model says otherwise: the paper's linear model, so that
#: ``flexmech simulate`` and ``flexmech synthesize`` give the same numbers for the same design and
#: the syntheses are the paper's benchmark (``get_problem``); ``--model full`` is our physics
DEFAULT_MODEL = "paper"
#: model options that have a flag of their own
MODEL_FLAGS = ("zeta", "n_elements", "slider", "initial_state", "geometric_stiffness", "rotating_frame")

# -- mechanisms -----------------------------------------------------------------------------
def mechanism_info(mechanism: str) -> dict:
    """Names, units, Table II/III bounds, the Table I design and the simulator of a mechanism.

    A dict view of its :class:`~flexmech_problems.MechanismSpec` (``spec``), for the workflow.

    Parameters
    ----------
    mechanism : str
        A registered mechanism (:func:`~flexmech_problems.list_mechanisms`) or an alias.

    Returns
    -------
    dict
        ``variables``, ``units`` (tuples), ``bounds`` (``{name: (low, high)}``), ``table_I``
        (ndarray, paper units: the default target, Table I's design or a linkage's first
        reference design), ``simulate`` (the simulator), ``syntheses`` (accepted
        ``synthesis`` names), ``responses`` (the response catalogue), ``spec``.
    """
    mechanism = _mechanism(mechanism)
    spec = get_mechanism(mechanism)
    catalog = responses_of(mechanism)
    return {
        "mechanism": mechanism,
        "variables": spec.variable_names,
        "units": spec.units,
        "bounds": spec.bounds,
        "table_I": spec.reference_design(),  # the default target: Table I, or a linkage's first design
        "simulate": spec.simulator,
        "syntheses": tuple(catalog) + ("combined",),
        "responses": catalog,
        "spec": spec,
    }


def _mechanism(value) -> str:
    names = list_mechanisms()
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"no mechanism given: name one of {', '.join(names)} (e.g. 'flexmech synthesize "
                         f"{names[0]} ...' or mechanism = \"{names[0]}\" in the config file)")
    try:
        return canonical_mechanism(value)
    except ValueError:
        raise InputError(f"unknown mechanism {value!r}: choose {' or '.join(names)}") from None


@lru_cache(maxsize=8)
def _model_defaults(mechanism: str) -> tuple:
    """(simulator keyword defaults, paper preset) of a mechanism, from its spec and ModelOptions."""
    spec = get_mechanism(mechanism)
    options = ModelOptions.defaults()
    defaults = {**dict(spec.parameters), **{n: options[n] for n in spec.options}}
    # the paper's model, exactly as the problem registry configures it
    return defaults, paper_model(mechanism)


def model_options_for(mechanism: str, model: str, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Complete model options: simulator defaults < ``model`` preset < ``overrides``.

    ``model="full"`` is the package's default physics (the simulator's defaults: geometric
    stiffness, rotating-frame term, elastic slider); ``model="paper"`` the paper's linear model
    as :func:`flexmech_problems.get_problem` configures it.
    """
    defaults, paper = _model_defaults(mechanism)
    if model not in MODEL_PRESETS:
        raise InputError(f"unknown model {model!r}: choose paper (the paper's linear model) or full "
                         f"(our default physics)")
    shown = [k for k in MODEL_FLAGS if k in defaults]
    opts = {k: defaults[k] for k in shown}
    if model == "paper":
        opts.update(paper)
    for key, value in (overrides or {}).items():
        if key not in defaults:
            hint = f" (the {get_mechanism(mechanism).title} has no slider)" if key == "slider" else ""
            raise InputError(f"unknown model option {key!r} for the {mechanism}{hint}; allowed: {', '.join(defaults)}")
        if key in ("geometric_stiffness", "rotating_frame") and not isinstance(value, bool):
            raise InputError(f"model option {key} must be true or false; got {value!r}")
        opts[key] = value
    return opts


def parse_design(value: str | Sequence[float] | Mapping[str, float] | None, mechanism: str,
                 what: str = "--design") -> list[float]:
    """A design vector (paper units) from values or ``NAME=VALUE`` pairs.

    Parameters
    ----------
    value : str, sequence or dict
        ``"50,350,2660,71e9,1.5,24"``, ``[50, 350, ...]``, ``"l2=60,l3=400"`` or
        ``{"l2": 60}``. Named values not given keep the Table I design's.
    mechanism : str
        A registered mechanism (``"slider-crank"``, ``"four-bar"``, ...).
    what : str
        Name of the input in error messages.

    Returns
    -------
    list of float
        In the order of the mechanism's variables.

    Examples
    --------
    >>> parse_design("l3=400", "slider-crank")
    [50.0, 400.0, 2660.0, 71000000000.0, 1.5, 24.0]
    """
    info = mechanism_info(mechanism)
    names, units = info["variables"], info["units"]
    design = [float(v) for v in info["table_I"]]
    order = ", ".join(f"{n} [{u}]" for n, u in zip(names, units))
    if value is None:
        return design
    if isinstance(value, dict):
        pairs = list(value.items())
    else:
        toks = _tokens(value, what)
        named = [isinstance(t, str) and "=" in t for t in toks]
        if toks and all(named):
            pairs = [tuple(t.split("=", 1)) for t in toks]
        elif any(named):
            raise InputError(f"{what}: do not mix plain values and NAME=VALUE pairs; give all {len(names)} values "
                             f"({order}) or only NAME=VALUE pairs")
        else:
            if len(toks) != len(names):
                raise InputError(f"{what}: expected {len(names)} values ({order}) or NAME=VALUE pairs; got "
                                 f"{len(toks)} value(s)")
            return [_positive(_number(t, f"{what} {n}"), f"{what} {n}", u) for t, n, u in zip(toks, names, units)]
    for name, v in pairs:
        name = str(name).strip()
        if name not in names:
            raise InputError(f"{what}: unknown design variable {name!r} for the {mechanism}; the variables are "
                             f"{', '.join(names)}")
        j = names.index(name)
        design[j] = _positive(_number(v, f"{what} {name}"), f"{what} {name}", units[j])
    return design


def check_box(mechanism: str, bounds: Bounds | None = None) -> tuple[FloatArray, FloatArray]:
    """Merge ``bounds`` into the paper's box and check it the way CADMS did, and better.

    Parameters
    ----------
    mechanism : str
        A registered mechanism (``"slider-crank"``, ``"four-bar"``, ...).
    bounds : dict, optional
        ``{name: (low, high)}`` in paper units (mm, kg/m^3, Pa, mm) replacing Table II/III.

    Returns
    -------
    (ndarray, ndarray)
        The lower and upper bounds of every variable.

    Raises
    ------
    InputError
        For an unknown name, a non-positive or empty interval (``low >= high``), or a box in
        which no design can assemble: for the slider-crank, a crank never shorter than the rod
        (``l2`` low >= ``l3`` high, Eq. 25); for the four-bar, no point of the box meeting the
        three inequalities of Eq. (31) -- each is checked at the box's best corner for it, then
        all three together (a linear programme). The message names the fix.

    Examples
    --------
    >>> check_box("slider-crank", {"l2": (300, 400), "l3": (200, 300)})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    flexmech_problems.runs.InputError: bounds l2=300:400 mm and l3=200:300 mm: the crank is never ...
    """
    info = mechanism_info(mechanism)
    names, units = info["variables"], info["units"]
    box = dict(info["bounds"])
    for name, (low, high) in (bounds or {}).items():
        if name not in names:
            raise InputError(f"bounds: unknown design variable {name!r} for the {info['mechanism']}; the variables "
                             f"are {', '.join(names)}")
        unit = units[names.index(name)]
        if low <= 0 and not info["spec"].variables[names.index(name)].signed:
            raise InputError(f"bounds {name}={low:g}:{high:g} {unit}: both bounds must be > 0 "
                             f"(lengths, density, modulus and section sizes are positive)")
        if low >= high:
            hint = (f"; did you mean {name}={high:g}:{low:g}?" if low > high
                    else f"; widen it, e.g. {name}={low:g}:{low * 1.2:g}")
            raise InputError(f"bounds {name}={low:g}:{high:g} {unit}: the low bound must be below the high bound{hint}")
        box[name] = (low, high)
    lo = np.array([box[n][0] for n in names])
    hi = np.array([box[n][1] for n in names])
    try:
        info["spec"].check_box(box)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    return lo, hi


# -- the configuration ----------------------------------------------------------------------
def make_config(command: str, settings: Mapping[str, Any] | None = None, *,
                config_file: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """A complete, checked configuration for ``command``.

    Parameters
    ----------
    command : {"simulate", "synthesize", "pareto"}
    settings : dict, optional
        Any keys of :data:`CONFIG_KEYS` (what the flags hold); they override the file's.
        ``bounds`` may be a dict ``{name: (low, high)}`` or ``NAME=LO:HI`` strings,
        ``model_options`` is merged key by key into the file's, ``target`` replaces the file's.
    config_file : str or Path, optional
        A TOML file (see :func:`load_config` and ``docs/cli.md``).

    Returns
    -------
    dict
        JSON-serialisable; calling :func:`make_config` on it again gives it back unchanged.

    Raises
    ------
    InputError
        One line naming the faulty input and the fix (unknown mechanism, response or algorithm,
        incoherent bounds, a budget below the minimum, an output path that is a file, ...).

    Examples
    --------
    >>> cfg = make_config("synthesize", {"mechanism": "slider-crank", "algorithms": "DE,PSO"})
    >>> cfg["algorithms"], cfg["pop"], cfg["gens"], cfg["model"]
    (['DE', 'PSO'], 30, 100, 'paper')
    """
    if command not in COMMANDS:
        raise InputError(f"unknown command {command!r}; choose among {', '.join(COMMANDS)}")
    raw = load_config(config_file) if config_file is not None else {}
    settings = dict(settings or {})
    for key in settings:
        if key not in CONFIG_KEYS and key not in _INTERNAL_KEYS:
            raise InputError(f"unknown setting {key!r}; allowed: {', '.join(CONFIG_KEYS)}")
    if settings.get("command", command) != command:
        raise InputError(f"this configuration is for {settings['command']!r}, not {command!r}")
    merged = {k: v for k, v in raw.items()}
    for key, value in settings.items():
        if value is None or key == "command":
            continue
        if key == "model_options":
            merged["model_options"] = {**raw.get("model_options", {}), **value}
        elif key == "bounds":
            merged["bounds"] = {**_parse_bounds(raw.get("bounds"), "bounds"), **_parse_bounds(value, "--bounds")}
        else:
            merged[key] = value
    if "bounds" in merged and "bounds" not in settings:
        merged["bounds"] = _parse_bounds(merged["bounds"], f"bounds in {raw.get('config_file', 'the config')}")

    mech = _mechanism(merged.get("mechanism"))
    info = mechanism_info(mech)
    cfg: dict[str, Any] = {"command": command, "mechanism": mech}
    model = str(merged.get("model", DEFAULT_MODEL)).strip().lower()
    cfg["model"] = model
    cfg["model_options"] = model_options_for(mech, model, merged.get("model_options"))

    if command == "simulate":
        cfg["design"] = parse_design(merged.get("design"), mech)
    else:
        if command == "synthesize":
            cfg["synthesis"] = _synthesis(merged.get("synthesis", "combined"), info)
            cfg["algorithms"] = _algorithms(merged.get("algorithms", list(ALGORITHMS_SINGLE)))
            if merged.get("weights") is not None:
                if cfg["synthesis"] != "combined":
                    raise InputError(f"--weights apply to --synthesis combined only; got --synthesis "
                                     f"{cfg['synthesis'].replace('_', '-')}")
                cfg["weights"] = _weights(merged["weights"], _weight_names(mech, tuple(info["responses"])))
            else:
                cfg["weights"] = None
        else:
            cfg["algorithm"] = _multi_algorithm(merged.get("algorithm", "NSGA2"))
            cfg["objectives"] = _objectives(merged.get("objectives"), info)
            names = _weight_names(mech, tuple(cfg["objectives"]))
            if merged.get("weights") is not None:
                cfg["weights"] = _weights(merged["weights"], names)
            else:
                base = info["spec"].weights  # the combined synthesis's (Eq. 29 or Eq. 30)
                cfg["weights"] = {n: float(base[n]) for n in names}
            cfg["weighted_de"] = _bool(merged.get("weighted_de", False), "--weighted-de")
        cfg["pop"] = _int(merged.get("pop", DEFAULT_BUDGET[0]), "--pop", 4)
        cfg["gens"] = _int(merged.get("gens", DEFAULT_BUDGET[1]), "--gens", 1)
        cfg["seed"] = _int(merged.get("seed", 1), "--seed", 0)
        norm = str(merged.get("normalization", "candidate"))
        if norm not in NORMALIZATIONS:
            raise InputError(f"--normalization: unknown {norm!r}; choose {' or '.join(NORMALIZATIONS)}")
        cfg["normalization"] = norm
        cfg["target"] = _target(merged.get("target"), mech)
        bounds = merged.get("bounds") or {}
        check_box(mech, bounds)
        cfg["bounds"] = {k: [float(v[0]), float(v[1])] for k, v in bounds.items()}
        cfg["report"] = _choice_list(merged.get("report", list(REPORT_FORMATS)), REPORT_FORMATS, "--report",
                                     allow_empty=True)
    out = merged.get("out", None if command == "simulate" else "results")
    if out is not None:
        out = str(out)
        p = Path(out).expanduser()
        if p.exists() and not p.is_dir():
            raise InputError(f"--out {out}: exists and is not a directory; choose another path")
    cfg["out"] = out
    cfg["force"] = _bool(merged.get("force", False), "--force")
    cfg["formats"] = _choice_list(merged.get("formats", ["png"]), FIGURE_FORMATS, "--format")
    cfg["quiet"] = _bool(merged.get("quiet", False), "--quiet")
    cfg["config_file"] = merged.get("config_file")
    return cfg


def _weight_names(mechanism, names):
    # in the order of the mechanism's combined synthesis (the slider-crank's Eq. 29: displacement,
    # velocity, acceleration)
    return tuple(n for n in get_mechanism(mechanism).weights if n in names)


def _target(value, mechanism):
    value = dict(value or {})
    bad = [k for k in value if k not in ("file", "design")]
    if bad:
        raise InputError(f"target: unknown key {bad[0]!r}; give a file (--target FILE.csv) "
                         f"or a design (--target-design ...)")
    file, design = value.get("file"), value.get("design")
    if file is not None and design is not None:
        raise InputError("give either --target FILE.csv or --target-design, not both")
    if file is not None:
        p = Path(str(file)).expanduser()
        if not p.is_file():
            raise InputError(f"--target {file}: no such file; give a CSV whose header reads 't [s]' then "
                             f"'name [unit]' columns, e.g. 'slider_velocity [m/s]'")
        return {"file": str(p.resolve()), "design": None}
    if design is not None:
        return {"file": None, "design": parse_design(design, mechanism, "--target-design")}
    return {"file": None, "design": None}
