"""``flexmech simulate --mechanism PATH.toml``: one design of a user's TOML linkage.

Parsing and printing only: the linkage is read by :func:`load_linkage` and simulated by
:func:`simulate_linkage`. Until the mechanism registry reads linkages, this path stands beside
the two built-in mechanisms' (``runs.simulate_design``).
"""

from __future__ import annotations

import csv
import json
import warnings

import numpy as np

from ..mechanics.linkage import linkage_spec, load_linkage
from ..runs import DEFAULT_MODEL, InputError, atomic_directory, plan_output

__all__ = ["simulate_linkage_file"]

#: the paper's linear model (as ``--model paper`` for the built-in mechanisms)
_PAPER = {"n_elements": 2, "geometric_stiffness": False, "rotating_frame": False, "slider": "kinematic"}
_MODEL_FLAGS = ("zeta", "n_elements", "slider", "initial_state", "geometric_stiffness", "rotating_frame")


def _design(spec, values):
    names = [v[0] for v in spec.variables]
    ref = next(iter(spec.reference_designs.values()), None)
    if not values:
        if ref is None:
            raise InputError(f"--design: the linkage {spec.name!r} has no reference design ([designs] table); "
                             f"give all {len(names)} values ({', '.join(names)})")
        return np.array(ref)
    if all("=" in v for v in values):
        if ref is None:
            raise InputError(f"--design NAME=VALUE needs a reference design in the linkage file for the other "
                             f"values; give all {len(names)} values ({', '.join(names)})")
        x = np.array(ref, dtype=float)
        for item in values:
            key, _, val = item.partition("=")
            if key not in names:
                raise InputError(f"--design {item}: {key!r} is no variable of {spec.name!r} ({', '.join(names)})")
            x[names.index(key)] = _number(val, item)
        return x
    if any("=" in v for v in values):
        raise InputError("--design: give either all values in order or NAME=VALUE pairs, not both")
    if len(values) != len(names):
        raise InputError(f"--design: {len(values)} values given; {spec.name!r} has {len(names)} "
                         f"({', '.join(names)})")
    return np.array([_number(v, v) for v in values])


def _number(text, item):
    try:
        return float(text)
    except ValueError:
        raise InputError(f"--design {item}: {text!r} is not a number") from None


def simulate_linkage_file(args) -> int:
    """Run ``flexmech simulate --mechanism PATH.toml`` (``args`` from the simulate parser)."""
    if args.mechanism is not None:
        raise InputError(f"give either MECHANISM ({args.mechanism}) or --mechanism {args.mechanism_file}, not both")
    if args.config is not None:
        raise InputError("--config is not read with --mechanism PATH.toml: give the options as flags")
    try:
        spec = linkage_spec(load_linkage(args.mechanism_file))
    except ValueError as exc:
        raise InputError(f"--mechanism: {exc}") from None
    values = [v for item in (args.design or []) for v in item.split(",") if v]  # "1,2" or "1 2"
    x = _design(spec, values)
    # the command line's one default model (runs.DEFAULT_MODEL), as for the built-in mechanisms
    model = "paper" if args.paper_model else (args.model or DEFAULT_MODEL)
    if args.paper_model and args.model == "full":
        raise InputError("--paper-model contradicts --model full; give one of them")
    options = dict(_PAPER) if model == "paper" else {}
    options.update({k: getattr(args, k) for k in _MODEL_FLAGS if getattr(args, k, None) is not None})
    out = plan_output(args.out, bool(args.force)) if args.out is not None else None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            r = spec.simulate(x, **options)
        except ValueError as exc:
            raise InputError(str(exc)) from None
    for w in caught:
        print(f"warning: {w.message}")
    doc = _summary(spec, x, r, options)
    doc["file"] = str(args.mechanism_file)
    doc["model"] = model
    print(_format(doc), flush=True)
    if out is not None:
        with atomic_directory(out, replace=bool(args.force)) as tmp:
            (tmp / "results.json").write_text(json.dumps(doc, indent=2) + "\n")
            _write_csv(tmp / "responses.csv", spec, r)
        print(f"results written to {out}/")
    return 0


def _summary(spec, x, r, options):
    peaks = {}
    if r.valid:
        for name in spec.paths:  # the largest |x| or |y| reached along the path
            peaks[name] = float(np.abs(r[name]).max())
        for name in spec.deflections:
            peaks[name] = float(np.abs(r[name]).max())
    freqs = {n: [float(f) for f in r[n][:2]] for n, _, _ in spec.responses
             if n.endswith("_bending_frequencies") and np.all(np.isfinite(r[n][:2]))}
    return {"command": "simulate", "mechanism": spec.name,
            "design": {v[0]: float(val) for v, val in zip(spec.variables, x)},
            "units": {v[0]: v[1] for v in spec.variables}, "model_options": options,
            "valid": bool(r.valid), "reason": str(r.reason), "peaks_m": peaks, "bending_frequencies_hz": freqs}


def _format(doc):
    opts = ", ".join(f"{k}={v}" for k, v in doc["model_options"].items()) or "defaults"
    lines = [f"{doc['mechanism']}: " + ", ".join(f"{k} = {v:g} {doc['units'][k]}" for k, v in doc["design"].items()),
             f"model: {doc['model']} ({opts})",
             f"valid: {'yes' if doc['valid'] else 'no: ' + doc['reason']}"]
    for k, v in doc["peaks_m"].items():
        what = "peak |deflection|" if k.endswith("_deflection") else "largest |x| or |y|"
        lines.append(f"  {k}: {what} {v * 1e3:.4g} mm")
    for k, v in doc["bending_frequencies_hz"].items():
        lines.append(f"  {k}: " + ", ".join(f"{f:.4g}" for f in v) + " Hz")
    return "\n".join(lines)


def _write_csv(path, spec, r):
    units = {n: u for n, u, _ in spec.responses}
    cols, data = ["t [s]"], [r["t"]]
    for name, unit, shape in spec.responses:
        v = np.asarray(r[name])
        if shape == "(N, n_t)":
            cols.append(f"{name} [{unit}]")
            data.append(v)
        elif shape == "(N, n_t, 2)":
            cols += [f"{name}_x [{units[name]}]", f"{name}_y [{units[name]}]"]
            data += [v[:, 0], v[:, 1]]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in np.column_stack(data):
            w.writerow([f"{val:.10g}" for val in row])
