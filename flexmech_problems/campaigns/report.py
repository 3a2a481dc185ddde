"""The markdown report of a campaign, from its store: statistics, tests, figures, and the
comparison with the paper's Tables AII-AV and IV-VII.

:func:`write_report` writes ``report.md``, ``statistics.json`` and ``figures/*.png`` into a folder.
"""

from __future__ import annotations

import json
import math
import os
import shlex
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ..data import paper_tables
from .paper_rows import PAPER_ROW_TABLES

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .campaign import Campaign
    from typing import Any

    from .store import ResultStore

__all__ = ["PAPER_QUALITATIVE_TABLES", "QUALITATIVE_COLUMNS", "paper_comparison", "qualitative_comparison",
           "write_report"]

#: the paper's qualitative table -> (its Table A, our problem)
PAPER_QUALITATIVE_TABLES = {
    "table_IV_velocity_synthesis": "slider-crank-velocity",
    "table_V_displacement_synthesis": "slider-crank-displacement",
    "table_VI_combined_synthesis": "slider-crank-combined",
    "table_VII_four_bar": "four-bar-combined",
}

#: the paper's response names (columns of Tables IV-VII) -> our error names
QUALITATIVE_COLUMNS = {
    "slider_velocity": "velocity",
    "slider_acceleration": "acceleration",
    "axial_displacement": "displacement",
    "crank_midpoint_path": "crank_path",
    "coupler_midpoint_path": "coupler_path",
    "follower_midpoint_path": "follower_path",
    "coupler_axial_displacement": "coupler_deflection",
    "follower_axial_displacement": "follower_deflection",
}

_TABLE_TITLES = {
    "table_AII_velocity_synthesis": "Table AII (slider velocity synthesis)",
    "table_AIII_displacement_synthesis": "Table AIII (midpoint displacement synthesis)",
    "table_AIV_combined_synthesis": "Table AIV (slider-crank combined synthesis)",
    "table_AV_four_bar_combined_synthesis": "Table AV (four-bar combined synthesis)",
    "table_IV_velocity_synthesis": "Table IV (velocity synthesis)",
    "table_V_displacement_synthesis": "Table V (displacement synthesis)",
    "table_VI_combined_synthesis": "Table VI (combined synthesis)",
    "table_VII_four_bar": "Table VII (four-bar)",
}


def _g(v, spec=".3g"):
    if v is None:
        return "–"
    if isinstance(v, float) and not math.isfinite(v):
        return "–"
    return format(v, spec)


def _table(headers, rows):
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def paper_comparison(stats, problem_options=None) -> dict:
    """For each of Tables AII-AV: the paper's rows beside ours (None where the campaign lacks
    the problem). Rows: algorithm, paper error/mu/sigma/CPU s, our error of the paper's printed
    design, and our best/median/mu/sigma/median wall and CPU seconds per run."""
    from .paper_rows import paper_row_errors

    data = paper_tables()
    problem_options = problem_options or {}
    out = {}
    for table, problem in PAPER_ROW_TABLES.items():
        t = data[table]
        cols = t["columns"]
        pstats = stats["problems"].get(problem)
        entry: dict[str, Any] = {"problem": problem, "in_campaign": pstats is not None, "rows": []}
        try:
            ours_of_paper = {r["algorithm"]: r["our_error"]
                             for r in paper_row_errors(table, **problem_options.get(problem, {}))}
        except (TypeError, ValueError):
            ours_of_paper = {}
        for alg, vals in t["rows"].items():
            row = {"algorithm": alg, "paper_error": vals[cols.index("error")], "paper_mu": vals[cols.index("mu")],
                   "paper_sigma": vals[cols.index("sigma")],
                   "paper_cpu_s": vals[cols.index("cpu_s")] if "cpu_s" in cols else None,
                   "paper_design_our_error": ours_of_paper.get(alg)}
            c = (pstats or {}).get("cells", {}).get(alg) if pstats else None
            if c and c.get("n"):
                row.update({"n": c["n"], "best": c["best"], "median": c["median"], "mu": c["mu"], "sigma": c["sigma"],
                            "wall_s": c["wall_s_median"], "cpu_s": c["cpu_s_median"]})
            entry["rows"].append(row)
        out[table] = entry
    return out


