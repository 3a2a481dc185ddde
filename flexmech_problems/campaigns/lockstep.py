"""Lockstep execution of a campaign: the seeds of one (problem, algorithm) cell run together.

:func:`run_cell` runs several :class:`~flexmech_problems.campaigns.runner.RunSpec` of the same
cell (same problem, options, algorithm and budget; different seeds) through
:func:`~flexmech_problems.algorithms.run_lockstep`: one problem evaluation per generation for
all of them, so the fixed cost of an evaluation call is shared. Each record equals the one
:func:`~flexmech_problems.campaigns.runner.run_one` writes for that seed (same best design,
history and evaluations: the runs are bit-identical), except the timings: ``wall_s`` and
``cpu_s`` are the cell's total divided by its runs, and ``setup_s`` the cell's set-up.
"""

from __future__ import annotations

import os
import time
import traceback

from .runner import (
    WATCHDOG_INTERVAL_S,
    BestSoFar,
    RunSpec,
    _algorithm,
    _base_record,
    _iso,
    _result_fields,
    _watch_parent,
    run_one,
    stop_pool,
)

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from typing import Any

__all__ = ["cells", "run_cell"]


def cells(pending: Sequence[RunSpec], size: int) -> list[list[RunSpec]]:
    """Group runs by cell (everything but the seed), in order, into groups of at most ``size``."""
    groups: dict = {}
    for spec in pending:
        d = spec.to_dict()
        d.pop("seed")
        groups.setdefault(repr(sorted(d.items(), key=lambda kv: kv[0])), []).append(spec)
    out: list[list[RunSpec]] = []
    for members in groups.values():
        out.extend(members[i : i + size] for i in range(0, len(members), max(int(size), 1)))
    return out


def run_cell(specs: Sequence[RunSpec | dict[str, Any]]) -> list[dict[str, Any]]:
    """Run the seeds of one cell in lockstep and return one record per spec (never raises).

    A cell that fails as a whole (e.g. a problem that cannot be built) falls back to
    :func:`run_one` for each of its runs, which records each failure with its traceback.
    """
    specs_: list[RunSpec] = [RunSpec(**s) if isinstance(s, dict) else s for s in specs]
    from ..algorithms import run_lockstep
    from ..problems import get_problem

    first = specs_[0]
    t_start = time.time()
    try:
        t0 = time.perf_counter()
        problem = get_problem(first.problem, **first.problem_options)
        if problem.n_obj != 1:
            raise ValueError(f"{first.problem} has {problem.n_obj} objectives; campaigns need single-objective problems")
        algorithms = [_algorithm(s) for s in specs_]
        callbacks = [BestSoFar() for _ in specs_]
        setup_s = time.perf_counter() - t0
        w0, c0 = time.perf_counter(), time.process_time()
        results = run_lockstep(problem, algorithms, first.termination, [int(s.seed) for s in specs_],
                               callbacks=callbacks, verbose=False, save_history=False)
        wall = (time.perf_counter() - w0) / len(specs_)
        cpu = (time.process_time() - c0) / len(specs_)
    except Exception:  # noqa: BLE001 -- retried run by run, so that each failure is recorded
        return [run_one(s) for s in specs_]
    records = []
    for spec, res, callback in zip(specs_, results, callbacks):
        record = _base_record(spec)
        record.update({"started_at": _iso(t_start), "setup_s": setup_s, "wall_s": wall, "cpu_s": cpu})
        try:
            record.update(_result_fields(problem, res, callback))
        except Exception:  # noqa: BLE001
            record.update({"status": "failed", "message": traceback.format_exc()})
        record["finished_at"] = _iso(time.time())
        records.append(record)
    return records


def run_cells(pending: Sequence[RunSpec], sink: Any, workers: int, size: int) -> None:
    """Run ``pending`` cell by cell in lockstep (groups of at most ``size`` seeds), in this process
    (``workers == 1``) or in ``workers`` spawned processes, calling ``sink(i, record)`` per run."""
    groups = cells(pending, size)
    i = 0
    if workers == 1:
        for group in groups:
            for record in run_cell(group):
                i += 1
                sink(i, record)
        return
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                               initializer=_watch_parent, initargs=(os.getpid(), WATCHDOG_INTERVAL_S))
    try:
        futures = {pool.submit(run_cell, [s.to_dict() for s in g]): g for g in groups}
        for fut in as_completed(futures):
            try:
                records = fut.result()
            except Exception:  # noqa: BLE001 -- a lost worker: its runs are retried one by one here
                records = [run_one(s) for s in futures[fut]]
            for record in records:
                i += 1
                sink(i, record)
    except BaseException:
        # interrupted: finished runs are stored, the others rerun with resume
        stop_pool(pool)
        raise
    else:
        pool.shutdown(wait=True)
