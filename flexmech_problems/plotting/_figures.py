"""The figures of a synthesis, a Pareto study and a simulation (framework-free inputs).

Every function takes plain arrays (SI units) and returns a :class:`matplotlib.figure.Figure`;
save it with :func:`~flexmech_problems.plotting.save_figure`.
"""

from __future__ import annotations

import itertools
import math
import re

import numpy as np

from ..mechanics import get_mechanism, list_mechanisms
from ..synthesis import ResponseSpec
from ._style import TARGET_STYLE, algorithm_color, display_scale, new_figure

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from typing import Any

    import numpy.typing as npt
    from matplotlib.figure import Figure

__all__ = [
    "LOG_FLOOR",
    "RIGID_STYLE",
    "error_evolution_figure",
    "pareto_2d_size",
    "pareto_figures",
    "response_figure",
    "simulation_figure",
]

#: on log axes an error of exactly 0 (a design reproducing the target) is drawn at this value
LOG_FLOOR = 1e-16


def _short(label: str) -> str:
    """``"slider velocity (Eq. 27)"`` -> ``"slider velocity"``."""
    return re.sub(r"\s*\(.*?\)\s*$", "", label)


#: the rigid mechanism's response (closed-form kinematics of the same design): grey, dotted
RIGID_STYLE: dict[str, Any] = {"color": "0.45", "linestyle": ":", "linewidth": 1.8, "zorder": 9}


def response_figure(spec: ResponseSpec, curves: Mapping[str, tuple[npt.ArrayLike, npt.ArrayLike]],
                    target: tuple[npt.ArrayLike, npt.ArrayLike] | None = None, *, target_label: str = "target",
                    title: str | None = None, reference: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
                    reference_label: str = "rigid mechanism (target design)") -> Figure:
    """One response of several designs against the target (the paper's Figs. 9-11, 25-29).

    Parameters
    ----------
    spec : ResponseSpec
        The response (from :func:`flexmech_problems.synthesis.responses_of`): its ``unit`` labels
        the axes and ``path`` selects an x-y plot of a planar path instead of a time plot.
    curves : dict
        ``{label: (t, values)}`` per design, ``t`` in s and ``values`` in SI, shape (n_t,) or
        (n_t, 2) for a path. The colour follows the label's first word (the algorithm name, see
        :func:`algorithm_color`). NaN values (a design that could not be simulated) are not drawn.
    target : (t, values) or None
        The target response, drawn black and dashed on top; ``None`` when the target has no data
        for this response (the legend says so).
    target_label : str
        Legend entry of the target.
    title : str, optional
        Default: the response's label.
    reference : (t, values) or None
        The same response of the rigid mechanism (what the flexibility changes), drawn grey and
        dotted; ``None``: not drawn.
    reference_label : str
        Legend entry of ``reference``.

    Returns
    -------
    matplotlib.figure.Figure
        Size ``FIGURE_SIZES["path"]`` for a path, ``FIGURE_SIZES["response"]`` otherwise. A time
        response with a target gets a second panel below: each curve minus the target (the
        curves often overlap the target at the scale of the response). The legend of a time
        response sits below the axes, never over the curves.
    """
    unit, scale = display_scale(spec.unit)
    fig = new_figure("path" if spec.path else "response")
    with_diff = target is not None and not spec.path and bool(curves)
    if with_diff:
        ax, axd = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1.3))
    else:
        ax, axd = fig.add_subplot(), None
    for label, (t, v) in curves.items():
        v = np.asarray(v, dtype=float) * scale
        style: dict[str, Any] = {"color": algorithm_color(label), "linewidth": 1.4, "label": label}
        if spec.path:
            ax.plot(v[:, 0], v[:, 1], **style)
        else:
            t = np.asarray(t, dtype=float)
            ax.plot(t, v, **style)
            if axd is not None:
                # the curves overlap the target at plot scale: show what separates them
                ref = np.interp(t, np.asarray(target[0], dtype=float),  # type: ignore[index]  # axd: with a target
                                np.asarray(target[1], dtype=float) * scale)  # type: ignore[index]
                axd.plot(t, v - ref, color=style["color"], linewidth=1.2)
    if target is not None:
        tt, tv = target
        tv = np.asarray(tv, dtype=float) * scale
        if spec.path:
            ax.plot(tv[:, 0], tv[:, 1], label=target_label, **TARGET_STYLE)
        else:
            ax.plot(np.asarray(tt, dtype=float), tv, label=target_label, **TARGET_STYLE)
    else:
        ax.plot([], [], label=f"{target_label}: no data for this response", **TARGET_STYLE)
    if reference is not None:
        rt, rv = reference
        rv = np.asarray(rv, dtype=float) * scale
        if spec.path:
            ax.plot(rv[:, 0], rv[:, 1], label=reference_label, **RIGID_STYLE)
        else:
            ax.plot(np.asarray(rt, dtype=float), rv, label=reference_label, **RIGID_STYLE)
    name = _short(spec.label)
    if spec.path:
        ax.set_xlabel(f"x [{unit}]")
        ax.set_ylabel(f"y [{unit}]")
        ax.set_aspect("equal", adjustable="datalim")
    elif axd is not None:
        ax.set_ylabel(f"{name} [{unit}]")
        axd.axhline(0.0, **{**TARGET_STYLE, "linewidth": 1.0})
        axd.set_xlabel("time [s]")
        axd.set_ylabel(f"minus target [{unit}]")
        axd.grid(True, alpha=0.3)
    else:
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{name} [{unit}]")
    ax.set_title(title or spec.label)
    ax.grid(True, alpha=0.3)
    if spec.path:
        ax.legend(loc="best", fontsize="small", framealpha=0.85)
    else:  # a time response fills its axes: the legend goes below them (it hid acceleration peaks)
        n = len(ax.get_legend_handles_labels()[1])
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", fontsize="small",
                   ncols=min(3, max(1, n)), frameon=False)
    return fig


