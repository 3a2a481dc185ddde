"""benchmarks/single_design.py, the one-design comparison with Exudyn (docs/performance.md): its
accuracy helper is the Eq. 24 measure of docs/validation.md, and it runs without Exudyn.

Exudyn is optional: the one test that runs it skips without it.
"""

import importlib.util
import sys
from pathlib import Path
from unittest import mock

import numpy as np
import pytest

import flexmech_problems as fm

from .conftest import nrmse

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bench():
    # the benchmark pins thread pools through os.environ when imported (benchmarks/_timing.py):
    # keep that out of the test session
    with mock.patch.dict("os.environ"), mock.patch.object(sys, "path", [str(ROOT / "benchmarks"), *sys.path]):
        spec = importlib.util.spec_from_file_location("_single_design", ROOT / "benchmarks" / "single_design.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    return mod


def test_accuracy_is_eq24_against_the_references_range(bench):
    rng = np.random.default_rng(3)
    ref = {k: rng.normal(size=121) for k in bench.CHANNELS}
    # a run whose range differs from the reference's: the candidate's range would give other values
    run = {k: 3.0 * v + rng.normal(scale=0.1, size=121) for k, v in ref.items()}
    got = bench.accuracy(run, ref)
    for k in bench.CHANNELS:
        assert got[k] == pytest.approx(nrmse(run[k], ref[k]), rel=1e-12)
        by_run_range = np.sqrt(np.mean(((run[k] - ref[k]) / np.ptp(run[k])) ** 2))
        assert got[k] > 2.0 * by_run_range


def test_accuracy_of_our_run_equals_the_validation_table(bench):
    """Our side of the comparison: the stored SC1 reference, in the conditions docs/validation.md
    uses (its 2-element row: 8.41e-03, 7.86e-04, 7.60e-02)."""
    ref = dict(np.load(bench.REFERENCE))
    assert np.array_equal(ref["design"], bench.TABLE_I)
    r = fm.simulate_slider_crank(ref["design"], n_elements=2, **bench.EXUDYN_OPTIONS)
    got = bench.accuracy(r, ref)
    for k in bench.CHANNELS:
        assert got[k] == pytest.approx(nrmse(r[k], ref[k]), rel=1e-12)
    assert [f"{got[k]:.2e}" for k in bench.CHANNELS] == ["8.41e-03", "7.86e-04", "7.60e-02"]


def test_without_exudyn_only_our_side_is_printed(bench, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "exudyn", None)  # `import exudyn` now raises ImportError
    assert bench.load_exudyn_script() is None
    bench.main(["--exudyn", "--repeat", "1", "--rounds", "1"])
    out = capsys.readouterr().out
    assert "Exudyn is not installed" in out
    assert "simulate_slider_crank, 2 el." in out and "8.41e-03" in out
    assert "Exudyn ANCF" not in out and "speed-up" not in out


def test_exudyn_run_on_the_output_grid_is_the_reference_scripts_run(bench):
    """Recording the sensors on the 121-point grid (so that coarse steps work) leaves the solution
    as it is: the same samples, bit for bit, as the script's own 0.1 ms sensors."""
    try:
        import exudyn  # noqa: F401
    except ImportError:
        pytest.skip("Exudyn is optional (the validation extra)")
    spec = importlib.util.spec_from_file_location("_mer_plain", bench.EXUDYN_SCRIPT)
    plain = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plain)
    design = list(bench.TABLE_I)
    fine, _ = plain.run_slider_crank(design, 2, 1e-4, plain.REF["rho_inf"])
    coarse = bench.exudyn_run(bench.load_exudyn_script(), design, 2, 1e-4)
    stride = (plain.N_FINE - 1) // (plain.N_COARSE - 1)
    for k in bench.CHANNELS:
        assert np.array_equal(coarse[k], fine[k][::stride])
