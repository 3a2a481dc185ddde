"""Running syntheses, Pareto studies and simulations, and writing their results directories.

The functions here are the CADMS workflow as a Python API (the command line only parses flags
and prints): :func:`run_synthesis`, :func:`run_pareto` and :func:`simulate_design` return a
:class:`RunResults` held in memory; :func:`write_results` writes it to a results directory
(``results.json``, ``config.toml``, ``data/``, ``figures/``, ``report.html``/``report.md``)
atomically.
"""

from __future__ import annotations

import json
import math
import platform
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable

import numpy as np

from .._provenance import RUN_PACKAGES, package_versions
from ..algorithms import BestSoFar, get_algorithm, minimize_tracked
from ..mechanics import get_mechanism
from ..plotting import algorithm_color
from ..problems import get_problem
from ..problems import undetermined_summary
from ..synthesis import Target, responses_of
from ._config import InputError, make_config, mechanism_info, to_toml
from ._outdir import RESULTS_FILE, OutputTakenError, atomic_directory, plan_output
from ._schema import SCHEMA_ID
from ._series import read_series_csv, series_unit, write_series_csv

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence
    from typing import Any


__all__ = [
    "MATCH_TOLERANCE",
    "ProgressEvent",
    "RunResults",
    "build_problem",
    "read_series_csv",
    "run_pareto",
    "run_synthesis",
    "simulate_design",
    "target_warnings",
    "write_results",
    "write_series_csv",
]



@dataclass(frozen=True)
class ProgressEvent:
    """What a progress callback receives after every generation of every algorithm.

    Attributes
    ----------
    run : str
        Algorithm label (``"DE"``).
    index, count : int
        This algorithm's position (1-based) and the number of algorithms in the call.
    generation, n_gen : int
        Generations done, and the budget in generations of ``pop`` evaluations (``n_gen *
        pop`` evaluations; an algorithm whose generations evaluate fewer or more designs, ICA
        or ACO_R, runs more or fewer generations).
    n_eval : int
        Evaluations so far.
    best : float
        Best (feasible) objective so far; NaN while no design is feasible.
    elapsed : float
        Seconds since this algorithm started.
    done : bool
        True on the last event of an algorithm.
    n_eval_max : int
        The evaluation budget every algorithm gets (``pop * gens``).
    """

    run: str
    index: int
    count: int
    generation: int
    n_gen: int
    n_eval: int
    best: float
    elapsed: float
    done: bool = False
    n_eval_max: int = 0


@dataclass
class RunResults:
    """A finished run in memory: the ``results.json`` document and the data behind the figures.

    Attributes
    ----------
    doc : dict
        The JSON document (see ``docs/cli.md``); ``doc["config"]`` is the full configuration.
    t : ndarray or None
        The problem's time grid (s).
    target : Target or None
        The target responses (synthesis and Pareto runs).
    series : dict
        ``{run name: {engine response name: array}}`` in SI on ``t`` (for a simulation, the
        single entry ``"design"`` with every time response).
    """

    doc: dict
    t: np.ndarray | None = None
    target: Target | None = None
    series: dict = field(default_factory=dict)

    def write(self, out: str | os.PathLike[str] | None = None, **kwargs: Any) -> Path:
        """Shorthand for :func:`write_results` ``(self, out, **kwargs)``."""
        return write_results(self, out, **kwargs)


# -- small helpers ----------------------------------------------------------------------------
def _versions() -> dict:
    return {"python": platform.python_version(), **package_versions(RUN_PACKAGES, missing="not installed")}


def _header(kind, mechanism, config) -> dict:
    from .._citation import paper_reference
    from .._version import __version__

    return {
        "schema": SCHEMA_ID,
        "kind": kind,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "mechanism": mechanism,
        "package": {"name": "flexmech-problems", "version": __version__},
        "reference": paper_reference(),  # the paper the model and benchmark follow
        "versions": _versions(),
        "platform": platform.platform(),
        "config": config,
    }


def _design_dict(x, info) -> dict:
    return {n: {"value": float(v), "unit": u} for n, v, u in zip(info["variables"], x, info["units"])}