def error_evolution_figure(histories: Mapping[str, Any], *, ylabel: str = "best objective",
                           title: str = "error evolution", xlabel: str = "generation") -> Figure:
    """Best error so far per generation, one line per algorithm, log scale (the paper's Fig. 12).

    Parameters
    ----------
    histories : dict
        ``{label: (x, best)}`` with ``x`` the generations or the evaluations so far; ``best``
        may hold NaN (no feasible design yet), which is not drawn. Zeros are drawn at
        :data:`LOG_FLOOR` (the axis label says so).
    ylabel, title, xlabel : str
        ``xlabel="evaluations"`` when ``x`` counts evaluations (algorithms compared at an
        equal evaluation budget).

    Returns
    -------
    matplotlib.figure.Figure
        Size ``FIGURE_SIZES["history"]``.
    """
    fig = new_figure("history")
    ax = fig.add_subplot()
    floored = False
    for label, (gens, best) in histories.items():
        g = np.asarray(gens, dtype=float)
        b = np.asarray(best, dtype=float)
        ok = np.isfinite(b)
        floored |= bool(np.any(b[ok] <= 0))
        b = np.where(ok, np.maximum(b, LOG_FLOOR), np.nan)
        ax.step(g, b, where="post", color=algorithm_color(label), linewidth=1.5, label=label)
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel + (f" (0 drawn at {LOG_FLOOR:g})" if floored else ""))
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    if histories:
        ax.legend(loc="best", fontsize="small", ncols=2 if len(histories) > 4 else 1)
    return fig


def _log_ok(values):
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return v.size > 0 and bool(np.all(v > 0))


def pareto_2d_size(n_obj: int) -> tuple[float, float]:
    """Size in inches of the 2-D projections of an ``n_obj``-objective front (3 panels a row)."""
    n_pairs = n_obj * (n_obj - 1) // 2
    n_cols = min(3, n_pairs)
    return (4.25 * n_cols, 3.75 * math.ceil(n_pairs / n_cols) + 0.5)


