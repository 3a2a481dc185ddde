"""A linkage as a registered mechanism: :func:`linkage_mechanism` builds its :class:`MechanismSpec`.

The spec is what every layer above the physics reads (targets, problems, configurations, the
results schema, figures), so a linkage declared in Python or in a TOML file becomes a mechanism
like the paper's two: ``register_mechanism(linkage_mechanism(linkage))``.

Its synthesisable terms are the path responses (link midpoints and dyad joints, x and y) and the
flexible links' midpoint deflections, named ``<link>_path``, ``joint_<J>_path`` and
``<link>_deflection`` (lower case, as the command line writes them); the combined synthesis sums
the chosen terms with weight 1 each, as the paper's Eq. (30) does for the four-bar.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .._options import ModelOptions, apply_options
from .._spec import DesignVariable, MechanismSpec, PlotPanel, ResponseInfo, SynthesisTerm
from ._kinematics import ASSEMBLY_SAMPLES, linkage_kinematics, resolve
from ._model import RRR, Linkage
from ._run import simulate_linkage
from ._spec import linkage_spec

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Mapping
    from typing import Any

    import numpy.typing as npt

    from ..responses import Responses

__all__ = ["linkage_mechanism", "linkage_terms", "linkage_margins", "margin_names", "BOX_SAMPLES"]

#: the :class:`ModelOptions` fields every linkage accepts (``slider`` only with an RRP dyad)
_OPTIONS = ("omega", "zeta", "n_elements", "initial_state", "geometric_stiffness", "rotating_frame", "max_step")
#: designs drawn in a box to decide whether any assembles (``check_box``): a few hundred cost a
#: few milliseconds per dyad and find a fraction of assembling designs down to about 1 %
BOX_SAMPLES = 512
_SHAPES = {"(N, n_t)": "series", "(N, n_t, 2)": "path", "(N,)": "per-design", "(N, n_modes)": "frequencies"}


def linkage_terms(linkage: Linkage) -> tuple[SynthesisTerm, ...]:
    """The synthesisable responses of ``linkage``: every link midpoint path (crank first, then the
    dyad links in order), every dyad joint's path, every flexible link's midpoint deflection.

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import SIX_BAR
    >>> [t.name for t in linkage_terms(SIX_BAR)][-5:]
    ['joint_e_path', 'coupler_deflection', 'follower_deflection', 'link5_deflection', 'link6_deflection']
    """
    terms = [SynthesisTerm(f"{nm}_path".lower(), f"{nm}_midpoint", f"{nm} midpoint path")
             for nm in (linkage.crank.link,) + linkage.dyad_links]
    terms += [SynthesisTerm(f"joint_{d.joint}_path".lower(), f"joint_{d.joint}", f"path of joint {d.joint}")
              for d in linkage.dyads]
    terms += [SynthesisTerm(f"{nm}_deflection".lower(), f"{nm}_midpoint_deflection", f"{nm} midpoint deflection")
              for nm in linkage.flexible_links]
    names = [t.name for t in terms]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"linkage {linkage.name!r}: the synthesis terms {dup} clash (link or joint names that differ "
                         f"only in case, or a link named like a joint path); rename them")
    return tuple(terms)


def linkage_mechanism(linkage: Linkage, *, name: str | None = None, title: str | None = None,
                      aliases: tuple[str, ...] = (), combined: Iterable[str] | None = None,
                      bounds: Mapping[str, tuple[float, float]] | None = None,
                      simulator: Callable[..., Responses] | None = None,
                      parameters: Mapping[str, Any] | None = None) -> MechanismSpec:
    """The :class:`MechanismSpec` of a linkage, ready for
    :func:`~flexmech_problems.mechanics.register_mechanism`.

    Parameters
    ----------
    linkage : Linkage
        A linkage in Python or from :func:`load_linkage` (a TOML file).
    name : str, optional
        Registry name (default: the linkage's, lower case with hyphens).
    title : str, optional
        How messages call it (default: the name).
    aliases : tuple of str
        Other spellings the command line accepts.
    combined : iterable of str, optional
        The terms (:func:`linkage_terms` names) the combined synthesis sums, weight 1 each as in
        Eq. (30); the others get weight 0 (they stay available as single syntheses and
        objectives). Default: every term.
    bounds : dict, optional
        ``{variable: (low, high)}`` in the variables' units, replacing the linkage's own (the box
        a synthesis searches by default).
    simulator : callable, optional
        ``simulator(X, t=None, **keywords) -> Responses``; default :func:`simulate_linkage` bound
        to the linkage (e.g. :func:`simulate_six_bar`, whose ``joint_shortening`` is on).
    parameters : dict, optional
        The simulator's own keywords with their defaults (default: ``rho, E, h, a`` =
        2660 kg/m^3, 71e9 Pa, 1.5 mm, 24 mm, ``joint_shortening`` the linkage's own,
        ``link_properties`` None, :func:`simulate_linkage`'s).

    Returns
    -------
    MechanismSpec
        Variables (paper units: mm, kg/m^3, Pa), responses (SI), the assembly check with reasons,
        a sampled box check, the reference designs (the linkage's, the first being the default
        target), the simulation figure's panels and the rigid kinematics (closed form, dyad by
        dyad) as the reference curves.

    Raises
    ------
    ValueError
        For a linkage without reference designs (the workflow needs a default design), an
        unknown term in ``combined`` or an unknown variable in ``bounds``.

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import load_linkage
    >>> spec = linkage_mechanism(load_linkage("studies/linkages/four_bar_slider.toml"))
    >>> spec.name, spec.n_var, spec.reference_design().tolist()
    ('four-bar-slider', 5, [285.0, 100.0, 250.0, 250.0, 300.0])
    """
    if not isinstance(linkage, Linkage):
        raise ValueError(f"linkage must be a Linkage (see load_linkage); got {type(linkage).__name__}")
    adapter = linkage_spec(linkage)
    if not linkage.reference_designs:
        raise ValueError(f"linkage {linkage.name!r} has no reference design: add one ([designs] in a TOML file, "
                         f"e.g. example = [...] with {len(linkage.variables)} values); it is the default target")
    name = (name or linkage.name).strip().lower().replace("_", "-").replace(" ", "-")
    box = {v.name: v.bounds for v in linkage.variables}
    for k, b in (bounds or {}).items():
        if k not in box:
            raise ValueError(f"bounds: {k!r} is no variable of {linkage.name!r} ({', '.join(box)})")
        box[k] = (float(b[0]), float(b[1]))
    variables = tuple(DesignVariable(v.name, v.unit, box[v.name], v.description or v.kind, kind=v.kind)
                      for v in linkage.variables)
    responses = tuple(ResponseInfo(n, u, _SHAPES[s]) for n, u, s in adapter.responses)
    terms = linkage_terms(linkage)
    chosen = tuple(t.name for t in terms) if combined is None else tuple(combined)
    bad = [c for c in chosen if c not in {t.name for t in terms}]
    if bad or not chosen:
        raise ValueError(f"combined: {bad or 'nothing'} chosen; the terms of {linkage.name!r} are "
                         f"{', '.join(t.name for t in terms)}")
    weights = {t.name: (1.0 if t.name in chosen else 0.0) for t in terms}
    options = _OPTIONS + (("slider",) if linkage.sliders else ())
    sim = _accepting_options(_bound(linkage) if simulator is None else simulator, options, name)
    params = {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0, "joint_shortening": linkage.joint_shortening,
              "link_properties": None}
    params.update(parameters or {})
    title = title or name

    def assembles(X):
        x = np.atleast_2d(np.asarray(X, dtype=float))
        return adapter.assembles(x)

    def design_error(x):
        ok, reason = adapter.assembles(np.asarray(x, dtype=float))
        return None if bool(ok) else f"this {title} cannot turn its crank fully: {reason}"

    def check_box(b):
        _check_box(linkage, adapter, title, b)

    def rigid(x, t, omega):
        # closed-form kinematics of the rigid linkage (SI), drawn as the reference curves
        x = np.asarray(x, dtype=float)[None, :]
        geo = resolve(linkage, x, {k: params[k] for k in ("rho", "E", "h", "a")})
        kin = linkage_kinematics(linkage, geo, np.asarray(t, dtype=float)[:, None], float(omega))
        pos = {j: np.column_stack([p[0][:, 0], p[1][:, 0]]) for j, p in
               ((j, v["p"]) for j, v in kin["joints"].items())}
        out = {f"joint_{d.joint}": pos[d.joint] for d in linkage.dyads}
        for link in (linkage.crank.link,) + linkage.dyad_links:
            start, end = linkage.ends(link)
            out[f"{link}_midpoint"] = (pos[start] + pos[end]) / 2
        return out

    def margins(X):
        return linkage_margins(linkage, X)

    deflections = tuple(f"{nm}_midpoint_deflection" for nm in linkage.flexible_links)
    axial = tuple(f"{nm}_axial_force" for nm in linkage.dyad_links)
    panels = (PlotPanel(adapter.paths, "m", "paths"),)
    if deflections:
        panels += (PlotPanel(deflections, "m", "midpoint deflections"),)
    panels += (PlotPanel(axial, "N", "axial force (tension)"),)
    return MechanismSpec(
        name=name, title=title, aliases=tuple(aliases), variables=variables, responses=responses,
        simulator=sim, options=options, parameters=params, terms=terms, weights=weights,
        assembles=assembles, design_error=design_error, check_box=check_box,
        reference_designs=dict(linkage.reference_designs), plot_panels=panels, rigid=rigid,
        margin_names=margin_names(linkage), margins=margins)


def _bound(linkage):
    def simulate(X, t=None, **keywords):
        return simulate_linkage(linkage, X, t, **keywords)

    simulate.__doc__ = f"simulate_linkage bound to the linkage {linkage.name!r} (designs in paper units)."
    return simulate


def _accepting_options(sim, fields, name):
    """``sim`` taking ``options=ModelOptions(...)`` beside its keywords, as every registered
    simulator does (the spec's contract); a keyword that disagrees with the object is refused."""
    defaults = ModelOptions.defaults()

    @functools.wraps(sim)
    def simulator(X, t=None, *, options=None, **keywords):
        if options is not None:
            given = {k: keywords.get(k, defaults[k]) for k in fields}
            keywords = {**keywords, **apply_options(options, given, f"the {name} simulator")}
        return sim(X, t, **keywords)

    return simulator


def _on_crank(linkage, d):
    # a dyad between the crank pin and a ground pivot: its margins have a closed form
    ends = {d.first, d.second} if isinstance(d, RRR) else {d.first}
    grounds = {g.name for g in linkage.grounds}
    return linkage.crank.joint in ends and (ends - {linkage.crank.joint}) <= grounds


def margin_names(linkage: Linkage) -> tuple[str, ...]:
    """Names of :func:`linkage_margins`' columns, e.g. ``"dyad E: l5 + l6 reach |C - F|"``."""
    out = []
    for d in linkage.dyads:
        if isinstance(d, RRR):
            a, b = d.first_link, d.second_link
            if _on_crank(linkage, d):
                out.append(f"dyad {d.joint}: crank shorter than |{linkage.crank.pivot} - "
                           f"{({d.first, d.second} - {linkage.crank.joint}).pop()}|")
            out += [f"dyad {d.joint}: {a} + {b} reach |{d.first} - {d.second}|",
                    f"dyad {d.joint}: |{a} - {b}| below |{d.first} - {d.second}|"]
        else:
            out.append(f"dyad {d.joint}: {d.link} longer than {d.first}'s distance from the guide")
    return tuple(out)


def linkage_margins(linkage: Linkage, X: npt.ArrayLike) -> np.ndarray:
    """The assembly conditions of :func:`linkage_assembly` as normalised margins, ``<= 0`` where
    a design meets them over the whole crank turn (constraints ``g <= 0``).

    Per RRR dyad with ends ``A``, ``B`` and links ``a``, ``b``: ``max |A - B| / (a + b) - 1`` and
    ``(|a - b| - min |A - B|) / (a + b)``, the distances over the turn (closed form for a dyad
    between the crank pin and a ground pivot, which also gets ``(crank - g) / (crank + g)``, ``g``
    the pivots' distance; :data:`ASSEMBLY_SAMPLES` crank angles otherwise); per RRP dyad
    ``(max distance of its first joint from the guide - link) / (link + crank)``. Rigid
    kinematics; lengths in the design's mm, the margins dimensionless.

    Parameters
    ----------
    linkage : Linkage
    X : array_like, shape (N, n_var)
        Designs in the variables' units.

    Returns
    -------
    ndarray, shape (N, len(margin_names(linkage)))

    Examples
    --------
    >>> from flexmech_problems.mechanics.linkage import SIX_BAR
    >>> g = linkage_margins(SIX_BAR, [[285, 100, 250, 250, 220, 240, 100, 400]])
    >>> g.shape, bool((g < 0).all())
    ((1, 5), True)
    """
    x = np.atleast_2d(np.asarray(X, dtype=float))
    geo = resolve(linkage, x, {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    ck = linkage.crank
    lc = geo["length"][ck.link]
    pvx, pvy = geo["ground"][ck.pivot]
    kin = None
    cols = []
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if not all(_on_crank(linkage, d) for d in linkage.dyads):
            theta = np.linspace(0.0, 2 * np.pi, ASSEMBLY_SAMPLES, endpoint=False)[:, None]
            kin = linkage_kinematics(linkage, geo, theta, 1.0)
        for d in linkage.dyads:
            if isinstance(d, RRR):
                la, lb = geo["length"][d.first_link], geo["length"][d.second_link]
                if _on_crank(linkage, d):
                    gx, gy = geo["ground"][({d.first, d.second} - {ck.joint}).pop()]
                    g = np.hypot(gx - pvx, gy - pvy)
                    far, near = g + lc, np.abs(g - lc)
                    cols.append((lc - g) / (lc + g))
                else:
                    assert kin is not None  # sampled above: this dyad is not on the crank pin
                    (ax_, ay_), (bx_, by_) = kin["joints"][d.first]["p"], kin["joints"][d.second]["p"]
                    dist = np.hypot(bx_ - ax_, by_ - ay_)
                    far, near = dist.max(axis=0), dist.min(axis=0)
                cols += [far / (la + lb) - 1.0, (np.abs(la - lb) - near) / (la + lb)]
            else:
                ll = geo["length"][d.link]
                g_ = np.deg2rad(d.guide_angle)
                ux, uy = np.cos(g_), np.sin(g_)
                gx, gy = geo["ground"][d.guide]
                if d.first == ck.joint:
                    off = np.abs((pvx - gx) * uy - (pvy - gy) * ux) + lc
                else:
                    assert kin is not None  # sampled above
                    ax_, ay_ = kin["joints"][d.first]["p"]
                    off = np.abs((ax_ - gx) * uy - (ay_ - gy) * ux).max(axis=0)
                cols.append((off - ll) / (ll + lc))
    return np.column_stack(cols)


def _check_box(linkage, adapter, title, box):
    """Raise ``ValueError`` when no design drawn in ``box`` assembles (seeded: the same answer
    every time), naming the most frequent reason and the way out."""
    names = linkage.variable_names
    missing = [n for n in names if box.get(n) is None]
    if missing:
        raise ValueError(f"bounds: the {title} has no box for {', '.join(missing)}; give them, e.g. "
                         f"--bounds {missing[0]}=LOW:HIGH ({linkage.units[names.index(missing[0])]}) or bounds in "
                         f"the linkage file")
    lo = np.array([float(box[n][0]) for n in names])
    hi = np.array([float(box[n][1]) for n in names])
    # the reference designs inside the box and its centre first: one that assembles settles it
    inside = [d for d in linkage.reference_designs.values() if np.all((lo <= d) & (d <= hi))]
    first = np.array(inside + [(lo + hi) / 2])
    if np.any(adapter.assembles(first)[0]):
        return
    # a fixed seed: a check must give the same verdict on every call
    rng = np.random.default_rng(20260101)
    X = np.vstack([first, lo + (hi - lo) * rng.random((BOX_SAMPLES - len(first), lo.size))])
    ok, reason = adapter.assembles(X)
    if not np.any(ok):
        why, counts = np.unique(reason.astype(str), return_counts=True)
        top = why[int(np.argmax(counts))]
        share = math.floor(100 * counts.max() / X.shape[0])
        raise ValueError(f"bounds: none of {X.shape[0]} designs drawn in the box assembles the {title} ({share} % "
                         f"because {top}); move the box towards a design that assembles (its reference design "
                         f"{list(linkage.reference_designs.values())[0]})")
