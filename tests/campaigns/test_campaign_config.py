"""Campaign configurations: presets, the TOML files under studies/, validation and run keys."""

from pathlib import Path

import pytest

from flexmech_problems.campaigns import Campaign, CampaignConfigError
from flexmech_problems.campaigns.runner import RunSpec, budget_hash

from .conftest import tiny

STUDIES = Path(__file__).resolve().parents[2] / "studies"


def _without_paths(c):
    d = c.to_dict()
    d["campaign"].pop("store", None)
    d["campaign"].pop("report", None)
    return d


@pytest.mark.parametrize("name", ["paper", "quick"])
def test_shipped_toml_equals_builtin_preset(name):
    from_file = Campaign.from_toml(STUDIES / f"{name}.toml")
    assert _without_paths(from_file) == _without_paths(Campaign.preset(name))
    assert from_file.store_path == STUDIES / f"{name}.db" and from_file.report_dir == STUDIES / name


def test_paper_preset_is_the_papers_design():
    c = Campaign.preset("paper")
    assert c.problems == ["slider-crank-velocity", "slider-crank-displacement", "slider-crank-combined",
                          "four-bar-combined"]
    assert c.algorithms == ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"]
    assert c.seeds == list(range(1, 101))
    assert len(c.runs()) == 2800
    assert all(c.budget(a) == {"pop_size": 50, "n_evals": 12500} for a in c.algorithms)  # 250 x 50
    q = Campaign.preset("quick")
    assert len(q.runs()) == 2 * 7 * 3 and q.budget("GA") == {"pop_size": 10, "n_evals": 100}


def test_runs_are_seed_major_and_keys_unique():
    c = Campaign.from_dict(tiny())
    runs = c.runs()
    assert [r.seed for r in runs[:6]] == [1] * 6 and runs[6].seed == 2
    assert len({r.key for r in runs}) == len(runs) == 24


def test_per_algorithm_budget_and_options_change_only_their_hash():
    cfg = tiny()
    cfg["budget"]["PSO"] = {"n_gen": 7}
    cfg["algorithm_options"] = {"acor": {"q": 0.2}}
    c = Campaign.from_dict(cfg)
    assert c.budget("PSO") == {"pop_size": 10, "n_gen": 7} and c.budget("GA") == {"pop_size": 10, "n_evals": 150}
    base = {r.key for r in Campaign.from_dict(tiny()).runs()}
    changed = {r.key for r in c.runs()}
    assert {k for k in base - changed} == {k for k in base if k[1] in ("PSO", "AC")}
    spec = RunSpec("x", "slider-crank-velocity", "GA", 1, 10, n_evals=150)
    assert spec.budget_hash == budget_hash(spec.config) == RunSpec("y", "slider-crank-velocity", "GA", 9, 10,
                                                                   n_evals=150).budget_hash


def test_toml_round_trip_via_to_dict():
    c = Campaign.from_dict(tiny())
    assert Campaign.from_dict(c.to_dict()).to_dict() == c.to_dict()


@pytest.mark.parametrize("mutate, message", [
    (lambda c: c["campaign"].update(problems=["slider-crank-multi"]), "multi-objective problem"),
    (lambda c: c["campaign"].update(problems=["nope"]), "unknown or multi-objective problem"),
    (lambda c: c["campaign"].update(algorithms=["NSGA2"]), "unknown or multi-objective algorithm"),
    (lambda c: c["campaign"].update(algorithms=["GA", "ga"]), "listed twice"),
    (lambda c: c["campaign"].update(seeds=0), "positive integer"),
    (lambda c: c["campaign"].update(colour="red"), "unknown key 'colour'"),
    (lambda c: c["budget"].update(n_gen=5), "exactly one of n_gen and n_evals"),
    (lambda c: c["budget"].pop("pop_size"), "pop_size is required"),
    (lambda c: c["budget"].update(XYZ={"n_gen": 3}), "unknown or multi-objective algorithm"),
    (lambda c: c.update(problem_options={"four-bar-combined": {"zeta": -1}}), "problem_options.four-bar-combined"),
    (lambda c: c.update(algorithm_options={"GA": {"pop_size": 3}}), "pop_size belongs in"),
    (lambda c: c["statistics"].update(representative="mode"), "representative"),
    (lambda c: c["statistics"].update(qualitative={"excellent": 1e-2, "moderated": 1e-3}), "excellent must be below"),
    (lambda c: c.pop("budget"), "[budget] table is required"),
])
def test_bad_configurations_are_refused_with_a_reason(mutate, message):
    cfg = tiny()
    mutate(cfg)
    with pytest.raises(CampaignConfigError, match=message.replace("[", r"\[").replace("(", r"\(")):
        Campaign.from_dict(cfg)


def test_bad_toml_names_the_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[campaign\nname = 1")
    with pytest.raises(CampaignConfigError, match="bad.toml: not valid TOML"):
        Campaign.from_toml(p)
    with pytest.raises(CampaignConfigError, match="no such file"):
        Campaign.load(tmp_path / "missing.toml")
