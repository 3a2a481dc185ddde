"""``flexmech synthesize``: files, their contents, figures, the table, the API behind it."""

import json
import subprocess
import sys

import numpy as np
import pymoo.optimize
import pytest

import flexmech_problems as fm
from flexmech_problems.cli import (
    DEFAULT_BUDGET,
    PAPER_BUDGET,
    load_config,
    make_config,
    read_series_csv,
    run_synthesis,
    validate_results,
)
from flexmech_problems.plotting import ALGORITHM_COLORS, FIGURE_SIZES
from flexmech_problems.synthesis import normalized_rms

from .conftest import SEVEN, TINY, leftovers, pixels, png_size, run_cli

ALGOS = SEVEN.split(",")


def doc_of(run):
    return json.loads((run.dir / "results.json").read_text())


def test_runs_and_prints_the_table(synth_run):
    assert synth_run.rc == 0, synth_run.err
    lines = synth_run.out.splitlines()
    header = next(line for line in lines if line.startswith("algorithm"))
    for col in ("objective", "displacement error", "velocity error", "acceleration error", "evaluations", "time [s]"):
        assert col in header
    for name in ALGOS:
        assert any(line.split()[0] == name for line in lines if line.strip()), name
    assert f"results written to {synth_run.dir}/" in synth_run.out
    # the header (model, budget, target) comes before the runs, printed first
    assert lines[0].startswith("flexmech synthesize: slider-crank-combined") and "model paper" in lines[0]
    assert "24 evaluations each (pop 8)" in lines[0]
    # stderr is not a terminal here: no bar redrawn in place, a line per finished algorithm and per
    # figure written instead (a piped or CI run shows progress)
    assert "\r" not in synth_run.err
    for k, name in enumerate(ALGOS, 1):
        assert f"[{k}/7] {name}" in synth_run.err
    assert "writing figure 1/4: displacement" in synth_run.err and "writing report.md" in synth_run.err


def test_results_json_validates_and_holds_everything(synth_run):
    doc = doc_of(synth_run)
    assert validate_results(doc) == []
    assert doc["kind"] == "synthesis" and doc["mechanism"] == "slider-crank"
    assert doc["problem"]["name"] == "slider-crank-combined"
    assert doc["problem"]["weights"] == {"displacement": 0.4, "velocity": 0.3, "acceleration": 0.3}
    assert doc["problem"]["model"] == "paper"
    assert doc["problem"]["model_options"]["slider"] == "kinematic"
    assert doc["problem"]["model_options"]["geometric_stiffness"] is False
    assert doc["budget"] == {"pop_size": 8, "n_gen": 3, "n_evals": 24}
    assert doc["seed"] == 1
    assert {"python", "numpy", "scipy", "numba", "pymoo", "matplotlib"} <= set(doc["versions"])
    assert doc["package"]["version"] == fm.__version__
    # the full configuration, reusable as is
    assert doc["config"]["algorithms"] == ALGOS
    assert make_config("synthesize", doc["config"]) == doc["config"]
    assert [r["name"] for r in doc["runs"]] == ALGOS
    variables = [v["name"] for v in doc["problem"]["variables"]]
    assert variables == list(fm.SLIDER_CRANK_VARIABLES)
    for run in doc["runs"]:
        assert list(run["design"]) == variables
        assert [d["unit"] for d in run["design"].values()] == list(fm.SLIDER_CRANK_UNITS)
        for v, d in zip(doc["problem"]["variables"], run["design"].values()):
            assert v["low"] <= d["value"] <= v["high"]
        assert set(run["errors"]) == {"displacement", "velocity", "acceleration"}
        w = doc["problem"]["weights"]
        assert run["objective"] == pytest.approx(sum(w[k] * run["errors"][k] for k in w), rel=1e-12)
        # equal evaluation budgets (pop x gens), as the campaigns: the last generation may overshoot;
        # ICA's generations evaluate only its colonies (more of them), ACO_R starts with k = 50
        assert run["wall_time_s"] > 0 and run["n_eval"] >= 24
        if run["name"] not in ("ICA", "AC"):
            assert run["n_gen"] == 3 and run["n_eval"] == 24
        assert run["color"] == ALGORITHM_COLORS[run["name"]]
        h = run["history"]
        assert h["generation"] == list(range(1, run["n_gen"] + 1))
        assert np.all(np.diff(h["n_eval"]) > 0) and h["n_eval"][-1] == run["n_eval"]
        best = np.array(h["best_objective"], dtype=float)
        assert np.all(np.diff(best) <= 0)  # best so far never gets worse
        assert best[-1] == run["objective"]
    best = min(doc["runs"], key=lambda r: r["objective"])
    assert doc["best"] == best["name"]
    listed = set(doc["files"]["data"]) | set(doc["files"]["figures"]) | set(doc["files"]["reports"])
    for rel in listed | {doc["files"]["results"], doc["files"]["config"]}:
        assert (synth_run.dir / rel).is_file(), rel


