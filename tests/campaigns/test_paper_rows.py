"""Agreement with the paper's reported designs (see docs/paper_agreement.md)."""

import pytest

from flexmech_problems.campaigns import paper_row_errors


def test_table_AII_velocity_rows_above_rounding_match_within_15_percent():
    rows = {r["algorithm"]: r for r in paper_row_errors("table_AII_velocity_synthesis")}
    for name in ("GA", "SA", "ABC"):
        assert rows[name]["ratio"] == pytest.approx(1.0, abs=0.15), name
    assert rows["GA"]["ratio"] == pytest.approx(1.0, abs=1e-3)  # the unrounded row: 0.04 %
    # the other rows are printed to 4 decimals; their errors are at the rounding level
    for name in ("DE", "PSO", "ICA", "AC"):
        assert rows[name]["our_error"] < 2e-8


def test_table_AIV_combined_rows_pso_ga_ica_abc_match():
    rows = {r["algorithm"]: r for r in paper_row_errors("table_AIV_combined_synthesis")}
    for name, tol in (("PSO", 0.06), ("GA", 0.08), ("ICA", 0.2), ("ABC", 0.2)):
        assert rows[name]["ratio"] == pytest.approx(1.0, abs=tol), name
    # SA, DE and AC report combined errors below their own displacement error: inconsistent rows
    for name in ("SA", "DE", "AC"):
        assert rows[name]["ratio"] > 10
