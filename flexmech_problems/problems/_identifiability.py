"""Which design variables a target determines: scaling-law groups and a numerical check.

The slider-crank's responses depend on its six variables only through a few groups. In the rod's
chord frame the transverse field obeys ``rho A w_tt + E I w_xxxx = -rho A a_n(x, t)``; divided by
``rho A`` (``A = h a``, ``I = a h^3 / 12``) it depends on the material and section only through
``E h^2 / rho`` (the width ``a`` cancels). The axial field of an elastic slider gives ``E / rho``,
and the slider mass enters every force balance through ``m_s / (rho h a l3)``: the group
``rho h a``. Designs with equal groups give equal responses, so a target cannot tell them apart.
:func:`scaling_groups` lists the groups that are exact for a problem's model options and
response terms (``docs/well_posed.md`` derives them); :func:`identifiability` measures the rank
of the response Jacobian to confirm them and to find directions that are only nearly null.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    import numpy.typing as npt

__all__ = [
    "Identifiability",
    "scaling_groups",
    "identifiability",
    "equivalent_designs",
    "undetermined_ranges",
    "undetermined_text",
    "undetermined_summary",
    "direction_text",
    "response_jacobian",
    "FD_STEP",
]

#: Step of the finite differences in log-variable space. The responses are smooth (analytic)
#: functions of the design on a fixed time grid, but they oscillate: a unit change of the log of the
#: rod's stiffness group shifts the phase of its first bending mode (28.8 Hz over 0.48 s, ~87 rad)
#: by ~45 rad, so the k-th log-derivative grows like 45**k. The fourth-order stencil's truncation,
#: ~(45 step)**4 / 30, is then at most ~5e-10 of the response and the round-off ~45 eps / step ~4e-11:
#: both far below the default ``rtol = 1e-6``. Measured (paper preset, Table I design): the
#: fourth singular value, exactly 0 in the model, is 1.2e-8, 7.4e-10, 4.6e-11 for steps 1e-3,
#: 5e-4, 2.5e-4 (the 16x per halving of a step**4 truncation), while the full model's nearly null
#: 1.196e-5 and the other singular values agree to 5 digits across those steps (to 1e-6 relative
#: between 2.5e-4 and 1.25e-4, ``tests/problems/test_identifiability.py``).
FD_STEP = 2.5e-4
_STENCIL = np.array([-2.0, -1.0, 1.0, 2.0])
_WEIGHTS = np.array([1.0, -8.0, 8.0, -1.0]) / 12.0


@dataclass(frozen=True)
class Identifiability:
    """What a target determines about a design (log-variable space, ``z_j = ln x_j``).

    Attributes
    ----------
    variables : tuple of str
        The problem's design variables.
    singular_values : ndarray, shape (n_var,)
        Singular values of ``d(responses / target range) / d ln x``, divided by the largest,
        descending (dimensionless).
    rank : int
        How many singular values exceed ``rtol``: the number of quantities the target fixes.
    null_directions : ndarray, shape (n_var - rank, n_var)
        Unit rows in log-variable space along which the responses do not change (to ``rtol``).
    groups : tuple of str
        The quantities the responses depend on, from the model's scaling laws (exact); when the
        numerical rank is lower, one ``"numerical: ..."`` entry per further nearly null direction.
    exact_null_directions : ndarray, shape (n_var - len(exact groups), n_var)
        Orthonormal rows spanning the exact invariances (the null space of the groups' exponents).
    rtol : float
        The relative threshold used for ``rank``.
    """

    variables: tuple
    singular_values: np.ndarray
    rank: int
    null_directions: np.ndarray
    groups: tuple
    exact_null_directions: np.ndarray
    rtol: float

    def __str__(self):
        lines = [f"rank {self.rank} of {len(self.variables)} (rtol {self.rtol:g}); "
                 f"the target determines: {', '.join(self.groups)}"]
        sv = ", ".join(f"{s:.3g}" for s in self.singular_values)
        lines.append(f"relative singular values: {sv}")
        for d in self.null_directions:
            lines.append(f"undetermined direction: {direction_text(self.variables, d)}")
        return "\n".join(lines)


def direction_text(variables, d, tol=0.05):
    """``"+0.71 ln rho +0.71 ln E"``: the components of a log-space direction above ``tol``."""
    d = np.asarray(d, dtype=float)
    d = d * np.sign(d[np.argmax(np.abs(d))])
    return " ".join(f"{v:+.2f} ln {n}" for n, v in zip(variables, d) if abs(v) > tol)


def scaling_groups(problem):
    """Groups of the design variables that the problem's responses depend on exactly.

    Parameters
    ----------
    problem : SynthesisProblem
        A slider-crank or four-bar synthesis problem (its model options and error terms decide).

    Returns
    -------
    list of (str, ndarray)
        ``(label, exponents)``: the group ``prod_j x_j ** exponents[j]``.
    """
    names = problem.variables
    terms = set(getattr(problem, "terms", ()))

    def group(label, **exps):
        e = np.zeros(len(names))
        for k, v in exps.items():
            e[names.index(k)] = v
        return label, e

    if problem.mechanism == "four-bar":
        # the four lengths set the kinematics (omega and the material are fixed options)
        return [group(n, **{n: 1.0}) for n in names]
    if problem.mechanism != "slider-crank":
        # a linkage (the six-bar, a user's): with lengths and coordinates only, each sets the
        # kinematics as the four-bar's do; material or section variables have groups nobody derived
        spec = getattr(problem, "spec", None)
        if spec is not None and all(v.kind in ("length", "coordinate") for v in spec.variables):
            return [group(n, **{n: 1.0}) for n in names]
        raise ValueError(f"the exact invariant groups of the {problem.mechanism} are not derived (it has "
                         f"non-length design variables); use identifiability() for the numerical rank")
    opts = problem.model_options
    elastic = opts.get("slider", "elastic") == "elastic"
    geometric = bool(opts.get("geometric_stiffness", True))
    slider_mass = float(opts.get("slider_mass", 0.245))
    out = [group("l2", l2=1.0), group("l3", l3=1.0)]
    bending = "displacement" in terms
    slider_terms = bool(terms & {"velocity", "acceleration"})
    mass_ratio = False
    if bending:
        # E I / (rho A) = E h^2 / (12 rho): the bending frequencies and shapes
        out.append(group("E*h^2/rho", E=1.0, h=2.0, rho=-1.0))
        # the axial force over rho A L^2 contains m_s / (rho h a l3) through the slider
        mass_ratio |= geometric and slider_mass > 0
    if elastic and slider_terms:
        out.append(group("E/rho", E=1.0, rho=-1.0))  # the axial wave speed squared
        mass_ratio |= slider_mass > 0  # slider mass over rod mass
    if mass_ratio:
        out.append(group("rho*h*a", rho=1.0, h=1.0, a=1.0))
    return out


def _exact_null(problem):
    groups = scaling_groups(problem)
    exps = np.array([e for _, e in groups]).reshape(-1, problem.n_var)
    null = scipy.linalg.null_space(exps) if exps.size else np.eye(problem.n_var)
    return groups, null.T  # rows: orthonormal exact invariances


def _check_design(problem, x):
    x = np.asarray(x, dtype=float).reshape(-1)
    if x.size != problem.n_var:
        raise ValueError(f"x must have {problem.n_var} values ({', '.join(problem.variables)}); got {x.size}")
    if not np.all(np.isfinite(x)) or np.any(x <= 0):
        raise ValueError(f"x must be finite and > 0 in every variable (log space); got {x.tolist()}")
    return x


def response_jacobian(problem, x, step=FD_STEP):
    """``d(responses / target range) / d ln x`` at one design, all perturbations in one call.

    Returns
    -------
    ndarray, shape (n_responses, n_var)
        Every sample of every response term of the problem, each divided by its target range.
    """
    x = _check_design(problem, x)
    n = x.size
    z = np.log(x)
    # (n_var, 4) perturbed designs: z + s * step * e_j for the stencil offsets s
    zs = np.repeat(z[None, None, :], 4, axis=1).repeat(n, axis=0)
    zs[np.arange(n), :, np.arange(n)] += _STENCIL[None, :] * step
    designs = np.exp(zs.reshape(-1, n))
    r = problem.responses(designs)
    if not np.all(r["valid"]):
        bad = r["reason"][~np.asarray(r["valid"])][0]
        raise ValueError(f"x = {x.tolist()} is too close to a design the model cannot simulate: {bad}")
    target = problem._target_on_grid
    cols = []
    for term in problem.terms:
        key = problem.catalog[term].key
        g = np.asarray(target[key])
        rng = np.ptp(g, axis=0)  # per path component
        rng = np.where(rng > 0, rng, 1.0)
        v = np.asarray(r[key]) / rng
        cols.append(v.reshape(n, 4, -1))
    vals = np.concatenate(cols, axis=-1)  # (n_var, 4, n_resp)
    jac = np.einsum("s,jsr->rj", _WEIGHTS, vals) / step
    return jac


def identifiability(problem, x, rtol=1e-6, step=FD_STEP):
    """Rank, null directions and invariant groups of the problem's responses at design ``x``.

    See :meth:`SynthesisProblem.identifiability`.
    """
    if not (np.isfinite(rtol) and 0 < rtol < 1):
        raise ValueError(f"rtol must lie in (0, 1); got {rtol!r}")
    jac = response_jacobian(problem, x, step)
    _, s, vt = np.linalg.svd(jac, full_matrices=True)
    s = s / s[0] if s[0] > 0 else s
    full = np.zeros(problem.n_var)
    full[: s.size] = s
    rank = int(np.sum(full > rtol))
    null = vt[rank:]
    groups, exact = _exact_null(problem)
    labels = [g for g, _ in groups]
    # directions the scaling laws do not explain: numerically null beyond the exact ones
    n_extra = null.shape[0] - exact.shape[0]
    if n_extra > 0:
        rest = null - (null @ exact.T) @ exact if exact.size else null
        _, _, w = np.linalg.svd(rest, full_matrices=False)
        for k in range(n_extra):
            labels.append(f"numerical: {direction_text(problem.variables, w[k])} nearly undetermined")
    return Identifiability(tuple(problem.variables), full, rank, null, tuple(labels), exact, float(rtol))


def _polytope(problem, x, exact):
    z = np.log(x)
    lo, hi = np.log(problem.xl) - z, np.log(problem.xu) - z
    # exact.T @ c must lie in [lo, hi]: A_ub c <= b_ub
    a_ub = np.vstack([exact.T, -exact.T])
    b_ub = np.concatenate([hi, -lo])
    return z, a_ub, b_ub


def _extent(a_ub, b_ub, row):
    """min and max of ``row @ c`` over the polytope ``a_ub c <= b_ub`` (linear programmes)."""
    out = []
    for sign in (1.0, -1.0):
        res = scipy.optimize.linprog(sign * row, A_ub=a_ub, b_ub=b_ub, bounds=(None, None), method="highs")
        if res.status != 0:
            raise ValueError("the design's invariance set does not meet the bounds box (x outside the box?)")
        out.append(sign * res.fun)
    return out[0], out[1]


def equivalent_designs(problem, x, n=20, seed=None):
    """Designs inside the box with the same exact groups as ``x`` (so the same responses).

    Uniform samples (rejection from the polytope's bounding box in the invariance coordinates) of
    the set ``ln x' = ln x + N^T c`` inside the bounds, ``N`` the exact invariances.

    Returns
    -------
    ndarray, shape (m, n_var), m <= n
        Paper units; just ``x`` when the groups fix every variable.
    """
    x = _check_design(problem, x)
    n = int(n)
    if n < 1:
        raise ValueError(f"n must be a positive integer; got {n}")
    _, exact = _exact_null(problem)
    if exact.shape[0] == 0:
        return x[None, :]
    if np.any(x < problem.xl) or np.any(x > problem.xu):
        raise ValueError(f"x = {x.tolist()} lies outside the problem's bounds")
    z, a_ub, b_ub = _polytope(problem, x, exact)
    k = exact.shape[0]
    box = np.array([_extent(a_ub, b_ub, np.eye(k)[i]) for i in range(k)])
    rng = np.random.default_rng(seed)
    found = []
    for _ in range(200):  # each pass draws many candidates at once; the polytope fills >1e-3
        c = rng.uniform(box[:, 0], box[:, 1], size=(max(64, 8 * n), k))
        ok = np.all(c @ a_ub.T <= b_ub + 1e-12, axis=1)
        found.extend(c[ok])
        if len(found) >= n:
            break
    c = np.array(found[:n]).reshape(-1, k)
    designs = np.exp(z + c @ exact)
    return np.clip(designs, problem.xl, problem.xu)


def undetermined_ranges(problem, x, rel=1e-9):
    """``{variable: (low, high)}`` (paper units) over the equivalent designs of ``x``, for the
    variables that vary among them (by more than ``rel`` relative); empty when all are fixed."""
    x = _check_design(problem, x)
    _, exact = _exact_null(problem)
    if exact.shape[0] == 0 or np.any(x < problem.xl) or np.any(x > problem.xu):
        return {}
    z, a_ub, b_ub = _polytope(problem, x, exact)
    out = {}
    for j, name in enumerate(problem.variables):
        if np.all(np.abs(exact[:, j]) < 1e-12):
            continue
        lo, hi = _extent(a_ub, b_ub, exact[:, j])
        if hi - lo > rel:
            out[name] = (float(np.exp(z[j] + lo)), float(np.exp(z[j] + hi)))
    return out


def undetermined_text(problem, x):
    """Lines for :meth:`SynthesisProblem.describe`: what the target leaves free at ``x``."""
    if not hasattr(problem, "terms"):
        return []
    try:
        ranges = undetermined_ranges(problem, x)
    except ValueError:
        return []
    if not ranges:
        return []
    groups = ", ".join(g for g, _ in scaling_groups(problem))
    lines = [f"the target fixes only {groups}; equivalent designs inside the bounds vary in:"]
    for name, (lo, hi) in ranges.items():
        unit = problem.units[problem.variables.index(name)]
        lines.append(f"  undetermined {name:6s} {lo:12.6g} .. {hi:<12.6g} {unit}")
    return lines


def undetermined_summary(problem: Any, x: npt.ArrayLike | None = None) -> dict[str, Any] | None:
    """JSON-ready ``{"groups": [...], "design": "target", "ranges": {name: [low, high]}}``: what the
    target fixes and the range (paper units) of each variable it leaves free among the designs
    equivalent to ``x`` (default: the target's design) inside the bounds; ``None`` when there is
    no design to start from or the problem has no exact groups (results documents, reports)."""
    if not hasattr(problem, "terms"):
        return None
    if x is None:
        x = getattr(problem.target, "design", None)
        if x is None:
            return None
    try:
        ranges = undetermined_ranges(problem, x)
    except ValueError:
        return None
    return {"groups": [g for g, _ in scaling_groups(problem)],
            "ranges": {k: [lo, hi] for k, (lo, hi) in ranges.items()}}
