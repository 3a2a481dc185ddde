"""Plotly figures of the GUI: mechanism sketch and animation, responses, convergence, front.

Pure functions from arrays (or a ``results.json`` document) to ``plotly.graph_objects.Figure``;
no Dash here, so each is tested without a browser. Lengths are drawn in mm; responses are
plotted in SI, as stored.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..mechanics import four_bar_kinematics, simulate_four_bar, simulate_slider_crank
from ..plotting import algorithm_color

__all__ = [
    "animation_figure",
    "convergence_figure",
    "joint_positions",
    "pareto_figure",
    "pareto_pick",
    "pareto_projections_figure",
    "responses_figure",
    "rigid_responses",
    "sketch_figure",
    "target_figure",
]

_LAYOUT = dict(template="plotly_white", margin=dict(l=60, r=20, t=40, b=50))


def _omega(mechanism):
    """The simulators' crank speed (rad/s), read from their signature so it cannot drift."""
    sim = simulate_slider_crank if mechanism == "slider-crank" else simulate_four_bar
    return float(inspect.signature(sim).parameters["omega"].default)


def joint_positions(mechanism: str, design, crank_angle) -> dict:
    """Rigid joint positions (m) of a design at crank angles.

    Parameters
    ----------
    mechanism : {"slider-crank", "four-bar"}
    design : array_like, shape (n_var,)
        Paper units (lengths in mm).
    crank_angle : array_like, shape (n,)
        Crank angles in rad.

    Returns
    -------
    dict
        ``{joint: (n, 2) array}`` in m: slider-crank ``O, A, B`` (crank pivot, crank pin,
        slider); four-bar ``O, B, C, D`` (crank pivot, crank pin, coupler-follower joint,
        follower pivot).

    Examples
    --------
    >>> p = joint_positions("slider-crank", [50, 350, 2770, 7.1e10, 5, 5], [0.0])
    >>> p["B"].round(3).tolist()
    [[0.4, 0.0]]
    """
    x = np.asarray(design, dtype=float) * 1e-3
    th = np.atleast_1d(np.asarray(crank_angle, dtype=float))
    zero = np.zeros_like(th)
    if mechanism == "slider-crank":
        l2, l3 = x[0], x[1]
        a = np.stack([l2 * np.cos(th), l2 * np.sin(th)], -1)
        c3 = np.sqrt(1.0 - (l2 / l3 * np.sin(th)) ** 2)
        b = np.stack([l2 * np.cos(th) + l3 * c3, zero], -1)
        return {"O": np.stack([zero, zero], -1), "A": a, "B": b}
    l1, l2, l3, l4 = x[:4]
    k = four_bar_kinematics(l1, l2, l3, l4, 1.0, th)  # omega = 1: the time is the angle
    return {"O": np.stack([zero, zero], -1), "B": np.stack(k["B"], -1), "C": np.stack(k["C"], -1),
            "D": np.stack([zero + l1, zero], -1)}


def rigid_responses(mechanism: str, design, t) -> dict:
    """Responses of the rigid mechanism (closed-form kinematics) on times ``t`` (s), SI.

    The reference the flexible responses are plotted against: slider position, velocity,
    acceleration and link midpoints of the rigid linkage; elastic quantities (deflections,
    axial displacements) are zero.
    """
    from ..mechanics import slider_crank_kinematics

    t = np.asarray(t, dtype=float)
    om = _omega(mechanism)
    p = joint_positions(mechanism, design, om * t)
    zero = np.zeros_like(t)
    if mechanism == "slider-crank":
        x = np.asarray(design, dtype=float) * 1e-3
        k = slider_crank_kinematics(x[0], x[1], om, t)
        return {"slider_position": k["x"], "slider_velocity": k["v"], "slider_acceleration": k["a"],
                "rod_midpoint": 0.5 * (p["A"] + p["B"]), "rod_midpoint_deflection": zero,
                "rod_midpoint_axial": zero}
    return {"crank_midpoint": 0.5 * p["B"], "coupler_midpoint": 0.5 * (p["B"] + p["C"]),
            "follower_midpoint": 0.5 * (p["D"] + p["C"]), "joint_C": p["C"],
            "coupler_midpoint_deflection": zero, "follower_midpoint_deflection": zero,
            "coupler_midpoint_axial": zero, "follower_midpoint_axial": zero}


