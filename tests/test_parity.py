"""Registry parity: every public call in ``tests/fixtures/parity.npz`` gives the same bits.

The fixture was written from main (f492506) before the mechanism registry, ``ModelOptions`` and
the workflow refactor; ``tests/fixtures/make_parity.py`` documents what it holds and regenerates
it. A change of any stored number fails here: a deliberate model change must regenerate the
fixture in its own commit and say why.

The bits hold under the rounding the fixture was made with (``tests/_rounding.py``: OpenBLAS's
kernels and numpy's SIMD dispatch depend on the CPU); under another, every number must agree to
``RTOL`` of its entry's largest value (JSON text entries number by number), and everything that
is not a float (masks, counts, shapes, keys) exactly.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import json

import numpy as np
import pytest

from tests._rounding import RTOL, fixture_rounding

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


def _close(a, b):
    """Equal to rounding: the same shape, kind and non-finite entries, the finite ones within
    RTOL of the entry's largest magnitude (complex entries by modulus of the difference)."""
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    fa, fb = np.isfinite(a), np.isfinite(b)
    if not (np.array_equal(fa, fb) and np.array_equal(a[~fa], b[~fb], equal_nan=True)):
        return False
    if not fa.any():
        return True
    scale = float(np.max(np.abs(a[fa]))) or 1.0
    return float(np.max(np.abs(a[fa] - b[fa]))) <= RTOL * scale


def _numbers(value, out):
    """The numbers of a parsed JSON value in order, and its structure with them taken out."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        out.append(float(value))
        return "#"
    if isinstance(value, list):
        return [_numbers(v, out) for v in value]
    return {k: _numbers(v, out) for k, v in value.items()}


def _same_text(a, b):
    """Two text entries equal, or (JSON) the same structure with numbers equal to rounding."""
    if np.array_equal(a, b):
        return True
    try:
        na, nb = [], []
        sa, sb = _numbers(json.loads(str(a)), na), _numbers(json.loads(str(b)), nb)
    except (ValueError, TypeError):
        return False
    return sa == sb and _close(np.array(na), np.array(nb))


def same(a, b, exact):
    """Whether a stored entry ``a`` and a recomputed ``b`` agree: bit for bit when ``exact``."""
    if a.dtype.kind in "fc":
        if exact:
            return a.shape == b.shape and a.dtype.kind == b.dtype.kind and np.array_equal(a, b, equal_nan=True)
        return _close(a, b)
    if a.dtype.kind == "U" and not exact:
        return a.shape == b.shape and all(_same_text(x, y) for x, y in zip(a.reshape(-1), b.reshape(-1)))
    return a.shape == b.shape and a.dtype.kind == b.dtype.kind and np.array_equal(a, b)


@pytest.mark.parametrize("group", ["sc", "fb", "fused", "problem", "target", "cli"])
def test_bit_identical(both, group):
    reference, now = both
    keys = [k for k in reference if k.split("/")[0] == group]
    assert keys, f"no stored entries for {group}"
    exact = fixture_rounding()
    differ = [k for k in keys if not same(reference[k], np.asarray(now.get(k)), exact)]
    how = "bit for bit" if exact else f"to {RTOL:g} (this machine rounds otherwise than the fixture's)"
    assert not differ, f"{len(differ)} of {len(keys)} entries changed ({how}), e.g. {differ[:5]}"


def test_the_rounding_comparison_tells_a_model_change_from_rounding():
    a = np.array([1.0, -2.0, np.nan, 3.0])
    assert same(a, a * (1 + 1e-14), exact=False)
    assert not same(a, a * (1 + 1e-14), exact=True)
    assert not same(a, a * (1 + 1e-8), exact=False)  # a model change is far above RTOL
    assert not same(a, np.array([1.0, -2.0, 0.0, 3.0]), exact=False)  # a NaN moved
    text = np.array('{"f": [0.1, 2.5], "unit": "Hz"}')
    assert same(text, np.array('{"f": [0.10000000000000002, 2.5], "unit": "Hz"}'), exact=False)
    assert not same(text, np.array('{"f": [0.1, 2.5], "unit": "s"}'), exact=False)
    assert not same(text, np.array('{"f": [0.1000001, 2.5], "unit": "Hz"}'), exact=False)
    assert not same(np.array([True, False]), np.array([True, True]), exact=False)
