"""The coupled closed-loop four-bar (``simulate_four_bar(coupling="coupled")``) and its loop algebra.

Against Exudyn (tests/data/exudyn_FB*.npz: 32 ANCF elements per link, undeformed start, zero
damping), its own mesh and time-step convergence, the elastic energy balance of the undamped
model, the rigid limit, and the loop algebra of ``_coupled.py`` against closed-form four-bar
geometry. docs/validation.md has every figure (docs/scripts/coupled_validation.py prints them).
"""

from pathlib import Path
from unittest import mock

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics import beam, four_bar_coupled, four_bar_kinematics
from flexmech_problems.mechanics._checks import check_time_grid
from flexmech_problems.mechanics._coupled import LoopLink, chord_acceleration, chord_shortening, joint_motion
from flexmech_problems.mechanics._grid import internal_grid
from flexmech_problems.mechanics.responses import default_time_grid

from ..conftest import nrmse

DATA = Path(__file__).resolve().parents[1] / "data"
FB_IDS = ("FB1", "FB2", "FB3", "FB4")
# the undeformed start rings every mode with no damping for the whole run, and the bending
# shortening rings at twice their frequencies (~110-150 Hz): a 1 ms step resolves it to 0.12 %
# (docs/validation.md), the default 4 ms to 0.5 %
UNDEFORMED = dict(zeta=0.0, initial_state="undeformed", n_elements=8, max_step=1e-3)
DEFL = ("coupler_midpoint_deflection", "follower_midpoint_deflection")
PATHS = ("coupler_midpoint", "follower_midpoint", "joint_C")


def _path_error(r, ref):
    return max(nrmse(r[:, 0], ref[:, 0]), nrmse(r[:, 1], ref[:, 1]))


def _designs():
    return np.array([np.load(DATA / f"exudyn_{did}.npz")["design"] for did in FB_IDS])


@pytest.fixture(scope="module")
def exudyn_runs():
    """Exudyn data and the coupled and substructured models, 8 elements, for FB1-FB4 (one batch)."""
    data = {did: np.load(DATA / f"exudyn_{did}.npz") for did in FB_IDS}
    x = _designs()
    return data, fm.simulate_four_bar(x, coupling="coupled", **UNDEFORMED), fm.simulate_four_bar(x, **UNDEFORMED)


@pytest.mark.parametrize("i, did", list(enumerate(FB_IDS)))
def test_coupled_four_bar_against_exudyn_within_half_a_percent(exudyn_runs, i, did):
    data, coupled, _ = exudyn_runs
    d = data[did]
    assert coupled.valid[i]
    for k in DEFL:  # measured 0.075-0.25 % (docs/validation.md; the target 0.5 %)
        assert nrmse(coupled[k][i], d[k]) < 3.5e-3, k
    for k in PATHS:  # measured <= 0.0066 % (the target 0.1 %)
        assert _path_error(coupled[k][i], d[k]) < 1.5e-4, k


def test_coupling_through_C_is_what_brings_the_deflections_within_half_a_percent(exudyn_runs):
    # FB3's transmission angle falls to 32.5 deg: the substructured model misses its follower by
    # 4 %, the linear loop (joint moved by the links' elongation only) by 3.8 %
    data, coupled, sub = exudyn_runs
    d, i, k = data["FB3"], 2, "follower_midpoint_deflection"
    assert nrmse(sub[k][i], d[k]) > 3e-2
    with mock.patch.object(four_bar_coupled, "chord_shortening",
                           lambda g, q, qd, qdd, L: (np.zeros_like(q[:, 0]),) * 3):
        linear = fm.simulate_four_bar(d["design"], coupling="coupled", **UNDEFORMED)
    assert nrmse(linear[k], d[k]) > 3e-2
    assert nrmse(coupled[k][i], d[k]) < 0.1 * nrmse(linear[k], d[k])


