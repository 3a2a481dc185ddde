"""A fixture helper: put the mechanism and problem registries back as they were, so a test that
registers a user's linkage leaves no trace in the tests after it."""

from __future__ import annotations

import contextlib

from flexmech_problems.mechanics import _registry as mechanisms
from flexmech_problems.problems import registry as problems


@contextlib.contextmanager
def registries_restored():
    """Snapshot the registries, run the body, restore them."""
    saved = (dict(mechanisms._REGISTRY), dict(mechanisms._ALIASES), dict(problems._REGISTRY),
             set(problems._PAPER), set(problems._FROM_FILES))
    try:
        yield
    finally:
        for target, value in zip((mechanisms._REGISTRY, mechanisms._ALIASES, problems._REGISTRY,
                                  problems._PAPER, problems._FROM_FILES), saved):
            target.clear()
            target.update(value)
