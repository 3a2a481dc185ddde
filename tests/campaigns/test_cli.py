"""``campaign_main`` (the ``flexmech campaign`` subcommand) and ``python -m flexmech_problems.campaigns``."""

import subprocess
import sys

from flexmech_problems.campaigns import ResultStore, campaign_main

from .conftest import best_by_key, write_tiny_toml


def test_campaign_main_runs_and_reports(tmp_path, reference, capsys):
    _, ref_db = reference
    cfg = write_tiny_toml(tmp_path / "tiny.toml", seeds=1)
    db = tmp_path / "cli.db"
    assert campaign_main([str(cfg), "--store", str(db), "--report", str(tmp_path / "rep"), "--no-figures"]) == 0
    out, err = capsys.readouterr()
    assert "tiny: 6 runs done, 0 failed" in out and "report:" in out
    assert "[6/6]" in err                                                      # a line per finished run
    assert (tmp_path / "rep" / "report.md").exists()
    assert best_by_key(db, "tiny") == {k: v for k, v in best_by_key(ref_db, "tiny").items() if k[2] == 1}
    with ResultStore(db) as st:
        (s,) = st.sessions("tiny")
    assert s["command"] == f"flexmech campaign {cfg} --store {db} --report {tmp_path / 'rep'} --no-figures"
    assert s["machine"]["cpu_count"] >= 1 and s["machine"]["versions"]["pymoo"]
    # report only, from the store
    assert campaign_main([str(cfg), "--store", str(db), "--report-only", "--report", str(tmp_path / "r2"),
                          "--no-figures"]) == 0
    assert "6 of 6 runs done" in (tmp_path / "r2" / "report.md").read_text()


def test_dry_run_presets_and_errors(tmp_path, capsys):
    assert campaign_main(["paper", "--store", str(tmp_path / "none.db"), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "2800 runs, 2800 not done" in out and "{'pop_size': 50, 'n_evals': 12500}" in out
    bad = tmp_path / "bad.toml"
    bad.write_text('[campaign]\nname = "x"\nproblems = ["nope"]\nalgorithms = ["GA"]\nseeds = 1\n[budget]\npop_size = 5\nn_gen = 2\n')
    assert campaign_main([str(bad)]) == 2
    assert "unknown or multi-objective problem 'nope'" in capsys.readouterr().err
    assert campaign_main([str(tmp_path / "missing.toml")]) == 2
    assert campaign_main([str(bad), "--workers", "0"]) == 2


def test_python_dash_m_entry_point(tmp_path):
    cfg = write_tiny_toml(tmp_path / "tiny.toml", seeds=1)
    r = subprocess.run([sys.executable, "-m", "flexmech_problems.campaigns", str(cfg), "--dry-run"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "6 runs, 6 not done" in r.stdout
    r = subprocess.run([sys.executable, "-m", "flexmech_problems.campaigns", "--help"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0 and "--scheduler ADDRESS" in r.stdout and "--resume" in r.stdout
