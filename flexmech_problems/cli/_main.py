"""``flexmech``: argument parsing and printing only; the work is done by the API functions."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .._signals import Terminated, sigterm_as_interrupt
from ..mechanics import list_mechanisms
from ..runs import (
    ALGORITHMS_SINGLE,
    DEFAULT_BUDGET,
    DEFAULT_MODEL,
    FIGURE_FORMATS,
    PAPER_BUDGET,
    REPORT_FORMATS,
    InputError,
    format_header,
    format_summary,
    load_results,
    make_config,
    make_report,
    parse_choices,
    plan_output,
    run_pareto,
    run_synthesis,
    simulate_design,
    target_warnings,
    write_results,
)
from ._progress import ProgressBar

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["build_parser", "main"]

_MODEL_DESTS = ("zeta", "n_elements", "slider", "initial_state", "geometric_stiffness", "rotating_frame")


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (exit status 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _add_model(p, default_model):
    g = p.add_argument_group("model (see docs/model.md)")
    g.add_argument("--model", choices=("paper", "full"),
                   help=f"model preset: 'paper' = the paper's linear model (2 dyads, no geometric stiffness, "
                        f"no rotating-frame term, kinematic slider), 'full' = our default physics "
                        f"(default: {default_model})")
    g.add_argument("--zeta", type=float, metavar="Z", help="modal damping ratio in [0, 1) (default 0.02)")
    g.add_argument("--n-elements", type=int, metavar="N", dest="n_elements",
                   help="dyad elements per flexible link (default 2)")
    g.add_argument("--slider", choices=("elastic", "kinematic"),
                   help="slider-crank only: slider mass on the rod's elastic end, or rigid slider kinematics")
    g.add_argument("--initial-state", choices=("quasi-static", "undeformed"), dest="initial_state",
                   help="elastic state at t = 0 (default quasi-static)")
    g.add_argument("--geometric-stiffness", action=argparse.BooleanOptionalAction, default=None,
                   help="axial-load (geometric) stiffness and the buckling constraint")
    g.add_argument("--rotating-frame", action=argparse.BooleanOptionalAction, default=None,
                   help="centripetal term of the elastic field in the link's rotating frame")
    return g


def _add_output(p, *, default_out, report=True):
    g = p.add_argument_group("output")
    g.add_argument("--out", metavar="DIR",
                   help=f"results directory (default: {default_out}); an existing one is never overwritten: "
                        f"the results go to DIR-2, DIR-3, ... unless --force")
    g.add_argument("--force", action="store_true", default=None,
                   help="replace an existing results directory (atomically)")
    g.add_argument("--format", dest="formats", metavar="FMT[,FMT]",
                   help=f"figure formats among {', '.join(FIGURE_FORMATS)} (default png)")
    if report:
        g.add_argument("--report", metavar="html,md", help="reports to write: html, md, both (default) or none")
    g.add_argument("--config", metavar="FILE.toml", help="read settings from a TOML file; flags override it "
                                                         "(schema in docs/cli.md)")
    g.add_argument("--quiet", "-q", action="store_true", default=None,
                   help="no progress bar and no notes on stderr")


def _add_problem(p):
    g = p.add_argument_group("problem")
    t = g.add_mutually_exclusive_group()
    t.add_argument("--target", metavar="FILE.csv",
                   help="target responses from a CSV ('t [s]' then 'name [unit]' columns, e.g. 'slider_velocity "
                        "[m/s]'; see docs/cli.md); default: the paper's Table I design simulated with the model")
    t.add_argument("--target-design", nargs="+", metavar="VALUE", dest="target_design",
                   help="target = this design simulated with the model (values as --design of simulate)")
    g.add_argument("--bounds", nargs="+", action="extend", metavar="NAME=LO:HI",
                   help="replace Table II/III intervals, e.g. --bounds l2=30:60 l3=300:450 (paper units)")
    g.add_argument("--weights", metavar="W", help="weights of the combined error, e.g. "
                                                  "displacement=0.4,velocity=0.3,acceleration=0.3")
    g.add_argument("--normalization", choices=("candidate", "target"),
                   help="range dividing Eq. (24): the candidate's own (the paper's, default) or the target's")
    b = p.add_argument_group("budget")
    b.add_argument("--pop", type=int, metavar="N",
                   help=f"population size = evaluations per generation (default {DEFAULT_BUDGET[0]})")
    b.add_argument("--gens", type=int, metavar="N", help=f"generations (default {DEFAULT_BUDGET[1]})")
    b.add_argument("--seed", type=int, metavar="N", help="random seed of every algorithm (default 1)")


def build_parser() -> argparse.ArgumentParser:
    """The ``flexmech`` argument parser (subcommands simulate, synthesize, pareto, report)."""
    from .. import __version__

    parser = _Parser(prog="flexmech", description="Synthesis of flexible mechanisms (a flexible slider-crank and "
                     "a flexible four-bar) by matching dynamic responses, after the paper's CADMS tool.",
                     epilog="Run 'flexmech COMMAND --help' for a command's options; docs/cli.md documents them.")
    parser.add_argument("--version", action="version", version=f"flexmech {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser, required=True)

    s = sub.add_parser("simulate", help="simulate one design and summarise its responses",
                       description="Simulate one design; print its peaks, natural frequencies, buckling ratio and "
                                   "validity; with --out write responses (CSV, JSON) and a figure.")
    s.add_argument("mechanism", nargs="?", metavar="MECHANISM", help=" or ".join(list_mechanisms()))  # the registered ones
    s.add_argument("--mechanism", metavar="PATH.toml", dest="mechanism_file",
                   help="a linkage of your own, described in a TOML file (docs/linkages.md), instead of MECHANISM")
    s.add_argument("--design", nargs="+", metavar="VALUE",
                   help="design in paper units: all values in order (slider-crank: l2,l3 mm, rho kg/m^3, E Pa, h,a mm;"
                        " four-bar: l1,l2,l3,l4 mm) or NAME=VALUE pairs (the others keep Table I's); "
                        "default: the Table I design")
    g = _add_model(s, DEFAULT_MODEL)
    g.add_argument("--paper-model", action="store_true", default=None, dest="paper_model",
                   help="same as --model paper")
    _add_output(s, default_out="none: print only", report=False)

    y = sub.add_parser(
        "synthesize", help="run one or several algorithms on a synthesis problem",
        description=f"Run the chosen algorithms on a synthesis problem (the paper's Section 4 CADMS), print a "
                    f"summary table and write results.json, figures and a report to --out. The default budget "
                    f"(--pop {DEFAULT_BUDGET[0]} --gens {DEFAULT_BUDGET[1]}) runs all seven algorithms in "
                    f"seconds; the paper's budget is --pop {PAPER_BUDGET[0]} --gens {PAPER_BUDGET[1]}.",
        epilog="example: flexmech synthesize slider-crank --synthesis combined "
               "--algorithms GA,SA,DE,PSO,ICA,ABC,AC --out results")
    y.add_argument("mechanism", nargs="?", metavar="MECHANISM", help=" or ".join(list_mechanisms()))  # the registered ones
    y.add_argument("--mechanism", metavar="PATH.toml", dest="mechanism_file",
                   help="a linkage of your own, described in a TOML file (docs/linkages.md), instead of MECHANISM")
    y.add_argument("--synthesis", metavar="RESPONSE",
                   help="slider-crank: velocity, acceleration, displacement, combined (Eqs. 26-29); four-bar: "
                        "combined (Eq. 30), crank-path, coupler-path, follower-path, coupler-deflection, "
                        "follower-deflection (default combined)")
    y.add_argument("--algorithms", metavar="LIST",
                   help=f"comma-separated among {','.join(ALGORITHMS_SINGLE)} or 'all' (default all seven)")
    _add_problem(y)
    _add_model(y, DEFAULT_MODEL)
    _add_output(y, default_out="results")

    p = sub.add_parser(
        "pareto", help="multi-objective front of the error terms, with the weighted-sum optimum marked",
        description=f"Run a multi-objective algorithm on the error terms as separate objectives, plot the front "
                    f"(2-D projections and a 3-D view) and mark the weighted-sum optimum (slider-crank: Eq. 29 "
                    f"weights 0.4/0.3/0.3; four-bar: Eq. 30, 1 each). Default budget --pop {DEFAULT_BUDGET[0]} "
                    f"--gens {DEFAULT_BUDGET[1]}; the paper's is --pop {PAPER_BUDGET[0]} --gens {PAPER_BUDGET[1]}.")
    p.add_argument("mechanism", nargs="?", metavar="MECHANISM", help=" or ".join(list_mechanisms()))  # the registered ones
    p.add_argument("--mechanism", metavar="PATH.toml", dest="mechanism_file",
                   help="a linkage of your own, described in a TOML file (docs/linkages.md), instead of MECHANISM")
    p.add_argument("--algorithm", metavar="NAME", help="NSGA2 (default) or NSGA3")
    p.add_argument("--objectives", metavar="LIST",
                   help="comma-separated error terms (default: all of the mechanism's: slider-crank displacement,"
                        "velocity,acceleration; four-bar crank-path,coupler-path,follower-path,coupler-deflection,"
                        "follower-deflection)")
    p.add_argument("--weighted-de", action="store_true", default=None, dest="weighted_de",
                   help="also run DE on the weighted single-objective problem and mark its optimum")
    _add_problem(p)
    _add_model(p, DEFAULT_MODEL)
    _add_output(p, default_out="results")

    # listed for --help only: `flexmech campaign ...` is handed to studies.campaign_main before parsing
    sub.add_parser("campaign", add_help=False,
                   help="run a statistical campaign: CONFIG.toml|paper|quick [--workers N] [--scheduler ADDRESS] "
                        "[--resume] [--store PATH] [--report DIR] (see docs/campaigns.md)")

    gu = sub.add_parser("gui", help="the same workflow in a browser: mechanism, target, bounds, algorithms, live "
                                    "convergence, results (needs the 'gui' extra; see docs/gui.md)",
                        description="Serve a local web application (Dash) for the whole workflow; runs write the "
                                    "same results directories as 'flexmech synthesize' and 'flexmech pareto'.")
    gu.add_argument("--port", type=int, default=8050, metavar="N", help="port to listen on (default 8050)")
    gu.add_argument("--host", default="127.0.0.1", metavar="H",
                    help="interface to listen on (default 127.0.0.1: this machine only; any other exposes the "
                         "application, which can run jobs and write files, to the network)")
    gu.add_argument("--no-browser", action="store_true", dest="no_browser", help="do not open a browser")
    gu.add_argument("--out", default="gui-results", metavar="DIR",
                    help="folder of the runs' results directories (default gui-results)")

    r = sub.add_parser("report", help="regenerate figures and the HTML/Markdown report of a results directory",
                       description="Regenerate the figures and the report of a results directory from its "
                                   "results.json and data/ (nothing is rerun); the directory is updated atomically.")
    r.add_argument("directory", metavar="DIR")
    r.add_argument("--mechanism", metavar="PATH.toml", dest="mechanism_file",
                   help="the TOML linkage a run of --mechanism PATH.toml was made with (registered first)")
    r.add_argument("--format", dest="formats", metavar="FMT[,FMT]",
                   help=f"figure formats among {', '.join(FIGURE_FORMATS)} (default: the run's)")
    r.add_argument("--report", metavar="html,md", default="html,md", help="reports to write (default html,md)")
    r.add_argument("--embed", action="store_true", help="embed the images in the HTML (one self-contained file)")
    r.add_argument("--quiet", "-q", action="store_true", help="print only the paths written")
    return parser


def _settings(args) -> dict:
    """The settings a command line gives explicitly (flags not given are left out)."""
    skip = {"command", "config", "target", "target_design", "paper_model", "directory", "mechanism_file",
            *_MODEL_DESTS}
    out = {k: v for k, v in vars(args).items() if k not in skip and v is not None}
    if getattr(args, "paper_model", None):
        if getattr(args, "model", None) == "full":
            raise InputError("--paper-model contradicts --model full; give one of them")
        out["model"] = "paper"
    model = {k: getattr(args, k) for k in _MODEL_DESTS if getattr(args, k, None) is not None}
    if model:
        out["model_options"] = model
    if getattr(args, "target", None) is not None:
        out["target"] = {"file": args.target}
    elif getattr(args, "target_design", None) is not None:
        out["target"] = {"design": args.target_design}
    return out


def _note(config, message):
    if not config.get("quiet"):
        print(f"flexmech: {message}", file=sys.stderr)


def _progress(config):
    if config.get("quiet"):
        return None
    return ProgressBar(sys.stderr)


def _written(config, path):
    requested = Path(config["out"]).expanduser()
    if path != requested:
        _note(config, f"{requested} already holds results; wrote {path} instead (use --force to replace it)")
    print(f"results written to {path}/")


def _write(config, results, bar):
    try:
        path = write_results(results, progress=None if bar is None else bar.stage)
    finally:
        if bar is not None:
            bar.close()
    _written(config, path)


def _cmd_simulate(args):
    if getattr(args, "mechanism_file", None) is not None:
        from ._linkage import simulate_linkage_file

        return simulate_linkage_file(args)
    config = make_config("simulate", _settings(args), config_file=args.config)
    if config["out"] is not None:
        plan_output(config["out"], config["force"])  # refuse now, not after the run
    results = simulate_design(config)
    print(format_summary(results.doc), flush=True)
    if config["out"] is not None:
        _write(config, results, _progress(config))
    return 0


def _linkage_file(args, settings):
    """``--mechanism PATH.toml``: register the user's linkage and its problems, name it in ``settings``."""
    if args.mechanism is not None:
        raise InputError(f"give either MECHANISM ({args.mechanism}) or --mechanism {args.mechanism_file}, not both")
    from ..problems import register_linkage

    try:
        settings["mechanism"] = register_linkage(args.mechanism_file)
    except (ValueError, OSError) as exc:
        raise InputError(f"--mechanism {args.mechanism_file}: {exc}") from None


