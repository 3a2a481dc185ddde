"""Statistics of a campaign: per (problem, algorithm) summaries and tests between algorithms.

* summaries: best, median, mean, standard deviation (``ddof = 1``), the normal law fitted by
  ``scipy.stats.norm.fit`` (maximum likelihood: ``mu`` = mean, ``sigma`` with ``ddof = 0``, the
  paper's Table A mu and sigma), success rate (best error below the success threshold), and,
  per threshold, the evaluations at which each run first reached it (median over the runs that
  did, and the expected running time ERT = evaluations of all runs / successful runs);
* tests: ``scipy.stats.friedmanchisquare`` across the algorithms with the seeds as blocks, and
  every pair of algorithms by ``scipy.stats.wilcoxon`` (signed-rank, two-sided) on the seeds they
  share, the p-values corrected for multiplicity by Holm's step-down method (:func:`holm`,
  implemented here: SciPy has no multiple-testing correction).

Runs are ranked by their best objective (the error of the problem's synthesis); lower is better.
"""

from __future__ import annotations

import math
import warnings
from itertools import combinations

import numpy as np

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from typing import Any

    import numpy.typing as npt

__all__ = ["campaign_statistics", "cell_statistics", "evaluations_to_reach", "friedman",
           "holm", "pairwise_wilcoxon", "qualitative_word", "representative_run"]

WORDS = ("Excellent", "Moderated", "Limited")


