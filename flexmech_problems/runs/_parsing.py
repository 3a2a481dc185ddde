"""Parsing of configuration values: tokens, numbers, bounds, algorithm and response names.

Each parser takes a value as a flag or a TOML file gives it and returns it checked, or raises
:class:`InputError` with one line naming the input and the fix. Nothing here knows a mechanism
beyond the dict :func:`~flexmech_problems.runs.mechanism_info` gives.
"""

from __future__ import annotations

import math
import numbers
import re

from ..algorithms import canonical_algorithm

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["ALGORITHMS_MULTI", "ALGORITHMS_SINGLE", "InputError", "parse_choices"]



class InputError(ValueError):
    """Bad input. The message is one line: what is wrong and how to fix it."""


InputError.__module__ = "flexmech_problems.runs"  # its public home (tracebacks, pickles)


#: the paper's seven techniques, in its order
ALGORITHMS_SINGLE = ("GA", "SA", "DE", "PSO", "ICA", "ABC", "AC")
#: multi-objective algorithms that handle the problems' constraints (pymoo's MOEA/D does not)
ALGORITHMS_MULTI = ("NSGA2", "NSGA3")


def _tokens(value, what):
    if isinstance(value, str):
        return [t for t in re.split(r"[,\s]+", value.strip()) if t]
    if isinstance(value, (list, tuple)):
        out = []
        for v in value:
            out.extend(_tokens(v, what) if isinstance(v, str) else [v])
        return out
    raise InputError(f"{what}: expected a list or a comma-separated string; got {value!r}")


def _number(value, what):
    if isinstance(value, bool):
        raise InputError(f"{what}: {value!r} is not a number")
    if isinstance(value, numbers.Real):
        v = float(value)
    else:
        try:
            v = float(str(value).strip())
        except ValueError:
            raise InputError(f"{what}: {value!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{what}: {value!r} is not a finite number")
    return v


def _positive(v, what, unit):
    if v <= 0:
        raise InputError(f"{what} = {v:g} {unit}: must be > 0")
    return v


def _parse_bounds(value, source):
    """``{name: (low, high)}`` from a dict, ``NAME=LO:HI`` strings or a list of them."""
    out = {}
    if value is None:
        return out
    if isinstance(value, dict):
        items = list(value.items())
    else:
        items = []
        for tok in _tokens(value, source):
            if not isinstance(tok, str) or "=" not in tok:
                raise InputError(f"{source} {tok!r}: write NAME=LOW:HIGH, e.g. l2=20:80")
            name, rng = tok.split("=", 1)
            items.append((name, rng))
    for name, rng in items:
        name = str(name).strip()
        where = f"{source} {name}"
        if isinstance(rng, str):
            parts = rng.split(":")
            if len(parts) != 2:
                raise InputError(f"{where}={rng}: write NAME=LOW:HIGH with a colon, e.g. {name}=20:80")
        elif isinstance(rng, (list, tuple)) and len(rng) == 2:
            parts = list(rng)
        else:
            raise InputError(f"{where}: give [low, high] (TOML) or {name}=LOW:HIGH (flag); got {rng!r}")
        out[name] = (_number(parts[0], f"{where} low bound"), _number(parts[1], f"{where} high bound"))
    return out


# -- lists of names -------------------------------------------------------------------------
def _algorithm_name(name, what):
    try:
        key = canonical_algorithm(str(name))  # the package's one canonicaliser (aliases, case)
    except ValueError:
        key = None
    if key not in ALGORITHMS_SINGLE + ALGORITHMS_MULTI + ("MOEAD",):
        raise InputError(f"{what}: unknown algorithm {name!r}; choose among {', '.join(ALGORITHMS_SINGLE)} "
                         f"(single-objective) or {', '.join(ALGORITHMS_MULTI)} (flexmech pareto)")
    return key


def _algorithms(value):
    toks = _tokens(value, "--algorithms")
    if len(toks) == 1 and str(toks[0]).strip().lower() == "all":
        return list(ALGORITHMS_SINGLE)
    if not toks:
        raise InputError(f"--algorithms: give at least one of {', '.join(ALGORITHMS_SINGLE)} (or all)")
    out = []
    for t in toks:
        key = _algorithm_name(t, "--algorithms")
        if key not in ALGORITHMS_SINGLE:
            raise InputError(f"--algorithms: {key} is a multi-objective algorithm; run it with 'flexmech pareto "
                             f"MECHANISM --algorithm {key}', or choose among {', '.join(ALGORITHMS_SINGLE)}")
        if key in out:
            raise InputError(f"--algorithms: {key} is listed twice; list each algorithm once")
        out.append(key)
    return out


