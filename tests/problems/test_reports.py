"""The problems' reports and the identifiability helpers' edges: what the text and the JSON
summaries say, against values computed here (masses by hand, Jacobian columns by finite
differences with another step), and the bounds of their arguments."""

import re

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.problems._identifiability import direction_text, response_jacobian, undetermined_summary

X = [50.0, 350.0, 2660.0, 71e9, 1.5, 24.0]
FB = [285.0, 100.0, 250.0, 250.0]


@pytest.fixture(scope="module")
def paper():
    return fm.get_problem("slider-crank-combined")


def _number(line):
    return float(re.findall(r"[-+]?\d[\d.]*(?:e[-+]?\d+)?", line)[-1])


def test_design_report_lines_against_hand_values():
    p = fm.SliderCrankDesign("error", yield_safety=80.0)  # 80 x the peak stress exceeds S355's yield
    a = 24 * 2660 / 7850
    x = {"l2": 50.0, "l3": 350.0, "material": "S355", "h": 1.5, "a": a}
    lines = p.describe(x).split("\n")
    m = fm.get_material("S355")
    assert lines[0] == f"material S355 ({m.label})"
    assert lines[1] == f"l2 50 mm, l3 350 mm, rod h 1.5 mm x a {a:.6g} mm"
    assert lines[2].startswith("rod mass ") and lines[2].endswith(" kg")
    assert _number(lines[2]) == pytest.approx(7850 * 1.5e-3 * a * 1e-3 * 0.35, rel=1e-5)
    r = p.responses([x])
    assert re.fullmatch(r"peak stress \S+ MPa \(yield 355 MPa\)", lines[3])
    assert float(lines[3].split()[2]) == pytest.approx(r["rod_max_stress"][0] / 1e6, rel=1e-3)
    assert lines[4] == (f"stress amplitude {r['rod_stress_amplitude'][0] / 1e6:.4g} MPa "
                        f"(fatigue {m.fatigue_strength / 1e6:.4g} MPa)")
    assert _number(lines[5]) == pytest.approx(r["rod_buckling_safety"][0], rel=1e-3)
    assert lines[5].startswith("buckling safety factor ")
    assert lines[6].startswith("first bending frequency / crank frequency ")
    assert _number(lines[6]) == pytest.approx(r["rod_frequency_ratio"][0], rel=1e-3)
    res = p.evaluate([x], return_values_of=["F", "G", "E"], return_as_dictionary=True)
    rest = lines[7:]
    assert len(rest) == len(p.error_names) + len(p.objective_names) + len(p.constraint_names)
    errors, objectives, constraints = (rest[: len(p.error_names)],
                                       rest[len(p.error_names): len(p.error_names) + 1], rest[-5:])
    for j, (line, name) in enumerate(zip(errors, p.error_names)):
        assert line.startswith(f"error {name} ") and _number(line) == pytest.approx(res["E"][0, j], rel=1e-5)
    assert objectives[0].startswith("objective error ")
    assert _number(objectives[0]) == pytest.approx(res["F"][0, 0], rel=1e-5)
    # the values start in one column: errors and objectives at 30, constraints at 39
    for line in errors + objectives:
        assert line[29] != " " and line[28] == " ", line
    for line, name, g in zip(constraints, p.constraint_names, res["G"][0]):
        assert line.startswith(f"constraint {name} ") and line[38] != " " and line[37] == " ", line
        assert line.endswith("(violated)" if g > 0 else "(ok)")
    assert constraints[1].endswith("(violated)") and constraints[0].endswith("(ok)")


def test_direction_text_signs_rounding_and_small_components():
    assert direction_text(("rho", "E"), [np.sqrt(0.5), np.sqrt(0.5)]) == "+0.71 ln rho +0.71 ln E"
    # the largest component is made positive; components of 0.05 or less are left out
    assert direction_text(("rho", "E", "a"), [0.6, -0.8, 0.05]) == "-0.60 ln rho +0.80 ln E"
    assert direction_text(("rho", "E", "a"), [-0.6, 0.8, -0.051]) == "-0.60 ln rho +0.80 ln E -0.05 ln a"
    assert direction_text(("rho", "E"), [1.0, 0.2], tol=0.3) == "+1.00 ln rho"


