"""Name-based factory for the algorithms compared in the paper.

:func:`get_algorithm` returns a ready-to-use pymoo algorithm for every name in
:func:`list_algorithms`, sized so that one generation costs (about)
``pop_size`` evaluations for every single-objective method, which makes
``("n_gen", k)`` budgets comparable across methods::

    name     algorithm                            evaluations per generation
    -------  -----------------------------------  ---------------------------------
    GA       pymoo GA(pop_size)                   pop_size (n_offsprings = pop_size)
    DE       pymoo DE(pop_size)                   pop_size
    PSO      pymoo PSO(pop_size)                  pop_size
    SA       SA(pop_size) - pop_size chains       pop_size
    ABC      ABC(2 * pop_size) - colony of        pop_size (one generation is one
             2*pop_size bees, SN = pop_size       phase: employed or onlooker)
    AC/ACOR  ACOR(archive_size=50,                pop_size (first generation: the
             n_ants=pop_size)                     archive, k = 50)
    ICA      ICA(pop_size) - pop_size countries   number of colonies = pop_size -
                                                  surviving empires (first: pop_size)
    NSGA2    pymoo NSGA2(pop_size)                pop_size
    NSGA3    pymoo NSGA3, Das-Dennis directions   pop_size
    MOEAD    pymoo MOEAD, Das-Dennis directions   number of directions (<= pop_size;
                                                  = pop_size for 2 objectives)

GA, DE and PSO come as pymoo's classes (``implementation="pymoo"``, the default) or as their
array versions ``ArrayGA``, ``ArrayDE``, ``ArrayPSO`` (``"array"``, or ``"auto"`` where they
reproduce the configuration): the same runs bit for bit, a fraction of pymoo's bookkeeping.
"""

from __future__ import annotations

import difflib
import inspect
import numbers
from math import comb

import numpy as np
from pymoo.core.evaluator import Evaluator

from ._evaluator import BulkEvaluator

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.algorithm import Algorithm
    from pymoo.core.problem import Problem

__all__ = ["ALIASES", "ALGORITHM_NAMES", "canonical_algorithm", "get_algorithm", "list_algorithms"]

#: canonical names, in the paper's order, then the multi-objective ones
ALGORITHM_NAMES = ("GA", "SA", "DE", "PSO", "ICA", "ABC", "AC", "NSGA2", "NSGA3", "MOEAD")

#: alternative spellings (upper-case) -> canonical name
ALIASES = {"ACOR": "AC", "ACO_R": "AC", "ACO": "AC", "NSGA-II": "NSGA2",
           "NSGA-III": "NSGA3", "MOEA/D": "MOEAD", "NSGAII": "NSGA2", "NSGAIII": "NSGA3"}

_MULTI = ("NSGA2", "NSGA3", "MOEAD")


def list_algorithms(include_aliases: bool = False, *, problem: Problem | None = None) -> list[str]:
    """Names accepted by :func:`get_algorithm`.

    Parameters
    ----------
    include_aliases : bool, default False
        Also list the alternative spellings (e.g. ``"ACOR"`` for ``"AC"``).
    problem : pymoo Problem, optional
        Only the algorithms that can solve it: single- or multi-objective by ``problem.n_obj``,
        and without MOEAD when it has constraints (every synthesis problem has).

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> list_algorithms(problem=fm.get_problem("slider-crank-multi"))
    ['NSGA2', 'NSGA3']
    """
    if problem is not None:
        multi = int(getattr(problem, "n_obj", 1)) > 1
        constrained = bool(getattr(problem, "has_constraints", lambda: False)())
        names = [n for n in ALGORITHM_NAMES if (n in _MULTI) == multi and not (constrained and n == "MOEAD")]
        if include_aliases:
            names += sorted(a for a, n in ALIASES.items() if n in names)
        return names
    names = list(ALGORITHM_NAMES)
    if include_aliases:
        names += sorted(ALIASES)
    return names


#: smallest ``pop_size`` of each algorithm: DE's mutation needs three members besides the
#: target (Storn & Price 1997), ICA and ABC need two countries / food sources, the others one or
#: two for their selection
MIN_POP_SIZE = {"GA": 2, "SA": 1, "DE": 4, "PSO": 2, "ICA": 2, "ABC": 2, "AC": 1,
                "NSGA2": 2, "NSGA3": 2, "MOEAD": 2}
#: largest ``pop_size``: far above any useful population, and the memory of one generation
MAX_POP_SIZE = 1_000_000

