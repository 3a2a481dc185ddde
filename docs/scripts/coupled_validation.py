"""Regenerate the numbers of the coupled four-bar sections of docs/validation.md and docs/model.md.

Run from the repository root:  python docs/scripts/coupled_validation.py [--figure docs/figures]

Prints markdown tables: the four-bar formulations against Exudyn (FB1-FB4, 8 and 2 elements),
the coupled model's mesh and time-step convergence, its 2-element error in the default regime,
and what the coupling changes in the default regime. Needs only the package (and matplotlib for
the figure); the reference comes from tests/data/exudyn_FB*.npz.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from unittest import mock

import numpy as np

import flexmech_problems as fm
from flexmech_problems.mechanics import four_bar_coupled

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
FB_IDS = ("FB1", "FB2", "FB3", "FB4")
DEFL = ("coupler_midpoint_deflection", "follower_midpoint_deflection")
PATHS = ("coupler_midpoint", "follower_midpoint", "joint_C")
UNDEFORMED = dict(zeta=0.0, initial_state="undeformed")


def nrmse(r, ref):
    """Eq. (24) measure of r against ref (ref's range); paths: the larger of x and y."""
    r, ref = np.asarray(r), np.asarray(ref)
    if ref.ndim == 2:
        return max(nrmse(r[:, c], ref[:, c]) for c in range(ref.shape[1]))
    return float(np.sqrt(np.mean(((r - ref) / np.ptp(ref)) ** 2)))


def linear_loop(design, **kw):
    """The coupled model without the links' second-order chord shortening: the classic linear
    closed-loop KED assembly (the joint moves with the links' elongations only), solved to the
    same fixed point."""
    def no_shortening(g0, q, qd, qdd, length):
        z = np.zeros_like(q[:, 0])
        return z, z, z
    with mock.patch.object(four_bar_coupled, "chord_shortening", no_shortening):
        return fm.simulate_four_bar(design, coupling="coupled", **kw)


FORMULATIONS = {
    "substructured": lambda x, **kw: fm.simulate_four_bar(x, coupling="substructured", **kw),
    "linear loop": linear_loop,
    "coupled": lambda x, **kw: fm.simulate_four_bar(x, coupling="coupled", **kw),
}


def exudyn_table(max_step):
    head = ["design", "elements", "formulation"] + list(DEFL) + list(PATHS)
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for did in FB_IDS:
        d = np.load(DATA / f"exudyn_{did}.npz")
        for n in (2, 8):
            for name, sim in FORMULATIONS.items():
                r = sim(d["design"], n_elements=n, max_step=max_step, **UNDEFORMED)
                vals = [nrmse(r[k], d[k]) for k in DEFL + PATHS]
                lines.append(f"| {did} | {n} | {name} | " + " | ".join(f"{v:.2e}" for v in vals) + " |")
    return "\n".join(lines)


def designs():
    return np.array([np.load(DATA / f"exudyn_{did}.npz")["design"] for did in FB_IDS])


def mesh_table(options, label):
    x = designs()
    ref = fm.simulate_four_bar(x, coupling="coupled", n_elements=32, **options)
    lines = [f"{label}: largest over FB1-FB4 of the Eq. (24) difference to 32 elements per link", "",
             "| elements | " + " | ".join(DEFL + PATHS) + " |", "|---|" + "---|" * len(DEFL + PATHS)]
    for n in (2, 4, 8, 16):
        r = fm.simulate_four_bar(x, coupling="coupled", n_elements=n, **options)
        vals = [max(nrmse(r[k][i], ref[k][i]) for i in range(len(x))) for k in DEFL + PATHS]
        lines.append(f"| {n} | " + " | ".join(f"{v:.2e}" for v in vals) + " |")
    return "\n".join(lines)


def step_table():
    x = designs()
    lines = ["Time step: largest over FB1-FB4 of the difference to max_step = 0.125 ms (8 elements)", "",
             "| max_step (ms) | default regime, follower deflection | undeformed, zeta = 0, follower deflection |",
             "|---|---|---|"]
    refs = [fm.simulate_four_bar(x, coupling="coupled", n_elements=8, max_step=1.25e-4, **o)
            for o in ({}, UNDEFORMED)]
    for ms in (4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4):
        vals = []
        for o, ref in zip(({}, UNDEFORMED), refs):
            r = fm.simulate_four_bar(x, coupling="coupled", n_elements=8, max_step=ms, **o)
            vals.append(max(nrmse(r[DEFL[1]][i], ref[DEFL[1]][i]) for i in range(len(x))))
        lines.append(f"| {ms * 1e3:g} | {vals[0]:.2e} | {vals[1]:.2e} |")
    return "\n".join(lines)


def default_regime_table():
    """What the coupling changes in the default regime, and the cost of each formulation."""
    x = designs()
    sub = fm.simulate_four_bar(x, n_elements=8)
    cpl = fm.simulate_four_bar(x, coupling="coupled", n_elements=8)
    lines = ["| design | coupler deflection | follower deflection | coupler path | propagations |",
             "|---|---|---|---|---|"]
    for i, did in enumerate(FB_IDS):
        lines.append(f"| {did} | {nrmse(sub[DEFL[0]][i], cpl[DEFL[0]][i]):.2e} | "
                     f"{nrmse(sub[DEFL[1]][i], cpl[DEFL[1]][i]):.2e} | "
                     f"{nrmse(sub['coupler_midpoint'][i], cpl['coupler_midpoint'][i]):.2e} | "
                     f"{cpl['coupling_passes'][i]} |")
    return "\n".join(lines)


def figure(path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = np.load(DATA / "exudyn_FB3.npz")
    key = "follower_midpoint_deflection"
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(d["t"], d[key] * 1e3, "k-", lw=2.5, label="Exudyn (ANCF, 32 elements)")
    span = np.ptp(d[key])
    for name, style in (("substructured", "C1--"), ("coupled", "C0-")):
        r = FORMULATIONS[name](d["design"], n_elements=8, max_step=1e-3, **UNDEFORMED)
        label = f"{name}, 8 elements (Eq. 24: {100 * nrmse(r[key], d[key]):.2f} %)"
        axes[0].plot(d["t"], r[key] * 1e3, style, lw=1.2, label=label)
        axes[1].plot(d["t"], 100 * (r[key] - d[key]) / span, style, lw=1.2, label=label)
    axes[0].set_ylabel("follower midpoint\ndeflection (mm)")
    axes[1].set_ylabel("model - Exudyn\n(% of Exudyn's range)")
    for ax in axes:
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("FB3 = [280, 140, 260, 230] mm (transmission angle down to 32.5 deg),\n"
                 "undeformed start, no damping", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--figure", default=None, help="folder to write validation_four_bar_coupled.png to")
    opt = ap.parse_args()
    for ms in (1e-3, 4e-3):
        print(f"## Against Exudyn (undeformed start, zeta = 0), max_step = {ms * 1e3:g} ms\n")
        print(exudyn_table(ms), "\n")
    print("## Mesh convergence\n")
    print(mesh_table({}, "Default regime (quasi-static start, zeta = 0.02)"), "\n")
    print(mesh_table(dict(UNDEFORMED, max_step=2.5e-4), "Undeformed start, zeta = 0, max_step = 0.25 ms"), "\n")
    print("## Time step\n")
    print(step_table(), "\n")
    print("## Substructured against coupled, default regime (8 elements)\n")
    print(default_regime_table())
    if opt.figure:
        figure(Path(opt.figure) / "validation_four_bar_coupled.png")


if __name__ == "__main__":
    main()
