"""Input validation shared by the simulators: clear errors that name the parameter.

Three tiers, from the hard to the soft:

* *errors* (``ValueError``/``TypeError``): not a number, complex, not finite, not > 0, a wrong
  shape, an option of the wrong type, a grid too long to simulate;
* *masks*: a design whose value lies outside the range the model can compute at all
  (:data:`NUMERIC_RANGE`, e.g. ``l3 = 1e300 mm``) is masked per row (``valid`` False, with its
  reason) while the rest of the batch simulates;
* *warnings* (:class:`ImplausibleInputWarning`): values far outside real engineering materials
  and sizes (:data:`PLAUSIBLE_RANGE`), most likely a unit slip; one warning per call.
"""

from __future__ import annotations

import numbers
import warnings

import numpy as np

__all__ = [
    "ImplausibleInputWarning",
    "MAX_ELEMENTS",
    "MAX_STEPS",
    "NUMERIC_RANGE",
    "PLAUSIBLE_RANGE",
    "as_design_array",
    "design_rows",
    "check_bool",
    "check_choice",
    "check_int",
    "check_positive_scalar",
    "check_time_grid",
    "fmt",
    "numeric_range_mask",
    "warn_implausible",
]

#: most dyad elements per flexible link: the modal basis has ``2 n`` bending and ``n`` axial
#: modes and the cost grows with their square (the convergence study, ``docs/validation.md``,
#: is converged to 1e-4 by 8 elements; 64 takes about a second per design)
MAX_ELEMENTS = 64
ELEMENTS_WHY = (" (the cost grows with the square of the element count and the responses converge to "
                "1e-4 by 8 elements, docs/validation.md)")
#: most internal time steps of one simulation: the propagator keeps (steps, modes, 128 designs)
#: arrays in memory, about 50 MB each at this size with the default mesh; it is 400 s of motion
#: at the paper's 4 ms step, 1,700 crank revolutions where the paper simulates 2
MAX_STEPS = 100_000

#: per unit, the range (in that unit) outside which the model cannot compute a design at all
#: (its frequencies, loads or deflections overflow or vanish in double precision): such a design
#: is masked, not simulated. Far outside any real mechanism (see PLAUSIBLE_RANGE).
NUMERIC_RANGE = {
    "length": (1e-3, 1e7),  # mm: 1 micrometre to 10 km
    "section": (1e-4, 1e6),  # mm
    "kg/m^3": (1e-2, 1e8),
    "Pa": (1e-2, 1e21),  # up to 1e9 times steel's: the rigid-limit checks stiffen E by 1e6
    "rad/s": (1e-6, 1e5),  # the crank speed: up to about a million rpm
    "kg": (0.0, 1e6),  # the slider mass
}

#: per unit, the range of real engineering links; outside it a value is most likely a unit slip
#: and a warning says so. Sources: densities from about 100 kg/m^3 (rigid foams) to 22,590 kg/m^3
#: (osmium, the densest element; CRC Handbook of Chemistry and Physics); Young's moduli from
#: about 0.1 GPa (soft structural polymers) to about 1.2 TPa (diamond) (M. F. Ashby, Materials
#: Selection in Mechanical Design, 4th ed., 2011, Ch. 4 property charts); link lengths from 1 mm
#: to 10 m and section dimensions from 0.05 mm to 500 mm.
PLAUSIBLE_RANGE = {
    "length": (1.0, 1e4),
    "section": (0.05, 500.0),
    "kg/m^3": (100.0, 25_000.0),
    "Pa": (1e8, 1.2e12),
}


class ImplausibleInputWarning(UserWarning):
    """A design value far outside real materials or sizes: most likely a unit slip."""


def fmt(value) -> str:
    """A number as plain text (``-50.0``, ``1e+300``), never a numpy repr like ``np.float64(-50.0)``."""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (numbers.Integral, np.integer)):
        return str(int(value))
    if isinstance(value, (numbers.Real, np.floating)):
        return repr(float(value))
    if isinstance(value, (numbers.Complex, np.complexfloating)):
        return repr(complex(value))
    return repr(value)


def _real_array(x, what):
    """``np.asarray(x, float)`` that refuses complex input instead of dropping its imaginary part."""
    raw = np.asarray(x) if not isinstance(x, np.ndarray) else x
    if raw.dtype.kind == "c" or (raw.dtype == object and any(isinstance(v, complex) for v in raw.ravel())):
        raise ValueError(f"{what} must be real; got a complex array (the imaginary part would be dropped)")
    return np.asarray(raw, dtype=float)


def design_rows(x, names, what="design", label=""):
    """Return ``(X, single)``: ``x`` as real (N, n_var) floats, one design per row (``single``
    when ``x`` was one row); refuses complex, non-numeric, mis-shaped and empty input, naming the
    columns (``label`` follows them in the shape error, e.g. a linkage's name)."""
    n_var = len(names)
    try:
        arr = _real_array(x, what)
    except (TypeError, ValueError) as exc:
        if "complex" in str(exc):
            raise
        raise ValueError(f"{what} must be a numeric array of shape (N, {n_var}) or ({n_var},); {exc}") from None
    single = arr.ndim == 1
    if single:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n_var:
        raise ValueError(
            f"{what} must have shape (N, {n_var}) or ({n_var},) with columns "
            f"{', '.join(names)}{label}; got shape {np.shape(x)}"
        )
    if arr.shape[0] == 0:
        raise ValueError(f"{what} array is empty (shape {arr.shape})")
    return arr, single


