"""The suite's sections of a campaign report: regret, success, runtime ECDF, profiles, tests.

Regret of a run: ``(f - f*) / s`` with ``f*`` the instance's best-known value and ``s = |f*|``
(relative regret) or 1 where ``f* = 0`` (the paper's instances: absolute); a run that found no
feasible design has infinite regret. Targets: :data:`TARGETS` (relative regret).
"""

from __future__ import annotations

import math

import numpy as np

from ..suite import get_instance

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from pathlib import Path
    from typing import Any

__all__ = ["TARGETS", "regret", "suite_statistics", "suite_sections", "BEAT_TOLERANCE"]

#: regret targets of the success rates and of the runtime ECDF
TARGETS = (1e-1, 1e-2, 1e-3, 1e-4, 1e-6)
#: a run "beats" a best-known value when its f is below f* by more than this, relative
BEAT_TOLERANCE = 1e-9
#: regret standing for "no feasible design found" in rank-based tests (ranks it last)
_WORST = 1e30


def _scale(f_star):
    return abs(f_star) if f_star != 0 else 1.0


def regret(f: float | None, f_star: float) -> float:
    """``(f - f*) / s`` (see the module notes); ``inf`` for ``f`` None (no feasible design)."""
    if f is None or not math.isfinite(f):
        return math.inf
    return (float(f) - f_star) / _scale(f_star)


def _runtime(history, f_star, target):
    """Evaluations at which the best feasible f first reached regret <= target, or None."""
    for n, f in zip(history["n_evals"], history["best_f"]):
        if f is not None and regret(f, f_star) <= target:
            return int(n)
    return None


def suite_statistics(records: Sequence[Mapping[str, Any]], *, algorithms: Sequence[str],
                     problems: Sequence[str]) -> dict[str, Any]:
    """Per-instance regret statistics and the suite-wide comparison of ``records`` (campaign rows).

    Returns a dict: ``instances`` {problem: {n_var, f_star, algorithms: {alg: {n, median, q1, q3,
    success: {target: rate}, beats: count}}}}, ``ecdf`` {alg: (x = evaluations / n_var, fraction)},
    ``profile`` {alg: (tau, fraction)} of the expected runtime at regret 1e-3, ``friedman`` and
    ``pairwise`` (instances as blocks, median regret per cell), ``max_evals_per_dim``.
    """
    from .stats import friedman, pairwise_wilcoxon

    out: dict[str, Any] = {"instances": {}, "targets": list(TARGETS)}
    done = [r for r in records if r.get("status") == "done"]
    per_block: dict[str, dict[str, float]] = {a: {} for a in algorithms}
    runtimes: dict[str, list] = {a: [] for a in algorithms}  # (evals/n_var or None, budget/n_var)
    ert: dict[str, dict[str, float]] = {a: {} for a in algorithms}
    for p in problems:
        inst = get_instance(p)
        f_star = inst.best_known
        if f_star is None:
            continue
        n_var = inst.n_var
        entry = {"n_var": n_var, "f_star": f_star, "category": inst.category, "algorithms": {}}
        for a in algorithms:
            rows = [r for r in done if r["problem"] == p and r["algorithm"] == a]
            if not rows:
                continue
            reg = np.array([regret(r["best_f"] if r.get("feasible") else None, f_star) for r in rows])
            fin = np.where(np.isfinite(reg), reg, _WORST)
            q1, med, q3 = (float(v) for v in np.quantile(fin, [0.25, 0.5, 0.75]))
            entry["algorithms"][a] = {
                "n": len(rows), "median": med, "q1": q1, "q3": q3,
                "success": {t: float(np.mean(reg <= t)) for t in TARGETS},
                "beats": int(np.sum(reg < -BEAT_TOLERANCE)),
                "min_regret": float(np.min(fin)),
            }
            per_block[a][p] = med
            for t in TARGETS:
                for r in rows:
                    rt = _runtime(r["history"], f_star, t)
                    runtimes[a].append((None if rt is None else rt / n_var, r["n_evals"] / n_var))
            # expected runtime at regret 1e-3 (COCO's ERT: evaluations of all runs / successes)
            rts = [_runtime(r["history"], f_star, 1e-3) for r in rows]
            succ = [x for x in rts if x is not None]
            spent = sum(x if x is not None else r["n_evals"] for x, r in zip(rts, rows))
            ert[a][p] = spent / len(succ) if succ else math.inf
        out["instances"][p] = entry
    # runtime ECDF: fraction of (instance, target, run) triples solved by x evaluations / n_var
    xmax = max((b for a in algorithms for _, b in runtimes[a]), default=1.0)
    grid = np.geomspace(1.0, xmax, 60)
    out["ecdf"] = {a: (grid.tolist(), [float(np.mean([rt is not None and rt <= x for rt, _ in runtimes[a]]))
                                       if runtimes[a] else 0.0 for x in grid]) for a in algorithms}
    out["max_evals_per_dim"] = float(xmax)
    # performance profile of the ERT at 1e-3 over the instances some algorithm solved
    solved = [p for p in out["instances"] if any(math.isfinite(ert[a].get(p, math.inf)) for a in algorithms)]
    taus = np.geomspace(1.0, 1e3, 60)
    prof = {}
    for a in algorithms:
        ratios = [ert[a].get(p, math.inf) / min(ert[b].get(p, math.inf) for b in algorithms) for p in solved]
        prof[a] = (taus.tolist(), [float(np.mean([r <= t for r in ratios])) if ratios else 0.0 for t in taus])
    out["profile"] = prof
    out["profile_instances"] = solved
    out["ert"] = ert
    blocks = {a: {p: v for p, v in per_block[a].items()} for a in algorithms if per_block[a]}
    out["friedman"] = friedman(blocks)
    out["pairwise"] = pairwise_wilcoxon(blocks)
    return out


