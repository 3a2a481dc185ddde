"""Mutation testing of the core with mutmut 3 (configured in pyproject.toml, see docs/testing.md).

    python .ci/mutation.py run [PACKAGE ...]      # mutate and test, then print the scores
                                                  # (resumes: only mutants not yet detected run;
                                                  # --sample N: N of the mutants not yet run,
                                                  # drawn at random per package, and the score
                                                  # of the whole package estimated from them)
    python .ci/mutation.py score [PACKAGE ...]    # the scores of what has run so far
    python .ci/mutation.py survivors [PACKAGE ...]  # surviving mutants not listed as equivalent
    python .ci/mutation.py changed --base REF     # only the library files changed since REF

PACKAGE is one of mechanics, synthesis, problems, algorithms, suite (default: all five). The score of a
package is detected / (checked - equivalent): detected = killed + timeout, checked = every
mutant that ran (survivors and mutants no test reaches count against the score), equivalent =
the mutants listed in the "Equivalent mutants" table of docs/testing.md (backquoted names).
``changed`` exits 1 when a mutant of a changed file survives and is not listed as equivalent.
mutmut keeps its results in mutants/, so an interrupted run resumes where it stopped.

Where a whole package does not fit the time there is, ``run PACKAGE --sample N`` draws N of
the package's mutants that have not run yet (a seeded uniform draw, kept in
mutants/flexmech-sample.json so that a resumed run finishes the same sample) and ``score`` then
also prints an estimate of the whole package's score: stratified, with the mutants checked
before the draw counted exactly and the not-yet-run rest (the frame) represented by the sample,
with a 95 % Wilson interval for the frame's detected fraction carried through.
"""

from __future__ import annotations

import argparse
import ast
import json
import math
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("mechanics", "synthesis", "problems", "algorithms", "suite")
DOC = ROOT / "docs" / "testing.md"
DETECTED = ("killed", "timeout", "caught by type check")
UNCHECKED = ("not checked", "check was interrupted by user", "skipped")
SAMPLE = ROOT / "mutants" / "flexmech-sample.json"


def mutmut(*args, capture=False):
    cmd = [sys.executable, "-m", "mutmut", *args]
    if capture:
        return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return subprocess.run(cmd, cwd=ROOT).returncode


def statuses():
    """``{mutant name: status}`` of every mutant mutmut has generated."""
    out = {}
    for line in mutmut("results", "--all", "true", capture=True).splitlines():
        name, sep, status = line.strip().partition(": ")
        if sep and name.startswith("flexmech_problems."):
            out[name] = status.strip()
    return out


def equivalent():
    """Mutant names listed in the "Equivalent mutants" section of docs/testing.md."""
    if not DOC.exists():
        return set()
    text = DOC.read_text(encoding="utf-8")
    section = text.partition("## Equivalent mutants")[2].split("\n## ", 1)[0]
    return set(re.findall(r"`(flexmech_problems\.[^`]+__mutmut_\d+)`", section))


def package_of(name):
    parts = name.split(".")
    return parts[1] if len(parts) > 2 else ""


def score(packages, prefixes=None):
    st, eq = statuses(), equivalent()
    stale = sorted(n for n in eq if n not in st or st[n] in DETECTED)
    rows, estimates = [], []
    header = f"{'package':12s} {'mutants':>7s} {'checked':>7s} {'killed':>6s} {'timeout':>7s} " \
             f"{'survived':>8s} {'no tests':>8s} {'equiv.':>6s} {'score':>7s}"
    print(header)
    for pkg in packages:
        names = [n for n in st if package_of(n) == pkg and (prefixes is None or n.startswith(prefixes))]
        c = Counter(st[n] for n in names)
        checked = [n for n in names if st[n] not in UNCHECKED]
        n_eq = sum(1 for n in checked if n in eq and st[n] not in DETECTED)
        detected = sum(c[s] for s in DETECTED)
        denom = len(checked) - n_eq
        pct = f"{100.0 * detected / denom:6.1f}%" if denom else "     -"
        rows.append((pkg, len(names), len(checked)))
        est = estimate(pkg, st, eq) if prefixes is None else None
        if est:
            estimates.append(est)
        print(f"{pkg:12s} {len(names):7d} {len(checked):7d} {c['killed']:6d} {c['timeout']:7d} "
              f"{c['survived']:8d} {c['no tests']:8d} {n_eq:6d} {pct:>7s}"
              + ("" if len(checked) == len(names) else f"   ({len(names) - len(checked)} not run yet)"))
    for line in estimates:
        print(line)
    if stale:
        print(f"\n{len(stale)} names of docs/testing.md's equivalent list are no longer surviving "
              f"mutants (the code changed: renumber them): {', '.join(stale[:5])}{' ...' if len(stale) > 5 else ''}")
    return rows


