"""Deprecated name of :mod:`flexmech_problems.campaigns` (renamed in 0.2.0, removed in 0.3.0).

The campaign package was called ``flexmech_problems.studies``, like the repository's top-level
``studies/`` folder (campaign configurations, reports, notebooks). Importing it still works for
one release and warns: ``flexmech_problems.studies.X`` is the module
``flexmech_problems.campaigns.X`` and every name is that package's.
"""

from .._deprecation import renamed_module

renamed_module(__name__, "flexmech_problems.campaigns", since="0.2.0")

from .. import campaigns as _campaigns  # noqa: E402  (after the warning)

__all__ = list(_campaigns.__all__)


def __getattr__(name):
    return getattr(_campaigns, name)


def __dir__():
    return sorted(__all__)
