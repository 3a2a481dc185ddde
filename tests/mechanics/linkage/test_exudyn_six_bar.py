"""The six-bar against Exudyn (geometrically exact ANCF cables, 32 per link, generalized-alpha,
dt = 2.5e-6 s; tests/data/exudyn_SB*.npz, made by ``make_exudyn_reference.py --six-bar``; its
16-vs-32-element self-convergence is 1e-4 or better on every channel used here).

Both codes start undeformed with zero damping. Eq. (24) measure over the 121 samples, 8 elements
per link (docs/linkages.md has every figure, the 2-element ones included). The midpoint paths and
the path of E meet the issue's 0.5 % and every midpoint deflection its 2 % (the closest, SB2's
link6 at 1.97 %: its first bending mode, 87.8 Hz, lies at twice the coupler's, 44.4 Hz, so the
coupler's chord shortening drives it near resonance, undamped); every documented value is pinned
so that a change to the model shows.
"""

from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.mechanics.linkage import simulate_six_bar

from ...conftest import nrmse

DATA = Path(__file__).resolve().parents[2] / "data"
RUN = dict(zeta=0.0, initial_state="undeformed", n_elements=8)
PATHS = ("crank_midpoint", "coupler_midpoint", "follower_midpoint", "link5_midpoint", "link6_midpoint",
         "joint_C", "joint_E")
# docs/linkages.md, 8 elements: the Eq. (24) error of each link's midpoint deflection
DOC = {
    "SB1": {"coupler": 4.24e-3, "follower": 4.28e-3, "link5": 5.11e-3, "link6": 3.63e-3},
    "SB2": {"coupler": 8.61e-3, "follower": 8.87e-3, "link5": 5.17e-3, "link6": 1.97e-2},
}


def _path_error(r, ref):
    return max(nrmse(r[:, 0], ref[:, 0]), nrmse(r[:, 1], ref[:, 1]))


@pytest.fixture(scope="module", params=["SB1", "SB2"])
def case(request):
    d = np.load(DATA / f"exudyn_{request.param}.npz")
    return request.param, d, simulate_six_bar(d["design"], **RUN)


def test_paths_within_half_a_percent(case):
    did, d, r = case
    assert r.valid
    for k in PATHS:
        assert _path_error(r[k], d[k]) < 5e-3, (did, k)


def test_midpoint_deflections(case):
    did, d, r = case
    for link, documented in DOC[did].items():
        k = f"{link}_midpoint_deflection"
        err = nrmse(r[k], d[k])
        assert err == pytest.approx(documented, rel=6e-3), (did, k)  # the table's 3 digits
        assert err < 2e-2, (did, k)


def test_joint_shortening_is_what_brings_the_hung_dyad_within_2_percent(case):
    # without the chord-shortening motion of the joints the joint paths are 19 to 43 times further
    # from the geometrically exact code, and the hung dyad's deflections miss 2 % (up to 5.1 %)
    did, d, r = case
    without = simulate_six_bar(d["design"], joint_shortening=False, **RUN)
    for k in ("joint_C", "joint_E"):
        assert _path_error(r[k], d[k]) < 0.2 * _path_error(without[k], d[k]), (did, k)
    for link in ("link5", "link6"):
        k = f"{link}_midpoint_deflection"
        assert nrmse(r[k], d[k]) < 0.4 * nrmse(without[k], d[k]), (did, k)


@pytest.mark.parametrize("did, documented", [("FB1", (3.40e-3, 2.63e-3)), ("FB2", (5.14e-3, 5.84e-3))])
def test_joint_shortening_on_the_four_bar(did, documented):
    # docs/linkages.md: the option brings the four-bar's followers closer to Exudyn too
    from flexmech_problems.mechanics.linkage import FOUR_BAR_LINKAGE, simulate_linkage

    d = np.load(DATA / f"exudyn_{did}.npz")
    r = simulate_linkage(FOUR_BAR_LINKAGE, d["design"], joint_shortening=True, **RUN)
    errs = [nrmse(r[f"{k}_midpoint_deflection"], d[f"{k}_midpoint_deflection"]) for k in ("coupler", "follower")]
    assert errs == pytest.approx(list(documented), rel=6e-3)
