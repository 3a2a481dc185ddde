"""Closed-form rigid kinematics of a linkage, dyad by dyad, batched over designs (SI).

Inputs broadcast like :mod:`flexmech_problems.mechanics.kinematics`: dimensions of shape ``(N,)``
against times of shape ``(n_t, 1)`` give ``(n_t, N)`` arrays. The formulas per dyad are the
four-bar's and the slider-crank's of that module written for any placement of the dyad's joints,
so that the paper's two mechanisms come out of the same arithmetic.
"""

from __future__ import annotations

import numpy as np

from ._model import RRP, RRR, Linkage

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["resolve", "linkage_kinematics", "linkage_assembly", "ASSEMBLY_SAMPLES"]

#: crank angles per turn at which the assembly of a dyad not hung between the crank pin and the
#: ground is checked (every 0.5 degrees; a closed form covers the dyads on the crank pin)
ASSEMBLY_SAMPLES = 720


def resolve(linkage: Linkage, x: np.ndarray, options: dict) -> dict:
    """Every dimension of the linkage for the designs ``x`` (N, n_var) in the variables' units.

    Returns ``{"length": {link: (N,) m}, "ground": {name: ((N,), (N,)) m},
    "props": {link: (N, 4) rho kg/m^3, E Pa, h mm, a mm}}``; ``options`` gives the ``rho``, ``E``,
    ``h``, ``a`` of links that do not declare them.
    """
    col = {v.name: j for j, v in enumerate(linkage.variables)}
    n = x.shape[0]

    def val(v, scale):
        if isinstance(v, str):
            return x[:, col[v]] * scale
        return np.full(n, float(v) * scale)

    lengths = {linkage.crank.link: val(linkage.crank.length, 1e-3)}
    for name in linkage.dyad_links:
        lengths[name] = val(linkage.lengths(name), 1e-3)
    ground = {g.name: (val(g.x, 1e-3), val(g.y, 1e-3)) for g in linkage.grounds}
    props = {}
    for name in linkage.dyad_links:
        spec = linkage.link(name)
        props[name] = np.column_stack([val(options[p] if getattr(spec, p) is None else getattr(spec, p), 1.0)
                                       for p in ("rho", "E", "h", "a")])
    return {"length": lengths, "ground": ground, "props": props}


def _unit(angle_deg):
    g = np.deg2rad(angle_deg)
    return np.cos(g), np.sin(g)


def linkage_kinematics(linkage: Linkage, geo: dict, t: npt.ArrayLike, omega: float) -> dict:
    """Positions, velocities and accelerations of every joint; angle cosines, rates of every link.

    Parameters
    ----------
    linkage : Linkage
    geo : dict
        From :func:`resolve` (m).
    t : ndarray, shape (n_t, 1)
        Times in s; the crank angle is ``omega t + phase`` (with ``omega = 1`` rad/s, ``t`` is
        the crank angle itself).
    omega : float
        Crank rate in rad/s.

    Returns
    -------
    dict
        ``joints``: name -> ``{"p": (x, y), "v": (vx, vy), "a": (ax, ay)}`` (m, m/s, m/s^2);
        ``links``: name -> ``{"c", "s", "w", "al", "L"}`` (direction cosines of the chord
        start -> end, rad/s, rad/s^2, m); ``sliders``: joint -> ``{"s", "sd", "sdd"}``, the
        position along the guide from its pivot (m) and its rates, and ``"cg", "sg"``, the cosine
        and sine of the link's angle from the guide; ``th2``, the crank angle (rad).
    """
    joints: dict = {}
    links: dict = {}
    sliders: dict = {}
    t = np.asarray(t, dtype=float)
    for g in linkage.grounds:
        gx, gy = geo["ground"][g.name]
        z = np.zeros(np.broadcast_shapes(np.shape(t), gx.shape))
        joints[g.name] = {"p": (gx + z, gy + z), "v": (z, z), "a": (z, z)}
    ck = linkage.crank
    th2 = omega * t if ck.phase == 0.0 else omega * t + ck.phase
    c2, s2 = np.cos(th2), np.sin(th2)
    l2 = geo["length"][ck.link]
    px, py = geo["ground"][ck.pivot]
    bx, by = l2 * c2, l2 * s2
    joints[ck.joint] = {
        "p": (px + bx, py + by),
        "v": (-l2 * omega * s2, l2 * omega * c2),
        "a": (-l2 * omega**2 * c2, -l2 * omega**2 * s2),
    }
    links[ck.link] = {"c": c2 + 0 * bx, "s": s2 + 0 * bx, "w": omega + 0 * bx, "al": 0 * bx, "L": l2}
    for d in linkage.dyads:
        if isinstance(d, RRR):
            _rrr(d, joints, links, geo)
        else:
            _rrp(d, joints, links, sliders, geo)
    return {"joints": joints, "links": links, "sliders": sliders, "th2": th2}


