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


def test_flat_coupling_route_is_bit_identical_to_the_entry_by_entry_one():
    # the kernel builds C = sum_j p_j G_j and applies it on the transposed, flattened matrices
    # without a test per entry (so the loops vectorise); for finite coefficients that must give
    # the same bits as the entry-by-entry route that skips zero entries (kept for the others)
    from flexmech_problems.mechanics import _fused_slider_crank as k
    from flexmech_problems.mechanics.beam import bending_basis

    rng = np.random.default_rng(11)
    for n_el in (2, 3):
        geo = bending_basis(n_el).geometric
        mb = geo.shape[1]
        gm = np.ascontiguousarray(np.concatenate([geo, np.eye(mb)[None]]))  # + the rotating frame
        gt = np.ascontiguousarray(gm.transpose(0, 2, 1).reshape(gm.shape[0], mb * mb))
        pc = rng.standard_normal((9, gm.shape[0])) * 10.0 ** rng.integers(-8, 8, (9, gm.shape[0]))
        dpc = rng.standard_normal(pc.shape) * 1e3
        pc[2] = 0.0  # a node without axial force: zeros and signed zeros through both routes
        pc[3, 0] = -0.0
        cm, cdm = np.empty((mb, mb)), np.empty((mb, mb))
        ct, cdt = np.empty(mb * mb), np.empty(mb * mb)
        for node in range(pc.shape[0]):
            k._coupling_at(pc, dpc, gm, node, cm, cdm)
            k._coupling_flat(pc, dpc, gt, node, ct, cdt)
            np.testing.assert_array_equal(ct.reshape(mb, mb).T.view(np.int64), cm.view(np.int64))
            np.testing.assert_array_equal(cdt.reshape(mb, mb).T.view(np.int64), cdm.view(np.int64))
            q, qd = rng.standard_normal(mb + 2), rng.standard_normal(mb + 2)
            c_a, cd_a, c_b, cd_b = (np.full(mb + 2, np.nan) for _ in range(4))
            k._apply1(cm, cdm, q, qd, c_a, cd_a)
            k._apply_flat(ct, cdt, mb, q, qd, c_b, cd_b)
            np.testing.assert_array_equal(c_b.view(np.int64), c_a.view(np.int64))
            np.testing.assert_array_equal(cd_b.view(np.int64), cd_a.view(np.int64))
