"""Figures, summary tables and HTML/Markdown reports of a results directory.

Everything is regenerated from the directory alone (``results.json`` and ``data/*.csv``): no
optimisation and no simulation is rerun.
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np

from ..mechanics import ModelOptions, get_mechanism
from ..plotting import error_evolution_figure, pareto_figures, response_figure, save_figure, simulation_figure
from ..synthesis import responses_of
from ._config import InputError
from ._outdir import RESULTS_FILE, atomic_directory, check_writable
from ._schema import validate_results
from ._series import read_series_csv

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Callable, Mapping, Sequence
    from typing import Any

    from matplotlib.figure import Figure

__all__ = ["format_header", "format_summary", "load_results", "make_report", "render", "results_figures",
           "rigid_responses", "summary_tables"]

_IMG_PREFERENCE = ("png", "svg")
_MIME = {"png": "image/png", "svg": "image/svg+xml"}


# -- loading ----------------------------------------------------------------------------------
def load_results(directory: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and validate ``results.json`` of a results directory.

    Raises
    ------
    InputError
        If the directory or its ``results.json`` is missing, not JSON, or not of the schema.
    """
    p = Path(directory)
    if not p.is_dir():
        raise InputError(f"{directory}: no such directory; give a results directory written by flexmech "
                         f"synthesize, pareto or simulate --out")
    f = p / RESULTS_FILE
    if not f.is_file():
        raise InputError(f"{directory}: no {RESULTS_FILE} here; give a directory written by flexmech synthesize, "
                         f"pareto or simulate --out")
    try:
        doc = json.loads(f.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{f}: not valid JSON ({exc}); restore the file or rerun the synthesis") from None
    errors = validate_results(doc)
    if errors:
        more = f" and {len(errors) - 1} more" if len(errors) > 1 else ""
        raise InputError(f"{f}: does not match the results schema ({errors[0]}{more}); restore the file or rerun")
    return doc


def _read_series(directory, rel):

    path = Path(directory) / rel
    if not path.is_file():
        raise InputError(f"{directory}: missing {rel}; the results directory is incomplete, rerun the synthesis")
    try:
        return read_series_csv(path)
    except (ValueError, IndexError) as exc:
        raise InputError(f"{path}: unreadable ({exc}); rerun the synthesis") from None


# -- descriptions -----------------------------------------------------------------------------
def _default_design_text(mechanism):
    """``"Table I design"`` for the paper's two; a linkage's default is its first reference design."""
    try:
        name = get_mechanism(mechanism).default_design_name
    except ValueError:  # a user's linkage not registered in this process
        return "default design"
    return "Table I design" if name == "table_I" else f"{name} design"


def _target_label(doc):
    tg = doc["problem"]["target"]
    if tg["source"] == "paper":
        return f"target ({_default_design_text(doc['config']['mechanism'])})"
    if tg["source"] == "design":
        return "target (design)"
    return f"target ({Path(tg['file']).name})"


def _objective_text(doc):
    p = doc["problem"]
    w = p["weights"]
    if doc["kind"] == "synthesis" and len(w) == 1:
        return f"{next(iter(w))} error"
    terms = " + ".join(f"{v:g}*{k}" for k, v in w.items())
    return f"weighted sum {terms}"


def _fmt(v, spec=".4g"):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return format(v, spec)
    return str(v)


def summary_tables(doc: Mapping[str, Any]) -> list[tuple[str, list[str], list[list[str]]]]:
    """The report's tables as ``[(title, headers, rows)]`` with cells formatted as strings."""
    tables = []
    if doc["kind"] == "simulation":
        tables.append(("design", ["variable", "value", "unit"],
                       [[n, _fmt(d["value"]), d["unit"]] for n, d in doc["design"].items()]))
        tables.append(("peaks", ["response", "peak |x|", "min", "max", "unit", "t at peak [s]"],
                       [[k.replace("_", " "), _fmt(v["peak"]), _fmt(v["min"]), _fmt(v["max"]), v["unit"],
                         _fmt(v["t_peak"], ".3f")] for k, v in doc["peaks"].items()]))
        tables.append(("natural frequencies", ["modes", "frequencies [Hz]"],
                       [[k.replace("_", " "), ", ".join(_fmt(f, ".1f") for f in v["values"])]
                        for k, v in doc["frequencies"].items()]))
        tables.append(("buckling", ["link", "largest compression / buckling load"],
                       [[k.replace("_buckling_ratio", ""), _fmt(v, ".3f")] for k, v in doc["buckling_ratio"].items()]))
        return tables
    p = doc["problem"]
    errs = p["error_names"]
    rows = []
    for r in doc["runs"]:
        rows.append([r["label"], _fmt(r["objective"])] + [_fmt(r["errors"].get(e)) for e in errs]
                    + [_fmt(r["feasible"]), str(r["n_eval"]), _fmt(r["wall_time_s"], ".2f")])
    tables.append(("results", ["algorithm", "objective"] + [f"{e} error" for e in errs]
                   + ["feasible", "evaluations", "time [s]"], rows))
    names = [v["name"] for v in p["variables"]]
    heads = ["design"] + [f"{v['name']} [{v['unit']}]" for v in p["variables"]]
    rows = []
    if p["target"]["design"] is not None:
        rows.append(["target"] + [_fmt(p["target"]["design"][n]["value"]) for n in names])
    rows.append(["lower bound"] + [_fmt(v["low"]) for v in p["variables"]])
    rows.append(["upper bound"] + [_fmt(v["high"]) for v in p["variables"]])
    for r in doc["runs"]:
        rows.append([r["label"]] + [_fmt(r["design"][n]["value"]) for n in names])
    tables.append(("designs", heads, rows))
    und = p.get("undetermined") or {}
    if und.get("ranges"):
        units = {v["name"]: v["unit"] for v in p["variables"]}
        rows = [[n, _fmt(lo), _fmt(hi), units.get(n, "")] for n, (lo, hi) in und["ranges"].items()]
        rows.append([f"(the target fixes only {', '.join(und['groups'])})", "", "", ""])
        tables.append(("not determined by the target", ["not determined by the target", "low", "high", "unit"],
                       rows))
    return tables


def _text_table(headers, rows):
    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(headers)]

    def line(cells):
        return "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths))).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in rows])