def wilson(k, n, z=1.96):
    """95 % Wilson score interval of a proportion of ``k`` in ``n``."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def load_sample():
    return json.loads(SAMPLE.read_text(encoding="utf-8")) if SAMPLE.exists() else {}


def draw_sample(pkg, st, n, seed):
    """The first ``n`` of a seeded random order of the package's not-yet-run mutants.

    The order is drawn once and kept (mutants/flexmech-sample.json): a resumed run finishes the
    same sample, and a later ``--sample`` with a larger ``n`` extends it with the next mutants of
    the same order, so any prefix is a uniform sample of the frame.
    """
    samples = load_sample()
    info = samples.get(pkg)
    if info is None:
        frame = sorted(name for name, s in st.items() if package_of(name) == pkg and s in UNCHECKED)
        import random

        order = random.Random(f"{seed}:{pkg}").sample(frame, len(frame))
        info = samples[pkg] = {"seed": seed, "frame": frame, "order": order, "n": 0}
    info["n"] = max(info["n"], min(n, len(info["order"])))
    SAMPLE.write_text(json.dumps(samples, indent=1), encoding="utf-8")
    return info["order"][: info["n"]]


def estimate(pkg, st, eq):
    """A line estimating the whole package's score from its sample, or None.

    Stratified: the mutants not in the sample's frame (those checked before the draw, and any
    made since) are counted exactly where they have run; the frame's detected and equivalent
    fractions come from the sample. The interval carries the Wilson interval of the detected
    fraction among the sample's non-equivalent mutants (the score grows monotonically with it)
    and treats the equivalent fraction as known.
    """
    info = load_sample().get(pkg)
    if not info:
        return None
    frame = set(info["frame"]) & set(st)
    names = info["order"][: info["n"]]
    sample = [n for n in names if n in st and st[n] not in UNCHECKED]
    if not sample:
        return f"{pkg}: sample of {len(names)} drawn, none run yet"
    outside = [n for n in st if package_of(n) == pkg and n not in frame and st[n] not in UNCHECKED]
    d_out = sum(st[n] in DETECTED for n in outside)
    e_out = sum(n in eq and st[n] not in DETECTED for n in outside)
    k = sum(st[n] in DETECTED for n in sample)
    e = sum(n in eq and st[n] not in DETECTED for n in sample)
    n = len(sample)
    n_frame = len(frame)

    # the frame's non-equivalent mutants, estimated; p: their detected fraction
    n_ne = n - e
    frame_ne = n_frame * n_ne / n

    def sc(p):
        denom = len(outside) - e_out + frame_ne
        return 100.0 * (d_out + frame_ne * p) / denom if denom else float("nan")

    lo, hi = wilson(k, n_ne)
    mid = k / n_ne if n_ne else float("nan")
    unrun = sum(1 for m in st if package_of(m) == pkg and st[m] in UNCHECKED and m not in frame)
    return (f"{pkg}: whole-package estimate {sc(mid):.1f} % (95 % interval {sc(lo):.1f}-{sc(hi):.1f} %): "
            f"{len(outside)} mutants checked outside the sample's frame ({d_out} detected, {e_out} "
            f"equivalent) + a sample of {n} of the {n_frame} in the frame ({k} detected, {e} "
            f"equivalent, {len(names) - n} of the sample not run yet)"
            + (f"; {unrun} mutants made after the draw not run" if unrun else ""))


def survivors(packages, prefixes=None):
    st, eq = statuses(), equivalent()
    return sorted(n for n, s in st.items() if s in ("survived", "no tests", "suspicious", "segfault")
                  and package_of(n) in packages and n not in eq
                  and (prefixes is None or n.startswith(prefixes)))


def changed_modules(base):
    """Dotted module names of the mutated packages' files changed since ``base`` (committed or not)."""
    diff = subprocess.run(["git", "diff", "--name-only", base, "--", "flexmech_problems"], cwd=ROOT,
                          capture_output=True, text=True, check=True).stdout.split()
    # new files not yet added to git: `git diff` does not list them
    diff += subprocess.run(["git", "ls-files", "--others", "--exclude-standard", "--", "flexmech_problems"],
                           cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    mods = []
    for path in sorted(set(diff)):
        p = Path(path)
        if p.suffix == ".py" and len(p.parts) >= 3 and p.parts[1] in PACKAGES and (ROOT / p).exists():
            if p.stem == "__init__":
                # mutmut names a package's own functions "pkg.x_f__mutmut_N" (no "__init__")
                mods.append(".".join(p.parent.parts) + ".x")
            else:
                mods.append(".".join(p.with_suffix("").parts) + ".")
    return tuple(mods)


def _jit_name(func):
    """The name of a call's callee if it is a numba compiler (``njit``, ``numba.njit(...)``,
    an alias such as ``_njit``), else None."""
    while isinstance(func, ast.Call):  # numba.njit(cache=True)(f)
        func = func.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
    return name if "jit" in name.lower() else None


def uncompilable_mutants():
    """Functions of the mutated packages that numba compiles but mutmut would mutate.

    numba cannot compile mutmut's trampolines, so such a function makes the clean run fail (as
    the fused slider-crank kernel did): every function passed to ``njit``/``jit`` must carry
    ``# pragma: no mutate block`` on its ``def`` line (the line of its colon). Decorated
    functions are left alone by mutmut and need nothing. Returns ``["file:line name", ...]``.
    """
    defs, compiled = {}, set()
    for pkg in PACKAGES:
        for path in sorted((ROOT / "flexmech_problems" / pkg).rglob("*.py")):
            src = path.read_text(encoding="utf-8")
            lines = src.splitlines()
            tree = ast.parse(src, filename=str(path))
            for node in ast.walk(tree):
                if isinstance(node, ast.FunctionDef) and not node.decorator_list:
                    header = "\n".join(lines[node.lineno - 1:node.body[0].lineno - 1])
                    defs.setdefault(node.name, []).append(
                        (f"{path.relative_to(ROOT)}:{node.lineno}", "no mutate block" in header))
                elif isinstance(node, ast.Call) and _jit_name(node.func) and node.args:
                    arg = node.args[0]
                    if isinstance(arg, ast.Name):
                        compiled.add(arg.id)
    return sorted(f"{where} {name}" for name in compiled for where, ok in defs.get(name, ()) if not ok)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("command", choices=("run", "score", "survivors", "changed"))
    ap.add_argument("packages", nargs="*", default=[], help=f"among {', '.join(PACKAGES)} (default: all)")
    ap.add_argument("--base", default="origin/main", help="git revision for `changed` (default origin/main)")
    ap.add_argument("--sample", type=int, default=0, help="`run` on a package subset: only N mutants drawn at random")
    ap.add_argument("--seed", type=int, default=0, help="seed of --sample (default 0)")
    ap.add_argument("--max-children", type=int, default=None, help="parallel mutants (mutmut's default: all cores)")
    a = ap.parse_args(argv)
    bad = [p for p in a.packages if p not in PACKAGES]
    if bad:
        ap.error(f"unknown package(s) {', '.join(bad)}; choose among {', '.join(PACKAGES)}")
    packages = tuple(a.packages) or PACKAGES
    extra = ["--max-children", str(a.max_children)] if a.max_children else []
    if a.command in ("run", "changed"):
        bad_jit = uncompilable_mutants()
        if bad_jit:
            print("numba compiles these functions, which mutmut would mutate (its trampolines do not "
                  "compile): mark each `def` with `# pragma: no mutate block`:\n  " + "\n  ".join(bad_jit))
            return 2
    if a.command == "changed":
        mods = changed_modules(a.base)
        if not mods:
            print(f"no file of {', '.join(PACKAGES)} changed since {a.base}: nothing to mutate")
            return 0
        print("mutating:", ", ".join(m.rstrip(".").removesuffix(".x") for m in mods))
        rc = mutmut("run", *extra, *(m + "*" for m in mods))
        if rc:
            print(f"mutmut run failed (exit {rc}): no scores")
            return rc
        score(sorted({m.split(".")[1] for m in mods}), mods)
        left = survivors(PACKAGES, mods)
        for n in left:
            print("survived:", n)
        return 1 if left else 0
    rc = 0
    if a.command == "run":
        if packages == PACKAGES:
            rc = mutmut("run", *extra)  # everything configured; resumes, reruns what changes touched
        else:
            # mutmut reruns every mutant named on its command line: name only those of these
            # packages not yet detected (first run: the packages' patterns)
            known = statuses() if (ROOT / "mutants").is_dir() else {}
            todo = [n for n, s in known.items() if package_of(n) in packages and s not in DETECTED]
            if not known:
                todo = [f"flexmech_problems.{p}.*" for p in packages]
            elif a.sample:
                # a seeded uniform sample of what has not run: an unbiased estimate of the
                # score where the whole run does not fit the time there is (score prints it)
                # (a sampled mutant that survived runs again: tests may have been added since;
                # a listed equivalent one runs only when it has no verdict yet)
                eq = equivalent()
                todo = [m for p in packages for m in draw_sample(p, known, a.sample, a.seed)
                        if known.get(m) not in DETECTED and (m not in eq or known.get(m) in UNCHECKED)]
            if todo:
                rc = mutmut("run", *extra, *todo)
    if a.command == "run" and rc:
        # e.g. the clean run failed: the table would only say "not run yet"
        print(f"mutmut run failed (exit {rc}); the scores of what had run before:")
        score(packages)
        return rc
    if a.command == "survivors":
        for n in survivors(packages):
            print(n)
        return 0
    score(packages)
    return 0


if __name__ == "__main__":
    sys.exit(main())
