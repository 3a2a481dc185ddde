"""One design, one call: our simulators' cost against Exudyn's for the same slider-crank run.

Run:  python benchmarks/single_design.py [--repeat 30] [--exudyn] [--rounds 3] [--dt-tolerance 0.25]
      [--no-reference-step]

First times one call of ``simulate_slider_crank`` for the Table I design (every response, 121
outputs over 0.48 s, default model) with 2, 4 and 8 elements, the fused kernel's errors for the
same design and one four-bar call, best of ``--repeat`` (wall and process CPU time).

Then the comparison with Exudyn on one design at equal accuracy, in the conditions of the stored
Exudyn reference ``tests/data/exudyn_SC1.npz`` (Table I design, undeformed start, zero damping;
32 ANCF cable elements, generalized-alpha, dt = 2.5e-6 s): our ``simulate_slider_crank`` with
``zeta=0, initial_state="undeformed"`` (the options of docs/scripts/validation.py) and 2, 4, 8,
16 elements, and, with ``--exudyn`` and Exudyn installed (the ``validation`` extra), Exudyn's own
runs of that model, built by ``tests/data/make_exudyn_reference.py`` (imported by path; its
sensors here record on the 121-point grid, which leaves every step size open), with 2, 4, 8
elements at the coarsest step that is converged for that mesh (halving from 1 ms until halving
changes the rod deflection by at most ``--dt-tolerance`` of its error against the reference),
and with 2 and 4 elements at the reference's step (which the slider's velocity and acceleration
need: they carry the undamped 846 Hz ringing of the undeformed start, whose phase error grows
with the step). Every run's accuracy is the normalised RMS of Eq. 24
(``synthesis.normalized_rms``, divided by the reference's range) of the rod midpoint deflection,
slider velocity and slider acceleration against the stored reference. The speed-up for each
Exudyn run is its time divided by that of our fastest run at least as accurate: in the
deflection, and in all three responses. Exudyn and our calls are timed in ``--rounds``
alternating rounds (the best kept), so that both see the same load on a shared machine. A call
is a whole run (Exudyn: building the model in Python, solving, reading the sensors); the
"solver ms" column is Exudyn's ``Assemble`` + ``SolveDynamic`` alone (wall clock).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import time
from pathlib import Path

from _timing import best_time  # noqa: E402  (pins the thread pools to one thread)

import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics._fused_slider_crank import FUSED_KEYS, slider_crank_errors  # noqa: E402
from flexmech_problems.synthesis import normalized_rms  # noqa: E402
from fused import _cpu  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "exudyn_SC1.npz"
EXUDYN_SCRIPT = ROOT / "tests" / "data" / "make_exudyn_reference.py"
TABLE_I = np.array([50.0, 350.0, 2660.0, 71e9, 1.5, 24.0])
FOUR_BAR = np.array([285.0, 100.0, 250.0, 250.0])
# the conditions Exudyn models (and the stored reference was made in)
EXUDYN_OPTIONS = {"zeta": 0.0, "initial_state": "undeformed"}
CHANNELS = ("rod_midpoint_deflection", "slider_velocity", "slider_acceleration")
SHORT = {"rod_midpoint_deflection": "deflection", "slider_velocity": "velocity",
         "slider_acceleration": "acceleration"}
ELEMENTS = (2, 4, 8)          # Exudyn's meshes
OUR_ELEMENTS = (2, 4, 8, 16)  # 16: where our model's difference from the exact one levels off
REFERENCE_STEP_ELEMENTS = (2, 4)
FIRST_STEP = 1e-3      # s; halved: every step divides the 4 ms output step and the 0.48 s run
SMALLEST_STEP = 2.5e-6  # s; the search stops before a step finer than the reference's own


def accuracy(run, reference):
    """Eq. 24 error of each of ``CHANNELS`` of ``run`` against ``reference`` (both on the same grid),
    divided by the reference's range (``normalization="target"``: the reference is fixed, so every
    run is measured with the same yardstick, as docs/validation.md does)."""
    return {k: float(normalized_rms(np.asarray(run[k])[None], reference[k], normalization="target")[0])
            for k in CHANNELS}


def load_exudyn_script():
    """tests/data/make_exudyn_reference.py as a private module, or None without Exudyn."""
    spec = importlib.util.spec_from_file_location("_make_exudyn_reference", EXUDYN_SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
    except ImportError:
        return None
    # record the sensors on the 121-point output grid instead of every 0.1 ms, so that steps
    # coarser than 0.1 ms work; the solution is the same (checked bit for bit at dt = 0.1 ms)
    mod.N_FINE = mod.N_COARSE
    mod.SENSOR_PERIOD = mod.T_END / (mod.N_COARSE - 1)
    return mod


def exudyn_run(mod, design, n_el, dt):
    """Exudyn's channels on the 121-point grid: the reference script's model, solver and settings
    (rho_inf = 0.95, Newton tolerances) at ``n_el`` elements and step ``dt`` (s)."""
    ch, info = mod.run_slider_crank(list(design), n_el, dt, mod.REF["rho_inf"])
    ch["solve_s"] = info["cpu_s"]  # the script's name; it is the wall time of Assemble + SolveDynamic
    return ch


def converged_step(mod, design, n_el, reference, tolerance):
    """The coarsest step of the halving sequence from ``FIRST_STEP`` whose deflection differs from
    the previous (twice coarser) step's by at most ``tolerance`` times its own error against the
    reference: the step's share of the error is then small against the mesh's (a quarter at most
    with the default 0.25). The deflection is the criterion because it is what the mesh decides;
    the slider's acceleration would need the reference's own step (its phase error, see the module
    docstring). Returns the step (None if not found down to ``SMALLEST_STEP``) and the trials
    (step, error, change)."""
    trials, previous, dt = [], None, FIRST_STEP
    while dt >= SMALLEST_STEP:
        t0 = time.process_time()
        ch = exudyn_run(mod, design, n_el, dt)
        cpu = time.process_time() - t0
        err = accuracy(ch, reference)["rod_midpoint_deflection"]
        change = np.nan if previous is None else accuracy(ch, previous)["rod_midpoint_deflection"]
        trials.append((dt, err, change, cpu))
        if change <= tolerance * err:
            return dt, trials
        previous, dt = ch, dt / 2
    return None, trials


def _timed(fn, calls, best):
    """Run ``fn`` ``calls`` times, keeping the best wall and CPU time of one call in ``best`` (and,
    for Exudyn, the best wall time of its solver call alone)."""
    for _ in range(calls):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        c, w = time.process_time() - c0, time.perf_counter() - w0
        best[0], best[1] = min(best[0], w), min(best[1], c)
        best[2] = min(best[2], out.get("solve_s", np.nan))


def _cpu_best(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def _cpu_name():
    """The CPU's model name (``fused._cpu``), and LLVM's name for its generation (``znver5``...):
    "AMD EPYC" alone covers generations whose speeds differ."""
    import llvmlite.binding  # numba's; already loaded with it

    return f"{_cpu()} ({llvmlite.binding.get_host_cpu_name()})"


def our_side(repeat):
    """Today's table: one call of each simulator, default model (no Exudyn involved)."""
    ref = fm.simulate_slider_crank(TABLE_I)
    targets = {k: ref[k] for k in FUSED_KEYS}
    runs = {
        "simulate_slider_crank, 2 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=2),
        "simulate_slider_crank, 4 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=4),
        "simulate_slider_crank, 8 elements": lambda: fm.simulate_slider_crank(TABLE_I, n_elements=8),
        "fused slider-crank errors, 2 elements": lambda: slider_crank_errors(TABLE_I[None], None, targets),
        "simulate_four_bar, 2 elements": lambda: fm.simulate_four_bar(FOUR_BAR, n_elements=2),
    }
    print(f"{'one design, default model':40s} {'wall ms':>9s} {'CPU ms':>9s}")
    for name, fn in runs.items():
        fn()
        wall = best_time(fn, repeat)
        cpu = _cpu_best(fn, repeat)
        print(f"{name:40s} {1e3 * wall:9.2f} {1e3 * cpu:9.2f}")


