"""The mechanism registry: :func:`get_mechanism`, :func:`list_mechanisms`, :func:`register_mechanism`.

Adding a mechanism is one module declaring its :class:`MechanismSpec` and one line below (or a
call to :func:`register_mechanism` from outside the package); see ``docs/architecture.md``.
"""

from __future__ import annotations

from ._spec import MechanismSpec

__all__ = ["MECHANISMS", "canonical_mechanism", "get_mechanism", "list_mechanisms", "register_mechanism"]

_REGISTRY: dict[str, MechanismSpec] = {}
_ALIASES: dict[str, str] = {}


def _key(name: str) -> str:
    return name.strip().lower().replace("_", "-").replace(" ", "-")


def register_mechanism(spec: MechanismSpec, *, replace: bool = False) -> MechanismSpec:
    """Add ``spec`` to the registry under ``spec.name`` and its aliases; returns it.

    A name or alias already taken raises ``ValueError`` unless ``replace`` (re-registering a
    user's linkage after editing it).
    """
    if not isinstance(spec, MechanismSpec):
        raise TypeError(f"register_mechanism takes a MechanismSpec; got {type(spec).__name__}")
    names = (spec.name,) + tuple(spec.aliases)
    if spec.name != _key(spec.name):
        raise ValueError(f"mechanism name {spec.name!r}: use lower case and hyphens, e.g. {_key(spec.name)!r}")
    taken = [n for n in names if _key(n) in _ALIASES and _ALIASES[_key(n)] != spec.name]
    if not replace and (spec.name in _REGISTRY or taken):
        raise ValueError(f"mechanism {spec.name!r}: the name or alias {(taken or [spec.name])[0]!r} is registered "
                         f"already; pass replace=True to replace it")
    _REGISTRY[spec.name] = spec
    for n in names:
        _ALIASES[_key(n)] = spec.name
    return spec


def canonical_mechanism(name: str) -> str:
    """The registry name of ``name`` or one of its aliases (case, ``_`` and spaces ignored).

    Raises ``ValueError`` naming the registered mechanisms.
    """
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"mechanism = {name!r}: name one of {', '.join(list_mechanisms())}")
    key = _ALIASES.get(_key(name))
    if key is None:
        raise ValueError(f"unknown mechanism {name!r}: choose {' or '.join(list_mechanisms())}")
    return key


def get_mechanism(name: str) -> MechanismSpec:
    """The declared :class:`MechanismSpec` of a registered mechanism (or an alias of one).

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> spec = fm.get_mechanism("slider-crank")
    >>> spec.variable_names
    ('l2', 'l3', 'rho', 'E', 'h', 'a')
    >>> spec.bounds["l2"]
    (20.0, 80.0)
    """
    return _REGISTRY[canonical_mechanism(name)]


def list_mechanisms() -> tuple[str, ...]:
    """Names of the registered mechanisms, built-in first, in registration order.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> fm.list_mechanisms()[:2]
    ('slider-crank', 'four-bar')
    """
    return tuple(_REGISTRY)


# -- the built-in mechanisms: one line each ----------------------------------------------------
from ._slider_crank_spec import SLIDER_CRANK  # noqa: E402  (after the registry functions it uses)
from ._four_bar_spec import FOUR_BAR  # noqa: E402
from ._six_bar_spec import SIX_BAR_MECHANISM  # noqa: E402

register_mechanism(SLIDER_CRANK)
register_mechanism(FOUR_BAR)
register_mechanism(SIX_BAR_MECHANISM)

#: the package's built-in mechanisms (the paper's two, then the six-bar); :func:`list_mechanisms`
#: also has those registered later
MECHANISMS = tuple(_REGISTRY)
