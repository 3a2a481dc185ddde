"""Fused compiled evaluation of four-bar designs against a target: Eq. 24 errors only.

:func:`four_bar_errors` computes, for a population, what a synthesis problem reads from
:func:`~flexmech_problems.simulate_four_bar` (the validity mask, both links' buckling and
deflection ratios) and the normalised RMS errors (Eqs. 24, 30) of the crank, coupler and
follower midpoint paths and of both links' midpoint deflections against a target, without
building response series. One compiled pass per design does the closed-form kinematics, the
modal loads of both links, their axial forces and the joint force at ``C``, the buckling
screening (a Cholesky test of the modal stiffness at the instant of largest compression, the
positive-definiteness test of :func:`~flexmech_problems.mechanics._link.buckling`), the exact
modal propagation of the ten modes (default model) with the links' geometric and centripetal
coupling, the divergence test, the second pass that feeds the links' elastic inertia into their
axial forces, the quasi-static joint displacement and the responses, and keeps only the
per-design results. The numpy simulator stays the readable specification;
``tests/mechanics/test_fused_four_bar.py`` checks this path against it to 1e-12 relative, masks
included.

The coupler angle is computed by numpy before the kernel (its ``arctan2`` and ``arccos`` round
differently from the compiled ones; ``cos`` and ``sin`` agree), so that without coupling (the
paper's model) the kernel reproduces the simulator's series bit for bit and the target design's
errors are exactly zero.

Interface: :func:`_chunk` turns a block of designs into flat per-design arrays (frequencies,
weights, section constants, the coupler angle on the grid) and calls one kernel over the block;
the kernel reads nothing else, so another back end (e.g. one GPU thread per design) can take the
same arrays.
"""

from __future__ import annotations

import inspect

import numpy as np

from . import beam
from ._fused_four_bar_kernel import available, kernel as _kernel
from ._fused_slider_crank import coupling_stack, propagation_arrays
from ._link import _D0, too_deformed
from .four_bar import prepare_inputs, simulate_four_bar
from .sections import link_sections

__all__ = ["four_bar_errors", "FUSED_KEYS", "available", "kernel_options"]

#: the responses whose errors the kernel computes, in its column order (paths first)
FUSED_KEYS = ("crank_midpoint", "coupler_midpoint", "follower_midpoint", "coupler_midpoint_deflection",
              "follower_midpoint_deflection")
#: columns of each response in the kernel's series (x, y for a path)
_COLUMNS = ((0, 1), (2, 3), (4, 5), (6,), (7,))
#: designs per pass: bounds the per-design arrays (weights) to a few MB
_CHUNK = 4096
#: the simulator's options the kernel computes (any other option takes the numpy path)
_SUPPORTED = ("rho", "E", "h", "a", "omega", "zeta", "n_elements", "initial_state", "geometric_stiffness",
              "rotating_frame", "max_step", "link_properties")
_DEFAULTS = {k: p.default for k, p in inspect.signature(simulate_four_bar).parameters.items()
             if p.kind is inspect.Parameter.KEYWORD_ONLY and k in _SUPPORTED}

def kernel_options(options):
    """The model options with the simulator's defaults filled in, or None where an option is
    one the kernel does not compute (the caller then takes the numpy path).

    The one place that maps a caller's options onto the kernel's: a typed options object can
    replace the signature defaults here without touching the kernel.
    """
    if any(k not in _SUPPORTED for k in options):
        return None
    kw = dict(_DEFAULTS)
    kw.update(options)
    return kw


