"""Internal time grid of a simulation and assembly of the per-chunk results."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import MAX_STEPS
from .responses import Responses

__all__ = ["InternalGrid", "internal_grid", "finish"]


@dataclass(frozen=True)
class InternalGrid:
    """Uniform grid of step ``h`` from ``-h`` to ``(n_nodes - 2) h`` (s).

    The propagator's outputs are at ``0, h, ...``; ``output_nodes`` picks the requested times.
    """

    h: float
    times: np.ndarray
    output_nodes: np.ndarray | slice

    @property
    def n_nodes(self) -> int:
        return self.times.size


def internal_grid(dt, n_pre, n_t, max_step):
    """Refine the output step ``dt`` into ``ceil(dt / max_step)`` equal steps if needed."""
    steps = (n_pre + n_t - 1) * np.ceil(dt / max_step - 1e-9)  # float: no overflow on a huge span
    if steps > MAX_STEPS:
        raise ValueError(
            f"the time grid needs {steps:.4g} internal steps from 0 to {(n_pre + n_t - 1) * dt:.6g} s "
            f"(max_step = {max_step:g} s); at most {MAX_STEPS} are simulated in one call (memory grows "
            f"with the number of steps): simulate a shorter span or raise max_step"
        )
    r = max(1, int(np.ceil(dt / max_step - 1e-9)))
    h = dt / r
    n_out = (n_pre + n_t - 1) * r + 1  # propagator outputs at 0 .. last requested time
    times = h * np.arange(-1, n_out + 1)
    # a slice (a view, no copy) picks the outputs; as an array it indexes the kinematics
    return InternalGrid(h, times, slice(r * n_pre, r * (n_pre + n_t - 1) + 1, r))


def finish(parts, t, valid, reason, design, single, assembles=None):
    """Concatenate chunks, blank invalid designs with NaN, add the grid and masks.

    Time responses of every invalid design are NaN. Per-design scalars (frequencies, buckling
    and deflection ratios: arrays without a time axis) stay for designs that assemble but were
    masked for another reason (e.g. buckling), since they say why. A design whose results are
    not finite (an overflow far outside real mechanisms) is masked too: a valid design never
    has a NaN or infinite response, except a buckling safety factor, which is +inf for a link
    never in compression.
    """
    out = Responses({k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
    assembles = valid if assembles is None else assembles
    floats = {k: v for k, v in out.items() if v.dtype.kind == "f"}
    with np.errstate(invalid="ignore"):
        finite = np.ones(valid.shape, dtype=bool)
        for k, v in floats.items():
            # a buckling safety factor is +inf, legitimately, for a link never in compression
            # (e.g. over a short time grid); only NaN says it overflowed
            ok = ~np.isnan(v) if k.endswith("_buckling_safety") else np.isfinite(v)
            finite &= ok.reshape(v.shape[0], -1).all(axis=1)
    overflow = valid & ~finite
    if overflow.any():
        valid = valid & finite
        assembles = assembles & finite
        reason = np.where(overflow, "the simulation is not finite (an overflow): the design lies far "
                          "outside the range of real mechanisms", reason)
    for k, v in floats.items():
        # frequencies and ratios are per design (their second axis is not time, whatever its size)
        per_design = v.ndim == 1 or k.endswith("frequencies")
        v[~(assembles if per_design else valid)] = np.nan
    out["t"] = t
    out["valid"] = valid
    out["reason"] = reason
    out["design"] = design
    if single:
        for k in list(out):
            if k != "t":
                out[k] = out[k][0]
    return out