def _finite(v):
    v = float(v)
    return v if math.isfinite(v) else None


def _grid(t) -> dict:
    return {"start": float(t[0]), "stop": float(t[-1]), "n_points": int(t.size)}


def _json_safe(obj):
    """NaN/inf -> None, numpy scalars -> Python, recursively."""
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return _finite(obj)
    if isinstance(obj, np.ndarray):
        return _json_safe(obj.tolist())
    return obj


def _weighted(F, names, weights):
    """``sum_k w_k F[:, k]`` over ``weights`` in a fixed order."""
    acc = np.zeros(F.shape[0])
    for name, w in weights.items():
        acc = acc + w * F[:, names.index(name)]
    return acc


# -- problems ---------------------------------------------------------------------------------
def _check_model(config, info):
    try:
        info["simulate"](info["table_I"], **config["model_options"])
    except (TypeError, ValueError) as exc:
        raise InputError(f"model options: {exc}") from None


def _build_target(config, info):
    mech, opts, tg = config["mechanism"], config["model_options"], config["target"]
    if tg["file"]:
        try:
            target = Target.from_csv(tg["file"], mechanism=mech)
        except (ValueError, FileNotFoundError) as exc:
            raise InputError(f"--target: {exc}") from None
        source, design = "csv", None
    else:
        design = np.asarray(tg["design"] if tg["design"] is not None else info["table_I"], dtype=float)
        source = "design" if tg["design"] is not None else "paper"
        try:
            target = Target.from_design(mech, design, None, **opts)
        except ValueError as exc:
            what = "--target-design" if source == "design" else "target"
            raise InputError(f"{what}: {exc}; choose a design that assembles (slider-crank: l2 < l3; four-bar: "
                             f"Eq. 31)") from None
    target_info = {
        "source": source,
        "file": tg["file"],
        "design": None if design is None else _design_dict(design, info),
        "responses": list(target.available),
        "n_samples": int(target.t.size),
        "t_start": float(target.t[0]),
        "t_stop": float(target.t[-1]),
    }
    return target, target_info


def build_problem(config: Mapping[str, Any], which: str | None = None) -> tuple[Any, Target, dict[str, Any]]:
    """The pymoo problem, the target and the target's description for a configuration.

    Parameters
    ----------
    config : dict
        From :func:`make_config` (``"synthesize"`` or ``"pareto"``).
    which : {"synthesize", "pareto", "weighted"}, optional
        ``"weighted"``: the single-objective weighted sum of a Pareto configuration's objectives
        (what ``--weighted-de`` solves). Default: the configuration's command.

    Returns
    -------
    (SynthesisProblem, Target, dict)

    Raises
    ------
    InputError
        For model options the simulator rejects, a target file that does not fit (its message
        names the line or column), a target without the responses the synthesis needs, ...
    """
    which = which or config["command"]
    mech = config["mechanism"]
    info = mechanism_info(mech)
    _check_model(config, info)
    target, target_info = _build_target(config, info)
    kw = dict(config["model_options"])
    kw.update(target=target, bounds=config["bounds"] or None, normalization=config["normalization"])
    if which == "synthesize":
        name = f"{mech}-{config['synthesis'].replace('_', '-')}"
        if config.get("weights") is not None:
            kw["weights"] = config["weights"]
    elif which == "pareto":
        name = f"{mech}-multi"
        kw["objectives"] = tuple(config["objectives"])
    elif which == "weighted":
        name = f"{mech}-combined"
        kw["weights"] = config["weights"]
    else:
        raise ValueError(f"which must be synthesize, pareto or weighted; got {which!r}")
    try:
        problem = get_problem(name, **kw)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    problem.registry_name = name
    return problem, target, target_info


