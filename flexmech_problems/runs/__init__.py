"""The synthesis workflow behind the ``flexmech`` command, as a Python API (the paper's CADMS).

``run_synthesis``, ``run_pareto`` and ``simulate_design`` run what the commands run and return a
``RunResults``; ``write_results`` writes a results directory atomically (``results.json``,
``data/``, ``figures/``, reports); ``make_report`` regenerates figures and reports from one;
configurations (``make_config``, ``load_config``) are checked before anything runs, and every
input problem raises :class:`InputError` (a ``ValueError``) with one line saying what is wrong
and how to fix it. The command line (``flexmech_problems.cli``) only parses flags and prints.

Examples
--------
>>> from flexmech_problems.runs import run_synthesis, format_summary
>>> res = run_synthesis(mechanism="slider-crank", synthesis="velocity", algorithms="DE", pop=8, gens=3)
>>> "DE" in format_summary(res.doc)
True
"""

from ._config import (
    DEFAULT_BUDGET,
    DEFAULT_MODEL,
    FIGURE_FORMATS,
    PAPER_BUDGET,
    REPORT_FORMATS,
    check_box,
    make_config,
    mechanism_info,
    model_options_for,
    parse_design,
)
from ._parsing import ALGORITHMS_MULTI, ALGORITHMS_SINGLE, InputError, parse_choices
from ._toml import CONFIG_KEYS, load_config, to_toml
from ._outdir import OutputTakenError, atomic_directory, check_writable, output_lock, plan_output
from ._report import format_header, format_summary, load_results, make_report, results_figures, summary_tables
from ._runs import (
    MATCH_TOLERANCE,
    ProgressEvent,
    RunResults,
    build_problem,
    run_pareto,
    run_synthesis,
    simulate_design,
    target_warnings,
    write_results,
)
from ._series import read_series_csv, series_unit, write_series_csv
from ._schema import RESULTS_SCHEMAS, SCHEMA_ID, validate_results

__all__ = [
    "ALGORITHMS_MULTI",
    "ALGORITHMS_SINGLE",
    "CONFIG_KEYS",
    "DEFAULT_BUDGET",
    "DEFAULT_MODEL",
    "FIGURE_FORMATS",
    "InputError",
    "MATCH_TOLERANCE",
    "OutputTakenError",
    "PAPER_BUDGET",
    "REPORT_FORMATS",
    "ProgressEvent",
    "RESULTS_SCHEMAS",
    "RunResults",
    "SCHEMA_ID",
    "atomic_directory",
    "build_problem",
    "check_box",
    "check_writable",
    "format_header",
    "format_summary",
    "load_config",
    "load_results",
    "make_config",
    "make_report",
    "mechanism_info",
    "model_options_for",
    "output_lock",
    "parse_choices",
    "parse_design",
    "plan_output",
    "read_series_csv",
    "results_figures",
    "run_pareto",
    "run_synthesis",
    "series_unit",
    "simulate_design",
    "summary_tables",
    "target_warnings",
    "to_toml",
    "validate_results",
    "write_results",
    "write_series_csv",
]
