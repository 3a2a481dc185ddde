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
