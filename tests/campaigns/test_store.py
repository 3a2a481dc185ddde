"""The SQLite results store: one row per run, done runs never overwritten, safe concurrent writers."""

import multiprocessing as mp
import sqlite3

import pytest

from flexmech_problems.campaigns import ResultStore


def _record(campaign="c", problem="p", algorithm="GA", seed=1, status="done", best_f=0.5, **kw):
    r = {"campaign": campaign, "problem": problem, "algorithm": algorithm, "seed": seed, "budget_hash": "h" * 16,
         "config": {"pop_size": 10}, "status": status, "best_f": best_f, "best_x": {"l2": 50.0},
         "best_errors": {"velocity": best_f, "displacement": 0.1}, "n_evals": 100, "n_gen": 10,
         "wall_s": 0.1, "cpu_s": 0.1, "history": {"n_gen": [1, 2], "n_evals": [10, 20], "best_f": [None, best_f]}}
    r.update(kw)
    return r


def test_round_trip_is_bit_identical_and_wal(tmp_path):
    x = 0.1 + 0.2  # a float with a long repr
    with ResultStore(tmp_path / "s.db") as st:
        assert st.write(_record(best_f=x))
        (row,) = st.runs("c")
        assert row["best_f"] == x and row["best_errors"]["velocity"] == x and row["history"]["best_f"] == [None, x]
        assert row["best_x"] == {"l2": 50.0} and row["config"] == {"pop_size": 10}
        assert st._con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        assert st.integrity_check() == "ok"


def test_done_run_is_never_overwritten_and_failed_run_is_replaced(tmp_path):
    with ResultStore(tmp_path / "s.db") as st:
        assert st.write(_record(seed=1, status="failed", best_f=None, message="boom"))
        assert st.count("c", status="failed") == 1 and st.done_keys("c") == set()
        assert st.write(_record(seed=1, best_f=0.25))          # the retry replaces the failure
        assert not st.write(_record(seed=1, best_f=0.75))      # a second done write is ignored
        (row,) = st.runs("c", status=None)
        assert row["status"] == "done" and row["best_f"] == 0.25 and row["message"] is None
        assert st.done_keys("c") == {("p", "GA", 1, "h" * 16)}


def test_record_validation(tmp_path):
    with ResultStore(tmp_path / "s.db") as st:
        with pytest.raises(ValueError, match="unknown run fields"):
            st.write(_record(colour="red"))
        with pytest.raises(ValueError, match="needs"):
            st.write(_record(seed=None))


def test_unique_key_is_enforced_by_the_database(tmp_path):
    with ResultStore(tmp_path / "s.db") as st:
        st.write(_record())
        with pytest.raises(sqlite3.IntegrityError):
            st._con.execute("INSERT INTO runs (campaign, problem, algorithm, seed, budget_hash, config, status, "
                            "written_at) VALUES ('c', 'p', 'GA', 1, ?, '{}', 'done', 'now')", ("h" * 16,))


def _writer(path, tag, n, barrier):
    st = ResultStore(path, timeout=60)
    barrier.wait()
    for i in range(n):
        st.write(_record(campaign="both", algorithm=tag, seed=i, best_f=i / 7))
        if i % 10 == 0:  # interleave reads with the other process's writes
            st.count("both")
    st.close()


def test_two_processes_writing_one_store(tmp_path):
    path = tmp_path / "shared.db"
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(2)
    procs = [ctx.Process(target=_writer, args=(str(path), tag, 150, barrier)) for tag in ("GA", "DE")]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
        assert p.exitcode == 0
    with ResultStore(path) as st:
        assert st.integrity_check() == "ok"
        rows = st.runs("both")
        assert len(rows) == 300
        assert {(r["algorithm"], r["seed"]) for r in rows} == {(a, i) for a in ("GA", "DE") for i in range(150)}
        assert all(r["best_f"] == r["seed"] / 7 for r in rows)
