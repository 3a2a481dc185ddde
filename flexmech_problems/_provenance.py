"""Provenance: the versions of the software a result came from and the machine it ran on.

The one version capture of the package: results directories (``runs/``) and campaign stores
(``studies/``) both record what :func:`package_versions` and :func:`machine_info` return.
"""

from __future__ import annotations

import os
import platform
import socket
import sys
from functools import lru_cache
from importlib import metadata

__all__ = ["RUN_PACKAGES", "CAMPAIGN_PACKAGES", "machine_info", "package_versions"]

#: what a results directory records (the dependencies of the synthesis workflow)
RUN_PACKAGES = ("numpy", "scipy", "numba", "pymoo", "optuna", "matplotlib")
#: what a campaign records (its runs may go to Dask workers)
CAMPAIGN_PACKAGES = ("flexmech-problems", "numpy", "scipy", "numba", "pymoo", "matplotlib", "dask", "distributed")


@lru_cache(maxsize=None)
def _installed(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def package_versions(packages: tuple[str, ...] = CAMPAIGN_PACKAGES, *, missing: str | None = None) -> dict:
    """``{package: version}`` of ``packages`` (``missing`` for one not installed).

    This package's own version comes from its one source (``_version.py``), not from
    possibly stale install metadata.
    """
    from ._version import __version__

    out: dict[str, str | None] = {}
    for name in packages:
        v = __version__ if name == "flexmech-problems" else _installed(name)
        out[name] = missing if v is None else v
    return out


def machine_info() -> dict:
    """The machine and software a campaign ran on (for the store's sessions and the report)."""
    try:
        affinity = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        affinity = None
    return {
        "hostname": socket.gethostname(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or None,
        "python": sys.version.split()[0],
        "cpu_count": os.cpu_count(),
        "cpus_available": affinity,
        "versions": package_versions(),
    }
