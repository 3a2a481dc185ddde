"""The general linkage path against the specialised simulators, on one core.

Run:  python benchmarks/linkage.py [--repeat 5] [--batch 200]

Prints the machine and, for a batch of random designs inside the paper's boxes (Tables II and
III), the wall time per call and designs/s of

* ``simulate_four_bar`` and ``simulate_linkage(FOUR_BAR_LINKAGE, ...)``;
* ``simulate_slider_crank`` and ``simulate_linkage(SLIDER_CRANK_LINKAGE, ...)`` (the numpy
  slider-crank path: the problems' fused kernel is faster still, see benchmarks/fused.py);
* ``simulate_six_bar`` (four flexible links) for scale,

in the paper preset and the default model, with the ratio general / specialised. Timings are
minima over repeats in one process; on a shared machine compare the ratios.
"""

from __future__ import annotations

import argparse

from _timing import best_time  # noqa: E402  (pins the thread pools before numpy loads)

import os  # noqa: E402
import platform  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics.linkage import (  # noqa: E402
    FOUR_BAR_LINKAGE,
    SLIDER_CRANK_LINKAGE,
    simulate_linkage,
    simulate_six_bar,
)
from flexmech_problems.problems import PAPER_MODEL  # noqa: E402


def _cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _designs(linkage, n, rng):
    lo = np.array([v.bounds[0] for v in linkage.variables])
    hi = np.array([v.bounds[1] for v in linkage.variables])
    return lo + (hi - lo) * rng.random((n, lo.size))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--batch", type=int, default=200)
    opt = ap.parse_args()
    rng = np.random.default_rng(2026)
    print(f"machine: {_cpu()}, {os.cpu_count()} cores (one used); batch {opt.batch}, best of {opt.repeat}")
    xs = {"four-bar": _designs(FOUR_BAR_LINKAGE, opt.batch, rng),
          "slider-crank": _designs(SLIDER_CRANK_LINKAGE, opt.batch, rng)}
    six = np.tile([285, 100, 250, 250, 220, 240, 100, 400], (opt.batch, 1)) * (1 + 0.02 * rng.random((opt.batch, 8)))
    presets = {"paper": dict(PAPER_MODEL), "default": {}}
    print(f"{'preset':8s} {'mechanism':13s} {'specialised s':>14s} {'general s':>10s} {'ratio':>6s} {'general designs/s':>18s}")
    for pname, opts in presets.items():
        for mech, spec_fn, lk in (("four-bar", fm.simulate_four_bar, FOUR_BAR_LINKAGE),
                                  ("slider-crank", fm.simulate_slider_crank, SLIDER_CRANK_LINKAGE)):
            o = dict(opts, slider="kinematic") if (mech == "slider-crank" and pname == "paper") else dict(opts)
            x = xs[mech]
            spec_fn(x[:2], **o), simulate_linkage(lk, x[:2], **o)  # compile / warm up
            ts = best_time(lambda: spec_fn(x, **o), opt.repeat)
            tg = best_time(lambda: simulate_linkage(lk, x, **o), opt.repeat)
            print(f"{pname:8s} {mech:13s} {ts:14.4f} {tg:10.4f} {tg / ts:6.2f} {opt.batch / tg:18.0f}")
        simulate_six_bar(six[:2], **opts)
        t6 = best_time(lambda: simulate_six_bar(six, **opts), opt.repeat)
        print(f"{pname:8s} {'six-bar':13s} {'':>14s} {t6:10.4f} {'':>6s} {opt.batch / t6:18.0f}")


if __name__ == "__main__":
    main()
