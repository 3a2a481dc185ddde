"""The linkage layer's documented contracts that other tests leave unchecked (the mutation run
found them): user bounds and variable descriptions reach the declared mechanism, a box that
cannot assemble names its most frequent reason, TOML errors name the key, link sections are
read from the file, and the six-bar simulator's arguments reach the engine."""

import copy
from pathlib import Path

import numpy as np
import pytest

from flexmech_problems.mechanics.linkage import linkage_from_dict, linkage_mechanism, load_linkage, simulate_six_bar
from flexmech_problems.mechanics.linkage._kinematics import resolve

LINKAGES = Path(__file__).resolve().parents[3] / "studies" / "linkages"
USER = load_linkage(LINKAGES / "four_bar_slider.toml")


def _data():
    import tomllib

    return tomllib.loads((LINKAGES / "four_bar_slider.toml").read_text(encoding="utf-8"))


def test_user_bounds_and_descriptions_reach_the_mechanism():
    spec = linkage_mechanism(USER, bounds={"l5": (210, 390)})
    assert spec.bounds["l5"] == (210.0, 390.0)
    assert spec.bounds["l1"] == (100.0, 300.0)
    desc = {v.name: v.description for v in spec.variables}
    assert desc["l5"] == "slider link C-S"  # the file's description
    assert desc["l1"] == "length"  # none given: the variable's kind


def test_a_box_that_never_assembles_names_its_most_frequent_reason():
    spec = linkage_mechanism(USER)
    with pytest.raises(ValueError) as info:
        spec.check_box({**spec.bounds, "l5": (1.0, 2.0)})
    msg = str(info.value)
    assert msg.startswith("bounds: none of 512 designs drawn in the box assembles the four-bar-slider (")
    assert "% because dyad 'S': slider_link is not longer than the largest distance of C from the guide" in msg


def test_toml_errors_name_the_key():
    bad = _data()
    bad["dyads"] = {"type": "RRR"}
    with pytest.raises(ValueError, match=r"^linkage: dyads = \{'type': 'RRR'\} is not allowed: an array of tables"):
        linkage_from_dict(bad)
    bad = _data()
    bad["dyads"][1]["slider_mass"] = "heavy"
    with pytest.raises(ValueError, match=r"^linkage: dyads\[1\]\.slider_mass = .*heavy.* is not allowed: a number \(kg\)$"):
        linkage_from_dict(bad)
    bad = _data()
    bad["grounds"] = []
    with pytest.raises(ValueError, match=r"at least one ground pivot is needed \(the crank's\)"):
        linkage_from_dict(bad)


def test_link_sections_are_read_from_the_file():
    data = _data()
    lk = linkage_from_dict(data)
    geo = resolve(lk, np.array([data["designs"]["example"]], float), {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    # the follower declares steel, 6 x 24 mm; the coupler takes the options
    np.testing.assert_array_equal(geo["props"]["follower"][0], [7850.0, 200e9, 6.0, 24.0])
    np.testing.assert_array_equal(geo["props"]["coupler"][0], [2660.0, 71e9, 1.5, 24.0])
    data = copy.deepcopy(data)
    data["links"][0]["a"] = 30.0
    geo = resolve(linkage_from_dict(data), np.array([data["designs"]["example"]], float),
                  {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0})
    assert geo["props"]["follower"][0, 3] == 30.0


def test_six_bar_simulator_passes_its_grid_and_defaults_to_two_elements():
    from flexmech_problems.mechanics.linkage.six_bar import EXAMPLE as x

    t = np.linspace(0.0, 0.24, 31)
    r = simulate_six_bar(np.atleast_2d(x), t)
    np.testing.assert_array_equal(r["t"], t)
    assert r["joint_E"].shape == (1, 31, 2)
    two = simulate_six_bar(np.atleast_2d(x), t, n_elements=2)
    for k in ("coupler_midpoint_deflection", "link6_midpoint_deflection"):
        np.testing.assert_array_equal(r[k], two[k])
    three = simulate_six_bar(np.atleast_2d(x), t, n_elements=3)
    assert not np.array_equal(r["coupler_midpoint_deflection"], three["coupler_midpoint_deflection"])


def test_more_toml_errors_name_the_key_and_the_file(tmp_path):
    cases = [
        (("links", 0, "rho"), float("inf"), r"links\[0\]\.rho = .* is not allowed: a finite number"),
        (("links", 0, "a"), True, r"links\[0\]\.a = .* is not allowed: a number"),
        (("links", 0, "flexible"), "yes", r"links\[0\]\.flexible = .*yes.* is not allowed: true or false$"),
        (("grounds", 2, "y"), [1, 2], r"grounds\[2\]\.y = \[1, 2\] is not allowed: a number"),
        (("crank", "length"), None, r"crank\.length = .* is not allowed: a number"),
    ]
    for path, value, pattern in cases:
        data = _data()
        node = data
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        with pytest.raises(ValueError, match=pattern):
            linkage_from_dict(data)
    data = _data()
    data["variables"] = []
    with pytest.raises(ValueError, match=r"^linkage: variables = \[\] is not allowed: a non-empty array of tables"):
        linkage_from_dict(data)
    # a file's errors start with its path
    bad = tmp_path / "bad.toml"
    bad.write_text((LINKAGES / "four_bar_slider.toml").read_text(encoding="utf-8").replace('name = "l5"', 'name = 5'),
                   encoding="utf-8")
    with pytest.raises(ValueError, match=rf"^{str(bad)!s}: variables\[4\]\.name = 5 is not allowed: a non-empty string$"):
        load_linkage(bad)


def test_file_options_and_the_declared_defaults():
    data = _data()
    assert linkage_from_dict(data).joint_force_correction is True
    data["joint_force_correction"] = False
    assert linkage_from_dict(data).joint_force_correction is False
    spec = linkage_mechanism(USER)
    assert {k: spec.parameters[k] for k in ("rho", "E", "h", "a")} == {"rho": 2660.0, "E": 71e9, "h": 1.5, "a": 24.0}
    assert spec.plot_panels[0].label == "paths" and spec.plot_panels[0].unit == "m"


def test_a_linkage_without_a_flexible_link_is_refused():
    data = _data()
    data["links"] = [{"name": n, "flexible": False} for n in ("coupler", "follower", "slider_link")]
    with pytest.raises(ValueError, match=r"^linkage: linkage 'four-bar-slider': every dyad link is rigid \(coupler, "
                                         r"follower, slider_link\); at least one must be flexible"):
        linkage_from_dict(data)