def test_saved_responses_reproduce_the_recorded_errors(synth_run):
    doc = doc_of(synth_run)
    t_target, target = read_series_csv(synth_run.dir / "data" / "target.csv")
    keys = {"displacement": "rod_midpoint_deflection", "velocity": "slider_velocity",
            "acceleration": "slider_acceleration"}
    for run in doc["runs"]:
        t, resp = read_series_csv(synth_run.dir / run["responses_file"])
        np.testing.assert_array_equal(t, t_target)
        for name, key in keys.items():
            e = normalized_rms(resp[key][None], target[key], "candidate")[0]
            assert e == pytest.approx(run["errors"][name], rel=1e-9, abs=1e-15)
    # the saved files are valid targets themselves
    tg = fm.Target.from_csv(synth_run.dir / doc["runs"][0]["responses_file"])
    assert set(tg.available) == set(keys)


def test_figures_are_pngs_of_the_expected_size(synth_run):
    figs = synth_run.dir / "figures"
    for name in ("velocity", "acceleration", "displacement"):
        assert png_size(figs / f"{name}.png") == pixels(FIGURE_SIZES["response"])
    assert png_size(figs / "error_evolution.png") == pixels(FIGURE_SIZES["history"])
    assert sorted(p.name for p in figs.iterdir()) == sorted(
        ["velocity.png", "acceleration.png", "displacement.png", "error_evolution.png"])


def test_reports_reference_every_figure(synth_run):
    html = (synth_run.dir / "report.html").read_text()
    md = (synth_run.dir / "report.md").read_text()
    for f in (synth_run.dir / "figures").iterdir():
        assert f'"figures/{f.name}"' in html
        assert f"(figures/{f.name})" in md
    for name in ALGOS:
        assert f"<td>{name}</td>" in html


def test_config_toml_round_trips(synth_run):
    doc = doc_of(synth_run)
    again = make_config("synthesize", config_file=synth_run.dir / "config.toml")
    expected = dict(doc["config"], config_file=again["config_file"])
    assert again == expected
    assert "force" not in load_config(synth_run.dir / "config.toml")


def test_four_bar_paths_and_deflections(four_bar_run):
    assert four_bar_run.rc == 0, four_bar_run.err
    doc = doc_of(four_bar_run)
    assert validate_results(doc) == []
    assert doc["problem"]["name"] == "four-bar-combined"
    assert set(doc["runs"][0]["errors"]) == {"crank_path", "coupler_path", "follower_path", "coupler_deflection",
                                             "follower_deflection"}
    figs = four_bar_run.dir / "figures"
    for name in ("crank_path", "coupler_path", "follower_path"):
        assert png_size(figs / f"{name}.png") == pixels(FIGURE_SIZES["path"])
        assert (figs / f"{name}.svg").read_text().lstrip().startswith("<?xml")
    for name in ("coupler_deflection", "follower_deflection"):
        assert png_size(figs / f"{name}.png") == pixels(FIGURE_SIZES["response"])
    t, resp = read_series_csv(four_bar_run.dir / "data" / "responses_DE.csv")
    assert resp["coupler_midpoint"].shape == (t.size, 2)


