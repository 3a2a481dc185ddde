"""The fused four-bar kernel against the numpy simulator followed by Eq. 24 (the reference).

Both paths compute the same model with the same operations; what may differ is the order of a
few sums (the coupling matrices, numpy's pairwise reductions) and LAPACK's solve: agreement to
1e-12 relative is rounding. Without coupling (the paper's model) the target design's own errors
come out exactly zero, as on the numpy path.
"""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics._fused_four_bar import FUSED_KEYS, four_bar_errors, kernel_options
from flexmech_problems.synthesis import normalized_rms

PAPER = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False}
TARGET = np.array([285.0, 100.0, 250.0, 250.0])
RATIOS = ("coupler_buckling_ratio", "follower_buckling_ratio", "coupler_deflection_ratio",
          "follower_deflection_ratio")
# every option the kernel branches on, beyond the two presets the problems use
OTHERS = [
    {"geometric_stiffness": False, "rotating_frame": True, "initial_state": "undeformed"},
    {"geometric_stiffness": True, "rotating_frame": False, "n_elements": 3, "zeta": 0.0},
    {"h": 0.9, "a": 8.0, "omega": 30.0},  # slender and fast: buckles or diverges
    {"h": 0.6, "a": 8.0, "geometric_stiffness": False},  # slender, no axial force: deflects too far
]
# the masks each of the last two cases must reach (a part of its reasons)
MASKS = {0.9: ("buckles", "diverges"), 0.6: ("the coupler deflects", "the follower deflects")}


def _designs(rng, n):
    lo = np.array([200.0, 50.0, 150.0, 150.0])
    hi = np.array([400.0, 150.0, 400.0, 400.0])
    x = lo + (hi - lo) * rng.random((n, 4))
    x[::9, 1] = 1.1 * x[::9, 0]  # crank longer than the frame: does not assemble
    x[1] = [285.0, 100.0, 250.0, 250.0]
    x[2] = [300.0, 140.0, 380.0, 390.0]  # long links: the largest deflections of the box
    x[3, 2] = 1e300  # outside the range the model can compute
    return x


def _compare(x, opts, normalization, t=None):
    ref_t = fm.simulate_four_bar(TARGET, t, **opts)
    targets = {k: ref_t[k] for k in FUSED_KEYS}
    with pytest.warns(fm.mechanics.ImplausibleInputWarning):
        r = fm.simulate_four_bar(x, t, **opts)
    with pytest.warns(fm.mechanics.ImplausibleInputWarning):
        f = four_bar_errors(x, t, targets, normalization, **opts)
    assert np.array_equal(r["valid"], f["valid"])
    for k in RATIOS:
        assert np.array_equal(np.isnan(r[k]), np.isnan(f[k])), k
        np.testing.assert_allclose(f[k], r[k], rtol=1e-12, atol=0, equal_nan=True, err_msg=k)
    v = r["valid"]
    for j, k in enumerate(FUSED_KEYS):
        e = normalized_rms(r[k][v], targets[k], normalization)
        # relative, but an error that is zero to rounding (the target design itself) absolutely
        np.testing.assert_allclose(f["errors"][v, j], e, rtol=1e-12, atol=1e-15, err_msg=k)
    assert np.isnan(f["errors"][~v]).all()
    return r, f


@pytest.mark.parametrize("normalization", ["candidate", "target"])
@pytest.mark.parametrize("preset", ["paper", "default"])
def test_fused_matches_reference(preset, normalization):
    r, _ = _compare(_designs(np.random.default_rng(3), 80), PAPER if preset == "paper" else {}, normalization)
    v = r["valid"]
    assert 0 < (~v).sum() < v.size  # both kinds of rows were compared


@pytest.mark.parametrize("opts", OTHERS)
def test_fused_matches_reference_other_options(opts):
    r, _ = _compare(_designs(np.random.default_rng(4), 40), opts, "candidate")
    reasons = " ".join(r["reason"])
    for part in MASKS.get(opts.get("h"), ()):
        assert part in reasons
    if "h" in opts:
        assert 0 < r["valid"].sum()