def test_two_elements_in_the_default_regime_within_1_percent_of_the_converged_coupled_model():
    x = _designs()
    fine = fm.simulate_four_bar(x, coupling="coupled", n_elements=16)  # within 5e-7 of 32
    two = fm.simulate_four_bar(x, coupling="coupled")  # defaults: 2 elements, quasi-static, zeta 0.02
    for i in range(x.shape[0]):
        for k in DEFL:  # measured <= 0.21 % (the 1 %)
            assert nrmse(two[k][i], fine[k][i]) < 3e-3, k
        for k in PATHS:
            assert _path_error(two[k][i], fine[k][i]) < 1e-3, k


def test_coupled_mesh_convergence_is_fourth_order():
    x = _designs()[[0, 2]]
    ref = fm.simulate_four_bar(x, coupling="coupled", n_elements=16)
    err = []
    for n in (2, 4, 8):
        r = fm.simulate_four_bar(x, coupling="coupled", n_elements=n)
        err.append(max(nrmse(r[k][i], ref[k][i]) for k in DEFL for i in range(2)))
    # cubic Hermite elements: the error falls as n^-4 (16x per halving; 10x with the reference's own)
    assert err[0] / err[1] > 10 and err[1] / err[2] > 10, err
    assert err[0] < 3e-3  # 2 elements: measured 2.1e-3 (docs/validation.md)


def test_coupled_time_step_convergence_in_the_default_regime():
    x = _designs()[[0, 2]]
    ref = fm.simulate_four_bar(x, coupling="coupled", n_elements=4, max_step=2.5e-4)
    err = []
    for ms in (4e-3, 2e-3, 1e-3):
        r = fm.simulate_four_bar(x, coupling="coupled", n_elements=4, max_step=ms)
        err.append(max(nrmse(r[k][i], ref[k][i]) for k in DEFL for i in range(2)))
    assert err[0] < 1e-3, err  # the default step: measured 4.6e-4 at 8 elements
    assert err[0] / err[1] > 4 and err[1] / err[2] > 4, err


def test_undamped_elastic_energy_balance_closes():
    # The rigid-body motion the crank drives does work on the links' elastic coordinates through
    # the modal loads g (the inertial loads, the joint's motion included) and through the
    # time-varying stiffness K(t) = diag(omega^2) + C(t) (geometric and centripetal terms):
    #   d/dt [ |q'|^2 / 2 + q^T K(t) q / 2 ] = q' . g + q^T K'(t) q / 2
    # With no damping, the work of both, integrated over the run, must equal the change of the
    # elastic kinetic + strain energy: a check of the propagation of the coupled system. The
    # imbalance falls as h^2 (the coupling's rates at the grid times are difference quotients;
    # the grid's end nodes extrapolated, _link.extrapolated_to_all_nodes): 7.5e-3 of the kinetic
    # energy's range at 4 ms, 1.0e-4 at 1 ms, 1.3e-7 at 31 us, 3.3e-8 at 16 us (FB3, 2 elements;
    # docs/validation.md section 5; with the end nodes repeated it fell only as h below ~30 us,
    # 5.4e-7 at 16 us)
    t, dt, n_pre = check_time_grid(default_time_grid())
    grid = internal_grid(dt, n_pre, t.size, 1.5625e-5)
    x = np.array([[280.0, 140.0, 260.0, 230.0]])
    props = np.broadcast_to(np.array([2660.0, 71e9, 1.5, 24.0]), (1, 2, 4))
    diag = {}
    four_bar_coupled.simulate_chunk_coupled(x, props, grid, 26.18, 0.0, 2, "quasi-static", True, True, diag)
    q, qd, om, cp = diag["q"][:, :, 0], diag["qd"][:, :, 0], diag["omega"][:, 0], diag["coupling"]
    load = diag["load"][1:-1, :, 0]
    n_out, m = q.shape
    mb = cp.g.shape[1]

    def coupling_matrix(p):  # (n_t, m, m) from coefficients (n_t, n_p)
        out = np.zeros((p.shape[0], m, m))
        for j in range(cp.g.shape[0]):
            o = int(cp.offset[j])
            out[:, o : o + mb, o : o + mb] += p[:, j, None, None] * cp.g[j]
        return out

    c = coupling_matrix(cp.p[1:-1, :, 0])
    cdot = coupling_matrix(cp.dp[1:-1, :, 0])
    kinetic = 0.5 * (qd**2).sum(axis=1)
    strain = 0.5 * ((om**2) * q**2).sum(axis=1) + 0.5 * np.einsum("ta,tab,tb->t", q, c, q)
    power = (qd * load).sum(axis=1) + 0.5 * np.einsum("ta,tab,tb->t", q, cdot, q)
    h = grid.h
    # Simpson's rule over pairs of steps (the grid has an even number of steps)
    n = (n_out - 1) // 2 * 2
    work = h / 3 * (power[0] + 4 * power[1:n:2].sum() + 2 * power[2:n - 1:2].sum() + power[n])
    change = (kinetic[n] + strain[n]) - (kinetic[0] + strain[0])
    assert abs(work - change) < 1e-6 * np.ptp(kinetic), (work, change, np.ptp(kinetic))