def _problem_info(problem, config, target_info, objectives, weights) -> dict:
    info = mechanism_info(config["mechanism"])
    return {
        "name": problem.registry_name,
        "synthesis": config.get("synthesis"),
        "objectives": list(objectives),
        "weights": dict(weights),
        "normalization": config["normalization"],
        "model": config["model"],
        "model_options": dict(config["model_options"]),
        "variables": [{"name": n, "unit": u, "low": float(lo), "high": float(hi)}
                      for n, u, lo, hi in zip(info["variables"], info["units"], problem.xl, problem.xu)],
        "error_names": list(problem.error_names),
        "constraint_names": list(problem.constraint_names),
        "time_grid": _grid(problem.t),
        "target": target_info,
        # what the target does not determine (scaling groups, docs/well_posed.md)
        "undetermined": undetermined_summary(problem),
    }


# -- one algorithm ----------------------------------------------------------------------------
def _best_objective(tracker):
    """The tracker's best feasible objective per generation, NaN before the first feasible one."""
    return [float("nan") if v is None else v for v in tracker.best_f]


def _run_one(problem, name, config, *, objective_of, running, progress, index, count, label, role):
    # GA, DE and PSO with their loops on arrays where that reproduces pymoo's run bit for bit
    # (the campaigns do the same; docs/performance.md, "Algorithm loop cost")
    algorithm = get_algorithm(name, pop_size=config["pop"], n_obj=problem.n_obj, implementation="auto")
    # every algorithm gets the same number of evaluations (as the campaigns do): ICA's
    # generations evaluate only its colonies and ACO_R's start with an archive of k designs, so
    # a count of generations would give them unequal budgets
    budget = int(config["pop"]) * int(config["gens"])
    t0 = time.perf_counter()
    last = [0.0]

    def event(tr, done):
        best = _best_objective(tr)
        return ProgressEvent(label, index, count, tr.n_gen[-1] if tr.n_gen else 0, config["gens"],
                             tr.n_evals[-1] if tr.n_evals else 0,
                             best[-1] if best else float("nan"),
                             time.perf_counter() - t0, done=done, n_eval_max=budget)

    def on_generation(tr):
        if progress is None:
            return
        now = time.perf_counter() - t0
        if now - last[0] >= 0.1:
            last[0] = now
            progress(event(tr, False))

    # the front's pick (running=False) is the latest generation's best; a synthesis keeps the best ever
    tracker = BestSoFar(objective_of, sources=("opt",), running=running, on_generation=on_generation)
    res, tracker = minimize_tracked(problem, algorithm, ("n_eval", budget), seed=config["seed"], tracker=tracker)
    wall = time.perf_counter() - t0
    if progress is not None:
        progress(event(tracker, True))
    return tracker, res, wall


def _run_record(problem, info, name, label, role, tracker, res, wall, config, best=None):
    if best is None:
        b = tracker.best
        best = (max(b.cv, 0.0), b.f, b.x, b.errors, b.g)
    cv, f, x, e, g = best
    return {
        "name": name,
        "label": label,
        "role": role,
        "color": algorithm_color(name),
        "design": _design_dict(x, info),
        "objective": float(f),
        "errors": {n: float(v) for n, v in zip(problem.error_names, e)},
        "constraints": {n: float(v) for n, v in zip(problem.constraint_names, g)},
        "feasible": bool(cv <= 0),
        "n_eval": int(res.algorithm.evaluator.n_eval),
        "n_gen": len(tracker.n_gen),
        "wall_time_s": float(wall),
        "seed": int(config["seed"]),
        "history": {"generation": list(tracker.n_gen), "n_eval": list(tracker.n_evals),
                    "best_objective": [_finite(v) for v in _best_objective(tracker)]},
        "responses_file": f"data/responses_{name}.csv",
        "_x": x,
    }


def _responses_of_runs(problem, runs, mechanism):
    X = np.array([r.pop("_x") for r in runs])
    r = problem.responses(X)
    keys = [s.key for s in responses_of(mechanism).values()]
    return {run["name"]: {k: np.asarray(r[k][i]) for k in keys} for i, run in enumerate(runs)}


def _best_run(runs):
    return min(runs, key=lambda r: (not r["feasible"], r["objective"]))["name"]


def _resolve(command, config, settings):
    merged = dict(config or {})
    merged.update({k: v for k, v in settings.items() if v is not None})
    return make_config(command, merged)


