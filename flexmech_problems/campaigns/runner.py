"""One run of a campaign: ``minimize(problem, get_algorithm(...), termination, seed=seed)``.

:func:`run_one` is a plain module-level function of a plain dict, so it can be shipped to a
``ProcessPoolExecutor`` worker or a Dask worker alike; it returns the run's record (a dict with
the columns of :class:`~flexmech_problems.campaigns.store.ResultStore`), never raises, and a failed
run comes back with ``status = "failed"`` and its traceback.

The per-generation history is kept by :class:`~flexmech_problems.algorithms.BestSoFar` (the
package's one tracker, shared with ``flexmech synthesize``), a pymoo ``Callback`` that stores,
after each generation, the evaluations so far and the best feasible objective so far (no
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

from .._provenance import CAMPAIGN_PACKAGES as _VERSION_PACKAGES
from .._provenance import package_versions as _package_versions
from ..algorithms import BestSoFar  # noqa: F401  (re-exported: the campaigns' tracker is the package's one)

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

__all__ = ["BestSoFar", "RunSpec", "budget_hash", "package_versions", "run_one", "stop_pool"]

def package_versions() -> dict:
    """Installed versions of the packages a run depends on (None where absent)."""
    return _package_versions(_VERSION_PACKAGES)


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


def _algorithm(spec):
    """The run's pymoo algorithm: the paper's seven by ``get_algorithm``, the benchmark suite's
    (pymoo CMA-ES, Optuna TPE and CMA-ES samplers) by ``suite_algorithm``.

    GA, DE and PSO are built with ``implementation="auto"`` (unless the run's options name
    one): pymoo's algorithms with their loops on arrays wherever that reproduces the
    configuration, the same runs bit for bit at a fraction of pymoo's bookkeeping
    (``docs/performance.md``, "Algorithm loop cost")."""
    from ..algorithms import get_algorithm
    from ..suite import SUITE_ALGORITHMS, suite_algorithm

    if spec.algorithm in SUITE_ALGORITHMS:
        return suite_algorithm(spec.algorithm, pop_size=spec.pop_size, **spec.algorithm_options)
    options = {"implementation": "auto", **spec.algorithm_options}
    return get_algorithm(spec.algorithm, pop_size=spec.pop_size, **options)


def _iso(t):
    return time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(t))


def _base_record(spec: RunSpec) -> dict[str, Any]:
    """The fields of a run's record known before it runs (shared with the lockstep runner)."""
    return {
        "campaign": spec.campaign, "problem": spec.problem, "algorithm": spec.algorithm,
        "seed": int(spec.seed), "budget_hash": spec.budget_hash, "config": spec.config,
        "pop_size": int(spec.pop_size), "n_gen_max": spec.n_gen, "n_evals_max": spec.n_evals,
        "worker": f"{socket.gethostname()}:{os.getpid()}", "versions": package_versions(),
    }


def _result_fields(problem: Any, res: Any, callback: BestSoFar) -> dict[str, Any]:
    """The fields of a finished run's record: its best design by the feasibility rules, its
    errors, evaluations and history (shared with the lockstep runner)."""
    best = callback.best
    if best is None:  # pragma: no cover - every generation records a best
        raise RuntimeError("the algorithm finished without evaluating a design")
    f, cv, x, errors = best.f, best.cv, best.x, best.errors
    names = list(getattr(problem, "error_names", ()))
    return {
        "status": "done", "best_f": f, "best_cv": max(cv, 0.0), "feasible": int(cv <= 0),
        "best_x": dict(zip(problem.variables, x.tolist())) if getattr(problem, "variables", None) else x.tolist(),
        "best_errors": None if errors is None else dict(zip(names, errors.tolist())),
        "n_evals": int(res.algorithm.evaluator.n_eval),
        "n_gen": callback.n_gen[-1] if callback.n_gen else 0,
        "history": callback.history(),
    }


def _watch_parent(parent_pid, interval):
    """In a worker: exit at once when the parent process is gone (killed, even by SIGKILL).

    A spawned worker blocked on its task pipe would otherwise live forever once its parent is
    killed. The parent's death shows as a change of ``os.getppid()`` (the orphan is adopted by
    init or a subreaper): portable to every POSIX system, unlike Linux's PR_SET_PDEATHSIG, whose
    signal fires when the *thread* that spawned the worker exits, not the process.
    """
    import threading

    def watch():
        while True:
            if os.getppid() != parent_pid:
                os._exit(3)
            time.sleep(interval)

    threading.Thread(target=watch, name="flexmech-parent-watchdog", daemon=True).start()


#: seconds between a worker's checks that its parent is alive
WATCHDOG_INTERVAL_S = 0.5


def stop_pool(pool: Any) -> None:
    """Stop a ``ProcessPoolExecutor`` at once: cancel what has not started, terminate the workers
    and reap them (an interrupted campaign loses only the runs in flight, which resume reruns)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        if proc.is_alive():
            proc.terminate()
    for proc in processes:
        proc.join(timeout=5)


def run_one(spec: RunSpec | dict[str, Any]) -> dict[str, Any]:
    """Run one campaign cell and return its record (never raises).

    Parameters
    ----------
    spec : RunSpec or dict
        The run (``RunSpec.to_dict()`` when shipped to another process).
    """
    if isinstance(spec, dict):
        spec = RunSpec(**spec)
    from ..algorithms import minimize_tracked
    from ..problems import get_problem

    record = _base_record(spec)
    t_start = time.time()
    record["started_at"] = _iso(t_start)
    try:
        t0 = time.perf_counter()
        problem = get_problem(spec.problem, **spec.problem_options)
        if problem.n_obj != 1:
            raise ValueError(f"{spec.problem} has {problem.n_obj} objectives; campaigns need single-objective problems")
        algorithm = _algorithm(spec)
        record["setup_s"] = time.perf_counter() - t0
        w0, c0 = time.perf_counter(), time.process_time()
        res, callback = minimize_tracked(problem, algorithm, spec.termination, seed=int(spec.seed))
        record["wall_s"] = time.perf_counter() - w0
        record["cpu_s"] = time.process_time() - c0
        record.update(_result_fields(problem, res, callback))
    except Exception:  # noqa: BLE001 -- a run's failure is data, stored with its traceback
        record.update({"status": "failed", "message": traceback.format_exc()})
    record["finished_at"] = _iso(time.time())
    return record
