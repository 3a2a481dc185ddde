"""`.ci/mutation.py`'s own logic: the numba guard, the files `changed` mutates, the equivalent list."""

import importlib.util
import subprocess
import textwrap
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / ".ci" / "mutation.py"


@pytest.fixture()
def mutation(tmp_path):
    spec = importlib.util.spec_from_file_location("ci_mutation", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.ROOT = tmp_path
    mod.DOC = tmp_path / "docs" / "testing.md"
    return mod


def _write(root, rel, text):
    p = root / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(textwrap.dedent(text), encoding="utf-8")


def test_the_repository_has_no_unmarked_numba_function():
    spec = importlib.util.spec_from_file_location("ci_mutation_repo", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.uncompilable_mutants() == []


def test_numba_guard_names_compiled_functions_without_the_pragma(mutation, tmp_path):
    _write(tmp_path, "flexmech_problems/mechanics/linkage/kern.py", """\
        import numba

        def _bare_py(x):
            return x + 1

        def _marked_py(x,
                       y):  # pragma: no mutate block (numba)
            return x + y

        @numba.njit
        def decorated(x):
            return x

        _njit = numba.njit(cache=True)
        _bare = _njit(_bare_py)
        _marked = numba.njit(cache=True)(_marked_py)
        """)
    _write(tmp_path, "flexmech_problems/studies/other.py", """\
        import numba

        def outside_py(x):
            return x

        f = numba.njit(outside_py)
        """)
    assert mutation.uncompilable_mutants() == ["flexmech_problems/mechanics/linkage/kern.py:3 _bare_py"]


def test_changed_lists_new_and_edited_files_of_the_mutated_packages(mutation, tmp_path):
    git = lambda *a: subprocess.run(["git", *a], cwd=tmp_path, check=True, capture_output=True)  # noqa: E731
    git("init", "-q")
    git("-c", "user.email=t@t", "-c", "user.name=t", "commit", "-q", "--allow-empty", "-m", "base")
    _write(tmp_path, "flexmech_problems/mechanics/linkage/__init__.py", "def f():\n    return 1\n")
    _write(tmp_path, "flexmech_problems/mechanics/linkage/engine.py", "def g():\n    return 2\n")
    _write(tmp_path, "flexmech_problems/gui/page.py", "def h():\n    return 3\n")
    _write(tmp_path, "flexmech_problems/problems/notes.txt", "not python\n")
    assert mutation.changed_modules("HEAD") == ("flexmech_problems.mechanics.linkage.x",
                                                "flexmech_problems.mechanics.linkage.engine.")


def test_equivalent_names_are_read_from_their_section_only(mutation, tmp_path):
    _write(tmp_path, "docs/testing.md", """\
        # Testing

        `flexmech_problems.mechanics.beam.x_f__mutmut_1` is mentioned before the list.

        ## Equivalent mutants

        | mutant | why |
        |---|---|
        | `flexmech_problems.mechanics.beam.x_f__mutmut_2` | a reason |
        | `flexmech_problems.problems._base.xǁSynthesisProblemǁdescribe__mutmut_11` | another |

        ## After

        `flexmech_problems.mechanics.beam.x_f__mutmut_3`
        """)
    assert mutation.equivalent() == {"flexmech_problems.mechanics.beam.x_f__mutmut_2",
                                     "flexmech_problems.problems._base.xǁSynthesisProblemǁdescribe__mutmut_11"}


def test_wilson_interval_against_known_values(mutation):
    # Wilson 95 % intervals (Newcombe 1998, Table I: 81/263 -> 0.2553-0.3662; 0/10 -> 0-0.2775)
    lo, hi = mutation.wilson(81, 263)
    assert lo == pytest.approx(0.2553, abs=1e-4) and hi == pytest.approx(0.3662, abs=1e-4)
    lo, hi = mutation.wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    assert mutation.wilson(0, 0) == (0.0, 1.0)


def test_the_sample_is_a_kept_prefix_of_one_seeded_order(mutation, tmp_path):
    (tmp_path / "mutants").mkdir()
    mutation.SAMPLE = tmp_path / "mutants" / "flexmech-sample.json"
    st = {f"flexmech_problems.problems.m.x_f__mutmut_{i}": "not checked" for i in range(50)}
    st["flexmech_problems.problems.m.x_f__mutmut_99"] = "killed"  # already run: not in the frame
    first = mutation.draw_sample("problems", st, 10, seed=0)
    assert len(first) == 10 and len(set(first)) == 10 and "flexmech_problems.problems.m.x_f__mutmut_99" not in first
    # a larger sample extends the same order; a new seed does not redraw a kept sample
    more = mutation.draw_sample("problems", st, 25, seed=7)
    assert more[:10] == first and len(more) == 25


def test_the_estimate_is_stratified_and_counts_equivalents_out(mutation, tmp_path):
    (tmp_path / "mutants").mkdir()
    mutation.SAMPLE = tmp_path / "mutants" / "flexmech-sample.json"
    names = [f"flexmech_problems.problems.m.x_f__mutmut_{i}" for i in range(100)]
    st = {n: "not checked" for n in names}
    st.update({f"flexmech_problems.problems.m.x_g__mutmut_{i}": "killed" for i in range(30)})  # outside the frame
    sample = mutation.draw_sample("problems", st, 20, seed=0)
    for i, n in enumerate(sample):
        st[n] = "killed" if i < 16 else "survived"
    eq = {sample[19]}  # one survivor listed as equivalent
    line = mutation.estimate("problems", st, eq)
    # frame of 100, 19 non-equivalent sampled, 16 detected: 30 + 100 * 19/20 * 16/19 = 110 of 30 + 95
    assert f"{100 * 110 / 125:.1f} %" in line
    assert "a sample of 20 of the 100 in the frame (16 detected, 1 equivalent" in line