def _rrr(d: RRR, joints, links, geo):
    la, lb = geo["length"][d.first_link], geo["length"][d.second_link]
    ja, jb = joints[d.first], joints[d.second]
    (ax_, ay_), (bx_, by_) = ja["p"], jb["p"]
    dx, dy = bx_ - ax_, by_ - ay_  # first -> second
    d2 = dx * dx + dy * dy
    dist = np.sqrt(d2)
    phi = np.arctan2(dy, dx)
    cosb = (la * la + d2 - lb * lb) / (2.0 * la * dist)
    beta = np.arccos(np.clip(cosb, -1.0, 1.0))
    tha = phi + beta if d.branch == "left" else phi - beta
    ca, sa = np.cos(tha), np.sin(tha)
    jx, jy = ax_ + la * ca, ay_ + la * sa
    cb, sb = (jx - bx_) / lb, (jy - by_) / lb
    # velocity loop vA + la wa na = vB + lb wb nb (n = (-s, c)); dotting with e_b (e_a) removes wb (wa)
    vx, vy = ja["v"][0] - jb["v"][0], ja["v"][1] - jb["v"][1]
    sinba = sb * ca - cb * sa  # sin(th_b - th_a) = n_a . e_b
    wa = -(vx * cb + vy * sb) / (la * sinba)
    wb = -(vx * ca + vy * sa) / (lb * sinba)
    arx, ary = ja["a"][0] - jb["a"][0], ja["a"][1] - jb["a"][1]
    cosba = cb * ca + sb * sa
    # acceleration loop aA + la ala na - la wa^2 ea = aB + lb alb nb - lb wb^2 eb
    ala = (-(arx * cb + ary * sb) + la * wa**2 * cosba - lb * wb**2) / (la * sinba)
    alb = ((arx * ca + ary * sa) - la * wa**2 + lb * wb**2 * cosba) / (-lb * sinba)
    joints[d.joint] = {
        "p": (jx, jy),
        "v": (ja["v"][0] - la * wa * sa, ja["v"][1] + la * wa * ca),
        "a": (ja["a"][0] - la * ala * sa - la * wa**2 * ca, ja["a"][1] + la * ala * ca - la * wa**2 * sa),
    }
    links[d.first_link] = {"c": ca, "s": sa, "w": wa, "al": ala, "L": la}
    links[d.second_link] = {"c": cb, "s": sb, "w": wb, "al": alb, "L": lb}


def _rrp(d: RRP, joints, links, sliders, geo):
    ll = geo["length"][d.link]
    ja = joints[d.first]
    ux, uy = _unit(d.guide_angle)
    gx, gy = geo["ground"][d.guide]
    rx, ry = ja["p"][0] - gx, ja["p"][1] - gy  # guide pivot -> first
    ru = rx * ux + ry * uy
    px_, py_ = rx - ru * ux, ry - ru * uy  # first's offset from the guide line
    root = np.sqrt(ll * ll - (px_ * px_ + py_ * py_))
    root = root if d.branch == "ahead" else -root
    s = ru + root
    # chord first -> slider = root u - offset
    ca, sa = (root * ux - px_) / ll, (root * uy - py_) / ll
    cg = ca * ux + sa * uy  # e . u = cos(th - gamma)
    ecu = ca * uy - sa * ux  # e x u = -sin(th - gamma)
    vax, vay = ja["v"]
    w = (vax * uy - vay * ux) / (ll * cg)
    aax, aay = ja["a"]
    al = ((aax * uy - aay * ux) - ll * w**2 * ecu) / (ll * cg)
    vjx, vjy = vax - ll * w * sa, vay + ll * w * ca
    ajx, ajy = aax - ll * al * sa - ll * w**2 * ca, aay + ll * al * ca - ll * w**2 * sa
    joints[d.joint] = {"p": (gx + s * ux, gy + s * uy), "v": (vjx, vjy), "a": (ajx, ajy)}
    links[d.link] = {"c": ca, "s": sa, "w": w, "al": al, "L": ll}
    sliders[d.joint] = {"s": s, "sd": vjx * ux + vjy * uy, "sdd": ajx * ux + ajy * uy, "cg": cg, "sg": -ecu,
                        "u": (ux, uy)}