# -- plausibility of the outcome --------------------------------------------------------------
#: a best design whose error term (Eq. 24: an RMS normalised by a range, so a fraction) stays
#: above this has not matched the target; the summary says so
MATCH_TOLERANCE = 0.10


def _box_warnings(problem, target_info) -> list:
    """A target simulated from a design that lies outside the search box cannot be matched."""
    design = target_info.get("design")
    if design is None:
        return []
    out = []
    for (n, d), lo, hi in zip(design.items(), problem.xl, problem.xu):
        v = d["value"]
        if not lo <= v <= hi:
            out.append(f"{n} = {v:g} {d['unit']} outside [{float(lo):g}, {float(hi):g}]")
    if not out:
        return []
    name = get_mechanism(problem.mechanism).default_design_name  # Table I, or a linkage's first design
    default = "Table I" if name == "table_I" else name
    what = f"the {default} design" if target_info["source"] == "paper" else "the target design"
    return [f"{what} lies outside the bounds box ({'; '.join(out)}): the target cannot be matched exactly; "
            f"widen --bounds"]


def target_warnings(config: Mapping[str, Any]) -> list[str]:
    """Check a synthesis or Pareto configuration and say what makes its target unreachable.

    Builds the problem (so every input error is raised now, before a run) and returns the
    warnings known before running: a target design (the Table I design or ``--target-design``)
    outside the bounds box. The command line prints them before the run starts; the run's
    ``doc["warnings"]`` repeats them.

    Parameters
    ----------
    config : dict
        From :func:`make_config` (``"synthesize"`` or ``"pareto"``).

    Returns
    -------
    list of str

    Raises
    ------
    InputError
        As :func:`build_problem`.

    Examples
    --------
    >>> cfg = make_config("synthesize", {"mechanism": "slider-crank", "bounds": {"l3": [30, 40]}})
    >>> target_warnings(cfg)[0][:44]
    'the Table I design lies outside the bounds b'
    """
    problem, _, target_info = build_problem(config)
    return _box_warnings(problem, target_info)


def _match_warnings(runs, best_name, terms) -> list:
    """The error terms the objective is made of (``terms``), at the best design, above 10 %."""
    best = next(r for r in runs if r["name"] == best_name)
    bad = {n: best["errors"].get(n) for n in terms}
    bad = {n: v for n, v in bad.items() if v is None or not math.isfinite(v) or not v <= MATCH_TOLERANCE}
    if not bad:
        return []
    shown = ", ".join(f"{n} {'not finite' if v is None else f'{v:.3g}'}" for n, v in bad.items())
    return [f"target not matched: the best design ({best['label']}) has error terms above "
            f"{MATCH_TOLERANCE:.0%} ({shown}); check --bounds and the target, or raise the budget"]


