"""The documentation site builds with ``mkdocs build --strict`` (warnings are errors).

Strict mode fails on a broken link between pages, a link to a repository file outside docs/
that does not exist (checked by docs/hooks/repo_links.py), a page missing from the navigation,
or a docstring mkdocstrings cannot render. Skipped where the docs packages are not installed
(``pip install mkdocs mkdocs-material "mkdocstrings[python]"``).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _require_docs_packages():
    for name in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python"):
        pytest.importorskip(name, reason=f"{name} is not installed: pip install mkdocs mkdocs-material "
                                         "'mkdocstrings[python]' to build the docs")


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    _require_docs_packages()
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1", PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--clean",
                           "--config-file", str(ROOT / "mkdocs.yml"), "--site-dir", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"mkdocs build --strict failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}"
    return out


def test_site_builds_strict(site):
    assert (site / "index.html").is_file()


def test_every_page_is_in_the_site(site):
    pages = [p.relative_to(ROOT / "docs") for p in (ROOT / "docs").rglob("*.md")]
    assert len(pages) >= 20
    for page in pages:
        assert (site / page.with_suffix(".html")).is_file(), page


def test_api_reference_is_rendered_from_docstrings(site):
    html = (site / "api" / "mechanics.html").read_text()
    for name in ("ModelOptions", "MechanismSpec", "get_mechanism"):
        assert f'id="flexmech_problems.mechanics.{name}"' in html, name
    assert 'id="flexmech_problems.mechanics.simulate_slider_crank"' in html
    assert "Parameters" in html  # a numpydoc section, parsed
    for page, names in {
        "problems": ["get_problem", "SliderCrankSynthesis", "FourBarSynthesis"],
        "synthesis": ["Target", "normalized_rms"],
        "algorithms": ["get_algorithm", "ICA", "ABC", "ACOR", "SA"],
        "optuna": ["make_objective", "optimize_batched", "create_problem_study"],
        "campaigns": ["Campaign", "paper_row_errors"],
        "cli": ["main", "run_synthesis"],
    }.items():
        html = (site / "api" / f"{page}.html").read_text()
        for name in names:
            assert re.search(rf'id="flexmech_problems\.[\w.]*\b{name}"', html), (page, name)


def test_links_to_repository_files_are_rewritten(site):
    html = (site / "campaigns.html").read_text()
    assert 'href="../studies/quick.toml"' not in html
    assert "studies/quick.toml" in html
