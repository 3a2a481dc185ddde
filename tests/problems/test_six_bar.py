"""The six-bar's synthesis problems: the target reproduces itself, its responses agree with the
six-bar's closed-form rigid kinematics, constraints flag what cannot assemble, the registry knows
it everywhere, and a tiny DE run improves on its first generation."""

from __future__ import annotations

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics import four_bar_kinematics, get_mechanism, list_mechanisms
from flexmech_problems.problems import SixBarMultiObjective, SixBarSynthesis, list_problems
from flexmech_problems.runs import InputError, check_box, make_config
from flexmech_problems.synthesis import Target, responses_of

EXAMPLE = np.array([285.0, 100.0, 250.0, 250.0, 220.0, 240.0, 100.0, 400.0])


@pytest.fixture(scope="module")
def combined():
    return fm.get_problem("six-bar-combined")


def _rigid_E(x, t, omega):
    """E by hand (m): the four-bar's closed form for B and C, then the circle intersection with E
    on the left of C -> F (independent of the linkage engine)."""
    l1, l2, l3, l4, l5, l6, x6, y6 = np.asarray(x, dtype=float) * 1e-3
    k = four_bar_kinematics(l1, l2, l3, l4, omega, t)
    C = np.column_stack(k["C"])
    F = np.array([x6, y6])
    d = F - C
    g = np.hypot(d[:, 0], d[:, 1])
    along = (l5**2 - l6**2 + g**2) / (2 * g)          # from C towards F
    across = np.sqrt(l5**2 - along**2)                 # to the left of C -> F
    u = d / g[:, None]
    left = np.column_stack([-u[:, 1], u[:, 0]])
    return C + along[:, None] * u + across[:, None] * left


def test_the_target_design_has_error_zero_and_nontrivial_responses(combined):
    p = combined
    assert np.array_equal(p.target.design, EXAMPLE) and p.n_var == 8 and p.n_obj == 1
    res = p.evaluate(EXAMPLE[None, :], return_values_of=["F", "G", "E"], return_as_dictionary=True)
    assert res["F"][0, 0] == 0.0 and np.all(res["E"] == 0.0) and np.all(res["G"] <= 0)
    assert set(p.weights) == {"joint_e_path", "coupler_deflection", "follower_deflection", "link5_deflection",
                              "link6_deflection"} and set(p.weights.values()) == {1.0}
    tg = p.target.responses
    # the path of E is the rigid six-bar's to well within the links' deflections (< 1 mm here)
    E = _rigid_E(EXAMPLE, p.target.t, 26.18)
    span = np.ptp(E, axis=0).max()
    assert span > 0.1  # m: E sweeps more than 10 cm
    assert np.abs(tg["joint_E"] - E).max() < 5e-3 * span
    for link in ("coupler", "follower", "link5", "link6"):
        peak = np.abs(tg[f"{link}_midpoint_deflection"]).max()
        assert 1e-5 < peak < 5e-3, link  # m: elastic, yet small against the 0.2-0.3 m links
    # the designs around it are worse, and evaluated in one vectorised call
    X = EXAMPLE * np.array([[1.0] * 8, [1.03] * 8, [1.0, 1.0, 1.0, 1.0, 1.05, 1.0, 1.0, 1.0]])
    F = p.evaluate(X, return_values_of=["F"])[:, 0]
    assert F[0] == 0.0 and np.all(F[1:] > 1e-3)


def test_the_rigid_limit_is_the_closed_form_and_the_spec_rigid_reference_agrees():
    spec = get_mechanism("six-bar")
    t = fm.default_time_grid()
    with pytest.warns(fm.mechanics.ImplausibleInputWarning, match="E = 7.1e"):  # deliberately: the rigid limit
        r = spec.simulate(EXAMPLE, fm.ModelOptions.preset("paper"), E=71e9 * 1e6)
    E = _rigid_E(EXAMPLE, t, 26.18)
    assert np.abs(r["joint_E"] - E).max() < 1e-6 * np.ptp(E, axis=0).max()
    ref = spec.rigid(EXAMPLE, t, 26.18)
    np.testing.assert_allclose(ref["joint_E"], E, rtol=0, atol=1e-12)
    B = np.column_stack(four_bar_kinematics(*(EXAMPLE[:4] * 1e-3), 26.18, t)["B"])
    np.testing.assert_allclose(ref["crank_midpoint"], B / 2, rtol=0, atol=1e-12)


