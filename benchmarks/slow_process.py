"""Count the fresh processes in which the slider-crank's default model runs at half speed, and probe them.

Run:  python benchmarks/slow_process.py [--processes 600] [--slow-ms 16]

Starts ``--processes`` fresh Python processes one after another. Each times the default model's
``slider_crank_errors`` on the benchmarks' 1000 seeded designs (the best of 3 calls on the process's
CPU clock, ms) and prints one line. A process slower than ``--slow-ms`` then times, in the same
process: the call again; on the other logical core; through a second dispatcher that loads the
same cached machine code again (``cache=True``); in a new thread (another stack); five other model
variants; and through a dispatcher compiled afresh (``cache=False``). The last line counts the slow
processes. On the machine of docs/performance.md about 1 process in 370 was slow; see the
slider-crank section there for what the probes showed. ``--force`` probes every process.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import threading
import time

KEYS = ("rod_midpoint_deflection", "slider_velocity", "slider_acceleration")
DEFAULT = {"geometric_stiffness": True, "rotating_frame": True, "slider": "elastic", "initial_state": "quasi-static"}


def _child(slow_ms, force):
    import _timing  # noqa: F401  (pins the thread pools to one thread)
    import numba
    import numpy as np

    import flexmech_problems as fm
    from flexmech_problems.mechanics import _fused_slider_crank as F

    p = fm.get_problem("slider-crank-combined", **DEFAULT)
    x = p.xl + (p.xu - p.xl) * np.random.default_rng(7).random((1000, p.n_var))
    tgt = {k: p._target_on_grid[k] for k in KEYS}

    def best(**opts):
        kw = dict(p.model_options, **opts)
        F.slider_crank_errors(x, p.t, tgt, **kw)
        b = float("inf")
        for _ in range(3):
            t0 = time.process_time()
            F.slider_crank_errors(x, p.t, tgt, **kw)
            b = min(b, time.process_time() - t0)
        return round(b * 1e3, 2)

    res = {"ms": best(), "cpu": int(open("/proc/self/stat").read().rsplit(")", 1)[1].split()[36])}
    if res["ms"] > slow_ms or force:
        res["again"] = best()
        mask = os.sched_getaffinity(0)
        other = {c for c in mask if c != res["cpu"]}
        if other:
            os.sched_setaffinity(0, other)
            res["other_core"] = best()
            os.sched_setaffinity(0, mask)
        cached = F._kernel
        # the same cached object code loaded a second time (its calls bind to the first copy's
        # functions of the same names: the callees stay where they were)
        F._kernel = numba.njit(cache=True, error_model="numpy")(F._kernel_py)
        res["cache_reloaded"] = best()
        F._kernel = cached
        box = {}
        th = threading.Thread(target=lambda: box.update(ms=best()))
        th.start()
        th.join()
        res["new_thread"] = box["ms"]
        res["variants"] = {"kinematic_slider": best(slider="kinematic"),
                           "no_geometric": best(geometric_stiffness=False),
                           "no_rotating": best(rotating_frame=False),
                           "undeformed_start": best(initial_state="undeformed"),
                           "3_elements": best(n_elements=3)}
        F._kernel = numba.njit(cache=False, error_model="numpy")(F._kernel_py)
        res["compiled_afresh"] = best()
    print(json.dumps(res), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--processes", type=int, default=600)
    ap.add_argument("--slow-ms", type=float, default=16.0)
    ap.add_argument("--force", action="store_true", help="probe every process")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return _child(args.slow_ms, args.force)
    print(f"load average {os.getloadavg()[0]:.1f}", flush=True)
    slow = 0
    cmd = [sys.executable, __file__, "--child", "--slow-ms", str(args.slow_ms)] + (["--force"] if args.force else [])
    for _ in range(args.processes):
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
        print(out, flush=True)
        slow += json.loads(out)["ms"] > args.slow_ms
    print(f"{slow} of {args.processes} processes slower than {args.slow_ms} ms; load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
