"""Fused compiled error kernels: simulation and Eq. 24 errors in one pass, without the series.

The public face of the kernels (their modules are private, their callers in ``problems/`` use
this one): :func:`slider_crank_errors` gives the same validity, ratios and errors as
:func:`~flexmech_problems.simulate_slider_crank` followed by
:func:`~flexmech_problems.synthesis.error.normalized_rms`, to rounding; ``available()`` says
whether numba can compile them; ``FUSED_KEYS`` are the responses whose errors it computes.
The four-bar's kernel: :func:`four_bar_errors` (as :func:`~flexmech_problems.simulate_four_bar`
then the errors), ``four_bar_kernel_options`` (the keyword options it takes, or None where the
numpy path must run), ``FOUR_BAR_FUSED_KEYS``.
"""

from ._fused_four_bar import FUSED_KEYS as FOUR_BAR_FUSED_KEYS
from ._fused_four_bar import available as four_bar_available
from ._fused_four_bar import four_bar_errors
from ._fused_four_bar import kernel_options as four_bar_kernel_options
from ._fused_slider_crank import FUSED_KEYS, available, slider_crank_errors

__all__ = ["FOUR_BAR_FUSED_KEYS", "FUSED_KEYS", "available", "four_bar_available", "four_bar_errors",
           "four_bar_kernel_options", "slider_crank_errors"]
