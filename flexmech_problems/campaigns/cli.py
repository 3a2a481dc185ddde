"""``flexmech campaign CONFIG.toml`` / ``python -m flexmech_problems.campaigns CONFIG.toml``."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["build_parser", "campaign_main"]


def build_parser(prog="flexmech campaign") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=prog,
        description="Run a campaign (problems x algorithms x seeds) into an SQLite store and write its report. "
                    "Schema of CONFIG.toml: docs/campaigns.md.")
    p.add_argument("config", metavar="CONFIG.toml",
                   help="campaign file, or the name of a built-in preset (paper, quick)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="local worker processes, one run each (default 1: in this process)")
    p.add_argument("--lockstep", type=int, default=1, metavar="K",
                   help="run up to K seeds of each (problem, algorithm) cell together, one evaluation call per "
                        "generation (same results; default 1: each run alone; local workers only)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed cluster, e.g. tcp://10.0.0.1:8786 (overrides --workers)")
    p.add_argument("--resume", action="store_true",
                   help="continue a campaign: skip the runs already done in the store, retry failed ones")
    p.add_argument("--store", metavar="PATH",
                   help="SQLite results file (default: the config's store, else NAME.db)")
    p.add_argument("--report", "--out", metavar="DIR", dest="report",
                   help="write report.md, statistics.json and figures there when the runs are done, replacing a "
                        "report already there (default: with --store, STORE-report beside the store; else the "
                        "config's report folder, or a new FOLDER-2, FOLDER-3, ... when it already holds a report: "
                        "a default never overwrites a report)")
    p.add_argument("--report-only", action="store_true",
                   help="write the report from the store without running anything")
    p.add_argument("--no-figures", action="store_true", help="report without figures")
    p.add_argument("--dry-run", action="store_true", help="print what would run and exit")
    p.add_argument("--quiet", action="store_true", help="no line per finished run")
    return p


def _progress(ev):
    r = ev["record"]
    if r["status"] == "done":
        what = f"best {r['best_f']:.4g} after {r['n_evals']} evaluations, {r['wall_s']:.2f} s"
    else:
        what = "FAILED: " + (r.get("message") or "").strip().splitlines()[-1]
    print(f"[{ev['i']}/{ev['n']}] {r['problem']} {r['algorithm']} seed {r['seed']}: {what}",
          file=sys.stderr, flush=True)


def _default_report(campaign, store, explicit_store):
    """Where the report goes when --report is not given, and a note when it is not the config's.

    Never over an existing report (e.g. the committed ``studies/quick/report.md``): with
    ``--store`` the report goes beside that store; else to the config's folder, or to the first
    free ``FOLDER-2``, ... when that folder already holds a report.
    """
    if explicit_store:
        base = store.with_name(f"{store.stem}-report")
    else:
        base = campaign.report_dir
        if base is None:
            return None, None
    cand, k = base, 2
    while (cand / "report.md").exists() or (cand.exists() and not cand.is_dir()):
        cand = base.with_name(f"{base.name}-{k}")
        k += 1
    note = None if cand == base else (f"{base} already holds a report; writing {cand} instead "
                                      f"(--report {base} replaces it)")
    return cand, note


def campaign_main(argv: Sequence[str] | None = None, prog: str = "flexmech campaign") -> int:
    """Entry point; returns the exit status (0 ok, 1 some runs failed, 2 bad input or an unusable
    store, 130 interrupted, 143 terminated by SIGTERM)."""
    from .._signals import sigterm_as_interrupt

    with sigterm_as_interrupt():
        return _campaign_main(argv, prog)


def _error(prog, message):
    print(f"{prog}: error: {' '.join(str(message).split())}", file=sys.stderr)
    return 2


def _campaign_main(argv, prog):
    from .._signals import Terminated
    from ..runs import InputError, check_writable
    from .campaign import Campaign, CampaignConfigError, CampaignExistsError
    from .store import StoreError

    try:
        args = build_parser(prog).parse_args(argv)
    except SystemExit as exc:  # --help or a parse error already printed
        return int(exc.code or 0)
    argv_list = list(sys.argv[1:] if argv is None else argv)
    command = " ".join(shlex.quote(a) for a in prog.split() + argv_list)
    if args.workers < 1:
        return _error(prog, f"--workers must be >= 1; got {args.workers}")
    if args.lockstep < 1:
        return _error(prog, f"--lockstep must be >= 1; got {args.lockstep}")
    try:
        campaign = Campaign.load(args.config)
    except CampaignConfigError as exc:
        return _error(prog, exc)
    store = Path(args.store).expanduser() if args.store else campaign.store_path
    note = None
    if args.report:
        report = Path(args.report).expanduser()
    else:
        report, note = _default_report(campaign, store, explicit_store=bool(args.store))
    try:
        # unusable outputs and stores are found now, before any run
        if not args.dry_run:
            if not (args.report_only and store.exists()):
                check_writable(store, "--store")
            if report is not None:
                check_writable(report, "--report")
        return _execute(args, prog, campaign, store, report, note, command)
    except (StoreError, InputError) as exc:
        return _error(prog, exc)
    except CampaignExistsError as exc:
        return _error(prog, exc)
    except KeyboardInterrupt as exc:
        what = "terminated" if isinstance(exc, Terminated) else "interrupted"
        print(f"{prog}: {what}; finished runs are in {store}; continue with --resume", file=sys.stderr)
        return 143 if isinstance(exc, Terminated) else 130


def _execute(args, prog, campaign, store, report, note, command):
    from .store import StoreError

    if store.is_dir():
        raise StoreError(f"{store}: is a directory, not a store file; give a file path such as {store / 'campaign.db'}")
    if args.dry_run:
        n = len(campaign.runs())
        pending = len(campaign.pending(store)) if store.exists() else n
        print(f"{campaign}: {n} runs, {pending} not done in {store}")
        for a in campaign.algorithms:
            print(f"  {a}: {campaign.budget(a)}")
        if report is not None:
            print(f"  report: {report}")
        return 0

    status = 0
    if not args.report_only:
        res = campaign.run(store, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                           progress=None if args.quiet else _progress, command=command, lockstep=args.lockstep)
        print(f"{campaign.name}: {res.n_done} runs done, {res.n_failed} failed, {res.n_skipped} already done, "
              f"{res.n_duplicates} written first by another process; {res.wall_s:.1f} s; store {res.store}")
        status = 0 if res.ok else 1
    elif not store.exists():
        return _error(prog, f"--report-only: no store {store}")
    if report is not None:
        if note and not args.quiet:
            print(f"{prog}: {note}", file=sys.stderr)
        if not args.quiet:
            print(f"writing the report{'' if args.no_figures else ' and its figures'} to {report}/ ...",
                  file=sys.stderr, flush=True)
        path = campaign.report(store, report, command=command, figures=not args.no_figures)
        print(f"report: {path}")
    elif args.report_only:
        return _error(prog, "--report-only needs --report DIR (the config sets no report folder)")
    return status
