"""``flexmech synthesize --mechanism PATH.toml``: a user's TOML linkage synthesised end to end."""

import json
from pathlib import Path

import pytest

import flexmech_problems as fm

from .._registries import registries_restored
from .conftest import run_cli


@pytest.fixture(autouse=True)
def _leave_the_registries_as_found():
    # the tests here register a user's linkage: the tests after them see the registries unchanged
    with registries_restored():
        yield


LINKAGES = Path(__file__).resolve().parents[2] / "studies" / "linkages"


def test_synthesize_a_user_toml_linkage_end_to_end(tmp_path):
    out = tmp_path / "run"
    rc, stdout, err = run_cli("synthesize", "--mechanism", LINKAGES / "four_bar_slider.toml", "--algorithms", "DE",
                              "--pop", "6", "--gens", "2", "--out", out, "--quiet")
    assert rc == 0, err
    assert "four-bar-slider-combined (DE)" in stdout and "joint_s_path error" in stdout
    doc = json.loads((out / "results.json").read_text())
    assert doc["config"]["mechanism"] == "four-bar-slider"
    names = [v["name"] for v in doc["problem"]["variables"]]
    assert names == ["l1", "l2", "l3", "l4", "l5"]
    assert "model validity" in doc["problem"]["constraint_names"]
    assert (out / "figures" / "joint_s_path.png").is_file()
    # the report is regenerated with the linkage file named again
    (out / "report.md").unlink()
    rc, stdout, err = run_cli("report", out, "--mechanism", LINKAGES / "four_bar_slider.toml", "--quiet")
    assert rc == 0, err
    assert "joint_s_path" in (out / "report.md").read_text()
    # registered by the command: the problems are there for the library too
    assert "four-bar-slider-combined" in fm.list_problems(everything=True)


def test_a_linkage_file_may_not_replace_a_built_in_mechanism(tmp_path):
    rc, stdout, err = run_cli("synthesize", "--mechanism", LINKAGES / "six_bar.toml", "--algorithms", "DE",
                              "--pop", "6", "--gens", "1", "--out", tmp_path / "x")
    assert rc == 2 and "'six-bar' is a registered mechanism already; rename the linkage" in err
    rc, stdout, err = run_cli("pareto", "six-bar", "--mechanism", LINKAGES / "four_bar_slider.toml")
    assert rc == 2 and "give either MECHANISM (six-bar) or --mechanism" in err


def test_pareto_on_the_registered_six_bar(tmp_path):
    out = tmp_path / "front"
    rc, stdout, err = run_cli("pareto", "six-bar", "--objectives", "joint-e-path,link6-deflection", "--pop", "6",
                              "--gens", "2", "--out", out, "--quiet")
    assert rc == 0, err
    assert "target (example design)" in stdout
    doc = json.loads((out / "results.json").read_text())
    assert doc["config"]["mechanism"] == "six-bar" and doc["config"]["objectives"] == ["joint_e_path",
                                                                                       "link6_deflection"]
    assert doc["config"]["weights"] == {"joint_e_path": 1.0, "link6_deflection": 1.0}
    assert any(p.suffix == ".png" for p in (out / "figures").iterdir())
