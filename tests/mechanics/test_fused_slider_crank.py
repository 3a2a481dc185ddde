"""The fused slider-crank kernel against the numpy simulator followed by Eq. 24 (the reference).

Both paths compute the same model with the same operations; what may differ is the order of a
few sums (numpy's pairwise reductions, LAPACK's solve): agreement to 1e-12 relative is rounding.
"""

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics._fused_slider_crank import FUSED_KEYS, slider_crank_errors
from flexmech_problems.synthesis import normalized_rms

PAPER = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False, "slider": "kinematic"}
TARGET = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
# every option the kernel branches on, beyond the two presets the problems use
OTHERS = [
    {"slider": "elastic", "geometric_stiffness": False, "rotating_frame": True, "initial_state": "undeformed"},
    {"slider": "kinematic", "geometric_stiffness": True, "rotating_frame": False, "n_elements": 3},
    {"slider": "elastic", "initial_state": "quasi-static", "zeta": 0.0, "omega": 40.0, "slider_mass": 0.0},
]


def _designs(rng, n):
    lo = np.array([20.0, 150.0, 2000.0, 40e9, 0.8, 8.0])
    hi = np.array([90.0, 500.0, 8000.0, 210e9, 3.0, 40.0])
    x = lo + (hi - lo) * rng.random((n, 6))
    x[::9, 0] = 1.1 * x[::9, 1]  # crank longer than the rod: does not assemble
    x[1] = [80.0, 150.0, 8000.0, 40e9, 0.8, 8.0]  # slender and fast: deflects, diverges or buckles
    x[2] = [50.0, 350.0, 2660.0, 71e9, 0.05, 0.05]  # a hair: far beyond the small-deformation range
    x[3] = [67.4446, 478.3067, 2161.2277, 73859141379.6929, 1.1727, 25.9024]  # diverges (full model)
    x[4, 3] = 1e25  # outside the range the model can compute
    return x


def _compare(x, opts, normalization, t=None):
    ref_t = fm.simulate_slider_crank(TARGET, t, **opts)
    targets = {k: ref_t[k] for k in FUSED_KEYS}
    with pytest.warns(fm.mechanics.ImplausibleInputWarning):
        r = fm.simulate_slider_crank(x, t, **opts)
    with pytest.warns(fm.mechanics.ImplausibleInputWarning):
        f = slider_crank_errors(x, t, targets, normalization, **opts)
    assert np.array_equal(r["valid"], f["valid"])
    for k in ("rod_buckling_ratio", "rod_deflection_ratio"):
        assert np.array_equal(np.isnan(r[k]), np.isnan(f[k])), k
        np.testing.assert_allclose(f[k], r[k], rtol=1e-12, atol=0, equal_nan=True, err_msg=k)
    v = r["valid"]
    for j, k in enumerate(FUSED_KEYS):
        np.testing.assert_allclose(f["errors"][v, j], normalized_rms(r[k][v], targets[k], normalization),
                                   rtol=1e-12, atol=0, err_msg=k)
    assert np.isnan(f["errors"][~v]).all()
    return v


@pytest.mark.parametrize("normalization", ["candidate", "target"])
@pytest.mark.parametrize("preset", ["paper", "default"])
def test_fused_matches_reference(preset, normalization):
    x = _designs(np.random.default_rng(3), 80)
    v = _compare(x, PAPER if preset == "paper" else {}, normalization)
    assert 0 < (~v).sum() < v.size  # both kinds of rows were compared


@pytest.mark.parametrize("opts", OTHERS)
def test_fused_matches_reference_other_options(opts):
    _compare(_designs(np.random.default_rng(4), 30), opts, "candidate")


def test_fused_on_a_coarse_grid_and_a_late_start():
    # 9 output points 0.02 s apart from t = 0.04 s: refined internally (stride 5), outputs offset
    t = 0.04 + 0.02 * np.arange(9)
    _compare(_designs(np.random.default_rng(5), 20), {}, "target", t=t)


def test_target_design_has_zero_error_and_bad_keys_are_refused():
    ref = fm.simulate_slider_crank(TARGET, None, **PAPER)
    out = slider_crank_errors(TARGET[None], None, {k: ref[k] for k in FUSED_KEYS}, **PAPER)
    assert out["valid"][0] and np.all(out["errors"] == 0.0)
    with pytest.raises(ValueError, match="rod_midpoint_axial"):
        slider_crank_errors(TARGET[None], None, {"rod_midpoint_axial": ref["rod_midpoint_axial"]})
    with pytest.raises(TypeError, match="unknown model options"):
        slider_crank_errors(TARGET[None], None, {}, omga=3.0)


def test_fused_rows_do_not_depend_on_their_batch():
    # a population evaluates bit for bit like its rows one by one (as the numpy path does)
    x = _designs(np.random.default_rng(6), 12)[5:]  # in-range rows only (no warning)
    ref = fm.simulate_slider_crank(TARGET, None)
    targets = {k: ref[k] for k in FUSED_KEYS}
    whole = slider_crank_errors(x, None, targets)
    for i in range(x.shape[0]):
        one = slider_crank_errors(x[i : i + 1], None, targets)
        for k in ("valid", "rod_buckling_ratio", "rod_deflection_ratio", "errors"):
            np.testing.assert_array_equal(one[k][0], whole[k][i], err_msg=k)


