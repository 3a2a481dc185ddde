"""Target responses: from a reference design (the paper's way) or from measured data."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

from ..mechanics import ModelOptions, get_mechanism, list_mechanisms
from .catalog import responses_of

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Callable, Iterable, Mapping
    from typing import Any


    import numpy.typing as npt

__all__ = ["Target", "write_series_csv", "CSV_COLUMN"]

# accepted units per SI unit, with the factor that converts to SI
_UNITS = {
    "s": {"s": 1.0, "ms": 1e-3},
    "m": {"m": 1.0, "mm": 1e-3},
    "m/s": {"m/s": 1.0, "mm/s": 1e-3},
    "m/s^2": {"m/s^2": 1.0, "m/s2": 1.0, "mm/s^2": 1e-3, "mm/s2": 1e-3},
}
#: a CSV column header ``name [unit]``
CSV_COLUMN = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[\s*([^\]]+?)\s*\]\s*$")
MIN_SAMPLES = 4


def _engine_keys(mechanism):
    return {spec.key: spec for spec in responses_of(mechanism).values()}


def _infer_mechanism(keys):
    for mech in list_mechanisms():
        if set(keys) <= set(_engine_keys(mech)):
            return mech
    allowed = {m: sorted(_engine_keys(m)) for m in list_mechanisms()}
    raise ValueError(f"responses {sorted(keys)} do not belong to one mechanism; allowed: {allowed}")


class Target:
    """Target responses of one mechanism on a time grid, in SI units.

    Build one with :meth:`from_design`, :meth:`from_arrays` or :meth:`from_csv`; a problem
    resamples it onto its own grid. ``responses`` maps engine response names (e.g.
    ``"slider_velocity"``, ``"coupler_midpoint"``) to arrays of shape (n_t,) or (n_t, 2).

    Attributes
    ----------
    mechanism : str
        ``"slider-crank"`` or ``"four-bar"``.
    t : ndarray
        Times in s.
    responses : dict of ndarray
    design : ndarray or None
        The reference design (paper units) when the target was simulated from one.
    model_options : dict
        The simulation options used for a design target.
    """

    def __init__(self, mechanism: str, t: npt.ArrayLike, responses: Mapping[str, npt.ArrayLike],
                 design: npt.ArrayLike | None = None, model_options: Mapping[str, Any] | None = None,
                 source: str = "") -> None:
        if mechanism not in list_mechanisms():
            raise ValueError(f"mechanism must be one of {list_mechanisms()}; got {mechanism!r}")
        self.mechanism = mechanism
        self.t = _real("t", t)
        self.responses = {k: _real(k, v) for k, v in responses.items()}
        self.design = None if design is None else _real("design", design)
        self.model_options = dict(model_options or {})
        self.source = source
        self._check()

    # -- constructors -------------------------------------------------------------------------
    @classmethod
    def from_design(cls, mechanism: str, design: npt.ArrayLike, t: npt.ArrayLike | None = None, *,
                    options: ModelOptions | None = None, **model_options: Any) -> Target:
        """Responses of a reference design (paper units), simulated with ``model_options``.

        ``options`` (a :class:`~flexmech_problems.ModelOptions`) gives the model options in one
        object instead of keywords (its fields the mechanism accepts); the target's
        ``model_options`` then hold them as a dict. ``t`` is in s.

        Examples
        --------
        >>> tg = Target.from_design("slider-crank", [50, 350, 2660, 71e9, 1.5, 24])
        >>> sorted(tg.available)
        ['acceleration', 'displacement', 'velocity']
        """
        if mechanism not in list_mechanisms():
            raise ValueError(f"mechanism must be one of {list_mechanisms()}; got {mechanism!r}")
        spec = get_mechanism(mechanism)
        if options is not None:
            if model_options:
                raise TypeError(f"give the model options either as options=ModelOptions(...) or as keywords, not "
                                f"both; got options= and {', '.join(sorted(model_options))}")
            model_options = spec.keywords(options)
        sim = spec.simulator
        design = _real("design", design)
        if design.ndim != 1:
            raise ValueError(f"design must be one design vector; got shape {design.shape}")
        r = sim(design, t, **model_options)
        if not r.valid:
            raise ValueError(f"the target design {design.tolist()} is not valid: {r.reason}")
        data = {spec.key: r[spec.key] for spec in responses_of(mechanism).values()}
        return cls(mechanism, r.t, data, design, model_options, source="design")

    @classmethod
    def from_arrays(cls, t: npt.ArrayLike, mechanism: str | None = None,
                    **responses: npt.ArrayLike) -> Target:
        """Measured responses given as arrays (SI) on the times ``t`` (s).

        Paths are (n_t, 2) arrays; the mechanism is inferred from the names when not given.
        Complex arrays are refused (their imaginary part would be dropped).

        Examples
        --------
        >>> t = np.linspace(0, 0.48, 241)
        >>> tg = Target.from_arrays(t, slider_velocity=-1.3 * np.sin(26.18 * t))
        >>> tg.available
        ('velocity',)
        """
        if not responses:
            raise ValueError("give at least one response, e.g. slider_velocity=array")
        mechanism = mechanism or _infer_mechanism(responses)
        return cls(mechanism, t, responses, source="arrays")

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], mechanism: str | None = None) -> Target:
        """Measured responses from a CSV file with a header ``name [unit]`` per column.

        The first column is ``t [s]`` (or ``[ms]``); the others are response names with their
        unit, e.g. ``slider_velocity [m/s]``, ``rod_midpoint_deflection [mm]``; a path is two
        columns ``coupler_midpoint_x [m]`` and ``coupler_midpoint_y [m]``. Values are converted
        to SI. The file is UTF-8 (a byte-order mark is accepted). Errors name the file and the
        line or column at fault; a missing file raises ``FileNotFoundError``.
        """
        if not isinstance(path, (str, Path)) and not hasattr(path, "__fspath__"):
            raise TypeError(f"path must be a file path (str or os.PathLike); got {type(path).__name__}")
        path = Path(path)
        try:
            raw = path.read_bytes()
        except FileNotFoundError:
            raise FileNotFoundError(2, f"target file {path} does not exist", str(path)) from None
        except OSError as exc:
            raise ValueError(f"cannot read target file {path}: {exc.strerror or exc}") from None
        try:
            text = raw.decode("utf-8-sig")  # a byte-order mark (spreadsheet exports) is dropped
        except UnicodeDecodeError as exc:
            raise ValueError(f"{path}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); "
                             "save the file as UTF-8 (CSV UTF-8 in a spreadsheet)") from None
        try:
            rows = list(csv.reader(line for line in text.splitlines() if line.strip()))
        except csv.Error as exc:
            raise ValueError(f"{path}: not a readable CSV file ({exc})") from None
        if not rows:
            raise ValueError(f"{path}: the file is empty")
        header = rows[0]
        cols: list[tuple[str, str]] = []
        for j, h in enumerate(header):
            m = CSV_COLUMN.match(h)
            if not m:
                raise ValueError(f"{path}: column {j + 1} header {h!r} must read 'name [unit]', e.g. 'slider_velocity [m/s]'")
            if any(m.group(1) == c[0] for c in cols):
                first = 1 + [c[0] for c in cols].index(m.group(1))
                raise ValueError(f"{path}: column {m.group(1)!r} appears twice (columns {first} and {j + 1}); "
                                 "keep one")
            cols.append((m.group(1), m.group(2)))
        if cols[0][0] != "t":
            raise ValueError(f"{path}: the first column must be the time 't [s]'; got {header[0]!r}")
        values = np.empty((len(rows) - 1, len(cols)))
        for i, row in enumerate(rows[1:], start=2):
            if len(row) != len(cols):
                raise ValueError(f"{path}: line {i} has {len(row)} values; the header has {len(cols)} columns")
            for j, cell in enumerate(row):
                try:
                    v = float(cell)
                except ValueError:
                    raise ValueError(f"{path}: line {i}, column {cols[j][0]!r}: {cell!r} is not a number") from None
                if not np.isfinite(v):
                    raise ValueError(f"{path}: line {i}, column {cols[j][0]!r}: value {cell!r} is not finite")
                values[i - 2, j] = v
        names = [c[0] for c in cols[1:]]
        keys = sorted({n[:-2] if n.endswith(("_x", "_y")) else n for n in names})
        mechanism = mechanism or _infer_mechanism(keys)
        specs = _engine_keys(mechanism)
        t = values[:, 0] * _convert(path, "t", cols[0][1], "s")
        data = {}
        for key in keys:
            if key not in specs:
                raise ValueError(f"{path}: unknown response column {key!r} for the {mechanism}; allowed: {sorted(specs)}")
            spec = specs[key]
            if spec.path:
                parts = []
                for axis in ("x", "y"):
                    name = f"{key}_{axis}"
                    if name not in names:
                        raise ValueError(f"{path}: the path {key!r} needs both columns {key}_x and {key}_y; {name} is missing")
                    j = 1 + names.index(name)
                    parts.append(values[:, j] * _convert(path, name, cols[j][1], spec.unit))
                data[key] = np.stack(parts, axis=-1)
            else:
                j = 1 + names.index(key)
                data[key] = values[:, j] * _convert(path, key, cols[j][1], spec.unit)
        return cls(mechanism, t, data, source=str(path))

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write the target as CSV in SI units (readable by :meth:`from_csv`)."""
        specs = _engine_keys(self.mechanism)
        write_series_csv(path, self.t, self.responses, lambda key: specs[key].unit)

    # -- use ----------------------------------------------------------------------------------
    @property
    def available(self) -> tuple[str, ...]:
        """Synthesis response names this target can serve (e.g. ``("velocity",)``)."""
        return tuple(n for n, s in responses_of(self.mechanism).items() if s.key in self.responses)

    def require(self, names: Iterable[str]) -> None:
        """Raise a clear error if any synthesis response in ``names`` is missing."""
        missing = [n for n in names if n not in self.available]
        if missing:
            have = ", ".join(self.available) or "none"
            raise ValueError(
                f"the target has no data for {', '.join(missing)} (it provides: {have}); give those "
                f"responses or choose a synthesis among: {have}"
            )

    def on_grid(self, t: npt.ArrayLike) -> dict[str, npt.NDArray[np.float64]]:
        """The responses linearly interpolated onto the times ``t`` (s), which it must cover."""
        t = np.asarray(t, dtype=float)
        span = self.t[-1] - self.t[0]
        tol = 1e-9 * max(span, 1.0)
        if t[0] < self.t[0] - tol or t[-1] > self.t[-1] + tol:
            raise ValueError(
                f"the target covers {self.t[0]:g} to {self.t[-1]:g} s but the problem's grid needs "
                f"{t[0]:g} to {t[-1]:g} s; give data over the whole span"
            )
        if self.t.size == t.size and np.allclose(self.t, t, rtol=0, atol=tol):
            return dict(self.responses)
        out = {}
        for k, v in self.responses.items():
            if v.ndim == 2:
                out[k] = np.stack([np.interp(t, self.t, v[:, c]) for c in range(2)], axis=-1)
            else:
                out[k] = np.interp(t, self.t, v)
        return out

    def _check(self):
        t = self.t
        if t.ndim != 1 or t.size < MIN_SAMPLES:
            raise ValueError(f"the target's time must be 1-D with at least {MIN_SAMPLES} samples; got shape {t.shape}")
        if not np.all(np.isfinite(t)):
            i = int(np.flatnonzero(~np.isfinite(t))[0])
            raise ValueError(f"the target's time has a non-finite value at sample {i} (line {i + 2} of a CSV)")
        d = np.diff(t)
        if np.any(d <= 0):
            i = int(np.flatnonzero(d <= 0)[0]) + 1
            raise ValueError(
                f"the target's time must increase strictly: sample {i} (line {i + 2} of a CSV) has "
                f"t = {t[i]:.9g} s after {t[i - 1]:.9g} s"
            )
        specs = _engine_keys(self.mechanism)
        if not self.responses:
            raise ValueError("the target holds no response")
        for k, v in self.responses.items():
            if k not in specs:
                raise ValueError(f"unknown response {k!r} for the {self.mechanism}; allowed: {sorted(specs)}")
            want = (t.size, 2) if specs[k].path else (t.size,)
            if v.shape != want:
                raise ValueError(f"response {k!r} must have shape {want} to match t; got {v.shape}")
            bad = ~np.isfinite(v)
            if bad.any():
                i = int(np.flatnonzero(bad.reshape(t.size, -1).any(axis=1))[0])
                raise ValueError(f"response {k!r} has a non-finite value at sample {i} (line {i + 2} of a CSV)")

    def __repr__(self):  # pragma: no cover - cosmetic
        return (f"Target({self.mechanism!r}, {self.t.size} samples over {self.t[0]:g}-{self.t[-1]:g} s, "
                f"responses={list(self.responses)}, source={self.source!r})")


