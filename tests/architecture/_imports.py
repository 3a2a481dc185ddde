"""The package's import graph, read with ``ast`` (no import runs): for the architecture tests."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2] / "flexmech_problems"
PACKAGE = "flexmech_problems"


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


class _Collector(ast.NodeVisitor):
    """Every import of a module: (target module, imported names, line, at module level)."""

    def __init__(self, module: str, is_package: bool) -> None:
        self.module, self.is_package = module, is_package
        self.found: list[tuple[str, tuple[str, ...], int, bool]] = []
        self.depth = 0

    def _base(self, level: int) -> str:
        parts = self.module.split(".")
        if not self.is_package:
            parts = parts[:-1]
        return ".".join(parts[: len(parts) - (level - 1)] if level > 1 else parts)

    def visit_If(self, node: ast.If) -> None:
        if _is_type_checking(node):  # annotations only: never imported at run time
            for n in node.orelse:
                self.visit(n)
            return
        self.generic_visit(node)

    def _scoped(self, node) -> None:
        self.depth += 1
        self.generic_visit(node)
        self.depth -= 1

    visit_FunctionDef = visit_AsyncFunctionDef = visit_Lambda = _scoped

    def visit_Import(self, node: ast.Import) -> None:
        for a in node.names:
            self.found.append((a.name, (), node.lineno, self.depth == 0))

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        target = node.module or ""
        if node.level:
            base = self._base(node.level)
            target = f"{base}.{target}" if target else base
        self.found.append((target, tuple(a.name for a in node.names), node.lineno, self.depth == 0))


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def imports(path: Path) -> list[tuple[str, tuple[str, ...], int, bool]]:
    """Imports of one file: (absolute target module, names, line, module level)."""
    c = _Collector(module_name(path), path.name == "__init__.py")
    c.visit(ast.parse(path.read_text(), str(path)))
    return c.found


def resolve(target: str, names: tuple[str, ...], known: set[str]) -> list[str]:
    """The package modules an import loads: ``from a import b`` is module ``a.b`` when that is
    a module, else module ``a``."""
    if not target.startswith(PACKAGE):
        return []
    out = []
    for n in names:
        if f"{target}.{n}" in known:
            out.append(f"{target}.{n}")
    if not names or len(out) < len(names):
        out.append(target)
    return [m for m in out if m in known]


def subpackage(module: str) -> str:
    """``mechanics`` for ``flexmech_problems.mechanics._spec``; ``""`` for the root's own modules."""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and (ROOT / parts[1]).is_dir()) else ""
