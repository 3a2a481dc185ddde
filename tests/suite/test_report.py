"""The suite's report sections (regret, success, ECDF, profiles, tests) and its CI campaign."""

import math
from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.campaigns import Campaign
from flexmech_problems.suite import get_instance
from flexmech_problems.campaigns.suite_report import TARGETS, regret, suite_statistics

ROOT = Path(__file__).resolve().parents[2]
NAMES = ["suite-noisy-sc-1pct", "suite-noisy-sc-3pct", "suite-mismatch-sc-model", "suite-mismatch-sc-outside"]


def test_regret_is_relative_where_the_best_known_is_positive_and_absolute_at_zero():
    assert regret(0.11, 0.1) == pytest.approx(0.1)
    assert regret(1e-4, 0.0) == pytest.approx(1e-4)
    assert regret(None, 0.1) == math.inf


def _records(levels):
    """Synthetic campaign rows: algorithm -> final regret per seed; one history point per 10 evals."""
    rows = []
    for p in NAMES:
        f_star = get_instance(p).best_known
        for a, reg in levels.items():
            for seed, r in enumerate(reg, start=1):
                scale = abs(f_star) or 1.0
                f = f_star + r * scale
                hist = {"n_evals": [10, 20, 30], "best_f": [f_star + 10 * abs(r) * scale, f_star + 2 * abs(r) * scale, f]}
                rows.append({"problem": p, "algorithm": a, "seed": seed, "status": "done", "best_f": f,
                             "feasible": 1, "n_evals": 30, "history": hist})
    return rows


def test_statistics_of_separated_algorithms():
    levels = {"GOOD": [1e-7, 2e-7, 5e-7], "MID": [5e-4, 2e-3, 5e-3], "BAD": [0.5, 0.6, 0.7]}
    s = suite_statistics(_records(levels), algorithms=list(levels), problems=NAMES)
    cell = s["instances"][NAMES[0]]["algorithms"]
    assert cell["GOOD"]["median"] == pytest.approx(2e-7, rel=1e-6)
    assert cell["GOOD"]["success"][1e-6] == 1.0 and cell["MID"]["success"][1e-3] == pytest.approx(1 / 3)
    assert cell["BAD"]["success"][TARGETS[0]] == 0.0
    assert all(c["beats"] == 0 for c in cell.values())
    # the ECDF is non-decreasing and orders the algorithms
    for x, y in s["ecdf"].values():
        assert np.all(np.diff(y) >= 0)
    final = {a: y[-1] for a, (x, y) in s["ecdf"].items()}
    assert final["GOOD"] > final["MID"] > final["BAD"]
    assert s["friedman"]["mean_ranks"]["GOOD"] == 1.0 and s["friedman"]["mean_ranks"]["BAD"] == 3.0
    assert s["friedman"]["p"] < 0.05
    # performance profile: GOOD is the best on every instance it solved at 1e-3
    assert s["profile"]["GOOD"][1][0] == 1.0


def test_a_run_below_the_best_known_value_is_flagged():
    levels = {"A": [1e-3, 1e-3], "B": [-1e-6, 1e-2]}
    s = suite_statistics(_records(levels), algorithms=list(levels), problems=NAMES[:1])
    assert s["instances"][NAMES[0]]["algorithms"]["B"]["beats"] == 1


def test_suite_ci_campaign_writes_the_suite_sections(tmp_path):
    camp = Campaign.from_toml(ROOT / "studies" / "suite-ci.toml")
    assert len(camp.runs()) == 3 * 10 * 2
    store = tmp_path / "suite-ci.db"
    camp.run(store, workers=1)
    camp.report(store, tmp_path / "report")
    text = (tmp_path / "report" / "report.md").read_text()
    for heading in ("## Benchmark suite: regret against best-known values",
                    "## Benchmark suite: runtime ECDF and performance profiles",
                    "## Benchmark suite: Friedman and Holm-corrected pairwise tests"):
        assert heading in text
    assert "`suite-noisy-sc-3pct@1`" in text
    assert (tmp_path / "report" / "figures" / "suite_ecdf.png").stat().st_size > 10_000
    rows = camp.records(store)
    assert {r["algorithm"] for r in rows} == {"GA", "SA", "DE", "PSO", "ICA", "ABC", "AC", "CMAES", "TPE", "OPTUNA-CMAES"}
    assert all(r["status"] == "done" for r in rows)
    # equal budgets: every run stops within one generation of the 60 evaluations
    assert all(60 <= r["n_evals"] <= 60 + 2 * 10 for r in rows), sorted({(r["algorithm"], r["n_evals"]) for r in rows})


def test_optuna_samplers_are_reproducible_and_spend_the_budget():
    from pymoo.optimize import minimize

    from flexmech_problems.suite import suite_algorithm

    problem = get_instance("suite-noisy-sc-3pct").problem
    for name in ("TPE", "OPTUNA-CMAES"):
        runs = [minimize(problem, suite_algorithm(name, pop_size=8), ("n_evals", 40), seed=3) for _ in range(2)]
        assert runs[0].algorithm.evaluator.n_eval == 40
        np.testing.assert_array_equal(runs[0].X, runs[1].X)


def test_campaign_configs_name_the_suite_algorithms():
    from flexmech_problems.campaigns import CampaignConfigError

    cfg = {"campaign": {"name": "x", "problems": ["suite-noisy-sc-3pct"], "algorithms": ["tpe", "CMAES"], "seeds": 1},
           "budget": {"pop_size": 10, "n_evals": 20}}
    assert Campaign.from_dict(cfg).algorithms == ["TPE", "CMAES"]
    cfg["campaign"]["algorithms"] = ["TPEE"]
    with pytest.raises(CampaignConfigError, match="unknown or multi-objective algorithm 'TPEE'"):
        Campaign.from_dict(cfg)
    cfg["campaign"]["algorithms"] = ["DE"]
    cfg["campaign"]["problems"] = ["suite-mo-sc-error-mass"]
    with pytest.raises(CampaignConfigError, match="unknown or multi-objective problem"):
        Campaign.from_dict(cfg)
