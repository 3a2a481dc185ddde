"""A campaign report and its store name the package version (its one source) and the paper."""

from flexmech_problems import __version__
from flexmech_problems._citation import paper_reference
from flexmech_problems.campaigns.runner import package_versions
from flexmech_problems.campaigns.store import ResultStore


def test_campaign_report_names_version_and_paper(tmp_path, reference):
    campaign, db = reference
    text = campaign.report(db, tmp_path / "rep", command="flexmech campaign tiny.toml", figures=False).read_text()
    assert f"Made with flexmech-problems {__version__}; model and benchmark after {paper_reference()}" in text
    assert "CITATION.cff" in text


def test_store_records_the_package_version(reference):
    campaign, db = reference
    assert package_versions()["flexmech-problems"] == __version__
    with ResultStore(db) as store:
        runs = store.runs(campaign.name)
    assert runs and all(r["versions"]["flexmech-problems"] == __version__ for r in runs)
