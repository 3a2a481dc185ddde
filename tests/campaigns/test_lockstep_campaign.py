"""A campaign run in lockstep stores the records of separate runs (timings aside)."""

import pytest

from flexmech_problems.campaigns import Campaign
from flexmech_problems.campaigns.lockstep import cells

TIMING = ("id", "wall_s", "cpu_s", "setup_s", "started_at", "finished_at", "written_at", "worker")


def _campaign(tmp_path, name):
    return Campaign.from_dict({
        "campaign": {"name": "lock", "problems": ["four-bar-combined", "slider-crank-velocity"],
                     "algorithms": ["ICA", "DE"], "seeds": 3, "store": str(tmp_path / f"{name}.db")},
        "budget": {"pop_size": 8, "n_evals": 120},
    })


@pytest.mark.parametrize("workers", [1, 2])
def test_lockstep_records_equal_separate_runs(tmp_path, workers):
    alone = _campaign(tmp_path, "alone")
    together = _campaign(tmp_path, f"together{workers}")
    r1 = alone.run(workers=1)
    r2 = together.run(workers=workers, lockstep=3)
    assert r1.ok and r2.ok and r1.n_done == r2.n_done == 12
    a = {(r["problem"], r["algorithm"], r["seed"]): r for r in alone.records(alone.store_path)}
    b = {(r["problem"], r["algorithm"], r["seed"]): r for r in together.records(together.store_path)}
    assert a.keys() == b.keys()
    for key in a:
        assert set(a[key]) == set(b[key])
        for field in set(a[key]) - set(TIMING):
            assert a[key][field] == b[key][field], (key, field)
        assert a[key]["status"] == "done" and a[key]["n_evals"] >= 120


def test_cells_group_by_everything_but_the_seed(tmp_path):
    runs = _campaign(tmp_path, "c").runs()
    groups = cells(runs, 2)
    assert sorted(len(g) for g in groups) == [1, 1, 1, 1, 2, 2, 2, 2]
    for g in groups:
        assert len({(s.problem, s.algorithm) for s in g}) == 1


def test_command_line_lockstep(tmp_path, capsys):
    from flexmech_problems.campaigns import campaign_main

    assert campaign_main(["quick", "--lockstep", "0", "--store", str(tmp_path / "q.db")]) == 2
    assert "--lockstep must be >= 1; got 0" in capsys.readouterr().err
    cfg = tmp_path / "c.toml"
    cfg.write_text('[campaign]\nname = "cli-lock"\nproblems = ["slider-crank-velocity"]\nalgorithms = ["SA"]\n'
                   'seeds = 2\n\n[budget]\npop_size = 6\nn_evals = 36\n')
    db = tmp_path / "l.db"
    assert campaign_main([str(cfg), "--store", str(db), "--lockstep", "2", "--no-figures",
                          "--report", str(tmp_path / "rep")]) == 0
    assert "2 runs done, 0 failed" in capsys.readouterr().out
