"""Campaigns: problems x algorithms x seeds at given budgets, run into a :class:`ResultStore`.

>>> c = Campaign.preset("quick")
>>> len(c.runs())
42
>>> c.run("quick.db", workers=2)                       # doctest: +SKIP
>>> c.run("quick.db", scheduler="tcp://host:8786")     # doctest: +SKIP (a Dask cluster)
>>> c.report("quick.db", "quick-report")               # doctest: +SKIP

Execution engines (same store semantics for all three; the parent process writes each run in
its own transaction the moment it completes, so a killed campaign loses only the runs in flight):

* serial (``workers=1``): in this process;
* ``workers=N``: a ``concurrent.futures.ProcessPoolExecutor`` of N spawned processes;
* ``scheduler=ADDRESS`` or ``client=``: a Dask ``distributed`` cluster, one task per run.

The TOML schema is documented in ``docs/campaigns.md``.
"""

from __future__ import annotations

import copy
import os
import time
from dataclasses import dataclass
from pathlib import Path

from .presets import DEFAULT_STATISTICS, preset_config
from .._provenance import machine_info
from .runner import RunSpec, package_versions, run_one  # noqa: F401  (package_versions: re-exported)
from .runner import WATCHDOG_INTERVAL_S, _watch_parent, stop_pool
from .store import ResultStore, _opened

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any

    # a result store, or the path of its SQLite file
    StoreLike = ResultStore | str | os.PathLike[str]

__all__ = ["Campaign", "CampaignConfigError", "CampaignExistsError", "CampaignResult", "machine_info"]

_TERMINATION_KEYS = ("n_gen", "n_evals")
_BUDGET_KEYS = ("pop_size",) + _TERMINATION_KEYS
_TOP_KEYS = ("campaign", "budget", "problem_options", "algorithm_options", "statistics")
_CAMPAIGN_KEYS = ("name", "description", "problems", "algorithms", "seeds", "seed_start", "store", "report")
_STAT_KEYS = ("success_threshold", "thresholds", "alpha", "representative", "qualitative")
_QUAL_KEYS = ("excellent", "moderated")
_REPRESENTATIVES = ("median", "mean", "best")


class CampaignConfigError(ValueError):
    """A campaign configuration (TOML or dict) that cannot be run; the message says why."""


class CampaignExistsError(RuntimeError):
    """The store already holds finished runs of this campaign and ``resume`` was not asked."""


def _canonical_algorithm(name, where):
    from ..algorithms import ALGORITHM_NAMES, canonical_algorithm

    try:
        key = canonical_algorithm(str(name))  # the package's one canonicaliser
    except ValueError:
        key = str(name).strip().upper()
    from ..suite import SUITE_ALGORITHMS

    # the paper's seven and the benchmark suite's (pymoo CMA-ES, Optuna's TPE and CMA-ES)
    single = [n for n in ALGORITHM_NAMES if n not in ("NSGA2", "NSGA3", "MOEAD")] + list(SUITE_ALGORITHMS)
    if key not in single:
        raise CampaignConfigError(f"{where}: unknown or multi-objective algorithm {name!r}; "
                                  f"campaigns take {', '.join(single)}")
    return key


def _positive_int(v, where):
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise CampaignConfigError(f"{where} must be a positive integer; got {v!r}")
    return int(v)


def _positive_float(v, where):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
        raise CampaignConfigError(f"{where} must be a positive number; got {v!r}")
    return float(v)


def _check_keys(table, allowed, where):
    if not isinstance(table, dict):
        raise CampaignConfigError(f"{where} must be a table; got {table!r}")
    for k in table:
        if k not in allowed:
            raise CampaignConfigError(f"{where}: unknown key {k!r}; allowed: {', '.join(allowed)}")


def _budget(table, where, base=None):
    _check_keys(table, _BUDGET_KEYS, where)
    out = dict(base or {})
    if any(k in table for k in _TERMINATION_KEYS):
        for k in _TERMINATION_KEYS:
            out.pop(k, None)
    for k, v in table.items():
        out[k] = _positive_int(v, f"{where}.{k}")
    if "pop_size" not in out:
        raise CampaignConfigError(f"{where}: pop_size is required")
    if sum(k in out for k in _TERMINATION_KEYS) != 1:
        raise CampaignConfigError(f"{where}: give exactly one of n_gen and n_evals")
    return out