def _fmt_time(s):
    return f"{1e3 * s:10.2f}" if s < 10 else f"{1e3 * s:10.0f}"


def comparison(args, mod):
    """Exudyn against our simulator on the stored reference's design and conditions."""
    reference = dict(np.load(REFERENCE))
    design = reference["design"]
    assert np.array_equal(design, TABLE_I), design  # the stored SC1 is the Table I design
    grid = reference["t"]
    assert np.allclose(grid, fm.default_time_grid(), rtol=0, atol=1e-15)
    start = time.perf_counter()

    variants = {}   # name -> (kind, callable, calls per round, label)
    for n in OUR_ELEMENTS:
        variants[f"ours {n}"] = ("ours", lambda n=n: fm.simulate_slider_crank(
            design, n_elements=n, **EXUDYN_OPTIONS), args.repeat,
            f"simulate_slider_crank, {n} el.")
    if mod is not None:
        print(f"Exudyn {mod.exu.__version__}: the time step of each mesh, halved from {FIRST_STEP * 1e3:g} ms "
              f"until the deflection changes by <= {args.dt_tolerance:g} x its error against the reference")
        print(f"{'elements':>10s} {'step us':>10s} {'deflection err':>15s} {'change':>10s} {'CPU ms (one run)':>17s}")
        for n in ELEMENTS:
            dt, trials = converged_step(mod, design, n, reference, args.dt_tolerance)
            for t, e, c, cpu in trials:
                mark = "  <- converged" if t == dt else ""
                print(f"{n:10d} {t * 1e6:10g} {e:15.2e} {'' if np.isnan(c) else f'{c:.1e}':>10s} "
                      f"{1e3 * cpu:17.0f}{mark}")
            if dt is None:
                print(f"{n:10d}  not converged down to {SMALLEST_STEP * 1e6:g} us")
            if dt is not None:
                variants[f"exudyn {n} {dt}"] = ("exudyn", lambda n=n, dt=dt: exudyn_run(mod, design, n, dt), 1,
                                                f"Exudyn ANCF, {n} el., dt {dt * 1e6:g} us")
        if not args.no_reference_step:
            dt = float(reference["dt"])
            for n in REFERENCE_STEP_ELEMENTS:
                variants[f"exudyn {n} {dt}"] = ("exudyn", lambda n=n, dt=dt: exudyn_run(mod, design, n, dt), 1,
                                                f"Exudyn ANCF, {n} el., dt {dt * 1e6:g} us (ref.)")

    errors = {}
    for name, (kind, fn, _, _) in variants.items():
        errors[name] = accuracy(fn(), reference)   # also the warm-up (numba compilation)
    best = {name: [np.inf, np.inf, np.inf] for name in variants}
    for _ in range(args.rounds):
        for name, (kind, fn, calls, _) in variants.items():
            _timed(fn, calls, best[name])

    print(f"\none design against Exudyn's 32-element reference ({REFERENCE.name}): Table I slider-crank, "
          f"undeformed start, zero damping; best of {args.rounds} alternating rounds "
          f"(ours: best of {args.repeat} calls per round)")
    print(f"{'run':40s} {'wall ms':>10s} {'CPU ms':>10s} {'solver ms':>10s}   "
          + " ".join(f"{SHORT[k] + ' err':>16s}" for k in CHANNELS))
    for name, (kind, _, _, label) in variants.items():
        w, c, s = best[name]
        print(f"{label:40s} {_fmt_time(w)} {_fmt_time(c)} {_fmt_time(s) if s < np.inf else '':>10s}   "
              + " ".join(f"{errors[name][k]:16.2e}" for k in CHANNELS))

    if mod is not None:
        ours = [name for name in variants if variants[name][0] == "ours"]
        print("\nspeed-up at equal or better accuracy (Exudyn's time / our fastest run at least as "
              "accurate; CPU clock, wall clock in brackets)")
        for name, (kind, _, _, label) in variants.items():
            if kind != "exudyn":
                continue
            parts = []
            for what, keys in (("in the deflection", CHANNELS[:1]), ("in all three", CHANNELS)):
                ok = [o for o in ours if all(errors[o][k] <= errors[name][k] for k in keys)]
                if not ok:
                    parts.append(f"{what}: none of ours")
                    continue
                o = min(ok, key=lambda o: best[o][1])
                parts.append(f"{what}: {variants[o][3].split(', ')[1]} "
                             f"{best[name][1] / best[o][1]:.0f}x ({best[name][0] / best[o][0]:.0f}x)")
            print(f"  {label:40s} " + "; ".join(parts))
    print(f"\ncomparison took {time.perf_counter() - start:.1f} s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=30, help="calls of each of our runs (per round)")
    ap.add_argument("--exudyn", action="store_true",
                    help="also run and time Exudyn (optional dependency: the validation extra)")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds of the comparison")
    ap.add_argument("--dt-tolerance", type=float, default=0.25,
                    help="Exudyn's step is converged when halving it changes the deflection by at "
                         "most this fraction of its error against the reference")
    ap.add_argument("--no-reference-step", action="store_true",
                    help="skip Exudyn's runs at the reference's step (2.5 us, a few seconds each)")
    args = ap.parse_args(argv)
    print(f"{_cpu_name()}, {os.cpu_count()} logical cores; python {platform.python_version()}, "
          f"numpy {np.__version__}; threads pinned to 1; load average {os.getloadavg()[0]:.1f}")
    our_side(args.repeat)
    print()
    mod = None
    if args.exudyn:
        mod = load_exudyn_script()
        if mod is None:
            print("Exudyn is not installed (pip install exudyn, or the validation extra): "
                  "only our side is printed\n")
    else:
        print("(--exudyn adds Exudyn's runs of the same model, timed on this machine)\n")
    comparison(args, mod)


if __name__ == "__main__":
    main()
