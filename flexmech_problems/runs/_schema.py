"""The schema of ``results.json`` and a small validator for it (no dependency).

The schemas are JSON Schema documents restricted to the keywords the validator implements:
``type``, ``properties``, ``required``, ``additionalProperties``, ``minProperties``, ``items``,
``minItems``, ``enum``, ``const``, ``minimum``, ``anyOf``. ``docs/cli.md`` describes every field.
"""

from __future__ import annotations

import numbers

from ..mechanics import list_mechanisms

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping
    from typing import Any

__all__ = ["RESULTS_SCHEMAS", "SCHEMA_ID", "validate_results"]

SCHEMA_ID = "flexmech-results/1"

_NUM = {"type": "number"}
_NONNEG = {"type": "number", "minimum": 0}
_INT0 = {"type": "integer", "minimum": 0}
_STR = {"type": "string"}
_STRS = {"type": "array", "items": _STR}
_NUMMAP = {"type": "object", "additionalProperties": _NUM}


def _obj(required, props=None, extra=True):
    props = dict(props or {})
    return {"type": "object", "required": list(required), "properties": props, "additionalProperties": extra}


_DESIGN = {"type": "object", "minProperties": 1,
           "additionalProperties": _obj(["value", "unit"], {"value": _NUM, "unit": _STR}, extra=False)}
_VARIABLE = _obj(["name", "unit", "low", "high"], {"name": _STR, "unit": _STR, "low": _NUM, "high": _NUM})
_HISTORY = _obj(["generation", "n_eval", "best_objective"], {
    "generation": {"type": "array", "items": _INT0},
    "n_eval": {"type": "array", "items": _INT0},
    "best_objective": {"type": "array", "items": {"type": ["number", "null"]}},
})
_RUN = _obj(
    ["name", "label", "role", "color", "design", "objective", "errors", "constraints", "feasible", "n_eval",
     "n_gen", "wall_time_s", "seed", "history", "responses_file"],
    {
        "name": _STR, "label": _STR, "role": {"enum": ["single-objective", "front", "weighted-sum"]},
        "color": _STR, "design": _DESIGN, "objective": _NUM, "errors": _NUMMAP, "constraints": _NUMMAP,
        "feasible": {"type": "boolean"}, "n_eval": _INT0, "n_gen": _INT0, "wall_time_s": _NONNEG,
        "seed": _INT0, "history": _HISTORY, "responses_file": _STR,
    },
)
_TARGET = _obj(["source", "file", "design", "responses", "n_samples", "t_start", "t_stop"], {
    "source": {"enum": ["paper", "design", "csv"]},
    "file": {"type": ["string", "null"]},
    "design": {"anyOf": [_DESIGN, {"type": "null"}]},
    "responses": _STRS, "n_samples": _INT0, "t_start": _NUM, "t_stop": _NUM,
})
_GRID = _obj(["start", "stop", "n_points"], {"start": _NUM, "stop": _NUM, "n_points": _INT0})
_PROBLEM = _obj(
    ["name", "synthesis", "objectives", "weights", "normalization", "model", "model_options", "variables",
     "error_names", "constraint_names", "time_grid", "target"],
    {
        "name": _STR, "synthesis": {"type": ["string", "null"]}, "objectives": _STRS, "weights": _NUMMAP,
        "normalization": {"enum": ["candidate", "target"]}, "model": {"enum": ["paper", "full"]},
        "model_options": {"type": "object"}, "variables": {"type": "array", "items": _VARIABLE, "minItems": 1},
        "error_names": _STRS, "constraint_names": _STRS, "time_grid": _GRID, "target": _TARGET,
    },
)
_FILES = _obj(["results", "config", "data", "figures", "reports"], {
    "results": _STR, "config": _STR, "data": _STRS, "figures": _STRS, "reports": _STRS})
#: the registered mechanisms; refreshed on each validation, so a mechanism registered after this
#: module was imported (a user's linkage) validates too
_MECHANISM = {"enum": list(list_mechanisms())}
_COMMON = {
    "schema": {"const": SCHEMA_ID},
    "kind": {"enum": ["synthesis", "pareto", "simulation"]},
    "created": _STR,
    "mechanism": _MECHANISM,
    "package": _obj(["name", "version"], {"name": _STR, "version": _STR}),
    "versions": {"type": "object", "additionalProperties": _STR},
    "platform": _STR,
    "config": _obj(["command", "mechanism"], {"command": _STR, "mechanism": _STR}),
    "files": _FILES,
    "total_wall_time_s": _NONNEG,
}
_COMMON_REQ = list(_COMMON)

