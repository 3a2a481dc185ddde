"""Cost of the coupled closed-loop four-bar next to the substructured one, per design.

Run:  python benchmarks/coupled.py [--batch 1000] [--repeat 3] [--elements 2,8]

Prints the machine, then for each element count the time per design of
``simulate_four_bar(X, coupling="substructured")`` and ``coupling="coupled"`` at the given batch
of assembling four-bars (default options otherwise: quasi-static start, zeta = 0.02, 121 outputs
over 0.48 s), their ratio, and the coupled model's mean and largest number of propagations per
design (its fixed point's passes). Minima over repeats, one core (see _timing.py), in one
process: compare ratios rather than absolute figures on a shared machine.
"""

from __future__ import annotations

import argparse

# one core: pin every thread pool before numpy / numba load
from _timing import best_time  # noqa: E402

import os  # noqa: E402
import platform  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402

# the box of the four-bar problems (benchmarks/engine.py): only assembling designs are kept
FB_LO = np.array([100.0, 70.0, 200.0, 200.0])
FB_HI = np.array([300.0, 200.0, 300.0, 300.0])


def designs(n, rng):
    out = []
    while sum(len(o) for o in out) < n:
        x = FB_LO + (FB_HI - FB_LO) * rng.random((4 * n, 4))
        out.append(x[fm.mechanics.four_bar_assembly(*x.T)[0]])
    return np.concatenate(out)[:n]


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
    ap.add_argument("--seed", type=int, default=1)
    opt = ap.parse_args()
    x = designs(opt.batch, np.random.default_rng(opt.seed))
    print(f"machine: {machine()}")
    print(f"batch: {opt.batch} assembling four-bars from the box {FB_LO.tolist()} .. {FB_HI.tolist()} mm, "
          f"default options, best of {opt.repeat}")
    print("| elements | substructured (ms/design) | coupled (ms/design) | ratio | propagations (mean, max) | valid (sub, coupled) |")
    print("|---|---|---|---|---|---|")
    for n_el in (int(v) for v in opt.elements.split(",")):
        fm.simulate_four_bar(x[:2], n_elements=n_el, coupling="coupled")  # compile and warm up
        sub = best_time(lambda: fm.simulate_four_bar(x, n_elements=n_el), opt.repeat)
        cpl = best_time(lambda: fm.simulate_four_bar(x, n_elements=n_el, coupling="coupled"), opt.repeat)
        r = fm.simulate_four_bar(x, n_elements=n_el, coupling="coupled")
        r_sub = fm.simulate_four_bar(x, n_elements=n_el)
        passes = r["coupling_passes"]
        print(f"| {n_el} | {1e3 * sub / len(x):.3f} | {1e3 * cpl / len(x):.3f} | {cpl / sub:.2f} | "
              f"{passes.mean():.2f}, {passes.max()} | {int(r_sub.valid.sum())}, {int(r.valid.sum())} |")


if __name__ == "__main__":
    main()