def qualitative_comparison(stats, *, which="representative") -> dict:
    """Our Limited/Moderated/Excellent words beside the paper's Tables IV-VII."""
    data = paper_tables()["qualitative_tables"]
    q = stats["options"]["qualitative"]
    from .stats import qualitative_word

    out = {}
    for table, problem in PAPER_QUALITATIVE_TABLES.items():
        t = data[table]
        pstats = stats["problems"].get(problem)
        entry = {"problem": problem, "in_campaign": pstats is not None, "columns": t["columns"], "rows": [],
                 "agree": 0, "cells": 0}
        for alg, words in t.items():
            if alg == "columns":
                continue
            c = pstats["cells"].get(alg) if pstats else None
            row = {"algorithm": alg, "paper": list(words), "ours": None, "errors": None}
            if c and c.get("n"):
                errs = [c[which]["errors"].get(QUALITATIVE_COLUMNS[col]) for col in t["columns"]]
                ours = [qualitative_word(e, q["excellent"], q["moderated"]) for e in errs]
                row.update(ours=ours, errors=errs)
                entry["agree"] += sum(o == p for o, p in zip(ours, words))
                entry["cells"] += len(words)
            entry["rows"].append(row)
        out[table] = entry
    return out


def _budget_rows(campaign):
    rows = []
    for a in campaign.algorithms:
        b = campaign.budget(a)
        term = f"{b['n_gen']} generations" if "n_gen" in b else f"{b['n_evals']} evaluations"
        opts = campaign.to_dict()["algorithm_options"].get(a, {})
        rows.append([a, b["pop_size"], term, json.dumps(opts) if opts else ""])
    return rows


def _machine_lines(m):
    v = m.get("versions", {})
    vers = ", ".join(f"{k} {x}" for k, x in v.items() if x)
    return (f"{m.get('platform')}; {m.get('processor') or m.get('machine')}; Python {m.get('python')}; "
            f"{m.get('cpu_count')} CPUs ({m.get('cpus_available')} available); {vers}")


@dataclass(frozen=True)
class ReportContext:
    """What every section of a campaign report reads: the campaign, its runs and statistics.

    ``records``: the store's finished runs of this campaign's cells; ``stats``: their
    :func:`~flexmech_problems.campaigns.stats.campaign_statistics`; ``cfg``: ``campaign.to_dict()``;
    ``fig_dir``: where figures go (None: no figures).
    """

    campaign: Any
    store_path: Path
    records: list
    sessions: list
    n_failed: int
    keys: set
    stats: dict
    cfg: dict
    opts: dict
    command: str
    fig_dir: Path | None


def _header_section(ctx: ReportContext) -> list[str]:
    from .._citation import paper_reference
    from .._version import __version__

    campaign, cfg = ctx.campaign, ctx.cfg
    L = [f"# Campaign `{campaign.name}`", ""]
    if cfg["campaign"]["description"]:
        L += [cfg["campaign"]["description"], ""]
    store_path = ctx.store_path
    shown = store_path
    try:
        shown = Path(os.path.relpath(store_path)) if not os.path.relpath(store_path).startswith("..") else store_path
    except ValueError:  # another drive (Windows)
        pass
    L += [f"Report made {time.strftime('%Y-%m-%d %H:%M:%S %z')} by `{ctx.command}` from the store `{shown}`.", ""]
    L += [f"Made with flexmech-problems {__version__}; model and benchmark after {paper_reference()} "
          "Cite the package and the paper: CITATION.cff.", ""]
    return L


def _runs_section(ctx: ReportContext) -> list[str]:
    from .._provenance import machine_info

    campaign, records, sessions, keys, n_failed = ctx.campaign, ctx.records, ctx.sessions, ctx.keys, ctx.n_failed
    L = ["## Runs and machines", ""]
    n_exp = len(keys)
    L += [f"{len(records)} of {n_exp} runs done ({len(campaign.problems)} problems x {len(campaign.algorithms)} "
          f"algorithms x {len(campaign.seeds)} seeds: {campaign.seeds[0]}..{campaign.seeds[-1]}); "
          f"{n_failed} failed runs in the store.", ""]
    if sessions:
        L += ["Sessions that ran it (the commands, executors and machines that produced the runs):", ""]
        L += [_table(["#", "command", "executor", "started", "finished", "runs planned", "written", "machine"],
                     [[s["id"], f"`{s['command']}`" if s["command"] else "(API)", s["executor"], s["started_at"],
                       s["finished_at"] or "killed / running", s["n_planned"],
                       s["n_written"] if s["n_written"] is not None else "–", _machine_lines(s["machine"])]
                      for s in sessions]), ""]
    L += [f"Machine that made this report: {_machine_lines(machine_info())}.", ""]

    return L


