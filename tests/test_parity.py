"""Registry parity: every public call in ``tests/fixtures/parity.npz`` gives the same bits.

The fixture was written from main (f492506) before the mechanism registry, ``ModelOptions`` and
the workflow refactor; ``tests/fixtures/make_parity.py`` documents what it holds and regenerates
it. A change of any stored number fails here: a deliberate model change must regenerate the
fixture in its own commit and say why.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def _generator():
    spec = importlib.util.spec_from_file_location("_make_parity", FIXTURES / "make_parity.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def both():
    with np.load(FIXTURES / "parity.npz") as stored:
        reference = {k: stored[k] for k in stored.files}
    return reference, _generator().generate()


def test_same_entries(both):
    reference, now = both
    assert sorted(now) == sorted(reference)


@pytest.mark.parametrize("group", ["sc", "fb", "fused", "problem", "target", "cli"])
def test_bit_identical(both, group):
    reference, now = both
    keys = [k for k in reference if k.split("/")[0] == group]
    assert keys, f"no stored entries for {group}"
    differ = []
    for k in keys:
        a, b = reference[k], np.asarray(now.get(k))
        same = a.shape == b.shape and a.dtype.kind == b.dtype.kind and (
            np.array_equal(a, b, equal_nan=True) if a.dtype.kind in "fc" else np.array_equal(a, b))
        if not same:
            differ.append(k)
    assert not differ, f"{len(differ)} of {len(keys)} entries changed, e.g. {differ[:5]}"
