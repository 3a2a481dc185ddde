"""Regenerate the numbers of the coupled six-bar (docs/validation.md, section 6).

Run from the repository root:  python docs/scripts/coupled_six_bar_validation.py [--figure docs/figures]

Prints markdown tables: the six-bar's substructured and coupled models against Exudyn (SB1, SB2;
2 and 8 elements per link; undeformed start, zeta = 0, 1 ms step, and the default 4 ms), the
sensitivity of SB2's link6 to its bending stiffness, the joints' compliance at every step
(smoothed as in the model, and unsmoothed), the coupled model's mesh and time-step
convergence, and what the coupling changes in the default regime. Needs only the package (and
matplotlib for the figure); the reference comes from tests/data/exudyn_SB*.npz.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from unittest import mock

from flexmech_problems.mechanics import _coupled
from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, simulate_linkage, simulate_six_bar

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
SB_IDS = ("SB1", "SB2")
LINKS = ("coupler", "follower", "link5", "link6")
DEFL = tuple(f"{nm}_midpoint_deflection" for nm in LINKS)
PATHS = tuple(f"{nm}_midpoint" for nm in LINKS) + ("joint_C", "joint_E")
UNDEFORMED = dict(zeta=0.0, initial_state="undeformed")
MATERIAL = np.array([2660.0, 71e9, 1.5, 24.0])  # the references' links (tests/data/README.md)


def nrmse(r, ref):
    """Eq. (24) measure of r against ref (ref's range); paths: the larger of x and y."""
    r, ref = np.asarray(r), np.asarray(ref)
    if ref.ndim == 2:
        return max(nrmse(r[:, c], ref[:, c]) for c in range(ref.shape[1]))
    return float(np.sqrt(np.mean(((r - ref) / np.ptp(ref)) ** 2)))


def designs():
    return np.array([np.load(DATA / f"exudyn_{did}.npz")["design"] for did in SB_IDS])


def exudyn_table(max_step, elements=(2, 8), couplings=("substructured", "coupled")):
    head = ["design", "elements", "model"] + [nm + " deflection" for nm in LINKS] + ["largest path", "passes"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for did in SB_IDS:
        d = np.load(DATA / f"exudyn_{did}.npz")
        for n in elements:
            for cpl in couplings:
                r = simulate_six_bar(d["design"], n_elements=n, max_step=max_step, coupling=cpl, **UNDEFORMED)
                vals = [nrmse(r[k], d[k]) for k in DEFL]
                path = max(nrmse(r[k], d[k]) for k in PATHS)
                passes = r["coupling_passes"] if cpl == "coupled" else "-"
                lines.append(f"| {did} | {n} | {cpl} | " + " | ".join(f"{v:.2e}" for v in vals)
                             + f" | {path:.2e} | {passes} |")
    return "\n".join(lines)


def sensitivity_table():
    """SB2's link6 against Exudyn when link6's (or the coupler's) modulus changes slightly."""
    d = np.load(DATA / "exudyn_SB2.npz")
    lines = ["| link whose E changes | change of E | link6 deflection | coupler deflection |", "|---|---|---|---|"]
    for which in (3, 0):
        for f in (-1e-3, -5e-4, 0.0, 5e-4, 1e-3):
            props = np.tile(MATERIAL, (4, 1))
            props[which, 1] *= 1 + f
            r = simulate_six_bar(d["design"], n_elements=8, max_step=1e-3, coupling="coupled",
                                 link_properties=props, **UNDEFORMED)
            lines.append(f"| {LINKS[which]} | {100 * f:+.2f} % | {nrmse(r[DEFL[3]], d[DEFL[3]]):.2e} | "
                         f"{nrmse(r[DEFL[0]], d[DEFL[0]]):.2e} |")
    return "\n".join(lines)


def compliance_table():
    """The joints' compliance at every step against Exudyn (8 elements): the model (its rates
    smoothed on 1 / (COMPLIANCE_BAND omega_1)) and the same compliance unsmoothed."""
    head = ["design", "max_step (ms)", "compliance", "valid", "deflections (coupler, follower[, link5, link6])",
            "passes"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for ms in (1e-3, 5e-4, 2.5e-4, 1.25e-4):
        for band, label in ((_coupled.COMPLIANCE_BAND, "the model's"), (np.inf, "unsmoothed")):
            if band == np.inf and ms > 2.5e-4:
                continue  # unsmoothed: where the steps resolve the upper modes only
            with mock.patch.object(_coupled, "COMPLIANCE_BAND", band):
                for did in ("FB1", "FB2", "FB3", "FB4") + SB_IDS:
                    d = np.load(DATA / f"exudyn_{did}.npz")
                    if did.startswith("SB"):
                        r, links = simulate_six_bar(d["design"], n_elements=8, max_step=ms, coupling="coupled",
                                                    **UNDEFORMED), LINKS
                    else:
                        r, links = simulate_linkage(FOUR_BAR_LINKAGE, d["design"], n_elements=8, max_step=ms,
                                                    coupling="coupled", **UNDEFORMED), LINKS[:2]
                    vals = (", ".join(f"{nrmse(r[f'{nm}_midpoint_deflection'], d[f'{nm}_midpoint_deflection']):.2e}"
                                      for nm in links) if r.valid else "masked: the fixed point did not settle")
                    lines.append(f"| {did} | {ms * 1e3:g} | {label} | {bool(r.valid)} | {vals} | "
                                 f"{r['coupling_passes']} |")
    return "\n".join(lines)


def mesh_table(options, label):
    x = designs()
    ref = simulate_six_bar(x, coupling="coupled", n_elements=32, **options)
    lines = [f"{label}: largest over SB1, SB2 of the Eq. (24) difference to 32 elements per link", "",
             "| elements | " + " | ".join(nm + " deflection" for nm in LINKS) + " | largest path |",
             "|---|" + "---|" * (len(LINKS) + 1)]
    for n in (2, 4, 8, 16):
        r = simulate_six_bar(x, coupling="coupled", n_elements=n, **options)
        vals = [max(nrmse(r[k][i], ref[k][i]) for i in range(len(x))) for k in DEFL]
        path = max(nrmse(r[k][i], ref[k][i]) for k in PATHS for i in range(len(x)))
        lines.append(f"| {n} | " + " | ".join(f"{v:.2e}" for v in vals) + f" | {path:.2e} |")
    return "\n".join(lines)


def step_table():
    x = designs()
    lines = ["Time step: largest over SB1, SB2 and the four links of the deflections' difference to "
             "max_step = 0.125 ms (8 elements)", "",
             "| max_step (ms) | default regime | undeformed, zeta = 0 |", "|---|---|---|"]
    regimes = ({}, UNDEFORMED)
    refs = [simulate_six_bar(x, coupling="coupled", n_elements=8, max_step=1.25e-4, **o) for o in regimes]
    for ms in (4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4):
        vals = []
        for o, ref in zip(regimes, refs):
            r = simulate_six_bar(x, coupling="coupled", n_elements=8, max_step=ms, **o)
            vals.append(max(nrmse(r[k][i], ref[k][i]) for k in DEFL for i in range(len(x))))
        lines.append(f"| {ms * 1e3:g} | {vals[0]:.2e} | {vals[1]:.2e} |")
    return "\n".join(lines)


def default_regime_table():
    """What the coupling changes in the default regime (8 elements)."""
    x = designs()
    sub = simulate_six_bar(x, n_elements=8)
    cpl = simulate_six_bar(x, coupling="coupled", n_elements=8)
    lines = ["| design | " + " | ".join(nm + " deflection" for nm in LINKS) + " | largest path | passes |",
             "|---|" + "---|" * (len(LINKS) + 2)]
    for i, did in enumerate(SB_IDS):
        vals = [nrmse(sub[k][i], cpl[k][i]) for k in DEFL]
        path = max(nrmse(sub[k][i], cpl[k][i]) for k in PATHS)
        lines.append(f"| {did} | " + " | ".join(f"{v:.2e}" for v in vals)
                     + f" | {path:.2e} | {cpl['coupling_passes'][i]} |")
    return "\n".join(lines)


def figure(path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for col, (did, link) in enumerate((("SB1", "link5"), ("SB2", "link6"))):
        d = np.load(DATA / f"exudyn_{did}.npz")
        key = f"{link}_midpoint_deflection"
        span = np.ptp(d[key])
        axes[0, col].plot(d["t"], d[key] * 1e3, "k-", lw=2.5, label="Exudyn (ANCF, 32 elements)")
        for cpl, style in (("substructured", "C1--"), ("coupled", "C0-")):
            r = simulate_six_bar(d["design"], n_elements=8, max_step=1e-3, coupling=cpl, **UNDEFORMED)
            label = f"{cpl}, 8 elements (Eq. 24: {100 * nrmse(r[key], d[key]):.2f} %)"
            axes[0, col].plot(d["t"], r[key] * 1e3, style, lw=1.2, label=label)
            axes[1, col].plot(d["t"], 100 * (r[key] - d[key]) / span, style, lw=1.2, label=label)
        axes[0, col].set_title(f"{did} = {[int(v) for v in d['design']]} mm: {link}", fontsize=9)
        axes[0, col].set_ylabel(f"{link} midpoint\ndeflection (mm)")
        axes[1, col].set_ylabel("model - Exudyn\n(% of Exudyn's range)")
        axes[1, col].set_xlabel("t (s)")
        for ax in axes[:, col]:
            ax.legend(fontsize=7, loc="upper left")
            ax.grid(alpha=0.3)
    fig.suptitle("Six-bar, undeformed start, no damping, 1 ms step", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--figure", default=None, help="folder to write validation_six_bar_coupled.png to")
    opt = ap.parse_args()
    print("## Against Exudyn (undeformed start, zeta = 0), max_step = 1 ms\n")
    print(exudyn_table(1e-3), "\n")
    print("## Against Exudyn, coupled, 8 elements, the default max_step = 4 ms\n")
    print(exudyn_table(4e-3, elements=(8,), couplings=("coupled",)), "\n")
    print("## SB2 (coupled, 8 elements, 1 ms): sensitivity to one link's modulus\n")
    print(sensitivity_table(), "\n")
    print("## The joints' compliance at every step (8 elements, undeformed, zeta = 0)\n")
    print(compliance_table(), "\n")
    print("## Mesh convergence\n")
    print(mesh_table({}, "Default regime (quasi-static start, zeta = 0.02)"), "\n")
    print(mesh_table(dict(UNDEFORMED, max_step=2.5e-4), "Undeformed start, zeta = 0, max_step = 0.25 ms"), "\n")
    print("## Time step\n")
    print(step_table(), "\n")
    print("## Substructured against coupled, default regime (8 elements)\n")
    print(default_regime_table())
    if opt.figure:
        figure(Path(opt.figure) / "validation_six_bar_coupled.png")


if __name__ == "__main__":
    main()