def _budget_text(b):
    if "n_evals" in b:
        return f"{b['n_evals']} evaluations each (pop {b['pop_size']})"
    return f"pop {b['pop_size']} x {b['n_gen']} generations"


def _model_text(model, options):
    return f"model {model} ({', '.join(f'{k}={v}' for k, v in options.items())})"


def _heading(doc):
    c = doc["config"]
    if doc["kind"] == "simulation":
        return f"flexmech simulate: {doc['mechanism']}, {_model_text(doc['model'], doc['model_options'])}"
    p = doc["problem"]
    algos = ", ".join(r["name"] for r in doc["runs"])
    return (f"flexmech {c['command']}: {p['name']} ({algos}), {_budget_text(doc['budget'])}, seed {doc['seed']}, "
            f"{_model_text(p['model'], p['model_options'])}; {_target_label(doc)}; objective: {_objective_text(doc)}")


def format_header(config: Mapping[str, Any]) -> str:
    """One line saying what a configuration will run, printed before the run starts.

    Parameters
    ----------
    config : dict
        From :func:`~flexmech_problems.runs.make_config`.

    Examples
    --------
    >>> from flexmech_problems.runs import make_config
    >>> format_header(make_config("synthesize", {"mechanism": "slider-crank", "algorithms": "DE"}))[:40]
    'flexmech synthesize: slider-crank-combin'
    """
    cmd, mech = config["command"], config["mechanism"]
    model = _model_text(config["model"], config["model_options"])
    if cmd == "simulate":
        return f"flexmech simulate: {mech}, {model}"
    if cmd == "synthesize":
        what = f"{mech}-{config['synthesis'].replace('_', '-')} ({', '.join(config['algorithms'])})"
    else:
        algos = config["algorithm"] + (", DE on the weighted sum" if config.get("weighted_de") else "")
        what = f"{mech}-multi ({algos}; objectives {', '.join(config['objectives'])})"
    tg = config["target"]
    target = (f"target ({Path(tg['file']).name})" if tg.get("file")
              else "target (design)" if tg.get("design") is not None
              else f"target ({_default_design_text(config['mechanism'])})")
    budget = _budget_text({"pop_size": config["pop"], "n_gen": config["gens"],
                           "n_evals": config["pop"] * config["gens"]})
    return f"flexmech {cmd}: {what}, {budget}, seed {config['seed']}, {model}; {target}"


