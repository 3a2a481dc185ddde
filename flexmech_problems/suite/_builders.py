"""How each suite instance's problem is built (one function per kind; no state)."""

from __future__ import annotations

import numpy as np

from ..problems import SLIDER_CRANK_TARGET, SliderCrankMultiObjective, SliderCrankSynthesis, get_problem
from ..problems.four_bar import FOUR_BAR_TARGET, FourBarSynthesis
from ..problems.registry import PAPER_MODEL
from ..synthesis import Target
from ._tapered_problem import TaperedRodSynthesis

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

    from pymoo.core.problem import Problem

__all__ = ["paper", "design", "noisy", "outside", "model_mismatch", "four_bar_model_mismatch", "tapered",
           "three_errors", "NOISE_SEED", "OUTSIDE_DESIGN", "SC_PAPER"]

#: the paper's slider-crank model (``get_problem``'s): kinematic slider, linear, 2 elements
SC_PAPER: dict[str, Any] = dict(PAPER_MODEL, slider="kinematic")
_FB_PAPER: dict[str, Any] = dict(PAPER_MODEL)
#: seed of the noisy targets' Gaussian noise (numpy.random.default_rng), one per noise level
NOISE_SEED = 20261216
#: a reference design outside Table II's box: crank 90 mm (box 20-80) and a rod so thin
#: (0.8 mm; box 1-2 mm) that E h^2 / rho = 1.7e7 m^2/s^2 lies below the box's least, 2.2e7
OUTSIDE_DESIGN = np.array([90.0, 350.0, 2660.0, 71e9, 0.8, 24.0])


def paper(name: str) -> Problem:
    """A paper instance, exactly ``get_problem(name)``."""
    return get_problem(name)


def design(name: str) -> Problem:
    """A design problem of the well-posed design issue, continuous encoding of the material."""
    return get_problem(name)


def _noisy_target(level: float) -> Target:
    """Table I's responses (paper model) plus Gaussian noise of standard deviation ``level``
    times each response's range over the cycle, drawn with ``default_rng(NOISE_SEED + k)``."""
    clean = Target.from_design("slider-crank", SLIDER_CRANK_TARGET, **SC_PAPER)
    k = int(round(level * 1000))
    rng = np.random.default_rng(NOISE_SEED + k)
    noisy = {}
    # a fixed order of responses, so the noise is the same in every Python
    for key in sorted(clean.responses):
        v = np.asarray(clean.responses[key], dtype=float)
        noisy[key] = v + rng.normal(0.0, level * float(np.ptp(v)), size=v.shape)
    return Target.from_arrays(clean.t, "slider-crank", **noisy)


def noisy(level: float) -> Problem:
    """Eq. 29 against Table I responses with noise (``level``: noise std / response range)."""
    return SliderCrankSynthesis("combined", target=_noisy_target(level), **SC_PAPER)


def outside() -> Problem:
    """Eq. 29 against a reference design outside the box (:data:`OUTSIDE_DESIGN`)."""
    target = Target.from_design("slider-crank", OUTSIDE_DESIGN, **SC_PAPER)
    return SliderCrankSynthesis("combined", target=target, **SC_PAPER)


def _full_model_target() -> Target:
    """Table I simulated with the full model (elastic slider, geometric stiffness, rotating
    frame: the package's defaults) on 2 elements."""
    return Target.from_design("slider-crank", SLIDER_CRANK_TARGET)


def model_mismatch() -> Problem:
    """Eq. 29 against a full-model target, fitted with the paper's model."""
    return SliderCrankSynthesis("combined", target=_full_model_target(), **SC_PAPER)


def four_bar_model_mismatch() -> Problem:
    """The four-bar's combined synthesis against a full-model target (geometric stiffness, the
    rotating-frame term), fitted with the paper's linear model."""
    target = Target.from_design("four-bar", FOUR_BAR_TARGET)
    return FourBarSynthesis("combined", target=target, **_FB_PAPER)


def tapered(n_elements: int) -> Problem:
    """The tapered rod of ``n_elements`` elements (:class:`TaperedRodSynthesis`)."""
    return TaperedRodSynthesis(n_elements=n_elements)


def three_errors() -> Problem:
    """The three error terms as objectives against the full-model target (paper model): the
    model cannot match the three responses at once, so they conflict."""
    return SliderCrankMultiObjective(target=_full_model_target(), **SC_PAPER)
