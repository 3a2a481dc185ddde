"""Fused compiled error kernels: simulation and Eq. 24 errors in one pass, without the series.

The public face of the kernels (their modules are private, their callers in ``problems/`` use
this one): :func:`slider_crank_errors` gives the same validity, ratios and errors as
:func:`~flexmech_problems.simulate_slider_crank` followed by
:func:`~flexmech_problems.synthesis.error.normalized_rms`, to rounding; ``available()`` says
whether numba can compile them; ``FUSED_KEYS`` are the responses whose errors it computes.
"""

from ._fused_slider_crank import FUSED_KEYS, available, slider_crank_errors

__all__ = ["FUSED_KEYS", "available", "slider_crank_errors"]