def _multi_algorithm(value):
    key = _algorithm_name(value, "--algorithm")
    if key == "MOEAD":
        raise InputError("--algorithm MOEAD: pymoo's MOEA/D cannot handle the problems' constraints; "
                         "use NSGA2 or NSGA3")
    if key not in ALGORITHMS_MULTI:
        raise InputError(f"--algorithm {key}: pareto needs a multi-objective algorithm (NSGA2 or NSGA3); to add "
                         f"DE on the weighted sum, pass --weighted-de")
    return key


def _synthesis(value, info):
    key = str(value).strip().lower().replace("-", "_")
    if key not in info["syntheses"]:
        shown = ", ".join(s.replace("_", "-") for s in info["syntheses"])
        raise InputError(f"--synthesis: unknown synthesis response {value!r} for the {info['mechanism']}; "
                         f"choose one of {shown}")
    return key


def _objectives(value, info):
    names = tuple(info["responses"])
    if value is None:
        return list(names)
    out = []
    for t in _tokens(value, "--objectives"):
        key = str(t).strip().lower().replace("-", "_")
        if key not in names:
            shown = ", ".join(n.replace("_", "-") for n in names)
            raise InputError(f"--objectives: unknown response {t!r} for the {info['mechanism']}; choose among {shown}")
        if key in out:
            raise InputError(f"--objectives: {key} is listed twice; list each response once")
        out.append(key)
    if len(out) < 2:
        raise InputError(f"--objectives: a front needs at least two responses; got {', '.join(out) or 'none'}")
    return out


def _weights(value, names, what="--weights"):
    """``{name: w}`` over ``names`` from a dict, ``"a=0.4,b=0.3"`` or values in ``names`` order."""
    if isinstance(value, dict):
        pairs = list(value.items())
    else:
        toks = _tokens(value, what)
        if toks and all(isinstance(t, str) and "=" in t for t in toks):
            pairs = [tuple(t.split("=", 1)) for t in toks]
        else:
            if len(toks) != len(names):
                raise InputError(f"{what}: expected {len(names)} values for {', '.join(names)} or NAME=VALUE pairs; "
                                 f"got {len(toks)}")
            pairs = list(zip(names, toks))
    w = {}
    for name, v in pairs:
        key = str(name).strip().lower().replace("-", "_")
        if key not in names:
            raise InputError(f"{what}: unknown response {name!r}; the weights apply to {', '.join(names)}")
        x = _number(v, f"{what} {key}")
        if x < 0:
            raise InputError(f"{what} {key}={x:g}: weights must be >= 0")
        w[key] = x
    if sum(w.values()) <= 0:
        raise InputError(f"{what}: at least one weight must be > 0")
    return {n: w[n] for n in names if n in w}


def _choice_list(value, allowed, what, allow_empty=False):
    toks = [str(t).strip().lower() for t in _tokens(value, what)]
    if allow_empty and (not toks or toks == ["none"]):
        return []
    out = []
    for t in toks:
        if t not in allowed:
            raise InputError(f"{what}: unknown format {t!r}; choose among {', '.join(allowed)}")
        if t not in out:
            out.append(t)
    if not out:
        raise InputError(f"{what}: give at least one of {', '.join(allowed)}")
    return out


def _int(value, what, minimum):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        try:
            value = int(str(value).strip())
        except ValueError:
            raise InputError(f"{what}: {value!r} is not a whole number") from None
    if value < minimum:
        raise InputError(f"{what} = {value}: must be >= {minimum}")
    return int(value)


def _bool(value, what):
    if not isinstance(value, bool):
        raise InputError(f"{what} must be true or false; got {value!r}")
    return value


def parse_choices(value: str | Sequence[str], allowed: Sequence[str], what: str, allow_empty: bool = False) -> list[str]:
    """The distinct choices among ``allowed`` in ``value`` (a list or ``"a,b"``), lower case, in
    the order given; ``InputError`` names ``what`` and the allowed choices. With ``allow_empty``,
    ``""`` or ``"none"`` gives ``[]``."""
    return _choice_list(value, allowed, what, allow_empty)