@dataclass
class CampaignResult:
    """What :meth:`Campaign.run` did."""

    store: str
    n_runs: int          # runs in the campaign
    n_skipped: int       # already done in the store (resume)
    n_done: int          # done by this call
    n_failed: int        # failed in this call (stored with their traceback; resume retries them)
    n_duplicates: int    # done by another process first (not overwritten)
    wall_s: float

    @property
    def ok(self) -> bool:
        """Whether no run failed."""
        return self.n_failed == 0


class Campaign:
    """A campaign: every problem x algorithm x seed, each run at its algorithm's budget.

    Build one with :meth:`preset`, :meth:`from_toml` or :meth:`from_dict` (the TOML schema as a
    dict; ``docs/campaigns.md``). ``store``/``report`` are the default store file and report
    folder (``None``: ``<name>.db`` in the working directory, no report).
    """

    def __init__(self, config: dict[str, Any], *, base_dir: str | os.PathLike[str] | None = None) -> None:
        self.base_dir = Path(base_dir) if base_dir is not None else None
        self._config = self._validate(copy.deepcopy(config))

    # -- construction ---------------------------------------------------------------------------
    @classmethod
    def preset(cls, name: str) -> "Campaign":
        """A built-in campaign: ``"paper"`` (4 syntheses x 7 algorithms x 100 seeds, pop 50,
        12,500 evaluations) or ``"quick"`` (2 x 7 x 3, pop 10, 100 evaluations)."""
        try:
            return cls(preset_config(name))
        except ValueError as exc:
            raise CampaignConfigError(str(exc)) from None

    @classmethod
    def from_dict(cls, config: dict[str, Any], *, base_dir: str | os.PathLike[str] | None = None) -> "Campaign":
        """The campaign of a configuration dict (same checks as :meth:`from_toml`)."""
        return cls(config, base_dir=base_dir)

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> "Campaign":
        """Read a campaign TOML file; relative ``store``/``report`` paths are taken relative to
        the file's folder."""
        path = Path(path)
        try:
            import tomllib
        except ModuleNotFoundError:  # Python 3.10
            import tomli as tomllib  # type: ignore[import-not-found, no-redef]
        try:
            text = path.read_text()
        except OSError as exc:
            raise CampaignConfigError(f"{path}: cannot read the file ({exc.strerror})") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise CampaignConfigError(f"{path}: not valid TOML: {exc}") from None
        try:
            return cls(data, base_dir=path.resolve().parent)
        except CampaignConfigError as exc:
            raise CampaignConfigError(f"{path}: {exc}") from None

    @classmethod
    def load(cls, source: str | os.PathLike[str]) -> "Campaign":
        """A TOML file path, or the name of a preset when no such file exists."""
        p = Path(str(source))
        if p.is_file():
            return cls.from_toml(p)
        from .presets import PRESETS

        if str(source) in PRESETS:
            return cls.preset(str(source))
        raise CampaignConfigError(f"{source}: no such file (and not a preset: paper, quick)")

    # -- validation -----------------------------------------------------------------------------
    def _validate(self, cfg):
        from ..problems import list_problems

        _check_keys(cfg, _TOP_KEYS, "configuration")
        camp = cfg.get("campaign")
        if camp is None:
            raise CampaignConfigError("a [campaign] table is required")
        _check_keys(camp, _CAMPAIGN_KEYS, "[campaign]")
        for k in ("name", "problems", "algorithms", "seeds"):
            if k not in camp:
                raise CampaignConfigError(f"[campaign]: {k} is required")
        name = camp["name"]
        if not isinstance(name, str) or not name.strip():
            raise CampaignConfigError(f"[campaign] name must be a non-empty string; got {name!r}")
        camp["description"] = str(camp.get("description", ""))

        problems = camp["problems"]
        if isinstance(problems, str):
            problems = [problems]
        if not isinstance(problems, list) or not problems:
            raise CampaignConfigError("[campaign] problems must be a non-empty list of problem names")
        known = [p for p in list_problems() if not p.endswith("-multi")]
        from ..suite import list_instances

        # the benchmark suite's single-objective instances (docs/suite.md)
        known += [n for n in list_instances() if n not in list_instances("multi-objective")]
        for p in problems:
            if p not in known:
                raise CampaignConfigError(f"[campaign] problems: unknown or multi-objective problem {p!r}; "
                                          f"choose among {', '.join(known)}")
        if len(set(problems)) != len(problems):
            raise CampaignConfigError("[campaign] problems: a problem is listed twice")
        camp["problems"] = list(problems)

        algs = camp["algorithms"]
        if isinstance(algs, str):
            algs = [algs]
        if not isinstance(algs, list) or not algs:
            raise CampaignConfigError("[campaign] algorithms must be a non-empty list")
        algs = [_canonical_algorithm(a, "[campaign] algorithms") for a in algs]
        if len(set(algs)) != len(algs):
            raise CampaignConfigError("[campaign] algorithms: an algorithm is listed twice")
        camp["algorithms"] = algs

        seeds = camp["seeds"]
        start = camp.get("seed_start", 1)
        if isinstance(seeds, list):
            if "seed_start" in camp:
                raise CampaignConfigError("[campaign]: seed_start goes with seeds = COUNT, not with a list of seeds")
            if not seeds or any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds):
                raise CampaignConfigError(f"[campaign] seeds must be a count or a list of integers >= 0; got {seeds!r}")
            if len(set(seeds)) != len(seeds):
                raise CampaignConfigError("[campaign] seeds: a seed is listed twice")
            seed_list = [int(s) for s in seeds]
        else:
            n = _positive_int(seeds, "[campaign] seeds")
            if isinstance(start, bool) or not isinstance(start, int) or start < 0:
                raise CampaignConfigError(f"[campaign] seed_start must be an integer >= 0; got {start!r}")
            seed_list = list(range(start, start + n))
        camp.pop("seed_start", None)
        camp["seeds"] = seed_list
        for k in ("store", "report"):
            if k in camp and not isinstance(camp[k], str):
                raise CampaignConfigError(f"[campaign] {k} must be a path string; got {camp[k]!r}")

        budget = cfg.get("budget")
        if budget is None:
            raise CampaignConfigError("a [budget] table is required (pop_size and n_gen or n_evals)")
        if not isinstance(budget, dict):
            raise CampaignConfigError("[budget] must be a table")
        default = _budget({k: v for k, v in budget.items() if k in _BUDGET_KEYS}, "[budget]")
        per_alg = {}
        for k, v in budget.items():
            if k in _BUDGET_KEYS:
                continue
            if not isinstance(v, dict):
                raise CampaignConfigError(f"[budget]: unknown key {k!r}; allowed: {', '.join(_BUDGET_KEYS)} "
                                          f"or a table [budget.ALGORITHM]")
            a = _canonical_algorithm(k, f"[budget.{k}]")
            per_alg[a] = _budget(v, f"[budget.{k}]", base=default)
        cfg["budget"] = dict(default, **{a: b for a, b in per_alg.items()})

        popts = cfg.get("problem_options", {})
        _check_keys(popts, problems, "[problem_options]")
        for p, o in popts.items():
            if not isinstance(o, dict):
                raise CampaignConfigError(f"[problem_options.{p}] must be a table of get_problem keyword arguments")
        cfg["problem_options"] = {p: dict(o) for p, o in popts.items()}
        aopts = cfg.get("algorithm_options", {})
        if not isinstance(aopts, dict):
            raise CampaignConfigError("[algorithm_options] must be a table of tables")
        canon = {}
        for a, o in aopts.items():
            ca = _canonical_algorithm(a, f"[algorithm_options.{a}]")
            if not isinstance(o, dict):
                raise CampaignConfigError(f"[algorithm_options.{a}] must be a table of get_algorithm keyword arguments")
            if "pop_size" in o:
                raise CampaignConfigError(f"[algorithm_options.{a}]: pop_size belongs in [budget]")
            canon[ca] = dict(o)
        cfg["algorithm_options"] = canon

        stats = copy.deepcopy(DEFAULT_STATISTICS)
        given = cfg.get("statistics", {})
        _check_keys(given, _STAT_KEYS, "[statistics]")
        for k, v in given.items():
            if k == "qualitative":
                _check_keys(v, _QUAL_KEYS, "[statistics.qualitative]")
                stats["qualitative"].update({q: _positive_float(x, f"[statistics.qualitative] {q}") for q, x in v.items()})
            elif k == "thresholds":
                if not isinstance(v, list) or not v:
                    raise CampaignConfigError("[statistics] thresholds must be a non-empty list of numbers")
                stats[k] = sorted((_positive_float(x, "[statistics] thresholds") for x in v), reverse=True)
            elif k == "success_threshold":
                if isinstance(v, dict):
                    _check_keys(v, problems, "[statistics.success_threshold]")
                    stats[k] = {p: _positive_float(x, f"[statistics.success_threshold] {p}") for p, x in v.items()}
                else:
                    stats[k] = _positive_float(v, "[statistics] success_threshold")
            elif k == "alpha":
                a = _positive_float(v, "[statistics] alpha")
                if a >= 1:
                    raise CampaignConfigError(f"[statistics] alpha must be in (0, 1); got {v!r}")
                stats[k] = a
            elif k == "representative":
                if v not in _REPRESENTATIVES:
                    raise CampaignConfigError(f"[statistics] representative must be one of {_REPRESENTATIVES}; got {v!r}")
                stats[k] = v
        q = stats["qualitative"]
        if not q["excellent"] < q["moderated"]:
            raise CampaignConfigError("[statistics.qualitative]: excellent must be below moderated")
        cfg["statistics"] = stats
        # fail now, not in a worker, on options the problems or algorithms reject
        self._check_options(cfg)
        return cfg

    @staticmethod
    def _check_options(cfg):
        from ..algorithms import get_algorithm
        from ..problems import get_problem

        for p, o in cfg["problem_options"].items():
            try:
                problem = get_problem(p, **o)
            except (TypeError, ValueError) as exc:
                raise CampaignConfigError(f"[problem_options.{p}]: {exc}") from None
            if problem.n_obj != 1:
                raise CampaignConfigError(f"[problem_options.{p}]: the options make {problem.n_obj} objectives")
        for a, o in cfg["algorithm_options"].items():
            from ..suite import SUITE_ALGORITHMS, suite_algorithm

            try:
                if a in SUITE_ALGORITHMS:
                    suite_algorithm(a, pop_size=10, **o)
                else:
                    get_algorithm(a, pop_size=10, **o)
            except (TypeError, ValueError) as exc:
                raise CampaignConfigError(f"[algorithm_options.{a}]: {exc}") from None

    # -- accessors ------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The campaign's name (its key in the store)."""
        return self._config["campaign"]["name"]

    @property
    def problems(self) -> list[str]:
        """Problem names, in configuration order."""
        return list(self._config["campaign"]["problems"])

    @property
    def algorithms(self) -> list[str]:
        """Algorithm names, in configuration order."""
        return list(self._config["campaign"]["algorithms"])

    @property
    def seeds(self) -> list[int]:
        """The seeds every (problem, algorithm) cell is run with."""
        return list(self._config["campaign"]["seeds"])

    @property
    def statistics_options(self) -> dict[str, Any]:
        """A copy of the ``[statistics]`` options."""
        return copy.deepcopy(self._config["statistics"])

    def budget(self, algorithm: str) -> dict[str, Any]:
        """``{"pop_size": ..., "n_gen" or "n_evals": ...}`` of ``algorithm``."""
        b = self._config["budget"]
        a = _canonical_algorithm(algorithm, "budget")
        return dict(b[a]) if a in b else {k: v for k, v in b.items() if k in _BUDGET_KEYS}

    def _path(self, key, default):
        v = self._config["campaign"].get(key)
        if v is None:
            return default
        p = Path(v).expanduser()
        if not p.is_absolute() and self.base_dir is not None:
            p = self.base_dir / p
        return p

    @property
    def store_path(self) -> Path:
        """The SQLite result store's path (default ``NAME.db``)."""
        return self._path("store", Path(f"{self.name}.db"))

    @property
    def report_dir(self) -> Path | None:
        """The configured report directory, or ``None``."""
        return self._path("report", None)

    def to_dict(self) -> dict[str, Any]:
        """The validated configuration (seeds expanded, budgets resolved, statistics filled)."""
        return copy.deepcopy(self._config)

    def runs(self) -> list[RunSpec]:
        """Every run, seed-major (a partial campaign has every cell at its first seeds)."""
        out = []
        for seed in self.seeds:
            for p in self.problems:
                for a in self.algorithms:
                    b = self.budget(a)
                    out.append(RunSpec(campaign=self.name, problem=p, algorithm=a, seed=int(seed),
                                       pop_size=b["pop_size"], n_gen=b.get("n_gen"), n_evals=b.get("n_evals"),
                                       problem_options=dict(self._config["problem_options"].get(p, {})),
                                       algorithm_options=dict(self._config["algorithm_options"].get(a, {}))))
        return out

    def run_keys(self) -> set[tuple[Any, ...]]:
        """The :attr:`RunSpec.key` of every run of the configuration."""
        return {s.key for s in self.runs()}

    def __repr__(self):
        return (f"Campaign({self.name!r}: {len(self.problems)} problems x {len(self.algorithms)} algorithms x "
                f"{len(self.seeds)} seeds)")

    # -- execution ------------------------------------------------------------------------------
    def pending(self, store: StoreLike) -> list[RunSpec]:
        """Runs not yet done in ``store`` (a ResultStore or a path)."""
        with _opened(store) as st:
            done = st.done_keys(self.name)
        return [s for s in self.runs() if s.key not in done]

    def run(self, store: StoreLike | None = None, *, workers: int = 1, scheduler: str | None = None,
            client: Any = None, resume: bool = False, progress: Callable[[dict[str, Any]], None] | None = None,
            command: str | None = None, lockstep: int = 1) -> CampaignResult:
        """Run every pending run and write each into ``store`` as it finishes.

        Parameters
        ----------
        store : str, Path or ResultStore, optional
            Default :attr:`store_path`.
        workers : int, default 1
            Local worker processes (1: in this process). Ignored with ``scheduler``/``client``.
        scheduler : str, optional
            Address of a Dask ``distributed`` scheduler (e.g. ``"tcp://10.0.0.1:8786"``).
        client : distributed.Client, optional
            An existing Dask client (instead of ``scheduler``).
        resume : bool, default False
            Skip the runs already done in the store. Without it a store that already holds done
            runs of this campaign raises :class:`CampaignExistsError`.
        progress : callable, optional
            Called with a dict per finished run (``i``, ``n``, the record).
        command : str, optional
            The command line, recorded in the store's ``sessions`` table.
        lockstep : int, default 1
            Above 1, run up to this many seeds of each (problem, algorithm) cell together, their
            populations evaluated in one call per generation (:mod:`.lockstep`; the same records
            as separate runs, timings shared). Local workers only.
        """
        workers = int(workers)
        if workers < 1:
            raise ValueError(f"workers must be >= 1; got {workers}")
        t0 = time.perf_counter()
        with _opened(self.store_path if store is None else store) as st:
            done = st.done_keys(self.name)
            mine = self.run_keys()
            already = mine & done
            if already and not resume:
                raise CampaignExistsError(
                    f"{st.path} already holds {len(already)} finished runs of campaign {self.name!r}; "
                    f"resume it (--resume) or use another store (--store)")
            st.register_campaign(self.name, self.to_dict())
            pending = [s for s in self.runs() if s.key not in done]
            if scheduler is not None:
                executor = f"dask:{scheduler}"
            elif client is not None:
                executor = f"dask:{client.scheduler.address}"
            else:
                executor = "serial" if workers == 1 else f"processes:{workers}"
            session = st.start_session(self.name, command=command, machine=machine_info(), executor=executor,
                                       n_planned=len(pending))
            counts = {"done": 0, "failed": 0, "dup": 0}

            def sink(i, record):
                inserted = st.write(record)
                if record["status"] == "done":
                    counts["done" if inserted else "dup"] += 1
                else:
                    counts["failed"] += 1
                if progress is not None:
                    progress({"i": i, "n": len(pending), "record": record})

            if not pending:
                pass
            elif client is not None or scheduler is not None:
                _run_dask(pending, sink, client=client, scheduler=scheduler)
            elif lockstep > 1:
                from .lockstep import run_cells

                run_cells(pending, sink, workers, int(lockstep))
            elif workers == 1:
                for i, spec in enumerate(pending, 1):
                    sink(i, run_one(spec))
            else:
                _run_processes(pending, sink, workers)
            st.finish_session(session, counts["done"] + counts["failed"])
            return CampaignResult(store=str(st.path), n_runs=len(mine), n_skipped=len(already),
                                  n_done=counts["done"], n_failed=counts["failed"], n_duplicates=counts["dup"],
                                  wall_s=time.perf_counter() - t0)

    # -- analysis -------------------------------------------------------------------------------
    def records(self, store: StoreLike) -> list[dict[str, Any]]:
        """The done runs of this campaign's current configuration in ``store``."""
        with _opened(store) as st:
            rows = st.runs(self.name)
        keys = self.run_keys()
        return [r for r in rows if (r["problem"], r["algorithm"], r["seed"], r["budget_hash"]) in keys]

    def statistics(self, store: StoreLike) -> dict[str, Any]:
        """Statistics per (problem, algorithm) and the tests between algorithms; see
        :func:`flexmech_problems.campaigns.stats.campaign_statistics`."""
        from .stats import campaign_statistics

        return campaign_statistics(self.records(store), self.statistics_options,
                                   problems=self.problems, algorithms=self.algorithms)

    def report(self, store: StoreLike, out_dir: str | os.PathLike[str] | None = None, *,
               command: str | None = None, figures: bool = True) -> Path:
        """Write ``report.md`` (and ``figures/``) for this campaign from ``store``; returns its path."""
        from .report import write_report

        out = out_dir if out_dir is not None else self.report_dir
        if out is None:
            raise ValueError("give out_dir (the campaign sets no report folder)")
        return write_report(self, store, out, command=command, figures=figures)




