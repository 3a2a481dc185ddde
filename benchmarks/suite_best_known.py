"""Regenerate the benchmark suite's best-known values: flexmech_problems/data/suite_best_known.json.

For every single-objective instance: DE, PSO (pymoo), AC (ours) at 12,500 evaluations and
population 50 with seeds 1-3, pymoo's CMA-ES (with restarts) with seeds 1-2 (one seed of each on
the four costly instances, COSTLY), then a local
polish (scipy SLSQP, the box normalised, constraints kept) of the best design; the best of all is
stored with its recipe (algorithm, seed, evaluations, polish), the final objective of every run
(the non-degeneracy table of docs/suite.md reads them) and the package versions. The paper's
instances have the exact optimum 0 (the target design lies in the box); it is stored as such.
Multi-objective instances: NSGA-II (population 100, 10,000 evaluations, seeds 1-2) merged, the
non-dominated feasible front, reference point 1.1 x its nadir and its hypervolume.

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/suite_best_known.py --workers 2

(about 5 minutes of CPU on the 2-core development machine; ``--only NAME`` for one instance).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

SEEDS = {"DE": (1, 2, 3), "PSO": (1, 2, 3), "AC": (1, 2, 3), "CMAES": (1, 2)}
#: the costly instances (1.5-20 s per run on the development machine) get one seed of each: the
#: compute of the whole script stays near 5 minutes of CPU; the polish does the rest
COSTLY = ("suite-design-sc-error", "suite-design-sc-lightest", "suite-scalable-taper-8", "suite-scalable-taper-16")
COSTLY_SEEDS = {"DE": (1,), "PSO": (1,), "AC": (1,), "CMAES": (1,)}
N_EVALS = 12_500
POP_SIZE = 50
MO_SEEDS, MO_EVALS, MO_POP = (1, 2), 10_000, 100
OUT = Path(__file__).resolve().parents[1] / "flexmech_problems" / "data" / "suite_best_known.json"


def _run(task):
    name, alg, seed = task
    import flexmech_problems as fm
    from flexmech_problems.suite._best_known import run_algorithm

    t0 = time.process_time()
    out = run_algorithm(fm.get_problem(name), alg, seed=seed, n_evals=N_EVALS, pop_size=POP_SIZE)
    out["cpu_s"] = time.process_time() - t0
    out["instance"] = name
    return out


def _front(name):
    import flexmech_problems as fm
    from flexmech_problems.suite._best_known import reference_front

    t0 = time.process_time()
    out = reference_front(fm.get_problem(name), seeds=MO_SEEDS, n_evals=MO_EVALS, pop_size=MO_POP)
    out["cpu_s"] = time.process_time() - t0
    out["instance"] = name
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", action="append", help="instance name (repeatable); default: all")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)

    import flexmech_problems as fm
    from flexmech_problems.campaigns.runner import package_versions
    from flexmech_problems.suite._best_known import feasible_best, polish

    suite = [i for i in fm.benchmark_suite() if not args.only or i.name in args.only]
    data = json.loads(args.out.read_text()) if args.out.exists() else {"instances": {}}
    data.update({"suite_version": fm.suite.SUITE_VERSION, "script": "benchmarks/suite_best_known.py",
                 "versions": package_versions(), "date": time.strftime("%Y-%m-%d")})
    single = [i for i in suite if i.n_obj == 1 and i.category != "paper"]
    multi = [i for i in suite if i.n_obj > 1]
    tasks = [(i.name, a, s) for i in single for a, seeds in (COSTLY_SEEDS if i.name in COSTLY else SEEDS).items()
             for s in seeds]
    # the costly runs first, so that the two workers end together
    tasks.sort(key=lambda t: t[0] not in COSTLY)
    t0 = time.time()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        runs = list(pool.map(_run, tasks))
        fronts = list(pool.map(_front, [i.name for i in multi]))
    for inst in suite:
        entry = {"version": inst.version, "category": inst.category, "n_var": inst.n_var}
        if inst.category == "paper":
            f, x = feasible_best(inst.problem, inst.problem.target.design[None])
            entry.update(f=f, x=x.tolist(), method="analytic: the target design lies in the box and reproduces "
                         "its own responses (error exactly 0)", recipe=None, runs=[])
        elif inst.n_obj == 1:
            mine = [r for r in runs if r["instance"] == inst.name]
            ok = [r for r in mine if r["f"] is not None]
            if not ok:
                print(f"{inst.name}: no run found a feasible design; not stored", flush=True)
                continue
            best = min(ok, key=lambda r: r["f"])
            f_pol, x_pol, n_pol = polish(inst.problem, best["x"])
            polished = f_pol < best["f"]
            entry.update(
                f=float(f_pol if polished else best["f"]), x=list(map(float, x_pol if polished else best["x"])),
                method=f"{best['algorithm']} seed {best['seed']}, {best['n_evals']} evaluations"
                       + (f", then SLSQP polish ({n_pol} evaluations)" if polished else " (SLSQP polish did not improve it)"),
                recipe={"algorithm": best["algorithm"], "seed": best["seed"], "n_evals": N_EVALS, "pop_size": POP_SIZE,
                        "polish": bool(polished)},
                evaluations=int(sum(r["n_evals"] for r in mine) + n_pol),
                runs=[{k: r[k] for k in ("algorithm", "seed", "n_evals", "f", "cpu_s")} for r in mine])
        else:
            fr = next(r for r in fronts if r["instance"] == inst.name)
            entry.update(front=fr["front"], ref_point=fr["ref_point"], hypervolume=fr["hypervolume"],
                         method=f"NSGA-II, population {MO_POP}, {MO_EVALS} evaluations, seeds {list(MO_SEEDS)}, merged "
                                "non-dominated feasible front; reference point 1.1 x its nadir",
                         cpu_s=fr["cpu_s"])
        data["instances"][inst.name] = entry
        print(f"{inst.name:28s} {entry.get('f', entry.get('hypervolume'))!r:>24s}  {entry['method']}", flush=True)
    data["wall_s_last_run"] = round(time.time() - t0, 1)
    args.out.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {args.out} ({time.time() - t0:.0f} s wall)")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    sys.exit(main())