def test_same_seed_same_designs():
    a = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE,SA", pop=8, gens=2, seed=3)
    b = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE,SA", pop=8, gens=2, seed=3)
    c = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE,SA", pop=8, gens=2, seed=4)
    assert [r["design"] for r in a.doc["runs"]] == [r["design"] for r in b.doc["runs"]]
    assert [r["design"] for r in a.doc["runs"]] != [r["design"] for r in c.doc["runs"]]
    assert a.doc["problem"]["weights"] == {"velocity": 1.0}


def test_target_design_bounds_and_full_model(tmp_path):
    out = tmp_path / "r"
    rc, _, err = run_cli("synthesize", "slider-crank", "--synthesis", "velocity", "--algorithms", "DE", *TINY,
                         "--target-design", "l2=60,l3=420", "--bounds", "l2=40:70", "l3=300:450", "--model", "full",
                         "--zeta", "0.03", "--report", "none", "--out", out)
    assert rc == 0, err
    doc = json.loads((out / "results.json").read_text())
    p = doc["problem"]
    assert p["target"]["source"] == "design"
    assert p["target"]["design"]["l2"] == {"value": 60.0, "unit": "mm"}
    assert p["target"]["design"]["rho"]["value"] == 2660.0  # the rest is Table I's
    lows = {v["name"]: (v["low"], v["high"]) for v in p["variables"]}
    assert lows["l2"] == (40.0, 70.0) and lows["l3"] == (300.0, 450.0) and lows["h"] == (1.0, 2.0)
    assert p["model"] == "full" and p["model_options"]["zeta"] == 0.03
    assert p["model_options"]["geometric_stiffness"] is True and p["model_options"]["slider"] == "elastic"
    assert p["constraint_names"] == ["l2 < l3 (Eq. 25)", "rod buckling", "model validity"]
    assert doc["files"]["reports"] == [] and not (out / "report.html").exists()


def test_target_csv(tmp_path):
    t = np.linspace(0, 0.48, 241)
    fm.Target.from_design("slider-crank", [50, 350, 2660, 71e9, 1.5, 24], t, slider="kinematic",
                          geometric_stiffness=False, rotating_frame=False).to_csv(tmp_path / "tg.csv")
    rc, out, err = run_cli("synthesize", "slider-crank", "--algorithms", "PSO", *TINY, "--target",
                           tmp_path / "tg.csv", "--out", tmp_path / "r")
    assert rc == 0, err
    doc = json.loads((tmp_path / "r" / "results.json").read_text())
    assert doc["problem"]["target"]["source"] == "csv"
    assert doc["problem"]["target"]["n_samples"] == 241
    assert "target (tg.csv)" in out
    tt, _ = read_series_csv(tmp_path / "r" / "data" / "target.csv")
    assert tt.size == 241


