"""One run of a campaign: ``minimize(problem, get_algorithm(...), termination, seed=seed)``.

:func:`run_one` is a plain module-level function of a plain dict, so it can be shipped to a
``ProcessPoolExecutor`` worker or a Dask worker alike; it returns the run's record (a dict with
the columns of :class:`~flexmech_problems.studies.store.ResultStore`), never raises, and a failed
run comes back with ``status = "failed"`` and its traceback.

The per-generation history is kept by :class:`BestSoFar`, a pymoo ``Callback`` that stores, after
each generation, the evaluations so far and the best feasible objective so far (no
``save_history``: a 250-generation history is three short lists).
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import time
import traceback
from dataclasses import asdict, dataclass, field

import numpy as np
from pymoo.core.callback import Callback

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

__all__ = ["BestSoFar", "RunSpec", "budget_hash", "package_versions", "run_one"]

_VERSION_PACKAGES = ("flexmech-problems", "numpy", "scipy", "numba", "pymoo", "matplotlib", "dask", "distributed")
_versions_cache = None


def package_versions() -> dict:
    """Installed versions of the packages a run depends on (None where absent)."""
    global _versions_cache
    if _versions_cache is None:
        from importlib import metadata

        from .._version import __version__

        out: dict[str, str | None] = {}
        for name in _VERSION_PACKAGES:
            try:
                out[name] = metadata.version(name)
            except metadata.PackageNotFoundError:
                out[name] = None
        # this package's own version from its one source, not from (possibly stale) install metadata
        out["flexmech-problems"] = __version__
        _versions_cache = out
    return dict(_versions_cache)


def _canonical_json(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"))


def budget_hash(config: dict) -> str:
    """16 hex digits identifying everything but the seed that defines a run."""
    keys = ("problem", "problem_options", "algorithm", "algorithm_options", "pop_size", "n_gen", "n_evals")
    return hashlib.sha256(_canonical_json({k: config.get(k) for k in keys}).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class RunSpec:
    """Everything that defines one run (the seed included)."""

    campaign: str
    problem: str
    algorithm: str
    seed: int
    pop_size: int
    n_gen: int | None = None
    n_evals: int | None = None
    problem_options: dict = field(default_factory=dict)
    algorithm_options: dict = field(default_factory=dict)

    def __post_init__(self):
        if (self.n_gen is None) == (self.n_evals is None):
            raise ValueError(f"{self.algorithm}: give exactly one of n_gen and n_evals")

    @property
    def config(self) -> dict:
        """The run's configuration without the campaign name and seed (what the hash covers)."""
        d = asdict(self)
        d.pop("campaign")
        d.pop("seed")
        return d

    @property
    def budget_hash(self) -> str:
        """Hash of the run's budget and options (:func:`budget_hash` of its config)."""
        return budget_hash(self.config)

    @property
    def key(self) -> tuple:
        """``(problem, algorithm, seed, budget_hash)``, unique within a campaign."""
        return (self.problem, self.algorithm, int(self.seed), self.budget_hash)

    @property
    def termination(self) -> tuple[str, int]:
        """pymoo's termination: ``("n_eval", n_evals)`` or ``("n_gen", n_gen)``."""
        # RunSpec is built with exactly one of n_evals and n_gen (Campaign checks the budget)
        return ("n_eval", int(self.n_evals)) if self.n_evals is not None else ("n_gen", int(self.n_gen))  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """The run as a plain dict (to ship it to another process)."""
        return asdict(self)


def _better(f, cv, best):
    """Deb's rules: feasible beats infeasible; then lower objective, or lower violation."""
    if best is None:
        return True
    bf, bcv = best[0], best[1]
    if cv <= 0 and bcv > 0:
        return True
    if cv <= 0 and bcv <= 0:
        return f < bf
    if cv > 0 and bcv > 0:
        return cv < bcv
    return False