def _configuration_section(ctx: ReportContext) -> list[str]:
    campaign, cfg, opts = ctx.campaign, ctx.cfg, ctx.opts
    q = opts["qualitative"]
    L = ["## Configuration", ""]
    L += [_table(["algorithm", "population", "budget", "options"], _budget_rows(campaign)), ""]
    if cfg["problem_options"]:
        L += ["Problem options: " + "; ".join(f"`{p}`: `{json.dumps(o)}`" for p, o in cfg["problem_options"].items()), ""]
    succ = opts["success_threshold"]
    succ_text = (", ".join(f"{p} {v:g}" for p, v in succ.items()) if isinstance(succ, dict) else f"{succ:g}")
    L += [f"Statistics: success = best error <= {succ_text}; evaluations-to-reach thresholds "
          f"{', '.join(f'{t:g}' for t in opts['thresholds'])}; tests at alpha = {opts['alpha']:g}; "
          f"representative run per cell: the {opts['representative']} run; qualitative words on the error of "
          f"each response at that run's best design: Excellent < {q['excellent']:g} <= Moderated < "
          f"{q['moderated']:g} <= Limited.", ""]

    return L


def _statistics_section(ctx: ReportContext) -> list[str]:
    L = ["## Statistics per problem", ""]
    L += ["Errors are the problem's objective (the paper's Eq. 24 normalised RMS error, weighted for the "
          "combined syntheses) of each run's best design; mu and sigma: `scipy.stats.norm.fit` (maximum "
          "likelihood, as the paper's Tables A); std: sample standard deviation. Times are per run, in the "
          "worker (`minimize` only).", ""]
    for p in ctx.campaign.problems:
        L += _problem_section(ctx, p)
    return L


def _problem_section(ctx: ReportContext, p: str) -> list[str]:
    campaign, stats, opts, records, fig_dir = ctx.campaign, ctx.stats, ctx.opts, ctx.records, ctx.fig_dir
    q = opts["qualitative"]
    succ = opts["success_threshold"]
    L: list[str] = []
    ps = stats["problems"][p]
    L += [f"### {p}", ""]
    rows: list[list[Any]] = []
    for a in campaign.algorithms:
        c = ps["cells"].get(a)
        if not c:
            rows.append([a, 0] + ["–"] * 10)
            continue
        n_text = c["n"] if c["n_feasible"] == c["n"] else f"{c['n']} ({c['n'] - c['n_feasible']} infeasible)"
        rows.append([a, n_text, _g(c["best"]), _g(c["median"]), _g(c["mean"]), _g(c["std"]), _g(c["mu"]),
                     _g(c["sigma"]), f"{c['n_success']}/{c['n']}", _g(c["evals_mean"], ".0f"),
                     _g(c["wall_s_median"]), _g(c["cpu_s_median"])])
    succ_p = succ.get(p, 3e-4) if isinstance(succ, dict) else succ
    L += [_table(["algorithm", "runs", "best", "median", "mean", "std", "mu", "sigma",
                  f"success (<= {succ_p:g})", "evaluations", "wall s", "CPU s"], rows), ""]
    thr = opts["thresholds"]
    rows = []
    for a in campaign.algorithms:
        c = ps["cells"].get(a)
        if not c:
            continue
        rows.append([a] + [f"{c['evals_to'][t]['n_reached']}/{c['n']}, {_g(c['evals_to'][t]['median_evals'], '.0f')}, "
                           f"{_g(c['evals_to'][t]['ert'], '.0f')}" for t in thr])
    L += ["Evaluations to reach each threshold (runs that reached it, median evaluations among them, "
          "ERT = evaluations spent by all runs / runs that reached it):", ""]
    L += [_table(["algorithm"] + [f"<= {t:g}" for t in thr], rows), ""]
    fr = ps["friedman"]
    if fr["p"] is None:
        L += [f"Friedman test: not made ({fr.get('reason')}).", ""]
    else:
        L += [f"Friedman test across {len(fr['algorithms'])} algorithms over {fr['n_blocks']} seeds: "
              f"chi2 = {_g(fr['statistic'], '.4g')}, p = {_g(fr['p'], '.3g')}"
              + (f" ({fr['reason']})" if fr.get("reason") else "") + ".", ""]
    L += ["Ranking (Friedman mean rank, 1 = best; 'beats': pairwise Wilcoxon signed-rank, Holm-corrected "
          f"p < {opts['alpha']:g}):", ""]
    L += [_table(["rank", "algorithm", "mean rank", "median error", "beats"],
                 [[i + 1, r["algorithm"], _g(r["mean_rank"], ".2f"), _g(ps["cells"][r["algorithm"]]["median"]),
                   ", ".join(r["beats"]) or "–"] for i, r in enumerate(ps["ranking"])]), ""]
    n_pair = min((r["n"] for r in ps["pairwise"]), default=0)
    if ps["pairwise"] and n_pair and 2.0 ** (1 - n_pair) * len(ps["pairwise"]) >= opts["alpha"]:
        L += [f"With {n_pair} shared seeds the smallest two-sided signed-rank p-value is 2^(1-{n_pair}) = "
              f"{2.0 ** (1 - n_pair):.3g}, so after Holm's correction over {len(ps['pairwise'])} pairs no "
              f"difference can reach p < {opts['alpha']:g}, however large: run more seeds to rank the algorithms.", ""]
    if ps["pairwise"]:
        L += ["<details><summary>Pairwise Wilcoxon signed-rank tests (Holm correction)</summary>", ""]
        L += [_table(["a", "b", "seeds", "median(a - b)", "p", "p (Holm)", "better"],
                     [[r["a"], r["b"], r["n"], _g(r["median_diff"]), _g(r["p"]), _g(r["p_holm"]),
                       r["better"] or "no difference"] for r in ps["pairwise"]]), "", "</details>", ""]
    if fig_dir is not None and ps["cells"]:
        from .figures import convergence_figure, histogram_figure, radar_figure

        stem = p.replace("/", "_")
        histogram_figure(p, ps["cells"], fig_dir / f"{stem}-histograms.png")
        by_alg = {a: [r for r in records if r["problem"] == p and r["algorithm"] == a]
                  for a in campaign.algorithms}
        convergence_figure(p, by_alg, fig_dir / f"{stem}-convergence.png")
        radar_figure(p, ps["cells"], ps["error_names"], fig_dir / f"{stem}-radar.png",
                     excellent=q["excellent"], moderated=q["moderated"])
        L += [f"![histograms of {p}](figures/{stem}-histograms.png)", "",
              f"![convergence of {p}](figures/{stem}-convergence.png)", "",
              f"![performance polygon of {p}](figures/{stem}-radar.png)", ""]
    names = ps["error_names"]
    if names and ps["cells"]:
        L += [f"Error of each response at the {opts['representative']} run's best design (the radar chart's "
              "values) and its word:", ""]
        L += [_table(["algorithm", "seed"] + names,
                     [[a, ps["cells"][a]["representative"]["seed"]] +
                      [f"{_g(ps['cells'][a]['representative']['errors'].get(n))} "
                       f"({ps['cells'][a]['representative']['words'].get(n, '–')[0]})" for n in names]
                      for a in campaign.algorithms if a in ps["cells"]]), ""]
    return L


