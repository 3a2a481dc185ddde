"""The coupled closed-loop model of the linkage engine (``simulate_linkage(..., coupling="coupled")``).

One coupled model: the four-bar declared as a linkage reproduces ``simulate_four_bar(coupling=
"coupled")`` (the same loop algebra and fixed-point iteration; measured bit for bit). The six-bar
against Exudyn (tests/data/exudyn_SB*.npz: 32 ANCF elements per link, undeformed start, no
damping; 8 elements, 1 ms step as the four-bar's section 5 of docs/validation.md), its rigid
limit, batches and input errors. docs/validation.md section 6 has every figure
(docs/scripts/coupled_six_bar_validation.py prints them).
"""

from pathlib import Path

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics.linkage import (
    FOUR_BAR_LINKAGE,
    SLIDER_CRANK_LINKAGE,
    as_four_bar_responses,
    simulate_linkage,
    simulate_six_bar,
)

from ...conftest import nrmse
from .test_six_bar import DESIGNS, closed_form

DATA = Path(__file__).resolve().parents[2] / "data"
UNDEFORMED = dict(zeta=0.0, initial_state="undeformed", n_elements=8, max_step=1e-3)
LINKS = ("coupler", "follower", "link5", "link6")
PATHS = ("coupler_midpoint", "follower_midpoint", "link5_midpoint", "link6_midpoint", "joint_C", "joint_E")
# the four-bar references FB1-FB4 plus one that does not assemble (its row is NaN in both)
FOUR_BARS = np.array([[285, 100, 250, 250], [260, 80, 280, 220], [280, 140, 260, 230], [320, 90, 330, 260],
                      [100, 120, 250, 250]], dtype=float)


def _path_error(r, ref):
    return max(nrmse(r[:, 0], ref[:, 0]), nrmse(r[:, 1], ref[:, 1]))


@pytest.mark.parametrize("options", [{}, UNDEFORMED, dict(geometric_stiffness=False, rotating_frame=False)],
                         ids=["default", "undeformed-8", "paper-physics"])
def test_the_four_bar_as_a_linkage_is_the_coupled_four_bar(options):
    ref = fm.simulate_four_bar(FOUR_BARS, coupling="coupled", **options)
    got = as_four_bar_responses(simulate_linkage(FOUR_BAR_LINKAGE, FOUR_BARS, coupling="coupled", **options))
    assert set(ref) == set(got)
    np.testing.assert_array_equal(ref.valid, got.valid)
    np.testing.assert_array_equal(ref["coupling_passes"], got["coupling_passes"])
    for k in ref:
        a, b = np.asarray(ref[k]), np.asarray(got[k])
        if a.dtype.kind != "f":
            continue
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg=k)
        scale = np.nanmax(np.abs(a)) if np.isfinite(a).any() else 1.0
        # the same arithmetic in another arrangement: measured bit for bit
        assert np.nanmax(np.abs(a - b), initial=0.0) <= 1e-12 * max(scale, 1e-300), k


@pytest.fixture(scope="module", params=["SB1", "SB2"])
def case(request):
    d = np.load(DATA / f"exudyn_{request.param}.npz")
    return request.param, d, simulate_six_bar(d["design"], coupling="coupled", **UNDEFORMED)


# the Eq. (24) error of each link's midpoint deflection, 8 elements, 1 ms (docs/validation.md
# section 6; the issue's target 0.5 %): measured SB1 0.053-0.13 %, SB2 0.14-0.33 % (SB2's link6,
# driven near resonance, 0.29 %: 1.60 % before the joints' compliance was in the model)
DEFLECTION_BOUND = {"SB1": 1.5e-3, "SB2": 4e-3}


def test_coupled_six_bar_against_exudyn(case):
    did, d, r = case
    assert r.valid
    for link in LINKS:
        k = f"{link}_midpoint_deflection"
        assert nrmse(r[k], d[k]) < DEFLECTION_BOUND[did], (did, k, nrmse(r[k], d[k]))
    for k in PATHS:  # the 0.1 %: measured <= 0.0058 %
        assert _path_error(r[k], d[k]) < 1e-4, (did, k)


