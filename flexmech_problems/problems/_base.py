"""What every synthesis problem shares: bounds, target, engine call, errors and constraints."""

from __future__ import annotations

import os

import numpy as np
from pymoo.core.problem import Problem

from ..data import paper_tables
from ..mechanics import SMALL_DEFORMATION, default_time_grid, get_mechanism
from ..mechanics.responses import check_time_grid
from ..synthesis import NORMALIZATIONS, Target, normalized_rms, responses_of

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds, FloatArray
    from ..mechanics import Responses
    from ._identifiability import Identifiability

__all__ = ["SynthesisProblem", "INFEASIBLE_ERROR", "VALIDITY_CONSTRAINT", "check_bounds", "combined_weights"]

#: objective and error value given to designs the engine cannot simulate (they are also
#: infeasible through ``G``); large against any real error, yet finite.
INFEASIBLE_ERROR = 1e3
#: name of the constraint every problem has last: the design lies in the model's range
VALIDITY_CONSTRAINT = "model validity"
#: designs per simulator call on the numpy path: the response series of one call (about 20 kB
#: per design) stay bounded, so a large population is evaluated in bounded memory
EVAL_CHUNK = 4096


def check_bounds(names: Sequence[str], units: Sequence[str], defaults: Mapping[str, Sequence[float]],
                 bounds: Bounds | None, signed: Sequence[str] = ()) -> tuple[FloatArray, FloatArray]:
    """Merge user bounds ``{name: (low, high)}`` into the defaults; clear errors when incoherent.

    ``signed`` names the variables (coordinates) whose bounds may be zero or negative; a variable
    without a default box (a user's linkage) must be given one."""
    lo = np.array([defaults[n][0] if n in defaults else np.nan for n in names], dtype=float)
    hi = np.array([defaults[n][1] if n in defaults else np.nan for n in names], dtype=float)
    if bounds is None:
        _require_box(names, units, lo)
        return lo, hi
    if not isinstance(bounds, dict):
        raise ValueError(f"bounds must be a dict {{name: (low, high)}} with names among {', '.join(names)}")
    for name, pair in bounds.items():
        if name not in names:
            raise ValueError(f"unknown design variable {name!r} in bounds; the variables are {', '.join(names)}")
        try:
            low, high = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise ValueError(f"bounds[{name!r}] must be a pair (low, high); got {pair!r}") from None
        j = names.index(name)
        unit = units[j]
        if not (np.isfinite(low) and np.isfinite(high)) or (low <= 0 and name not in signed):
            raise ValueError(f"bounds[{name!r}] = ({low:g}, {high:g}) {unit}: both must be finite"
                             + ("" if name in signed else " and low > 0"))
        if low >= high:
            raise ValueError(f"bounds[{name!r}] = ({low:g}, {high:g}) {unit}: low must be below high")
        lo[j], hi[j] = low, high
    _require_box(names, units, lo)
    return lo, hi


def combined_weights(weights: Mapping[str, float] | None, terms: Sequence[str],
                     default: Mapping[str, float]) -> dict[str, float]:
    """The positive weights of a combined synthesis (Eq. 29/30): ``weights`` (or ``default``)
    checked to map names among ``terms`` to finite values >= 0 with a positive sum; zero
    weights dropped. ``ValueError`` names the terms and the value given."""
    w = dict(default) if weights is None else {k: float(v) for k, v in weights.items()}
    bad = [k for k in w if k not in terms]
    if bad or any(not np.isfinite(v) or v < 0 for v in w.values()) or sum(w.values()) <= 0:
        raise ValueError(f"weights must map names among {', '.join(terms)} to finite values >= 0; got {weights!r}")
    return {k: v for k, v in w.items() if v > 0}


def _require_box(names, units, lo):
    missing = [f"{n} [{u}]" for n, u, v in zip(names, units, lo) if np.isnan(v)]
    if missing:
        raise ValueError(f"bounds: no box for {', '.join(missing)} (the mechanism declares none); give "
                         f"bounds={{name: (low, high)}} for them")