@pytest.mark.parametrize("x, column", [
    ([285, 100, 250, 250, 100, 100, 100, 400], "dyad E: link5 + link6 reach |C - F|"),
    ([285, 100, 250, 250, 100, 400, 100, 400], "dyad E: |link5 - link6| below |C - F|"),
    ([285, 100, 120, 250, 220, 240, 100, 400], "dyad C: coupler + follower reach |B - D|"),
])
def test_constraints_are_violated_where_the_six_bar_cannot_assemble(combined, x, column):
    p = combined
    res = p.evaluate(np.array([x], dtype=float), return_values_of=["F", "G"], return_as_dictionary=True)
    g = res["G"][0]
    assert g[p.constraint_names.index(column)] > 0
    ok, reason = get_mechanism("six-bar").assembles(np.array([x], dtype=float))
    assert not ok[0] and reason[0]


def test_margins_agree_with_the_assembly_check_and_the_box_mostly_assembles():
    spec = get_mechanism("six-bar")
    lo = np.array([b[0] for b in spec.bounds.values()])
    hi = np.array([b[1] for b in spec.bounds.values()])
    X = lo + (hi - lo) * np.random.default_rng(0).random((500, 8))
    ok, _ = spec.assembles(X)
    g = spec.margins(X)
    assert np.array_equal(g.max(axis=1) <= 0, ok)
    # the documented fraction (mechanics/_six_bar_spec.py, docs/linkages.md): 84 % of 2000 draws;
    # 500 here, so within 2.5 binomial standard deviations (0.016)
    assert ok.mean() == pytest.approx(0.84, abs=0.04)


def test_registry_round_trips():
    assert "six-bar" in list_mechanisms() and get_mechanism("6-bar").name == "six-bar"
    spec = get_mechanism("six-bar")
    assert spec.variable_names == ("l1", "l2", "l3", "l4", "l5", "l6", "x6", "y6") and spec.units == ("mm",) * 8
    assert spec.reference_design().tolist() == EXAMPLE.tolist() and spec.default_design_name == "example"
    assert tuple(responses_of("six-bar")) == spec.term_names
    tg = Target.from_design("six-bar", EXAMPLE)
    assert set(tg.available) == set(spec.term_names)
    paper, every = list_problems(), list_problems(everything=True)
    assert not any(n.startswith("six-bar") for n in paper) and set(paper) < set(every)
    assert {"six-bar-combined", "six-bar-multi", "six-bar-joint-e-path", "six-bar-link6-deflection"} <= set(every)
    assert isinstance(fm.get_problem("six-bar-joint-e-path"), SixBarSynthesis)
    cfg = make_config("synthesize", {"mechanism": "sixbar", "synthesis": "joint-e-path"})
    assert cfg["mechanism"] == "six-bar" and cfg["synthesis"] == "joint_e_path"
    with pytest.raises(InputError, match="none of 512 designs drawn in the box assembles the six-bar"):
        check_box("six-bar", {"l5": (20, 30), "l6": (20, 30)})


def test_multi_objective_and_identifiability():
    p = fm.get_problem("six-bar-multi")
    assert isinstance(p, SixBarMultiObjective) and p.n_obj == 5
    F = p.evaluate(EXAMPLE[None, :], return_values_of=["F"])
    assert np.all(F == 0.0)
    ident = p.identifiability(EXAMPLE)
    assert ident.rank == 8  # eight lengths and coordinates, each fixed by the paths
    assert "undetermined" not in p.describe(EXAMPLE)
    with pytest.raises(ValueError, match="objectives must be at least 2"):
        SixBarMultiObjective(["joint_e_path"])


def test_a_tiny_de_run_improves_on_its_first_generation(combined):
    res, best = fm.algorithms.minimize_tracked(combined, fm.get_algorithm("DE", pop_size=12), ("n_gen", 6), seed=3)
    feasible = [f for f in best.best_f if f is not None]
    assert feasible and feasible[-1] < feasible[0]
    again, best2 = fm.algorithms.minimize_tracked(fm.get_problem("six-bar-combined"),
                                                  fm.get_algorithm("DE", pop_size=12), ("n_gen", 6), seed=3)
    assert best2.best_f == best.best_f  # one seed, one run


def test_the_full_model_adds_the_buckling_constraint():
    p = fm.get_problem("six-bar-combined", options=fm.ModelOptions.preset("full"))
    assert p.constraint_names[-2:] == ("link buckling", "model validity")
    assert p.model_options["geometric_stiffness"] is True
    G = p.evaluate(EXAMPLE[None, :], return_values_of=["G"])[0]
    r = p.responses(EXAMPLE)
    worst = max(float(r[f"{k}_buckling_ratio"]) for k in ("coupler", "follower", "link5", "link6"))
    assert G[-2] == pytest.approx(worst - 1.0) and G[-2] < 0