def test_the_coupled_six_bar_settles_at_a_small_step_and_stays_within_target():
    # SB2 at 0.125 ms, undamped from an undeformed start: the joints' compliance resolved on a
    # fine grid (unsmoothed, the fixed point stops settling there; docs/validation.md section 6)
    d = np.load(DATA / "exudyn_SB2.npz")
    r = simulate_six_bar(d["design"], coupling="coupled", **dict(UNDEFORMED, max_step=1.25e-4))
    assert r.valid and r["coupling_passes"] <= 10, r["coupling_passes"]  # measured 8
    for link in LINKS:  # measured 0.14-0.26 %
        k = f"{link}_midpoint_deflection"
        assert nrmse(r[k], d[k]) < 3.5e-3, (k, nrmse(r[k], d[k]))


def test_coupling_brings_every_six_bar_deflection_closer_than_the_substructured_model(case):
    did, d, r = case
    sub = simulate_six_bar(d["design"], **UNDEFORMED)
    for link in LINKS:
        k = f"{link}_midpoint_deflection"
        assert nrmse(r[k], d[k]) < nrmse(sub[k], d[k]), (did, k)


def test_coupled_six_bar_rigid_limit_equals_closed_form_kinematics():
    with pytest.warns(fm.ImplausibleInputWarning):  # E x 1e6: on purpose
        r = simulate_six_bar(DESIGNS, E=71e15, coupling="coupled")
    assert r.valid.all()
    for i, design in enumerate(DESIGNS):
        for k, v in closed_form(design, r["t"]).items():
            assert np.abs(r[k][i] - v).max() / np.ptp(v, axis=0).max() < 1e-6, (i, k)


def test_coupled_six_bar_batch_equals_row_by_row():
    batch = simulate_six_bar(DESIGNS, coupling="coupled")
    for i, design in enumerate(DESIGNS):
        one = simulate_six_bar(design, coupling="coupled")
        assert one["coupling_passes"] == batch["coupling_passes"][i]
        for k in PATHS + tuple(f"{nm}_midpoint_deflection" for nm in LINKS) + ("crank_torque",):
            np.testing.assert_array_equal(batch[k][i], one[k])


def test_coupled_options_are_checked_with_their_names():
    with pytest.raises(ValueError, match="coupling must be one of 'substructured', 'coupled'; got 'loop'"):
        simulate_six_bar(DESIGNS[0], coupling="loop")
    with pytest.raises(ValueError, match="joint_shortening = False is an option of coupling = 'substructured'"):
        simulate_six_bar(DESIGNS[0], coupling="coupled", joint_shortening=False)
    with pytest.raises(ValueError, match="RRP dyad 'slider'"):
        simulate_linkage(SLIDER_CRANK_LINKAGE, [50, 350, 2660, 71e9, 1.5, 24], coupling="coupled")


def test_coupled_joint_shortening_true_is_the_coupled_model():
    one = simulate_six_bar(DESIGNS[0], coupling="coupled", joint_shortening=True)
    two = simulate_six_bar(DESIGNS[0], coupling="coupled")
    for k in PATHS:
        np.testing.assert_array_equal(one[k], two[k])


def test_the_six_bar_problem_takes_the_coupled_model():
    problem = fm.get_problem("six-bar-combined", coupling="coupled")
    x = np.array([DESIGNS[0], DESIGNS[0] * 1.01])
    out = problem.evaluate(x, return_values_of=["F"])
    ref = fm.get_problem("six-bar-combined")
    assert out.shape == (2, 1) and np.all(np.isfinite(out))
    assert not np.allclose(out, ref.evaluate(x, return_values_of=["F"]), rtol=1e-9, atol=0)