class SynthesisProblem(Problem):
    """Base class of the synthesis problems (not used directly).

    Subclasses define the mechanism (``mechanism``, ``variables``, ``units``, ``simulate``,
    ``bounds_table`` (the key of its box in the paper's tables), ``default_design``), the
    constraints (``constraint_names``, whose last one is the buckling constraint, and
    ``_constraints``) and how the error terms make the objectives (``_objectives``).

    Every problem appends one more constraint, ``"model validity"``: the peak elastic midpoint
    deflection of the flexible links over 10 % of their length (the small-deformation range of
    the linear model) minus 1, so ``<= 0`` inside it; a design the simulator masked for any other
    reason that no other constraint flags (a non-finite result, a value outside the range the
    model can compute) gets 1. So every design with ``valid == False`` violates a constraint.
    """

    mechanism: str = ""
    #: evaluate through the mechanism's fused compiled kernel where it has one (same F, G, E to
    #: rounding); False, or the environment variable ``FLEXMECH_FUSED=0``, forces the numpy path
    use_fused: bool = True
    variables: tuple = ()
    units: tuple = ()
    bounds_table: str = ""
    constraint_names: tuple = ()

    def __init__(self, *, terms: Sequence[str], n_obj: int, target: Target | None, bounds: Bounds | None,
                 normalization: str, t: npt.ArrayLike | None, model_options: Mapping[str, Any]) -> None:
        # the paper's Table II/III where the mechanism has one, else the box its spec declares
        spec = get_mechanism(self.mechanism)
        self.default_bounds = paper_tables()[self.bounds_table] if self.bounds_table else spec.bounds
        # the buckling constraint (the last one) only exists where the model can see buckling
        self._buckling = bool(model_options.get("geometric_stiffness", True))
        self.constraint_names = (self.constraint_names[: len(self.constraint_names) - (not self._buckling)]
                                 + (VALIDITY_CONSTRAINT,))
        if normalization not in NORMALIZATIONS:
            raise ValueError(f"normalization must be one of {NORMALIZATIONS}; got {normalization!r}")
        self.model_options = dict(model_options)
        # checked here, and a single-precision grid replaced by the uniform one it stands for
        self.t = default_time_grid() if t is None else check_time_grid(t)[0]
        # check the options once, now, with a cheap simulation of the default design
        self.simulate(self.default_design, self.t, **self.model_options)
        if target is None:
            target = Target.from_design(self.mechanism, self.default_design, self.t, **self.model_options)
        if not isinstance(target, Target):
            raise ValueError(f"target must be a flexmech_problems.Target; got {type(target).__name__}")
        if target.mechanism != self.mechanism:
            raise ValueError(f"the target is for the {target.mechanism}, this problem is the {self.mechanism}")
        self.target = target
        self.catalog = responses_of(self.mechanism)
        target.require(terms)
        self.terms = tuple(terms)
        # every error the target allows is computed and stored in out["E"]
        self.error_names = tuple(n for n in self.catalog if n in target.available)
        self._target_on_grid = target.on_grid(self.t)
        self.normalization = normalization
        if normalization == "target":
            self._check_target_moves()
        xl, xu = check_bounds(self.variables, self.units, self.default_bounds, bounds,
                              signed=tuple(v.name for v in spec.variables if v.signed))
        super().__init__(n_var=len(self.variables), n_obj=n_obj, n_ieq_constr=len(self.constraint_names),
                         xl=xl, xu=xu)

    # -- evaluation ---------------------------------------------------------------------------
    def evaluate(self, X: npt.ArrayLike, *args: Any, **kwargs: Any) -> Any:
        """pymoo's ``evaluate``, with a clear ``ValueError`` for designs of the wrong shape or kind
        (pymoo itself asserts), before any work."""
        if not (isinstance(X, np.ndarray) and X.dtype == object):  # a pymoo Population passes as is
            arr = np.asarray(X)
            if arr.dtype.kind not in "biuf" or arr.ndim not in (1, 2) or arr.shape[-1] != self.n_var:
                raise ValueError(
                    f"designs must be a real array of shape (N, {self.n_var}) or ({self.n_var},) with columns "
                    f"{', '.join(self.variables)}; got shape {arr.shape} and dtype {arr.dtype}")
        return super().evaluate(X, *args, **kwargs)

    def _evaluate(self, X, out, *args, **kwargs):
        X = np.asarray(X, dtype=float)
        fused = self._fused(X) if self.use_fused and os.environ.get("FLEXMECH_FUSED", "1") != "0" else None
        if fused is not None:
            # the errors and the few per-design results the constraints read, without the series
            r, e = fused
            valid = np.asarray(r["valid"], dtype=bool)
            errors = np.where(valid[:, None], e, INFEASIBLE_ERROR)
        elif X.shape[0] <= EVAL_CHUNK:
            r = self.simulate(X, self.t, **self.model_options)
            valid = np.asarray(r["valid"], dtype=bool)
            errors = self.response_errors(r)
        else:
            r, errors = self._chunked(X)
            valid = r["valid"]
        # a safety net: the simulator masks non-finite responses and a constant target is refused
        # up front, so an error that is not finite here would be a defect; it never passes as feasible
        broken = ~np.isfinite(errors).all(axis=1)
        errors[broken] = INFEASIBLE_ERROR
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            g = self._constraints(X, r)
        # a ratio of absurd lengths (1e300 / 1e-150) overflows: a finite, violated value instead
        g = np.clip(np.nan_to_num(g, nan=INFEASIBLE_ERROR, posinf=INFEASIBLE_ERROR), -INFEASIBLE_ERROR,
                    INFEASIBLE_ERROR)
        out["E"] = errors
        out["F"] = self._objectives(errors)
        out["G"] = np.column_stack([g, self._validity(r, valid & ~broken, g)])

    def response_errors(self, r: Responses) -> npt.NDArray[np.float64]:
        """Every error term (Eq. 24) of simulated responses against the target.

        Parameters
        ----------
        r : Responses
            Responses of N designs simulated on this problem's grid (``self.simulate``).

        Returns
        -------
        ndarray, shape (N, len(error_names))
            The errors (dimensionless) in the order of ``error_names``; rows the simulator
            masked (``r.valid`` False) get ``INFEASIBLE_ERROR``.
        """
        valid = np.asarray(r["valid"], dtype=bool)
        errors = np.full((valid.size, len(self.error_names)), INFEASIBLE_ERROR)
        if valid.any():
            for j, name in enumerate(self.error_names):
                key = self.catalog[name].key
                errors[valid, j] = normalized_rms(r[key][valid], self._target_on_grid[key], self.normalization)
        return errors

    def _chunked(self, X):
        """``(results, errors)`` of the numpy path in chunks of :data:`EVAL_CHUNK` designs:
        ``results`` keeps the per-design arrays (validity, ratios) the constraints read, not the
        series, so the memory is that of one chunk whatever the population."""
        parts, errors = [], []
        for i in range(0, X.shape[0], EVAL_CHUNK):
            r = self.simulate(X[i : i + EVAL_CHUNK], self.t, **self.model_options)
            errors.append(self.response_errors(r))
            parts.append({k: v for k, v in r.items() if isinstance(v, np.ndarray) and v.ndim == 1
                          and v.shape[0] == r["valid"].shape[0]})
        out = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        out["valid"] = out["valid"].astype(bool)
        return out, np.concatenate(errors)

    def _fused(self, X):
        """``(results, errors)`` from a fused kernel, or None to take the numpy path: ``results``
        holds ``valid`` and the per-design ratios the constraints read, ``errors`` (N, n_errors)
        the errors in the order of ``error_names``. The base class has no kernel."""
        return None

    @staticmethod
    def _validity(r, valid, g):
        """The ``"model validity"`` constraint (see the class notes), one value per design."""
        ratios = [np.asarray(v, dtype=float) for k, v in r.items() if k.endswith("_deflection_ratio")]
        with np.errstate(invalid="ignore"):
            worst = np.fmax.reduce(ratios) if ratios else np.zeros(valid.shape)
            c = np.nan_to_num(worst / SMALL_DEFORMATION - 1.0, nan=0.0, posinf=1e3)
            # masked for a reason no constraint shows: violated, so it can never pass as feasible
            silent = ~valid & (c <= 0) & np.all(g <= 0, axis=1)
        c[silent] = 1.0
        return np.minimum(c, 1e3)

    def _check_target_moves(self):
        """``normalization="target"`` divides by the target's range: refuse a constant target."""
        for name in self.error_names:
            key = self.catalog[name].key
            v = np.asarray(self._target_on_grid[key], dtype=float).reshape(self.t.size, -1)
            rng = v.max(axis=0) - v.min(axis=0)
            scale = np.abs(v).max(axis=0)
            for c in range(v.shape[1]):
                if not rng[c] > 1e-12 * scale[c]:
                    part = "" if v.shape[1] == 1 else f" ({'xy'[c]} coordinate)"
                    raise ValueError(
                        f"the target's {key}{part} is constant over the time grid (range "
                        f"{rng[c]:g} {self.catalog[name].unit}): normalization='target' divides the "
                        f"error by that range; give a target that moves, leave that response out, or use "
                        f"normalization='candidate'")

    def error_terms(self, errors: FloatArray, names: Sequence[str]) -> FloatArray:
        """Columns of the error matrix for the synthesis response ``names``."""
        return errors[:, [self.error_names.index(n) for n in names]]

    def weighted_sum(self, errors: FloatArray, weights: Mapping[str, float]) -> FloatArray:
        """``sum_n weights[n] * error_n`` per design, summed in a fixed order (not BLAS), so a
        design's objective does not depend on the batch it is evaluated in."""
        names = tuple(weights)
        cols = self.error_terms(errors, names)
        acc = weights[names[0]] * cols[:, 0]
        for j in range(1, len(names)):
            acc = acc + weights[names[j]] * cols[:, j]
        return acc[:, None]

    # -- helpers for users --------------------------------------------------------------------
    def responses(self, X: npt.ArrayLike) -> Responses:
        """All responses of designs ``X`` (paper units), simulated as this problem does."""
        return self.simulate(np.asarray(X, dtype=float), self.t, **self.model_options)

    def describe(self, x: npt.ArrayLike) -> str:
        """A readable table of one design: names, values, units, bounds, errors and constraints."""
        x = np.asarray(x, dtype=float).reshape(-1)
        res = self.evaluate(x[None, :], return_values_of=["F", "G", "E"], return_as_dictionary=True)
        lines = [f"{'variable':8s} {'value':>14s}  {'unit':7s} {'bounds':>24s}"]
        for j, (n, u) in enumerate(zip(self.variables, self.units)):
            lines.append(f"{n:8s} {x[j]:14.6g}  {u:7s} [{self.xl[j]:10.5g}, {self.xu[j]:10.5g}]")
        for j, n in enumerate(self.error_names):
            lines.append(f"error {n:22s} {res['E'][0, j]:.6g}")
        for j in range(self.n_obj):
            lines.append(f"objective f{j + 1:<19d} {res['F'][0, j]:.6g}")
        g = np.atleast_2d(res["G"])[0] if self.n_ieq_constr else []
        for j, v in enumerate(g):
            lines.append(f"constraint {self.constraint_names[j]:18s} {v:.6g} ({'ok' if v <= 0 else 'violated'})")
        lines.extend(self._undetermined_lines(x))
        return "\n".join(lines)

    def _undetermined_lines(self, x):
        from ._identifiability import undetermined_text

        return undetermined_text(self, x)

    def identifiability(self, x: npt.ArrayLike, rtol: float = 1e-6) -> Identifiability:
        """Which quantities the target determines at design ``x`` (paper units).

        Singular values of the Jacobian of every response term (divided by its target range)
        with respect to ``ln x``, by fourth-order central differences of step
        :data:`~flexmech_problems.problems._identifiability.FD_STEP` (one engine call for all
        perturbed designs), and the model's exact invariant groups (``docs/well_posed.md``).

        Parameters
        ----------
        x : array_like, shape (n_var,)
            A design in paper units (every value > 0).
        rtol : float
            Relative singular value below which a direction counts as undetermined.

        Returns
        -------
        Identifiability
            ``singular_values`` (relative, descending), ``rank``, ``null_directions`` (unit rows
            in ``ln x`` space), ``groups`` (readable invariant groups, e.g. ``"E*h^2/rho"``).

        Examples
        --------
        >>> from flexmech_problems import get_problem
        >>> get_problem("slider-crank-combined").identifiability([50, 350, 2660, 71e9, 1.5, 24]).rank
        3
        """
        from ._identifiability import identifiability

        return identifiability(self, x, rtol)

    def equivalent_designs(self, x: npt.ArrayLike, n: int = 20, seed: int | None = None) -> FloatArray:
        """Up to ``n`` designs inside the bounds with exactly the responses of ``x``.

        They differ from ``x`` along the model's exact invariances (equal scaling groups); drawn
        uniformly with ``numpy.random.default_rng(seed)``. Shape ``(m, n_var)``, paper units.

        Examples
        --------
        >>> from flexmech_problems import get_problem
        >>> get_problem("slider-crank-combined").equivalent_designs([50, 350, 2660, 71e9, 1.5, 24], n=5, seed=1).shape
        (5, 6)
        """
        from ._identifiability import equivalent_designs

        return equivalent_designs(self, x, n=n, seed=seed)

    def undetermined_variables(self, x: npt.ArrayLike) -> dict[str, tuple[float, float]]:
        """``{name: (low, high)}``: variables the target does not fix at ``x``, with their range
        (paper units) over the equivalent designs inside the bounds; empty for a well-posed one."""
        from ._identifiability import undetermined_ranges

        return undetermined_ranges(self, x)

    def _target_is_inside(self):
        d = self.target.design
        return d is not None and np.all(d >= self.xl) and np.all(d <= self.xu) and \
            self.target.model_options == self.model_options and self.target.t.size == self.t.size \
            and np.allclose(self.target.t, self.t)

    def _calc_pareto_set(self, *args, **kwargs):
        if self._target_is_inside():
            return self.target.design[None, :]
        return None

    def _calc_pareto_front(self, *args, **kwargs):
        # the target design reproduces its own responses: every error is exactly 0 there
        if self._target_is_inside():
            return np.zeros((1, self.n_obj))
        return None
