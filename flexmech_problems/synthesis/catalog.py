"""Which responses each synthesis compares: names, engine keys, units and labels (read from each
mechanism's :class:`~flexmech_problems.MechanismSpec`)."""

from __future__ import annotations

from dataclasses import dataclass

from ..mechanics import MECHANISMS, get_mechanism, list_mechanisms

__all__ = ["ResponseSpec", "SLIDER_CRANK_RESPONSES", "FOUR_BAR_RESPONSES", "responses_of", "MECHANISMS"]


@dataclass(frozen=True)
class ResponseSpec:
    """One synthesisable response.

    ``key`` is the engine's response name, ``unit`` its SI unit, ``path`` whether it is a planar
    path (two columns, x and y) and ``label`` a human-readable name (used in plots and tables).
    """

    name: str
    key: str
    unit: str
    label: str
    path: bool = False


def _catalog(spec) -> dict[str, ResponseSpec]:
    return {t.name: ResponseSpec(t.name, t.key, spec.response(t.key).unit, t.label, spec.response(t.key).shape == "path")
            for t in spec.terms}


def responses_of(mechanism: str) -> dict[str, ResponseSpec]:
    """The response catalogue of a registered mechanism (``"slider-crank"``, ``"four-bar"``, ...),
    built from its :class:`~flexmech_problems.MechanismSpec` terms, in the combined synthesis's order."""
    try:
        spec = get_mechanism(mechanism)
    except ValueError:
        raise ValueError(f"mechanism must be one of {list_mechanisms()}; got {mechanism!r}") from None
    if spec.name != mechanism:  # aliases are for the command line; the layers use registry names
        raise ValueError(f"mechanism must be one of {list_mechanisms()}; got {mechanism!r}")
    return _catalog(spec)


SLIDER_CRANK_RESPONSES = responses_of("slider-crank")
FOUR_BAR_RESPONSES = responses_of("four-bar")
