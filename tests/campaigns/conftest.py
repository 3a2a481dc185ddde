"""Shared pieces of the campaign tests: a tiny campaign and its uninterrupted reference run."""

import copy

import pytest

#: 2 problems x 3 algorithms x 4 seeds = 24 runs of 150 evaluations, about 0.1 s each
TINY = {
    "campaign": {"name": "tiny", "description": "test campaign",
                 "problems": ["slider-crank-velocity", "four-bar-combined"],
                 "algorithms": ["GA", "PSO", "AC"], "seeds": 4, "seed_start": 1},
    "budget": {"pop_size": 10, "n_evals": 150},
    "statistics": {"success_threshold": 1e-2, "thresholds": [1e-1, 1e-2, 1e-3]},
}

TINY_TOML = """\
[campaign]
name = "{name}"
description = "test campaign"
problems = ["slider-crank-velocity", "four-bar-combined"]
algorithms = ["GA", "PSO", "AC"]
seeds = {seeds}
seed_start = 1

[budget]
pop_size = 10
n_evals = 150

[statistics]
success_threshold = 1e-2
thresholds = [1e-1, 1e-2, 1e-3]
"""


def tiny(**campaign_overrides):
    cfg = copy.deepcopy(TINY)
    cfg["campaign"].update(campaign_overrides)
    return cfg


def write_tiny_toml(path, name="tiny", seeds=4):
    path.write_text(TINY_TOML.format(name=name, seeds=seeds))
    return path


def best_by_key(store_path, campaign):
    """``{(problem, algorithm, seed): (best_f, errors, design, history)}`` of the done runs."""
    from flexmech_problems.campaigns import ResultStore

    with ResultStore(store_path) as st:
        return {(r["problem"], r["algorithm"], r["seed"]): (r["best_f"], r["best_errors"], r["best_x"], r["history"])
                for r in st.runs(campaign)}


def summary_table(campaign, store_path):
    """The statistics table of a campaign without its timings (what must not depend on how it ran)."""
    stats = campaign.statistics(store_path)
    keep = ("n", "best", "median", "mean", "std", "mu", "sigma", "n_success", "evals_mean", "values", "seeds")
    return {(p, a): {k: c[k] for k in keep} for p, ps in stats["problems"].items() for a, c in ps["cells"].items()}


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    """The tiny campaign run serially, uninterrupted: (Campaign, store path)."""
    from flexmech_problems.campaigns import Campaign

    path = tmp_path_factory.mktemp("reference") / "reference.db"
    campaign = Campaign.from_dict(tiny())
    res = campaign.run(path)
    assert res.n_done == len(campaign.runs()) == 24 and res.ok
    return campaign, path
