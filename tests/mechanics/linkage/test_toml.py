"""TOML linkages: the example files, errors that name the key, and the CLI end to end."""

import json
from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.mechanics.linkage import SIX_BAR, linkage_from_dict, linkage_spec, load_linkage, simulate_linkage
from flexmech_problems.mechanics.linkage.six_bar import EXAMPLE

from ...cli.conftest import run_cli

ROOT = Path(__file__).resolve().parents[3]
LINKAGES = ROOT / "studies" / "linkages"


def test_six_bar_file_is_the_six_bar():
    lk = load_linkage(LINKAGES / "six_bar.toml")
    assert [(v.name, v.kind, v.bounds) for v in lk.variables] == [(v.name, v.kind, v.bounds) for v in SIX_BAR.variables]
    assert lk.dyads == SIX_BAR.dyads and lk.crank == SIX_BAR.crank and lk.grounds == SIX_BAR.grounds
    assert lk.joint_shortening and lk.reference_designs == SIX_BAR.reference_designs
    a, b = simulate_linkage(lk, EXAMPLE), simulate_linkage(SIX_BAR, EXAMPLE)
    for k in ("joint_E", "link6_midpoint_deflection", "coupler_axial_force"):
        np.testing.assert_array_equal(a[k], b[k])


def test_user_linkage_with_a_slider_and_a_rigid_link():
    lk = load_linkage(LINKAGES / "four_bar_slider.toml")
    spec = linkage_spec(lk)
    x = spec.reference_designs["example"]
    r = spec.simulate(x)
    assert r.valid, r.reason
    assert "follower_midpoint_deflection" not in r  # the follower is rigid
    assert r["S_position"].shape == (121,)
    # the slider stays on its guide y = 350 mm
    np.testing.assert_allclose(r["joint_S"][:, 1], 0.35, atol=1e-12)
    # a lighter slider link is a different design
    assert not np.allclose(simulate_linkage(lk, x, rho=1000.0)["S_acceleration"], r["S_acceleration"])
    assert set(n for n, _, _ in spec.responses) == set(r) - {"t", "valid", "reason", "design"}


BASE = {
    "name": "t",
    "variables": [{"name": "l2"}],
    "grounds": [{"name": "O", "x": 0.0, "y": 0.0}, {"name": "D", "x": 285.0, "y": 0.0}],
    "crank": {"joint": "B", "pivot": "O", "length": "l2"},
    "dyads": [{"type": "RRR", "joint": "C", "first": "B", "second": "D", "first_length": 250.0,
               "second_length": 250.0, "first_link": "coupler", "second_link": "follower"}],
}


def _with(path, value):
    import copy

    data = copy.deepcopy(BASE)
    node = data
    for p in path[:-1]:
        node = node[p]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@pytest.mark.parametrize("path, value, words", [
    (("colour",), "red", "colour = 'red' is not allowed: unknown key"),
    (("dyads",), KeyError, "the key 'dyads' is missing"),
    (("dyads", 0, "type"), "RPR", "dyads[0].type = 'RPR' is not allowed: 'RRR' or 'RRP'"),
    (("dyads", 0, "branch"), "up", "branch = 'up' must be 'left' or 'right'"),
    (("dyads", 0, "first_length"), -5.0, "first_length = -5.0 must be > 0"),
    (("dyads", 0, "first"), "Q", "first = 'Q' is no joint placed before it"),
    (("dyads", 0, "second_length"), "l9", "second_length = 'l9' names no design variable"),
    (("dyads", 0, "speed"), 3, "dyads[0].speed = 3 is not allowed: unknown key"),
    (("crank", "pivot"), "B", "crank pivot = 'B' is no ground pivot"),
    (("variables", 0, "kind"), "angle", "variables[0].kind = 'angle' is not allowed: one of length"),
    (("variables", 0, "bounds"), [5], "variables[0].bounds = [5] is not allowed: two numbers"),
    (("grounds", 1, "x"), True, "grounds[1].x = True is not allowed"),
])
def test_errors_name_key_value_and_what_is_allowed(path, value, words):
    with pytest.raises(ValueError) as exc:
        linkage_from_dict(_with(path, value), source="my.toml")
    assert str(exc.value).startswith("my.toml: ")
    assert words in str(exc.value), str(exc.value)