def _run_and_write(command, args, runner):
    settings = _settings(args)
    if getattr(args, "mechanism_file", None) is not None:
        _linkage_file(args, settings)
    config = make_config(command, settings, config_file=args.config)
    plan_output(config["out"], config["force"])  # refuse now, not after the run
    warnings = target_warnings(config)          # model options, target, box: refused before the header
    print(format_header(config), flush=True)    # what runs, before the progress lines
    for w in warnings:
        print(f"warning: {w}", flush=True)
    print(flush=True)
    bar = _progress(config)
    try:
        results = runner(config, progress=bar)
    finally:
        if bar is not None:
            bar.close()
    print(format_summary(results.doc, heading=False), flush=True)
    _write(config, results, bar)
    return 0


def _cmd_report(args):
    if args.mechanism_file is not None:  # a user's linkage: known to this process only once registered
        from ..problems import register_linkage

        try:
            register_linkage(args.mechanism_file)
        except (ValueError, OSError) as exc:
            raise InputError(f"--mechanism {args.mechanism_file}: {exc}") from None
    formats = parse_choices(args.formats, FIGURE_FORMATS, "--format") if args.formats else None
    report = parse_choices(args.report, REPORT_FORMATS, "--report", allow_empty=True)
    bar = None if args.quiet else ProgressBar(sys.stderr)
    try:
        written = make_report(args.directory, formats=formats, report=report, embed=args.embed,
                              progress=None if bar is None else bar.stage)
    finally:
        if bar is not None:
            bar.close()
    if not args.quiet:
        print(format_summary(load_results(args.directory)))
        print()
    for w in written:
        print(w)
    return 0


