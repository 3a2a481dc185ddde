"""A linkage as a MechanismSpec (linkage_mechanism): what it declares is what its simulator
returns, its margins are its assembly check, its rigid reference is its rigid limit, and a
user's linkage registers as a mechanism with problems."""

from pathlib import Path

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics import ModelOptions, get_mechanism, list_mechanisms
from flexmech_problems.mechanics.linkage import (
    SIX_BAR,
    linkage_margins,
    linkage_mechanism,
    linkage_terms,
    load_linkage,
)
from flexmech_problems.problems import LinkageSynthesis, register_linkage

from ..._registries import registries_restored


@pytest.fixture(autouse=True)
def _leave_the_registries_as_found():
    # the tests here register a user's linkage: the tests after them see the registries unchanged
    with registries_restored():
        yield


LINKAGES = Path(__file__).resolve().parents[3] / "studies" / "linkages"
USER = load_linkage(LINKAGES / "four_bar_slider.toml")


def test_a_user_linkage_spec_declares_what_its_simulator_returns():
    spec = linkage_mechanism(USER)
    x = spec.reference_design()
    assert spec.name == "four-bar-slider" and spec.default_design_name == "example" and spec.n_var == 5
    assert "slider" in spec.options  # it has an RRP dyad
    r = spec.simulate(x, ModelOptions.preset("paper"))
    assert r.valid
    got = {k for k in r.keys() if k not in ("t", "valid", "reason", "design")}
    assert got == {i.key for i in spec.responses}
    n_t = r.t.size
    for info in spec.responses:
        expected = {"series": (n_t,), "path": (n_t, 2), "per-design": ()}.get(info.shape)
        if expected is not None:
            assert np.shape(r[info.key]) == expected, info.key
    # every term by default in the combined synthesis, weight 1 (Eq. 30)
    assert set(spec.weights.values()) == {1.0}
    assert "joint_s_path" in spec.term_names and "slider_link_deflection" in spec.term_names
    assert "follower_deflection" not in spec.term_names  # the follower is rigid in this file


def test_rigid_reference_is_the_rigid_limit():
    spec = linkage_mechanism(USER)
    x = spec.reference_design()
    t = fm.default_time_grid()
    with pytest.warns(fm.mechanics.ImplausibleInputWarning):  # E x 1e6 on purpose
        r = spec.simulate(x, ModelOptions.preset("paper"), E=71e15)
    ref = spec.rigid(x, t, 26.18)
    for key in ("joint_S", "joint_C", "coupler_midpoint", "slider_link_midpoint"):
        span = np.ptp(ref[key], axis=0).max()
        assert np.abs(r[key] - ref[key]).max() < 1e-6 * span, key


def test_margins_are_the_assembly_check():
    spec = linkage_mechanism(USER)
    lo = np.array([b[0] for b in spec.bounds.values()])
    hi = np.array([b[1] for b in spec.bounds.values()])
    X = lo + (hi - lo) * np.random.default_rng(1).random((300, 5))
    ok, reason = spec.assembles(X)
    g = linkage_margins(USER, X)
    assert 0 < ok.mean() < 1  # both kinds drawn
    assert np.array_equal(g.max(axis=1) <= 0, ok)
    assert all(reason[~ok])


def test_spec_errors_name_the_fix():
    bare = load_linkage(LINKAGES / "four_bar_slider.toml")
    import dataclasses

    with pytest.raises(ValueError, match="has no reference design"):
        linkage_mechanism(dataclasses.replace(bare, reference_designs={}))
    with pytest.raises(ValueError, match="combined: \\['nope'\\] chosen"):
        linkage_mechanism(USER, combined=["nope"])
    with pytest.raises(ValueError, match="'q' is no variable"):
        linkage_mechanism(USER, bounds={"q": (1, 2)})
    spec = linkage_mechanism(USER)
    with pytest.raises(ValueError, match="none of 512 designs drawn in the box assembles"):
        spec.check_box({**spec.bounds, "l5": (1.0, 2.0)})
    spec.check_box(spec.bounds)  # the file's box assembles: no error
    six = linkage_mechanism(load_linkage(LINKAGES / "six_bar.toml"), name="six-bar-file")
    with pytest.raises(ValueError, match="no box for l5, l6, x6, y6"):
        six.check_box(six.bounds)
    assert [t.name for t in linkage_terms(SIX_BAR)] == list(get_mechanism("six-bar").term_names)


def test_register_linkage_reaches_problems_and_targets():
    name = register_linkage(LINKAGES / "four_bar_slider.toml")
    assert name in list_mechanisms() and register_linkage(USER) == name  # registered again: replaced
    p = fm.get_problem(f"{name}-joint-s-path")
    assert isinstance(p, LinkageSynthesis) and p.n_obj == 1 and p.weights == {"joint_s_path": 1.0}
    F = p.evaluate(p.target.design[None, :], return_values_of=["F"])
    assert F[0, 0] == 0.0
    # a coordinate's bounds may be negative, a length's may not
    from flexmech_problems.mechanics.linkage import linkage_from_dict  # noqa: F401  (public)
    with pytest.raises(ValueError, match="bounds\\['l1'\\] = \\(-1, 300\\) mm: both must be finite and low > 0"):
        fm.get_problem(f"{name}-combined", bounds={"l1": (-1, 300)})
    six = fm.get_problem("six-bar-combined", bounds={"x6": (-50, 200)})
    assert six.xl[6] == -50.0
    with pytest.raises(ValueError, match="'six-bar' is a registered mechanism already"):
        register_linkage(LINKAGES / "six_bar.toml")