def four_bar_errors(X, t, targets, normalization="candidate", **options):
    """Validity, buckling and deflection ratios and Eq. 24 errors of four-bar designs.

    The same results as :func:`~flexmech_problems.simulate_four_bar` followed by
    :func:`~flexmech_problems.synthesis.error.normalized_rms` for each response in ``targets``,
    computed by one compiled pass per design without the response series.

    Parameters
    ----------
    X : array_like, shape (N, 4)
        Designs in mm (``l1, l2, l3, l4``).
    t : array_like or None
        Output times in s (uniform; default the paper's 121 points over 0.48 s).
    targets : dict
        ``{key: target series}`` in SI for keys among :data:`FUSED_KEYS`: the midpoint paths
        ``"crank_midpoint"``, ``"coupler_midpoint"``, ``"follower_midpoint"`` (n_t, 2) in m and
        the deflections ``"coupler_midpoint_deflection"``, ``"follower_midpoint_deflection"``
        (n_t,) in m.
    normalization : {"candidate", "target"}
        Whose range divides the RMS difference (Eq. 24), as in ``normalized_rms``.
    **options
        Model options of :func:`~flexmech_problems.simulate_four_bar` (all but options added
        after this kernel: see :func:`kernel_options`).

    Returns
    -------
    dict
        ``valid`` (N,) bool; ``coupler_buckling_ratio``, ``follower_buckling_ratio``,
        ``coupler_deflection_ratio``, ``follower_deflection_ratio`` (N,), dimensionless, exactly
        as the simulator returns them (NaN where the design does not assemble); ``errors``
        (N, len(targets)), dimensionless, in the order of ``targets``; rows that are not valid
        hold NaN.

    Examples
    --------
    >>> import numpy as np, flexmech_problems as fm
    >>> x = np.array([[285.0, 100.0, 250.0, 250.0]])
    >>> ref = fm.simulate_four_bar(x[0])
    >>> out = four_bar_errors(x, None, {"coupler_midpoint": ref["coupler_midpoint"]})
    >>> bool(out["errors"][0, 0] < 1e-14)  # zero to rounding
    True
    """
    if _kernel is None:  # pragma: no cover
        raise RuntimeError("the fused four-bar kernel needs numba")
    kw = kernel_options(options)
    if kw is None:
        unknown = sorted(set(options) - set(_SUPPORTED))
        raise TypeError(f"model options {unknown} are not computed by the fused four-bar kernel; it takes "
                        f"{', '.join(_SUPPORTED)}")
    keys = tuple(targets)
    bad = [k for k in keys if k not in FUSED_KEYS]
    if bad:
        raise ValueError(f"the fused kernel computes errors of {', '.join(FUSED_KEYS)}; got {bad}")
    # the checks and masks of simulate_four_bar, in its order (same messages for the same bad input)
    x, _single, t, grid, opts, valid, _reason, xs, props = prepare_inputs(X, t, coupling="substructured",
                                                                       stacklevel=3, **kw)
    omega, zeta, n_el, init, geometric, rotating = opts
    n_t = t.size
    tgt = np.zeros((8, n_t))
    want = np.zeros(5, dtype=np.bool_)
    for key in keys:
        j = FUSED_KEYS.index(key)
        cols = _COLUMNS[j]
        g = np.asarray(targets[key], dtype=float)
        want_shape = (n_t, 2) if len(cols) == 2 else (n_t,)
        if g.shape != want_shape:
            raise ValueError(f"targets[{key!r}] must have shape {want_shape} (the time grid's {n_t} points"
                             f"{', x and y' if len(cols) == 2 else ''}, in m); got {g.shape}")
        g = g.reshape(n_t, len(cols))
        tgt[list(cols)] = g.T
        want[j] = True
    trange = tgt.max(axis=1) - tgt.min(axis=1)
    floor = 1e-12 * np.maximum(trange, np.finfo(float).tiny)
    sel = grid.output_nodes
    r, start = int(sel.step), int(sel.start)
    th2 = omega * grid.times  # the crank angle is the same for every design
    c2, s2 = np.cos(th2), np.sin(th2)
    th_out = th2[start + 1 : start + 1 + (n_t - 1) * r + 1 : r]

    n = xs.shape[0]
    # only the designs that assemble are simulated (the simulator runs the others on a placeholder
    # geometry whose results it blanks): a box with many non-Grashof designs costs what it yields
    run = np.flatnonzero(valid)
    err = np.full((n, 5), np.nan)
    dratio = np.full((n, 2), np.nan)
    bratio = np.full((n, 2), np.nan)
    finite = np.ones(n, dtype=np.bool_)
    buckles = np.zeros(n, dtype=np.bool_)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for i in range(0, run.size, _CHUNK):
            rows = run[i : i + _CHUNK]
            e_, d_, b_ = np.empty((rows.size, 5)), np.empty((rows.size, 2)), np.empty((rows.size, 2))
            f_, k_ = np.empty(rows.size, dtype=np.bool_), np.zeros(rows.size, dtype=np.bool_)
            _chunk(xs[rows], props[rows], grid, c2, s2, np.cos(th_out), np.sin(th_out), omega, zeta, n_el, init,
                   geometric, rotating, r, start, n_t, tgt, want, normalization == "candidate", trange, floor,
                   e_, d_, b_, f_, k_)
            err[rows], dratio[rows], bratio[rows], finite[rows], buckles[rows] = e_, d_, b_, f_, k_

    # the masks of simulate_four_bar and finish(), in the same order
    buckles &= valid
    assembles = valid
    if geometric:
        valid = valid & ~buckles
    valid, _ = too_deformed({"coupler": dratio[:, 0], "follower": dratio[:, 1]}, valid,
                            np.full(n, "", dtype=object))
    finite &= np.isfinite(bratio).all(axis=1)
    overflow = valid & ~finite
    if overflow.any():
        valid = valid & finite
        assembles = assembles & finite
    bratio[~assembles] = np.nan
    dratio[~assembles] = np.nan
    errors = err[:, [FUSED_KEYS.index(k) for k in keys]]
    errors[~valid] = np.nan
    return {"valid": valid, "coupler_buckling_ratio": bratio[:, 0], "follower_buckling_ratio": bratio[:, 1],
            "coupler_deflection_ratio": dratio[:, 0], "follower_deflection_ratio": dratio[:, 1],
            "errors": errors}