def test_identifiability_report_text(paper):
    text = str(paper.identifiability(X)).split("\n")
    assert text[0] == "rank 3 of 6 (rtol 1e-06); the target determines: l2, l3, E*h^2/rho"
    assert text[1].startswith("relative singular values: 1, 0.298, 0.0236, ")
    assert len(text) == 2 + 3 and all(t.startswith("undetermined direction: ") for t in text[2:])
    assert text[2] == "undetermined direction: +0.58 ln rho -0.58 ln E +0.58 ln h"


def test_undetermined_summary(paper):
    s = undetermined_summary(paper)  # the target's design: Table I
    assert s["groups"] == ["l2", "l3", "E*h^2/rho"]
    assert set(s["ranges"]) == {"rho", "E", "h", "a"}
    assert s["ranges"]["a"] == pytest.approx([20.0, 30.0])
    assert s["ranges"]["rho"] == pytest.approx([2000.0, 3000.0])
    assert undetermined_summary(paper, X) == s
    assert undetermined_summary(fm.get_problem("four-bar-combined")) == {"groups": ["l1", "l2", "l3", "l4"],
                                                                         "ranges": {}}
    # a design outside the box leaves nothing to report
    assert undetermined_summary(paper, [50, 350, 2660, 71e9, 1.5, 60]) == {"groups": s["groups"], "ranges": {}}


def test_equivalent_designs_edges(paper):
    assert paper.equivalent_designs(X, n=1, seed=0).shape == (1, 6)
    np.testing.assert_array_equal(fm.get_problem("four-bar-combined").equivalent_designs(FB), [FB])
    on_bound = [50, 350, 2660, 71e9, 1.5, 20.0]  # a = 20 mm: the box's lower bound
    assert paper.equivalent_designs(on_bound, n=3, seed=0).shape == (3, 6)
    for outside in ([50, 350, 2660, 71e9, 1.5, 19.0], [50, 350, 2660, 71e9, 1.5, 31.0]):
        with pytest.raises(ValueError, match=r"lies outside the problem's bounds"):
            paper.equivalent_designs(outside)


def test_response_jacobian_against_central_differences(paper):
    jac = response_jacobian(paper, X)
    step = 1e-4
    for j in (0, 3):
        up, down = np.array(X), np.array(X)
        up[j] *= np.exp(step)
        down[j] *= np.exp(-step)
        rows = []
        for d in (up, down):
            r = paper.responses(d[None])
            t = paper._target_on_grid
            rows.append(np.concatenate([np.ravel(r[paper.catalog[k].key][0] / np.ptp(t[paper.catalog[k].key], axis=0))
                                        for k in paper.terms]))
        fd = (rows[0] - rows[1]) / (2 * step)
        np.testing.assert_allclose(jac[:, j], fd, rtol=0, atol=1e-5 * np.abs(fd).max())


def test_response_jacobian_next_to_an_invalid_design_names_its_reason(paper):
    x = [50.0, 50.01, 2660.0, 71e9, 1.5, 24.0]  # the stencil's l2 > l3
    with pytest.raises(ValueError, match=r"too close to a design the model cannot simulate: rod not longer than crank"):
        response_jacobian(paper, x)


@pytest.mark.parametrize("rtol", [0.0, 1.0, 1.5])
def test_identifiability_rtol_lies_in_the_open_unit_interval(paper, rtol):
    with pytest.raises(ValueError, match="rtol must lie in"):
        paper.identifiability(X, rtol=rtol)


def test_identifiability_uses_its_step(paper):
    from flexmech_problems.problems._identifiability import identifiability

    # the fourth singular value is the step**4 truncation (module comment of FD_STEP)
    coarse, fine = identifiability(paper, X, step=1e-3), identifiability(paper, X)
    assert coarse.singular_values[3] > 1e-9 > fine.singular_values[3]


def test_equivalent_designs_default_count(paper):
    assert paper.equivalent_designs(X, seed=3).shape == (20, 6)  # n defaults to 20