_SYNTHESIS = _obj(_COMMON_REQ + ["problem", "budget", "seed", "runs", "best"], {
    **_COMMON, "kind": {"const": "synthesis"},
    "problem": _PROBLEM,
    "budget": _obj(["pop_size", "n_gen"], {"pop_size": {"type": "integer", "minimum": 1},
                                           "n_gen": {"type": "integer", "minimum": 1},
                                           "n_evals": {"type": "integer", "minimum": 1}}),
    "seed": _INT0,
    "runs": {"type": "array", "items": _RUN, "minItems": 1},
    "best": _STR,
})
_PARETO = _obj(_COMMON_REQ + ["problem", "budget", "seed", "runs", "front", "weighted_pick"], {
    **_SYNTHESIS["properties"], "kind": {"const": "pareto"},
    "front": _obj(["objectives", "F", "X", "feasible", "n_points"], {
        "objectives": _STRS,
        "F": {"type": "array", "items": {"type": "array", "items": _NUM}},
        "X": {"type": "array", "items": {"type": "array", "items": _NUM}},
        "feasible": {"type": "array", "items": {"type": "boolean"}},
        "n_points": _INT0,
    }),
    "weighted_pick": _obj(["weights", "index", "weighted_sum"], {
        "weights": _NUMMAP, "index": _INT0, "weighted_sum": _NUM}),
})
_SERIES = _obj(["unit", "min", "max", "peak", "t_peak"], {
    "unit": _STR, "min": {"type": ["number", "null"]}, "max": {"type": ["number", "null"]},
    "peak": {"type": ["number", "null"]}, "t_peak": {"type": ["number", "null"]}})
_SIMULATION = _obj(_COMMON_REQ + ["design", "model", "model_options", "valid", "reason", "time_grid", "peaks",
                                  "frequencies", "buckling_ratio"], {
    **_COMMON, "kind": {"const": "simulation"},
    "design": _DESIGN, "model": {"enum": ["paper", "full"]}, "model_options": {"type": "object"},
    "valid": {"type": "boolean"}, "reason": _STR, "time_grid": _GRID,
    "peaks": {"type": "object", "additionalProperties": _SERIES},
    "frequencies": {"type": "object", "additionalProperties": _obj(["unit", "values"], {
        "unit": {"const": "Hz"}, "values": {"type": "array", "items": {"type": ["number", "null"]}}})},
    "buckling_ratio": {"type": "object", "additionalProperties": {"type": ["number", "null"]}},
})

#: JSON Schema of ``results.json`` per ``kind``
RESULTS_SCHEMAS = {"synthesis": _SYNTHESIS, "pareto": _PARETO, "simulation": _SIMULATION}


def _type_ok(value, t):
    if t == "object":
        return isinstance(value, dict)
    if t == "array":
        return isinstance(value, list)
    if t == "string":
        return isinstance(value, str)
    if t == "boolean":
        return isinstance(value, bool)
    if t == "null":
        return value is None
    if t == "integer":
        return isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if t == "number":
        return isinstance(value, numbers.Real) and not isinstance(value, bool)
    raise ValueError(f"unsupported type {t!r} in schema")


def _check(value, schema, path, errors):
    if "anyOf" in schema:
        trials = []
        for sub in schema["anyOf"]:
            e = []
            _check(value, sub, path, e)
            if not e:
                return
            trials.append(e)
        errors.append(f"{path}: matches none of the allowed forms ({trials[0][0]})")
        return
    if "const" in schema and value != schema["const"]:
        errors.append(f"{path}: must be {schema['const']!r}; got {value!r}")
        return
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{path}: must be one of {schema['enum']}; got {value!r}")
        return
    types = schema.get("type")
    if types is not None:
        types = [types] if isinstance(types, str) else types
        if not any(_type_ok(value, t) for t in types):
            errors.append(f"{path}: must be {' or '.join(types)}; got {type(value).__name__}")
            return
    if "minimum" in schema and _type_ok(value, "number") and value < schema["minimum"]:
        errors.append(f"{path}: must be >= {schema['minimum']}; got {value!r}")
    if isinstance(value, dict):
        if "minProperties" in schema and len(value) < schema["minProperties"]:
            errors.append(f"{path}: must hold at least {schema['minProperties']} entries")
        for key in schema.get("required", ()):
            if key not in value:
                errors.append(f"{path}: missing key {key!r}")
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties", True)
        for key, v in value.items():
            if key in props:
                _check(v, props[key], f"{path}.{key}", errors)
            elif extra is False:
                errors.append(f"{path}: unexpected key {key!r}")
            elif isinstance(extra, dict):
                _check(v, extra, f"{path}.{key}", errors)
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            errors.append(f"{path}: must hold at least {schema['minItems']} items")
        if "items" in schema:
            for i, v in enumerate(value):
                _check(v, schema["items"], f"{path}[{i}]", errors)


def validate_results(doc: Any, schema: Mapping[str, Any] | None = None) -> list[str]:
    """Check a ``results.json`` document against its schema.

    Parameters
    ----------
    doc : dict
        The parsed JSON.
    schema : dict, optional
        Default: ``RESULTS_SCHEMAS[doc["kind"]]``.

    Returns
    -------
    list of str
        One message per problem, ``"$.runs[0].n_eval: must be integer; got str"``; empty when
        the document is valid.

    Examples
    --------
    >>> validate_results({"kind": "nothing"})
    ["$.kind: must be one of ['synthesis', 'pareto', 'simulation']; got 'nothing'"]
    """
    if schema is None:
        if not isinstance(doc, dict):
            return ["$: must be object"]
        kind = doc.get("kind")
        if kind not in RESULTS_SCHEMAS:
            return [f"$.kind: must be one of {list(RESULTS_SCHEMAS)}; got {kind!r}"]
        schema = RESULTS_SCHEMAS[kind]
    _MECHANISM["enum"][:] = list_mechanisms()
    errors: list[str] = []
    _check(doc, schema, "$", errors)
    return errors
