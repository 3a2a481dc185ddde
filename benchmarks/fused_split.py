"""Where a fused slider-crank evaluation spends its time: the compiled kernel against its numpy set-up.

Run:  python benchmarks/fused_split.py [--repeat 7] [--batch 1000]

Times ``slider_crank_errors`` (what the problems call) on the process CPU clock for the default
model and the paper preset, and inside each call the compiled kernel alone (``_kernel``, wrapped
here in a timer); the rest is the set-up (the per-design axial modes with the slider mass and,
for the coupled models, the modal weights, each in a compiled pass of its own; numpy's modal
weights for the uncoupled ones; input checks, the array layout) and the masks.
Every variant is timed once per round, in turn, and the best round kept (a shared machine's load
then falls on all alike); compare the ms of one run with each other, not across runs.
"""

from __future__ import annotations

import argparse

import _timing  # noqa: E402,F401  (pins the thread pools to one thread)

import time  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics import _fused_slider_crank as fused  # noqa: E402

MODELS = {
    "default model": {"geometric_stiffness": True, "rotating_frame": True, "slider": "elastic",
                      "initial_state": "quasi-static"},
    "paper preset": {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False, "slider": "kinematic"},
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--batch", type=int, default=1000)
    args = ap.parse_args(argv)
    p = fm.get_problem("slider-crank-combined", **MODELS["default model"])
    x = p.xl + (p.xu - p.xl) * np.random.default_rng(7).random((args.batch, p.n_var))
    tgt = {k: p._target_on_grid[k] for k in fused.FUSED_KEYS}
    spent = [0.0]
    kernel = fused._kernel

    def timed(*a):
        t0 = time.process_time()
        out = kernel(*a)
        spent[0] += time.process_time() - t0
        return out

    fused._kernel = timed
    try:
        for opts in MODELS.values():
            fused.slider_crank_errors(x, p.t, tgt, **opts)  # compiled and warm
        best = {name: (np.inf, np.inf) for name in MODELS}
        for _ in range(args.repeat):
            for name, opts in MODELS.items():
                spent[0] = 0.0
                t0 = time.process_time()
                fused.slider_crank_errors(x, p.t, tgt, **opts)
                call = time.process_time() - t0
                best[name] = (min(best[name][0], call), min(best[name][1], spent[0]))
    finally:
        fused._kernel = kernel
    scale = 1e3 * 1000 / args.batch
    print(f"batch {args.batch}, process CPU clock, best of {args.repeat} interleaved rounds (ms per 1000 designs)")
    for name, (call, kern) in best.items():
        print(f"  {name:14s} call {call * scale:6.2f}  kernel {kern * scale:6.2f}  numpy set-up and masks "
              f"{(call - kern) * scale:6.2f}")


if __name__ == "__main__":
    main()
