"""Cost of the coupled closed-loop models next to the substructured ones, per design.

Run:  python benchmarks/coupled.py [--batch 1000] [--repeat 3] [--elements 2,8]
      [--mechanism four-bar,six-bar] [--clock wall|cpu]

Prints the machine and its load average, then for each mechanism and element count the time per
design of the substructured and the coupled model (``simulate_four_bar(X, coupling=...)``,
``simulate_six_bar(X, coupling=...)``, the six-bar's substructured model with its default joint
shortening) at the given batch of assembling designs (default options otherwise: quasi-static
start, zeta = 0.02, 121 outputs over 0.48 s), their ratio, and the coupled model's mean and
largest number of propagations per design (its fixed point's passes). Minima over repeats, one
core (see _timing.py), in one process, on the wall clock or the process's CPU clock (on a shared
machine): compare ratios rather than absolute figures there.
"""

from __future__ import annotations

import argparse

# one core: pin every thread pool before numpy / numba load
from _timing import best_time  # noqa: E402

import os  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics.linkage import SIX_BAR, linkage_assembly, simulate_six_bar  # noqa: E402
from flexmech_problems.mechanics.linkage._kinematics import resolve  # noqa: E402

# the box of the four-bar problems (benchmarks/engine.py): only assembling designs are kept
FB_LO = np.array([100.0, 70.0, 200.0, 200.0])
FB_HI = np.array([300.0, 200.0, 300.0, 300.0])


def designs(n, rng):
    out = []
    while sum(len(o) for o in out) < n:
        x = FB_LO + (FB_HI - FB_LO) * rng.random((4 * n, 4))
        out.append(x[fm.mechanics.four_bar_assembly(*x.T)[0]])
    return np.concatenate(out)[:n]


# six-bars around the example (the four-bar of Table I plus link5, link6 and F), +-10 %
SB_CENTRE = np.array([285.0, 100.0, 250.0, 250.0, 220.0, 240.0, 100.0, 400.0])


def six_bar_designs(n, rng):
    out = []
    while sum(len(o) for o in out) < n:
        x = SB_CENTRE * (0.9 + 0.2 * rng.random((4 * n, 8)))
        ok, _ = linkage_assembly(SIX_BAR, resolve(SIX_BAR, x, {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0}))
        out.append(x[ok])
    return np.concatenate(out)[:n]


def best(fn, repeat, clock):
    if clock == "wall":
        return best_time(fn, repeat)
    t = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        t = min(t, time.process_time() - t0)
    return t


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}; {os.cpu_count()} logical CPUs (1 used); Python {platform.python_version()}, numpy {np.__version__}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--elements", default="2,8")
    ap.add_argument("--mechanism", default="four-bar,six-bar")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall")
    ap.add_argument("--seed", type=int, default=1)
    opt = ap.parse_args()
    rng = np.random.default_rng(opt.seed)
    sims = {"four-bar": (fm.simulate_four_bar, designs(opt.batch, rng),
                         f"assembling four-bars from the box {FB_LO.tolist()} .. {FB_HI.tolist()} mm"),
            "six-bar": (simulate_six_bar, six_bar_designs(opt.batch, rng),
                        f"assembling six-bars within +-10 % of {SB_CENTRE.tolist()} mm")}
    print(f"machine: {machine()}")
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}; {opt.clock} clock")
    print(f"batch: {opt.batch} designs, default options, best of {opt.repeat}")
    print("| mechanism | elements | substructured (ms/design) | coupled (ms/design) | ratio | "
          "propagations (mean, max) | valid (sub, coupled) |")
    print("|---|---|---|---|---|---|---|")
    for name in opt.mechanism.split(","):
        sim, x, what = sims[name]
        for n_el in (int(v) for v in opt.elements.split(",")):
            sim(x[:2], n_elements=n_el, coupling="coupled")  # compile and warm up
            sub = best(lambda: sim(x, n_elements=n_el), opt.repeat, opt.clock)
            cpl = best(lambda: sim(x, n_elements=n_el, coupling="coupled"), opt.repeat, opt.clock)
            r = sim(x, n_elements=n_el, coupling="coupled")
            r_sub = sim(x, n_elements=n_el)
            passes = r["coupling_passes"]
            print(f"| {name} | {n_el} | {1e3 * sub / len(x):.3f} | {1e3 * cpl / len(x):.3f} | {cpl / sub:.2f} | "
                  f"{passes.mean():.2f}, {passes.max()} | {int(r_sub.valid.sum())}, {int(r.valid.sum())} |")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("designs: " + "; ".join(f"{k}: {v[2]}" for k, v in sims.items() if k in opt.mechanism.split(",")))


if __name__ == "__main__":
    main()
