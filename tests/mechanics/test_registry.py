"""The mechanism registry and ModelOptions: declared specs agree with the simulators and the
paper's data, and every upper layer picks a newly registered mechanism up from its spec."""

from __future__ import annotations

import dataclasses
import inspect
import json
from importlib import resources

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.mechanics import ModelOptions, get_mechanism, list_mechanisms, register_mechanism

TABLES = json.loads(resources.files("flexmech_problems.data").joinpath("paper_tables.json").read_text())


def test_the_paper_mechanisms_are_registered_with_their_aliases():
    assert list_mechanisms()[:2] == ("slider-crank", "four-bar")
    assert get_mechanism("Slider_Crank").name == "slider-crank"
    assert get_mechanism("4bar").name == "four-bar"
    with pytest.raises(ValueError, match="unknown mechanism 'six-bar-x'.*slider-crank or four-bar"):
        get_mechanism("six-bar-x")


@pytest.mark.parametrize("name", ["slider-crank", "four-bar", "six-bar"])
@pytest.mark.parametrize("preset", ["full", "paper"])
def test_declared_responses_are_what_the_simulator_returns(name, preset):
    spec = get_mechanism(name)
    r = spec.simulate(spec.reference_design(), ModelOptions.preset(preset))
    got = {k for k in r.keys() if k not in ("t", "valid", "reason", "design")}
    assert got == {x.key for x in spec.responses}
    n_t = r.t.size
    for info in spec.responses:
        shape = np.shape(r[info.key])
        expected = {"series": (n_t,), "path": (n_t, 2), "per-design": ()}.get(info.shape)
        if expected is not None:
            assert shape == expected, info.key
        else:
            assert len(shape) == 1 and shape[0] >= 1, info.key  # (n_modes,)


def test_reference_designs_and_bounds_come_from_the_paper_tables():
    sc, fb = TABLES["table_I_target"]["slider_crank"], TABLES["table_I_target"]["four_bar"]
    spec = get_mechanism("slider-crank")
    # Table I prints the rod as 1.2 x 30 mm (area 0.36e-4 m^2); the target uses 1.5 x 24 mm, the same area
    assert spec.reference_design("table_I_as_printed").tolist() == [sc[k] for k in spec.variable_names]
    design = spec.reference_design()
    assert design.tolist() == [sc["l2"], sc["l3"], sc["rho"], sc["E"], 1.5, 24.0]
    assert design[4] * design[5] * 1e-6 == pytest.approx(sc["rod_area_m2"])
    assert get_mechanism("four-bar").reference_design().tolist() == [fb[k] for k in ("l1", "l2", "l3", "l4")]
    for name, key in (("slider-crank", "table_II_bounds_slider_crank"), ("four-bar", "table_III_bounds_four_bar")):
        assert get_mechanism(name).bounds == {k: tuple(map(float, v)) for k, v in TABLES[key].items()}
    w = TABLES["weights_combined_slider_crank"]
    assert dict(spec.weights) == {"displacement": w["alpha_displacement"], "velocity": w["beta_velocity"],
                                  "acceleration": w["gamma_acceleration"]}
    # and the problems' constants are the spec's
    assert np.array_equal(fm.problems.SLIDER_CRANK_TARGET, design)
    assert np.array_equal(fm.problems.FOUR_BAR_TARGET, get_mechanism("four-bar").reference_design())
    assert fm.PAPER_WEIGHTS == dict(spec.weights)


@pytest.mark.parametrize("name", ["slider-crank", "four-bar", "six-bar"])
def test_model_option_defaults_are_the_simulators(name):
    spec = get_mechanism(name)
    sig = inspect.signature(spec.simulator).parameters
    defaults = ModelOptions.defaults()
    for option in spec.options:
        assert sig[option].default == defaults[option], option
    for parameter, value in spec.parameters.items():
        assert sig[parameter].default == value, parameter
    accepted = {n for n, p in sig.items() if p.kind is p.KEYWORD_ONLY} - {"options"}
    assert accepted == set(spec.options) | set(spec.parameters)


@pytest.mark.parametrize("name", ["slider-crank", "four-bar", "six-bar"])
def test_options_object_gives_the_keywords_bits(name):
    spec = get_mechanism(name)
    X = np.array([spec.reference_design(), spec.reference_design() * 1.02])
    opts = ModelOptions(n_elements=3, zeta=0.05, initial_state="undeformed", slider="kinematic", omega=20.0)
    a = spec.simulator(X, options=opts)
    b = spec.simulator(X, **opts.as_dict(spec.options))
    for k in a.keys():
        va, vb = np.asarray(a[k]), np.asarray(b[k])
        assert np.array_equal(va, vb, equal_nan=va.dtype.kind == "f"), k


def test_options_and_disagreeing_keywords_are_refused():
    x = get_mechanism("slider-crank").reference_design()
    with pytest.raises(TypeError, match="either as options=.*n_elements=4"):
        fm.simulate_slider_crank(x, n_elements=4, options=ModelOptions(n_elements=3))
    with pytest.raises(TypeError, match="options must be a ModelOptions; got dict"):
        fm.simulate_four_bar([285, 100, 250, 250], options={"zeta": 0.1})
    # a keyword equal to the object's value is not a disagreement
    fm.simulate_slider_crank(x, zeta=0.05, options=ModelOptions(zeta=0.05))


