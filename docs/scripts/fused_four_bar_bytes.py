"""Every output of the fused four-bar evaluation, written for a byte-for-byte comparison of two checkouts
(docs/performance.md, "Fused four-bar evaluation").

Run from each checkout's root:  python docs/scripts/fused_four_bar_bytes.py dump OUT.npz
then:                            python docs/scripts/fused_four_bar_bytes.py compare A.npz B.npz

``dump`` evaluates, for the paper preset, the default model and five other option sets (rotating
frame only, geometric stiffness only, the undeformed start, 3 elements, no damping), designs of
the Table III box and a quarter as many from a wider box (0.5 of the lower to 1.6 of the upper
bounds: non-Grashof, buckling and diverging designs), through ``four_bar_errors`` (both
normalisations: validity, buckling and deflection ratios, errors) and through
``get_problem("four-bar-combined", **options).evaluate`` (F and G), and the errors again in a
permuted batch (returned to the original order) and in slices of 7 designs (a row must not depend
on its batch). ``compare`` says which arrays differ in a byte and, for those, the largest
relative change of their finite entries and the count of entries NaN in only one of the two.
Import the checkout to measure first on ``sys.path`` (``PYTHONPATH=<checkout>``).
"""

from __future__ import annotations

import sys
import warnings
import zlib

import numpy as np

#: option set: (model options, designs from the Table III box)
OPTION_SETS = {
    "paper": ({}, 4000),
    "default": ({"geometric_stiffness": True, "rotating_frame": True, "initial_state": "quasi-static"}, 4000),
    "rotating_only": ({"geometric_stiffness": False, "rotating_frame": True}, 1000),
    "geometric_only": ({"geometric_stiffness": True, "rotating_frame": False}, 1000),
    "undeformed": ({"geometric_stiffness": True, "rotating_frame": True, "initial_state": "undeformed"}, 1000),
    "three_elements": ({"geometric_stiffness": True, "rotating_frame": True, "n_elements": 3}, 500),
    "no_damping": ({"geometric_stiffness": True, "rotating_frame": True, "zeta": 0.0}, 500),
}


def dump(path):
    import flexmech_problems as fm
    from flexmech_problems.mechanics._fused_four_bar import FUSED_KEYS, four_bar_errors

    warnings.simplefilter("ignore")  # designs outside the box warn
    out = {}
    for name, (opts, n) in OPTION_SETS.items():
        p = fm.get_problem("four-bar-combined", **opts)
        rng = np.random.default_rng(zlib.crc32(name.encode()))
        x = p.xl + (p.xu - p.xl) * rng.random((n, p.n_var))
        wide = 0.5 * p.xl + (1.6 * p.xu - 0.5 * p.xl) * rng.random((n // 4, p.n_var))
        X = np.vstack([x, wide])
        tgt = {k: p._target_on_grid[k] for k in FUSED_KEYS}
        for norm in ("candidate", "target"):
            for k, v in four_bar_errors(X, p.t, tgt, normalization=norm, **p.model_options).items():
                out[f"{name}/{norm}/{k}"] = np.asarray(v)
        out[f"{name}/evaluate/F"], out[f"{name}/evaluate/G"] = p.evaluate(X, return_values_of=["F", "G"])
        perm = rng.permutation(X.shape[0])
        back = np.argsort(perm)
        r = four_bar_errors(X[perm], p.t, tgt, **p.model_options)
        out[f"{name}/permuted/errors"], out[f"{name}/permuted/valid"] = r["errors"][back], r["valid"][back]
        for lo in range(0, 63, 7):
            out[f"{name}/slice{lo}/errors"] = four_bar_errors(X[lo : lo + 7], p.t, tgt, **p.model_options)["errors"]
        print(f"{name}: {X.shape[0]} designs, {int(out[f'{name}/candidate/valid'].sum())} valid", flush=True)
    np.savez(path, **out)


def compare(path_a, path_b):
    a, b = np.load(path_a), np.load(path_b)
    if sorted(a.files) != sorted(b.files):
        raise SystemExit("the two files hold different arrays")
    differ = 0
    for k in sorted(a.files):
        x, y = a[k], b[k]
        if x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes():
            continue
        differ += 1
        with np.errstate(all="ignore"):
            xf, yf = np.asarray(x, float), np.asarray(y, float)
            fin = np.isfinite(xf) & np.isfinite(yf)
            rel = np.max(np.abs(xf[fin] - yf[fin]) / np.maximum(np.abs(xf[fin]), 1e-300)) if fin.any() else 0.0
        print(f"differs: {k}: largest relative change {rel:.2e}, NaN in one only: "
              f"{int((np.isnan(xf) != np.isnan(yf)).sum())}")
    print(f"{len(a.files)} arrays, {differ} differ" + ("" if differ else ": all byte-identical"))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "dump":
        dump(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        compare(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit(__doc__)