def as_design_array(x, names, units, what="design"):
    """Return ``(X, single)`` with ``X`` of shape (N, n_var) float, checked finite and positive."""
    arr, single = design_rows(x, names, what)
    # one test of the whole array (the per-column loop below only names the first offender)
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        _first_bad_design(arr, names, units, what)
    return arr, single


def _first_bad_design(arr, names, units, what):
    for j, (name, unit) in enumerate(zip(names, units)):
        col = arr[:, j]
        bad = ~np.isfinite(col) | (col <= 0)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"{name} ({unit}) must be finite and > 0; got {fmt(col[i])} in {what} row {i}"
            )


def _kind(name, unit):
    if unit == "mm":
        return "section" if name in ("h", "a") else "length"
    return unit


def _bounds_of(table, names, units):
    """``(low, high)`` arrays of a range table (NUMERIC_RANGE, PLAUSIBLE_RANGE) for columns
    ``names``/``units``, built once per combination."""
    key = (id(table), tuple(names), tuple(units))
    hit = _BOUNDS.get(key)
    if hit is None:
        pairs = [table[_kind(n, u)] for n, u in zip(names, units)]
        hit = _BOUNDS[key] = (np.array([p[0] for p in pairs], dtype=float), np.array([p[1] for p in pairs], dtype=float))
    return hit


_BOUNDS: dict = {}


def numeric_range_mask(x, names, units):
    """Rows of ``x`` (N, n_var) inside :data:`NUMERIC_RANGE` and, for the others, why not."""
    ok = np.ones(x.shape[0], dtype=bool)
    reason = np.full(x.shape[0], "", dtype=object)
    lo, hi = _bounds_of(NUMERIC_RANGE, names, units)
    if x.ndim == 2 and x.shape[1] == lo.size and not ((x < lo) | (x > hi)).any():
        return ok, reason  # every row inside: nothing to name (the common case, one test)
    for j, (name, unit) in enumerate(zip(names, units)):
        lo, hi = NUMERIC_RANGE[_kind(name, unit)]
        out = (x[:, j] < lo) | (x[:, j] > hi)
        for i in np.flatnonzero(out & ok):  # only the few rows masked: no loop in the hot path
            reason[i] = (f"{name} = {x[i, j]:g} {unit} is outside the range the model can compute "
                         f"({lo:g} to {hi:g} {unit})")
        ok &= ~out
    return ok, reason


def _slip(name, unit, v):
    """The likely unit slip behind an implausible value, as a question."""
    kind = _kind(name, unit)
    lo, hi = PLAUSIBLE_RANGE[kind]
    if kind == "Pa":
        if v < lo:
            if v < 1e4:
                return f"did you mean {v:g}e9 Pa ({v:g} GPa)?"
            return f"did you mean {v:g}e6 Pa ({v:g} MPa)?"
        return "no engineering material is stiffer than diamond (about 1.2e12 Pa)"
    if kind == "kg/m^3":
        if v < lo:
            return f"did you mean {v * 1e3:g} kg/m^3 ({v:g} g/cm^3)?"
        return f"the densest element (osmium) is 22,590 kg/m^3; did you mean {v / 1e3:g} kg/m^3 ({v:g} g/m^3)?"
    if v < lo:
        return f"lengths are in mm: did you mean {v * 1e3:g} mm ({v:g} m)?"
    return f"lengths are in mm: did you mean {v / 1e3:g} mm ({v:g} micrometres)?"


def warn_implausible(values, names, units, stacklevel=3):
    """One :class:`ImplausibleInputWarning` naming every implausible input of this call.

    ``values`` is a 2-D array (N, n_var) of designs or a 1-D array of scalar options, in the
    order of ``names``/``units``. The first offending value of each variable is named.
    """
    arr = np.atleast_2d(np.asarray(values, dtype=float))
    lo, hi = _bounds_of(PLAUSIBLE_RANGE, names, units)
    if arr.ndim == 2 and arr.shape[1] == lo.size and not ((arr < lo) | (arr > hi)).any():
        return  # every value plausible (the common case, one test)
    notes = []
    for j, (name, unit) in enumerate(zip(names, units)):
        lo, hi = PLAUSIBLE_RANGE[_kind(name, unit)]
        col = arr[:, j]
        bad = (col < lo) | (col > hi)
        if bad.any():
            v = float(col[np.flatnonzero(bad)[0]])
            more = f" (and {int(bad.sum()) - 1} more rows)" if bad.sum() > 1 else ""
            notes.append(f"{name} = {v:g} {unit}{more} is outside real links ({lo:g} to {hi:g} {unit}): "
                         f"{_slip(name, unit, v)}")
    if notes:
        warnings.warn("implausible input, probably a unit slip: " + "; ".join(notes),
                      ImplausibleInputWarning, stacklevel=stacklevel)


