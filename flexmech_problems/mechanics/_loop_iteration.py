"""The coupled model's fixed point, for any closed loop of flexible links (batched over designs).

A coupled loop (``_coupled.py``) is a fixed point: the joints' elastic motion depends on the
links' response (their chord shortening and axial forces) and loads them in turn. This module
iterates exact modal propagations over the whole run until the joints' acceleration that a
pass returns matches the one it was loaded with, for a *loop model* that a mechanism supplies
(the four-bar's in ``four_bar_coupled``, any RRR linkage's in ``linkage/_coupled_model``), so
that every mechanism runs the same iteration. A loop model is a namespace with

* ``load``, ``axial``: the rigid-body modal load (n_nodes, m, N) and per flexible link its axial
  force coefficients (n_nodes, 3, N), N;
* ``omegas_b`` (per link (mb, N), rad/s), ``bb`` (the bending basis), ``scale`` (N,) m (the
  divergence bound), ``loop`` (the ``LoopLink`` list), ``n_joints``;
* ``p_of(axial)``: the coefficients ``N / (rho A L^2)`` per link;
* ``assemble(extra, qdd, state)``: load and axial forces for the chords' extra accelerations (per loop
  link, from ``chord_acceleration``) and the last pass's elastic accelerations (or None);
* ``solve(load, ps, unstable)``: one exact propagation, ``(q, qd, qdd)`` (n_out, m, N);
* ``joint(q, qd, qdd, axial)``: the joints' motion ``(d, dd, ddd)`` (n_nodes, N, n_joints, 2);
* ``last``: a dict that ``solve`` fills with its load and coupling.

``build(rows)`` gives the loop model of the designs ``rows`` (an index array into the chunk).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ._coupled import chord_acceleration
from ._link import buckling, diverged

__all__ = ["iterate_loop", "PASS_TOLERANCE", "MAX_PASSES", "RELAX_LIMIT"]

#: the fixed-point iteration stops when the joint's acceleration computed from a pass differs
#: from the one that pass was loaded with by less than this fraction of its peak. The coupling
#: itself moves the deflections by about 1 % of their range, so what is left of it is ~1e-6
PASS_TOLERANCE = 1e-4
#: bound on the Aitken relaxation factor of a pass (a secant step, 1 for plain substitution)
RELAX_LIMIT = 4.0
#: whether a pass adds the geometric stiffness of the bending field's own axial inertia
#: (``_field_axial``) from the previous pass's state, so that the fixed point holds it
FIELD_AXIAL_INERTIA = True
#: propagations at most; a design still changing after them is masked as not converged
MAX_PASSES = 20


def _per_design_sum(values):
    """Sum of ``values`` (n_nodes, N, ...) over every axis but the design's, (N,), in an order that
    does not depend on N: each design's values are summed as one contiguous row (numpy's sum over
    several axes of the strided array groups its terms by the batch's layout, which changed a
    design's Aitken factor, and so its state, in the last bit between a batch and a row alone)."""
    rows = np.ascontiguousarray(np.moveaxis(values, 1, 0)).reshape(values.shape[1], -1)
    return rows.sum(axis=1)


