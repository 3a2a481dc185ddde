"""Pinned runs: a few short campaign runs of every algorithm return exactly the stored best F.

The values were produced by the campaign's runner path (``campaigns.runner.run_one``: the
problem's fused kernel, ``minimize_tracked`` and its best-so-far tracker) before the loop's
bookkeeping was made cheaper (the bulk evaluator, direct population reads), and reproduced to
the bit after it; a change that moves any number a run computes changes a run's trajectory,
so these are the tripwire for "bit-identical" performance work. They hold for this package's
pinned numerics on x86-64 (numpy's and numba's rounding); a new numpy or numba may move them,
which is then a result change to look at, not to re-pin blindly.

The bits also depend on the machine's rounding (``tests/_rounding.py``: OpenBLAS picks its
kernels by CPU, numpy its SIMD routines): the pins are kept per rounding fingerprint. Under
OpenBLAS's Haswell kernels 13 of the 14 runs reach their SkylakeX best to within 4.3e-16 and one
(DE on the slider-crank) takes another trajectory after a rounding-level difference, so a pin
cannot be compared to a tolerance: a machine with a rounding not listed here skips these tests
(the bit-identity of runs against each other on one machine is tested everywhere, e.g. in
``test_lockstep.py`` and ``test_array_loops.py``).
"""

from __future__ import annotations

import pytest

from flexmech_problems.campaigns.runner import RunSpec, run_one
from tests._rounding import fingerprint

# (problem, algorithm): (best_f as float.hex, evaluations), seed 3, pop_size 10, 300 evaluations;
# made under OpenBLAS's SkylakeX kernels (tests/fixtures/rounding.json)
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

# the same runs under OpenBLAS 0.3.31's Haswell kernels (OPENBLAS_CORETYPE=Haswell, numpy 2.4.6
# with its AVX-512 dispatch), reproduced from the same code on 2026-12-24
PINNED_HASWELL = {
    ("slider-crank-combined", "GA"): ('0x1.db7db7b3631c4p-9', 300),  # 0.0036277090782219374 feasible=1
    ("slider-crank-combined", "SA"): ('0x1.4989780227f38p-9', 300),  # 0.0025141676897674457 feasible=1
    ("slider-crank-combined", "DE"): ('0x1.91edb4458e020p-12', 300),  # 0.0003833089179781108 feasible=1
    ("slider-crank-combined", "PSO"): ('0x1.26934eee707f9p-8', 300),  # 0.004494864244806601 feasible=1
    ("slider-crank-combined", "ICA"): ('0x1.6c7249dfe4c74p-5', 306),  # 0.04448809078817187 feasible=1
    ("slider-crank-combined", "ABC"): ('0x1.2716cf4d965b1p-6', 300),  # 0.01801080936852423 feasible=1
    ("slider-crank-combined", "AC"): ('0x1.6e20c256ecadcp-8', 300),  # 0.005586669393710077 feasible=1
    ("four-bar-combined", "GA"): ('0x1.10818bd21fc52p-7', 300),  # 0.008316224357484501 feasible=1
    ("four-bar-combined", "SA"): ('0x1.1912810706688p-3', 300),  # 0.13724232485474297 feasible=1
    ("four-bar-combined", "DE"): ('0x1.5e44ef5dcedc6p-7', 300),  # 0.010689370039122969 feasible=1
    ("four-bar-combined", "PSO"): ('0x1.c56aeb663b26ep-7', 300),  # 0.013837208691677119 feasible=1
    ("four-bar-combined", "ICA"): ('0x1.dfebb2d9723e3p-5', 302),  # 0.05858406955264408 feasible=1
    ("four-bar-combined", "ABC"): ('0x1.0c7bec9126db0p-3', 300),  # 0.13109574144332958 feasible=1
    ("four-bar-combined", "AC"): ('0x1.c968fb56bd771p-6', 300),  # 0.02791809601600143 feasible=1
}

#: rounding fingerprint (tests/_rounding.py) -> the pins made under it
PINNED_BY_ROUNDING = {"f3f0efb59600d0e6": PINNED, "0b3440e4242c49b1": PINNED_HASWELL}


def test_every_rounding_pins_the_same_runs():
    assert all(sorted(p) == sorted(PINNED) for p in PINNED_BY_ROUNDING.values())


@pytest.mark.parametrize("problem, algorithm", sorted(PINNED))
def test_run_reproduces_its_pinned_best(problem, algorithm):
    fp = fingerprint()
    if fp not in PINNED_BY_ROUNDING:
        pytest.skip(f"no pins for this machine's rounding (fingerprint {fp}, tests/_rounding.py)")
    best_hex, n_evals = PINNED_BY_ROUNDING[fp][(problem, algorithm)]
    record = run_one(RunSpec(campaign="pinned", problem=problem, algorithm=algorithm, seed=3, pop_size=10,
                             n_evals=300))
    assert record["status"] == "done", record.get("message")
    assert record["n_evals"] == n_evals
    assert record["feasible"] == 1
    assert record["best_f"].hex() == best_hex, (record["best_f"], float.fromhex(best_hex))
