"""Which floating-point rounding this process runs with, for the tests that hold stored bits.

The package's results are reproducible bit for bit for one seed on one machine, but not across
machines: OpenBLAS picks its kernels by CPU at run time (``Haswell``, ``SkylakeX``, ``Zen``, ...,
each summing a small matrix product in its own order), numpy dispatches its vectorised ``sin``,
``exp``, ... by CPU (AVX2, AVX-512), and libm has CPU-specific variants. The stored pins
(``tests/fixtures/parity.npz``, ``tests/algorithms/test_pinned_runs.py``) were made under one of
these; on another the same code moves their numbers by rounding (measured on a Zen 5 machine,
whose OpenBLAS 0.3.31 runs the ``Haswell`` kernels where the fixture's ran ``SkylakeX``: every
stored entry within 3.9e-12 of its largest value, every pinned run's best within 4.3e-16; the
workplace's machines set ``OPENBLAS_CORETYPE=Haswell`` on some processors, where older OpenBLAS
builds compute wrong results, so CI may run either).

:func:`fingerprint` hashes the results of the operations the model's numbers pass through (small
matrix products, a symmetric and a generalised eigenproblem, Cholesky, solve, numpy's and libm's
transcendental functions) on fixed inputs; ``tests/fixtures/rounding.json`` holds the fingerprint
the fixtures were made under. Where they agree, the tests demand the same bits; elsewhere the
same numbers to :data:`RTOL` (rounding, far below any model change: a change of a model term
moves results by 1e-9 or more).

The fixtures were made where OpenBLAS runs its ``SkylakeX`` kernels (an AVX-512 machine whose
environment does not force another core): regenerate them there, and check with
``python -c "from tests._rounding import fingerprint; print(fingerprint())"`` from the
repository root that the fingerprint equals the stored one.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np
import scipy.linalg

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "rounding.json"

#: largest relative difference accepted from a stored number under another rounding (the
#: largest measured, 3.9e-12 of an entry's largest value, with a margin of 25)
RTOL = 1e-10


def fingerprint() -> str:
    """A short hash of this process's rounding of BLAS, LAPACK, numpy and libm operations."""
    rng = np.random.default_rng(20261224)
    parts = []
    for shape in ((4, 4), (6, 6), (123, 6), (12, 12), (2, 2)):
        a = rng.standard_normal(shape)
        b = rng.standard_normal((shape[1], shape[1]))
        parts.append(a @ b)
        parts.append(np.einsum("ij,jk->ik", a, b, optimize=True))
    s = rng.standard_normal((6, 6))
    s = s @ s.T + 6.0 * np.eye(6)
    m = rng.standard_normal((6, 6))
    m = m @ m.T + 6.0 * np.eye(6)
    vals, vecs = np.linalg.eigh(s)
    parts += [vals, np.abs(vecs), np.linalg.eigvalsh(s[:4, :4]),
              np.linalg.cholesky(s), np.linalg.solve(s, rng.standard_normal(6)), np.linalg.inv(s),
              scipy.linalg.eigh(s, m, eigvals_only=True)]
    x = rng.uniform(-3.0, 3.0, 4096)
    parts += [np.sin(x), np.cos(x), np.exp(x), np.sqrt(np.abs(x)), np.arctan2(x, x[::-1]),
              np.arccos(np.clip(x / 3.0, -1.0, 1.0)), np.exp(1j * x)]
    parts.append(np.array([f(v) for v in x[:256].tolist() for f in (math.sin, math.cos, math.exp)]))
    digest = hashlib.sha256()
    for p in parts:
        digest.update(np.ascontiguousarray(p).tobytes())
    return digest.hexdigest()[:16]


def stored_fingerprint() -> str:
    """The fingerprint the fixtures were made under (``tests/fixtures/rounding.json``)."""
    return json.loads(FIXTURE.read_text())["fingerprint"]


def fixture_rounding() -> bool:
    """True where this process rounds as the machine that made the fixtures did."""
    return fingerprint() == stored_fingerprint()
