"""Print the tables of docs/suite.md from the stored data (no new runs).

Reads flexmech_problems/data/suite_best_known.json (written by benchmarks/suite_best_known.py)
and studies/suite/statistics.json (written by `flexmech campaign studies/suite.toml`):

    python benchmarks/suite_tables.py

prints the instance table (best-known value and how it was found), the non-degeneracy table at
12,500 evaluations (the long runs of DE, PSO and AC) and the measured difficulty at the campaign's
budget (best median regret, success rates).
"""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    import flexmech_problems as fm

    stats_path = ROOT / "studies" / "suite" / "statistics.json"
    stats = json.loads(stats_path.read_text())["suite"] if stats_path.exists() else {"instances": {}}
    print("| instance | category | n_var | best known | found by |")
    print("|---|---|---|---|---|")
    for inst in fm.benchmark_suite():
        e = inst.provenance() or {}
        bk = inst.best_known
        if inst.n_obj == 1:
            val = f"{bk:.10g}" if bk is not None else "–"
        else:
            val = f"front of {len(bk['front'])} points, HV {bk['hypervolume']:.6g}" if bk else "–"
        print(f"| `{inst.id}` | {inst.category} | {inst.n_var} | {val} | {e.get('method', '–')} |")
    print()
    print("Non-degeneracy at 12,500 evaluations (population 50): runs of DE, PSO and AC that reach regret <= 1e-6")
    print()
    print("| instance | DE | PSO | AC | all reach 1e-6 |")
    print("|---|---|---|---|---|")
    n_sep = n_all = 0
    for inst in fm.benchmark_suite():
        if inst.n_obj != 1 or inst.category == "paper":
            continue
        e = inst.provenance()
        f_star, s = e["f"], abs(e["f"]) or 1.0
        cells, every = [], True
        for a in ("DE", "PSO", "AC"):
            runs = [r for r in e["runs"] if r["algorithm"] == a]
            ok = [r["f"] is not None and (r["f"] - f_star) / s <= 1e-6 for r in runs]
            every &= all(ok)
            best = min((r["f"] - f_star) / s for r in runs if r["f"] is not None) if any(r["f"] is not None for r in runs) else None
            cells.append(f"{sum(ok)}/{len(ok)} (best regret {best:.2g})" if best is not None else f"0/{len(ok)} (none feasible)")
        n_all += 1
        n_sep += not every
        print(f"| `{inst.name}` | " + " | ".join(cells) + f" | {'yes' if every else 'no'} |")
    print(f"\n{n_sep} of {n_all} non-paper single-objective instances separate DE, PSO and AC at 12,500 evaluations.\n")
    if stats["instances"]:
        targets = stats["targets"]
        print("| instance | best algorithm (median regret) | worst algorithm (median regret) | "
              + " | ".join(f"runs <= {t:g}" for t in targets) + " |")
        print("|---|---|---|" + "---|" * len(targets))
        for name, e in stats["instances"].items():
            cells = e["algorithms"]
            best = min(cells, key=lambda a: cells[a]["median"])
            worst = max(cells, key=lambda a: cells[a]["median"])
            rates = [sum(c["success"][str(t)] * c["n"] for c in cells.values()) / sum(c["n"] for c in cells.values())
                     for t in targets]
            med = lambda a: "no feasible" if cells[a]["median"] >= 1e29 else f"{cells[a]['median']:.3g}"  # noqa: E731
            print(f"| `{name}` | {best} ({med(best)}) | {worst} ({med(worst)}) | "
                  + " | ".join(f"{r:.2f}" for r in rates) + " |")
        fr = stats["friedman"]
        ranks = sorted(fr["mean_ranks"].items(), key=lambda kv: kv[1])
        print(f"\nFriedman p = {fr['p']:.3g} over {fr['n_blocks']} instances; mean ranks: "
              + ", ".join(f"{a} {r:.2f}" for a, r in ranks))


if __name__ == "__main__":
    main()
