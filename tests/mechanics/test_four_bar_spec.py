"""The declared four-bar's box check and rigid reference, against Eq. (31) and geometry by hand.

Eq. (31) asks m1 = l1 - l2 + l3 - l4 > 0, m2 = l1 - l2 - l3 + l4 > 0 and m3 = -l1 - l2 + l3 + l4 > 0;
m1 + m2 = 2 (l1 - l2), so a box whose l1 never exceeds l2 has no crank-rocker although each
margin alone is positive at some corner of it.
"""

import numpy as np
import pytest

from flexmech_problems import get_mechanism

SPEC = get_mechanism("four-bar")


def test_the_paper_box_passes():
    SPEC.check_box(SPEC.bounds)  # Table III: no error
    SPEC.check_box({"l1": (200, 300), "l2": (50, 120), "l3": (200, 300), "l4": (200, 300)})


def test_a_box_failing_one_condition_at_its_best_corner_names_it():
    box = {"l1": (50, 100), "l2": (400, 500), "l3": (50, 100), "l4": (50, 100)}
    with pytest.raises(ValueError) as info:
        SPEC.check_box(box)
    # m1 at its best corner (l1, l3 high; l2, l4 low): 100 - 400 + 100 - 50 = -250 mm
    assert str(info.value) == (
        "bounds: no four-bar in the box can turn its crank fully: Eq. (31) needs l2 + l4 < l1 + l3, which "
        "fails even at the box's best corner (l1=100, l2=400, l3=100, l4=50 mm) by 250 mm; raise the high "
        "bound of l1 or l3 or lower the low bound of l2 or l4")


def test_a_box_where_each_condition_holds_somewhere_but_never_all_together():
    box = {"l1": (50, 200), "l2": (200, 210), "l3": (50, 300), "l4": (50, 300)}
    for c in ((1, -1, 1, -1), (1, -1, -1, 1), (-1, -1, 1, 1)):  # each margin alone: > 0 at a corner
        c = np.array(c, float)
        lo = np.array([b[0] for b in box.values()])
        hi = np.array([b[1] for b in box.values()])
        assert c @ np.where(c > 0, hi, lo) > 0
    with pytest.raises(ValueError, match=r"^bounds: no four-bar in the box meets the three conditions of Eq\. \(31\) "
                                         r"together .*the best compromise \(l1=200, l2=200, "):
        SPEC.check_box(box)


def test_rigid_reference_points_lie_on_their_links():
    x = np.array([285.0, 100.0, 250.0, 250.0])
    omega = 26.18
    t = np.linspace(0.0, 2 * np.pi / omega, 37)
    ref = SPEC.rigid(x, t, omega)
    l1, l2, l3, l4 = x * 1e-3
    B = 2 * ref["crank_midpoint"]
    C = ref["joint_C"]
    D = np.array([l1, 0.0])
    np.testing.assert_allclose(np.hypot(*B.T), l2, rtol=1e-12)  # O-B
    np.testing.assert_allclose(np.hypot(*(C - B).T), l3, rtol=1e-12)  # B-C
    np.testing.assert_allclose(np.hypot(*(C - D).T), l4, rtol=1e-12)  # D-C
    for key, (P, Q, L) in {"coupler_midpoint": (B, C, l3), "follower_midpoint": (D, C, l4)}.items():
        m = ref[key]
        np.testing.assert_allclose(np.hypot(*(m - P).T), L / 2, rtol=1e-12, err_msg=key)
        np.testing.assert_allclose(np.hypot(*(m - Q).T), L / 2, rtol=1e-12, err_msg=key)
    # the crank starts along +x (theta2 = omega t)
    np.testing.assert_allclose(B[0], [l2, 0.0], atol=1e-15)