def write_series_csv(path: str | os.PathLike[str], t: npt.ArrayLike, series: Mapping[str, npt.ArrayLike],
                     unit_of: Callable[[str], str]) -> None:
    """Write time series as CSV: ``t [s]`` then ``name [unit]`` columns, a path as ``_x``/``_y``.

    ``series`` maps names to (n_t,) or (n_t, 2) arrays and ``unit_of(name)`` gives each unit.
    This is the format :meth:`Target.from_csv` reads; values are written with full precision
    (NaN as ``nan``).
    """
    header, cols = ["t [s]"], [np.asarray(t, dtype=float)]
    for key, v in series.items():
        v = np.asarray(v, dtype=float)
        unit = unit_of(key)
        if v.ndim == 2:
            header += [f"{key}_x [{unit}]", f"{key}_y [{unit}]"]
            cols += [v[:, 0], v[:, 1]]
        else:
            header.append(f"{key} [{unit}]")
            cols.append(v)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in np.column_stack(cols):
            w.writerow([repr(float(x)) for x in row])


def _real(name, values):
    """A float array of real numbers, with a clear error for complex, text or ragged input."""
    try:
        raw = np.asarray(values)
    except ValueError:
        raise ValueError(f"{name} must be a numeric array; got ragged or mixed data") from None
    if raw.dtype.kind == "c":
        raise ValueError(f"{name} must be real; got a complex array (the imaginary part would be dropped)")
    try:
        return np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a numeric array; got dtype {raw.dtype}") from None


def _convert(path, column, unit, si):
    table = _UNITS[si]
    if unit not in table:
        raise ValueError(f"{path}: column {column!r} has unit {unit!r}; expected one of {', '.join(table)}")
    return table[unit]

