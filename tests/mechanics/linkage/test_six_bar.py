"""The six-bar: its rigid limit against closed-form kinematics, convergence, assembly, batches."""

import numpy as np
import pytest

from flexmech_problems.mechanics import ImplausibleInputWarning
from flexmech_problems.mechanics.linkage import SIX_BAR, linkage_spec, simulate_six_bar
from flexmech_problems.mechanics.linkage.six_bar import EXAMPLE

OMEGA = 26.18


def rot90(v):
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def closed_form(design, t):
    """Rigid six-bar positions by circle intersections (written apart from the engine): B, C, E
    and the four flexible links' midpoints, (n_t, 2) each in m."""
    l1, l2, l3, l4, l5, l6, x6, y6 = (v * 1e-3 for v in design)
    th = OMEGA * t
    B = l2 * np.stack([np.cos(th), np.sin(th)], axis=-1)
    D, F = np.array([l1, 0.0]), np.array([x6, y6])

    def apex(P, Q, a, b):  # the point at distance a from P and b from Q, left of P -> Q
        d = np.linalg.norm(Q - P, axis=-1)[..., None]
        u = (Q - P) / d
        xa = (d**2 + a**2 - b**2) / (2 * d)
        return P + xa * u + np.sqrt(a**2 - xa**2) * rot90(u)

    C = apex(B, D, l3, l4)
    E = apex(C, F, l5, l6)
    return dict(joint_C=C, joint_E=E, coupler_midpoint=(B + C) / 2, follower_midpoint=(D + C) / 2,
                link5_midpoint=(C + E) / 2, link6_midpoint=(F + E) / 2, crank_midpoint=B / 2)


DESIGNS = np.array([EXAMPLE, [260, 80, 280, 220, 250, 200, 350, 300], [260, 80, 280, 220, 230, 260, -50, 250]])


def test_rigid_limit_equals_closed_form_kinematics():
    with pytest.warns(ImplausibleInputWarning, match="E = 7.1e"):  # E x 1e6: on purpose
        r = simulate_six_bar(DESIGNS, E=71e15, zeta=0.02)
    assert r.valid.all()
    for i, d in enumerate(DESIGNS):
        ref = closed_form(d, r["t"])
        for k, v in ref.items():
            err = np.abs(r[k][i] - v).max() / np.ptp(v, axis=0).max()
            assert err < 1e-6, (i, k, err)
        for k in ("coupler", "follower", "link5", "link6"):
            # deflections scale with 1/E: a millionth of the flexible design's (~1 mm)
            assert np.abs(r[f"{k}_midpoint_deflection"][i]).max() < 1e-8


def test_example_design_and_shapes():
    r = simulate_six_bar(EXAMPLE)
    assert r.valid, r.reason
    for k in ("link5_midpoint", "link6_midpoint", "joint_E", "joint_C", "coupler_midpoint"):
        assert r[k].shape == (121, 2)
    for k in ("link5_midpoint_deflection", "link6_midpoint_deflection"):
        assert r[k].shape == (121,)
        assert 1e-5 < np.abs(r[k]).max() < 1e-2  # a flexible aluminium link: a fraction of a mm
    assert r["link5_bending_frequencies"][0] > 0
    # E on the left of C -> F at every instant
    c, e = r["joint_C"], r["joint_E"]
    f = np.array(EXAMPLE[6:8]) * 1e-3
    cross = (f[0] - c[:, 0]) * (e[:, 1] - c[:, 1]) - (f[1] - c[:, 1]) * (e[:, 0] - c[:, 0])
    assert np.all(cross > 0)


def test_convergence_in_elements():
    # the midpoint deflections converge as the mesh is refined: successive differences shrink,
    # and 8 elements are within 1 % (Eq. 24) of 16
    opts = dict(zeta=0.0, initial_state="undeformed")
    runs = {n: simulate_six_bar(EXAMPLE, n_elements=n, **opts) for n in (2, 4, 8, 16)}
    for k in ("coupler", "follower", "link5", "link6"):
        key = f"{k}_midpoint_deflection"
        ref = runs[16][key]
        diffs = [np.sqrt(np.mean((runs[n][key] - ref) ** 2)) / np.ptp(ref) for n in (2, 4, 8)]
        assert diffs[0] > diffs[1] > diffs[2], (k, diffs)
        assert diffs[2] < 1e-2, (k, diffs)
        f = [runs[n][f"{k}_bending_frequencies"][0] for n in (2, 4, 8, 16)]
        assert f[0] > f[1] > f[2] > f[3]  # conforming elements converge from above


@pytest.mark.parametrize("design, words", [
    ([100, 120, 250, 250, 220, 240, 100, 400], "crank is not shorter"),
    ([285, 100, 300, 100, 220, 240, 100, 400], "cannot fold"),
    ([285, 100, 150, 150, 220, 240, 100, 400], "cannot reach"),
    ([285, 100, 250, 250, 100, 100, 100, 400], "|C - F| reaches link5 + link6"),
    ([285, 100, 250, 250, 400, 200, 100, 400], "|C - F| falls to |link5 - link6|"),
])
def test_assembly_checks_with_reasons(design, words):
    r = simulate_six_bar(np.array([EXAMPLE, design]))
    assert r.valid[0] and not r.valid[1]
    assert words in r.reason[1], r.reason[1]
    assert np.isnan(r["joint_E"][1]).all()
    ok, why = linkage_spec(SIX_BAR).assembles(design)
    assert not ok and words in why


def test_population_evaluates_like_its_rows():
    pop = simulate_six_bar(DESIGNS)
    for i, d in enumerate(DESIGNS):
        one = simulate_six_bar(d)
        np.testing.assert_array_equal(pop["joint_E"][i], one["joint_E"])
        np.testing.assert_array_equal(pop["link6_midpoint_deflection"][i], one["link6_midpoint_deflection"])


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match=r"shape \(N, 8\).*l1, l2, l3, l4, l5, l6, x6, y6"):
        simulate_six_bar([285, 100, 250, 250])
    with pytest.raises(ValueError, match=r"l5 \(mm\) must be finite and > 0; got -220.0"):
        simulate_six_bar([285, 100, 250, 250, -220, 240, 100, 400])
    with pytest.raises(ValueError, match=r"x6 \(mm\) must be finite; got nan"):
        simulate_six_bar([285, 100, 250, 250, 220, 240, np.nan, 400])
    with pytest.raises(ValueError, match=r"link_properties must have shape \(1, 4, 4\)"):
        simulate_six_bar(EXAMPLE, link_properties=np.ones((2, 4)))
    # a negative pivot coordinate is a design, not an error
    assert simulate_six_bar([260, 80, 280, 220, 230, 260, -50, 250]).valid
