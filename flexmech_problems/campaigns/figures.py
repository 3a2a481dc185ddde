"""Figures of a campaign report (matplotlib, no pyplot: ``Figure`` objects rendered by Agg).

* :func:`histogram_figure`: per algorithm, the histogram of the runs' best errors with the fitted
  normal law (the paper's Figs. A1-A5);
* :func:`radar_figure`: the performance "heptagon" (Figs. 13, 18, 23, 30): one axis per
  algorithm, one polygon per response, the radius ``-log10(error)`` of that response at the
  algorithm's representative design, so that a vertex further out is a smaller error; the
  coloured rings are the qualitative thresholds (red inside ``moderated``: Limited; amber
  between: Moderated; green outside ``excellent``: Excellent). An ideal heptagon lies in the green;
* :func:`convergence_figure`: median (and quartiles) over the seeds of the best error so far
  against evaluations (Figs. 12, 19, 24).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

__all__ = ["convergence_figure", "histogram_figure", "radar_figure", "ERROR_FLOOR"]

#: errors below this (exact zeros included) are drawn at it on log scales
ERROR_FLOOR = 1e-16

_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
           "#bcbd22", "#17becf"]


def _figure(w, h):
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    return Figure(figsize=(w, h), layout="constrained")


def histogram_figure(problem, cells, path):
    """Histograms of each algorithm's best errors with the fitted normal density (counts scale)."""
    from scipy import stats as st

    algs = [a for a in cells if cells[a].get("n", 0) > 0]
    ncol = min(4, max(1, len(algs)))
    nrow = max(1, math.ceil(len(algs) / ncol))
    fig = _figure(3.2 * ncol, 2.6 * nrow)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    for ax in axes.flat[len(algs):]:
        ax.set_visible(False)
    for ax, a in zip(axes.flat, algs):
        c = cells[a]
        v = np.asarray(c["values"], dtype=float)
        mu, sigma = c["mu"], c["sigma"]
        if np.ptp(v) > 0:
            bins = int(min(20, max(5, math.ceil(math.sqrt(v.size)))))
            counts, edges, _ = ax.hist(v, bins=bins, color="#9ecae1", edgecolor="#3182bd")
            width = edges[1] - edges[0]
            if sigma > 0:
                # errors are >= 0: the fitted law (the paper's, for its tables) is drawn on x >= 0 only
                lo = max(0.0, min(edges[0], mu - 3 * sigma))
                x = np.linspace(lo, max(edges[-1], mu + 3 * sigma), 200)
                ax.plot(x, st.norm.pdf(x, mu, sigma) * v.size * width, color="#d62728", lw=1.5)
                ax.set_xlim(left=max(0.0, ax.get_xlim()[0]))
        else:
            ax.bar([v[0]], [v.size], width=max(abs(v[0]) * 0.05, 1e-12), color="#9ecae1", edgecolor="#3182bd")
        ax.set_title(f"{a}: mu={mu:.3g}, sigma={sigma:.2g}", fontsize=9)
        ax.set_xlabel("best error of a run", fontsize=8)
        ax.set_ylabel("runs", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
    fig.suptitle(f"{problem}: best error over {max((cells[a]['n'] for a in algs), default=0)} runs "
                 f"per algorithm\nnormal-law fit, drawn for errors >= 0", fontsize=10)
    fig.savefig(path, dpi=110)
    return path


def radar_figure(problem, cells, error_names, path, *, excellent, moderated, which="representative"):
    """The performance polygon of ``problem`` (see the module docstring)."""
    algs = [a for a in cells if cells[a].get("n", 0) > 0]
    fig = _figure(6.8, 5.8)
    ax = fig.add_subplot(projection="polar")
    n = len(algs)
    theta = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ax.set_theta_offset(np.pi / 2)   # first algorithm at the top, the others clockwise
    ax.set_theta_direction(-1)
    rad = {}
    for name in error_names:
        e = np.array([cells[a][which]["errors"].get(name, np.nan) for a in algs], dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            rad[name] = -np.log10(np.clip(e, ERROR_FLOOR, None))
    r_green, r_amber = -math.log10(excellent), -math.log10(moderated)
    vals = np.concatenate([v[np.isfinite(v)] for v in rad.values()]) if rad else np.array([])
    rmax = max(r_green + 1.0, math.ceil(vals.max()) + 0.5 if vals.size else 0.0)
    rmin = min(0.0, math.floor(vals.min()) if vals.size else 0.0)
    ring = np.linspace(0, 2 * np.pi, 361)
    ax.fill_between(ring, rmin, r_amber, color="#f4cccc", alpha=0.6, lw=0)
    ax.fill_between(ring, r_amber, r_green, color="#ffe599", alpha=0.6, lw=0)
    ax.fill_between(ring, r_green, rmax, color="#d9ead3", alpha=0.6, lw=0)
    ax.plot(ring, np.full_like(ring, r_amber), color="#e69138", lw=1.2)
    ax.plot(ring, np.full_like(ring, r_green), color="#38761d", lw=1.2)
    for k, name in enumerate(error_names):
        r = rad[name]
        col = _COLORS[k % len(_COLORS)]
        closed_t, closed_r = np.append(theta, theta[:1]), np.append(r, r[:1])
        ax.plot(closed_t, closed_r, "o-", color=col, lw=1.6, ms=4, label=name)
    ax.set_xticks(theta)
    ax.set_xticklabels(algs, fontsize=9)
    ticks = [t for t in range(int(math.ceil(rmin)), int(math.floor(rmax)) + 1) if t % 2 == 0 or rmax - rmin < 8]
    ax.set_yticks(ticks)
    ax.set_yticklabels([f"1e-{t}" if t > 0 else ("1" if t == 0 else f"1e{-t}") for t in ticks], fontsize=7)
    ax.set_ylim(rmin, rmax)
    ax.set_xlim(0, 2 * np.pi)
    ax.set_title(f"{problem}: error of each response at each algorithm's {which.replace('_', ' ')} design\n"
                 f"radius -log10(error), outward is better\ngreen < {excellent:g} Excellent; "
                 f"amber < {moderated:g} Moderated; red Limited", fontsize=8)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.savefig(path, dpi=110)
    return path


def _step_values(history, grid):
    n = np.asarray(history["n_evals"], dtype=float)
    f = np.array([np.nan if v is None else v for v in history["best_f"]], dtype=float)
    idx = np.searchsorted(n, grid, side="right") - 1
    out = np.full(grid.shape, np.nan)
    ok = idx >= 0
    out[ok] = f[idx[ok]]
    return out


def convergence_figure(problem, records_by_alg, path):
    """Median and interquartile band of the best error so far against evaluations."""
    fig = _figure(6.4, 4.2)
    ax = fig.add_subplot()
    top = max((max(r["history"]["n_evals"]) for rs in records_by_alg.values() for r in rs if r["history"]["n_evals"]),
              default=1)
    grid = np.unique(np.linspace(1, top, 300).round())
    for k, (a, recs) in enumerate(records_by_alg.items()):
        if not recs:
            continue
        Y = np.vstack([_step_values(r["history"], grid) for r in recs])
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            med = np.nanmedian(Y, axis=0)
            lo, hi = np.nanpercentile(Y, 25, axis=0), np.nanpercentile(Y, 75, axis=0)
        col = _COLORS[k % len(_COLORS)]
        ax.plot(grid, np.clip(med, ERROR_FLOOR, None), color=col, lw=1.5, label=a)
        if len(recs) > 1:
            ax.fill_between(grid, np.clip(lo, ERROR_FLOOR, None), np.clip(hi, ERROR_FLOOR, None), color=col,
                            alpha=0.15, lw=0)
    ax.set_yscale("log")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best error so far")
    ax.set_title(f"{problem}: median over seeds (band: quartiles)", fontsize=9)
    ax.legend(fontsize=8, ncol=2)
    ax.grid(True, which="both", alpha=0.3)
    fig.savefig(path, dpi=110)
    return path
