"""The report of a tiny campaign: statistics tables, tests, figures, and every paper table."""

import json

from flexmech_problems.campaigns.report import paper_comparison, qualitative_comparison


def test_report_has_the_tables_figures_and_every_paper_table(tmp_path, reference):
    campaign, db = reference
    path = campaign.report(db, tmp_path / "rep", command="flexmech campaign tiny.toml --report rep")
    text = path.read_text()
    assert path.name == "report.md"
    for needle in ("# Campaign `tiny`", "24 of 24 runs done", "## Statistics per problem",
                   "### slider-crank-velocity", "### four-bar-combined",
                   "| algorithm | runs | best | median | mean | std | mu | sigma |",
                   "Friedman test across 3 algorithms over 4 seeds", "Holm", "Evaluations to reach",
                   "## Comparison with the paper", "## Qualitative performance",
                   "Excellent** < 0.0003 <= **Moderated** < 0.01 <= **Limited**",
                   "`flexmech campaign tiny.toml --report rep`", "CPUs", "pymoo 0.", "numpy "):
        assert needle in text, needle
    for title in ("Table AII", "Table AIII", "Table AIV", "Table AV", "Table IV", "Table V ", "Table VI ", "Table VII"):
        assert f"### {title}" in text, title
    # the tiny campaign has the velocity and four-bar syntheses only
    assert text.count("Not in this campaign") == 4
    for alg in ("GA", "PSO", "AC"):
        assert f"| {alg} | 4 |" in text
    figs = sorted(p.name for p in (tmp_path / "rep" / "figures").iterdir())
    assert figs == sorted(f"{p}-{k}.png" for p in campaign.problems for k in ("histograms", "convergence", "radar"))
    for f in figs:
        assert (tmp_path / "rep" / "figures" / f).read_bytes()[:4] == b"\x89PNG" and f"(figures/{f})" in text
    stats = json.loads((tmp_path / "rep" / "statistics.json").read_text())
    assert set(stats["problems"]) == set(campaign.problems)


def test_paper_comparison_rows(reference):
    campaign, db = reference
    stats = campaign.statistics(db)
    comp = paper_comparison(stats)
    assert list(comp) == ["table_AII_velocity_synthesis", "table_AIII_displacement_synthesis",
                          "table_AIV_combined_synthesis", "table_AV_four_bar_combined_synthesis"]
    rows = {r["algorithm"]: r for r in comp["table_AII_velocity_synthesis"]["rows"]}
    assert len(rows) == 7 and rows["GA"]["paper_error"] == 0.0030858 and rows["GA"]["paper_cpu_s"] == 1061.1
    assert rows["GA"]["n"] == 4 and rows["GA"]["best"] == stats["problems"]["slider-crank-velocity"]["cells"]["GA"]["best"]
    assert "n" not in rows["SA"]                                              # not in the tiny campaign
    assert rows["GA"]["paper_design_our_error"] == __import__("pytest").approx(0.0030858, rel=1e-3)
    assert comp["table_AIII_displacement_synthesis"]["in_campaign"] is False
    qual = qualitative_comparison(stats)
    assert list(qual) == ["table_IV_velocity_synthesis", "table_V_displacement_synthesis",
                          "table_VI_combined_synthesis", "table_VII_four_bar"]
    t7 = qual["table_VII_four_bar"]
    assert t7["cells"] == 3 * 5 and 0 <= t7["agree"] <= 15
    ours = {r["algorithm"]: r["ours"] for r in t7["rows"] if r["ours"]}
    assert set(ours) == {"GA", "PSO", "AC"} and all(w in ("Excellent", "Moderated", "Limited") for v in ours.values() for w in v)
