"""Linkages from TOML files: named lengths and pivot coordinates mapped onto the design vector.

The format (``docs/linkages.md``; examples in ``studies/linkages/``)::

    name = "my-linkage"
    [[variables]]            # the design vector, in order
    name = "l2"
    kind = "length"          # length | coordinate | density | modulus | section
    bounds = [70, 200]       # optional, in the kind's unit (mm, kg/m^3, Pa)
    [[grounds]]
    name = "O"
    x = 0.0                  # a number (mm) or a variable's name
    y = 0.0
    [crank]
    joint = "B"
    pivot = "O"
    length = "l2"
    [[dyads]]
    type = "RRR"             # or "RRP"
    ...                      # the fields of RRR / RRP
    [[links]]                # optional: material, section, rigid links
    name = "coupler"
    flexible = true
    [designs]                # optional reference designs
    example = [285, 100, 250, 250]

Top-level options: ``joint_force_correction`` (default true) and ``joint_shortening`` (default
false), see :class:`Linkage`.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import fields
from pathlib import Path

from .._checks import fmt
from ._model import KINDS, RRP, RRR, Crank, Ground, Link, Linkage, Variable

__all__ = ["load_linkage", "linkage_from_dict"]

_TOP = ("name", "description", "variables", "grounds", "crank", "dyads", "links", "designs",
        "joint_force_correction", "joint_shortening")
_REQUIRED = ("name", "variables", "grounds", "crank", "dyads")


def load_linkage(path: str | Path) -> Linkage:
    """Read a :class:`Linkage` from a TOML file.

    Parameters
    ----------
    path : str or Path
        The TOML file (format in ``docs/linkages.md``).

    Returns
    -------
    Linkage

    Raises
    ------
    ValueError
        The file is missing or not TOML, or a key is unknown, missing, of the wrong type or out of
        range; the message names the file, the key, its value and what is allowed.

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import load_linkage
    >>> lk = load_linkage("studies/linkages/six_bar.toml")  # doctest: +SKIP
    >>> lk.variable_names  # doctest: +SKIP
    ('l1', 'l2', 'l3', 'l4', 'l5', 'l6', 'x6', 'y6')
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"linkage file {str(p)!r} cannot be read: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"linkage file {str(p)!r} is not valid TOML: {exc}") from None
    return linkage_from_dict(data, source=str(p))


