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
# # 02 · The paper's slider-crank syntheses with its seven algorithms
#
# The velocity (Eq. 27), displacement (Eq. 28) and combined (Eq. 29) syntheses of the flexible
# slider-crank, each solved by the paper's seven techniques (GA, SA, DE, PSO from pymoo; ICA, ABC
# and ACO_R, "AC", from this package) at equal numbers of evaluations. The problems are the
# paper's benchmark as `fm.get_problem` configures it: Table I target, Table II box, the
# paper's linear model (two dyads, kinematic slider, no geometric stiffness). We plot the
# optima's responses against the target and the error evolution, and put our errors beside the
# paper's Tables AII-AIV.
#
# The default budget is small (population 20, 500 evaluations per run) so that the notebook runs
# in seconds; `FLEXMECH_FULL=1` uses the paper's (population 50, 250 generations: 12,500
# evaluations). One seed only: the paper's statistics over 100 runs are what
# `flexmech campaign studies/paper.toml` computes (`docs/campaigns.md`).

# %% tags=["parameters"]
import os

FULL = os.environ.get("FLEXMECH_FULL", "0") == "1"
POP = 50 if FULL else 20
N_EVALS = 12_500 if FULL else 500               # per run, every algorithm alike
SEED = 1
ALGORITHMS = ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"]
SYNTHESES = ["velocity", "displacement", "combined"]

# %%
import sys
import time

import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.data import paper_tables
from flexmech_problems.plotting import algorithm_color, response_figure
from flexmech_problems.campaigns import BestSoFar
from flexmech_problems.campaigns.paper_rows import paper_row_errors
from flexmech_problems.synthesis import SLIDER_CRANK_RESPONSES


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
# ## The problems
#
# `get_problem` returns a vectorised pymoo problem: `F` is the synthesis error, `G <= 0` the
# constraint `l2 / l3 - 1` (Eq. 25), and `out["E"]` every error term (displacement, velocity,
# acceleration), readable from a result as `res.pop.get("E")`.

# %%
problems = {s: fm.get_problem(f"slider-crank-{s}") for s in SYNTHESES}
p = problems["combined"]
print(p.variables, p.units)
print("box:", {n: (float(lo), float(hi)) for n, lo, hi in zip(p.variables, p.xl, p.xu)})
print("weights (Eq. 29):", p.weights, "| error terms:", p.error_names, "| constraints:", p.constraint_names)
print(p.describe(p.target.design))          # the Table I design: every error is 0

# %% [markdown]
# ## The syntheses
#
# `fm.get_algorithm(name, pop_size=POP)` sizes every algorithm so that a generation costs about
# `POP` evaluations; the runs stop after `N_EVALS` evaluations (pymoo checks between
# generations, so a run may overshoot by less than one). `BestSoFar` records the best feasible
# error after each generation.

# %%
runs = {}
t0 = time.perf_counter()
for s, problem in problems.items():
    for name in ALGORITHMS:
        cb = BestSoFar()
        res = minimize(problem, fm.get_algorithm(name, pop_size=POP), ("n_eval", N_EVALS), seed=SEED,
                       callback=cb)
        E = problem.evaluate(res.X[None, :], return_values_of=["E"])[0]
        runs[s, name] = {"x": res.X, "f": float(res.F[0]), "errors": dict(zip(problem.error_names, E)),
                         "n_eval": res.algorithm.evaluator.n_eval, "history": cb.history()}
print(f"{len(runs)} runs in {time.perf_counter() - t0:.1f} s")

# %%
for s in SYNTHESES:
    print(f"\n{s} synthesis, best error of each algorithm (seed {SEED}, {N_EVALS} evaluations)")
    table(["algorithm", "error", "evaluations", "l2", "l3", "rho", "E", "h", "a"],
          [[n, f"{runs[s, n]['f']:.3g}", runs[s, n]["n_eval"], *(f"{v:.5g}" for v in runs[s, n]["x"])]
           for n in ALGORITHMS])

# %% [markdown]
# ## Responses against the target
#
# `fm.plotting.response_figure` draws each optimum's response with, below, its difference from
# the target (at the response's scale the curves overlap). For each synthesis, the response it
# matches (the combined synthesis: the rod deflection, its hardest term).