def test_fused_per_link_properties_and_a_coarse_grid():
    # 9 output points 0.02 s apart from t = 0.04 s: refined internally (stride 5), outputs offset
    t = 0.04 + 0.02 * np.arange(9)
    props = np.array([[2660.0, 71e9, 1.5, 24.0], [7850.0, 200e9, 1.0, 20.0]])
    _compare(_designs(np.random.default_rng(5), 20), {"link_properties": props}, "target", t=t)


def test_target_design_has_zero_error_and_bad_input_is_refused():
    ref = fm.simulate_four_bar(TARGET, None, **PAPER)
    out = four_bar_errors(TARGET[None], None, {k: ref[k] for k in FUSED_KEYS}, **PAPER)
    assert out["valid"][0] and np.all(out["errors"] == 0.0)
    with pytest.raises(ValueError, match="joint_C"):
        four_bar_errors(TARGET[None], None, {"joint_C": ref["joint_C"]})
    with pytest.raises(TypeError, match="omga"):
        four_bar_errors(TARGET[None], None, {}, omga=3.0)
    with pytest.raises(ValueError, match=r"targets\['coupler_midpoint'\] must have shape \(121, 2\)"):
        four_bar_errors(TARGET[None], None, {"coupler_midpoint": ref["coupler_midpoint_deflection"]})
    with pytest.raises(ValueError, match="zeta"):
        four_bar_errors(TARGET[None], None, {}, zeta=1.5)
    # an option the kernel does not compute sends the caller to the numpy path
    assert kernel_options({"zeta": 0.01}) is not None and kernel_options({"new_option": 1}) is None


def test_fused_rows_do_not_depend_on_their_batch():
    # a population evaluates bit for bit like its rows one by one (as the numpy path does)
    x = _designs(np.random.default_rng(6), 12)[4:]  # in-range rows only (no warning)
    ref = fm.simulate_four_bar(TARGET, None)
    targets = {k: ref[k] for k in FUSED_KEYS}
    whole = four_bar_errors(x, None, targets)
    for i in range(x.shape[0]):
        one = four_bar_errors(x[i : i + 1], None, targets)
        for k in ("valid", "errors") + RATIOS:
            np.testing.assert_array_equal(one[k][0], whole[k][i], err_msg=k)


def test_coupling_matrices_equal_the_entry_by_entry_sums_bit_for_bit():
    # the kernel stores C = sum_j p_j G_j transposed and flat and builds and applies it with the
    # entries innermost (vectorisable); each entry must still be the sum, in ascending j from 0.0,
    # of the products (the rotating-frame identity on the diagonal afterwards), and each row of
    # C q the sum over columns in order: written out here entry by entry in plain Python floats
    from flexmech_problems.mechanics import _fused_four_bar_kernel as k
    from flexmech_problems.mechanics.beam import bending_basis

    rng = np.random.default_rng(12)
    geo = bending_basis(2).geometric
    n_geo, mb = geo.shape[0], geo.shape[1]
    gm = np.concatenate([geo, np.eye(mb)[None]])
    gt = np.ascontiguousarray(gm.transpose(0, 2, 1).reshape(gm.shape[0], mb * mb))
    pc = rng.standard_normal((5, 2, n_geo + 1)) * 10.0 ** rng.integers(-6, 6, (5, 2, n_geo + 1))
    dpc = rng.standard_normal(pc.shape) * 1e2
    cm, cdm = np.empty((2, mb * mb)), np.empty((2, mb * mb))
    q, qd = rng.standard_normal(2 * mb + 1), rng.standard_normal(2 * mb + 1)
    c, cd = np.empty(2 * mb + 1), np.empty(2 * mb + 1)
    for node in range(pc.shape[0]):
        k._coupling_at(pc, dpc, gt, n_geo, mb, node, cm, cdm)
        k._apply2(cm, cdm, mb, q, qd, c, cd)
        for lk in range(2):
            ref, refd = np.empty((mb, mb)), np.empty((mb, mb))
            for a in range(mb):
                for b in range(mb):
                    acc = accd = 0.0
                    for jj in range(n_geo):
                        acc += float(pc[node, lk, jj]) * float(gm[jj, a, b])
                        accd += float(dpc[node, lk, jj]) * float(gm[jj, a, b])
                    ref[a, b], refd[a, b] = acc, accd
                ref[a, a] += pc[node, lk, n_geo]
                refd[a, a] += dpc[node, lk, n_geo]
            assert np.array_equal(cm[lk].reshape(mb, mb).T, ref)
            assert np.array_equal(cdm[lk].reshape(mb, mb).T, refd)
            o = lk * mb
            for a in range(mb):
                acc = accd = 0.0
                for b in range(mb):
                    acc += ref[a, b] * q[o + b]
                    accd += refd[a, b] * q[o + b] + ref[a, b] * qd[o + b]
                assert c[o + a] == acc and cd[o + a] == accd
        assert c[-1] == 0.0 and cd[-1] == 0.0


