"""The rigid-mechanism reference of the figures, the campaign histograms' fits, notebook PNGs."""

import re
from pathlib import Path

import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.runs import model_options_for
from flexmech_problems.runs._report import rigid_responses

ROOT = Path(__file__).resolve().parents[2]


def _design(names, values, units):
    return {n: {"value": v, "unit": u} for n, v, u in zip(names, values, units)}


def test_rigid_slider_crank_is_the_kinematic_sliders_response():
    """The paper's model has a kinematic slider: its slider response *is* the rigid one."""
    x = [50, 350, 2660, 71e9, 1.5, 24]
    r = fm.simulate_slider_crank(x, **model_options_for("slider-crank", "paper"))
    rigid = rigid_responses("slider-crank", _design(fm.SLIDER_CRANK_VARIABLES, x, fm.SLIDER_CRANK_UNITS), r.t)
    np.testing.assert_allclose(rigid["slider_velocity"], r["slider_velocity"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(rigid["slider_acceleration"], r["slider_acceleration"], rtol=1e-12, atol=1e-10)


@pytest.mark.filterwarnings("ignore::flexmech_problems.ImplausibleInputWarning")  # stiffened on purpose
def test_rigid_limit_of_the_flexible_models():
    """E x 1e4 with the full model: the elastic responses approach the closed-form rigid ones."""
    sc = [50, 350, 2660, 71e13, 1.5, 24]
    r = fm.simulate_slider_crank(sc)
    rigid = rigid_responses("slider-crank", _design(fm.SLIDER_CRANK_VARIABLES, sc, fm.SLIDER_CRANK_UNITS), r.t)
    amp = np.abs(rigid["slider_acceleration"]).max()
    assert np.abs(r["slider_acceleration"] - rigid["slider_acceleration"]).max() < 1e-3 * amp
    fb = [285, 100, 250, 250]
    f = fm.simulate_four_bar(fb, E=71e13)
    rigid = rigid_responses("four-bar", _design(fm.FOUR_BAR_VARIABLES, fb, fm.FOUR_BAR_UNITS), f.t)
    for key in ("crank_midpoint", "coupler_midpoint", "follower_midpoint", "joint_C"):
        # mm-scale paths: agree to a micrometre in the stiff limit
        assert np.abs(f[key] - rigid[key]).max() < 1e-6, key


def test_simulate_and_synthesis_figures_carry_the_rigid_reference(sim_run, synth_run):
    from flexmech_problems.runs import load_results, results_figures

    figs = results_figures(sim_run.dir)
    assert [t.get_text() for t in figs["responses"].legends[0].get_texts()] == ["rigid mechanism (same design)"]
    figs = results_figures(synth_run.dir, load_results(synth_run.dir))
    labels = [t.get_text() for t in figs["velocity"].legends[0].get_texts()]
    assert "rigid mechanism (target design)" in labels
    assert figs["error_evolution"].axes[0].get_xlabel() == "evaluations"  # equal budgets: x = evaluations


def test_histogram_fit_is_not_drawn_below_zero(tmp_path):
    pytest.importorskip("scipy")
    from flexmech_problems.campaigns.figures import histogram_figure

    values = [1e-4, 2e-4, 3e-4, 5e-3, 6e-3]  # mu - 3 sigma < 0
    mu, sigma = float(np.mean(values)), float(np.std(values))
    cells = {"DE": {"n": 5, "values": values, "mu": mu, "sigma": sigma}}
    captured = {}
    import flexmech_problems.campaigns.figures as figures

    real = figures._figure

    def spy(w, h):
        captured["fig"] = real(w, h)
        return captured["fig"]

    figures._figure = spy
    try:
        histogram_figure("p", cells, tmp_path / "h.png")
    finally:
        figures._figure = real
    ax = captured["fig"].axes[0]
    (fit,) = ax.get_lines()
    assert fit.get_xdata().min() >= 0 and ax.get_xlim()[0] >= 0
    assert mu - 3 * sigma < 0  # the case that used to be drawn at negative errors


def test_notebook_figures_are_saved_at_150_dpi_or_more():
    sources = sorted((ROOT / "studies" / "notebooks").glob("0*.py"))
    assert sources
    for src in sources:
        dpis = [int(d) for d in re.findall(r"savefig\(.*dpi=(\d+)", src.read_text())]
        assert dpis and min(dpis) >= 150, (src.name, dpis)
