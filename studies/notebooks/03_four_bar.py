# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 03 · The flexible four-bar synthesis
#
# The paper's four-bar: a rigid crank, a flexible coupler and follower (aluminium,
# 1.5 mm × 24 mm), four lengths to find in the Table III box so that the midpoint paths of the
# three moving links and the midpoint deflections of the two flexible ones match those of the
# Table I design (285, 100, 250, 250 mm). Eq. (30) sums the five errors; Eq. (31) (the crank
# turns fully, the linkage assembles) becomes three constraints. We run the seven algorithms,
# plot the paths and deflections of their optima against the target, and compare with the
# paper's Table AV.
#
# Small budget by default (population 20, 600 evaluations a run); `FLEXMECH_FULL=1` uses the
# paper's (population 50, 12,500 evaluations).

# %% tags=["parameters"]
import os

FULL = os.environ.get("FLEXMECH_FULL", "0") == "1"
POP = 50 if FULL else 20
N_EVALS = 12_500 if FULL else 600
SEED = 1
ALGORITHMS = ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"]

# %%
import sys
import time

import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.data import paper_tables
from flexmech_problems.mechanics import four_bar_assembly
from flexmech_problems.plotting import algorithm_color
from flexmech_problems.campaigns import BestSoFar
from flexmech_problems.campaigns.paper_rows import paper_row_errors


def show(fig, name):
    """Display a figure under Jupyter, save it as FLEXMECH_FIGURES/NAME.png if that is set, close it."""
    if "ipykernel" in sys.modules:
        from IPython.display import display

        display(fig)
    if os.environ.get("FLEXMECH_FIGURES"):
        os.makedirs(os.environ["FLEXMECH_FIGURES"], exist_ok=True)
        fig.savefig(os.path.join(os.environ["FLEXMECH_FIGURES"], f"{name}.png"), dpi=150)
    plt.close(fig)


def table(headers, rows):
    """Print a Markdown table."""
    print("| " + " | ".join(headers) + " |")
    print("|" + "---|" * len(headers))
    for row in rows:
        print("| " + " | ".join(str(c) for c in row) + " |")


# %% [markdown]
# ## The problem and its box
#
# Many designs of the Table III box do not assemble for a whole crank turn (Eq. 31). The
# problem gives them a large, finite error (10³ per term) and a violated constraint, so every
# algorithm handles them by feasibility first.

# %%
problem = fm.get_problem("four-bar-combined")
print(problem.variables, "box:", {n: (float(lo), float(hi)) for n, lo, hi in zip(problem.variables, problem.xl, problem.xu)})
print("error terms:", problem.error_names)
print("constraints:", problem.constraint_names)
rng = np.random.default_rng(0)
sample = problem.xl + rng.random((20_000, 4)) * (problem.xu - problem.xl)
ok, _ = four_bar_assembly(*sample.T)
print(f"share of the box that assembles (20,000 uniform samples): {ok.mean():.1%}")

# %% [markdown]
# ## The syntheses

# %%
runs = {}
t0 = time.perf_counter()
for name in ALGORITHMS:
    cb = BestSoFar()
    res = minimize(problem, fm.get_algorithm(name, pop_size=POP), ("n_eval", N_EVALS), seed=SEED, callback=cb)
    E = problem.evaluate(res.X[None, :], return_values_of=["E"])[0]
    runs[name] = {"x": res.X, "f": float(res.F[0]), "errors": dict(zip(problem.error_names, E)),
                  "n_eval": res.algorithm.evaluator.n_eval, "history": cb.history()}
print(f"{len(runs)} runs in {time.perf_counter() - t0:.1f} s")
table(["algorithm", "Eq. 30 error", "evaluations", *problem.variables],
      [[n, f"{runs[n]['f']:.3g}", runs[n]["n_eval"], *(f"{v:.2f}" for v in runs[n]["x"])] for n in ALGORITHMS])

# %% [markdown]
# ## Midpoint paths
#
# The crank, coupler and follower midpoints of each optimum against the target's (lengths in
# mm). The paths overlap at this scale; the deflections below show what separates them.

# %%
X = np.array([runs[n]["x"] for n in ALGORITHMS])
r = problem.responses(X)
target = problem.target.on_grid(problem.t)
fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
for ax, key in zip(axes, ["crank_midpoint", "coupler_midpoint", "follower_midpoint"]):
    for i, n in enumerate(ALGORITHMS):
        ax.plot(1e3 * r[key][i, :, 0], 1e3 * r[key][i, :, 1], color=algorithm_color(n), lw=1.2, label=n)
    ax.plot(1e3 * target[key][:, 0], 1e3 * target[key][:, 1], "k--", lw=1.4, label="target")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(key.replace("_", " "), fontsize=10)
    ax.set_xlabel("x [mm]")
axes[0].set_ylabel("y [mm]")
axes[-1].legend(fontsize=7, ncols=2)
fig.tight_layout()
show(fig, "03_paths")

# %% [markdown]
# ## Midpoint deflections of the flexible links

# %%
fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
for ax, key in zip(axes, ["coupler_midpoint_deflection", "follower_midpoint_deflection"]):
    for i, n in enumerate(ALGORITHMS):
        ax.plot(r.t, 1e3 * r[key][i], color=algorithm_color(n), lw=1.1, label=n)
    ax.plot(problem.t, 1e3 * target[key], "k--", lw=1.4, label="target")
    ax.set_ylabel(key.split("_")[0] + " deflection [mm]")
    ax.grid(True, alpha=0.3)
axes[-1].set_xlabel("t [s]")
axes[0].legend(fontsize=7, ncols=4)
fig.tight_layout()
show(fig, "03_deflections")

# %% [markdown]
# ## Error evolution

# %%
fig, ax = plt.subplots(figsize=(6, 3.2))
for n in ALGORITHMS:
    h = runs[n]["history"]
    best = np.array([np.nan if b is None else max(b, 1e-16) for b in h["best_f"]])
    ax.step(h["n_evals"], best, where="post", color=algorithm_color(n), label=n, lw=1.3)
ax.set_yscale("log")
ax.set_xlabel("evaluations")
ax.set_ylabel("best Eq. 30 error so far")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7, ncols=2)
fig.tight_layout()
show(fig, "03_error_evolution")

# %% [markdown]
# ## Beside the paper's Table AV
#
# The paper's error of its chosen run and our error of the design it prints for each algorithm
# (`flexmech_problems.campaigns.paper_rows`, `docs/paper_agreement.md`). Only the SA row is
# reproduced; the other printed designs give *smaller* errors than the table reports
# (`docs/differences.md`), so the table's ranking of the algorithms is not supported by its own
# designs.

# %%
paper = paper_tables()["table_AV_four_bar_combined_synthesis"]
cols = paper["columns"]
printed = {row["algorithm"]: row for row in paper_row_errors("table_AV_four_bar_combined_synthesis")}
table(["algorithm", "our best (this run)", "paper error", "our error of the paper's design", "ours / paper",
       "paper's design l1, l2, l3, l4"],
      [[n, f"{runs[n]['f']:.3g}", f"{paper['rows'][n][cols.index('error')]:.3g}",
        f"{printed[n]['our_error']:.3g}", f"{printed[n]['ratio']:.3g}",
        ", ".join(f"{v:.1f}" for v in printed[n]["design"])] for n in ALGORITHMS])

print("\nevery error term of our optima")
table(["algorithm", *problem.error_names],
      [[n, *(f"{v:.3g}" for v in runs[n]["errors"].values())] for n in ALGORITHMS])
