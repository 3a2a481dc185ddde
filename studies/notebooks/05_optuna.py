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
# # 05 · The problems from Optuna
#
# `flexmech_problems.integrations.optuna` makes any problem of the package an Optuna objective
# with real constraints (`make_objective`), evaluates batches of trials with one vectorised
# engine call (`optimize_batched`) and creates seeded, resumable studies (`create_problem_study`). Here
# the paper's combined slider-crank synthesis is solved with Optuna's TPE, NSGA-II and random
# samplers (and its GP sampler when PyTorch is installed) and with pymoo's algorithms, at equal
# numbers of evaluations. See `docs/optuna.md` for the details (constraints under Optuna 4 and 5,
# storages, several processes).
#
# Small budgets by default: 300 evaluations, 6 for the GP sampler (by far the slowest per trial,
# see the wall times below); `FLEXMECH_FULL=1` for 2000 (GP 100).

# %% tags=["parameters"]
import os

FULL = os.environ.get("FLEXMECH_FULL", "0") == "1"
BUDGET = 2000 if FULL else 300                 # evaluations (trials) per method
GP_BUDGET = 100 if FULL else 6                 # GPSampler trials (it needs PyTorch)
POP = 30                                       # NSGA-II sampler population, pymoo population, batch size
SEED = 0

# %%
import importlib.util
import sys
import tempfile
import time
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import optuna
from pymoo.optimize import minimize

import flexmech_problems as fm
from flexmech_problems.integrations.optuna import (create_problem_study, is_feasible, make_objective, make_sampler,
                                                   optimize_batched, trial_constraints)
from flexmech_problems.plotting import algorithm_color
from flexmech_problems.campaigns import BestSoFar

optuna.logging.set_verbosity(optuna.logging.WARNING)
HAS_TORCH = importlib.util.find_spec("torch") is not None


def show(fig, name):
    """Display a figure under Jupyter, save it as FLEXMECH_FIGURES/NAME.png if that is set, close it."""
    if "ipykernel" in sys.modules:
        from IPython.display import display

        display(fig)
    if os.environ.get("FLEXMECH_FIGURES"):
        os.makedirs(os.environ["FLEXMECH_FIGURES"], exist_ok=True)
        fig.savefig(os.path.join(os.environ["FLEXMECH_FIGURES"], f"{name}.png"), dpi=150)
    plt.close(fig)


def best_so_far(values, feasible):
    """Running minimum of the feasible values (NaN before the first feasible one)."""
    v = np.where(feasible, values, np.inf)
    out = np.minimum.accumulate(v)
    return np.where(np.isfinite(out), out, np.nan)


def study_curve(study):
    trials = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    values = np.array([t.value for t in trials])
    return best_so_far(values, np.array([is_feasible(t) for t in trials]))


print("optuna", optuna.__version__, "| PyTorch for the GP sampler:", "yes" if HAS_TORCH else "no (GP skipped)")

# %% [markdown]
# ## One trial
#
# Each trial suggests the design variables by name within the problem's box (paper units),
# records the constraints (`G <= 0` is feasible) and every error term as user attributes, and
# returns the objective.

# %%
problem = fm.get_problem("slider-crank-combined")
study = create_problem_study(problem, sampler="random", seed=SEED)
study.optimize(make_objective(problem), n_trials=3)
trial = study.trials[0]
print("params:", {k: round(v, 4) for k, v in trial.params.items()})
print("objective:", trial.value)
print("constraints:", trial_constraints(trial), "| feasible:", is_feasible(trial))
print("errors:", {k: trial.user_attrs[k] for k in problem.error_names})

# %% [markdown]
# ## Samplers at equal budgets
#
# TPE asks one trial at a time (`study.optimize`); NSGA-II and random search run in batches of
# `POP` trials with one engine call each (`optimize_batched`; NSGA-II's population equals the
# batch, one generation per batch). All studies are in memory.