def format_summary(doc: Mapping[str, Any], *, heading: bool = True) -> str:
    """The terminal summary of a results document: a heading and the tables, as plain text.

    Parameters
    ----------
    doc : dict
        A ``results.json`` document (:attr:`RunResults.doc` or :func:`load_results`).
    heading : bool
        Start with the one-line heading (model, budget, target); the command line prints
        :func:`format_header` before the run instead.

    Examples
    --------
    >>> print(format_summary(load_results("results")))        # doctest: +SKIP
    """
    parts = [_heading(doc), ""] if heading else []
    for title, headers, rows in summary_tables(doc):
        if rows:
            parts += [_text_table(headers, rows), ""]
    if doc["kind"] == "simulation":
        parts.append("valid: yes" if doc["valid"] else f"valid: NO ({doc['reason']})")
    else:
        best = next(r for r in doc["runs"] if r["name"] == doc["best"])
        parts.append(f"best: {best['label']} (objective {best['objective']:.4g}"
                     f"{'' if best['feasible'] else ', infeasible'})")
        if doc["kind"] == "pareto":
            wp = doc["weighted_pick"]
            parts.append(f"front: {doc['front']['n_points']} points; weighted-sum pick: point {wp['index']} "
                         f"(weighted sum {wp['weighted_sum']:.4g})")
    parts += [f"warning: {w}" for w in doc.get("warnings", [])]
    return "\n".join(parts)


# -- rigid reference ---------------------------------------------------------------------------
def rigid_responses(mechanism, design, t) -> dict:
    """The responses of the *rigid* mechanism of a design: closed-form kinematics, no simulation.

    What the flexibility changes is the gap between a flexible response and this curve; the
    figures draw it grey and dotted. Elastic deflections are zero for a rigid mechanism and are
    not returned.

    Parameters
    ----------
    mechanism : {"slider-crank", "four-bar"}
    design : dict
        ``{variable: {"value": v, "unit": u}}`` as in ``results.json`` (lengths in mm).
    t : array_like
        Times in s.

    Returns
    -------
    dict
        Engine response name -> array in SI: the slider-crank's ``slider_velocity`` (m/s) and
        ``slider_acceleration`` (m/s^2); the four-bar's ``crank_midpoint``,
        ``coupler_midpoint``, ``follower_midpoint`` and ``joint_C`` paths ((n_t, 2), m).
        Empty when the design does not assemble.
    """
    spec = get_mechanism(mechanism)
    if spec.rigid is None:  # a mechanism without closed-form rigid kinematics draws no reference
        return {}
    t = np.asarray(t, dtype=float)
    x = np.array([float(design[n]["value"]) for n in spec.variable_names])
    with np.errstate(all="ignore"):
        out = spec.rigid(x, t, ModelOptions().omega)
    return {key: np.asarray(v, dtype=float) for key, v in out.items() if np.all(np.isfinite(v))}