def test_coupled_step_is_bit_identical_to_the_step_by_step_route():
    # the kernel propagates the coupled model with _fused_coupled.propagate_coupled_links (one
    # function, no calls in the step); it must give the same bits as _propagate's coupled route,
    # which builds and applies the coupling through _coupling_at and _apply2 (checked above)
    from flexmech_problems.mechanics import _fused_four_bar_kernel as k
    from flexmech_problems.mechanics._fused_coupled import propagate_coupled_links
    from flexmech_problems.mechanics.beam import bending_basis

    rng = np.random.default_rng(13)
    for n_el, rotating, r, start, keep_r in ((2, True, 1, 0, True), (3, False, 3, 2, False), (2, True, 2, 1, False)):
        geo = bending_basis(n_el).geometric
        n_geo, mb = geo.shape[0], geo.shape[1]
        gm = np.ascontiguousarray(np.concatenate([geo] + ([np.eye(mb)[None]] if rotating else [])))
        gt = np.ascontiguousarray(gm.transpose(0, 2, 1).reshape(gm.shape[0], mb * mb))
        m, n_nodes, n_des = 2 * mb + 2 * (n_el - 1) + 2, 40, 3
        n_t = (n_nodes - 3 - start) // r + 1
        load = rng.standard_normal((n_nodes, m))
        pc = rng.standard_normal((n_nodes, 2, gm.shape[0])) * 10.0 ** rng.integers(-4, -1, (n_nodes, 2, gm.shape[0]))
        dpc = 0.1 * rng.standard_normal(pc.shape)
        pc[5] = 0.0  # a node without axial force
        pc[6, 0, 0] = -0.0
        ang = rng.uniform(0, np.pi, (n_des, m))
        mag = rng.uniform(0.5, 0.99, (n_des, m))  # a stable step: |e^{sh}| < 1
        er, ei = mag * np.cos(ang), mag * np.sin(ang)
        wlr, wli, wcr, wci = (0.1 * rng.standard_normal((n_des, m, 4)) for _ in range(4))
        s2r, tz, om2 = -rng.uniform(0, 1, (n_des, m)), rng.uniform(0, 1, (n_des, m)), rng.uniform(1, 9, (n_des, m))
        wd = rng.uniform(1.0, 3.0, (n_des, m))
        bl1 = rng.standard_normal(mb)
        q0, qd0, h = rng.standard_normal(m), rng.standard_normal(m), 4e-3
        for n in range(n_des):
            outs = []
            for route in ("one function", "step by step"):
                qs = np.full((n_t, m), np.nan)
                racc = np.full((2, n_nodes - 2), np.nan)
                if route == "one function":
                    peak = propagate_coupled_links(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt,
                                                   n_geo, mb, q0, qd0, h, r, start, n_t, bl1, racc, qs, keep_r)
                else:
                    sc = [np.empty(m) for _ in range(10)] + [np.empty((2, mb * mb)), np.empty((2, mb * mb))]
                    peak = k._propagate(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, gt, n_geo,
                                        True, q0, qd0, h, r, start, n_t, bl1, racc, qs, *sc, keep_r)
                outs.append((np.array([peak]), qs, racc))
            assert np.isfinite(outs[1][1]).all() and 0.0 < outs[1][0][0] < 1e6  # a real, bounded run
            assert np.isfinite(outs[1][2]).all() == keep_r
            for a, b in zip(*outs):
                np.testing.assert_array_equal(a.view(np.int64), b.view(np.int64))