@pytest.mark.filterwarnings("ignore::flexmech_problems.ImplausibleInputWarning")
def test_coupled_rigid_limit():
    x = _designs()
    r = fm.simulate_four_bar(x, E=71e9 * 1e6, coupling="coupled")
    t = np.linspace(0.0, 0.48, 121)
    k = four_bar_kinematics(*(x[:, j : j + 1] * 1e-3 for j in range(4)), 26.18, t[None, :])
    (bx, by), (cx, cy) = k["B"], k["C"]
    refs = {"coupler_midpoint": ((bx + cx) / 2, (by + cy) / 2),
            "follower_midpoint": ((cx + x[:, :1] * 1e-3) / 2, cy / 2), "joint_C": (cx, cy)}
    for name, (rx, ry) in refs.items():
        for i in range(x.shape[0]):
            for ref, got in ((rx[i], r[name][i, :, 0]), (ry[i], r[name][i, :, 1])):
                assert np.abs(got - ref).max() / np.ptp(ref) < 1e-6, name


def test_coupled_batch_equals_row_by_row():
    # designs converge in different numbers of passes; each keeps the state it converged with
    x = _designs()
    batch = fm.simulate_four_bar(x, coupling="coupled")
    assert len(set(batch["coupling_passes"])) > 1
    for i in range(x.shape[0]):
        one = fm.simulate_four_bar(x[i], coupling="coupled")
        assert one["coupling_passes"] == batch["coupling_passes"][i]
        for key in DEFL + PATHS + ("coupler_axial_force", "crank_torque"):
            np.testing.assert_array_equal(batch[key][i], one[key])


def test_default_is_the_substructured_model_and_bad_coupling_is_named():
    x = _designs()[:2]
    default = fm.simulate_four_bar(x)
    sub = fm.simulate_four_bar(x, coupling="substructured")
    for key in DEFL + PATHS:
        np.testing.assert_array_equal(default[key], sub[key])
    assert "coupling_passes" not in default
    with pytest.raises(ValueError, match="coupling must be one of 'substructured', 'coupled'; got 'loop'"):
        fm.simulate_four_bar(x, coupling="loop")


def test_coupled_masks_a_buckling_design_with_its_reason():
    # a slender coupler: the compression of the rigid-body motion exceeds its Euler load
    r = fm.simulate_four_bar([285, 100, 250, 250], h=0.3, coupling="coupled")
    assert not r.valid and "buckl" in r.reason


# --- the loop algebra of _coupled.py against closed-form geometry -----------------------------

def _circle_intersection(b, d, r1, r2):
    """C on the left of the directed line B -> D with |C - B| = r1, |C - D| = r2 (rows)."""
    bd = d - b
    dist = np.linalg.norm(bd, axis=-1)
    u = bd / dist[..., None]
    xa = (dist**2 + r1**2 - r2**2) / (2 * dist)
    ya = np.sqrt(r1**2 - xa**2)
    return b + xa[..., None] * u + ya[..., None] * np.stack([-u[..., 1], u[..., 0]], axis=-1)


