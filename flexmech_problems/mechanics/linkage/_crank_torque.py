"""The driving torque of a coupled linkage run (the ``crank_torque`` response of
``coupling="coupled"``).

The crank turns at a constant rate, so the torque that drives it is the moment about its pivot of
the force its pin applies to the links that start there. That force follows from the links'
inertia dyad by dyad (``_dynamics.pin_forces``); here each link's inertia is that of the whole
kinematic field of the coupled model (``mechanics._field_inertia``: rigid body, the joints'
elastic motion, the bending and axial modes with their frame terms, the axial inertia's moment
about the bent shape, the moved chords), so that over an undamped run the work of this torque
equals the change of the field's kinetic plus strain energy (docs/validation.md, section 6).
"""

from __future__ import annotations

import numpy as np

from .. import _loop_iteration
from .._coupled import chord_acceleration
from .._field_inertia import link_loads
from ._dynamics import pin_forces

__all__ = ["crank_torque"]


def crank_torque(linkage, model, q, qd, qdd, axial, consistent=True, joints=None):
    """Driving torque (N*m, (n_out, N)) at the propagator's outputs (the grid's nodes 1 .. n - 2).

    ``model`` is the coupled linkage's loop model, ``q, qd, qdd`` (n_out, m, N) its converged
    modal state and ``axial`` its links' axial-force coefficients; ``joints``, the joints'
    ``(d, dd, ddd)`` of that state (``model.joint``'s, computed when None); ``consistent=False``
    gives the torque of the fixed point's own joint forces (rigid chords, no frame terms), for
    the tests that show what the terms change.
    """
    k, data, bb, ab, mb, ma = model.k, model.data, model.bb, model.ab, model.mb, model.ma
    flex = linkage.flexible_links
    inner = slice(1, -1)
    d_all, _, ddd_all = model.joint(q, qd, qdd, axial) if joints is None else joints
    d = d_all[inner]
    zero = np.zeros(q.shape[:1] + q.shape[2:])
    disp = {name: (zero, zero) for name in linkage.joints}
    for i, name in enumerate(model.joints):
        disp[name] = (d[:, :, i, 0], d[:, :, i, 1])
    chords, moments, resultants = {}, {}, {}
    for i, nm in enumerate(linkage.dyad_links):
        lk, kl = data[nm], k["links"][nm]
        extra = chord_acceleration(model.loop[i], ddd_all)
        acc = {key: lk["rigid"][key][inner] + extra[key][inner] for key in lk["rigid"]}
        c, s = lk["c"][inner], lk["s"][inner]
        (dsx, dsy), (dex, dey) = disp[lk["start"]], disp[lk["end"]]
        ddx, ddy = dex - dsx, dey - dsy
        rel = (ddx * c + ddy * s, -ddx * s + ddy * c)
        bending = axial_state = None
        if nm in flex:
            j = flex.index(nm)
            sb, sa = slice(j * mb, (j + 1) * mb), slice(len(flex) * mb + j * ma, len(flex) * mb + (j + 1) * ma)
            bending, axial_state = (q[:, sb], qd[:, sb], qdd[:, sb]), (q[:, sa], qd[:, sa], qdd[:, sa])
        c, s, moments[nm], resultants[nm] = link_loads(
            lk["rho_a"] * lk["L"], lk["L"], c, s, kl["w"][inner], kl["al"][inner], acc,
            {key: lk["rigid"][key][inner] for key in ("a0", "a1")}, bending, axial_state, rel, bb, ab, consistent,
            _loop_iteration.FIELD_AXIAL_INERTIA)
        chords[nm] = {"c": c, "s": s}
    loads = {}
    pin_forces(linkage, {"links": chords, "sliders": {}}, moments, resultants, {}, loads)
    ck = linkage.crank
    fx, fy = loads[ck.joint]  # the links' force on the crank pin; the crank drives them with minus it
    bx, by = (v[inner] for v in k["joints"][ck.joint]["p"])
    ax, ay = (v[inner] for v in k["joints"][ck.pivot]["p"])
    return -((bx - ax) * fy - (by - ay) * fx)