def test_substructured_default_unchanged():
    default = simulate_six_bar(DESIGNS[:1])
    explicit = simulate_six_bar(DESIGNS[:1], coupling="substructured", joint_shortening=True)
    assert "coupling_passes" not in default
    for k in PATHS:
        np.testing.assert_array_equal(default[k], explicit[k])


def _sb_designs():
    return np.array([np.load(DATA / f"exudyn_{did}.npz")["design"] for did in ("SB1", "SB2")])


def _largest(r, ref, keys):
    return max(nrmse(r[k][i], ref[k][i]) for k in keys for i in range(ref.valid.size))


DEFL = tuple(f"{nm}_midpoint_deflection" for nm in LINKS)


def test_two_elements_in_the_default_regime_within_1_percent_of_the_converged_coupled_six_bar():
    x = _sb_designs()
    fine = simulate_six_bar(x, coupling="coupled", n_elements=16)  # within 4.1e-7 of 32 (docs)
    two = simulate_six_bar(x, coupling="coupled")  # defaults: 2 elements, quasi-static, zeta 0.02
    assert _largest(two, fine, DEFL) < 2.5e-3  # measured 0.165 % (SB1's link5); the issue's 1 %
    for k in PATHS:
        for i in range(x.shape[0]):
            assert _path_error(two[k][i], fine[k][i]) < 1e-3, k


def test_coupled_six_bar_mesh_convergence_is_fourth_order():
    x = _sb_designs()
    ref = simulate_six_bar(x, coupling="coupled", n_elements=16)
    err = [_largest(simulate_six_bar(x, coupling="coupled", n_elements=n), ref, DEFL) for n in (2, 4, 8)]
    # cubic Hermite elements: n^-4 (16x per halving, 10x or more with the reference's own error)
    assert err[0] / err[1] > 10 and err[1] / err[2] > 10, err


def test_coupled_six_bar_time_step_convergence_in_the_default_regime():
    x = _sb_designs()
    ref = simulate_six_bar(x, coupling="coupled", n_elements=4, max_step=2.5e-4)
    err = [_largest(simulate_six_bar(x, coupling="coupled", n_elements=4, max_step=ms), ref, DEFL)
           for ms in (4e-3, 2e-3, 1e-3)]
    assert err[0] < 1e-3, err  # the default step: measured 7.8e-4 at 8 elements (docs)
    assert err[0] > err[1] > err[2] and err[0] / err[2] > 10, err