def _g(v):
    if v is None:
        return "–"
    if isinstance(v, float) and not math.isfinite(v):
        return "inf"
    if v >= _WORST:
        return "no feasible"
    return f"{v:.3g}"


def _table(headers, rows):
    out = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def suite_sections(records: Sequence[Mapping[str, Any]], *, algorithms: Sequence[str], problems: Sequence[str],
                   fig_dir: Path | None) -> tuple[list[str], dict[str, Any]]:
    """Markdown lines of the suite's report sections and their statistics; figures into
    ``fig_dir`` (``suite_ecdf.png``, ``suite_profile.png``) unless it is None."""
    s = suite_statistics(records, algorithms=algorithms, problems=problems)
    L = ["## Benchmark suite: regret against best-known values", ""]
    L += ["Regret `(f - f*) / |f*|` (absolute where `f* = 0`, the paper's instances), `f*` the stored best-known "
          "value (`data/suite_best_known.json`, `docs/suite.md`); a run with no feasible design has infinite "
          "regret (shown as 'no feasible'). Per instance: median and quartiles of the final regret over the "
          "seeds and the success rate (fraction of runs with regret <= target).", ""]
    heads = ["algorithm", "median", "Q1", "Q3"] + [f"<= {t:g}" for t in TARGETS]
    beaten = []
    for p, e in s["instances"].items():
        inst = get_instance(p)
        L += [f"### `{inst.id}` ({e['category']}, n_var = {e['n_var']}, f* = {e['f_star']:.10g})", ""]
        rows = []
        for a, c in e["algorithms"].items():
            rows.append([a, _g(c["median"]), _g(c["q1"]), _g(c["q3"])] + [f"{c['success'][t]:.2f}" for t in TARGETS])
            if c["beats"]:
                beaten.append((p, a, c["beats"], c["min_regret"]))
        L += [_table(heads, rows), ""]
    L += ["### Best-known values", ""]
    if beaten:
        L += ["Runs that beat a best-known value by more than "
              f"{BEAT_TOLERANCE:g} relative (the best-known value must be regenerated):", ""]
        L += [_table(["instance", "algorithm", "runs", "lowest regret"], [[p, a, n, f"{r:.3g}"] for p, a, n, r in beaten]), ""]
    else:
        L += [f"No run beat a best-known value by more than {BEAT_TOLERANCE:g} relative.", ""]
    L += ["## Benchmark suite: runtime ECDF and performance profiles", ""]
    L += [f"Runtime ECDF (COCO-style): the fraction of (instance, target, run) triples whose best feasible "
          f"objective reached regret <= target, for targets {', '.join(f'{t:g}' for t in TARGETS)}, against "
          "evaluations divided by the instance's number of variables. Performance profile (Dolan-Moré): for each "
          "algorithm the fraction of instances whose expected runtime to regret 1e-3 (evaluations of all runs "
          "divided by the successful ones) is within a factor tau of the best algorithm's; over the "
          f"{len(s['profile_instances'])} instances some algorithm solved to that target.", ""]
    final = {a: v[1][-1] for a, v in s["ecdf"].items()}
    L += [_table(["algorithm", "ECDF at the budget", "profile at tau = 1", "profile at tau = 10"],
                 [[a, f"{final[a]:.3f}", f"{s['profile'][a][1][0]:.2f}",
                   f"{np.interp(1.0, np.log10(s['profile'][a][0]), s['profile'][a][1]):.2f}"]
                  for a in sorted(final, key=lambda k: -final[k])]), ""]
    if fig_dir is not None:
        _figures(s, fig_dir)
        L += ["![runtime ECDF](figures/suite_ecdf.png)", "", "![performance profile](figures/suite_profile.png)", ""]
    fr = s["friedman"]
    L += ["## Benchmark suite: Friedman and Holm-corrected pairwise tests", ""]
    L += ["Blocks: the instances; value: each algorithm's median regret on the instance (ranks 1 = best).", ""]
    if fr.get("p") is not None:
        L += [f"Friedman chi^2 = {fr['statistic']:.4g}, p = {fr['p']:.3g} over {fr['n_blocks']} instances.", ""]
    else:
        L += [f"Friedman test not made: {fr.get('reason')}.", ""]
    ranks = sorted(fr.get("mean_ranks", {}).items(), key=lambda kv: kv[1])
    L += [_table(["rank", "algorithm", "mean rank"], [[i + 1, a, f"{r:.2f}"] for i, (a, r) in enumerate(ranks)]), ""]
    sig = [r for r in s["pairwise"] if r.get("better")]
    L += [f"Wilcoxon signed-rank over the instances, Holm-corrected: {len(sig)} of {len(s['pairwise'])} pairs differ "
          "at 0.05.", ""]
    if sig:
        L += [_table(["pair", "better", "p (Holm)"], [[f"{r['a']} vs {r['b']}", r["better"], f"{r['p_holm']:.3g}"]
                                                      for r in sorted(sig, key=lambda r: r["p_holm"])]), ""]
    return L, s


def _figures(s, fig_dir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig_dir.mkdir(parents=True, exist_ok=True)
    styles = ["-", "--", "-.", ":"]
    for key, fname, xlabel, ylabel in (
            ("ecdf", "suite_ecdf.png", "evaluations / n_var", "fraction of (instance, target, run) reached"),
            ("profile", "suite_profile.png", "tau (expected runtime to regret 1e-3 / best)", "fraction of instances")):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i, (a, (x, y)) in enumerate(sorted(s[key].items(), key=lambda kv: -kv[1][1][-1])):
            ax.step(x, y, where="post", label=a, linestyle=styles[i % 4], color=plt.cm.tab10(i % 10))
        ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, ncol=2, loc="upper left" if key == "ecdf" else "lower right")
        ax.set_title("Benchmark suite: runtime ECDF" if key == "ecdf" else "Benchmark suite: performance profile")
        fig.tight_layout()
        fig.savefig(fig_dir / fname, dpi=110)
        plt.close(fig)
