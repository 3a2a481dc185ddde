"""Campaigns, and the re-evaluation of the paper's reported designs (issue 7).

(Called ``flexmech_problems.studies`` up to 0.1; that name still imports, with a
``DeprecationWarning``, for one release.)

* :mod:`.paper_rows` -- our errors of the designs printed in Tables AII-AV;
* :class:`Campaign` -- problems x algorithms x seeds at per-algorithm budgets, run serially, on
  local processes or on a Dask cluster into a :class:`ResultStore` (SQLite), with statistics
  (:mod:`.stats`), figures (:mod:`.figures`) and a markdown report (:func:`write_report`);
* :func:`campaign_main` -- the ``flexmech campaign`` / ``python -m flexmech_problems.campaigns``
  command line.

Names are imported lazily, so ``python -m flexmech_problems.campaigns.paper_rows`` runs clean.
"""

_LAZY = {
    "PAPER_ROW_TABLES": "paper_rows",
    "paper_row_errors": "paper_rows",
    "Campaign": "campaign",
    "CampaignConfigError": "campaign",
    "CampaignExistsError": "campaign",
    "CampaignResult": "campaign",
    "machine_info": "campaign",
    "PRESETS": "presets",
    "ResultStore": "store",
    "RunSpec": "runner",
    "BestSoFar": "runner",
    "run_one": "runner",
    "campaign_statistics": "stats",
    "holm": "stats",
    "write_report": "report",
    "campaign_main": "cli",
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
