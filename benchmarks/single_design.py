"""One design, one call: our simulators' cost against Exudyn's for the same slider-crank run.

Run:  python benchmarks/single_design.py [--repeat 50]

Times one call of ``simulate_slider_crank`` for the Table I design (every response, 121 outputs
over 0.48 s, default model) with 2 and 4 elements per link, and the fused kernel's errors for
the same design, best of ``--repeat`` (wall and process CPU time). Exudyn's figures are not
rerun here (it is an optional dependency; ``tests/data/`` holds its stored reference): issue 15
quotes about 2.5 s for Exudyn 1.13 ANCF on a 2-element, 2 %-accurate run and 5.7 s for
4 elements at 0.06 %; ``docs/validation.md`` gives our model's accuracy at each mesh.
"""

from __future__ import annotations

import argparse
import time

from _timing import best_time  # noqa: E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics._fused_slider_crank import FUSED_KEYS, slider_crank_errors  # noqa: E402

TABLE_I = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
FOUR_BAR = np.array([285.0, 100.0, 250.0, 250.0])


def _cpu_best(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=50)
    args = ap.parse_args(argv)
    ref = fm.simulate_slider_crank(TABLE_I)
    targets = {k: ref[k] for k in FUSED_KEYS}
    runs = {
        "simulate_slider_crank, 2 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=2),
        "simulate_slider_crank, 4 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=4),
        "simulate_slider_crank, 8 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=8),
        "fused slider-crank errors, 2 elements": lambda: slider_crank_errors(TABLE_I[None], None, targets),
        "simulate_four_bar, 2 elements": lambda: fm.simulate_four_bar(FOUR_BAR, n_elements=2),
    }
    print(f"{'one design, default model':40s} {'wall ms':>9s} {'CPU ms':>9s} {'x Exudyn 2 el.':>15s} "
          f"{'x Exudyn 4 el.':>15s}")
    for name, fn in runs.items():
        fn()
        wall = best_time(fn, args.repeat)
        cpu = _cpu_best(fn, args.repeat)
        print(f"{name:40s} {1e3 * wall:9.2f} {1e3 * cpu:9.2f} {2.5 / wall:15.0f} {5.7 / wall:15.0f}")


if __name__ == "__main__":
    main()