def test_joint_motion_is_the_four_bar_geometry_with_changed_link_lengths():
    # C of a four-bar whose coupler and follower lengths change by b3(t), b4(t) is the circle
    # intersection with radii l3 + b3, l4 + b4; its displacement from the rigid C, and that
    # displacement's rates (central differences in time), are what joint_motion gives
    l1, l2, l3, l4, om = 0.28, 0.14, 0.26, 0.23, 26.18  # FB3: transmission angle down to 32.5 deg
    eps, nu = 2e-6, 90.0
    t = np.linspace(0.0, 0.24, 241)[:, None]
    k = four_bar_kinematics(np.array([l1]), np.array([l2]), np.array([l3]), np.array([l4]), om, t)
    b3, b4 = eps * np.sin(nu * t), -eps * np.cos(1.3 * nu * t)
    b3d, b4d = eps * nu * np.cos(nu * t), 1.3 * eps * nu * np.sin(1.3 * nu * t)
    b3dd, b4dd = -eps * nu**2 * np.sin(nu * t), (1.3 * nu) ** 2 * eps * np.cos(1.3 * nu * t)
    links = [LoopLink(-1, 0, k["c3"], k["s3"], k["w3"], k["al3"]), LoopLink(-1, 0, k["c4"], k["s4"], k["w4"], k["al4"])]
    d, dd, ddd = joint_motion(links, 1, [b3, b4], [b3d, b4d], [b3dd, b4dd])

    def exact(tt):
        th = om * tt
        b = np.stack([l2 * np.cos(th), l2 * np.sin(th)], axis=-1)
        dpt = np.broadcast_to([l1, 0.0], b.shape)
        r1, r2 = l3 + eps * np.sin(nu * tt), l4 - eps * np.cos(1.3 * nu * tt)
        return _circle_intersection(b, dpt, r1, r2) - _circle_intersection(b, dpt, l3 + 0 * tt, l4 + 0 * tt)

    tt = t[:, 0]
    step = 1e-5
    ex = exact(tt)
    ex_d = (exact(tt + step) - exact(tt - step)) / (2 * step)
    ex_dd = (exact(tt + step) - 2 * ex + exact(tt - step)) / step**2
    scale = [np.abs(v).max() for v in (ex, ex_d, ex_dd)]
    assert np.abs(d[:, 0, 0] - ex).max() < 1e-5 * scale[0]  # linearisation: relative error ~ eps / l
    assert np.abs(dd[:, 0, 0] - ex_d).max() < 1e-4 * scale[1]
    assert np.abs(ddd[:, 0, 0] - ex_dd).max() < 2e-3 * scale[2]  # the difference quotient's own error


def test_joint_motion_needs_one_link_per_joint_coordinate():
    c = np.ones((3, 1))
    with pytest.raises(ValueError, match="one flexible link per free joint coordinate: 1 links for 1 joints"):
        joint_motion([LoopLink(-1, 0, c, 0 * c, 0 * c, 0 * c)], 1, [c], [c], [c])


