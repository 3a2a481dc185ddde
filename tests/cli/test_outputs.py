"""Results directories under races, kills and unwritable paths (issue 11, items 3, 4, 7 and 9)."""

import threading
import time
from pathlib import Path

import pymoo.optimize
import pytest

from flexmech_problems.runs import (
    InputError,
    OutputTakenError,
    atomic_directory,
    check_writable,
    output_lock,
    run_synthesis,
    simulate_design,
)
from flexmech_problems.runs import _runs

from .conftest import TINY, leftovers, run_cli

AFILE = "afile"  # created by the tests: a file where a directory is asked for

UNWRITABLE = {
    "proc": "/proc/flexmech-x",
    "sys": "/sys/flexmech-x",
    "below a file": f"{AFILE}/sub",
}
COMMANDS = {
    "simulate": ("simulate", "slider-crank"),
    "synthesize": ("synthesize", "slider-crank", "--algorithms", "DE", *TINY),
    "pareto": ("pareto", "slider-crank", *TINY),
}


@pytest.mark.parametrize("where", list(UNWRITABLE.values()), ids=list(UNWRITABLE))
@pytest.mark.parametrize("command", list(COMMANDS.values()), ids=list(COMMANDS))
def test_unwritable_out_is_refused_before_any_work(tmp_path, monkeypatch, command, where):
    monkeypatch.chdir(tmp_path)
    (tmp_path / AFILE).write_text("a file\n")
    ran = []
    # no optimisation may start (every run goes through pymoo's minimize, via algorithms.minimize_tracked)
    monkeypatch.setattr(pymoo.optimize, "minimize", lambda *a, **k: ran.append(1))
    rc, out, err = run_cli(*command, "--out", where)
    assert rc == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err and where in err, err
    assert ran == [] and out == ""


@pytest.mark.parametrize("flag", ["--report", "--out", "--store"])
@pytest.mark.parametrize("where", ["/proc/flexmech-x", f"{AFILE}/sub"], ids=["proc", "below a file"])
def test_unwritable_campaign_outputs_are_refused_before_any_run(tmp_path, monkeypatch, flag, where):
    from flexmech_problems.campaigns import campaign

    monkeypatch.chdir(tmp_path)
    (tmp_path / AFILE).write_text("a file\n")
    monkeypatch.setattr(campaign.Campaign, "run", lambda *a, **k: pytest.fail("a run started"))
    target = f"{where}/s.db" if flag == "--store" else where
    rc, out, err = run_cli("campaign", "quick", flag, target, "--store" if flag != "--store" else "--quiet",
                           *(["s.db"] if flag != "--store" else []))
    assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err and where in err, err


def test_report_of_an_unwritable_place_is_one_line(tmp_path):
    rc, out, err = run_cli("report", "/proc/self")
    assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err


def test_check_writable_accepts_new_nested_paths(tmp_path):
    assert check_writable(tmp_path / "a" / "b" / "c") == tmp_path / "a" / "b" / "c"
    assert not (tmp_path / "a").exists()  # the probe is removed, nothing created
    with pytest.raises(InputError, match="is a file"):
        (tmp_path / "f").write_text("x")
        check_writable(tmp_path / "f" / "g")


@pytest.fixture(scope="module")
def sim_results():
    return simulate_design(mechanism="slider-crank")


def test_a_directory_filled_by_another_run_after_planning_is_kept(tmp_path, monkeypatch, sim_results):
    """The race of two `--out R` runs: R is planned free, then another run fills it first."""
    out = tmp_path / "R"
    real_plan = _runs.plan_output
    calls = []

    def racy_plan(o, force=False):
        calls.append(o)
        if len(calls) == 1:  # planned while R was free ...
            first = real_plan(o, force)
            # ... and another run writes its results there before this one swaps its directory in
            out.mkdir()
            (out / "results.json").write_text('{"other": "run"}\n')
            return first
        return real_plan(o, force)

    monkeypatch.setattr(_runs, "plan_output", racy_plan)
    written = sim_results.write(out)
    assert written == tmp_path / "R-2"                           # went elsewhere, said where
    assert (out / "results.json").read_text() == '{"other": "run"}\n'   # the other run's results survive
    assert (written / "results.json").is_file() and leftovers(tmp_path) == []


def test_atomic_directory_refuses_a_taken_directory_and_replaces_only_results(tmp_path):
    taken = tmp_path / "taken"
    taken.mkdir()
    (taken / "mine.txt").write_text("user data")
    with pytest.raises(OutputTakenError):
        with atomic_directory(taken):
            pass
    with pytest.raises(InputError, match="not a flexmech results directory"):
        with atomic_directory(taken, replace=True):
            pass
    assert (taken / "mine.txt").read_text() == "user data" and leftovers(tmp_path) == []


def test_writers_of_one_directory_are_serialised(tmp_path):
    final = tmp_path / "R"
    order = []

    def second():
        with output_lock(final):
            order.append("second")

    with output_lock(final):
        t = threading.Thread(target=second)
        t.start()
        time.sleep(0.3)
        order.append("first done")  # the second writer is still waiting
    t.join(10)
    assert order == ["first done", "second"]
    assert leftovers(tmp_path) == []  # the lock file goes with its last holder


def test_stale_temporaries_of_killed_writers_are_removed(tmp_path, sim_results):
    stale = tmp_path / ".R.tmp-0123abcd"
    (stale / "data").mkdir(parents=True)
    old = tmp_path / ".R.old-89abcdef"
    old.mkdir()
    other = tmp_path / ".R.tmp-user-notes"   # not the writer's pattern: left alone
    other.mkdir()
    other_dir = tmp_path / ".Q.tmp-0123abcd"  # another directory's temporary: not R's to clean
    other_dir.mkdir()
    assert sim_results.write(tmp_path / "R") == tmp_path / "R"
    assert not stale.exists() and not old.exists()
    assert other.exists() and other_dir.exists()


def test_target_outside_the_box_and_unmatched_target_are_said(tmp_path):
    # the slip: l3 = 30:40 mm meant 300:400
    res = run_synthesis(mechanism="slider-crank", synthesis="combined", algorithms="DE", pop=8, gens=2,
                        bounds={"l2": [20, 60], "l3": [30, 40]})
    warnings = res.doc["warnings"]
    assert any("Table I design lies outside the bounds box" in w and "l3 = 350 mm outside [30, 40]" in w
               for w in warnings), warnings
    assert any(w.startswith("target not matched") and "displacement" in w for w in warnings), warnings
    from flexmech_problems.runs import format_summary

    text = format_summary(res.doc)
    assert "warning: the Table I design lies outside" in text and "warning: target not matched" in text
    # a target design inside the box that the run matches: no warning
    ok = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE", pop=20, gens=15,
                       target={"design": [50, 350, 2660, 71e9, 1.5, 24]})
    assert ok.doc["warnings"] == [], ok.doc["runs"][0]["errors"]


def test_the_command_line_warns_before_the_run_and_in_the_summary(tmp_path):
    rc, out, err = run_cli("synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--bounds", "l2=20:60",
                           "l3=30:40", "--report", "none", "--out", tmp_path / "r")
    assert rc == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("flexmech synthesize:")
    assert lines[1].startswith("warning: the Table I design lies outside the bounds box (l3 = 350 mm")
    assert any(ln.startswith("warning: target not matched") for ln in lines[2:])
