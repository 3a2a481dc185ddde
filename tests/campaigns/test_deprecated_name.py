"""The campaign package's old name, ``flexmech_problems.studies``, works for one release and warns."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest


def test_old_name_warns_and_is_the_new_package(monkeypatch):
    import flexmech_problems.campaigns as campaigns

    for name in [m for m in sys.modules if m == "flexmech_problems.studies" or m.startswith("flexmech_problems.studies.")]:
        monkeypatch.delitem(sys.modules, name)
    with pytest.warns(DeprecationWarning, match=r"flexmech_problems\.studies is deprecated since flexmech-problems "
                                                r"0\.2\.0 and will be removed in 0\.3\.0; use flexmech_problems\.campaigns"):
        old = importlib.import_module("flexmech_problems.studies")
    assert old.Campaign is campaigns.Campaign and old.write_report is campaigns.write_report
    # submodules are the same module objects (a store opened through either name is one class)
    assert importlib.import_module("flexmech_problems.studies.store") is importlib.import_module(
        "flexmech_problems.campaigns.store")
    from flexmech_problems.studies.runner import RunSpec

    assert RunSpec is campaigns.RunSpec


def test_old_command_runs():
    out = subprocess.run([sys.executable, "-m", "flexmech_problems.studies", "--help"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0 and "usage: python -m flexmech_problems.studies" in out.stdout
    assert "DeprecationWarning" not in out.stdout
