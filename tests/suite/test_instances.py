"""The benchmark suite's instances: names, versions, categories, registry, best-known values."""

import json
from pathlib import Path

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.suite import CATEGORIES, best_known_data, get_instance, list_instances
from flexmech_problems.suite._best_known import REPRODUCE_RTOL, REPRODUCE_RTOL_SCALABLE, reproduce

ROOT = Path(__file__).resolve().parents[2]


def test_at_least_16_instances_in_at_least_5_categories():
    suite = fm.benchmark_suite()
    assert len(suite) >= 16
    assert len({i.category for i in suite}) >= 5
    assert {i.category for i in suite} <= set(CATEGORIES)
    assert len({i.name for i in suite}) == len(suite)
    for inst in suite:
        assert inst.name.startswith("suite-") and inst.version
        assert inst.id == f"{inst.name}@{inst.version}"
        assert len(inst.description.split()) >= 6, inst.name  # a real paragraph, not a label
        assert inst.degenerate == (inst.category == "paper")


def test_get_problem_returns_the_instances_problem_with_or_without_its_version():
    inst = get_instance("suite-noisy-sc-3pct")
    assert fm.get_problem("suite-noisy-sc-3pct") is inst.problem
    assert fm.get_problem("suite-noisy-sc-3pct@1") is inst.problem
    with pytest.raises(ValueError, match="version '7' is not available.*suite-noisy-sc-3pct@1"):
        fm.get_problem("suite-noisy-sc-3pct@7")
    with pytest.raises(ValueError, match="did you mean 'suite-noisy-sc-3pct'"):
        fm.get_problem("suite-noisy-sc-3pc")
    with pytest.raises(ValueError, match="fixed benchmark instance .* takes no options"):
        fm.get_problem("suite-noisy-sc-3pct", zeta=0.05)
    with pytest.raises(ValueError, match="category must be one of"):
        list_instances("hard")


def test_scalable_dimensions_span_6_to_18():
    dims = [get_instance(f"suite-scalable-taper-{n}").n_var for n in (4, 8, 16)]
    assert dims == [6, 10, 18]


def test_noisy_targets_are_seeded_and_differ_by_level():
    from flexmech_problems.suite import _builders

    a, b = _builders._noisy_target(0.03), _builders._noisy_target(0.03)
    for k in a.responses:
        np.testing.assert_array_equal(a.responses[k], b.responses[k])
    clean = fm.Target.from_design("slider-crank", fm.problems.SLIDER_CRANK_TARGET, **_builders.SC_PAPER)
    v = clean.responses["slider_velocity"]
    for level in (0.01, 0.03, 0.10):
        noise = _builders._noisy_target(level).responses["slider_velocity"] - v
        assert 0.7 * level < noise.std() / np.ptp(v) < 1.3 * level


def test_every_instance_has_a_best_known_value_with_provenance():
    data = best_known_data()
    assert {"versions", "date", "script"} <= set(data)
    for inst in fm.benchmark_suite():
        entry = inst.provenance()
        assert entry is not None and entry["version"] == inst.version, inst.name
        assert entry["method"]
        bk = inst.best_known
        if inst.n_obj == 1:
            assert np.isfinite(bk)
            assert (bk == 0) == (inst.category == "paper"), inst.name  # only the paper's are reachable
        else:
            front = np.asarray(bk["front"])
            assert front.shape[1] == inst.n_obj and len(front) >= 5 and bk["hypervolume"] > 0
            # non-dominated: no point is weakly better than another everywhere
            for i, p in enumerate(front):
                others = np.delete(front, i, axis=0)
                assert not np.any(np.all(others <= p, axis=1) & np.any(others < p, axis=1))
            assert np.all(front < np.asarray(bk["ref_point"]))


def test_best_known_designs_evaluate_to_their_values():
    for inst in fm.benchmark_suite():
        if inst.n_obj != 1:
            continue
        entry = inst.provenance()
        out = inst.problem.evaluate(np.asarray(entry["x"])[None], return_values_of=["F", "G"],
                                    return_as_dictionary=True)
        assert np.all(out["G"] <= 0), inst.name
        # 1e-10: the tapered rods' batched linear algebra is batch-independent to rounding only
        # (docs/suite.md); the stored value was evaluated inside a population
        assert float(out["F"][0, 0]) == pytest.approx(entry["f"], rel=1e-10, abs=1e-15), inst.name


def _cheap():
    """Instances whose recorded recipe reruns in a few seconds (the paper model's fused kernel)."""
    out = []
    for name in ("suite-noisy-sc-3pct", "suite-mismatch-sc-model"):
        recipe = get_instance(name).provenance()["recipe"]
        if recipe["algorithm"] != "AC":  # AC's archive sort makes its runs slower; any other is cheap
            out.append(name)
    return out or ["suite-noisy-sc-3pct"]


@pytest.mark.parametrize("name", _cheap())
def test_best_known_value_is_reproduced_by_its_recipe(name):
    inst = get_instance(name)
    entry = inst.provenance()
    assert reproduce(inst.problem, entry["recipe"]) == pytest.approx(entry["f"], rel=REPRODUCE_RTOL)


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in list_instances() if not n.startswith(("suite-paper", "suite-mo"))])
def test_every_best_known_value_is_reproduced(name):
    inst = get_instance(name)
    entry = inst.provenance()
    rtol = REPRODUCE_RTOL_SCALABLE if inst.category == "scalable" else REPRODUCE_RTOL
    assert reproduce(inst.problem, entry["recipe"]) == pytest.approx(entry["f"], rel=rtol)


def test_non_degenerate_at_the_paper_budget():
    """At 12,500 evaluations, on at least half of the non-paper single-objective instances, not
    every one of DE, PSO and AC reaches regret <= 1e-6 in every seed (the stored long runs)."""
    names = [i.name for i in fm.benchmark_suite() if i.n_obj == 1 and i.category != "paper"]
    separating = []
    for name in names:
        entry = get_instance(name).provenance()
        f_star, scale = entry["f"], abs(entry["f"]) or 1.0
        runs = [r for r in entry["runs"] if r["algorithm"] in ("DE", "PSO", "AC") and r["n_evals"] >= 12_500]
        assert {r["algorithm"] for r in runs} == {"DE", "PSO", "AC"}, name
        if not all(r["f"] is not None and (r["f"] - f_star) / scale <= 1e-6 for r in runs):
            separating.append(name)
    assert len(separating) >= len(names) / 2, separating


def test_no_stored_campaign_run_beats_a_best_known_value():
    stats = json.loads((ROOT / "studies" / "suite" / "statistics.json").read_text())["suite"]
    assert len(stats["instances"]) >= 14  # studies/suite.toml: every single-objective instance but one
    for name, entry in stats["instances"].items():
        assert entry["f_star"] == pytest.approx(get_instance(name).best_known, rel=1e-12)
        for alg, cell in entry["algorithms"].items():
            assert cell["beats"] == 0, (name, alg, cell["min_regret"])
            assert cell["min_regret"] >= -1e-9, (name, alg)
