#!/usr/bin/env bash
# The four mutants that survived the first mutation trial (issue "Tests that catch
# regressions"), re-applied by hand one at a time on a scratch copy of the repository: each
# must make at least one test fail. Prints one line per mutant; exits 1 if one survives.
#   bash .ci/hand_mutants.sh
set -uo pipefail
cd "$(dirname "$0")/.."
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
survivors=0
try() {  # label, file, sed expression, test paths...
  local label=$1 file=$2 expr=$3
  shift 3
  rm -rf "$scratch/copy" && mkdir "$scratch/copy"
  cp -r flexmech_problems tests pyproject.toml "$scratch/copy/"
  sed -i "$expr" "$scratch/copy/$file"
  if cmp -s "$file" "$scratch/copy/$file"; then
    echo "NOT APPLIED  $label ($file)"; survivors=$((survivors + 1)); return
  fi
  # run from the copy: its flexmech_problems comes first on sys.path
  (cd "$scratch/copy" && python -m pytest -q -x -p no:cacheprovider "$@" > "$scratch/out" 2>&1)
  if [ $? -eq 1 ]; then
    echo "killed       $label: $(grep -m1 '^FAILED' "$scratch/out" | cut -c1-140)"
  else
    echo "SURVIVED     $label: $(tail -1 "$scratch/out")"; survivors=$((survivors + 1))
  fi
}
try "slider-crank simulator drops zeta" flexmech_problems/mechanics/slider_crank.py \
    's/return propagate_fast(w_all, zeta,/return propagate_fast(w_all, 0.0,/' tests/mechanics/test_damping.py
try "four-bar simulator drops zeta" flexmech_problems/mechanics/four_bar.py \
    's/return propagate_fast(w_all, zeta,/return propagate_fast(w_all, 0.0,/' tests/mechanics/test_damping.py
try "rotating-frame term dropped (every link)" flexmech_problems/mechanics/_link.py \
    's/        if w is not None:/        if False:/' tests/mechanics/test_exudyn_reference.py
try "rotating-frame term dropped (four-bar coupler)" flexmech_problems/mechanics/four_bar.py \
    's/k\["w3"\] if rotating_frame else None/None/' tests/mechanics/test_exudyn_reference.py
try "rotating-frame term dropped (four-bar follower)" flexmech_problems/mechanics/four_bar.py \
    's/k\["w4"\] if rotating_frame else None/None/' tests/mechanics/test_exudyn_reference.py
try "rotating-frame term dropped (slider-crank rod)" flexmech_problems/mechanics/slider_crank.py \
    's/k\["w3"\] if rotating_frame else None/None/' tests/mechanics/test_exudyn_reference.py
try "path error: max of x and y instead of their sum (Eq. 30)" flexmech_problems/synthesis/error.py \
    's/sq = sq\[:, 0\] + sq\[:, 1\]/sq = np.maximum(sq[:, 0], sq[:, 1])/' tests/synthesis/test_error.py
try "Eq. 25 always feasible" flexmech_problems/problems/slider_crank.py \
    's|g = \[X\[:, 0\] / X\[:, 1\] - 1.0\]|g = [np.minimum(X[:, 0] / X[:, 1] - 1.0, -1e-9)]|' tests/problems/test_problems.py
# mutants of functions numba compiles (mutmut leaves them alone, see docs/testing.md), and
# survivors of the mutmut runs whose code changed since
try "slider guide: the second rate of 1/cos th3 dropped" flexmech_problems/mechanics/slider_crank.py \
    's/udd \* f + 2 \* ud \* fd + u \* fdd/udd * f + 2 * ud * fd/' tests/mechanics/test_elastic_slider.py
try "slider guide: the first rate of 1/cos th3 dropped" flexmech_problems/mechanics/slider_crank.py \
    's/ud \* f + u \* fd, /ud * f, /' tests/mechanics/test_elastic_slider.py
try "slider guide: 2 s3^2 w3^2 / c3^3 dropped from the second rate" flexmech_problems/mechanics/slider_crank.py \
    's| + 2.0 \* s3\*\*2 \* w3\*\*2 / c3\*\*3||' tests/mechanics/test_elastic_slider.py
try "elastic slider: load M a times cos th3 instead of over it" flexmech_problems/mechanics/slider_crank.py \
    's|(mu_s \* k\["a"\] / c3)|(mu_s * k["a"] * c3)|' tests/mechanics/test_elastic_slider.py
try "slider-crank: the rerun of parametrically unstable rods (buckles & gone)" flexmech_problems/mechanics/slider_crank.py \
    's/buckles = buckles | gone/buckles = buckles \& gone/' tests/mechanics/test_slider_crank_stability.py
try "four-bar joint C: the follower elongation's N2 / 3 term as N2 / 4" flexmech_problems/mechanics/four_bar.py \
    's|lk\["N"\]\[:, 2\] / 3)|lk["N"][:, 2] / 4)|' tests/mechanics/test_four_bar_joint.py
try "four-bar: a diverging link masked only if it also buckles" flexmech_problems/mechanics/four_bar.py \
    's/unstable = unstable | diverged(q, scale)/unstable = unstable \& diverged(q, scale)/' tests/mechanics/test_four_bar_stability.py
[ "$survivors" -eq 0 ]
