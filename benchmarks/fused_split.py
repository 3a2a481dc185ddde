"""Where a fused evaluation spends its time: the compiled kernel against its numpy set-up.

Run:  python benchmarks/fused_split.py [--repeat 7] [--batch 1000] [--mechanism slider-crank|four-bar]

Times the fused call the problems make (``slider_crank_errors`` or ``four_bar_errors``) on the
process CPU clock for the default model and the paper preset, and inside each call the compiled
kernel alone (``_kernel``, wrapped here in a timer); the rest is the set-up and the masks. For the
slider-crank that set-up is the per-design axial modes with the slider mass and, for the coupled
models, the modal weights, each in a compiled pass of its own (numpy's modal weights for the
uncoupled ones), the input checks and the array layout. For the four-bar the
script also times, inside the call, the modal weights (``propagation_arrays``) and the link
sections (``link_sections``), and around it ``problem.evaluate`` (pymoo's bookkeeping, the
constraints and masks on top of the call); what remains of the set-up is the input checks, the
frequencies, the coupler angle on the grid (numpy ``arctan2``/``arccos``), the array layout and
the masks. Every variant is timed once per round, in turn, and the best round kept (a shared
machine's load then falls on all alike); compare the ms of one run with each other, not across
runs.
"""

from __future__ import annotations

import argparse

import _timing  # noqa: E402,F401  (pins the thread pools to one thread)

import time  # noqa: E402

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics import _fused_four_bar as fused_fb  # noqa: E402
from flexmech_problems.mechanics import _fused_slider_crank as fused_sc  # noqa: E402

MODELS = {
    "slider-crank": {
        "default model": {"geometric_stiffness": True, "rotating_frame": True, "slider": "elastic",
                          "initial_state": "quasi-static"},
        "paper preset": {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False,
                         "slider": "kinematic"},
    },
    "four-bar": {
        "default model": {"geometric_stiffness": True, "rotating_frame": True, "initial_state": "quasi-static"},
        "paper preset": {},  # what get_problem("four-bar-combined") runs
    },
}
#: the parts of the four-bar's set-up timed on their own (names looked up in _fused_four_bar)
FOUR_BAR_PARTS = ("propagation_arrays", "link_sections")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--mechanism", choices=tuple(MODELS), default="slider-crank")
    args = ap.parse_args(argv)
    four_bar = args.mechanism == "four-bar"
    mod = fused_fb if four_bar else fused_sc
    models = MODELS[args.mechanism]
    name = "four-bar-combined" if four_bar else "slider-crank-combined"
    p = fm.get_problem(name, **models["default model"])
    x = p.xl + (p.xu - p.xl) * np.random.default_rng(7).random((args.batch, p.n_var))
    call = mod.four_bar_errors if four_bar else mod.slider_crank_errors
    parts = ("_kernel",) + (FOUR_BAR_PARTS if four_bar else ())
    spent = dict.fromkeys(parts, 0.0)
    saved = {k: getattr(mod, k) for k in parts}

    def timer(key, f):
        def timed(*a, **kw):
            t0 = time.process_time()
            out = f(*a, **kw)
            spent[key] += time.process_time() - t0
            return out
        return timed

    problems = {lab: fm.get_problem(name, **opts) for lab, opts in models.items()}
    for k, f in saved.items():
        setattr(mod, k, timer(k, f))
    try:
        for lab, opts in models.items():
            pr = problems[lab]
            tgt = {k: pr._target_on_grid[k] for k in mod.FUSED_KEYS}
            call(x, pr.t, tgt, **pr.model_options)  # compiled and warm
            if four_bar:
                pr.evaluate(x, return_values_of=["F", "G", "E"])
        keys = ("call",) + parts + (("evaluate",) if four_bar else ())
        best = {lab: dict.fromkeys(keys, np.inf) for lab in models}
        for _ in range(args.repeat):
            for lab in models:
                pr = problems[lab]
                tgt = {k: pr._target_on_grid[k] for k in mod.FUSED_KEYS}
                for k in parts:
                    spent[k] = 0.0
                t0 = time.process_time()
                call(x, pr.t, tgt, **pr.model_options)
                got = {"call": time.process_time() - t0, **spent}
                if four_bar:
                    t0 = time.process_time()
                    pr.evaluate(x, return_values_of=["F", "G", "E"])
                    got["evaluate"] = time.process_time() - t0
                for k, v in got.items():
                    best[lab][k] = min(best[lab][k], v)
    finally:
        for k, f in saved.items():
            setattr(mod, k, f)
    scale = 1e3 * 1000 / args.batch
    print(f"{args.mechanism}, batch {args.batch}, process CPU clock, best of {args.repeat} interleaved rounds "
          f"(ms per 1000 designs)")
    for lab, b in best.items():
        line = (f"  {lab:14s} call {b['call'] * scale:6.2f}  kernel {b['_kernel'] * scale:6.2f}  numpy set-up and "
                f"masks {(b['call'] - b['_kernel']) * scale:6.2f}")
        if four_bar:
            line += (f" (of which modal weights {b['propagation_arrays'] * scale:5.2f}, link sections "
                     f"{b['link_sections'] * scale:5.2f})  problem.evaluate {b['evaluate'] * scale:6.2f}")
        print(line)


if __name__ == "__main__":
    main()