# -- figures ----------------------------------------------------------------------------------
_CAPTIONS = {
    "error_evolution": "Best objective against evaluations for every algorithm (log scale).",
    "pareto_2d": "Pareto front, every 2-D projection of the objectives; marked: the weighted-sum optimum.",
    "pareto_3d": "Pareto front, 3-D view; marked: the weighted-sum optimum.",
    "responses": "Main responses of the simulated design; grey dotted: the rigid mechanism of the same design.",
}


def results_figures(directory: str | os.PathLike[str],
                    doc: Mapping[str, Any] | None = None) -> dict[str, Figure]:
    """Build the figures of a results directory (nothing is rerun).

    Parameters
    ----------
    directory : str or Path
    doc : dict, optional
        Its ``results.json`` if already loaded.

    Returns
    -------
    dict
        ``{name: matplotlib.figure.Figure}``: for a synthesis or a Pareto study, one figure per
        response of the mechanism (each algorithm's optimum against the target: the
        slider-crank's ``velocity``, ``acceleration``, ``displacement``; the four-bar's three
        midpoint ``*_path`` x-y plots and two ``*_deflection``), ``error_evolution``, and for a
        Pareto study ``pareto_2d`` and ``pareto_3d``; for a simulation, ``responses``.
    """
    directory = Path(directory)
    doc = load_results(directory) if doc is None else doc
    mech = doc["mechanism"]
    figs = {}
    if doc["kind"] == "simulation":
        t, series = _read_series(directory, "data/responses.csv")
        shown = ", ".join(f"{n}={d['value']:g} {d['unit']}" for n, d in doc["design"].items())
        title = f"{mech}: {shown}" + ("" if doc["valid"] else
                                     f"\nnot valid ({doc['reason'].split(':')[0][:70]}): only the rigid curves are drawn")
        figs["responses"] = simulation_figure(mech, t, series, title=title,
                                              reference=rigid_responses(mech, doc["design"], t))
        return figs
    tt, target = _read_series(directory, "data/target.csv")
    runs = [(r, _read_series(directory, r["responses_file"])) for r in doc["runs"]]
    tdesign = doc["problem"]["target"]["design"]
    rigid = rigid_responses(mech, tdesign, tt) if tdesign is not None else {}
    for name, spec in responses_of(mech).items():
        curves = {}
        for r, (t, s) in runs:
            err = r["errors"].get(name)
            label = r["label"] + (f" (error {err:.3g})" if err is not None else "")
            if not r["feasible"]:
                label += " infeasible"
            curves[label] = (t, s[spec.key])
        tgt = (tt, target[spec.key]) if spec.key in target else None
        ref = (tt, rigid[spec.key]) if spec.key in rigid else None
        figs[name] = response_figure(spec, curves, tgt, target_label=_target_label(doc), reference=ref,
                                     title=f"{spec.label}: optimum of each algorithm against the target")
    histories = {r["label"]: (r["history"]["n_eval"],
                              [np.nan if v is None else v for v in r["history"]["best_objective"]])
                 for r, _ in runs}
    ylabel = "best weighted sum on the front" if doc["kind"] == "pareto" else f"best {_objective_text(doc)}"
    if len(ylabel) > 60:
        ylabel = "best objective (weighted sum)"
    figs["error_evolution"] = error_evolution_figure(histories, ylabel=ylabel, xlabel="evaluations",
                                                     title=f"error evolution: {doc['problem']['name']}")
    if doc["kind"] == "pareto":
        front = doc["front"]
        names = front["objectives"]
        marks = {}
        for r, _ in runs:
            marks[r["label"]] = [r["errors"][n] for n in names]
        algo = doc["runs"][0]["name"]
        figs.update({k: v for k, v in pareto_figures(np.array(front["F"], dtype=float).reshape(-1, len(names)),
                                                     names, marks, front_label=f"{algo} front").items()
                     if v is not None})
    return figs


