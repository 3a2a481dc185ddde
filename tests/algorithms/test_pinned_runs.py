"""Pinned runs: a few short campaign runs of every algorithm return exactly the stored best F.

The values were produced by the campaign's runner path (``campaigns.runner.run_one``: the
problem's fused kernel, ``minimize_tracked`` and its best-so-far tracker) before the loop's
bookkeeping was made cheaper (the bulk evaluator, direct population reads), and reproduced to
the bit after it; a change that moves any number a run computes changes a run's trajectory,
so these are the tripwire for "bit-identical" performance work. They hold for this package's
pinned numerics on x86-64 (numpy's and numba's rounding); a new numpy or numba may move them,
which is then a result change to look at, not to re-pin blindly.
"""

from __future__ import annotations

import pytest

from flexmech_problems.campaigns.runner import RunSpec, run_one

# (problem, algorithm): (best_f as float.hex, evaluations), seed 3, pop_size 10, 300 evaluations
PINNED = {
    ("slider-crank-combined", "GA"): ('0x1.db7db7b3631d0p-9', 300),  # 0.0036277090782219426 feasible=1
    ("slider-crank-combined", "SA"): ('0x1.4989780227f2ep-9', 300),  # 0.0025141676897674414 feasible=1
    ("slider-crank-combined", "DE"): ('0x1.ce3cbea100ddcp-9', 300),  # 0.003526590604907771 feasible=1
    ("slider-crank-combined", "PSO"): ('0x1.26934eee707eep-8', 300),  # 0.004494864244806591 feasible=1
    ("slider-crank-combined", "ICA"): ('0x1.6c7249dfe4c86p-5', 306),  # 0.044488090788171994 feasible=1
    ("slider-crank-combined", "ABC"): ('0x1.2716cf4d9659dp-6', 300),  # 0.01801080936852416 feasible=1
    ("slider-crank-combined", "AC"): ('0x1.6e20c256ecad4p-8', 300),  # 0.0055866693937100705 feasible=1
    ("four-bar-combined", "GA"): ('0x1.10818bd21fc30p-7', 300),  # 0.008316224357484442 feasible=1
    ("four-bar-combined", "SA"): ('0x1.1912810706689p-3', 300),  # 0.137242324854743 feasible=1
    ("four-bar-combined", "DE"): ('0x1.5e44ef5dcedfcp-7', 300),  # 0.010689370039123063 feasible=1
    ("four-bar-combined", "PSO"): ('0x1.c56aeb663b251p-7', 300),  # 0.013837208691677068 feasible=1
    ("four-bar-combined", "ICA"): ('0x1.dfebb2d9723f2p-5', 302),  # 0.05858406955264418 feasible=1
    ("four-bar-combined", "ABC"): ('0x1.0c7bec9126db2p-3', 300),  # 0.13109574144332964 feasible=1
    ("four-bar-combined", "AC"): ('0x1.c968fb56bd77ep-6', 300),  # 0.027918096016001474 feasible=1
}


@pytest.mark.parametrize("problem, algorithm", sorted(PINNED))
def test_run_reproduces_its_pinned_best(problem, algorithm):
    best_hex, n_evals = PINNED[(problem, algorithm)]
    record = run_one(RunSpec(campaign="pinned", problem=problem, algorithm=algorithm, seed=3, pop_size=10,
                             n_evals=300))
    assert record["status"] == "done", record.get("message")
    assert record["n_evals"] == n_evals
    assert record["feasible"] == 1
    assert record["best_f"].hex() == best_hex, (record["best_f"], float.fromhex(best_hex))