# %%
shown = {"velocity": "velocity", "displacement": "displacement", "combined": "displacement"}
for s in SYNTHESES:
    problem = problems[s]
    spec = SLIDER_CRANK_RESPONSES[shown[s]]
    X = np.array([runs[s, n]["x"] for n in ALGORITHMS])
    r = problem.responses(X)
    curves = {f"{n} ({runs[s, n]['f']:.2g})": (r.t, r[spec.key][i]) for i, n in enumerate(ALGORITHMS)}
    fig = response_figure(spec, curves, target=(problem.t, problem.target.on_grid(problem.t)[spec.key]),
                          title=f"{s} synthesis: {spec.label}")
    fig.set_size_inches(7, 5)
    show(fig, f"02_{s}_response")

# %% [markdown]
# ## Error evolution
#
# Best feasible error against evaluations (the paper's Figs. 12, 19, 24 plot it against
# generations; with equal evaluations the algorithms compare at equal cost). An error of
# exactly 0 is drawn at 10⁻¹⁶.

# %%
fig, axes = plt.subplots(1, len(SYNTHESES), figsize=(4 * len(SYNTHESES), 3.2), sharey=False)
for ax, s in zip(np.atleast_1d(axes), SYNTHESES):
    for n in ALGORITHMS:
        h = runs[s, n]["history"]
        best = np.array([np.nan if b is None else max(b, 1e-16) for b in h["best_f"]])
        ax.step(h["n_evals"], best, where="post", color=algorithm_color(n), label=n, lw=1.3)
    ax.set_yscale("log")
    ax.set_xlabel("evaluations")
    ax.set_title(f"{s} synthesis", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
np.atleast_1d(axes)[0].set_ylabel("best error so far")
np.atleast_1d(axes)[-1].legend(fontsize=7, ncols=2)
fig.tight_layout()
show(fig, "02_error_evolution")

# %% [markdown]
# ## Our numbers beside the paper's tables
#
# For each algorithm: our best error in this run; the paper's error of its chosen run and its
# mean over 100 runs (μ, Tables AII-AIV, population 50 × 250 generations); and our error of the
# design the paper prints for that algorithm (`flexmech_problems.campaigns.paper_rows`, the
# comparison of `docs/paper_agreement.md`). With the small default budget most of our errors
# are larger than the paper's; `FLEXMECH_FULL=1` runs the paper's budget. What we conclude about
# the tables (some printed designs do not give the printed errors) is in
# `docs/differences.md`.

# %%
table_of = {"velocity": "table_AII_velocity_synthesis", "displacement": "table_AIII_displacement_synthesis",
            "combined": "table_AIV_combined_synthesis"}
for s in SYNTHESES:
    key = table_of[s]
    paper = paper_tables()[key]
    cols = paper["columns"]
    printed = {row["algorithm"]: row for row in paper_row_errors(key)}
    print(f"\n{key} ({s} synthesis)")
    table(["algorithm", "our best (this run)", "paper error", "paper mu (100 runs)",
           "our error of the paper's design", "ours / paper"],
          [[n, f"{runs[s, n]['f']:.3g}", f"{paper['rows'][n][cols.index('error')]:.3g}",
            f"{paper['rows'][n][cols.index('mu')]:.3g}", f"{printed[n]['our_error']:.3g}",
            f"{printed[n]['ratio']:.3g}"] for n in ALGORITHMS])

# %% [markdown]
# ## The other error terms of each optimum
#
# A velocity synthesis matches the slider's kinematics, which depend only on `l2` and `l3`; the
# rod's material and section stay free, so its deflection error is left to chance. The paper's
# Table IV rates the responses of its velocity-synthesis optima in words (printed first).

# %%
words = paper_tables()["qualitative_tables"]["table_IV_velocity_synthesis"]
print("paper's Table IV (velocity synthesis), columns", words["columns"])
for n in ALGORITHMS:
    print(f"  {n:4s}", ", ".join(words[n]))
for s in SYNTHESES:
    print(f"\n{s} synthesis: every error term of each optimum")
    table(["algorithm", *problems[s].error_names],
          [[n, *(f"{v:.3g}" for v in runs[s, n]["errors"].values())] for n in ALGORITHMS])
