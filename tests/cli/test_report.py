"""``flexmech report``: figures and reports regenerated from a results directory alone."""

import json
import shutil

import pymoo.optimize

from flexmech_problems.cli import make_report, validate_results
from flexmech_problems.plotting import FIGURE_SIZES

from .conftest import leftovers, pixels, png_size, run_cli


def test_regenerates_without_rerunning(synth_run, tmp_path, monkeypatch):
    import flexmech_problems.runs._runs as runs

    d = tmp_path / "res"
    shutil.copytree(synth_run.dir, d)
    shutil.rmtree(d / "figures")
    (d / "report.html").unlink()

    def no_rerun(*args, **kwargs):
        raise AssertionError("report must not rerun an optimisation or a simulation")

    monkeypatch.setattr(pymoo.optimize, "minimize", no_rerun)  # what every run calls
    monkeypatch.setattr(runs, "simulate_design", no_rerun)
    rc, out, err = run_cli("report", d, "--format", "png,svg")
    assert rc == 0, err
    figs = sorted(p.name for p in (d / "figures").iterdir())
    assert figs == sorted(f"{n}.{e}" for n in ("velocity", "acceleration", "displacement", "error_evolution")
                          for e in ("png", "svg"))
    assert png_size(d / "figures" / "velocity.png") == pixels(FIGURE_SIZES["response"])
    html = (d / "report.html").read_text()
    for f in figs:
        assert f'"figures/{f}"' in html
    doc = json.loads((d / "results.json").read_text())
    assert validate_results(doc) == []
    assert sorted(doc["files"]["figures"]) == sorted(f"figures/{f}" for f in figs)
    assert "best:" in out and str(d / "report.md") in out
    assert leftovers(tmp_path) == []


def test_embedded_html_is_self_contained(synth_run, tmp_path):
    d = tmp_path / "res"
    shutil.copytree(synth_run.dir, d)
    written = make_report(d, report=["html"], embed=True)
    assert d / "report.html" in written
    html = (d / "report.html").read_text()
    pngs = sorted((d / "figures").glob("*.png"))
    assert html.count("data:image/png;base64,") == len(pngs)
    for f in pngs:
        assert f"figures/{f.name}" in html


def test_simulation_directory(sim_run, tmp_path):
    d = tmp_path / "sim"
    shutil.copytree(sim_run.dir, d)
    rc, out, err = run_cli("report", d, "--quiet")
    assert rc == 0, err
    html = (d / "report.html").read_text()
    assert '"figures/responses.png"' in html and '"figures/responses.svg"' in html
    assert "valid" in html


def test_bad_directories(tmp_path):
    rc, out, err = run_cli("report", tmp_path / "nope")
    assert rc == 2 and "no such directory" in err and err.count("\n") == 1
    rc, out, err = run_cli("report", tmp_path)
    assert rc == 2 and "no results.json" in err
    (tmp_path / "results.json").write_text("{not json")
    rc, out, err = run_cli("report", tmp_path)
    assert rc == 2 and "not valid JSON" in err and "Traceback" not in err
    (tmp_path / "results.json").write_text(json.dumps({"kind": "synthesis"}))
    rc, out, err = run_cli("report", tmp_path)
    assert rc == 2 and "does not match the results schema" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]


def test_missing_data_file(synth_run, tmp_path):
    d = tmp_path / "res"
    shutil.copytree(synth_run.dir, d)
    (d / "data" / "responses_DE.csv").unlink()
    before = sorted(p.relative_to(d) for p in d.rglob("*"))
    rc, out, err = run_cli("report", d)
    assert rc == 2 and "missing data/responses_DE.csv" in err
    assert sorted(p.relative_to(d) for p in d.rglob("*")) == before and leftovers(tmp_path) == []
