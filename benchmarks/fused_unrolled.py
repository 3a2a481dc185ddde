"""The unrolled coupled steps against the general ones, in one process (issue 15).

Run:  python benchmarks/fused_unrolled.py [--repeat 9] [--batch 1000]

For the default model (2 elements) of the slider-crank (``slider_crank_errors``) and of the
four-bar (``problem.evaluate``), compiles a second copy of the fused kernel with the dispatch to
``_fused_coupled_unrolled`` disabled (the general ``_fused_coupled`` route, as before the
unrolled one), checks that both give the same bytes on every output, and times both on the
process CPU clock in interleaved rounds: the whole call and, inside it, the compiled kernel. The
per-round ratios (unrolled / general) are what to read on a shared machine.
"""

from __future__ import annotations

import argparse

import _timing  # noqa: E402,F401  (pins the thread pools to one thread)

import time  # noqa: E402
import types  # noqa: E402

import numba  # noqa: E402
import numpy as np  # noqa: E402

import flexmech_problems as fm  # noqa: E402
from flexmech_problems.mechanics import _fused_four_bar as fb  # noqa: E402
from flexmech_problems.mechanics import _fused_four_bar_kernel as fbk  # noqa: E402
from flexmech_problems.mechanics import _fused_slider_crank as sc  # noqa: E402


def _recompiled(py_func, **overrides):
    # the same function compiled against its module's globals with some names replaced
    g = dict(py_func.__globals__)
    g.update(overrides)
    return numba.njit(error_model="numpy")(types.FunctionType(py_func.__code__, g, py_func.__name__ + "_general"))


def _slider_crank(batch):
    opts = {"geometric_stiffness": True, "rotating_frame": True, "slider": "elastic", "initial_state": "quasi-static"}
    p = fm.get_problem("slider-crank-combined", **opts)
    x = p.xl + (p.xu - p.xl) * np.random.default_rng(7).random((batch, p.n_var))
    tgt = {k: p._target_on_grid[k] for k in sc.FUSED_KEYS}
    general = _recompiled(sc._kernel_py, _UNROLLED_MB=-1)
    return sc, general, lambda: sc.slider_crank_errors(x, p.t, tgt, **opts)


def _four_bar(batch):
    opts = {"geometric_stiffness": True, "rotating_frame": True, "initial_state": "quasi-static"}
    p = fm.get_problem("four-bar-combined", **opts)
    x = p.xl + (p.xu - p.xl) * np.random.default_rng(7).random((batch, p.n_var))
    general = _recompiled(fbk._kernel_py, _step=_recompiled(fbk._step_py, _UNROLLED_MB=-1))
    return fb, general, lambda: p.evaluate(x, return_as_dictionary=True)


def _bytes(out):
    return {k: np.asarray(v).tobytes() for k, v in out.items() if v is not None}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--batch", type=int, default=1000)
    args = ap.parse_args(argv)
    spent = [0.0]

    def timed(kern):
        def run(*a):
            t0 = time.process_time()
            out = kern(*a)
            spent[0] += time.process_time() - t0
            return out
        return run

    print(f"batch {args.batch}, process CPU clock, {args.repeat} interleaved rounds; load average "
          f"{open('/proc/loadavg').read().split()[0]}")
    for name, setup in (("slider-crank default model, slider_crank_errors", _slider_crank),
                        ("four-bar default model, problem.evaluate", _four_bar)):
        mod, general, call = setup(args.batch)
        unrolled = mod._kernel
        try:
            outs = {}
            for route, kern in (("general", general), ("unrolled", unrolled)):
                mod._kernel = kern
                outs[route] = _bytes(call())  # compiled and warm
            same = outs["general"] == outs["unrolled"]
            ratios = []
            for _ in range(args.repeat):
                row = {}
                for route, kern in (("general", general), ("unrolled", unrolled)):
                    mod._kernel = timed(kern)
                    spent[0] = 0.0
                    t0 = time.process_time()
                    call()
                    row[route] = (time.process_time() - t0, spent[0])
                ratios.append([row["unrolled"][i] / row["general"][i] for i in (0, 1)])
        finally:
            mod._kernel = unrolled
        r = np.array(ratios)
        print(f"{name}: outputs byte-identical: {same}")
        for i, part in enumerate(("call", "kernel")):
            print(f"  unrolled / general, {part:6s}: median {np.median(r[:, i]):.3f}  "
                  f"range {r[:, i].min():.3f}-{r[:, i].max():.3f}")


if __name__ == "__main__":
    main()
