"""Every public name is annotated and documented: introspection over the ``__all__`` of each public
module (the typed public API, shipped with ``py.typed``; ``tests/test_typing.py`` runs mypy on it).

A public function or method (one defined by this package: inherited pymoo or optunahub methods
are theirs) must annotate every parameter and its return, and have a docstring; a public class
must have a docstring (its ``__init__`` is documented there, numpydoc style, but annotated too).
"""

from __future__ import annotations

import importlib
import inspect
from pathlib import Path

import pytest

import flexmech_problems

ROOT = Path(__file__).resolve().parents[1]

PUBLIC_MODULES = [
    "flexmech_problems",
    "flexmech_problems.mechanics",
    "flexmech_problems.mechanics.linkage",
    "flexmech_problems.synthesis",
    "flexmech_problems.problems",
    "flexmech_problems.algorithms",
    "flexmech_problems.integrations.optuna",
    "flexmech_problems.runs",
    "flexmech_problems.plotting",
    "flexmech_problems.gui",
    "flexmech_problems.campaigns",
    "flexmech_problems.cli",
    "flexmech_problems.data",
]
# names of flexmech_problems.gui that need the optional `gui` extra (Dash) to be imported
GUI_PAGE = {"Gui", "create_app", "serve"}


def _callable_problems(func, where: str, *, method: bool) -> list[str]:
    """What ``func`` lacks: annotations of some parameters or of the return, a docstring."""
    sig = inspect.signature(func)
    params = list(sig.parameters.values())
    if method and params and params[0].name in ("self", "cls"):
        params = params[1:]
    missing = [p.name for p in params if p.annotation is inspect.Parameter.empty]
    if sig.return_annotation is inspect.Signature.empty:
        missing.append("return")
    out = [f"{where}: no annotation for {', '.join(missing)}"] if missing else []
    if not (func.__doc__ or "").strip() and not where.endswith(".__init__"):
        out.append(f"{where}: no docstring")
    return out


def _class_problems(cls, where: str) -> list[str]:
    out = [] if (cls.__doc__ or "").strip() else [f"{where}: no docstring"]
    seen = set()
    for klass in cls.__mro__:
        if not klass.__module__.startswith("flexmech_problems"):
            continue  # pymoo's, optunahub's, object's: not ours to annotate
        for name, value in vars(klass).items():
            if name in seen or (name.startswith("_") and name not in ("__init__", "__call__")):
                continue
            seen.add(name)
            if isinstance(value, (staticmethod, classmethod)):
                func, method = value.__func__, isinstance(value, classmethod)
            elif isinstance(value, property):
                func, method = value.fget, True
            elif inspect.isfunction(value):
                func, method = value, True
            else:
                continue  # class attributes and constants
            if name == "__init__" and func.__module__ != klass.__module__:
                continue  # generated (dataclasses): annotated from the fields
            out += _callable_problems(func, f"{where}.{name}", method=method)
    return out


def public_problems(module_name: str) -> list[str]:
    """Every shortcoming of the public names of ``module_name`` (an empty list when none)."""
    module = importlib.import_module(module_name)
    out = []
    for name in module.__all__:
        if module_name == "flexmech_problems.gui" and name in GUI_PAGE:
            pytest.importorskip("dash")
        obj = getattr(module, name)
        where = f"{module_name}.{name}"
        if inspect.ismodule(obj):
            continue
        if inspect.isclass(obj):
            out += _class_problems(obj, where)
        elif inspect.isfunction(obj) or inspect.isbuiltin(obj) or inspect.ismethod(obj):
            out += _callable_problems(obj, where, method=inspect.ismethod(obj))
    return out


@pytest.mark.parametrize("module_name", PUBLIC_MODULES)
def test_every_public_name_is_annotated_and_documented(module_name):
    assert public_problems(module_name) == []


def test_the_check_finds_an_unannotated_or_undocumented_name(monkeypatch):
    # the test above can fail: a public function without annotations and docstring, and a class
    # whose method lacks its return annotation, are both reported
    import flexmech_problems.synthesis as synthesis

    def bare(x, y=1):
        return x

    class Thing:
        """Documented."""

        def size(self, n: int):
            """Documented, but the return is not annotated."""
            return n

    Thing.__module__ = bare.__module__ = "flexmech_problems.synthesis"
    monkeypatch.setattr(synthesis, "bare", bare, raising=False)
    monkeypatch.setattr(synthesis, "Thing", Thing, raising=False)
    monkeypatch.setattr(synthesis, "__all__", [*synthesis.__all__, "bare", "Thing"])
    assert public_problems("flexmech_problems.synthesis") == [
        "flexmech_problems.synthesis.bare: no annotation for x, y, return",
        "flexmech_problems.synthesis.bare: no docstring",
        "flexmech_problems.synthesis.Thing.size: no annotation for return",
    ]


def test_the_package_ships_py_typed_and_the_listed_modules_are_all_with_an_all():
    assert (Path(flexmech_problems.__file__).parent / "py.typed").is_file()
    # every public (non-underscore) subpackage with an __all__ is in PUBLIC_MODULES
    pkg = ROOT / "flexmech_problems"
    found = {"flexmech_problems"}
    for init in pkg.rglob("__init__.py"):
        rel = init.parent.relative_to(ROOT)
        if any(part.startswith("_") for part in rel.parts) or "__all__" not in init.read_text():
            continue
        found.add(".".join(rel.parts))
    found.add("flexmech_problems.integrations.optuna")  # a module, the optuna bridge's facade
    # flexmech_problems.studies: the deprecated old name of campaigns (a forwarding shim)
    assert found - {"flexmech_problems.integrations", "flexmech_problems.studies"} == set(PUBLIC_MODULES)
