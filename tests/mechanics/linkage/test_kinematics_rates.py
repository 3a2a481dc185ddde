"""The linkage engine's closed-form velocities and accelerations against finite differences of
its own positions, on linkages where every term of the dyad formulas matters.

The paper's mechanisms leave terms of the dyad formulas at zero (a four-bar's second joint is a
ground pivot, so its acceleration is 0; a horizontal guide has u_y = 0), so a sign error in those
terms passes every four-bar and six-bar test. Here an RRR dyad hangs between two moving joints
(the crank pin B and the four-bar's joint C) and a slider runs on a guide inclined at 30
degrees; positions at t +- dt give central differences whose truncation error (~dt^2 times the
third derivative, dt = 1e-5 s at 40 rad/s) is ~1e-8 of each rate's scale.
"""

import numpy as np
import pytest

from flexmech_problems.mechanics.linkage import linkage_from_dict, linkage_kinematics
from flexmech_problems.mechanics.linkage._kinematics import resolve

SPEC = {
    "name": "rates-test",
    "variables": [{"name": n, "bounds": [50, 500]} for n in ("l1", "l2", "l3", "l4", "l5", "l6", "l7")],
    "grounds": [{"name": "O", "x": 0.0, "y": 0.0}, {"name": "D", "x": "l1", "y": 0.0},
                {"name": "G", "x": 40.0, "y": 150.0}],
    "crank": {"joint": "B", "pivot": "O", "length": "l2"},
    "dyads": [
        {"type": "RRR", "joint": "C", "first": "B", "second": "D", "first_length": "l3", "second_length": "l4",
         "first_link": "coupler", "second_link": "follower"},
        # a triangle on the coupler: both of its joints move
        {"type": "RRR", "joint": "E", "first": "C", "second": "B", "first_length": "l5", "second_length": "l6",
         "first_link": "link5", "second_link": "link6"},
        {"type": "RRP", "joint": "S", "first": "E", "length": "l7", "link": "slider_link", "guide": "G",
         "guide_angle": 30.0, "branch": "ahead", "slider_mass": 0.1},
    ],
}
X = np.array([[285.0, 100.0, 250.0, 250.0, 180.0, 200.0, 330.0],
              [250.0, 90.0, 260.0, 230.0, 150.0, 170.0, 360.0]])
OMEGA = 40.0
DT = 1e-5


@pytest.fixture(scope="module")
def runs():
    lk = linkage_from_dict(SPEC)
    geo = resolve(lk, X, {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    t = np.linspace(0.0, 2 * np.pi / OMEGA, 25)[:, None]
    return [linkage_kinematics(lk, geo, t + s * DT, OMEGA) for s in (-1.0, 0.0, 1.0)]


def _fd(minus, plus):
    return (np.asarray(plus) - np.asarray(minus)) / (2 * DT)


def _close(got, want):
    got, want = np.asarray(got), np.asarray(want)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * np.abs(want).max())


@pytest.mark.parametrize("joint", ["B", "C", "E", "S"])
def test_joint_rates_are_the_derivatives_of_the_positions(runs, joint):
    m, c, p = (r["joints"][joint] for r in runs)
    for k in (0, 1):
        _close(c["v"][k], _fd(m["p"][k], p["p"][k]))
        _close(c["a"][k], _fd(m["v"][k], p["v"][k]))


@pytest.mark.parametrize("link", ["coupler", "follower", "link5", "link6", "slider_link"])
def test_link_rates_are_the_derivatives_of_the_angles(runs, link):
    m, c, p = (r["links"][link] for r in runs)
    ang = [np.unwrap(np.arctan2(r["s"], r["c"]), axis=0) for r in (m, p)]
    _close(c["w"], _fd(*ang))
    _close(c["al"], _fd(m["w"], p["w"]))
    np.testing.assert_allclose(c["c"] ** 2 + c["s"] ** 2, 1.0, rtol=1e-12)


def test_the_crank_turns_at_the_constant_rate():
    # its own call, not the module fixture's: a mutation tool maps a fixture's calls to the first
    # test that builds it only
    lk = linkage_from_dict(SPEC)
    geo = resolve(lk, X, {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    crank = linkage_kinematics(lk, geo, np.linspace(0.0, 0.2, 9)[:, None], OMEGA)["links"][lk.crank.link]
    np.testing.assert_array_equal(crank["w"], np.full_like(crank["w"], OMEGA))
    np.testing.assert_array_equal(crank["al"], np.zeros_like(crank["w"]))


def test_slider_moves_along_its_inclined_guide(runs):
    m, c, p = (r["sliders"]["S"] for r in runs)
    ux, uy = np.cos(np.deg2rad(30.0)), np.sin(np.deg2rad(30.0))
    sj = runs[1]["joints"]["S"]["p"]
    # on the guide through G = (40, 150) mm at 30 degrees, at distance s from G
    np.testing.assert_allclose(sj[0], 0.040 + c["s"] * ux, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sj[1], 0.150 + c["s"] * uy, rtol=0, atol=1e-12)
    _close(c["sd"], _fd(m["s"], p["s"]))
    _close(c["sdd"], _fd(m["sd"], p["sd"]))
    # the slider link keeps its length
    e = runs[1]["joints"]["E"]["p"]
    np.testing.assert_allclose(np.hypot(sj[0] - e[0], sj[1] - e[1]), np.broadcast_to(X[:, 6] * 1e-3, sj[0].shape), rtol=1e-12)