def _cmd_gui(args):
    if not 0 < args.port < 65536:
        raise InputError(f"--port {args.port}: choose a port in 1..65535")
    if args.host not in ("127.0.0.1", "localhost", "::1"):
        print(f"flexmech gui: warning: listening on {args.host}: anyone who can reach this machine on port "
              f"{args.port} can run jobs and write files here", file=sys.stderr)
    try:
        from ..gui import serve
    except ImportError as exc:
        raise InputError(str(exc)) from None
    serve(host=args.host, port=args.port, open_browser=not args.no_browser, out_dir=args.out)
    return 0


_COMMANDS = {
    "simulate": _cmd_simulate,
    "synthesize": lambda a: _run_and_write("synthesize", a, run_synthesis),
    "pareto": lambda a: _run_and_write("pareto", a, run_pareto),
    "report": _cmd_report,
    "gui": _cmd_gui,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``flexmech`` command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 2 for bad input (one line on stderr, nothing written),
        130 when interrupted (Ctrl-C), 143 on SIGTERM (both remove the temporary directory).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    with sigterm_as_interrupt():  # SIGTERM unwinds like Ctrl-C: no temporary left behind
        if argv and argv[0] == "campaign":
            from ..campaigns import campaign_main

            return campaign_main(argv[1:])
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # --help, --version, or a parse error already printed
            return int(exc.code or 0)
        try:
            return _COMMANDS[args.command](args)
        except InputError as exc:
            msg = " ".join(str(exc).split())
            print(f"flexmech {args.command}: error: {msg}", file=sys.stderr)
            return 2
        except KeyboardInterrupt as exc:
            what = "terminated" if isinstance(exc, Terminated) else "interrupted"
            print(f"flexmech {args.command}: {what}; nothing was written (existing results are unchanged)",
                  file=sys.stderr)
            return 143 if isinstance(exc, Terminated) else 130
