"""Kill, resume, local worker processes and concurrent campaigns: the same runs, bit for bit."""

import os
import subprocess
import sys
import time

from flexmech_problems.campaigns import Campaign, ResultStore, campaign_main

from .conftest import best_by_key, summary_table, write_tiny_toml

CLI = [sys.executable, "-m", "flexmech_problems.campaigns"]


def _done(path):
    if not os.path.exists(path):
        return 0
    try:
        with ResultStore(path, timeout=5) as st:
            return st.count("tiny")
    except Exception:  # noqa: BLE001 -- the file may be half-created at the first poll
        return 0


def test_sigkill_then_resume_loses_nothing_and_equals_an_uninterrupted_run(tmp_path, reference):
    ref_campaign, ref_db = reference
    cfg = write_tiny_toml(tmp_path / "tiny.toml")
    db = tmp_path / "killed.db"
    proc = subprocess.Popen(CLI + [str(cfg), "--store", str(db), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while _done(db) < 4 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    proc.kill()  # SIGKILL, whatever it is doing (possibly inside a write transaction)
    proc.wait(10)
    proc.stderr.close()
    stored = _done(db)
    assert 4 <= stored < 24, f"kill came at {stored} runs of 24: the test needs a campaign killed midway"
    before = best_by_key(db, "tiny")

    assert campaign_main([str(cfg), "--store", str(db), "--resume", "--quiet"]) == 0
    with ResultStore(db) as st:
        assert st.integrity_check() == "ok"
        rows = st.runs("tiny", status=None)
        keys = [(r["problem"], r["algorithm"], r["seed"], r["budget_hash"]) for r in rows]
        assert len(keys) == len(set(keys)) == 24 and all(r["status"] == "done" for r in rows)
        sessions = st.sessions("tiny")
    assert len(sessions) == 2 and sessions[0]["finished_at"] is None          # the killed one
    assert sessions[1]["n_planned"] == 24 - stored and sessions[1]["n_written"] == 24 - stored
    after = best_by_key(db, "tiny")
    assert all(after[k] == v for k, v in before.items())                     # finished runs kept as they were
    assert after == best_by_key(ref_db, "tiny")                               # bit-identical to uninterrupted
    assert summary_table(Campaign.from_toml(cfg), db) == summary_table(ref_campaign, ref_db)


def test_resume_is_required_to_reuse_a_store_and_skips_done_runs(tmp_path, reference):
    _, ref_db = reference
    cfg = write_tiny_toml(tmp_path / "tiny.toml")
    db = tmp_path / "again.db"
    c = Campaign.from_toml(cfg)
    first = c.run(db, resume=False)
    assert first.n_done == 24
    assert campaign_main([str(cfg), "--store", str(db), "--quiet"]) == 2     # refuses without --resume
    res = c.run(db, resume=True)
    assert res.n_skipped == 24 and res.n_done == 0
    assert best_by_key(db, "tiny") == best_by_key(ref_db, "tiny")


def test_two_local_workers_equal_the_serial_run(tmp_path, reference):
    ref_campaign, ref_db = reference
    db = tmp_path / "workers.db"
    res = ref_campaign.run(db, workers=2)
    assert res.n_done == 24 and res.ok
    with ResultStore(db) as st:
        pids = {int(r["worker"].rsplit(":", 1)[1]) for r in st.runs("tiny")}
        assert st.sessions("tiny")[0]["executor"] == "processes:2"
    assert os.getpid() not in pids and 1 <= len(pids) <= 2                     # the worker processes ran them
    assert best_by_key(db, "tiny") == best_by_key(ref_db, "tiny")


def test_two_campaign_processes_sharing_one_store(tmp_path, reference):
    _, ref_db = reference
    db = tmp_path / "shared.db"
    procs = [subprocess.Popen(CLI + [str(write_tiny_toml(tmp_path / f"{n}.toml", name=n, seeds=2)),
                                     "--store", str(db), "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for n in ("tiny", "twin")]
    for p in procs:
        _, err = p.communicate(timeout=120)
        assert p.returncode == 0, err.decode()
    ref = {k: v for k, v in best_by_key(ref_db, "tiny").items() if k[2] <= 2}
    assert best_by_key(db, "tiny") == ref and best_by_key(db, "twin") == ref
    with ResultStore(db) as st:
        assert st.integrity_check() == "ok" and st.count() == 24 and sorted(st.campaigns()) == ["tiny", "twin"]


def test_a_failed_run_is_stored_with_its_traceback_and_resume_retries_it(tmp_path, reference, monkeypatch):
    import pymoo.optimize
    from pymoo.algorithms.soo.nonconvex.pso import PSO

    _, ref_db = reference
    cfg = write_tiny_toml(tmp_path / "tiny.toml", seeds=2)
    db = tmp_path / "failing.db"
    original = pymoo.optimize.minimize

    def flaky(problem, algorithm, termination, seed=None, **kw):
        if seed == 2 and isinstance(algorithm, PSO):  # pymoo's PSO or its array version (campaigns')
            raise RuntimeError("simulated crash")
        return original(problem, algorithm, termination, seed=seed, **kw)

    monkeypatch.setattr(pymoo.optimize, "minimize", flaky)
    assert campaign_main([str(cfg), "--store", str(db), "--quiet"]) == 1       # some runs failed
    with ResultStore(db) as st:
        failed = st.runs("tiny", status="failed")
        assert len(failed) == 2 and all("simulated crash" in r["message"] for r in failed)
        assert st.count("tiny") == 10
    monkeypatch.setattr(pymoo.optimize, "minimize", original)
    assert campaign_main([str(cfg), "--store", str(db), "--resume", "--quiet"]) == 0
    ref = {k: v for k, v in best_by_key(ref_db, "tiny").items() if k[2] <= 2}
    assert best_by_key(db, "tiny") == ref
    with ResultStore(db) as st:
        assert st.count("tiny", status="failed") == 0 and st.count("tiny", status=None) == 12