def linkage_assembly(linkage: Linkage, geo: dict,
                     margin: float = 1e-9) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.object_]]:
    """Whether each design assembles in its declared branches for a whole crank turn, and why not.

    A dyad hung between the crank pin and a ground pivot is checked in closed form (the distance
    between its ends sweeps ``[|g - l|, g + l]``, ``g`` the pivot distance, ``l`` the crank; the
    crank must be shorter than ``g`` for the branch to persist, as the package's four-bar demands).
    An RRP on the crank pin: the pin's distance from the guide line, at most ``|offset| + l``, must
    stay below the link's length. Any other dyad is checked at :data:`ASSEMBLY_SAMPLES` crank
    angles per turn, with the same strict inequalities.

    Returns
    -------
    ok : ndarray of bool (N,)
    reason : ndarray of str (N,)
        ``""`` where ``ok``, else a sentence naming the dyad and the violated inequality.
    """
    n = next(iter(geo["length"].values())).shape[0]
    ok = np.ones(n, dtype=bool)
    reason = np.full(n, "", dtype=object)

    def flag(bad, text):
        nonlocal ok
        new = bad & ok
        reason[new] = text
        ok = ok & ~bad

    ck = linkage.crank
    lc = geo["length"][ck.link]
    pvx, pvy = geo["ground"][ck.pivot]
    grounds = {g.name for g in linkage.grounds}
    def closed_form(d):
        ends = {d.first, d.second} if isinstance(d, RRR) else {d.first}
        return ck.joint in ends and (ends - {ck.joint}) <= grounds

    kin = None
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if not all(closed_form(d) for d in linkage.dyads):  # sampled over the turn
            theta = np.linspace(0.0, 2 * np.pi, ASSEMBLY_SAMPLES, endpoint=False)[:, None]
            kin = linkage_kinematics(linkage, geo, theta, 1.0)
        for d in linkage.dyads:
            if isinstance(d, RRR):
                la, lb = geo["length"][d.first_link], geo["length"][d.second_link]
                tol = margin * (la + lb + lc)
                ends = {d.first, d.second}
                if ck.joint in ends and (ends - {ck.joint}) <= grounds:
                    gx, gy = geo["ground"][(ends - {ck.joint}).pop()]
                    g = np.hypot(gx - pvx, gy - pvy)
                    tol = margin * (la + lb + lc + g)
                    flag(lc - g >= -tol, f"dyad {d.joint!r}: the crank is not shorter than its pivot's distance to "
                         f"the dyad's ground pivot: the crank cannot turn fully")
                    flag(np.abs(la - lb) - np.abs(g - lc) >= -tol,
                         f"dyad {d.joint!r}: |{d.first_link} - {d.second_link}| is not below the nearest distance "
                         "between its ends: the links cannot fold that close")
                    flag((g + lc) - (la + lb) >= -tol,
                         f"dyad {d.joint!r}: {d.first_link} + {d.second_link} is not above the farthest distance "
                         "between its ends: the links cannot reach")
                    continue
                assert kin is not None  # sampled: computed above
                (ax_, ay_), (bx_, by_) = kin["joints"][d.first]["p"], kin["joints"][d.second]["p"]
                dist = np.hypot(bx_ - ax_, by_ - ay_)
                flag(~np.all(dist < la + lb - tol, axis=0),
                     f"dyad {d.joint!r}: |{d.first} - {d.second}| reaches {d.first_link} + {d.second_link} "
                     "during the turn: the links cannot reach")
                flag(~np.all(dist > np.abs(la - lb) + tol, axis=0),
                     f"dyad {d.joint!r}: |{d.first} - {d.second}| falls to |{d.first_link} - {d.second_link}| "
                     "during the turn: the links cannot fold that close (or the dyad would change branch)")
            else:
                ll = geo["length"][d.link]
                ux, uy = _unit(d.guide_angle)
                gx, gy = geo["ground"][d.guide]
                tol = margin * (ll + lc)
                if d.first == ck.joint:
                    off = np.abs((pvx - gx) * uy - (pvy - gy) * ux) + lc
                else:
                    assert kin is not None  # sampled: computed above
                    ax_, ay_ = kin["joints"][d.first]["p"]
                    off = np.abs((ax_ - gx) * uy - (ay_ - gy) * ux).max(axis=0)
                flag(~(off < ll - tol), f"dyad {d.joint!r}: {d.link} is not longer than the largest distance of "
                     f"{d.first} from the guide: the slider cannot follow a full turn")
        if kin is not None:
            finite = np.ones(n, dtype=bool)
            for j in kin["joints"].values():
                finite &= np.all(np.isfinite(j["p"][0]) & np.isfinite(j["p"][1]), axis=0)
            flag(~finite, "the rigid kinematics are not finite over the turn: the linkage does not assemble")
    return ok, reason