def _chunk(x, props, grid, c2, s2, cth, sth, omega, zeta, n_el, init, geometric, rotating, r, start, n_t,
           tgt, want, cand, trange, floor, err, dratio, bratio, finite, buckles):
    # per-design quantities without a time axis, as in four_bar._simulate_chunk (same expressions)
    l1, l2, l3, l4 = (np.ascontiguousarray(x[:, j] * 1e-3) for j in range(4))
    rho, e_mod, h_m, area, inertia, rho_a = link_sections(props)
    bb = beam.bending_basis(n_el)
    ab = beam.axial_basis_fixed(n_el)
    lengths = (l3, l4)
    w_b = [np.sqrt(bb.eigenvalues[:, None] * (e_mod[j] * inertia[j] / (rho_a[j] * lengths[j] ** 4)))
           for j in range(2)]
    w_a = [np.sqrt(ab.eigenvalues[:, None] * (e_mod[j] * area[j] / (rho_a[j] * lengths[j] ** 2)))
           for j in range(2)]
    w_all = np.concatenate(w_b + w_a, axis=0)  # (m, N)
    gm = coupling_stack(bb, geometric, rotating)
    c = np.ascontiguousarray
    col2 = lambda v: c(np.column_stack(v))  # noqa: E731  two links -> (N, 2)
    # the coupler angle th3 = atan2 + arccos as four_bar_kinematics computes it (numpy's
    # arctan2 and arccos round differently from the compiled ones; cos and sin agree)
    tt = grid.times[None, :]  # (N, n_nodes): one design's angles contiguous
    bx, by = l2[:, None] * np.cos(omega * tt), l2[:, None] * np.sin(omega * tt)
    dx, dy = l1[:, None] - bx, -by
    d2 = dx * dx + dy * dy
    l3c, l4c = l3[:, None], l4[:, None]
    cosb = (l3c * l3c + d2 - l4c * l4c) / (2.0 * l3c * np.sqrt(d2))
    th3 = np.arctan2(dy, dx) + np.arccos(np.clip(cosb, -1.0, 1.0))
    _kernel(th3, c2, s2, c(cth), c(sth), omega, grid.h, l1, l2, l3, l4, col2(rho_a),
            col2([e_mod[j] * area[j] for j in range(2)]), col2(e_mod), col2(area), col2(h_m),
            geometric, 3 if geometric else 0, rotating, init == "quasi-static", c(_D0),
            *propagation_arrays(w_all, zeta, grid.h), c(bb.load), c(ab.load), c(bb.midpoint), c(ab.midpoint),
            c(bb.shortening), c(bb.slope_half), c(bb.geometric), gm, r, start, n_t, tgt, want, cand, trange,
            floor, err, dratio, bratio, finite, buckles)