def _caption(doc, stem):
    if stem in _CAPTIONS:
        return _CAPTIONS[stem]
    cat = responses_of(doc["mechanism"])
    if stem in cat:
        rigid = "" if doc["problem"]["target"]["design"] is None or cat[stem].key.endswith("_deflection") else \
            "; grey dotted: the rigid mechanism of the target design"
        return f"{cat[stem].label}: each algorithm's optimum against the target (black dashed){rigid}."
    return stem.replace("_", " ")


def _figure_groups(directory):
    """``{stem: [relative paths]}`` of every file in ``figures/``, sorted."""
    groups = {}
    fig_dir = Path(directory) / "figures"
    if fig_dir.is_dir():
        for f in sorted(fig_dir.iterdir()):
            if f.is_file() and not f.name.startswith("."):
                groups.setdefault(f.stem, []).append(f"figures/{f.name}")
    return groups


def _order(doc, groups):
    preferred = list(responses_of(doc["mechanism"])) + ["pareto_2d", "pareto_3d", "error_evolution", "responses"]
    return sorted(groups, key=lambda s: (preferred.index(s) if s in preferred else len(preferred), s))


# -- reports ----------------------------------------------------------------------------------
_CSS = """body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222}table{border-collapse:collapse;margin:0.5em 0 1.5em}th,td{border:1px solid #ccc;
padding:0.25em 0.6em;text-align:right}th:first-child,td:first-child{text-align:left}th{background:#f3f3f3}
figure{margin:1.5em 0}img{max-width:100%;border:1px solid #eee}figcaption{font-size:0.9em;color:#555}
pre{background:#f7f7f7;padding:0.8em;overflow-x:auto}.meta{color:#666}"""