# %%
curves, times = {}, {}
samplers = {
    "TPE": ("tpe", {}, False, BUDGET),
    "NSGA-II (Optuna)": ("nsga2", {"population_size": POP}, True, BUDGET),
    "random": ("random", {}, True, BUDGET),
}
if HAS_TORCH:
    samplers["GP"] = ("gp", {"n_startup_trials": min(10, GP_BUDGET // 2)}, False, GP_BUDGET)
for label, (name, kwargs, batched, n) in samplers.items():
    t0 = time.perf_counter()
    st = create_problem_study(problem, study_name=label,
                      sampler=make_sampler(name, seed=SEED, **kwargs))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")        # e.g. experimental-feature warnings of some samplers
        if batched:
            optimize_batched(st, problem, n, batch_size=POP)
        else:
            st.optimize(make_objective(problem), n_trials=n)
    times[label] = time.perf_counter() - t0
    curves[label] = study_curve(st)

# %% [markdown]
# The same problem with pymoo at the same number of evaluations.

# %%
for name in ("DE", "PSO", "GA", "ICA"):
    t0 = time.perf_counter()
    cb = BestSoFar()
    minimize(problem, fm.get_algorithm(name, pop_size=POP), ("n_eval", BUDGET), seed=SEED, callback=cb)
    times[f"{name} (pymoo)"] = time.perf_counter() - t0
    h = cb.history()
    best = np.array([np.nan if b is None else b for b in h["best_f"]])
    # one point per evaluation: the best after the generation that contains it
    n_evals = np.array(h["n_evals"])
    idx = np.searchsorted(n_evals, np.arange(1, n_evals[-1] + 1))
    curves[f"{name} (pymoo)"] = best[np.minimum(idx, len(best) - 1)]

print("| method | evaluations | best feasible error | wall time [s] |")
print("|---|---|---|---|")
for label, c in curves.items():
    print(f"| {label} | {len(c)} | {np.nanmin(c):.3g} | {times[label]:.2f} |")

# %%
fig, ax = plt.subplots(figsize=(6.5, 3.5))
sampler_colors = {"TPE": "black", "NSGA-II (Optuna)": "C9", "random": "C7", "GP": "C8"}
for label, c in curves.items():
    color = algorithm_color(label.split()[0]) if "pymoo" in label else sampler_colors[label]
    ax.step(np.arange(1, len(c) + 1), c, where="post", label=label, color=color,
            ls="-" if "pymoo" in label else "--", lw=1.3)
ax.set_yscale("log")
ax.set_xlabel("evaluations (trials)")
ax.set_ylabel("best feasible Eq. 29 error")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7, ncols=2)
fig.tight_layout()
show(fig, "05_samplers")

# %% [markdown]
# Which method leads at a given budget depends on the budget and the seed (rerun with another
# `SEED`, or `FLEXMECH_FULL=1`); one run each says little, the campaigns of `docs/campaigns.md`
# compare algorithms over many seeds. What the wall times do show is robust: one engine
# evaluation costs a fraction of a millisecond in a batch, so TPE's and, far more, GP's time per
# trial choosing where to sample dominates their runs. Model-based samplers pay when an
# evaluation is expensive; for this engine, batched samplers (NSGA-II, random, QMC) or pymoo
# make the most of the time.

# %% [markdown]
# ## A persistent study that resumes
#
# `create_problem_study` keeps a study in memory unless `storage=` names a journal file (or a
# database URL); here a file in a temporary folder. Creating it again with the same storage and name loads every finished
# trial, so a script killed half-way continues where it stopped. (A journal file writes and
# syncs every operation to disk: slower per trial than memory, which is why the runs above are
# in memory.)

# %%
with tempfile.TemporaryDirectory() as tmp:
    path = Path(tmp) / "slider-crank.optuna.log"
    st = create_problem_study(problem, storage=path, study_name="resume-demo", sampler="tpe", seed=SEED)
    optimize_batched(st, problem, 20, batch_size=10)
    first = len(st.trials)
    del st                                             # e.g. the process stops here
    st = create_problem_study(problem, storage=path, study_name="resume-demo", sampler="tpe", seed=SEED + 1)
    print(f"resumed with {len(st.trials)} trials (first session: {first})")
    optimize_batched(st, problem, 20, batch_size=10)
    print(f"now {len(st.trials)} trials; best {st.best_value:.3g} at",
          {k: round(v, 3) for k, v in st.best_trial.params.items()})
    print("the study remembers its problem:", sorted(st.user_attrs["flexmech_problem"]))
