"""What the ``crank_torque`` response adds to a coupled run (docs/validation.md, section 6, "Cost").

Run from the repository root:  python docs/scripts/crank_torque_cost.py

200 designs of each mechanism (within +-5 % of SB1, +-3 % of FB1), 2 and 8 elements, default
options; process CPU time, best of 7 interleaved rounds, with the response and with it replaced
by zeros.
"""

from __future__ import annotations

import time
from pathlib import Path
from unittest import mock

import numpy as np

import flexmech_problems as fm
from flexmech_problems.mechanics import four_bar_coupled
from flexmech_problems.mechanics.linkage import _coupled_model, simulate_six_bar

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
ROUNDS = 7


def cpu(f):
    start = time.process_time()
    f()
    return time.process_time() - start


def main():
    rng = np.random.default_rng(0)
    x6 = np.load(DATA / "exudyn_SB1.npz")["design"] * rng.uniform(0.95, 1.05, (200, 1))
    x4 = np.load(DATA / "exudyn_FB1.npz")["design"] * rng.uniform(0.97, 1.03, (200, 1))
    zero6 = lambda linkage, m, q, *a, **k: np.zeros((q.shape[0], q.shape[2]))  # noqa: E731
    zero4 = lambda m, q, *a, **k: np.zeros((q.shape[0], q.shape[2]))  # noqa: E731
    print("| mechanism | elements | with crank_torque (s) | without (s) | added |")
    print("|---|---|---|---|---|")
    for n_el in (2, 8):
        times = {key: [] for key in ("6+", "6-", "4+", "4-")}
        for _ in range(ROUNDS):
            times["6+"].append(cpu(lambda: simulate_six_bar(x6, coupling="coupled", n_elements=n_el)))
            with mock.patch.object(_coupled_model, "crank_torque", zero6):
                times["6-"].append(cpu(lambda: simulate_six_bar(x6, coupling="coupled", n_elements=n_el)))
            times["4+"].append(cpu(lambda: fm.simulate_four_bar(x4, coupling="coupled", n_elements=n_el)))
            with mock.patch.object(four_bar_coupled, "crank_torque", zero4):
                times["4-"].append(cpu(lambda: fm.simulate_four_bar(x4, coupling="coupled", n_elements=n_el)))
        for name, key in (("six-bar", "6"), ("four-bar", "4")):
            w, wo = min(times[key + "+"]), min(times[key + "-"])
            print(f"| {name} | {n_el} | {w:.3f} | {wo:.3f} | {100 * (w / wo - 1):.0f} % |", flush=True)


if __name__ == "__main__":
    main()