def test_chord_shortening_is_half_the_integral_of_the_squared_slope(rng):
    n_el, length = 4, 0.3
    bb = beam.bending_basis(n_el)
    mb = bb.eigenvalues.size
    a0, a1, a2 = (rng.normal(size=mb) * 1e-3 for _ in range(3))
    tt = np.linspace(0.0, 0.01, 5)
    q = (a0 + a1 * tt[:, None] + a2 * tt[:, None] ** 2)[:, :, None]  # (n_t, mb, 1)
    qd = (a1 + 2 * a2 * tt[:, None])[:, :, None]
    qdd = np.broadcast_to(2 * a2, q.shape[:2])[:, :, None]
    s0, s1, s2 = chord_shortening(bb.geometric[0], q, qd, qdd, np.array([length]))
    # the slope field from the element shape functions, squared and integrated by 5-point Gauss
    # per element (exact: the squared slope of a cubic is a quartic)
    gx, gw = np.polynomial.legendre.leggauss(5)
    gx, gw = 0.5 * (gx + 1.0), 0.5 * gw / n_el
    ref = np.zeros(tt.size)
    for e in range(n_el):
        _, tr = beam.element_shape_functions(gx, 1.0 / n_el)
        rows = np.zeros((gx.size, bb.shapes.shape[0]))
        rows[:, 2 * e : 2 * e + 4] = tr[1]
        slope = rows @ bb.shapes / length  # dw/dx per unit modal coordinate at the Gauss points
        ref += [0.5 * length * gw @ (slope @ q[i, :, 0]) ** 2 for i in range(tt.size)]
    np.testing.assert_allclose(s0[:, 0], ref, rtol=1e-12)
    # rates against the polynomial's exact derivative (s0 is a quartic in t)
    coeff = np.polyfit(tt, s0[:, 0], 4)
    np.testing.assert_allclose(s1[:, 0], np.polyval(np.polyder(coeff), tt), rtol=1e-6)
    np.testing.assert_allclose(s2[:, 0], np.polyval(np.polyder(coeff, 2), tt), rtol=1e-5)


def test_chord_acceleration_interpolates_the_joints_linearly():
    c, s = np.array([[0.6]]), np.array([[0.8]])
    link = LoopLink(0, 1, c, s, 0 * c, 0 * c)
    ddd = np.array([[[[1.0, 2.0], [3.0, -1.0]]]])  # (1, 1, 2 joints, 2)
    a = chord_acceleration(link, ddd)
    n, e = np.array([-0.8, 0.6]), np.array([0.6, 0.8])
    assert a["t0"][0, 0] == pytest.approx(n @ [1.0, 2.0])
    assert a["t1"][0, 0] == pytest.approx(n @ [2.0, -3.0])
    assert a["a0"][0, 0] == pytest.approx(e @ [1.0, 2.0])
    assert a["a1"][0, 0] == pytest.approx(e @ [2.0, -3.0])


def test_joint_motion_of_a_two_joint_loop_is_the_six_bar_geometry_with_changed_lengths(rng):
    # the six-bar: the four-bar O-B-C-D plus C-E (link 5) and E-F (link 6, F a ground
    # pivot), E on the left of C -> F. Changing the four flexible links' lengths by b moves C and
    # E by what the circle intersections give; joint_motion must find both from the four chord
    # equations (C is joint 0, E joint 1; link 5 runs between two moving joints)
    l1, l2, l3, l4, l5, l6, fx, fy = 0.285, 0.100, 0.250, 0.250, 0.220, 0.240, 0.100, 0.400
    th = np.linspace(0.0, 2 * np.pi, 37)
    b_pt = np.stack([l2 * np.cos(th), l2 * np.sin(th)], axis=-1)
    d_pt = np.broadcast_to([l1, 0.0], b_pt.shape)
    f_pt = np.broadcast_to([fx, fy], b_pt.shape)

    def positions(dl):
        c = _circle_intersection(b_pt, d_pt, l3 + dl[0], l4 + dl[1])
        e = _circle_intersection(c, f_pt, l5 + dl[2], l6 + dl[3])
        return c, e

    c0, e0 = positions(np.zeros(4))
    eps = 1e-7
    dl = eps * rng.normal(size=4)
    c1, e1 = positions(dl)

    def frame(start, end):
        v = end - start
        v = v / np.linalg.norm(v, axis=-1, keepdims=True)
        z = np.zeros(len(th))[:, None]
        return v[:, :1], v[:, 1:], z, z

    links = [LoopLink(-1, 0, *frame(b_pt, c0)), LoopLink(-1, 0, *frame(d_pt, c0)),
             LoopLink(0, 1, *frame(c0, e0)), LoopLink(-1, 1, *frame(f_pt, e0))]
    b = [np.full((len(th), 1), v) for v in dl]
    zero = [np.zeros((len(th), 1))] * 4
    d, _, _ = joint_motion(links, 2, b, zero, zero)
    for joint, exact in ((0, c1 - c0), (1, e1 - e0)):
        np.testing.assert_allclose(d[:, 0, joint], exact, rtol=0, atol=1e-4 * np.abs(exact).max())