def _links(mechanism, p, i, mids=None):
    """Polylines (mm) of the links at time index ``i``; flexible links bent through ``mids``."""
    s = np.linspace(0.0, 1.0, 21)[:, None]

    def bent(a, b, m):
        # a parabola through both ends and the (displaced) midpoint: the drawn shape of a link
        # whose midpoint deflection is known (its first bending mode is close to it)
        if m is None:
            return np.vstack([a, b])
        off = m - 0.5 * (a + b)
        return (1 - s) * a + s * b + 4 * s * (1 - s) * off

    if mechanism == "slider-crank":
        m = None if mids is None else mids["rod"][i]
        return {"crank": np.vstack([p["O"][i], p["A"][i]]), "rod": bent(p["A"][i], p["B"][i], m)}
    return {"crank": np.vstack([p["O"][i], p["B"][i]]),
            "coupler": bent(p["B"][i], p["C"][i], None if mids is None else mids["coupler"][i]),
            "follower": bent(p["D"][i], p["C"][i], None if mids is None else mids["follower"][i])}


_LINK_COLORS = {"crank": "#444444", "rod": "#1f77b4", "coupler": "#1f77b4", "follower": "#d62728"}


def _frame_traces(mechanism, p, i, mids=None):
    traces = []
    for name, xy in _links(mechanism, p, i, mids).items():
        traces.append(go.Scatter(x=xy[:, 0] * 1e3, y=xy[:, 1] * 1e3, mode="lines", name=name,
                                 line=dict(color=_LINK_COLORS[name], width=5)))
    joints = np.vstack([v[i] for v in p.values()])
    traces.append(go.Scatter(x=joints[:, 0] * 1e3, y=joints[:, 1] * 1e3, mode="markers+text", name="joints",
                             text=list(p), textposition="top center",
                             marker=dict(size=10, color="white", line=dict(color="black", width=2))))
    return traces


def _equal_axes(fig, p, pad=0.15):
    pts = np.vstack([v for v in p.values()]) * 1e3
    lo, hi = pts.min(0), pts.max(0)
    span = max(hi - lo) or 1.0
    fig.update_xaxes(range=[lo[0] - pad * span, hi[0] + pad * span], title_text="x [mm]")
    fig.update_yaxes(range=[lo[1] - pad * span, hi[1] + pad * span], title_text="y [mm]", scaleanchor="x",
                     scaleratio=1)


def sketch_figure(mechanism: str, design, crank_angle_deg: float = 30.0) -> go.Figure:
    """The rigid mechanism at one crank angle (degrees), drawn to scale in mm, with the crank's
    circle and (slider-crank) the slider's guide.

    Examples
    --------
    >>> fig = sketch_figure("four-bar", [285, 100, 250, 250])
    >>> sorted(t.name for t in fig.data if t.name)[:2]
    ['coupler', 'crank']
    """
    th = math.radians(crank_angle_deg)
    p = joint_positions(mechanism, design, [th])
    full = joint_positions(mechanism, design, np.linspace(0, 2 * np.pi, 73))
    fig = go.Figure(_frame_traces(mechanism, p, 0))
    if mechanism == "slider-crank":
        xs = full["B"][:, 0] * 1e3
        fig.add_trace(go.Scatter(x=[xs.min() - 20, xs.max() + 20], y=[0, 0], mode="lines", name="guide",
                                 line=dict(color="gray", dash="dot")))
        b = p["B"][0] * 1e3
        fig.add_shape(type="rect", x0=b[0] - 15, x1=b[0] + 15, y0=-8, y1=8, line=dict(color="black"))
    fig.add_trace(go.Scatter(x=full["A" if mechanism == "slider-crank" else "B"][:, 0] * 1e3,
                             y=full["A" if mechanism == "slider-crank" else "B"][:, 1] * 1e3, mode="lines",
                             name="crank pin path", line=dict(color="lightgray", dash="dash")))
    fig.update_layout(title=f"{mechanism} at crank angle {crank_angle_deg:g}°", showlegend=False, height=380,
                      **_LAYOUT)
    _equal_axes(fig, full)
    return fig


def _label(key):
    from ..runs import series_unit

    return f"{key.replace('_', ' ')} [{series_unit(key)}]"