def _paper_section(ctx: ReportContext) -> list[str]:
    L = ["## Comparison with the paper", ""]
    L += ["The paper's error is the run it chose (nearest the fitted mean), mu and sigma its normal fit over "
          "100 runs, CPU s its MATLAB time per run (Intel i7, 9th gen.); 'paper design, our model' is our error "
          "of the design the paper prints (`campaigns.paper_rows`; `docs/differences.md` says which rows our "
          "model reproduces). Ours: best and median over our runs, our normal fit, median wall and CPU s per "
          "run.", ""]
    comp = paper_comparison(ctx.stats, ctx.cfg["problem_options"])
    for table, entry in comp.items():
        L += [f"### {_TABLE_TITLES[table]}: `{entry['problem']}`", ""]
        if not entry["in_campaign"]:
            L += [f"Not in this campaign (it has no `{entry['problem']}` runs); the paper's rows:", ""]
        rows = [[r["algorithm"], _g(r["paper_error"]), _g(r["paper_mu"]), _g(r["paper_sigma"]), _g(r["paper_cpu_s"], ".0f"),
                 _g(r["paper_design_our_error"]), r.get("n", "–"), _g(r.get("best")), _g(r.get("median")),
                 _g(r.get("mu")), _g(r.get("sigma")), _g(r.get("wall_s")), _g(r.get("cpu_s"))] for r in entry["rows"]]
        L += [_table(["algorithm", "paper error", "paper mu", "paper sigma", "paper CPU s", "paper design, our model",
                      "our runs", "our best", "our median", "our mu", "our sigma", "our wall s", "our CPU s"], rows), ""]

    return L


