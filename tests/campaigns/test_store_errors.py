"""Unusable stores give one line naming the file and exit 2 (issue 11, item 5), and campaign
reports never land on an existing report by default (first-use friction)."""

import json
import os
import sqlite3

import pytest

from flexmech_problems.campaigns import ResultStore, campaign_main
from flexmech_problems.campaigns.store import StoreError

from .conftest import write_tiny_toml


@pytest.fixture(scope="module")
def good_store(tmp_path_factory):
    d = tmp_path_factory.mktemp("good")
    cfg = write_tiny_toml(d / "tiny.toml", seeds=1)
    db = d / "good.db"
    assert campaign_main([str(cfg), "--store", str(db), "--quiet"]) == 0
    return cfg, db


def _copy(src, dst):
    dst.write_bytes(src.read_bytes())
    return dst


def _edit(db, sql):
    con = sqlite3.connect(db)
    con.execute(sql)
    con.commit()
    con.close()


def _stores(tmp_path, good):
    data = good.read_bytes()
    s = {}
    s["truncated"] = tmp_path / "truncated.db"
    s["truncated"].write_bytes(data[: len(data) // 2])
    s["random"] = tmp_path / "random.db"
    s["random"].write_bytes(os.urandom(20000))
    s["foreign"] = tmp_path / "foreign.db"
    _edit(s["foreign"], "CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL)")
    s["directory"] = tmp_path / "dir.db"
    s["directory"].mkdir()
    s["bad json"] = _copy(good, tmp_path / "badjson.db")
    _edit(s["bad json"], "UPDATE runs SET best_x = '{\"l2\": ' WHERE id = 2")
    s["NULL best_f"] = _copy(good, tmp_path / "nullbest.db")
    _edit(s["NULL best_f"], "UPDATE runs SET best_f = NULL WHERE id = 3")
    s["text best_f"] = _copy(good, tmp_path / "textbest.db")
    _edit(s["text best_f"], "UPDATE runs SET best_f = 'small' WHERE id = 3")
    return s


MESSAGES = {"truncated": "malformed", "random": "not an SQLite database", "foreign": "another kind (tables invoices)",
            "directory": "is a directory", "bad json": "not valid JSON", "NULL best_f": "best_f is None",
            "text best_f": "best_f is 'small'"}


def test_store_errors_name_the_file_and_the_fault(tmp_path, good_store):
    _, good = good_store
    for what, path in _stores(tmp_path, good).items():
        with pytest.raises(StoreError) as info:
            with ResultStore(path) as st:
                st.runs("tiny")
        msg = str(info.value)
        assert str(path) in msg and MESSAGES[what] in msg and "\n" not in msg, (what, msg)
    # a foreign database is refused, not modified (no table of ours added to it)
    con = sqlite3.connect(tmp_path / "foreign.db")
    assert [r[0] for r in con.execute("SELECT name FROM sqlite_master")] == ["invoices"]
    con.close()


@pytest.mark.parametrize("mode", [["--resume"], ["--dry-run"], ["--report-only", "--report", "REP"]])
def test_campaign_exits_2_with_one_line_for_every_bad_store(tmp_path, good_store, capsys, mode):
    cfg, good = good_store
    for what, path in _stores(tmp_path, good).items():
        if what in ("bad json", "NULL best_f", "text best_f") and mode == ["--dry-run"]:
            continue  # a dry run reads only which runs are done
        argv = [str(cfg), "--store", str(path), "--quiet", "--no-figures"]
        argv += [str(tmp_path / f"rep-{path.stem}") if m == "REP" else m for m in mode]
        rc = campaign_main(argv)
        err = capsys.readouterr().err
        assert rc == 2, (what, err)
        assert err.count("\n") == 1 and "Traceback" not in err and str(path) in err, (what, err)


def test_the_issues_truncate_reproduction(tmp_path, good_store, capsys):
    """``truncate -s 60000 s.db`` of a store (smaller than that: padded with zeros; larger: cut)."""
    cfg, good = good_store
    for size in (60000, 8192):
        db = _copy(good, tmp_path / f"s{size}.db")
        os.truncate(db, size)
        rc = campaign_main([str(cfg), "--store", str(db), "--resume", "--quiet"])
        err = capsys.readouterr().err
        # a zero-padded store may still be sound for SQLite (then it resumes: nothing to do)
        assert rc in (0, 2) and "Traceback" not in err and (rc == 0 or str(db) in err), err


def test_default_report_never_overwrites_an_existing_one(tmp_path, capsys):
    """``flexmech campaign studies/quick.toml`` must not overwrite the committed report."""
    cfg = write_tiny_toml(tmp_path / "tiny.toml", seeds=1)
    cfg.write_text(cfg.read_text().replace('seed_start = 1', 'seed_start = 1\nstore = "tiny.db"\nreport = "tiny"'))
    committed = tmp_path / "tiny" / "report.md"
    committed.parent.mkdir()
    committed.write_text("the committed report\n")
    (tmp_path / "tiny" / "statistics.json").write_text("{}\n")
    assert campaign_main([str(cfg), "--quiet", "--no-figures"]) == 0
    assert committed.read_text() == "the committed report\n"
    assert (tmp_path / "tiny" / "statistics.json").read_text() == "{}\n"
    assert (tmp_path / "tiny-2" / "report.md").is_file()
    assert "report: " + str(tmp_path / "tiny-2" / "report.md") in capsys.readouterr().out
    # with --store elsewhere the report goes beside that store
    other = tmp_path / "elsewhere"
    assert campaign_main([str(cfg), "--store", str(other / "s.db"), "--quiet", "--no-figures"]) == 0
    assert (other / "s-report" / "report.md").is_file() and committed.read_text() == "the committed report\n"
    # only an explicit --report (or --out) replaces a report
    assert campaign_main([str(cfg), "--store", str(other / "s.db"), "--report-only", "--out", str(tmp_path / "tiny"),
                          "--quiet", "--no-figures"]) == 0
    assert committed.read_text() != "the committed report\n"
    assert json.loads((tmp_path / "tiny" / "statistics.json").read_text())