def linkage_from_dict(data: dict, source: str = "linkage") -> Linkage:
    """A :class:`Linkage` from the parsed TOML tables (see :func:`load_linkage`)."""
    where = source

    def fail(key, value, allowed):
        shown = fmt(value) if not isinstance(value, (dict, list)) else repr(value)
        raise ValueError(f"{where}: {key} = {shown} is not allowed: {allowed}")

    if not isinstance(data, dict):
        fail("(top level)", data, "a table")
    unknown = [k for k in data if k not in _TOP]
    if unknown:
        fail(unknown[0], data[unknown[0]], f"unknown key; the keys are {', '.join(_TOP)}")
    for k in _REQUIRED:
        if k not in data:
            raise ValueError(f"{where}: the key {k!r} is missing (required: {', '.join(_REQUIRED)})")

    def table(obj, key, cls, extra=()):
        if not isinstance(obj, dict):
            fail(key, obj, "a table")
        names = [f.name for f in fields(cls)]
        allowed = [n for n in names if n not in extra]
        for k, v in obj.items():
            if k not in allowed:
                fail(f"{key}.{k}", v, f"unknown key; the keys are {', '.join(allowed)}")
        return dict(obj)

    def dimension(key, v, allow_none=False):
        if v is None and allow_none:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            fail(key, v, "a number (in the variable kind's unit) or a variable's name")
        if isinstance(v, float) and not math.isfinite(v):
            fail(key, v, "a finite number")
        return float(v) if not isinstance(v, str) else v

    def build(cls, kwargs, key):
        try:
            return cls(**kwargs)
        except TypeError as exc:  # a missing field
            raise ValueError(f"{where}: {key}: {exc}".replace("__init__() ", "")) from None
        except ValueError as exc:
            raise ValueError(f"{where}: {key}: {exc}") from None

    variables = []
    if not isinstance(data["variables"], list) or not data["variables"]:
        fail("variables", data["variables"], "a non-empty array of tables ([[variables]])")
    for i, v in enumerate(data["variables"]):
        key = f"variables[{i}]"
        kw = table(v, key, Variable)
        if "name" in kw and (not isinstance(kw["name"], str) or not kw["name"].strip()):
            fail(f"{key}.name", kw["name"], "a non-empty string")
        if "kind" in kw and kw["kind"] not in KINDS:
            fail(f"{key}.kind", kw["kind"], f"one of {', '.join(KINDS)}")
        if "bounds" in kw:
            b = kw["bounds"]
            if (not isinstance(b, list) or len(b) != 2
                    or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in b)):
                fail(f"{key}.bounds", b, "two numbers [low, high]")
            kw["bounds"] = tuple(float(x) for x in b)
        variables.append(build(Variable, kw, key))

    grounds = []
    if not isinstance(data["grounds"], list):
        fail("grounds", data["grounds"], "an array of tables ([[grounds]])")
    for i, g in enumerate(data["grounds"]):
        key = f"grounds[{i}]"
        kw = table(g, key, Ground)
        for c in ("x", "y"):
            if c in kw:
                kw[c] = dimension(f"{key}.{c}", kw[c])
        grounds.append(build(Ground, kw, key))

    kw = table(data["crank"], "crank", Crank)
    if "length" in kw:
        kw["length"] = dimension("crank.length", kw["length"])
    if "phase" in kw and (isinstance(kw["phase"], bool) or not isinstance(kw["phase"], (int, float))):
        fail("crank.phase", kw["phase"], "a number (rad)")
    crank = build(Crank, kw, "crank")

    dyads = []
    if not isinstance(data["dyads"], list):
        fail("dyads", data["dyads"], "an array of tables ([[dyads]])")
    kinds = {"RRR": RRR, "RRP": RRP}
    for i, d in enumerate(data["dyads"]):
        key = f"dyads[{i}]"
        if not isinstance(d, dict):
            fail(key, d, "a table")
        kind = d.get("type")
        if kind not in kinds:
            fail(f"{key}.type", kind, "'RRR' or 'RRP'")
        cls = kinds[kind]
        kw = table({k: v for k, v in d.items() if k != "type"}, key, cls)
        for c in ("first_length", "second_length", "length"):
            if c in kw:
                kw[c] = dimension(f"{key}.{c}", kw[c])
        for c in ("guide_angle", "slider_mass"):
            if c in kw:
                if isinstance(kw[c], bool) or not isinstance(kw[c], (int, float)):
                    fail(f"{key}.{c}", kw[c], "a number (" + ("degrees" if c == "guide_angle" else "kg") + ")")
                kw[c] = float(kw[c])
        dyads.append(build(cls, kw, key))

    links = []
    for i, lk in enumerate(data.get("links", [])):
        key = f"links[{i}]"
        kw = table(lk, key, Link)
        if "flexible" in kw and not isinstance(kw["flexible"], bool):
            fail(f"{key}.flexible", kw["flexible"], "true or false")
        for c in ("rho", "E", "h", "a"):
            if c in kw:
                kw[c] = dimension(f"{key}.{c}", kw[c])
        links.append(build(Link, kw, key))

    designs = data.get("designs", {})
    if not isinstance(designs, dict):
        fail("designs", designs, "a table of named designs (name = [values])")
    for k, v in designs.items():
        if not isinstance(v, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            fail(f"designs.{k}", v, "an array of numbers, one per variable")
    jfc = data.get("joint_force_correction", True)
    if not isinstance(jfc, bool):
        fail("joint_force_correction", jfc, "true or false")
    shortening = data.get("joint_shortening", False)
    if not isinstance(shortening, bool):
        fail("joint_shortening", shortening, "true or false")
    name = data["name"]
    if not isinstance(name, str) or not name:
        fail("name", name, "a non-empty string")
    try:
        return Linkage(name=name, description=str(data.get("description", "")), variables=tuple(variables),
                       grounds=tuple(grounds), crank=crank, dyads=tuple(dyads), links=tuple(links),
                       joint_force_correction=jfc, joint_shortening=shortening, reference_designs=designs)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