def check_positive_scalar(value, name, unit, allow_zero=False, upper=None):
    """A finite real scalar > 0 (or >= 0); returns it as float."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ValueError(f"{name} ({unit}) must be a real number; got {fmt(value)}")
    v = float(value)
    ok = np.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if upper is not None:
        ok = ok and v < upper
    if not ok:
        rng = f"in [0, {upper:g})" if allow_zero and upper is not None else (">= 0" if allow_zero else "> 0")
        raise ValueError(f"{name} ({unit}) must be finite and {rng}; got {fmt(value)}")
    return v


def check_in_range(value, name, unit, low, high):
    """A finite real scalar in ``[low, high]``; returns it as float."""
    v = check_positive_scalar(value, name, unit)
    if not low <= v <= high:
        raise ValueError(f"{name} ({unit}) must lie in [{low:g}, {high:g}] {unit} for the model to compute; "
                         f"got {fmt(value)}")
    return v


def check_choice(value, name, choices):
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}; got {fmt(value)}")
    return value


def check_bool(value, name):
    """``True`` or ``False`` (or a numpy bool), never a string such as ``"no"`` read as True."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False; got {fmt(value)}")
    return bool(value)


def check_int(value, name, minimum, maximum=None, why=""):
    bad = isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer))
    if bad or value < minimum or (maximum is not None and value > maximum):
        rng = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise ValueError(f"{name} must be an integer {rng}; got {fmt(value)}{why}")
    return int(value)


def check_time_grid(t):
    """A uniform, increasing time grid starting at or after 0 whose start is a whole number of steps.

    Returns ``(t, dt, n_pre)`` where ``n_pre`` is the number of output steps from 0 to ``t[0]``.
    A grid stored in single precision (float32) is checked to its own precision.
    """
    # a float64 grid checked before (a problem passes its own at every evaluation): the same
    # answer without the checks, keyed by its values
    key = t.tobytes() if type(t) is np.ndarray and t.dtype == np.float64 and t.ndim == 1 else None
    if key is not None and key in _GRIDS_CHECKED:
        return (t, *_GRIDS_CHECKED[key])
    out = _check_time_grid(t)
    if key is not None:
        if len(_GRIDS_CHECKED) >= 64:  # bounded: a few grids per process in practice
            _GRIDS_CHECKED.clear()
        _GRIDS_CHECKED[key] = out[1:]
    return out


_GRIDS_CHECKED: dict = {}


def _check_time_grid(t):
    raw = t
    try:
        t = _real_array(t, "t (s)")
    except TypeError:
        raise ValueError("t (s) must be a 1-D numeric array") from None
    except ValueError as exc:
        if "complex" in str(exc):
            raise
        raise ValueError("t (s) must be a 1-D numeric array") from None
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t (s) must be a 1-D array of at least 2 times; got shape {t.shape}")
    if t.size > MAX_STEPS:
        raise ValueError(f"t (s) has {t.size} samples; at most {MAX_STEPS} are simulated in one call "
                         "(memory grows with the number of steps): simulate shorter spans")
    if not np.all(np.isfinite(t)):
        i = int(np.flatnonzero(~np.isfinite(t))[0])
        raise ValueError(f"t (s) must be finite; got {fmt(t[i])} at index {i}")
    if t[0] < 0:
        raise ValueError(f"t (s) must start at or after 0 (the crank angle is 0 at t = 0); got t[0] = {fmt(t[0])}")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0])
        raise ValueError(f"t (s) must be strictly increasing; t[{i + 1}] = {fmt(t[i + 1])} <= t[{i}] = {fmt(t[i])}")
    step = (t[-1] - t[0]) / (t.size - 1)
    # the input's own rounding: float32 times carry errors of ~1e-7 of their magnitude
    in_dtype = np.asarray(raw).dtype if hasattr(raw, "dtype") else np.dtype(float)
    eps = np.finfo(in_dtype).eps if in_dtype.kind == "f" else np.finfo(float).eps
    tol = max(1e-9 * step, 4.0 * eps * float(np.abs(t).max())) + 1e-15
    if np.max(np.abs(dt - step)) > tol:
        raise ValueError(
            "t (s) must be uniformly spaced (the propagator is exact on a uniform grid); "
            f"steps range from {dt.min():.6g} to {dt.max():.6g} s. Resample the data onto a uniform grid."
        )
    n_pre = t[0] / step
    if abs(n_pre - round(n_pre)) > max(1e-6, tol / step):
        raise ValueError(
            f"t[0] = {fmt(t[0])} s must be 0 or a whole number of steps ({step:.6g} s) after 0"
        )
    if eps > np.finfo(float).eps:  # a single-precision grid: the uniform grid it stands for
        t = (round(n_pre) + np.arange(t.size)) * step
    return t, step, int(round(n_pre))
