"""Renaming a public name without breaking its users: the deprecation policy, as code.

The policy (``docs/releases.md``): a public name that is renamed or moved keeps working, under
its old name, for one minor release, and every use of the old name emits a
``DeprecationWarning`` that names the new one and the release that removes the old one. A name
deprecated in ``0.2.0`` works through ``0.2.*`` and disappears in ``0.3.0``; after 1.0 the same
rule holds (deprecated in ``1.4.0``, removed in ``1.5.0`` at the earliest) and a removal is listed
under "Removed" in ``CHANGELOG.md``.

Two helpers, one per kind of name:

- :func:`renamed_attributes` builds a module-level ``__getattr__`` (PEP 562) that serves old
  names of anything (functions, classes, constants) and warns on each access; it chains to an
  existing ``__getattr__`` through ``fallback``.
- :func:`deprecated_alias` wraps a function under its old name; the warning comes at each call.

Every deprecation is recorded in :data:`DEPRECATIONS` when its module is imported, so a test can
fail once the package reaches a removal version with the alias still in place.

Examples
--------
In ``flexmech_problems/integrations/optuna.py``, after renaming ``create_study`` to
``create_optuna_study`` in release 0.2.0::

    from .._deprecation import renamed_attributes

    __getattr__ = renamed_attributes(__name__, {"create_study": "create_optuna_study"},
                                     since="0.2.0", fallback=_lazy_getattr)

or, for a function only::

    create_study = deprecated_alias(create_optuna_study, old_name="create_study", since="0.2.0")
"""

from __future__ import annotations

import functools
import re
import sys
import warnings
from dataclasses import dataclass

__all__ = ["DEPRECATIONS", "Deprecation", "deprecated_alias", "removal_version", "renamed_attributes", "renamed_module"]

_VERSION = re.compile(r"^(\d+)\.(\d+)\.(\d+)$")


@dataclass(frozen=True)
class Deprecation:
    """One deprecated public name: ``module.old_name`` now lives at ``module.new_name``.

    ``since``: the release that renamed it (``"X.Y.Z"``); ``removed_in``: the release that
    removes the old name (the next minor release, :func:`removal_version`).
    """

    module: str
    old_name: str
    new_name: str
    since: str
    removed_in: str

    def message(self) -> str:
        """The warning's text: what is deprecated, since when, what replaces it, when it goes."""
        return (f"{self.module}.{self.old_name} is deprecated since flexmech-problems {self.since} and will be "
                f"removed in {self.removed_in}; use {self.module}.{self.new_name} instead")


#: Every deprecation declared by an imported module, in declaration order.
DEPRECATIONS: list[Deprecation] = []


def removal_version(since: str) -> str:
    """The release that removes a name deprecated in ``since``: the next minor release.

    Parameters
    ----------
    since : str
        A release ``"X.Y.Z"`` (three non-negative integers).

    Returns
    -------
    str
        ``"X.(Y+1).0"``.

    Examples
    --------
    >>> removal_version("0.2.0")
    '0.3.0'
    >>> removal_version("1.4.2")
    '1.5.0'
    """
    m = _VERSION.match(str(since))
    if m is None:
        raise ValueError(f"since must be a release 'X.Y.Z' (three integers); got {since!r}")
    major, minor, _ = (int(g) for g in m.groups())
    return f"{major}.{minor + 1}.0"


def _record(module, old_name, new_name, since):
    dep = Deprecation(module=module, old_name=old_name, new_name=new_name, since=str(since),
                      removed_in=removal_version(since))
    if dep not in DEPRECATIONS:  # a module imported twice (reload) declares its names once
        DEPRECATIONS.append(dep)
    return dep