# numeric options of our algorithms: (kind, low, high, low_open, high_open); None allowed where
# the constructor's default is None
_INT, _REAL = "integer", "number"
_RANGES = {
    "ABC": {"limit": (_INT, 1, None), "max_scouts": (_INT, 0, None),
            "modification_rate": (_REAL, 0.0, 1.0, True, False)},
    "ICA": {"n_imperialists": (_INT, 1, None), "beta": (_REAL, 0.0, None, True), "gamma": (_REAL, 0.0, np.pi),
            "xi": (_REAL, 0.0, 1.0), "revolution_rate": (_REAL, 0.0, 1.0), "damp_ratio": (_REAL, 0.0, 1.0, True)},
    "SA": {"T0": (_REAL, 0.0, None, True), "chi0": (_REAL, 0.0, 1.0, True, True),
           "alpha": (_REAL, 0.0, 1.0, True, True), "stage_length": (_INT, 1, None),
           "final_temperature_ratio": (_REAL, 0.0, 1.0, True, True), "step0": (_REAL, 0.0, None, True),
           "step_c": (_REAL, 0.0, None, True)},
    "AC": {"archive_size": (_INT, 2, None), "q": (_REAL, 0.0, None, True), "xi": (_REAL, 0.0, None, True)},
    "DE": {"F": (_REAL, 0.0, 2.0, True), "CR": (_REAL, 0.0, 1.0)},
    "PSO": {"w": (_REAL, 0.0, None), "c1": (_REAL, 0.0, None), "c2": (_REAL, 0.0, None),
            "max_velocity_rate": (_REAL, 0.0, None, True)},
}


def _fmt(value):
    if isinstance(value, (numbers.Real, np.floating)) and not isinstance(value, (bool, np.bool_)):
        return repr(float(value)) if not isinstance(value, (numbers.Integral, np.integer)) else str(int(value))
    return repr(value)


def _check_pop_size(key, pop_size):
    lo = MIN_POP_SIZE[key]
    what = {"ABC": " (food sources; the colony has 2 * pop_size bees)", "AC": " (ants per generation)",
            "ICA": " (countries)", "SA": " (chains)"}.get(key, "")
    if (isinstance(pop_size, (bool, np.bool_)) or not isinstance(pop_size, (numbers.Integral, np.integer))
            or not lo <= pop_size <= MAX_POP_SIZE):
        raise ValueError(f"{key}: pop_size{what} must be an integer in [{lo}, {MAX_POP_SIZE}]; "
                         f"got {_fmt(pop_size)}")
    return int(pop_size)


def _accepted_options(classes):
    """Keyword names the constructors accept, following ``**kwargs`` up each class's MRO."""
    names = set()
    for cls in classes:
        for klass in cls.__mro__:
            init = klass.__dict__.get("__init__")
            if init is None:
                continue
            params = inspect.signature(init).parameters
            names |= {n for n, p in params.items() if n != "self" and p.kind is not p.VAR_POSITIONAL
                      and p.kind is not p.VAR_KEYWORD}
            if not any(p.kind is p.VAR_KEYWORD for p in params.values()):
                break
    return names