@pytest.mark.parametrize("kw, match", [
    ({"zeta": 1.5}, r"zeta \(-\) must be finite and in \[0, 1\); got 1.5"),
    ({"n_elements": 1}, r"n_elements must be an integer in \[2, 64\]; got 1"),
    ({"n_elements": 2.5}, r"n_elements must be an integer in \[2, 64\]; got 2.5"),
    ({"slider": "rigid"}, r"slider must be one of 'elastic', 'kinematic'; got 'rigid'"),
    ({"initial_state": "hot"}, r"initial_state must be one of 'quasi-static', 'undeformed'; got 'hot'"),
    ({"geometric_stiffness": 1}, r"geometric_stiffness must be True or False; got 1"),
    ({"omega": -1.0}, r"omega \(rad/s\) must be finite and > 0; got -1.0"),
    ({"max_step": 0.0}, r"max_step \(s\) must be finite and > 0; got 0.0"),
    ({"slider_mass": -1}, r"slider_mass \(kg\) must be finite and in \[0, 1e\+06\); got -1"),
])
def test_bad_options_name_the_parameter_and_its_range(kw, match):
    with pytest.raises(ValueError, match=match):
        ModelOptions(**kw)


def test_options_are_frozen_and_presets_are_the_papers():
    o = ModelOptions()
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.zeta = 0.1  # type: ignore[misc]
    paper = ModelOptions.preset("paper")
    for name in ("slider-crank", "four-bar"):
        problem = fm.get_problem(f"{name}-combined")
        assert {k: getattr(paper, k) for k in problem.model_options} == problem.model_options
    with pytest.raises(ValueError, match="model preset = 'linear'"):
        ModelOptions.preset("linear")
    with pytest.raises(TypeError, match=r"unknown model options \['rho'\]"):
        ModelOptions.from_mapping({"rho": 2700})


def test_problems_and_targets_take_an_options_object():
    paper = ModelOptions.preset("paper")
    for name in ("slider-crank-combined", "four-bar-combined"):
        X = np.array([fm.get_problem(name).xl * 0.5 + fm.get_problem(name).xu * 0.5])
        a = fm.get_problem(name).evaluate(X, return_as_dictionary=True)
        b = fm.get_problem(name, options=paper).evaluate(X, return_as_dictionary=True)
        assert np.array_equal(a["F"], b["F"]) and np.array_equal(a["G"], b["G"])
    x = get_mechanism("four-bar").reference_design()
    t1 = fm.Target.from_design("four-bar", x, options=paper)
    t2 = fm.Target.from_design("four-bar", x, **paper.as_dict(get_mechanism("four-bar").options))
    assert all(np.array_equal(t1.responses[k], t2.responses[k]) for k in t1.responses)
    with pytest.raises(TypeError, match="either as options="):
        fm.Target.from_design("four-bar", x, options=paper, zeta=0.1)


@pytest.fixture
def toy_bar(monkeypatch):
    """The four-bar re-registered as ``"toy-bar"``: a new mechanism is one spec and one line."""
    from flexmech_problems.mechanics import _registry

    monkeypatch.setattr(_registry, "_REGISTRY", dict(_registry._REGISTRY))
    monkeypatch.setattr(_registry, "_ALIASES", dict(_registry._ALIASES))
    spec = dataclasses.replace(get_mechanism("four-bar"), name="toy-bar", title="toy bar", aliases=("toybar",))
    return register_mechanism(spec)


def test_a_registered_mechanism_reaches_every_layer(toy_bar):
    from flexmech_problems.plotting import simulation_figure
    from flexmech_problems.runs import make_config, mechanism_info, validate_results
    from flexmech_problems.synthesis import responses_of

    assert "toy-bar" in list_mechanisms() and get_mechanism("TOYBAR") is toy_bar
    assert list(responses_of("toy-bar")) == list(toy_bar.term_names)
    tg = fm.Target.from_design("toy-bar", toy_bar.reference_design())
    assert tg.mechanism == "toy-bar" and set(tg.available) == set(toy_bar.term_names)
    info = mechanism_info("toybar")
    assert info["variables"] == ("l1", "l2", "l3", "l4") and info["bounds"] == toy_bar.bounds
    cfg = make_config("simulate", {"mechanism": "toy-bar"})
    assert cfg["mechanism"] == "toy-bar" and cfg["design"] == toy_bar.reference_design().tolist()
    r = toy_bar.simulate(toy_bar.reference_design())
    fig = simulation_figure("toy-bar", r.t, dict(r.items()))
    assert len(fig.axes) == len(toy_bar.plot_panels)
    errs = validate_results({"kind": "simulation", "mechanism": "toy-bar"})
    assert not any("$.mechanism" in e for e in errs)
    with pytest.raises(ValueError, match="registered already"):
        register_mechanism(toy_bar)


def test_a_spec_that_breaks_the_contract_is_refused():
    spec = get_mechanism("four-bar")
    with pytest.raises(ValueError, match=r"responses \['no_such_key'\] are used but not declared"):
        dataclasses.replace(spec, terms=spec.terms + (fm.mechanics.SynthesisTerm("x", "no_such_key", "x"),))
    with pytest.raises(ValueError, match="weights"):
        dataclasses.replace(spec, weights={"crank_path": 1.0})
    with pytest.raises(ValueError, match="not ModelOptions fields"):
        dataclasses.replace(spec, options=("zeta", "rho"))
    with pytest.raises(ValueError, match="at least one design"):
        dataclasses.replace(spec, reference_designs={})
    # without Table I (a linkage's), the first reference design is the default target
    other = dataclasses.replace(spec, reference_designs={"other": (1.0, 2.0, 3.0, 4.0), "b": (2.0, 2.0, 3.0, 4.0)})
    assert other.default_design_name == "other" and other.reference_design().tolist() == [1.0, 2.0, 3.0, 4.0]
    with pytest.raises(ValueError, match="lower case and hyphens"):
        register_mechanism(dataclasses.replace(spec, name="Toy_Bar"))
