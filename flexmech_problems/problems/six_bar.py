"""Six-bar syntheses (the path of E and the four links' midpoint deflections, summed as in
Eq. 30) as vectorised pymoo problems: :class:`LinkageSynthesis` on the registered ``"six-bar"``."""

from __future__ import annotations

from ..mechanics import get_mechanism
from .linkage import LinkageMultiObjective, LinkageSynthesis

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    from typing import Any

    import numpy.typing as npt

    from .._typing import Bounds
    from ..synthesis import Target

__all__ = ["SixBarSynthesis", "SixBarMultiObjective", "SIX_BAR_TARGET"]

#: the six-bar's example design (mm), its default target (the paper has no six-bar)
SIX_BAR_TARGET = get_mechanism("six-bar").reference_design()


class SixBarSynthesis(LinkageSynthesis):
    """Flexible six-bar synthesis as a single-objective pymoo problem.

    Parameters
    ----------
    synthesis : str
        ``"combined"``: the sum, weight 1 each as Eq. (30) does for the four-bar, of the errors
        (Eq. 24) of the path of E (``joint_e_path``, x and y) and of the midpoint deflections of
        the four flexible links (``coupler_deflection``, ``follower_deflection``,
        ``link5_deflection``, ``link6_deflection``); or any one term of
        ``get_mechanism("six-bar").term_names`` (also the links' midpoint paths and the path of C).
    target, weights, bounds, normalization, t, **model_options
        As for :class:`LinkageSynthesis`; ``model_options`` go to :func:`simulate_six_bar`. The
        default box is ``mechanics.SIX_BAR_BOUNDS`` (mm; ours, the paper has none: 84 % of it
        assembles).

    Notes
    -----
    Constraints (``G <= 0``): ``l2 < l1``, the four-bar's crank-rocker conditions (Eq. 31 as
    reach and fold margins of dyad C), ``|l5 - l6| < |C - F| < l5 + l6`` over the whole turn (dyad
    E), each normalised by the links' sum; with geometric stiffness the largest link buckling
    ratio minus 1; the model validity.

    Examples
    --------
    >>> from flexmech_problems import get_problem
    >>> p = get_problem("six-bar-combined")
    >>> p.n_var, p.n_obj, p.constraint_names[-1]
    (8, 1, 'model validity')
    >>> float(p.evaluate(p.target.design[None, :], return_values_of=["F"])[0, 0])
    0.0
    """

    def __init__(self, synthesis: str = "combined", *, target: Target | None = None,
                 weights: Mapping[str, float] | None = None, bounds: Bounds | None = None,
                 normalization: str = "candidate", t: npt.ArrayLike | None = None, **model_options: Any) -> None:
        super().__init__("six-bar", synthesis, target=target, weights=weights, bounds=bounds,
                         normalization=normalization, t=t, **model_options)


class SixBarMultiObjective(LinkageMultiObjective):
    """The six-bar synthesis with the terms as separate objectives (default: the five of the
    combined synthesis, see :class:`SixBarSynthesis`).

    Parameters
    ----------
    objectives : sequence of str, optional
        At least two distinct terms of ``get_mechanism("six-bar").term_names``.
    target, bounds, normalization, t, **model_options
        As for :class:`SixBarSynthesis`.
    """

    def __init__(self, objectives: Iterable[str] | None = None, *, target: Target | None = None,
                 bounds: Bounds | None = None, normalization: str = "candidate", t: npt.ArrayLike | None = None,
                 **model_options: Any) -> None:
        super().__init__("six-bar", objectives, target=target, bounds=bounds, normalization=normalization, t=t,
                         **model_options)