def _html_table(headers, rows):
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _md_table(headers, rows):
    def esc(c):
        return c.replace("|", "\\|")

    lines = ["| " + " | ".join(esc(h) for h in headers) + " |",
             "|" + "|".join(":---" if i == 0 else "---:" for i in range(len(headers))) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def _setup_rows(doc):
    c = doc["config"]
    if doc["kind"] == "simulation":
        return [["mechanism", doc["mechanism"]], ["model", doc["model"]],
                ["model options", ", ".join(f"{k}={v}" for k, v in doc["model_options"].items())],
                ["valid", "yes" if doc["valid"] else f"no: {doc['reason']}"]]
    p = doc["problem"]
    rows = [["mechanism", doc["mechanism"]], ["problem", p["name"]], ["objective", _objective_text(doc)],
            ["normalisation", p["normalization"]], ["model", p["model"]],
            ["model options", ", ".join(f"{k}={v}" for k, v in p["model_options"].items())],
            ["target", _target_label(doc) + (f" {p['target']['file']}" if p["target"]["file"] else "")],
            ["target responses", ", ".join(p["target"]["responses"])],
            ["algorithms", ", ".join(r["name"] for r in doc["runs"])],
            ["budget", _budget_text(doc["budget"])],
            ["seed", str(doc["seed"])], ["constraints", "; ".join(p["constraint_names"])]]
    if doc["kind"] == "pareto":
        rows.append(["front", f"{doc['front']['n_points']} points; weighted-sum pick: point "
                              f"{doc['weighted_pick']['index']} ({doc['weighted_pick']['weighted_sum']:.4g})"])
    if c.get("config_file"):
        rows.append(["config file", c["config_file"]])
    rows += [["warning", w] for w in doc.get("warnings", [])]
    return rows


def _front_table(doc, limit=30):
    front = doc["front"]
    names = front["objectives"]
    w = doc["weighted_pick"]["weights"]
    F = np.array(front["F"], dtype=float).reshape(-1, len(names))
    ws = sum(w[n] * F[:, names.index(n)] for n in w)
    order = np.argsort(ws, kind="stable")[:limit]
    heads = ["point", "weighted sum"] + [f"{n} error" for n in names] + ["feasible"]
    rows = [[str(int(i)), _fmt(float(ws[i]))] + [_fmt(float(v)) for v in F[i]] + [_fmt(bool(front["feasible"][i]))]
            for i in order]
    return heads, rows


def _title(doc):
    if doc["kind"] == "simulation":
        return f"flexmech: simulated {doc['mechanism']}"
    what = "Pareto study" if doc["kind"] == "pareto" else "synthesis"
    return f"flexmech: {doc['mechanism']} {what} ({doc['problem']['name']})"


def _write_html(directory, doc, groups, embed):
    d = Path(directory)
    out = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(_title(doc))}"
           f"</title><style>{_CSS}</style></head><body>", f"<h1>{html.escape(_title(doc))}</h1>",
           f"<p class=\"meta\">created {html.escape(doc['created'])} with {html.escape(doc['package']['name'])} "
           f"{html.escape(doc['package']['version'])}; total time {doc['total_wall_time_s']:.2f} s</p>",
           *([f"<p class=\"meta\">Model and benchmark after {html.escape(doc['reference'])} "
              "Cite the package and the paper: CITATION.cff.</p>"] if doc.get("reference") else []),
           "<h2>Set-up</h2>", _html_table(["item", "value"], _setup_rows(doc))]
    for title, headers, rows in summary_tables(doc):
        if rows:
            out += [f"<h2>{html.escape(title.capitalize())}</h2>", _html_table(headers, rows)]
    if doc["kind"] == "pareto":
        h, r = _front_table(doc)
        out += ["<h2>Pareto front (best weighted sums first)</h2>", _html_table(h, r)]
    out.append("<h2>Figures</h2>")
    for stem in _order(doc, groups):
        files = groups[stem]
        img = next((f for ext in _IMG_PREFERENCE for f in files if f.endswith("." + ext)), None)
        caption = html.escape(_caption(doc, stem))
        links = ", ".join(f"<a href=\"{html.escape(f)}\">{html.escape(f)}</a>" for f in files)
        out.append("<figure>")
        if img is not None:
            src = img
            if embed:
                ext = img.rsplit(".", 1)[1]
                src = f"data:{_MIME[ext]};base64," + base64.b64encode((d / img).read_bytes()).decode("ascii")
            out.append(f"<img src=\"{html.escape(src)}\" alt=\"{html.escape(stem)}\" title=\"{html.escape(img)}\">")
        out.append(f"<figcaption>{caption} Files: {links}</figcaption></figure>")
    cfg_file = d / "config.toml"
    if cfg_file.is_file():
        out += ["<h2>Configuration</h2>", f"<pre>{html.escape(cfg_file.read_text())}</pre>"]
    out += ["<h2>Versions</h2>", _html_table(["package", "version"], [[k, v] for k, v in doc["versions"].items()]
                                             + [["platform", doc["platform"]]])]
    data = doc["files"]["data"]
    if data:
        out += ["<h2>Data</h2><ul>"] + [f"<li><a href=\"{html.escape(f)}\">{html.escape(f)}</a></li>" for f in data]
        out.append("</ul>")
    out.append("</body></html>")
    (d / "report.html").write_text("\n".join(out) + "\n")
    return "report.html"