# -- the three runs ---------------------------------------------------------------------------
def run_synthesis(config: Mapping[str, Any] | None = None, *,
                  progress: Callable[[ProgressEvent], None] | None = None, **settings: Any) -> RunResults:
    """Run one or several algorithms on a synthesis problem (the CADMS "run" button).

    Parameters
    ----------
    config : dict, optional
        A configuration (from :func:`make_config` or a partial dict of its keys).
    progress : callable, optional
        Called with a :class:`ProgressEvent` after generations (at most every 0.1 s, and at each
        algorithm's end).
    **settings
        Keys of the configuration overriding ``config``: ``mechanism``, ``synthesis``,
        ``algorithms``, ``pop``, ``gens``, ``seed``, ``target``, ``bounds``, ``model``,
        ``model_options``, ``weights``, ``normalization``, ...

    Returns
    -------
    RunResults
        ``doc["runs"]`` holds, per algorithm, its optimum (design with names and units, every
        error term, constraints), evaluations, wall time and error history. Every algorithm
        gets ``pop * gens`` evaluations. ``doc["warnings"]`` says when a target design lies
        outside the bounds box, and when an error term of the best design stays above
        :data:`MATCH_TOLERANCE` (10 %: the target is not matched).

    Raises
    ------
    InputError
        Before anything runs, for any input problem.

    Examples
    --------
    >>> res = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE",
    ...                     pop=8, gens=3)                                   # doctest: +SKIP
    >>> res.doc["runs"][0]["errors"]["velocity"]                             # doctest: +SKIP
    """
    config = _resolve("synthesize", config, settings)
    t_start = time.perf_counter()
    problem, target, target_info = build_problem(config, "synthesize")
    box_warnings = _box_warnings(problem, target_info)
    info = mechanism_info(config["mechanism"])
    runs = []
    for k, name in enumerate(config["algorithms"], start=1):
        tracker, res, wall = _run_one(problem, name, config, objective_of=lambda F: F[:, 0], running=True,
                                      progress=progress, index=k, count=len(config["algorithms"]), label=name,
                                      role="single-objective")
        runs.append(_run_record(problem, info, name, name, "single-objective", tracker, res, wall, config))
    series = _responses_of_runs(problem, runs, config["mechanism"])
    doc = _header("synthesis", config["mechanism"], config)
    doc.update({
        "problem": _problem_info(problem, config, target_info, list(problem.weights), problem.weights),
        "budget": {"pop_size": config["pop"], "n_gen": config["gens"], "n_evals": config["pop"] * config["gens"]},
        "seed": config["seed"],
        "runs": runs,
        "best": _best_run(runs),
        "warnings": box_warnings + _match_warnings(runs, _best_run(runs), list(problem.weights)),
        "total_wall_time_s": time.perf_counter() - t_start,
    })
    return RunResults(_json_safe(doc), problem.t, target, series)


def run_pareto(config: Mapping[str, Any] | None = None, *,
               progress: Callable[[ProgressEvent], None] | None = None, **settings: Any) -> RunResults:
    """Run a multi-objective algorithm (NSGA2 by default) on the error terms as objectives.

    The weighted-sum optimum is picked on the front with the configuration's weights (the
    slider-crank's Eq. 29 weights 0.4/0.3/0.3 by default; 1 each for the four-bar, Eq. 30);
    with ``weighted_de=True`` DE also solves the weighted single-objective problem, to mark its
    optimum next to the front.

    Parameters
    ----------
    config, progress, **settings
        As for :func:`run_synthesis`; the keys are ``algorithm``, ``objectives``, ``weights``,
        ``weighted_de`` besides the common ones.

    Returns
    -------
    RunResults
        ``doc["front"]`` holds the front (objective values, designs, feasibility),
        ``doc["weighted_pick"]`` the weighted-sum pick and ``doc["runs"]`` one entry for the
        front's algorithm (its pick as design) and one for DE if run.
    """
    config = _resolve("pareto", config, settings)
    t_start = time.perf_counter()
    problem, target, target_info = build_problem(config, "pareto")
    box_warnings = _box_warnings(problem, target_info)
    info = mechanism_info(config["mechanism"])
    names, weights = list(config["objectives"]), dict(config["weights"])
    count = 2 if config["weighted_de"] else 1

    def weighted(F):
        return _weighted(F, names, weights)

    algo = config["algorithm"]
    tracker, res, wall = _run_one(problem, algo, config, objective_of=weighted, running=False, progress=progress,
                                  index=1, count=count, label=algo, role="front")
    pop = res.opt
    F = np.atleast_2d(pop.get("F"))
    X = np.atleast_2d(pop.get("X"))
    E = np.atleast_2d(pop.get("E"))
    G = np.atleast_2d(pop.get("G"))
    cv = np.asarray(pop.get("CV"), dtype=float).reshape(-1)
    ws = weighted(F)
    feas = cv <= 0
    idx = int(np.flatnonzero(feas)[np.argmin(ws[feas])]) if feas.any() else int(np.argmin(cv))
    pick = (max(float(cv[idx]), 0.0), float(ws[idx]), X[idx], E[idx], G[idx])
    runs = [_run_record(problem, info, algo, f"{algo} weighted-sum pick", "front", tracker, res, wall, config,
                        best=pick)]
    if config["weighted_de"]:
        wproblem, _, _ = build_problem(config, "weighted")
        tr2, res2, wall2 = _run_one(wproblem, "DE", config, objective_of=lambda F: F[:, 0], running=True,
                                    progress=progress, index=2, count=count, label="DE", role="weighted-sum")
        rec = _run_record(wproblem, info, "DE", "DE (weighted sum)", "weighted-sum", tr2, res2, wall2, config)
        runs.append(rec)
    series = _responses_of_runs(problem, runs, config["mechanism"])
    doc = _header("pareto", config["mechanism"], config)
    doc.update({
        "problem": _problem_info(problem, config, target_info, names, weights),
        "budget": {"pop_size": config["pop"], "n_gen": config["gens"], "n_evals": config["pop"] * config["gens"]},
        "seed": config["seed"],
        "runs": runs,
        "best": _best_run(runs),
        "warnings": box_warnings + _match_warnings(runs, _best_run(runs), names),
        "front": {"objectives": names, "F": F.tolist(), "X": X.tolist(), "feasible": feas.tolist(),
                  "n_points": int(F.shape[0])},
        "weighted_pick": {"weights": weights, "index": idx, "weighted_sum": float(ws[idx])},
        "total_wall_time_s": time.perf_counter() - t_start,
    })
    return RunResults(_json_safe(doc), problem.t, target, series)