def test_compiled_chord_shortening_equals_the_numpy_reference(rng):
    from flexmech_problems.mechanics._coupled import chord_shortening_numpy

    g0 = beam.bending_basis(8).geometric[0]
    q, qd, qdd = (rng.normal(size=(7, g0.shape[0], 5)) * 1e-3 for _ in range(3))
    length = np.full(5, 0.25)
    for fast, ref in zip(chord_shortening(g0, q, qd, qdd, length), chord_shortening_numpy(g0, q, qd, qdd, length)):
        np.testing.assert_allclose(fast, ref, rtol=1e-13, atol=0)


def test_compliance_rates_of_a_smooth_elongation_are_its_derivatives():
    from flexmech_problems.mechanics._coupled import compliance_rates

    h = 1e-4
    t = np.arange(0.0, 0.2, h)[:, None]
    w = 2 * np.pi * np.array([20.0, 80.0])
    r1, r2 = compliance_rates(np.sin(w * t), np.array([1e-4, 3e-4]), h)
    inner = slice(50, -50)  # away from the repeated end values
    # a Gaussian of sigma multiplies a sinusoid by exp(-(w sigma)^2 / 2), here 0.99992 and 0.9886
    gain = np.exp(-0.5 * (w * np.array([1e-4, 3e-4])) ** 2)
    np.testing.assert_allclose(r1[inner], gain * w * np.cos(w * t[inner]), rtol=0, atol=2e-3 * w.max())
    np.testing.assert_allclose(r2[inner], -gain * w**2 * np.sin(w * t[inner]), rtol=0, atol=5e-3 * w.max() ** 2)
    assert abs(gain[1] - 1) > 1e-2  # the bound above sees the smoothing of the faster one


def test_compliance_rates_of_a_design_do_not_depend_on_its_batch(rng):
    from flexmech_problems.mechanics._coupled import compliance_rates

    values = rng.normal(size=(400, 3))
    scales = np.array([1e-5, 4e-4, 2e-3])  # radii 1 to 80 samples at h = 0.1 ms
    batch = compliance_rates(values, scales, 1e-4)
    for j in range(3):
        alone = compliance_rates(values[:, j : j + 1], scales[j : j + 1], 1e-4)
        for b, a in zip(batch, alone):
            np.testing.assert_array_equal(b[:, j], a[:, 0])
    # a time scale far below the step leaves the plain difference quotients
    plain = np.gradient(values[:, 0], 1e-4, edge_order=2)
    np.testing.assert_array_equal(batch[0][:, 0], plain)


@pytest.mark.parametrize("did", ["FB1", "FB2"])
def test_the_joints_compliance_settles_at_small_steps_only_when_smoothed(did):
    # unsmoothed (band infinite), the compliance's rates resolve the upper bending modes at
    # 0.125 ms and the fixed point of an undamped, undeformed run stops settling (measured: FB1
    # and FB2 masked after 20 passes); smoothed as in the model it settles in 6 (docs/validation.md)
    from flexmech_problems.mechanics import _coupled

    d = np.load(DATA / f"exudyn_{did}.npz")
    options = dict(UNDEFORMED, max_step=1.25e-4)
    r = fm.simulate_four_bar(d["design"][None], coupling="coupled", **options)
    assert r.valid[0] and r["coupling_passes"][0] <= 8, r["coupling_passes"]
    for k in DEFL:  # measured 0.08-0.13 % (FB1, FB2)
        assert nrmse(r[k][0], d[k]) < 2e-3, k
    with mock.patch.object(_coupled, "COMPLIANCE_BAND", np.inf):
        raw = fm.simulate_four_bar(d["design"][None], coupling="coupled", **options)
    assert not raw.valid[0] and "did not settle" in raw.reason[0]
