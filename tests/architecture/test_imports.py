"""The package's shape, checked from its source with ``ast`` (nothing is imported):

* every subpackage imports only the layers allowed below it (``LAYERS``, the table of
  ``docs/architecture.md``);
* no subpackage imports another's private module (``pkg._module``) or private name;
* the module import graph has no cycle (imports inside functions count: a lazy import is still
  a dependency; imports under ``if TYPE_CHECKING`` do not).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ._imports import ROOT, imports, modules, resolve, subpackage

#: what each subpackage may import (besides itself, the root's own helper modules and ``data``);
#: the same table as docs/architecture.md ("Layers")
LAYERS = {
    "data": set(),
    "mechanics": set(),
    "synthesis": {"mechanics"},
    "problems": {"mechanics", "synthesis"},
    "algorithms": set(),
    "integrations": {"mechanics", "synthesis", "problems", "algorithms"},
    "plotting": {"mechanics", "synthesis"},
    "runs": {"mechanics", "synthesis", "problems", "algorithms", "plotting"},
    "suite": {"mechanics", "synthesis", "problems", "algorithms", "integrations"},
    "studies": {"campaigns"},  # the deprecated old name of campaigns: a forwarding shim
    "campaigns": {"mechanics", "synthesis", "problems", "algorithms", "plotting", "runs", "suite"},
    "gui": {"mechanics", "synthesis", "problems", "algorithms", "plotting", "runs"},
    "cli": {"mechanics", "synthesis", "problems", "algorithms", "plotting", "runs", "studies", "campaigns", "gui"},
}

MODULES = modules()
KNOWN = set(MODULES)


def _edges():
    out = []
    for mod, path in MODULES.items():
        for target, names, line, _top in imports(path):
            for dep in resolve(target, names, KNOWN):
                if dep != mod:
                    out.append((mod, dep, target, names, line))
    return out


EDGES = _edges()


def _private(module: str) -> bool:
    return any(part.startswith("_") and not part.startswith("__") for part in module.split(".")[2:])


def test_every_subpackage_has_a_layer():
    found = {subpackage(m) for m in MODULES} - {""}
    assert found <= set(LAYERS), f"add {sorted(found - set(LAYERS))} to LAYERS and docs/architecture.md"


def test_layers_import_only_downwards():
    bad = []
    for mod, dep, _t, _n, line in EDGES:
        a, b = subpackage(mod), subpackage(dep)
        if a and b and a != b and b != "data" and b not in LAYERS[a]:
            bad.append(f"{MODULES[mod].relative_to(ROOT.parent)}:{line} imports {dep} ({a} -> {b})")
    assert not bad, "imports against the layers:\n" + "\n".join(bad)


def test_no_package_imports_another_packages_private_module_or_name():
    bad = []
    for mod, dep, target, names, line in EDGES:
        a, b = subpackage(mod), subpackage(dep)
        if not b or a == b:
            continue
        where = f"{MODULES[mod].relative_to(ROOT.parent)}:{line}"
        if _private(dep):
            bad.append(f"{where} imports the private module {dep}")
        private_names = [n for n in names if n.startswith("_") and not n.startswith("__") and f"{target}.{n}" not in KNOWN]
        if private_names:
            bad.append(f"{where} imports the private names {private_names} from {target}")
    assert not bad, "reaching into another package's internals:\n" + "\n".join(bad)


def _cycles(edges):
    graph: dict[str, set[str]] = {}
    for mod, dep, *_ in edges:
        graph.setdefault(mod, set()).add(dep)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycles():
    # a package's __init__ importing its own modules is the facade, not a cycle: leave those out
    edges = [e for e in EDGES if not (MODULES[e[0]].name == "__init__.py" and e[1].startswith(e[0] + "."))
             and not (MODULES[e[1]].name == "__init__.py" and e[0].startswith(e[1] + "."))]
    assert _cycles(edges) == []


def test_the_checker_sees_a_cycle_and_a_private_import():
    # the checks above can fail: a made-up graph with both faults
    fake = [("flexmech_problems.runs.a", "flexmech_problems.runs.b"), ("flexmech_problems.runs.b", "flexmech_problems.runs.a")]
    assert _cycles(fake) == [["flexmech_problems.runs.a", "flexmech_problems.runs.b"]]
    assert _private("flexmech_problems.mechanics._checks") and not _private("flexmech_problems.mechanics.fused")


def test_the_docs_table_is_this_one():
    text = (ROOT.parent / "docs" / "architecture.md").read_text()
    for layer, allowed in LAYERS.items():
        if layer in ("studies", "data"):  # the deprecated alias of campaigns; package data (in the prose)
            continue
        m = re.search(rf"^\| `{layer}/` \|[^|]*\| ([^|]*) \|", text, flags=re.M)
        assert m, f"docs/architecture.md has no row for {layer}/"
        named = set(re.findall(r"`(\w+)`", m.group(1)))
        assert named == allowed, f"{layer}: docs say {sorted(named)}, the test allows {sorted(allowed)}"