def _run_processes(pending, sink, workers):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # spawn: no fork of a parent that may hold threads (Dask, numba) or an open database
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                               initializer=_watch_parent, initargs=(os.getpid(), WATCHDOG_INTERVAL_S))
    try:
        futures = {pool.submit(run_one, s.to_dict()): s for s in pending}
        for i, fut in enumerate(as_completed(futures), 1):
            sink(i, _result_or_failure(fut, futures[fut]))
    except BaseException:
        # an interrupt (Ctrl-C, SIGTERM) or a store error: do not wait for the runs in flight
        # (they are not lost: resume reruns them); stop the workers and leave
        stop_pool(pool)
        raise
    else:
        pool.shutdown(wait=True)


def _run_dask(pending, sink, *, client=None, scheduler=None):
    try:
        from distributed import Client, as_completed
    except ModuleNotFoundError:  # pragma: no cover - exercised only without the extra
        raise ModuleNotFoundError("running on a Dask cluster needs dask and distributed: "
                                  "pip install dask distributed") from None
    own = client is None
    if own:
        client = Client(scheduler)
    try:
        futures = {}
        for s in pending:
            key = f"flexmech-run-{s.campaign}-{s.problem}-{s.algorithm}-{s.seed}-{s.budget_hash}"
            futures[client.submit(run_one, s.to_dict(), key=key, pure=False)] = s
        for i, fut in enumerate(as_completed(list(futures)), 1):
            sink(i, _result_or_failure(fut, futures[fut]))
            fut.release()
    finally:
        if own:
            client.close()


def _result_or_failure(fut, spec):
    """The record a future returns, or a ``failed`` record if the worker itself died."""
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001 -- a lost worker is recorded, resume retries it
        import traceback

        from .runner import _iso

        return {"campaign": spec.campaign, "problem": spec.problem, "algorithm": spec.algorithm,
                "seed": int(spec.seed), "budget_hash": spec.budget_hash, "config": spec.config,
                "pop_size": spec.pop_size, "n_gen_max": spec.n_gen, "n_evals_max": spec.n_evals,
                "status": "failed", "message": "".join(traceback.format_exception(exc)),
                "finished_at": _iso(time.time())}