def renamed_attributes(module, renamed, *, since, fallback=None):
    """A module-level ``__getattr__`` serving the old names of renamed attributes, with a warning.

    Parameters
    ----------
    module : str
        The module's ``__name__``; the new names are looked up in it when an old name is used.
    renamed : dict of str to str
        ``{old name: new name}``; both in ``module``.
    since : str
        The release that renamed them, ``"X.Y.Z"``; they go in :func:`removal_version` ``(since)``.
    fallback : callable, optional
        The module's previous ``__getattr__`` (e.g. a lazy import), called for every other name;
        without it other names raise ``AttributeError`` as usual.

    Returns
    -------
    callable
        ``__getattr__(name)``: assign it to the module's ``__getattr__``.

    Examples
    --------
    >>> __getattr__ = renamed_attributes(__name__, {"old_name": "new_name"}, since="0.2.0")  # doctest: +SKIP
    """
    if not isinstance(renamed, dict) or not renamed:
        raise ValueError(f"renamed must be a non-empty dict {{old name: new name}}; got {renamed!r}")
    records = {old: _record(module, old, new, since) for old, new in renamed.items()}

    def __getattr__(name):
        dep = records.get(name)
        if dep is None:
            if fallback is not None:
                return fallback(name)
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        # stacklevel 2: the warning points at the line that used the old name
        warnings.warn(dep.message(), DeprecationWarning, stacklevel=2)
        return getattr(sys.modules[module], dep.new_name)

    return __getattr__


def deprecated_alias(func, *, old_name, since, module=None):
    """``func`` under its old name: calling the alias warns, then calls ``func``.

    Parameters
    ----------
    func : callable
        The renamed function (its new name is ``func.__name__``).
    old_name : str
        The name users called it by.
    since : str
        The release that renamed it, ``"X.Y.Z"``.
    module : str, optional
        The module both names live in (default ``func.__module__``).

    Returns
    -------
    callable
        A wrapper with ``func``'s signature and a docstring saying what replaces it.

    Examples
    --------
    >>> def new_name(x):
    ...     return 2 * x
    >>> old_name = deprecated_alias(new_name, old_name="old_name", since="0.2.0")
    >>> old_name(3)  # doctest: +SKIP
    6
    """
    dep = _record(module or func.__module__, old_name, func.__name__, since)

    @functools.wraps(func)
    def alias(*args, **kwargs):
        warnings.warn(dep.message(), DeprecationWarning, stacklevel=2)
        return func(*args, **kwargs)

    alias.__name__ = alias.__qualname__ = old_name
    alias.__doc__ = f"Deprecated alias of :func:`{func.__name__}` (removed in {dep.removed_in}).\n\n" + (
        func.__doc__ or "")
    return alias


class _ModuleAlias:
    """Import hook serving ``old.sub`` as the already-imported module ``new.sub`` (one object,
    so classes and isinstance checks are shared); ``get_code`` lets ``python -m old.sub`` run."""

    def __init__(self, old, new):
        self.old, self.new = old, new

    def _target(self, fullname):
        return self.new + fullname[len(self.old):]

    def find_spec(self, fullname, path=None, target=None):
        if not fullname.startswith(self.old + "."):
            return None
        import importlib.util

        real = importlib.util.find_spec(self._target(fullname))
        if real is None:
            return None
        return importlib.util.spec_from_loader(fullname, self, origin=real.origin)

    def create_module(self, spec):
        import importlib

        return importlib.import_module(self._target(spec.name))

    def exec_module(self, module):
        pass  # the module ran already, under its new name

    def get_code(self, fullname):
        import importlib.util

        return importlib.util.find_spec(self._target(fullname)).loader.get_code(self._target(fullname))


def renamed_module(old, new, *, since):
    """Keep the package ``old`` importable after its move to ``new``, for one release.

    Call it from the old package's ``__init__.py``: importing ``old`` warns (``DeprecationWarning``
    naming ``new`` and the removal release), and every submodule ``old.x`` is the module
    ``new.x`` itself. Give the old package a module ``__getattr__`` that forwards to ``new`` for
    its names. Returns the :class:`Deprecation` record.

    Examples
    --------
    In ``flexmech_problems/studies/__init__.py``, after moving the campaign code to
    ``flexmech_problems.campaigns``::

        renamed_module(__name__, "flexmech_problems.campaigns", since="0.2.0")
    """
    parent, _, old_name = old.rpartition(".")
    new_parent, _, new_name = new.rpartition(".")
    dep = _record(parent or old, old_name, new_name if new_parent == parent else new, since)
    if not any(isinstance(f, _ModuleAlias) and f.old == old for f in sys.meta_path):
        # last, so that the old package's own files (its __init__, __main__) are found first
        sys.meta_path.append(_ModuleAlias(old, new))
    warnings.warn(dep.message(), DeprecationWarning, stacklevel=3)
    return dep