def pareto_figures(F: npt.ArrayLike, names: Sequence[str],
                   marks: Mapping[str, npt.NDArray[np.float64] | Sequence[float]] | None = None, *,
                   front_label: str = "front", units: str = "-") -> dict[str, Figure | None]:
    """A Pareto front: every 2-D projection, and a 3-D view of the first three objectives.

    Parameters
    ----------
    F : array_like, shape (n_points, n_obj)
        Objective values of the front (``n_obj >= 2``).
    names : sequence of str
        Objective names (axis labels).
    marks : dict, optional
        ``{label: point}`` designs to mark on every view (e.g. the weighted-sum optimum); a point
        has ``n_obj`` values. The colour follows the label's algorithm name; the first mark is a
        star, the next ones diamonds, squares, ...
    front_label : str
        Legend entry of the front (its colour follows this label's first word).
    units : str
        Unit of the objectives (dimensionless errors by default).

    Returns
    -------
    dict
        ``{"pareto_2d": Figure, "pareto_3d": Figure or None}``; the 3-D view needs three
        objectives. Axes are logarithmic when every value is positive.
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    n_obj = F.shape[1]
    if n_obj < 2 or len(names) != n_obj:
        raise ValueError(f"F must have one column per name (>= 2); got {F.shape} and {len(names)} names")
    marks = {k: np.asarray(v, dtype=float) for k, v in (marks or {}).items()}
    symbols = ("*", "D", "s", "^", "v", "P")
    front_color = algorithm_color(front_label)
    suffix = "" if units in ("", "-") else f" [{units}]"

    pairs = list(itertools.combinations(range(n_obj), 2))
    n_cols = min(3, len(pairs))
    n_rows = math.ceil(len(pairs) / n_cols)
    fig2 = new_figure(figsize=pareto_2d_size(n_obj))
    for k, (i, j) in enumerate(pairs):
        ax = fig2.add_subplot(n_rows, n_cols, k + 1)
        ax.scatter(F[:, i], F[:, j], s=16, color=front_color, alpha=0.75, label=front_label)
        for (label, p), sym in zip(marks.items(), itertools.cycle(symbols)):
            ax.scatter([p[i]], [p[j]], marker=sym, s=160 if sym == "*" else 70, color=algorithm_color(label),
                       edgecolors="black", linewidths=0.8, zorder=5, label=label)
        if _log_ok(np.concatenate([F[:, i], [p[i] for p in marks.values()]])):
            ax.set_xscale("log")
        if _log_ok(np.concatenate([F[:, j], [p[j] for p in marks.values()]])):
            ax.set_yscale("log")
        # log axes spanning less than a decade label their minor ticks: keep them legible
        ax.tick_params(axis="x", which="both", labelrotation=35, labelsize="small")
        ax.set_xlabel(f"{names[i]} error{suffix}")
        ax.set_ylabel(f"{names[j]} error{suffix}")
        ax.grid(True, which="both", alpha=0.3)
        if k == 0:
            ax.legend(loc="best", fontsize="small")
    fig2.suptitle(f"Pareto front: 2-D projections ({F.shape[0]} points)")

    fig3 = None
    if n_obj >= 3:
        fig3 = new_figure("pareto3d")
        ax = fig3.add_subplot(projection="3d")
        # log axes are not supported in 3-D: plot log10 of positive errors instead
        logs = [_log_ok(np.concatenate([F[:, c], [p[c] for p in marks.values()]])) for c in range(3)]

        def tr(v, c):
            return np.log10(v) if logs[c] else v

        ax.scatter(tr(F[:, 0], 0), tr(F[:, 1], 1), tr(F[:, 2], 2), s=16, color=front_color, alpha=0.75,
                   label=front_label)
        for (label, p), sym in zip(marks.items(), itertools.cycle(symbols)):
            ax.scatter([tr(p[0], 0)], [tr(p[1], 1)], [tr(p[2], 2)], marker=sym, s=160 if sym == "*" else 70,
                       color=algorithm_color(label), edgecolors="black", linewidths=0.8, label=label)
        labels = [(f"log10 {names[c]} error" if logs[c] else f"{names[c]} error") + suffix for c in range(3)]
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        ax.set_zlabel(labels[2])
        ax.legend(loc="upper left", fontsize="small")
        more = f" (first 3 of {n_obj} objectives)" if n_obj > 3 else ""
        ax.set_title(f"Pareto front: 3-D view{more}")
    return {"pareto_2d": fig2, "pareto_3d": fig3}


def _simulation_panels(mechanism):
    """The panels of :func:`simulation_figure`, from the mechanism's spec: (keys, SI unit, label)."""
    if mechanism not in list_mechanisms():
        raise ValueError(f"mechanism must be one of {list_mechanisms()}; got {mechanism!r}")
    return tuple((p.keys, p.unit, p.label) for p in get_mechanism(mechanism).plot_panels)