def _check_options(key, kwargs, classes, ours):
    """Refuse unknown (misspelt) options and out-of-range values, naming the valid ones."""
    accepted = _accepted_options(classes) - set(ours)
    unknown = sorted(set(kwargs) - accepted)
    if unknown:
        bad = unknown[0]
        # get_algorithm's own keywords are valid too (given by name, not through **kwargs)
        shown = sorted(accepted | {"pop_size"} | ({"n_obj"} if key in _MULTI else set()))
        near = difflib.get_close_matches(bad, shown, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ValueError(f"{key}: unknown option {bad!r}{hint}; valid options: {', '.join(shown)}")
    for name, spec in _RANGES.get(key, {}).items():
        if name not in kwargs or kwargs[name] is None:
            continue
        kind, low, high, *opens = spec
        low_open, high_open = (opens + [False, False])[:2]
        v = kwargs[name]
        is_num = isinstance(v, (numbers.Real, np.floating, np.integer)) and not isinstance(v, (bool, np.bool_))
        if kind == _INT:
            is_num = is_num and isinstance(v, (numbers.Integral, np.integer))
        ok = is_num and np.isfinite(float(v))
        if ok:
            ok = (v > low if low_open else v >= low) and (high is None or (v < high if high_open else v <= high))
        if not ok:
            lo_s = ("(" if low_open else "[") + f"{low:g}"
            hi_s = "inf)" if high is None else f"{high:g}" + (")" if high_open else "]")
            raise ValueError(f"{key}: option {name} must be {'an' if kind == _INT else 'a'} {kind} in {lo_s}, {hi_s}; got {_fmt(v)}")


def canonical_algorithm(name: str) -> str:
    """The canonical name of an algorithm: case-insensitive, aliases resolved (``"acor"`` ->
    ``"AC"``, ``"NSGA-II"`` -> ``"NSGA2"``). The one canonicaliser of the package: the command
    line, configurations and campaigns all call it.

    Raises ``ValueError`` naming the valid names.

    Examples
    --------
    >>> canonical_algorithm("aco_r"), canonical_algorithm("nsga-ii")
    ('AC', 'NSGA2')
    """
    return _canonical(name)


def _canonical(name: str) -> str:
    if not isinstance(name, str):
        raise ValueError(f"algorithm name must be a string; got {_fmt(name)}")
    key = str(name).strip().upper()
    key = ALIASES.get(key, key)
    if key not in ALGORITHM_NAMES:
        valid = ", ".join(list_algorithms(include_aliases=True))
        raise ValueError(f"unknown algorithm {name!r}; valid names (case-insensitive): {valid}")
    return key


def _das_dennis(n_obj: int, max_points: int):
    """Das-Dennis directions with the most points not exceeding ``max_points``."""
    from pymoo.util.ref_dirs import get_reference_directions

    if n_obj < 2:
        raise ValueError("n_obj must be >= 2 for reference directions")
    p = 1
    while comb(p + 1 + n_obj - 1, n_obj - 1) <= max_points:
        p += 1
    return get_reference_directions("das-dennis", n_obj, n_partitions=p)


#: how get_algorithm builds GA, DE and PSO: pymoo's classes, their array versions (the same runs
#: bit for bit, a fraction of pymoo's per-individual bookkeeping), or the array version where it
#: reproduces the configuration and pymoo's otherwise
IMPLEMENTATIONS = ("pymoo", "array", "auto")
_ARRAY_NAMES = ("GA", "DE", "PSO")


def get_algorithm(name: str, *, pop_size: int = 50, n_obj: int | None = None, implementation: str = "pymoo",
                  **kwargs: Any) -> Algorithm:
    """Build an algorithm by name.

    Parameters
    ----------
    name : str
        One of ``"GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"`` (single
        objective; ``"ACOR"`` is an alias of ``"AC"``) or ``"NSGA2", "NSGA3",
        "MOEAD"`` (multi-objective); case-insensitive.
    pop_size : int, default 50
        Evaluations per generation (see the module table; for ABC this is the
        number of food sources ``SN``, i.e. a colony of ``2 * pop_size`` bees;
        for ACO_R the number of ants ``m`` while the archive keeps the paper's
        ``k = 50`` unless ``archive_size`` is given; for ICA the number of
        countries).
    n_obj : int, optional
        Number of objectives; required by ``"NSGA3"`` and ``"MOEAD"`` to
        build Das-Dennis reference directions (the largest set with at most
        ``pop_size`` directions) unless ``ref_dirs`` is passed.
    **kwargs
        Forwarded to the algorithm's constructor (e.g. ``limit`` for ABC,
        ``archive_size``/``q`` for ACO_R, ``T0`` for SA, ``beta`` for ICA,
        pymoo options such as ``sampling``).

    Returns
    -------
    pymoo.core.algorithm.Algorithm

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid names) or a missing
        ``n_obj`` for NSGA3/MOEAD.
    """
    key = _canonical(name)
    if implementation not in IMPLEMENTATIONS:
        raise ValueError(f"{key}: implementation must be one of {', '.join(map(repr, IMPLEMENTATIONS))}; "
                         f"got {implementation!r}")
    pop_size = _check_pop_size(key, pop_size)
    if n_obj is not None and (isinstance(n_obj, (bool, np.bool_))
                              or not isinstance(n_obj, (numbers.Integral, np.integer)) or not 1 <= n_obj <= 10):
        raise ValueError(f"{key}: n_obj must be an integer in [1, 10]; got {_fmt(n_obj)}")
    try:
        algorithm = _build(key, pop_size, n_obj, dict(kwargs))
        if implementation != "pymoo" and key in _ARRAY_NAMES:
            algorithm = _array_version(key, algorithm, pop_size, kwargs, implementation)
    except (ValueError, TypeError):
        raise
    except Exception as exc:  # pymoo raises bare Exceptions for some options (e.g. a DE variant)
        raise ValueError(f"{key}: {exc}") from exc
    ev = algorithm.evaluator
    if type(ev) is Evaluator:  # pymoo's default: the same values stored in bulk (ours have it already)
        algorithm.evaluator = BulkEvaluator(skip_already_evaluated=ev.skip_already_evaluated,
                                            evaluate_values_of=ev.evaluate_values_of, callback=ev.callback)
    return algorithm


def _array_version(key, algorithm, pop_size, kwargs, implementation):
    """The array subclass of ``algorithm``'s class, built with the same arguments, when it
    reproduces the configuration; else ``algorithm`` (``"auto"``) or a ``ValueError`` (``"array"``)."""
    from ._array_base import unsupported

    reason = unsupported(algorithm)
    if reason is not None:
        if implementation == "auto":
            return algorithm
        raise ValueError(f"{key}: implementation='array' does not reproduce pymoo with {reason}; "
                         "use implementation='pymoo' (or 'auto')")
    return _build(key, pop_size, None, dict(kwargs), array=True)


def _build(key, pop_size, n_obj, kwargs, array=False):

    if key == "GA":
        from pymoo.algorithms.soo.nonconvex.ga import GA

        _check_options(key, kwargs, [GA], ["pop_size"])
        if array:
            from ._array_ga import ArrayGA as GA
        kwargs.setdefault("eliminate_duplicates", True)
        return GA(pop_size=pop_size, **kwargs)
    if key == "DE":
        from pymoo.algorithms.soo.nonconvex.de import DE, Variant

        # DE sets eliminate_duplicates itself and builds selection, n_diffs and crossover from variant
        _check_options(key, kwargs, [DE, Variant],
                       ["pop_size", "selection", "n_diffs", "crossover", "eliminate_duplicates", "mating", "survival"])
        if array:
            from ._array_de import ArrayDE as DE
        return DE(pop_size=pop_size, **kwargs)
    if key == "PSO":
        from pymoo.algorithms.soo.nonconvex.pso import PSO

        _check_options(key, kwargs, [PSO], ["pop_size"])
        if array:
            from ._array_pso import ArrayPSO as PSO
        return PSO(pop_size=pop_size, **kwargs)
    if key == "SA":
        from ._sa import SA

        _check_options(key, kwargs, [SA], ["pop_size"])
        return SA(pop_size=pop_size, **kwargs)
    if key == "ICA":
        from ._ica import ICA

        _check_options(key, kwargs, [ICA], ["pop_size"])
        return ICA(pop_size=pop_size, **kwargs)
    if key == "ABC":
        from ._abc import ABC

        _check_options(key, kwargs, [ABC], ["pop_size"])
        return ABC(pop_size=2 * pop_size, **kwargs)
    if key == "AC":
        from ._acor import ACOR

        _check_options(key, kwargs, [ACOR], ["n_ants"])
        kwargs.setdefault("archive_size", 50)
        return ACOR(n_ants=pop_size, **kwargs)
    if key == "NSGA2":
        from pymoo.algorithms.moo.nsga2 import NSGA2

        _check_options(key, kwargs, [NSGA2], ["pop_size"])
        return NSGA2(pop_size=pop_size, **kwargs)
    if key in ("NSGA3", "MOEAD"):
        from pymoo.algorithms.moo.moead import MOEAD
        from pymoo.algorithms.moo.nsga3 import NSGA3

        _check_options(key, kwargs, [NSGA3 if key == "NSGA3" else MOEAD], ["pop_size"])
        ref_dirs = kwargs.pop("ref_dirs", None)
        if ref_dirs is None:
            if n_obj is None:
                raise ValueError(f"{key} needs n_obj (or ref_dirs) to build reference directions")
            ref_dirs = _das_dennis(int(n_obj), pop_size)
        if key == "NSGA3":
            return NSGA3(ref_dirs=ref_dirs, pop_size=max(pop_size, len(ref_dirs)), **kwargs)
        kwargs.setdefault("n_neighbors", min(20, max(2, len(ref_dirs) - 1)))
        return _unconstrained_moead()(ref_dirs=ref_dirs, **kwargs)
    raise AssertionError(key)  # pragma: no cover


def _unconstrained_moead():
    """pymoo's MOEA/D with a clear error on a constrained problem (it handles no constraints).

    pymoo's own check is a bare ``assert`` deep in its setup; every synthesis problem of this
    package has constraints (Eqs. 25 and 31, model validity), so MOEA/D is for user problems
    without constraints only (see :func:`list_algorithms` with ``problem=``).
    """
    from pymoo.algorithms.moo.moead import MOEAD

    class UnconstrainedMOEAD(MOEAD):
        def _setup(self, problem, **kwargs):
            if problem.has_constraints():
                raise ValueError(
                    "MOEAD (pymoo's MOEA/D) does not handle constraints and this problem has "
                    f"{problem.n_ieq_constr + problem.n_eq_constr} (every synthesis problem has); "
                    "use NSGA2 or NSGA3, or list_algorithms(problem=...) for those that apply")
            return super()._setup(problem, **kwargs)

    UnconstrainedMOEAD.__name__ = UnconstrainedMOEAD.__qualname__ = "MOEAD"
    return UnconstrainedMOEAD