def _write_md(directory, doc, groups):
    d = Path(directory)
    out = [f"# {_title(doc)}", "", f"Created {doc['created']} with {doc['package']['name']} "
           f"{doc['package']['version']}; total time {doc['total_wall_time_s']:.2f} s.", "",
           *([f"Model and benchmark after {doc['reference']} Cite the package and the paper: CITATION.cff.", ""]
             if doc.get("reference") else []), "## Set-up", "",
           _md_table(["item", "value"], _setup_rows(doc)), ""]
    for title, headers, rows in summary_tables(doc):
        if rows:
            out += [f"## {title.capitalize()}", "", _md_table(headers, rows), ""]
    if doc["kind"] == "pareto":
        h, r = _front_table(doc)
        out += ["## Pareto front (best weighted sums first)", "", _md_table(h, r), ""]
    out += ["## Figures", ""]
    for stem in _order(doc, groups):
        files = groups[stem]
        img = next((f for ext in _IMG_PREFERENCE for f in files if f.endswith("." + ext)), None)
        if img is not None:
            out += [f"![{stem}]({img})", ""]
        out += [f"*{_caption(doc, stem)}* Files: " + ", ".join(f"[{f}]({f})" for f in files), ""]
    out += ["## Versions", "", _md_table(["package", "version"], [[k, v] for k, v in doc["versions"].items()]
                                          + [["platform", doc["platform"]]]), ""]
    (d / "report.md").write_text("\n".join(out))
    return "report.md"


def render(directory, *, formats=("png",), report=("html", "md"), embed=False, progress=None) -> list[str]:
    """(Re)write the figures and reports of a results directory in place.

    Used by :func:`write_results` inside its temporary directory and by :func:`make_report` on
    a copy; call :func:`make_report` to update an existing directory safely.

    progress : callable, optional
        Called with a short line before each figure and report (``"figure 2/8: velocity"``).

    Returns
    -------
    list of str
        Paths written, relative to ``directory``. ``results.json``'s ``files`` lists every
        figure and report in the directory afterwards.
    """
    d = Path(directory)
    doc = load_results(d)
    written = []
    say = progress if progress is not None else (lambda line: None)
    figs = results_figures(d, doc)
    for k, (stem, fig) in enumerate(figs.items(), 1):
        say(f"figure {k}/{len(figs)}: {stem}")
        written += [f"figures/{p.name}" for p in save_figure(fig, d / "figures" / stem, formats)]
    groups = _figure_groups(d)
    reports = []
    if "html" in report:
        say("report.html")
        reports.append(_write_html(d, doc, groups, embed))
    if "md" in report:
        say("report.md")
        reports.append(_write_md(d, doc, groups))
    doc["files"]["figures"] = [f for stem in _order(doc, groups) for f in groups[stem]]
    doc["files"]["reports"] = sorted(set(doc["files"].get("reports", [])) | set(reports))
    (d / RESULTS_FILE).write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n")
    return written + reports


def make_report(directory: str | os.PathLike[str], *, formats: Sequence[str] | None = None,
                report: Sequence[str] = ("html", "md"), embed: bool = False,
                progress: Callable[[str], None] | None = None) -> list[Path]:
    """Regenerate the figures and the HTML/Markdown report of a results directory.

    Nothing is rerun: the figures come from ``results.json`` and ``data/*.csv``. The directory is
    updated atomically (the new version is written into a copy that replaces it).

    Parameters
    ----------
    directory : str or Path
        A directory written by ``flexmech synthesize``, ``pareto`` or ``simulate`` (or
        :func:`write_results`).
    formats : sequence of {"png", "svg", "pdf"}, optional
        Figure formats (default: those of the run's configuration).
    report : sequence of {"html", "md"}
        Reports to write. The HTML references every figure file of ``figures/`` (relative
        links, or embedded as data URIs with ``embed=True`` while still naming each file).
    embed : bool
        Embed the images in the HTML, making it a single self-contained file.
    progress : callable, optional
        Called with a short line before each figure and report.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    InputError
        If the directory is not a valid results directory.
    """
    import shutil

    d = Path(directory)
    doc = load_results(d)
    formats = list(formats or doc["config"].get("formats") or ["png"])
    for r in report:
        if r not in ("html", "md"):
            raise InputError(f"--report: unknown format {r!r}; choose among html, md")
    check_writable(d, "report")
    with atomic_directory(d, replace=True) as tmp:
        shutil.copytree(d, tmp, dirs_exist_ok=True)
        written = render(tmp, formats=formats, report=report, embed=embed, progress=progress)
    return [d / w for w in written]