def test_a_nearly_null_direction_beyond_the_scaling_laws_is_reported():
    # the full model's fifth singular value is 1.2e-5 (module comment of FD_STEP): with
    # rtol = 1e-4 it counts as null, one more than the exact groups explain
    full = fm.SliderCrankSynthesis()
    strict, loose = full.identifiability(X), full.identifiability(X, rtol=1e-4)
    assert strict.rank == 5 and loose.rank == 4
    assert loose.null_directions.shape == (2, 6) and loose.exact_null_directions.shape == (1, 6)
    assert len(loose.groups) == len(strict.groups) + 1
    extra = loose.groups[-1]
    assert extra.startswith("numerical: ") and extra.endswith(" nearly undetermined")
    # the extra direction is orthogonal to the exact invariance
    d = extra[len("numerical: "): -len(" nearly undetermined")]
    assert re.fullmatch(r"([+-]\d\.\d\d ln \w+ ?)+", d)
    assert not any(g.startswith("numerical") for g in strict.groups)


def test_four_bar_design_constructor_arguments():
    p = fm.FourBarDesign()
    assert p.kind == "error" and p.objective_names == ("error",)
    assert p.materials == tuple(fm.list_materials())
    two = fm.FourBarDesign(materials=["S355", "Ti-6Al-4V"], yield_safety=3.0, frequency_ratio=4.0)
    assert two.materials == ("S355", "Ti-6Al-4V")
    assert two.vars["coupler_material"].options == ["S355", "Ti-6Al-4V"]
    assert two.limits["yield_safety"] == 3.0 and two.limits["frequency_ratio"] == 4.0
    assert fm.FourBarDesign("error-mass").objective_names == ("error", "link mass (kg)")
    with pytest.raises(ValueError, match=r"^kind must be 'error' or 'error-mass'; got 'lightest'$"):
        fm.FourBarDesign("lightest")
    with pytest.raises(ValueError, match=r"^materials must name at least one catalogue material$"):
        fm.FourBarDesign(materials=[])


def test_flexmech_fused_0_switches_the_fused_kernel_off(paper, monkeypatch):
    calls = []
    monkeypatch.setattr(paper, "_fused", lambda X: calls.append(len(X)) or None)
    paper.evaluate(np.array([X]))
    assert calls == [1]  # the kernel is asked by default
    monkeypatch.setenv("FLEXMECH_FUSED", "0")
    e = paper.evaluate(np.array([X]), return_values_of=["E"])
    assert calls == [1] and np.all(np.isfinite(e))  # not asked: the numpy path answered


def test_four_bar_design_passes_limits_bounds_model_and_target_on():
    tgt = fm.get_problem("four-bar-combined").target
    p = fm.FourBarDesign(materials=["S355"], fatigue_safety=4.0, buckling_safety=5.0, bounds={"l1": (200.0, 300.0)},
                         target=tgt, zeta=0.03)
    assert p.limits["fatigue_safety"] == 4.0 and p.limits["buckling_safety"] == 5.0
    assert p.box["l1"] == (200.0, 300.0) and p.vars["l1"].bounds == (200.0, 300.0)
    assert p.target is tgt
    assert p.model_options["zeta"] == 0.03
    for k, v in {"n_elements": 8, "geometric_stiffness": True, "rotating_frame": True}.items():
        assert p.model_options[k] == v, k
    # one material: its properties are those of the catalogue
    res = p.evaluate([{"l1": 285.0, "l2": 100.0, "l3": 250.0, "l4": 250.0, "coupler_material": "S355",
                       "coupler_h": 1.5, "coupler_a": 24.0, "follower_material": "S355", "follower_h": 1.5,
                       "follower_a": 24.0}], return_values_of=["F"])
    assert np.all(np.isfinite(res))
    for k in ("rho", "E", "h", "a", "link_properties"):
        with pytest.raises(ValueError, match=rf"^'{k}' is a design variable of this problem, not a model option$"):
            fm.FourBarDesign(**{k: 1.0})


def test_design_report_of_the_continuous_encoding_is_the_same():
    p = fm.SliderCrankDesign("error")
    a = 24 * 2660 / 7850
    by_name = p.describe({"l2": 50.0, "l3": 350.0, "material": "S355", "h": 1.5, "a": a})
    by_index = p.describe([50.0, 350.0, p.materials.index("S355") + 0.5, 1.5, a])
    assert by_index == by_name