def simulate_design(config: Mapping[str, Any] | None = None, **settings: Any) -> RunResults:
    """Simulate one design and summarise its responses (peaks, frequencies, buckling, validity).

    Parameters
    ----------
    config : dict, optional
        A ``"simulate"`` configuration (keys ``mechanism``, ``design``, ``model``,
        ``model_options``, ``out``, ``formats``).
    **settings
        Override ``config``.

    Returns
    -------
    RunResults
        ``doc`` with ``peaks`` (min, max, largest magnitude and its time per response, SI),
        ``frequencies`` (Hz), ``buckling_ratio``, ``valid`` and ``reason``; ``series["design"]``
        every time response.

    Raises
    ------
    InputError
        For a design that cannot assemble (slider-crank ``l2 >= l3``; four-bar outside Eq. 31)
        or model options the simulator rejects. A design that assembles but buckles is
        simulated and reported ``valid: false`` with the reason.
    """
    config = _resolve("simulate", config, settings)
    t_start = time.perf_counter()
    mech = config["mechanism"]
    info = mechanism_info(mech)
    x = np.asarray(config["design"], dtype=float)
    shown = ", ".join(f"{n}={v:g}" for n, v in zip(info["variables"], x))
    why = info["spec"].design_error(x)  # the mechanism's own assembly rule (e.g. Eq. 25 or Eq. 31)
    if why is not None:
        raise InputError(f"--design {shown}: {why}")
    try:
        r = info["simulate"](x, **config["model_options"])
    except (TypeError, ValueError) as exc:
        raise InputError(f"model options: {exc}") from None
    t = np.asarray(r.t)
    series = {k: np.asarray(v) for k, v in r.items()
              if k not in ("t", "design") and np.ndim(v) >= 1 and np.shape(v)[0] == t.size}
    peaks = {}
    for k, v in series.items():
        if v.ndim != 1 or k.endswith("_angle"):
            continue
        ok = np.isfinite(v)
        if ok.any():
            i = int(np.nanargmax(np.abs(v)))
            peaks[k] = {"unit": series_unit(k), "min": float(np.nanmin(v)), "max": float(np.nanmax(v)),
                        "peak": float(abs(v[i])), "t_peak": float(t[i])}
        else:
            peaks[k] = {"unit": series_unit(k), "min": None, "max": None, "peak": None, "t_peak": None}
    freqs = {k: {"unit": "Hz", "values": [_finite(f) for f in np.ravel(v)]}
             for k, v in r.items() if k.endswith("_frequencies")}
    buckling = {k: _finite(v) for k, v in r.items() if k.endswith("_buckling_ratio")}
    doc = _header("simulation", mech, config)
    doc.update({
        "design": _design_dict(x, info),
        "model": config["model"],
        "model_options": dict(config["model_options"]),
        "valid": bool(r.valid),
        "reason": str(r.reason),
        "time_grid": _grid(t),
        "peaks": peaks,
        "frequencies": freqs,
        "buckling_ratio": buckling,
        "total_wall_time_s": time.perf_counter() - t_start,
    })
    return RunResults(_json_safe(doc), t, None, {"design": series})


