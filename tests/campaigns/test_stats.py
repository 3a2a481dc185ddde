"""Statistics and tests: Holm's correction, Friedman, Wilcoxon, thresholds and representative runs."""

import numpy as np
import pytest
from scipy import stats as st

from flexmech_problems.campaigns.stats import (
    campaign_statistics,
    evaluations_to_reach,
    friedman,
    holm,
    pairwise_wilcoxon,
    qualitative_word,
    representative_run,
)

OPTIONS = {"success_threshold": 0.15, "thresholds": [0.5, 0.15, 0.01], "alpha": 0.05, "representative": "median",
           "qualitative": {"excellent": 3e-4, "moderated": 1e-2}}


def test_holm_matches_the_hand_computed_step_down():
    # sorted 0.005, 0.01, 0.03, 0.04 -> x4, x3, x2, x1 = 0.02, 0.03, 0.06, 0.04 -> monotone 0.02, 0.03, 0.06, 0.06
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]).tolist() == [1.0, 1.0] and holm([]).size == 0
    assert holm([0.2]).tolist() == [0.2]


def test_friedman_and_mean_ranks():
    rng = np.random.default_rng(0)
    per = {a: {s: k + 0.1 * rng.random() for s in range(8)} for k, a in enumerate("ABC")}
    fr = friedman(per)
    ref = st.friedmanchisquare(*[[per[a][s] for s in range(8)] for a in "ABC"])
    assert fr["p"] == pytest.approx(ref.pvalue) and fr["p"] < 0.01 and fr["n_blocks"] == 8
    assert fr["mean_ranks"] == {"A": 1.0, "B": 2.0, "C": 3.0}
    assert friedman({"A": {1: 0.1}, "B": {1: 0.2}})["p"] is None            # two algorithms: no test
    assert friedman({a: {1: 0.5, 2: 0.5} for a in "ABC"})["p"] == 1.0       # all equal


def test_pairwise_wilcoxon_with_holm():
    per = {"A": {s: 0.01 * s for s in range(1, 9)}, "B": {s: 0.01 * s + 1 for s in range(1, 9)},
           "C": {s: 0.01 * s + 1 for s in range(1, 9)}}
    rows = {(r["a"], r["b"]): r for r in pairwise_wilcoxon(per, alpha=0.05)}
    assert rows["A", "B"]["p"] == pytest.approx(2 / 2 ** 8)                  # exact: all 8 differences one way
    assert rows["A", "B"]["p_holm"] == pytest.approx(3 * 2 / 2 ** 8)
    assert rows["A", "B"]["better"] == "A" and rows["A", "C"]["better"] == "A"
    assert rows["B", "C"]["p"] == 1.0 and rows["B", "C"]["better"] is None   # identical runs


def test_words_thresholds_and_representatives():
    assert [qualitative_word(e, 3e-4, 1e-2) for e in (0.0, 2.9e-4, 3e-4, 9e-3, 1e-2, None)] == \
        ["Excellent", "Excellent", "Moderated", "Moderated", "Limited", "Limited"]
    h = {"n_gen": [1, 2, 3], "n_evals": [10, 20, 30], "best_f": [None, 0.2, 0.05]}
    assert evaluations_to_reach(h, 0.5) == 20 and evaluations_to_reach(h, 0.05) == 30
    assert evaluations_to_reach(h, 0.01) is None
    recs = [{"seed": s, "best_f": f} for s, f in [(1, 0.3), (2, 0.1), (3, 0.2), (4, 0.9)]]
    assert representative_run(recs, "median")["seed"] == 3                    # lower median of 4
    assert representative_run(recs, "best")["seed"] == 2
    assert representative_run(recs, "mean")["seed"] == 1                      # mean 0.375


def _rec(alg, seed, f):
    return {"problem": "p", "algorithm": alg, "seed": seed, "best_f": f, "feasible": 1, "n_evals": 30,
            "wall_s": 0.1, "cpu_s": 0.1, "best_x": {"x": f}, "best_errors": {"a": f, "b": 2 * f},
            "history": {"n_gen": [1, 2, 3], "n_evals": [10, 20, 30], "best_f": [1.0, 0.4, f]}}


def test_campaign_statistics_summaries_fit_and_evaluations_to_thresholds():
    vals = {"A": [0.1, 0.2, 0.3, 0.12], "B": [0.6, 0.7, 0.65, 0.8], "C": [0.11, 0.9, 0.13, 0.14]}
    recs = [_rec(a, s + 1, f) for a, fs in vals.items() for s, f in enumerate(fs)]
    out = campaign_statistics(recs, OPTIONS)["problems"]["p"]
    a = out["cells"]["A"]
    mu, sigma = st.norm.fit(vals["A"])
    assert (a["best"], a["median"], a["mu"], a["sigma"]) == (0.1, 0.16, pytest.approx(mu), pytest.approx(sigma))
    assert a["std"] == pytest.approx(np.std(vals["A"], ddof=1))
    assert a["n_success"] == 2 and a["success_rate"] == 0.5                    # 0.1 and 0.12 <= 0.15
    assert a["evals_to"][0.5] == {"n_reached": 4, "median_evals": 20.0, "ert": 20.0}
    assert a["evals_to"][0.15] == {"n_reached": 2, "median_evals": 30.0, "ert": 120 / 2}
    assert a["evals_to"][0.01]["ert"] is None
    assert a["representative"]["seed"] == 4 and a["representative"]["errors"] == {"a": 0.12, "b": 0.24}
    assert out["error_names"] == ["a", "b"]
    assert [r["algorithm"] for r in out["ranking"]][-1] == "B"