class BestSoFar(Callback):
    """Best design so far and, per generation, ``(n_gen, n_evals, best feasible F)``.

    ``best_f`` holds None for generations before the first feasible design. ``best`` is
    ``(f, cv, x, errors)`` of the best design seen in ``algorithm.opt`` or ``algorithm.pop``.
    """

    def __init__(self) -> None:
        super().__init__()
        self.n_gen: list[int] = []
        self.n_evals: list[int] = []
        self.best_f: list[float | None] = []
        self.best: tuple[float, float, np.ndarray, np.ndarray | None] | None = None  # (f, cv, x, errors)

    def notify(self, algorithm: Any) -> None:
        """pymoo callback: record the best feasible objective after each generation."""
        for pop in (algorithm.opt, algorithm.pop):
            if pop is None or len(pop) == 0:
                continue
            F = np.asarray(pop.get("F"), dtype=float)[:, 0]
            CV = pop.get("CV")
            CV = np.zeros(len(F)) if CV is None else np.asarray(CV, dtype=float).reshape(len(F), -1)[:, 0]
            feas = CV <= 0
            i = int(np.flatnonzero(feas)[np.argmin(F[feas])]) if feas.any() else int(np.argmin(CV))
            if _better(F[i], CV[i], self.best):
                E = pop.get("E")
                errors = None if E is None else np.asarray(E[i], dtype=float).copy()
                self.best = (float(F[i]), float(CV[i]), np.asarray(pop.get("X")[i], dtype=float).copy(), errors)
        self.n_gen.append(int(algorithm.n_iter))
        self.n_evals.append(int(algorithm.evaluator.n_eval))
        b = self.best
        self.best_f.append(b[0] if b is not None and b[1] <= 0 else None)

    def history(self) -> dict[str, list[Any]]:
        """``{"n_gen", "n_evals", "best_f"}`` lists, one entry per generation."""
        return {"n_gen": list(self.n_gen), "n_evals": list(self.n_evals), "best_f": list(self.best_f)}


def _algorithm(spec):
    """The run's pymoo algorithm: the paper's seven by ``get_algorithm``, the benchmark suite's
    (pymoo CMA-ES, Optuna TPE and CMA-ES samplers) by ``suite_algorithm``."""
    from ..algorithms import get_algorithm
    from ..suite import SUITE_ALGORITHMS, suite_algorithm

    if spec.algorithm in SUITE_ALGORITHMS:
        return suite_algorithm(spec.algorithm, pop_size=spec.pop_size, **spec.algorithm_options)
    return get_algorithm(spec.algorithm, pop_size=spec.pop_size, **spec.algorithm_options)


def _iso(t):
    return time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(t))


def run_one(spec: RunSpec | dict[str, Any]) -> dict[str, Any]:
    """Run one campaign cell and return its record (never raises).

    Parameters
    ----------
    spec : RunSpec or dict
        The run (``RunSpec.to_dict()`` when shipped to another process).
    """
    if isinstance(spec, dict):
        spec = RunSpec(**spec)
    from pymoo.optimize import minimize

    from ..problems import get_problem

    cfg = spec.config
    record = {
        "campaign": spec.campaign, "problem": spec.problem, "algorithm": spec.algorithm,
        "seed": int(spec.seed), "budget_hash": spec.budget_hash, "config": cfg,
        "pop_size": int(spec.pop_size), "n_gen_max": spec.n_gen, "n_evals_max": spec.n_evals,
        "worker": f"{socket.gethostname()}:{os.getpid()}", "versions": package_versions(),
    }
    t_start = time.time()
    record["started_at"] = _iso(t_start)
    try:
        t0 = time.perf_counter()
        problem = get_problem(spec.problem, **spec.problem_options)
        if problem.n_obj != 1:
            raise ValueError(f"{spec.problem} has {problem.n_obj} objectives; campaigns need single-objective problems")
        algorithm = _algorithm(spec)
        callback = BestSoFar()
        record["setup_s"] = time.perf_counter() - t0
        w0, c0 = time.perf_counter(), time.process_time()
        res = minimize(problem, algorithm, spec.termination, seed=int(spec.seed), callback=callback,
                       verbose=False, save_history=False)
        record["wall_s"] = time.perf_counter() - w0
        record["cpu_s"] = time.process_time() - c0
        f, cv, x, errors = callback.best  # type: ignore[misc]  # every generation records a best
        names = list(getattr(problem, "error_names", ()))
        record.update({
            "status": "done", "best_f": f, "best_cv": max(cv, 0.0), "feasible": int(cv <= 0),
            "best_x": dict(zip(problem.variables, x.tolist())) if getattr(problem, "variables", None) else x.tolist(),
            "best_errors": None if errors is None else dict(zip(names, errors.tolist())),
            "n_evals": int(res.algorithm.evaluator.n_eval),
            "n_gen": callback.n_gen[-1] if callback.n_gen else 0,
            "history": callback.history(),
        })
    except Exception:  # noqa: BLE001 -- a run's failure is data, stored with its traceback
        record.update({"status": "failed", "message": traceback.format_exc()})
    record["finished_at"] = _iso(time.time())
    return record