def _qualitative_section(ctx: ReportContext) -> list[str]:
    opts = ctx.opts
    q = opts["qualitative"]
    L = ["## Qualitative performance beside the paper's Tables IV-VII", ""]
    L += [f"Word of each response, from its error at the algorithm's {opts['representative']} run's best design: "
          f"**Excellent** < {q['excellent']:g} <= **Moderated** < {q['moderated']:g} <= **Limited** "
          "(thresholds and their justification: `docs/campaigns.md`). Cells: ours / paper's.", ""]
    for table, entry in qualitative_comparison(ctx.stats).items():
        L += [f"### {_TABLE_TITLES[table]}: `{entry['problem']}`", ""]
        if not entry["in_campaign"]:
            L += ["Not in this campaign; the paper's words: "
                  + "; ".join(f"{r['algorithm']}: {', '.join(r['paper'])}" for r in entry["rows"]), ""]
            continue
        rows = [[r["algorithm"]] + ([f"{o} / {p}" + (" ✓" if o == p else "") for o, p in zip(r["ours"], r["paper"])]
                                    if r["ours"] else [f"– / {p}" for p in r["paper"]]) for r in entry["rows"]]
        L += [_table(["algorithm"] + entry["columns"], rows), ""]
        L += [f"Agreement: {entry['agree']} of {entry['cells']} cells.", ""]

    return L


def _reproduce_section(ctx: ReportContext) -> list[str]:
    return ["## Reproduce", "", "Runs are deterministic given the seed; rerun or extend with", "",
            "```", *dict.fromkeys(s["command"] for s in ctx.sessions if s["command"]), "```", ""]


def _suite_section(ctx: ReportContext) -> list[str]:
    # the benchmark suite's sections (regret, success rates, runtime ECDF, performance profiles,
    # Friedman + Holm; docs/suite.md), for a campaign on suite instances; their statistics join
    # statistics.json under "suite"
    from ..suite import is_suite_name
    from .suite_report import suite_sections

    if not any(is_suite_name(p) for p in ctx.campaign.problems):
        return []
    lines, suite_stats = suite_sections(ctx.records, algorithms=ctx.campaign.algorithms,
                                        problems=ctx.campaign.problems, fig_dir=ctx.fig_dir)
    ctx.stats["suite"] = suite_stats
    return lines


#: the report's sections in order: each builder takes the :class:`ReportContext` and returns its
#: Markdown lines (a new section is one builder added here)
REPORT_SECTIONS = (_header_section, _runs_section, _configuration_section, _statistics_section, _paper_section,
                   _qualitative_section, _suite_section, _reproduce_section)


def write_report(campaign: Campaign, store: ResultStore | str | os.PathLike[str],
                 out_dir: str | os.PathLike[str], *, command: str | None = None, figures: bool = True) -> Path:
    """Write the report of ``campaign`` (a :class:`Campaign`) from ``store`` into ``out_dir``.

    Returns the path of ``report.md`` (the sections of :data:`REPORT_SECTIONS`, in order) beside
    ``statistics.json``. ``command``: the command line that made the report (default: this
    process's ``sys.argv``); ``figures``: draw the figures into ``out_dir/figures``.
    """
    from .stats import campaign_statistics
    from .store import _opened

    out_dir = Path(out_dir)
    fig_dir = out_dir / "figures"
    out_dir.mkdir(parents=True, exist_ok=True)
    if figures:
        fig_dir.mkdir(exist_ok=True)
    with _opened(store) as st:
        store_path = st.path
        all_rows = st.runs(campaign.name)
        sessions = st.sessions(campaign.name)
        n_failed = st.count(campaign.name, status="failed")
    keys = campaign.run_keys()
    records = [r for r in all_rows if (r["problem"], r["algorithm"], r["seed"], r["budget_hash"]) in keys]
    opts = campaign.statistics_options
    stats = campaign_statistics(records, opts, problems=campaign.problems, algorithms=campaign.algorithms)
    if command is None:
        command = " ".join(shlex.quote(a) for a in [Path(sys.executable).name] + sys.argv)
    ctx = ReportContext(campaign=campaign, store_path=store_path, records=records, sessions=sessions,
                        n_failed=n_failed, keys=keys, stats=stats, cfg=campaign.to_dict(), opts=opts,
                        command=command, fig_dir=fig_dir if figures else None)
    L: list[str] = []
    for section in REPORT_SECTIONS:
        L += section(ctx)
    text = "\n".join(L)
    path = out_dir / "report.md"
    path.write_text(text)
    (out_dir / "statistics.json").write_text(json.dumps(_jsonable(stats), indent=1))
    return path


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v