def responses_figure(t, series: dict, rigid: dict, keys) -> go.Figure:
    """Flexible responses (solid) against the rigid mechanism's (dashed), one panel per key.

    Parameters
    ----------
    t : ndarray (n_t,)
        Times in s.
    series, rigid : dict
        ``{response name: (n_t,) or (n_t, 2) array}`` in SI (paths are drawn x against y).
    keys : sequence of str
    """
    keys = [k for k in keys if k in series] or [next(iter(series))]
    fig = make_subplots(rows=len(keys), cols=1, subplot_titles=[_label(k) for k in keys],
                        vertical_spacing=min(0.15, 0.35 / len(keys)))
    for r, k in enumerate(keys, start=1):
        v, ref = np.asarray(series[k]), rigid.get(k)
        if v.ndim == 2:
            fig.add_trace(go.Scatter(x=v[:, 0], y=v[:, 1], name="flexible", line=dict(color="#1f77b4"),
                                     showlegend=r == 1), row=r, col=1)
            if ref is not None:
                fig.add_trace(go.Scatter(x=ref[:, 0], y=ref[:, 1], name="rigid", showlegend=r == 1,
                                         line=dict(color="black", dash="dash")), row=r, col=1)
            fig.update_xaxes(title_text="x [m]", row=r, col=1)
            # a path to scale: a circle stays a circle
            fig.update_yaxes(title_text="y [m]", scaleanchor=f"x{r if r > 1 else ''}", scaleratio=1, row=r, col=1)
        else:
            fig.add_trace(go.Scatter(x=t, y=v, name="flexible", line=dict(color="#1f77b4"), showlegend=r == 1),
                          row=r, col=1)
            if ref is not None:
                fig.add_trace(go.Scatter(x=t, y=ref, name="rigid", showlegend=r == 1,
                                         line=dict(color="black", dash="dash")), row=r, col=1)
            fig.update_xaxes(title_text="t [s]", row=r, col=1)
    fig.update_layout(height=max(340, 320 * len(keys)), **_LAYOUT)
    return fig


def convergence_figure(curves: dict, ylabel: str = "best objective") -> go.Figure:
    """Best objective so far against evaluations, one line per algorithm (log scale).

    Parameters
    ----------
    curves : dict
        ``{algorithm: {"n_eval": [...], "best": [... or None]}}``.
    """
    fig = go.Figure()
    for name, c in curves.items():
        fig.add_trace(go.Scatter(x=c["n_eval"], y=c["best"], mode="lines+markers", name=name,
                                 line=dict(color=algorithm_color(name)), marker=dict(size=4)))
    fig.update_layout(title="convergence", xaxis_title="evaluations", yaxis_title=ylabel, height=380,
                      uirevision="convergence", **_LAYOUT)
    fig.update_yaxes(type="log")
    return fig


def target_figure(doc: dict, t, target_responses: dict, series: dict) -> go.Figure:
    """Responses of every run's optimum against the target, each with a difference panel.

    Parameters
    ----------
    doc : dict
        A synthesis or Pareto ``results.json`` document.
    t : ndarray (n_t,)
        The problem's grid (s).
    target_responses : dict
        The target on ``t`` (``Target.on_grid(t)``), SI.
    series : dict
        ``RunResults.series``: ``{run name: {response: array}}``.
    """
    from ..synthesis import responses_of

    specs = responses_of(doc["mechanism"])
    # the synthesised responses (the objective's terms, or the front's objectives)
    names = [n for n in doc["problem"]["objectives"] if n in specs]
    titles = []
    for n in names:
        titles += [specs[n].label, f"difference from the target ({'distance' if specs[n].path else 'run - target'})"]
    fig = make_subplots(rows=2 * len(names), cols=1, subplot_titles=titles,
                        vertical_spacing=min(0.1, 0.3 / len(names)))
    for k, n in enumerate(names):
        key, path = specs[n].key, specs[n].path
        ref = np.asarray(target_responses[key])
        top, bot = 2 * k + 1, 2 * k + 2
        if path:
            fig.add_trace(go.Scatter(x=ref[:, 0], y=ref[:, 1], name="target", line=dict(color="black", width=3),
                                     showlegend=k == 0), row=top, col=1)
        else:
            fig.add_trace(go.Scatter(x=t, y=ref, name="target", line=dict(color="black", width=3),
                                     showlegend=k == 0), row=top, col=1)
        for run in doc["runs"]:
            v = np.asarray(series[run["name"]][key])
            color = run.get("color") or algorithm_color(run["name"])
            if path:
                fig.add_trace(go.Scatter(x=v[:, 0], y=v[:, 1], name=run["label"], line=dict(color=color),
                                         showlegend=k == 0), row=top, col=1)
                d = np.linalg.norm(v - ref, axis=1)
            else:
                fig.add_trace(go.Scatter(x=t, y=v, name=run["label"], line=dict(color=color), showlegend=k == 0),
                              row=top, col=1)
                d = v - ref
            fig.add_trace(go.Scatter(x=t, y=d, name=run["label"], line=dict(color=color), showlegend=False),
                          row=bot, col=1)
        unit = specs[n].unit
        fig.update_yaxes(title_text=f"[{unit}]", row=top, col=1)
        fig.update_yaxes(title_text=f"Δ [{unit}]", row=bot, col=1)
        fig.update_xaxes(title_text="x [m]" if path else "t [s]", row=top, col=1)
        fig.update_xaxes(title_text="t [s]", row=bot, col=1)
    fig.update_layout(height=300 * 2 * len(names), **_LAYOUT)
    return fig