def test_coupled_step_is_bit_identical_to_the_entry_by_entry_route():
    # for finite coupling coefficients the kernel propagates with _fused_coupled.propagate_coupled
    # (C = sum_j p_j G_j transposed and flat, no test per entry, no calls in the step); it must give
    # the same bits as the entry-by-entry route that skips zero entries (kept for the others)
    from flexmech_problems.mechanics import _fused_slider_crank as k
    from flexmech_problems.mechanics._fused_coupled import propagate_coupled
    from flexmech_problems.mechanics.beam import bending_basis

    rng = np.random.default_rng(11)
    for n_el, ma, rotating, r, start in ((2, 2, True, 1, 0), (3, 3, False, 3, 2), (2, 2, False, 2, 1)):
        geo = bending_basis(n_el).geometric
        mb = geo.shape[1]
        gm = np.ascontiguousarray(np.concatenate([geo] + ([np.eye(mb)[None]] if rotating else [])))
        gt = np.ascontiguousarray(gm.transpose(0, 2, 1).reshape(gm.shape[0], mb * mb))
        m, n_nodes, n_des = mb + ma, 40, 3
        n_t = (n_nodes - 3 - start) // r + 1
        load = rng.standard_normal((n_nodes, m))
        pc = rng.standard_normal((n_nodes, gm.shape[0])) * 10.0 ** rng.integers(-4, -1, (n_nodes, gm.shape[0]))
        dpc = 0.1 * rng.standard_normal(pc.shape)
        pc[5] = 0.0  # a node without axial force: zeros and signed zeros through both routes
        pc[6, 0] = -0.0
        # a stable step: |e^{sh}| < 1, weights of the size the modal weights have
        ang = rng.uniform(0, np.pi, (n_des, m))
        mag = rng.uniform(0.5, 0.99, (n_des, m))
        er, ei = mag * np.cos(ang), mag * np.sin(ang)
        wlr, wli, wcr, wci = (0.1 * rng.standard_normal((n_des, m, 4)) for _ in range(4))
        s2r, tz, om2 = -rng.uniform(0, 1, (n_des, m)), rng.uniform(0, 1, (n_des, m)), rng.uniform(1, 9, (n_des, m))
        wd = rng.uniform(1.0, 3.0, (n_des, m))
        q0, qd0, h = rng.standard_normal(m), rng.standard_normal(m), 4e-3
        for n in range(n_des):
            outs = []
            for route in ("flat", "entry"):
                qs, qds, qdds = (np.full((n_t, m), np.nan) for _ in range(3))
                if route == "flat":
                    peak = propagate_coupled(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gt, mb,
                                             q0, qd0, h, r, start, n_t, True, qs, qds, qdds)
                else:
                    sc = [np.empty(m) for _ in range(10)]
                    peak = k._propagate(n, load, er, ei, wlr, wli, wcr, wci, s2r, wd, tz, om2, pc, dpc, gm, True,
                                        q0, qd0, h, r, start, n_t, True, qs, qds, qdds, *sc)
                outs.append((np.array([peak]), qs, qds, qdds))
            assert np.isfinite(outs[1][1]).all() and 0.0 < outs[1][0][0] < 1e6  # a real, bounded run
            for a, b in zip(*outs):
                np.testing.assert_array_equal(a.view(np.int64), b.view(np.int64))


@pytest.mark.parametrize("zeta", [0.02, 0.0, 0.3])
def test_compiled_weights_match_interval_weights(zeta):
    # the coupled models' one-step weights, computed per design in compiled code, against numpy's
    # modal.interval_weights (the specification, which the uncoupled models keep): the same
    # formulas, equal to rounding; frequencies on both sides of the series' switch at |s h| = 0.5
    from flexmech_problems.mechanics._fused_slider_crank import propagation_arrays

    rng = np.random.default_rng(12)
    w = np.exp(rng.uniform(np.log(1.0), np.log(3e5), (6, 3000)))
    w[0, :5] = 0.5 / 4e-3 * np.array([1 - 1e-12, 1.0, 1 + 1e-12, 0.999, 1.001])  # |x| = w h around 0.5
    ref = propagation_arrays(w, zeta, 4e-3)
    got = propagation_arrays(w, zeta, 4e-3, compiled=True)
    for j, (a, b) in enumerate(zip(ref, got)):
        assert b.shape == a.shape and b.flags.c_contiguous
        # every weight against the largest of its kind for that mode (the weights of one mode sum
        # to a few terms of similar size, some of them nearly cancelling)
        scale = np.maximum(np.abs(a).max(axis=-1, keepdims=True) if a.ndim == 3 else np.abs(a), 1e-300)
        assert (np.abs(b - a) / scale).max() < 1e-14, j
    # the real parts no complex arithmetic touches are the same bits
    for j in (0, 7, 8, 9, 10):
        np.testing.assert_array_equal(got[j], ref[j])
