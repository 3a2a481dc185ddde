"""What issue #18's fix (the field's own axial inertia in the geometric stiffness, the exact
``crank_torque``) costs a coupled run (docs/validation.md, section 6, "Cost").

Run from the repository root:  python docs/scripts/field_axial_cost.py [rounds]

200 designs of each mechanism (within +-5 % of SB1, +-3 % of FB1, as crank_torque_cost.py),
2 and 8 elements, default options; process CPU time, best of the interleaved rounds (default 3),
with the fix (``_loop_iteration.FIELD_AXIAL_INERTIA``, which switches both) and without, and the
coupling passes per design.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from unittest import mock

import numpy as np

import flexmech_problems as fm
from flexmech_problems.mechanics import _loop_iteration
from flexmech_problems.mechanics.linkage import simulate_six_bar

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"


def timed(f):
    start = time.process_time()
    out = f()
    return time.process_time() - start, float(np.mean(out["coupling_passes"]))


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    rng = np.random.default_rng(0)
    x6 = np.load(DATA / "exudyn_SB1.npz")["design"] * rng.uniform(0.95, 1.05, (200, 1))
    x4 = np.load(DATA / "exudyn_FB1.npz")["design"] * rng.uniform(0.97, 1.03, (200, 1))
    runs = {"six-bar": lambda n: simulate_six_bar(x6, coupling="coupled", n_elements=n),
            "four-bar": lambda n: fm.simulate_four_bar(x4, coupling="coupled", n_elements=n)}
    print("| mechanism | elements | with the fix (s) | without (s) | ratio | passes with / without |")
    print("|---|---|---|---|---|---|")
    for n_el in (2, 8):
        times = {(name, on): [] for name in runs for on in (True, False)}
        passes = {}
        for _ in range(rounds):
            for name, run in runs.items():
                for on in (True, False):
                    with mock.patch.object(_loop_iteration, "FIELD_AXIAL_INERTIA", on):
                        t, p = timed(lambda: run(n_el))
                    times[name, on].append(t)
                    passes[name, on] = p
        for name in runs:
            w, wo = min(times[name, True]), min(times[name, False])
            print(f"| {name} | {n_el} | {w:.3f} | {wo:.3f} | {w / wo:.2f} | {passes[name, True]:.2f} / "
                  f"{passes[name, False]:.2f} |", flush=True)


if __name__ == "__main__":
    main()