def iterate_loop(build, n, n_nodes, geometric_stiffness):
    """Solve a coupled loop to its fixed point for ``n`` designs.

    Parameters
    ----------
    build : callable ``rows -> loop model``
        See the module; ``rows`` an int array of designs of the chunk.
    n : int
        Designs in the chunk.
    n_nodes : int
        Nodes of the internal time grid.
    geometric_stiffness : bool
        The model's option: the links' axial forces enter their stiffness (and the elastic
        accelerations the joint forces), so a design may buckle or diverge.

    Returns
    -------
    SimpleNamespace
        ``q, qd, qdd`` (n_out, m, N) the converged modal state; ``axial`` per link
        (n_nodes, 3, N) N; ``d``, ``dd``, ``ddd`` (n_nodes, N, n_joints, 2) the joints' elastic
        displacement (m), velocity (m/s) and acceleration (m/s^2);
        ``passes`` (N,) int, the propagations per design; ``converged``, ``unstable`` (N,) bool;
        ``ratios`` per link ``(buckling ratio, buckles)``; ``model`` (the chunk's loop model) and
        ``last`` (the last propagation's load and coupling).
    """
    m0 = build(np.arange(n))
    load, axial = m0.load, m0.axial
    ps = m0.p_of(axial)
    ratios = [buckling(wb, pl, m0.bb.geometric, check=geometric_stiffness) for wb, pl in zip(m0.omegas_b, ps)]
    statically = np.logical_or.reduce([r[1] for r in ratios])
    unstable = statically.copy() if geometric_stiffness else np.zeros(n, bool)
    q, qd, qdd = m0.solve(load, ps, unstable)
    if geometric_stiffness:
        unstable = unstable | diverged(q, m0.scale)
    passes = np.ones(n, dtype=np.int64)
    converged = np.zeros(n, dtype=bool)
    axes = (0, 2, 3)
    x_in = np.zeros((n_nodes, n, m0.n_joints, 2))  # the joint accelerations each state was computed with
    r_prev = np.zeros_like(x_in)
    relax = np.ones(n)
    sub, sub_rows = m0, np.arange(n)
    for it in range(MAX_PASSES):
        # only the designs still iterating are propagated again: the cost is the passes each
        # design needs, not those of the slowest design of the batch
        act = np.flatnonzero(~converged)
        if act.size != sub_rows.size:
            sub, sub_rows = build(act), act
        if act.size == n:  # every design still iterates: no gather (a copy along the last axis)
            q_a, qd_a, qdd_a, axial_a = q, qd, qdd, axial
        else:
            sel3 = (slice(None), slice(None), act)
            q_a, qd_a, qdd_a, axial_a = q[sel3], qd[sel3], qdd[sel3], [a[sel3] for a in axial]
        qdd_fb = np.where(unstable[act], 0.0, qdd_a)
        _, _, ddd = sub.joint(q_a, qd_a, qdd_fb, axial_a)
        ddd = np.where(unstable[act][None, :, None, None] | ~np.isfinite(ddd), 0.0, ddd)
        residual = ddd - x_in[:, act]
        with np.errstate(invalid="ignore", divide="ignore"):
            size = np.abs(residual).max(axis=axes) / np.abs(ddd).max(axis=axes)
        if it > 0:
            converged[act] = ~(size > PASS_TOLERANCE) | unstable[act]
        if converged.all() or it == MAX_PASSES - 1:
            break
        # Aitken's dynamic relaxation, per design (the secant of the residual between two passes):
        # the loop's gain grows as the transmission angle falls, and plain substitution then
        # converges slowly or not at all
        if it > 0:
            dr = residual - r_prev[:, act]
            with np.errstate(invalid="ignore", divide="ignore"):
                step = -relax[act] * _per_design_sum(r_prev[:, act] * dr) / _per_design_sum(dr * dr)
            relax[act] = np.clip(np.where(np.isfinite(step), step, 1.0), -RELAX_LIMIT, RELAX_LIMIT)
        r_prev[:, act] = residual
        go = np.flatnonzero(~converged)  # the designs that take another pass
        keep = ~converged[act]
        if go.size != sub_rows.size:
            sub, sub_rows = build(go), go
        x_next = x_in[:, act][:, keep] + relax[go][None, :, None, None] * residual[:, keep]
        extra = [chord_acceleration(lk, x_next) for lk in sub.loop]
        state = None
        if geometric_stiffness and FIELD_AXIAL_INERTIA:
            state = tuple(np.where(unstable[act], 0.0, v)[..., keep] for v in (q_a, qd_a))
        load, axial_new = sub.assemble(extra, qdd_fb[..., keep] if geometric_stiffness else None, state)
        ps = sub.p_of(axial_new)
        new = sub.solve(load, ps, unstable[go])
        if geometric_stiffness:
            tipped = diverged(new[0], sub.scale) & ~unstable[go]
            if tipped.any():  # designs the coupling tipped over: masked, rerun without their axial force
                unstable[go] = unstable[go] | tipped
                new = sub.solve(load, ps, unstable[go])
        # a design that has converged keeps the state it converged with, so that it evaluates the
        # same in any batch
        if go.size == n:
            (q, qd, qdd), axial = new, list(axial_new)
        else:
            for full, upd in zip((q, qd, qdd), new):
                full[:, :, go] = upd
            for full, upd in zip(axial, axial_new):
                full[:, :, go] = upd
        x_in[:, go] = x_next
        passes[go] += 1
    d, dd, ddd = m0.joint(q, qd, np.where(unstable, 0.0, qdd), axial)
    return SimpleNamespace(q=q, qd=qd, qdd=qdd, axial=axial, d=d, dd=dd, ddd=ddd, passes=passes, converged=converged,
                           unstable=unstable, statically=statically, ratios=ratios, model=m0, last=sub.last)