def animation_figure(mechanism: str, design, t, series: dict, factor: float = 50.0) -> go.Figure:
    """The mechanism over the cycle with its elastic displacements multiplied by ``factor``.

    Joints follow the rigid kinematics except the elastic ends (the slider-crank's slider on
    its guide, the four-bar's joint C); each flexible link is drawn as a parabola through its
    ends and its midpoint, whose elastic displacement (simulated ``*_midpoint`` minus the rigid
    midpoint) is exaggerated ``factor`` times. A play button and a time slider drive it.

    Parameters
    ----------
    mechanism : {"slider-crank", "four-bar"}
    design : array_like (n_var,)
        Paper units.
    t : ndarray (n_t,)
        Times (s) of ``series``.
    series : dict
        The design's simulated responses (SI), with ``crank_angle`` and the midpoints.
    factor : float
        Exaggeration of the elastic displacements (1 = true scale).
    """
    t = np.asarray(t, dtype=float)
    th = np.asarray(series["crank_angle"], dtype=float) if "crank_angle" in series else _omega(mechanism) * t
    p = joint_positions(mechanism, design, th)
    rigid = rigid_responses(mechanism, design, t)
    if mechanism == "slider-crank":
        pos = np.asarray(series.get("slider_position", p["B"][:, 0]))
        p["B"] = np.stack([p["B"][:, 0] + factor * (pos - p["B"][:, 0]), p["B"][:, 1]], -1)
        pairs = {"rod": ("rod_midpoint", ("A", "B"))}
    else:
        if "joint_C" in series:
            p["C"] = p["C"] + factor * (np.asarray(series["joint_C"]) - p["C"])
        pairs = {"coupler": ("coupler_midpoint", ("B", "C")), "follower": ("follower_midpoint", ("D", "C"))}
    mids = {}
    for link, (key, (a, b)) in pairs.items():
        off = np.asarray(series[key]) - rigid[key] if key in series else 0.0
        mids[link] = 0.5 * (p[a] + p[b]) + factor * off
    n = t.size
    frames = [go.Frame(data=_frame_traces(mechanism, p, i, mids), name=str(i)) for i in range(n)]
    shown = list(range(0, n, max(1, n // 60)))
    # open on the slider step where the drawn bow is largest, so the deflection shows at once
    bow = np.sum([np.linalg.norm(mids[k] - 0.5 * (p[a] + p[b]), axis=1) for k, (_, (a, b)) in pairs.items()],
                 axis=0)
    first = int(np.argmax(bow[shown]))
    fig = go.Figure(data=_frame_traces(mechanism, p, shown[first], mids), frames=frames)
    steps = [dict(method="animate", label=f"{t[i]:.3f}", args=[[str(i)], dict(mode="immediate", frame=dict(
        duration=0, redraw=False), transition=dict(duration=0))]) for i in shown]
    fig.update_layout(
        title=f"{mechanism} over the cycle, elastic displacements × {factor:g}", showlegend=False, height=500,
        updatemenus=[dict(type="buttons", direction="left", showactive=False, x=0.0, y=0.0, xanchor="left",
                          yanchor="top", pad=dict(t=60, r=10), buttons=[
                              dict(label="▶ play", method="animate",
                                   args=[None, dict(frame=dict(duration=40, redraw=False), fromcurrent=True,
                                                    transition=dict(duration=0))]),
                              dict(label="❚❚ pause", method="animate",
                                   args=[[None], dict(mode="immediate", frame=dict(duration=0, redraw=False))])])],
        sliders=[dict(steps=steps, active=first, currentvalue=dict(prefix="t [s] = "), x=0.16, len=0.84, y=0.0,
                      yanchor="top", pad=dict(t=50))], **_LAYOUT)
    fig.update_layout(margin=dict(l=60, r=20, t=40, b=20))
    full = dict(p)
    full.update({f"mid_{k}": v for k, v in mids.items()})
    _equal_axes(fig, full)
    return fig


def pareto_pick(F, weights, feasible=None) -> int:
    """Index of the front point a weighted sum ``sum_k w_k F[:, k]`` picks (feasible first).

    Examples
    --------
    >>> pareto_pick([[1.0, 0.0], [0.0, 1.0], [0.4, 0.4]], [1.0, 1.0])
    2
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    ws = F @ np.asarray(weights, dtype=float)
    if feasible is not None and np.any(feasible):
        ws = np.where(np.asarray(feasible, dtype=bool), ws, np.inf)
    return int(np.argmin(ws))


def pareto_projections_figure(front: dict, weights) -> go.Figure:
    """2-D projections of a front on each pair of its first three objectives, the pick marked."""
    F = np.atleast_2d(np.asarray(front["F"], dtype=float))
    names = list(front["objectives"])[:3]
    feas = np.asarray(front.get("feasible", [True] * len(F)), dtype=bool)
    i = pareto_pick(F, weights, feas)
    pairs = [(0, 1)] if len(names) == 2 else [(0, 1), (0, 2), (1, 2)]
    fig = make_subplots(rows=1, cols=len(pairs), horizontal_spacing=0.08)
    color = np.where(feas, "#1f77b4", "#bbbbbb")
    for c, (a, b) in enumerate(pairs, start=1):
        fig.add_trace(go.Scatter(x=F[:, a], y=F[:, b], mode="markers", name="front", showlegend=c == 1,
                                 marker=dict(color=color, size=7)), row=1, col=c)
        fig.add_trace(go.Scatter(x=[F[i, a]], y=[F[i, b]], mode="markers", name="weighted-sum pick",
                                 showlegend=c == 1, marker=dict(color="#d62728", size=15, symbol="star")),
                      row=1, col=c)
        fig.update_xaxes(title_text=f"{names[a]} error", row=1, col=c)
        fig.update_yaxes(title_text=f"{names[b]} error", row=1, col=c)
    fig.update_layout(title="2-D projections", height=360, **_LAYOUT)
    return fig


def pareto_figure(front: dict, weights) -> go.Figure:
    """A front (2-D, or 3-D for three or more objectives: the first three) with the point the
    weights pick marked.

    Parameters
    ----------
    front : dict
        ``results.json``'s ``front``: ``objectives``, ``F``, ``feasible``.
    weights : sequence of float
        One weight per objective.
    """
    F = np.atleast_2d(np.asarray(front["F"], dtype=float))
    names = list(front["objectives"])
    feas = np.asarray(front.get("feasible", [True] * len(F)), dtype=bool)
    i = pareto_pick(F, weights, feas)
    shown = ", ".join(f"{n}={w:g}" for n, w in zip(names, weights))
    color = np.where(feas, "#1f77b4", "#bbbbbb")
    if F.shape[1] == 2:
        fig = go.Figure([go.Scatter(x=F[:, 0], y=F[:, 1], mode="markers", name="front",
                                    marker=dict(color=color, size=8)),
                         go.Scatter(x=[F[i, 0]], y=[F[i, 1]], mode="markers", name="weighted-sum pick",
                                    marker=dict(color="#d62728", size=16, symbol="star"))])
        fig.update_layout(xaxis_title=names[0], yaxis_title=names[1])
    else:
        fig = go.Figure([go.Scatter3d(x=F[:, 0], y=F[:, 1], z=F[:, 2], mode="markers", name="front",
                                      marker=dict(color=color, size=4)),
                         go.Scatter3d(x=[F[i, 0]], y=[F[i, 1]], z=[F[i, 2]], mode="markers",
                                      name="weighted-sum pick", marker=dict(color="#d62728", size=9,
                                                                            symbol="diamond"))])
        fig.update_layout(scene=dict(xaxis_title=names[0], yaxis_title=names[1], zaxis_title=names[2]),
                          uirevision="front")
    fig.update_layout(title=f"front of {len(F)} points; weights {shown} pick point {i}", height=560, **_LAYOUT)
    if F.shape[1] > 2:  # a 3-D scene needs no axis margins, and its labels need the room
        fig.update_layout(margin=dict(l=0, r=0, t=40, b=0))
    return fig