def test_config_file_and_flags_override_it(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('mechanism = "slider-crank"\nsynthesis = "velocity"\nalgorithms = ["GA", "DE"]\npop = 8\n'
                   'gens = 2\nseed = 5\n[model_options]\nzeta = 0.05\n[bounds]\nl2 = [30, 70]\n')
    rc, out, err = run_cli("synthesize", "--config", cfg, "--algorithms", "DE", "--bounds", "l3=250:450",
                           "--zeta", "0.04", "--report", "md", "--out", tmp_path / "r")
    assert rc == 0, err
    doc = json.loads((tmp_path / "r" / "results.json").read_text())
    c = doc["config"]
    assert c["algorithms"] == ["DE"] and c["synthesis"] == "velocity" and c["seed"] == 5 and c["gens"] == 2
    assert c["model_options"]["zeta"] == 0.04
    assert c["bounds"] == {"l2": [30.0, 70.0], "l3": [250.0, 450.0]}
    assert c["config_file"] == str(cfg.resolve())
    assert doc["files"]["reports"] == ["report.md"]


def test_example_config_runs():
    from pathlib import Path

    example = Path(__file__).parents[2] / "docs" / "examples" / "slider_crank_synthesis.toml"
    cfg = make_config("synthesize", {"pop": 8, "gens": 2}, config_file=example)
    assert cfg["algorithms"] == ALGOS and cfg["weights"]["displacement"] == 0.4
    res = run_synthesis(cfg)
    assert len(res.doc["runs"]) == 7
    pareto = make_config("pareto", config_file=example.with_name("four_bar_pareto.toml"))
    assert pareto["mechanism"] == "four-bar" and pareto["weighted_de"] is True


def test_existing_directory_is_never_overwritten(synth_run, tmp_path):
    import shutil

    old = tmp_path / "res"
    shutil.copytree(synth_run.dir, old)
    before = (old / "results.json").read_text()
    argv = ("synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--report", "none", "--out", old)
    rc, out, err = run_cli(*argv)
    assert rc == 0
    assert (old / "results.json").read_text() == before
    assert (tmp_path / "res-2" / "results.json").is_file()
    assert "res-2" in out and "--force" in err
    rc, out, err = run_cli(*argv)
    assert (tmp_path / "res-3" / "results.json").is_file()
    # --force replaces it (atomically)
    rc, out, err = run_cli(*argv, "--force")
    assert rc == 0 and "already holds" not in err
    doc = json.loads((old / "results.json").read_text())
    assert [r["name"] for r in doc["runs"]] == ["DE"]
    assert not (old / "data" / "responses_GA.csv").exists()  # the old results are gone, not mixed in
    assert leftovers(tmp_path) == []


def test_force_refuses_a_directory_that_is_not_results(tmp_path):
    mine = tmp_path / "thesis"
    mine.mkdir()
    (mine / "chapter1.tex").write_text("precious")
    rc, out, err = run_cli("synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--out", mine, "--force")
    assert rc == 2 and "not a flexmech results directory" in err
    assert (mine / "chapter1.tex").read_text() == "precious" and len(list(mine.iterdir())) == 1


def test_failure_while_writing_leaves_old_results(synth_run, tmp_path, monkeypatch):
    import shutil

    import flexmech_problems.runs._report as report

    old = tmp_path / "res"
    shutil.copytree(synth_run.dir, old)
    snapshot = {p.relative_to(old): p.read_bytes() for p in old.rglob("*") if p.is_file()}

    def broken_render(directory, **kwargs):
        (directory / "figures").mkdir(exist_ok=True)
        (directory / "figures" / "half.png").write_bytes(b"\x89PNG")
        raise KeyboardInterrupt

    monkeypatch.setattr(report, "render", broken_render)
    rc, out, err = run_cli("synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--out", old, "--force")
    assert rc == 130 and "interrupted" in err and "Traceback" not in err
    assert {p.relative_to(old): p.read_bytes() for p in old.rglob("*") if p.is_file()} == snapshot
    assert leftovers(tmp_path) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["res"]


def test_interrupt_during_the_run_writes_nothing(tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(pymoo.optimize, "minimize", interrupted)  # what every run calls
    rc, out, err = run_cli("synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--out", tmp_path / "r")
    assert rc == 130 and not (tmp_path / "r").exists() and list(tmp_path.iterdir()) == []


class _Terminal:
    """A stderr that says it is a terminal."""

    def __init__(self):
        self.parts = []

    def write(self, s):
        self.parts.append(s)

    def flush(self):
        pass

    def isatty(self):
        return True

    def getvalue(self):
        return "".join(self.parts)


def test_progress_bar_on_a_terminal_and_quiet(tmp_path, monkeypatch):
    from flexmech_problems.cli import main

    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    rc = main(["synthesize", "slider-crank", "--algorithms", "DE,PSO", *TINY, "--report", "none",
               "--out", str(tmp_path / "a")])
    assert rc == 0
    text = term.getvalue()
    assert "[1/2] DE" in text and "[2/2] PSO" in text and "24/24 evals" in text and "best " in text
    assert "\r" in text and text.count("\n") == 3  # one finished line per algorithm, one for the figures
    term2 = _Terminal()
    monkeypatch.setattr(sys, "stderr", term2)
    rc = main(["synthesize", "slider-crank", "--algorithms", "DE", *TINY, "--report", "none", "--quiet",
               "--out", str(tmp_path / "b")])
    assert rc == 0 and term2.getvalue() == ""


def test_progress_bar_line():
    from flexmech_problems.cli import ProgressBar, ProgressEvent

    bar = ProgressBar(width=10)
    line = bar.line(ProgressEvent("ICA", 5, 7, 50, 100, 1234, 1.5e-4, 2.25))
    assert line.startswith("[5/7] ICA   [#####-----]  50/100 gen  best 1.500e-04")
    assert "no feasible" in bar.line(ProgressEvent("GA", 1, 1, 1, 10, 8, float("nan"), 0.1))


def test_progress_lines_when_not_a_terminal():
    """Piped output: no carriage returns; a line per further 10 % (rate-limited) and per end."""
    import io

    from flexmech_problems.cli import ProgressBar, ProgressEvent

    buf = io.StringIO()
    bar = ProgressBar(buf, every=0.0)
    assert bar.tty is False
    for k in range(0, 101, 5):
        bar(ProgressEvent("DE", 1, 2, k, 100, 30 * k, 1e-3, 0.01 * k, n_eval_max=3000))
    bar(ProgressEvent("DE", 1, 2, 100, 100, 3000, 1e-3, 1.0, done=True, n_eval_max=3000))
    bar.stage("figure 1/4: velocity")
    lines = buf.getvalue().splitlines()
    assert "\r" not in buf.getvalue()
    assert len(lines) == 10 + 1 + 1  # deciles 1..10, the end, the figure
    assert "3000/3000 evals" in lines[-2] and lines[-1] == "writing figure 1/4: velocity"
    slow = io.StringIO()
    bar = ProgressBar(slow, every=10.0)  # rate limit: nothing between 0 and 10 s but the end
    for k in range(0, 101, 10):
        bar(ProgressEvent("GA", 2, 2, k, 100, 30 * k, 1e-3, 0.05 * k, n_eval_max=3000))
    bar(ProgressEvent("GA", 2, 2, 100, 100, 3000, 1e-3, 5.0, done=True, n_eval_max=3000))
    assert len(slow.getvalue().splitlines()) == 1


def test_python_dash_m_in_a_subprocess(tmp_path):
    out = tmp_path / "r"
    proc = subprocess.run([sys.executable, "-m", "flexmech_problems.cli", "synthesize", "slider-crank",
                           "--algorithms", "DE", *TINY, "--report", "html", "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr and "[1/1] DE" in proc.stderr  # not a terminal: lines, no bar
    assert "DE" in proc.stdout and "results written to" in proc.stdout
    assert validate_results(json.loads((out / "results.json").read_text())) == []
    bad = subprocess.run([sys.executable, "-m", "flexmech_problems.cli", "synthesize", "slider-crank",
                          "--algorithms", "GA,XYZ", "--out", str(tmp_path / "bad")],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.count("\n") == 1 and "unknown algorithm 'XYZ'" in bad.stderr
    assert not (tmp_path / "bad").exists()


def test_help_names_the_paper_budget():
    rc, out, err = run_cli("synthesize", "--help")
    assert rc == 0
    text = " ".join(out.split())
    assert f"--pop {PAPER_BUDGET[0]} --gens {PAPER_BUDGET[1]}" in text
    assert f"--pop {DEFAULT_BUDGET[0]} --gens {DEFAULT_BUDGET[1]}" in text
    for cmd in ("simulate", "pareto", "report"):
        assert run_cli(cmd, "--help")[0] == 0
    rc, out, _ = run_cli("--version")
    assert rc == 0 and fm.__version__ in out


@pytest.mark.slow
def test_readme_command_with_the_default_budget_is_fast(tmp_path):
    import time

    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "flexmech_problems.cli", "synthesize", "slider-crank",
                           "--synthesis", "combined", "--algorithms", SEVEN, "--out", str(tmp_path / "results")],
                          capture_output=True, text=True, timeout=300)
    elapsed = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stderr
    assert elapsed < 60