# -- writing ----------------------------------------------------------------------------------
def _write_json(path, doc):
    Path(path).write_text(json.dumps(_json_safe(doc), indent=2, allow_nan=False) + "\n")


def write_results(results: RunResults, out: str | os.PathLike[str] | None = None, *, force: bool | None = None,
                  formats: Sequence[str] | None = None, report: Sequence[str] | None = None,
                  progress: Callable[[str], None] | None = None) -> Path:
    """Write a run to a results directory, atomically, never replacing results silently.

    Parameters
    ----------
    results : RunResults
    out : str or Path, optional
        Default: the configuration's ``out``. If it holds results already, the results go to
        the first free ``out-2``, ``out-3``, ... unless ``force``.
    force : bool, optional
        Replace an existing results directory (default: the configuration's ``force``).
    formats : sequence of {"png", "svg", "pdf"}, optional
        Figure formats (default: the configuration's ``formats``).
    report : sequence of {"html", "md"}, optional
        Reports to write (default: the configuration's ``report``; none for a simulation).
    progress : callable, optional
        Called with a short line (``"figure 3/8: velocity"``) before each figure and report.

    Returns
    -------
    Path
        The directory written: ``out``, or ``out-2``, ... when ``out`` holds results (also when
        another run wrote ``out`` while this one ran: writers of a directory are serialised by
        a lock file beside it, and none takes a directory another has filled).

    Raises
    ------
    InputError
        If ``out`` cannot be created (checked before anything is written), or ``force`` would
        replace a directory that is not a results directory.

    Notes
    -----
    Everything is written into a temporary sibling directory that is renamed into place at
    the end, so an error or an interrupt leaves the old results (or nothing) and no half-written
    directory; a temporary left by a killed writer is removed by the next writer.
    """
    doc = dict(results.doc)
    cfg = doc["config"]
    out = out if out is not None else cfg.get("out")
    if out is None:
        raise InputError("no output directory: give --out DIR (or out = \"DIR\" in the config file)")
    force = cfg.get("force", False) if force is None else force
    formats = list(formats or cfg.get("formats") or ["png"])
    report = list(cfg.get("report", []) if report is None else report)
    for _ in range(1000):  # each retry means another run took the planned directory meanwhile
        final = plan_output(out, force)
        try:
            with atomic_directory(final, replace=force) as tmp:
                _fill(tmp, results, doc, cfg, formats, report, progress)
        except OutputTakenError:
            continue
        return final
    raise InputError(f"--out {out}: every candidate directory was taken by concurrent runs; choose another --out")


def _fill(tmp, results, doc, cfg, formats, report, progress):
    from ._report import render

    data_dir = tmp / "data"
    data_dir.mkdir()
    data = []
    if doc["kind"] == "simulation":
        write_series_csv(data_dir / "responses.csv", results.t, results.series["design"])
        series = {k: {"unit": series_unit(k), "values": _json_safe(np.asarray(v))}
                  for k, v in results.series["design"].items()}
        _write_json(data_dir / "responses.json", {"t": _json_safe(results.t), "series": series})
        data += ["data/responses.csv", "data/responses.json"]
    else:
        results.target.to_csv(data_dir / "target.csv")
        data.append("data/target.csv")
        for run in doc["runs"]:
            write_series_csv(tmp / run["responses_file"], results.t, results.series[run["name"]])
            data.append(run["responses_file"])
    doc["files"] = {"results": RESULTS_FILE, "config": "config.toml", "data": data, "figures": [],
                    "reports": []}
    (tmp / "config.toml").write_text(to_toml(cfg))
    _write_json(tmp / RESULTS_FILE, doc)
    render(tmp, formats=formats, report=report, progress=progress)