def holm(pvalues: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Holm-Bonferroni adjusted p-values (step-down; monotone; capped at 1).

    For ``m`` p-values sorted ascending ``p(1) <= ... <= p(m)``, the adjusted value of the k-th is
    ``max over j <= k of min(1, (m - j + 1) p(j))``. Rejecting where the adjusted p-value is below
    ``alpha`` controls the family-wise error rate at ``alpha`` for any dependence between tests.
    """
    p = np.asarray(pvalues, dtype=float).reshape(-1)
    m = p.size
    order = np.argsort(p, kind="stable")
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def qualitative_word(error, excellent, moderated) -> str:
    """``"Excellent"`` below ``excellent``, ``"Moderated"`` below ``moderated``, else ``"Limited"``."""
    if error is None or not math.isfinite(error):
        return "Limited"
    return "Excellent" if error < excellent else "Moderated" if error < moderated else "Limited"


def evaluations_to_reach(history, threshold):
    """Evaluations at the first generation whose best feasible error is ``<= threshold`` (None if never)."""
    for n, f in zip(history["n_evals"], history["best_f"]):
        if f is not None and f <= threshold:
            return int(n)
    return None


def representative_run(records, how="median"):
    """The run that stands for a cell: ``"median"`` (the lower median of the best errors),
    ``"mean"`` (nearest the fitted normal mean, the paper's choice) or ``"best"``."""
    if not records:
        return None
    ordered = sorted(records, key=lambda r: (r["best_f"], r["seed"]))
    if how == "best":
        return ordered[0]
    if how == "median":
        return ordered[(len(ordered) - 1) // 2]
    if how == "mean":
        mu = float(np.mean([r["best_f"] for r in ordered]))
        return min(ordered, key=lambda r: (abs(r["best_f"] - mu), r["seed"]))
    raise ValueError(f"representative must be median, mean or best; got {how!r}")


def _success_threshold(options, problem):
    s = options["success_threshold"]
    return float(s.get(problem, 3e-4)) if isinstance(s, dict) else float(s)


def cell_statistics(records, options, problem=None) -> dict:
    """Summary of the done runs of one (problem, algorithm)."""
    from scipy import stats as st

    f = np.array([r["best_f"] for r in records], dtype=float)
    n = f.size
    out: dict[str, Any] = {"n": n, "n_feasible": int(sum(int(r["feasible"]) for r in records))}
    if n == 0:
        return out
    mu, sigma = st.norm.fit(f)
    thr = _success_threshold(options, problem)
    evals = np.array([r["n_evals"] for r in records], dtype=float)
    out.update({
        "best": float(f.min()), "median": float(np.median(f)), "mean": float(f.mean()),
        "std": float(f.std(ddof=1)) if n > 1 else 0.0, "mu": float(mu), "sigma": float(sigma),
        "worst": float(f.max()),
        "success_threshold": thr, "n_success": int((f <= thr).sum()), "success_rate": float((f <= thr).mean()),
        "evals_mean": float(evals.mean()), "evals_min": int(evals.min()), "evals_max": int(evals.max()),
        "wall_s_median": float(np.median([r["wall_s"] for r in records])),
        "cpu_s_median": float(np.median([r["cpu_s"] for r in records])),
        "cpu_s_total": float(np.sum([r["cpu_s"] for r in records])),
        "values": f.tolist(), "seeds": [int(r["seed"]) for r in records],
    })
    reach = {}
    for t in options["thresholds"]:
        hits = [evaluations_to_reach(r["history"], t) for r in records]
        ok = [h for h in hits if h is not None]
        spent = sum(h if h is not None else int(r["n_evals"]) for h, r in zip(hits, records))
        reach[t] = {"n_reached": len(ok), "median_evals": float(np.median(ok)) if ok else None,
                    "ert": spent / len(ok) if ok else None}
    out["evals_to"] = reach
    rep = representative_run(records, options["representative"])
    q = options["qualitative"]
    out["representative"] = {
        "how": options["representative"], "seed": int(rep["seed"]), "best_f": float(rep["best_f"]),
        "errors": dict(rep["best_errors"] or {}), "design": rep["best_x"],
        "words": {k: qualitative_word(v, q["excellent"], q["moderated"]) for k, v in (rep["best_errors"] or {}).items()},
    }
    bestrun = representative_run(records, "best")
    out["best_run"] = {"seed": int(bestrun["seed"]), "errors": dict(bestrun["best_errors"] or {}),
                       "design": bestrun["best_x"]}
    return out


def _blocks(per_alg):
    """Matrix (seeds x algorithms) of best errors over the seeds every algorithm has."""
    algs = list(per_alg)
    common = sorted(set.intersection(*(set(v) for v in per_alg.values()))) if algs else []
    return algs, common, np.array([[per_alg[a][s] for a in algs] for s in common], dtype=float).reshape(len(common), len(algs))


def friedman(per_alg) -> dict:
    """Friedman test across algorithms, the seeds as blocks.

    ``per_alg``: ``{algorithm: {seed: best error}}``. Returns the statistic, p-value, the seeds
    used, and each algorithm's mean rank (1 = best) -- or ``p = None`` with the reason when the
    test cannot be made (fewer than 3 algorithms or 2 shared seeds, or every value equal).
    """
    from scipy import stats as st

    algs, seeds, M = _blocks(per_alg)
    out: dict[str, Any] = {"algorithms": algs, "n_blocks": len(seeds), "statistic": None, "p": None,
                           "mean_ranks": {}}
    if len(seeds):
        ranks = np.vstack([st.rankdata(row) for row in M])
        out["mean_ranks"] = {a: float(r) for a, r in zip(algs, ranks.mean(axis=0))}
    if len(algs) < 3 or len(seeds) < 2:
        out["reason"] = "needs at least 3 algorithms and 2 shared seeds"
        return out
    if np.all(M == M[0, 0]):
        out.update(statistic=0.0, p=1.0, reason="every run has the same error")
        return out
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        res = st.friedmanchisquare(*M.T)
    stat, p = float(res.statistic), float(res.pvalue)
    if not math.isfinite(p):
        out.update(statistic=stat if math.isfinite(stat) else None, p=1.0, reason="degenerate ranks (all ties)")
        return out
    out.update(statistic=stat, p=p)
    return out


def pairwise_wilcoxon(per_alg, alpha=0.05) -> list:
    """Two-sided Wilcoxon signed-rank test of every pair on their shared seeds, Holm-corrected.

    Returns one dict per pair: ``a``, ``b``, ``n`` (shared seeds), ``median_diff`` (median of
    a - b), ``p``, ``p_holm``, and ``better`` (the algorithm with the lower median error when
    ``p_holm < alpha``, else None). Pairs whose differences are all zero get ``p = 1``.
    """
    from scipy import stats as st

    algs = list(per_alg)
    rows = []
    for a, b in combinations(algs, 2):
        seeds = sorted(set(per_alg[a]) & set(per_alg[b]))
        x = np.array([per_alg[a][s] for s in seeds], dtype=float)
        y = np.array([per_alg[b][s] for s in seeds], dtype=float)
        d = x - y
        row = {"a": a, "b": b, "n": len(seeds), "median_diff": float(np.median(d)) if len(d) else None}
        if len(d) == 0 or np.all(d == 0):
            row["p"] = 1.0
        else:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                p = float(st.wilcoxon(x, y, alternative="two-sided").pvalue)
            row["p"] = p if math.isfinite(p) else 1.0
        rows.append(row)
    if rows:
        for row, p in zip(rows, holm([r["p"] for r in rows])):
            row["p_holm"] = float(p)
            if p < alpha:
                ma = float(np.median(list(per_alg[row["a"]].values())))
                mb = float(np.median(list(per_alg[row["b"]].values())))
                row["better"] = row["a"] if ma < mb else row["b"] if mb < ma else (
                    row["a"] if row["median_diff"] < 0 else row["b"])
            else:
                row["better"] = None
    return rows


def campaign_statistics(records: Sequence[Mapping[str, Any]], options: Mapping[str, Any], *,
                        problems: Sequence[str] | None = None,
                        algorithms: Sequence[str] | None = None) -> dict[str, Any]:
    """Everything the report shows, from the done runs ``records`` (dicts from the store).

    Returns ``{"options": ..., "problems": {problem: {"error_names", "cells": {algorithm:
    cell_statistics}, "friedman", "pairwise", "ranking"}}}``; ``ranking`` lists the algorithms
    by Friedman mean rank with, for each, the algorithms it beats after Holm correction.
    """
    problems = problems or sorted({r["problem"] for r in records})
    algorithms = algorithms or sorted({r["algorithm"] for r in records})
    out: dict[str, Any] = {"options": options, "problems": {}}
    for p in problems:
        recs = [r for r in records if r["problem"] == p]
        names = []
        for r in recs:
            for k in (r.get("best_errors") or {}):
                if k not in names:
                    names.append(k)
        cells, per_alg = {}, {}
        for a in algorithms:
            ra = sorted((r for r in recs if r["algorithm"] == a), key=lambda r: r["seed"])
            if not ra:
                continue
            cells[a] = cell_statistics(ra, options, p)
            per_alg[a] = {int(r["seed"]): float(r["best_f"]) for r in ra}
        fr = friedman(per_alg)
        pw = pairwise_wilcoxon(per_alg, options["alpha"])
        order = sorted(per_alg, key=lambda a: (fr["mean_ranks"].get(a, math.inf), cells[a]["median"]))
        ranking = [{"algorithm": a, "mean_rank": fr["mean_ranks"].get(a),
                    "beats": sorted(r["b"] if r["a"] == a else r["a"] for r in pw if r["better"] == a)}
                   for a in order]
        out["problems"][p] = {"error_names": names, "cells": cells, "friedman": fr, "pairwise": pw,
                              "ranking": ranking, "n_runs": len(recs)}
    return out