def test_undamped_elastic_energy_balance_of_the_coupled_six_bar_closes():
    # as the four-bar's (tests/mechanics/test_coupled.py): with no damping, the power that the
    # rigid-body motion and the joints' elastic motion feed into the links' elastic coordinates,
    # through the modal loads g and the time-varying stiffness K(t) = diag(omega^2) + C(t),
    #   d/dt [ |q'|^2 / 2 + q^T K(t) q / 2 ] = q' . g + q^T K'(t) q / 2,
    # integrated over the run equals the change of the elastic kinetic + strain energy of all
    # four links. Over the whole run the imbalance falls as h^2: 4.1e-5 (SB1) and 4.4e-5 (SB2)
    # at 0.25 ms, 2.6e-6 and 2.2e-6 at 62.5 us, 1.6e-7 and 1.3e-7 at 16 us, the step of this test
    # (docs/validation.md section 6). (When the grid's end nodes repeated their neighbours' axial
    # forces and chord shortening, the coupling's rate there was one-sided and the whole run's
    # imbalance fell only as h, 1.1e-6 and 2.9e-5 at 16 us; they are extrapolated now,
    # _link.extrapolated_to_all_nodes)
    from flexmech_problems.mechanics._checks import check_time_grid
    from flexmech_problems.mechanics._grid import internal_grid
    from flexmech_problems.mechanics.linkage import SIX_BAR
    from flexmech_problems.mechanics.linkage._coupled_model import simulate_chunk_coupled
    from flexmech_problems.mechanics.linkage._kinematics import resolve
    from flexmech_problems.mechanics.responses import default_time_grid

    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, 1.5625e-5)
    for i, x in enumerate(_sb_designs()):  # one at a time: the diagnostics are the last pass's
        geo = resolve(SIX_BAR, x[None], {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
        diag = {}
        simulate_chunk_coupled(SIX_BAR, geo, grid, 26.18, 0.0, 2, "elastic", "quasi-static", True, True, diag)
        imbalance, kinetic_range = elastic_energy_imbalance(diag, grid.h)
        assert abs(imbalance) < 1e-6 * kinetic_range, (i, imbalance, kinetic_range)


def elastic_energy_imbalance(diag, h, skip=0, design=0):
    """(work - change of elastic energy, range of the elastic kinetic energy) of one design of a
    coupled run's diagnostics (of a single design, or of designs that took the same passes: the
    load and coupling are the last propagation's), by Simpson's rule over the run less ``skip``
    steps at each end."""
    i = design
    q, qd, om, cp = diag["q"][:, :, i], diag["qd"][:, :, i], diag["omega"][:, i], diag["coupling"]
    load = diag["load"][1:-1, :, i]
    n_out, m = q.shape
    mb = cp.g.shape[1]

    def coupling_matrix(p):  # (n_t, m, m) from coefficients (n_t, n_p)
        out = np.zeros((p.shape[0], m, m))
        for j in range(cp.g.shape[0]):
            o = int(cp.offset[j])
            out[:, o : o + mb, o : o + mb] += p[:, j, None, None] * cp.g[j]
        return out

    c = coupling_matrix(cp.p[1:-1, :, i])
    cdot = coupling_matrix(cp.dp[1:-1, :, i])
    kinetic = 0.5 * (qd**2).sum(axis=1)
    strain = 0.5 * ((om**2) * q**2).sum(axis=1) + 0.5 * np.einsum("ta,tab,tb->t", q, c, q)
    power = (qd * load).sum(axis=1) + 0.5 * np.einsum("ta,tab,tb->t", q, cdot, q)
    a = 2 * ((skip + 1) // 2)
    n = a + (n_out - 1 - 2 * skip - a) // 2 * 2  # Simpson's rule over pairs of steps, from a to n
    work = h / 3 * (power[a] + 4 * power[a + 1:n:2].sum() + 2 * power[a + 2:n - 1:2].sum() + power[n])
    change = (kinetic[n] + strain[n]) - (kinetic[a] + strain[a])
    return work - change, np.ptp(kinetic)


def test_a_rigid_link_keeps_its_length_in_the_loop():
    # link5 rigid: its loop equation has no chord change; in the default regime the coupled and
    # substructured six-bars then agree as they do with four flexible links (measured <= 8.7e-5)
    import dataclasses

    from flexmech_problems.mechanics.linkage import SIX_BAR, Link

    linkage = dataclasses.replace(SIX_BAR, links=(Link(name="link5", flexible=False),))
    x = DESIGNS[0]
    cpl, sub = simulate_linkage(linkage, x, coupling="coupled"), simulate_linkage(linkage, x)
    assert cpl.valid and set(cpl) - set(sub) == {"coupling_passes", "crank_torque"}
    assert "link5_midpoint_deflection" not in cpl
    for k in ("coupler", "follower", "link6"):
        assert nrmse(cpl[f"{k}_midpoint_deflection"], sub[f"{k}_midpoint_deflection"]) < 1e-3, k
    assert np.abs(cpl["joint_E"] - sub["joint_E"]).max() < 1e-6 * np.ptp(sub["joint_E"])


def test_a_design_whose_fixed_point_does_not_settle_is_masked_with_its_reason():
    from unittest import mock

    from flexmech_problems.mechanics import _loop_iteration

    with mock.patch.object(_loop_iteration, "MAX_PASSES", 2):  # SB1 needs 5 in the default regime
        r = simulate_six_bar(DESIGNS[:1], coupling="coupled")
    assert not r.valid[0] and "fixed-point iteration did not settle" in r.reason[0]
    assert np.isnan(r["joint_E"][0]).all()