def simulation_figure(mechanism: str, t: npt.ArrayLike, responses: Mapping[str, npt.ArrayLike], *,
                      title: str | None = None, label: str = "flexible",
                      reference: Mapping[str, npt.ArrayLike] | None = None,
                      reference_label: str = "rigid mechanism") -> Figure:
    """The main responses of one simulated design in a 2 x 2 panel.

    Parameters
    ----------
    mechanism : str
        A registered mechanism (``"slider-crank"``, ``"four-bar"``, ...); its spec's
        ``plot_panels`` say what is drawn.
    t : array_like
        Times in s.
    responses : dict
        Engine response name -> array in SI (as in :class:`flexmech_problems.Responses` of one
        design): the slider-crank's slider velocity and acceleration, rod midpoint deflection
        and axial force; the four-bar's midpoint paths, deflections and axial forces.
    title : str, optional
    label : str
        Label of a panel's lone curve (no legend is drawn for it: the panel title names it).
    reference : dict, optional
        Response name -> the rigid mechanism's response (same shapes and units), drawn grey and
        dotted in the panels that show that response, with one legend entry below the panels.
    reference_label : str

    Returns
    -------
    matplotlib.figure.Figure
        Size ``FIGURE_SIZES["simulation"]``.
    """
    panels = _simulation_panels(mechanism)
    t = np.asarray(t, dtype=float)
    reference = reference or {}
    rigid_line = None
    fig = new_figure("simulation")
    colors = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")
    for k, (keys, si, name) in enumerate(panels):
        ax = fig.add_subplot(2, 2, k + 1)
        unit, scale = display_scale(si)
        n_curves = 0
        for key, color in zip(keys, colors):
            if key not in responses:
                continue
            v = np.asarray(responses[key], dtype=float) * scale
            lab = key.replace("_", " ") if len(keys) > 1 else label
            if v.ndim == 2:
                ax.plot(v[:, 0], v[:, 1], color=color, label=lab)
            else:
                ax.plot(t, v, color=color, label=lab)
            n_curves += 1
            if key in reference:
                r = np.asarray(reference[key], dtype=float) * scale
                if r.ndim == 2:
                    rigid_line = ax.plot(r[:, 0], r[:, 1], **RIGID_STYLE)[0]
                else:
                    rigid_line = ax.plot(t, r, **RIGID_STYLE)[0]
        if keys[0].endswith("_midpoint") or keys[0] == "joint_C":
            ax.set_xlabel(f"x [{unit}]")
            ax.set_ylabel(f"y [{unit}]")
            ax.set_aspect("equal", adjustable="datalim")
        else:
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"{name} [{unit}]")
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
        if n_curves > 1:  # a lone curve needs no legend: the panel title names it
            ax.legend(loc="best", fontsize="small")
    if rigid_line is not None:  # one entry for every panel's rigid curve, below the panels
        fig.legend([rigid_line], [f"{reference_label} (same design)"], loc="outside lower center",
                   fontsize="small", frameon=False)
    if title:
        fig.suptitle(title)
    return fig
