"""Configuration files: the keys a configuration may hold, reading TOML and writing it back."""

from __future__ import annotations

import numbers
import tomllib
from pathlib import Path

from ._parsing import InputError

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from typing import Any

__all__ = ["CONFIG_KEYS", "load_config", "to_toml"]


#: every key a configuration (TOML file or settings) may hold, with what it applies to
CONFIG_KEYS = {
    "mechanism": "all", "model": "all", "model_options": "all", "out": "all", "force": "all",
    "formats": "all", "quiet": "all",
    "design": "simulate",
    "synthesis": "synthesize", "algorithms": "synthesize",
    "algorithm": "pareto", "objectives": "pareto", "weighted_de": "pareto",
    "weights": "synthesize, pareto", "pop": "synthesize, pareto", "gens": "synthesize, pareto",
    "seed": "synthesize, pareto", "normalization": "synthesize, pareto", "target": "synthesize, pareto",
    "bounds": "synthesize, pareto", "report": "synthesize, pareto",
}
_INTERNAL_KEYS = ("command", "config_file")


def load_config(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a TOML configuration file.

    Parameters
    ----------
    path : str or Path
        A TOML file whose keys are those of :data:`CONFIG_KEYS` (the flags' long names with
        underscores; tables ``[model_options]``, ``[target]``, ``[bounds]``, ``[weights]``).
        A relative ``target.file`` is taken relative to the file's folder.

    Returns
    -------
    dict
        The settings, with ``config_file`` set to the file's absolute path.

    Raises
    ------
    InputError
        If the file cannot be read, is not valid TOML, or holds an unknown key.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(f"--config {path}: cannot read the file ({exc.strerror}); "
                         f"give the path of a TOML file") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"--config {path}: not valid TOML: {exc}") from None
    for key in data:
        if key not in CONFIG_KEYS:
            raise InputError(f"--config {path}: unknown key {key!r}; allowed keys: {', '.join(CONFIG_KEYS)}")
    for key in ("model_options", "target", "bounds"):
        if key in data and not isinstance(data[key], dict):
            raise InputError(f"--config {path}: {key} must be a table ([{key}]); got {data[key]!r}")
    target = data.get("target")
    if target:
        bad = [k for k in target if k not in ("file", "design")]
        if bad:
            raise InputError(f"--config {path}: unknown key {bad[0]!r} in [target]; "
                             f"use file = \"...\" or design = [...]")
        if target.get("file"):
            f = Path(str(target["file"])).expanduser()
            target["file"] = str(f if f.is_absolute() else (path.parent / f).resolve())
    data["config_file"] = str(path.resolve())
    return data


def to_toml(config: dict) -> str:
    """A configuration as a TOML document :func:`load_config` reads back (``force`` omitted)."""
    lines = [f"# flexmech {config.get('command', '')} configuration; rerun with",
             f"#   flexmech {config.get('command', 'synthesize')} --config config.toml --out NEW_DIR", ""]
    tables = []
    for key, value in config.items():
        if key in _INTERNAL_KEYS or key == "force" or value is None:
            continue
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    for key, table in tables:
        items = {k: v for k, v in table.items() if v is not None}
        if not items and key != "model_options":
            continue
        lines += ["", f"[{key}]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in items.items()]
    return "\n".join(lines) + "\n"


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} to TOML")