def test_file_errors(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        load_linkage(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [")
    with pytest.raises(ValueError, match="is not valid TOML"):
        load_linkage(bad)


def test_cli_simulates_a_user_toml_linkage_end_to_end(tmp_path):
    out = tmp_path / "sim"
    rc, stdout, err = run_cli("simulate", "--mechanism", LINKAGES / "four_bar_slider.toml", "--design", "l5=320",
                              "--n-elements", "4", "--out", out)
    assert rc == 0, err
    assert "four-bar-slider" in stdout and "valid: yes" in stdout and "slider_link_midpoint_deflection" in stdout
    doc = json.loads((out / "results.json").read_text())
    # the command line's default model is the paper's, as for the built-in mechanisms
    assert doc["model"] == "paper" and doc["model_options"]["geometric_stiffness"] is False
    assert doc["design"]["l5"] == 320.0 and doc["model_options"]["n_elements"] == 4 and doc["valid"]
    header = (out / "responses.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "t [s]" and "S_velocity [m/s]" in header and "joint_S_x [m]" in header
    rows = (out / "responses.csv").read_text().splitlines()
    assert len(rows) == 122


@pytest.mark.parametrize("argv, words", [
    (("--design", "l9=3"), "'l9' is no variable of 'four-bar-slider'"),
    (("--design", "1", "2"), "2 values given; 'four-bar-slider' has 5"),
    (("--design", "285", "100", "250", "250", "100"), "valid: no"),
])
def test_cli_bad_designs(argv, words):
    rc, stdout, err = run_cli("simulate", "--mechanism", LINKAGES / "four_bar_slider.toml", *argv)
    if words.startswith("valid"):
        assert rc == 0 and words in stdout and "the slider cannot follow" in stdout
    else:
        assert rc == 2 and words in err and len(err.strip().splitlines()) == 1


def test_cli_full_model_and_comma_separated_design():
    rc, stdout, err = run_cli("simulate", "--mechanism", LINKAGES / "six_bar.toml", "--model", "full",
                              "--design", "285,100,250,250,230,240,100,400")
    assert rc == 0, err
    assert "model: full (defaults)" in stdout and "l5 = 230 mm" in stdout and "link6_bending_frequencies" in stdout


def test_cli_bad_file(tmp_path):
    p = tmp_path / "l.toml"
    p.write_text('name = "x"\n')
    rc, _, err = run_cli("simulate", "--mechanism", p)
    assert rc == 2 and "the key 'variables' is missing" in err


@pytest.mark.parametrize("slider", ["kinematic", "elastic"])
def test_user_linkage_rigid_limit_against_closed_form(slider):
    # E x 1e6 (the follower is rigid already): the slider rides on the circle intersection of
    # the four-bar and a link of length l5 from C to the guide y = 350 mm, written here apart
    from flexmech_problems.mechanics import ImplausibleInputWarning

    lk = load_linkage(LINKAGES / "four_bar_slider.toml")
    x = np.array([285, 100, 250, 250, 300.0])
    with pytest.warns(ImplausibleInputWarning):
        r = simulate_linkage(lk, x, E=71e15, slider=slider)
    assert r.valid, r.reason

    def slider_x(t):
        l1, l2, l3, l4, l5 = x * 1e-3
        th = 26.18 * t
        b = l2 * np.stack([np.cos(th), np.sin(th)], -1)
        d = np.array([l1, 0.0]) - b
        dist = np.linalg.norm(d, axis=-1)[:, None]
        u = d / dist
        xa = (dist**2 + l3**2 - l4**2) / (2 * dist)
        c = b + xa * u + np.sqrt(l3**2 - xa**2) * np.stack([-u[:, 1], u[:, 0]], -1)
        return c[:, 0] + np.sqrt(l5**2 - (0.35 - c[:, 1]) ** 2)

    t, h = r["t"], 1e-5
    pos = slider_x(t)
    vel = (slider_x(t + h) - slider_x(t - h)) / (2 * h)
    acc = (slider_x(t + h) - 2 * pos + slider_x(t - h)) / h**2
    assert np.abs(r["S_position"] - pos).max() < 1e-6 * np.ptp(pos)
    assert np.abs(r["S_velocity"] - vel).max() < 1e-6 * np.ptp(vel)
    assert np.abs(r["S_acceleration"] - acc).max() < 1e-4 * np.ptp(acc)  # the difference quotient's error
