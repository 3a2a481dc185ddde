"""The container returned by the simulators, and the paper's default time grid."""

from __future__ import annotations

import numpy as np

from ._checks import check_time_grid  # the grid check, public here beside the default grid

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["Responses", "check_time_grid", "default_time_grid", "PAPER_T_END", "PAPER_N_POINTS"]

PAPER_T_END = 0.48  # s, two crank revolutions at 26.18 rad/s (Section 2.2)
PAPER_N_POINTS = 121  # one sample every 0.004 s


def default_time_grid() -> npt.NDArray[np.float64]:
    """The paper's output grid: 121 points from 0 to 0.48 s (s)."""
    return np.linspace(0.0, PAPER_T_END, PAPER_N_POINTS)


class Responses(dict):
    """Time responses of a batch of designs (a ``dict`` with a few conveniences).

    Keys hold arrays whose first axis is the design (dropped when a single design was given) and
    second axis the time grid ``r["t"]`` (s). All values are SI. ``r["valid"]`` (bool per design)
    and ``r["reason"]`` (``""`` or why a design cannot assemble) must be read before using a
    design's rows: an invalid design's responses are NaN by construction, never silently.
    """

    @property
    def t(self) -> np.ndarray:
        """Output time grid in s."""
        return self["t"]

    @property
    def valid(self) -> np.ndarray:
        """Boolean mask of designs that assemble over the whole motion."""
        return self["valid"]

    @property
    def reason(self) -> np.ndarray:
        """Per design, ``""`` or the reason it was masked."""
        return self["reason"]

    def __repr__(self) -> str:  # pragma: no cover - cosmetic
        keys = ", ".join(k for k in self if k not in ("t", "valid", "reason"))
        n = np.size(self["valid"])
        return f"Responses({n} design(s), {len(self['t'])} samples: {keys})"
