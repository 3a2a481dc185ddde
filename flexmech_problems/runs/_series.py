"""Time series on disk: the CSV format of results directories and targets, and response units.

Shared by the runs (which write the files) and the reports (which read them back), so that
neither imports the other.
"""

from __future__ import annotations

import csv

import numpy as np

from ..synthesis.target import CSV_COLUMN
from ..synthesis.target import write_series_csv as _write_series_csv
from ._parsing import InputError

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping

    import numpy.typing as npt

    from .._typing import FloatArray

__all__ = ["read_series_csv", "series_unit", "write_series_csv"]


def series_unit(key: str) -> str:
    """SI unit of an engine response by its name (``"slider_velocity"`` -> ``"m/s"``)."""
    if key.endswith("_force"):
        return "N"
    if key.endswith("_angle"):
        return "rad"
    if key.endswith("_velocity"):
        return "m/s"
    if key.endswith("_acceleration"):
        return "m/s^2"
    return "m"


def write_series_csv(path: str | os.PathLike[str], t: npt.ArrayLike,
                     series: Mapping[str, npt.ArrayLike]) -> None:
    """Write time series as CSV: ``t [s]`` then ``name [unit]`` columns (paths as ``_x``/``_y``).

    The format is the one :meth:`flexmech_problems.Target.from_csv` reads, so an optimum's
    responses can serve as a target. NaN (a design that could not be simulated) is written
    ``nan``.
    """
    _write_series_csv(path, t, series, series_unit)


def read_series_csv(path: str | os.PathLike[str]) -> tuple[FloatArray, dict[str, FloatArray]]:
    """Read a file written by :func:`write_series_csv` (or ``Target.to_csv``).

    Returns
    -------
    (ndarray, dict)
        The times (s) and ``{name: array}`` in the file's units (SI for files written here);
        ``name_x``/``name_y`` column pairs become (n_t, 2) paths.
    """
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r]
    names = []
    for h in rows[0]:
        m = CSV_COLUMN.match(h)
        if not m:
            raise InputError(f"{path}: column header {h!r} must read 'name [unit]'")
        names.append(m.group(1))
    data = np.array([[float(c) for c in r] for r in rows[1:]], dtype=float).reshape(len(rows) - 1, len(names))
    t = data[:, 0]
    out, j = {}, 1
    while j < len(names):
        n = names[j]
        if n.endswith("_x") and j + 1 < len(names) and names[j + 1] == n[:-2] + "_y":
            out[n[:-2]] = data[:, j:j + 2].copy()
            j += 2
        else:
            out[n] = data[:, j].copy()
            j += 1
    return t, out
