"""How the best-known values are made: documented runs, a local polish, reference fronts.

``benchmarks/suite_best_known.py`` calls these for every instance and writes
``flexmech_problems/data/suite_best_known.json``; a test reruns the recorded recipe of cheap
instances (:func:`reproduce`) and checks the stored value to :data:`REPRODUCE_RTOL`.
"""

from __future__ import annotations

import numpy as np

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from typing import Any

    from pymoo.core.problem import Problem

__all__ = ["REPRODUCE_RTOL", "REPRODUCE_RTOL_SCALABLE", "run_algorithm", "polish", "reproduce", "reference_front", "feasible_best"]

#: a rerun of a recorded recipe must give the stored value to this relative tolerance (the
#: runs are deterministic; the tolerance covers another machine's floating-point rounding)
REPRODUCE_RTOL = 1e-9

#: the same for the scalable (tapered-rod) instances: a tapered rod's modes are computed per
#: design, and their rounding depends on the batch a design is evaluated in (about 1e-11
#: relative), which 12,500 evaluations and a finite-difference polish amplify to about 2e-8
#: (measured: suite-scalable-taper-16 gives 0.0332587980 in the regeneration script and
#: 0.0332587974 in a test process, the same recipe and seed)
REPRODUCE_RTOL_SCALABLE = 1e-7


def _algorithm(name, pop_size):
    from ..algorithms import get_algorithm
    from ._algorithms import SUITE_ALGORITHMS, suite_algorithm

    if name in SUITE_ALGORITHMS:
        return suite_algorithm(name, pop_size=pop_size)
    return get_algorithm(name, pop_size=pop_size)


def feasible_best(problem: Problem, X: np.ndarray) -> tuple[float | None, np.ndarray | None]:
    """The lowest objective among the feasible rows of ``X`` and its row (None, None if none)."""
    out = problem.evaluate(np.atleast_2d(X), return_values_of=["F", "G"], return_as_dictionary=True)
    f = np.asarray(out["F"], dtype=float)[:, 0]
    g = out.get("G")
    ok = np.ones(len(f), bool) if g is None else (np.asarray(g).reshape(len(f), -1) <= 0).all(axis=1)
    ok &= np.isfinite(f)
    if not ok.any():
        return None, None
    i = int(np.flatnonzero(ok)[np.argmin(f[ok])])
    return float(f[i]), np.atleast_2d(X)[i].copy()


def run_algorithm(problem: Problem, algorithm: str, *, seed: int, n_evals: int, pop_size: int = 50) -> dict[str, Any]:
    """One run: ``{"algorithm", "seed", "n_evals", "f", "x"}``; ``f`` the best feasible
    objective the run evaluated (None when it found no feasible design)."""
    from ..algorithms import minimize_tracked

    res, cb = minimize_tracked(problem, _algorithm(algorithm, pop_size), ("n_eval", int(n_evals)), seed=int(seed))
    assert cb.best is not None  # every generation records a best
    f, cv, x = cb.best.f, cb.best.cv, cb.best.x
    feasible = cv <= 0
    return {"algorithm": algorithm, "seed": int(seed), "n_evals": int(res.algorithm.evaluator.n_eval),
            "f": float(f) if feasible else None, "x": x.tolist() if feasible else None}


def polish(problem: Problem, x: Sequence[float], *, maxiter: int = 200) -> tuple[float, np.ndarray, int]:
    """A local polish of a feasible design with ``scipy.optimize.minimize`` (SLSQP: bounds and
    the problem's ``G <= 0`` constraints, finite-difference gradients), in the box normalised
    to [0, 1]. For the design problems the material column stays in its material's interval.

    Returns ``(f, x, evaluations)``: the polished design when it is feasible and better, else
    the start; an end that violates a constraint by rounding only is moved back towards the
    start, by at most 1e-6 of the step, until it is feasible.
    """
    from scipy.optimize import minimize

    x0 = np.asarray(x, dtype=float)
    xl, xu = np.asarray(problem.xl, dtype=float).copy(), np.asarray(problem.xu, dtype=float).copy()
    if "material" in getattr(problem, "variables", ()):
        j = list(problem.variables).index("material")
        m = np.floor(x0[j])
        xl[j], xu[j] = m + 1e-9, m + 1 - 1e-9  # the categorical stays fixed
    span = xu - xl
    count = [0]
    cache: dict[bytes, tuple[float, np.ndarray]] = {}

    def ev(z):
        key = np.asarray(z, dtype=float).tobytes()
        if key not in cache:
            out = problem.evaluate((xl + np.clip(z, 0, 1) * span)[None], return_values_of=["F", "G"],
                                   return_as_dictionary=True)
            count[0] += 1
            g = out.get("G")
            cache[key] = (float(np.asarray(out["F"])[0, 0]),
                          np.zeros(0) if g is None else np.asarray(g, dtype=float).reshape(-1))
        return cache[key]

    f0, _ = feasible_best(problem, x0[None])
    z0 = np.clip((x0 - xl) / span, 0, 1)
    cons = [{"type": "ineq", "fun": lambda z: -ev(z)[1]}] if problem.n_ieq_constr else []
    res = minimize(lambda z: ev(z)[0], z0, method="SLSQP", bounds=[(0.0, 1.0)] * len(z0), constraints=cons,
                   options={"maxiter": maxiter, "ftol": 1e-15, "eps": 1e-7})
    x1 = xl + np.clip(res.x, 0, 1) * span
    f1, _ = feasible_best(problem, x1[None])
    if f1 is None and f0 is not None:
        # SLSQP stops on an active constraint, where rounding can leave G a few ulps above 0:
        # step back towards the feasible start until the end is feasible too (measured on a
        # constrained quadratic, tests/suite/test_best_known_tools.py: G = +9e-16 at the optimum)
        for back in (1e-12, 1e-10, 1e-8, 1e-6):
            xb = x1 + back * (x0 - x1)
            f1, _ = feasible_best(problem, xb[None])
            if f1 is not None:
                x1 = xb
                break
    if f1 is not None and (f0 is None or f1 < f0):
        return f1, x1, count[0]
    return (f0 if f0 is not None else np.inf), x0, count[0]


def reproduce(problem: Problem, recipe: dict[str, Any]) -> float:
    """Rerun a stored recipe (``{"algorithm", "seed", "n_evals", "pop_size", "polish"}``) and
    return the objective it reaches."""
    run = run_algorithm(problem, recipe["algorithm"], seed=recipe["seed"], n_evals=recipe["n_evals"],
                        pop_size=recipe["pop_size"])
    f, x = run["f"], run["x"]
    if recipe.get("polish") and x is not None:
        f, _, _ = polish(problem, x)
    return float(f)


def reference_front(problem: Problem, *, seeds: Sequence[int], n_evals: int, pop_size: int = 100) -> dict[str, Any]:
    """A multi-objective reference front: NSGA-II runs merged, non-dominated feasible points,
    the reference point 1.1 x the front's nadir, and the front's hypervolume (pymoo's HV)."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    fronts = []
    for s in seeds:
        res = minimize(problem, NSGA2(pop_size=pop_size), ("n_eval", int(n_evals)), seed=int(s), verbose=False)
        if res.F is not None:
            fronts.append(np.atleast_2d(res.F))
    F = np.unique(np.vstack(fronts), axis=0)
    F = F[NonDominatedSorting().do(F, only_non_dominated_front=True)]
    F = F[np.lexsort(F.T[::-1])]
    ref = 1.1 * F.max(axis=0)
    return {"front": F.tolist(), "ref_point": ref.tolist(), "hypervolume": float(HV(ref_point=ref)(F))}
