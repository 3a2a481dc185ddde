"""Re-evaluate the designs the paper reports (Tables AII-AV) with our problems.

``python -m flexmech_problems.campaigns.paper_rows`` prints the comparison table that
``docs/paper_agreement.md`` quotes.
"""

from __future__ import annotations

import numpy as np

from ..data import paper_tables
from ..problems import get_problem

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from typing import Any

__all__ = ["PAPER_ROW_TABLES", "paper_row_errors", "main"]

#: table key -> (problem name, the table's own error column meaning)
PAPER_ROW_TABLES = {
    "table_AII_velocity_synthesis": "slider-crank-velocity",
    "table_AIII_displacement_synthesis": "slider-crank-displacement",
    "table_AIV_combined_synthesis": "slider-crank-combined",
    "table_AV_four_bar_combined_synthesis": "four-bar-combined",
}


def paper_row_errors(table: str, **overrides: Any) -> list[dict[str, Any]]:
    """Our error of each design reported in ``table`` (a key of :data:`PAPER_ROW_TABLES`).

    Returns a list of dicts: algorithm, design, paper error, our error, ratio ours / paper, and
    our individual error terms (names in ``error_names``).
    """
    problem = get_problem(PAPER_ROW_TABLES[table], **overrides)
    data = paper_tables()[table]
    cols = data["columns"]
    names = list(data["rows"])
    rows = np.array([data["rows"][n] for n in names], dtype=float)
    x = rows[:, : problem.n_var]
    out = problem.evaluate(x, return_values_of=["F", "E"], return_as_dictionary=True)
    paper = rows[:, cols.index("error")]
    result = []
    for i, name in enumerate(names):
        ours = float(out["F"][i, 0])
        result.append({
            "algorithm": name,
            "design": x[i].tolist(),
            "paper_error": float(paper[i]),
            "our_error": ours,
            "ratio": ours / paper[i] if paper[i] > 0 else float("inf") if ours > 0 else 1.0,
            "terms": dict(zip(problem.error_names, out["E"][i].tolist())),
        })
    return result


def main(argv=None):
    import argparse

    ap = argparse.ArgumentParser(description="Our errors of the designs reported in Tables AII-AV")
    ap.add_argument("--target-section", nargs=2, type=float, metavar=("H", "A"), default=(1.5, 24.0),
                    help="slider-crank target rod section in mm (default 1.5 24; Table I allows 1.2 30)")
    ap.add_argument("--geometric-stiffness", action="store_true", help="use our geometric stiffness")
    args = ap.parse_args(argv)
    overrides = {"geometric_stiffness": True} if args.geometric_stiffness else {}
    for table, problem in PAPER_ROW_TABLES.items():
        kw = dict(overrides)
        if problem.startswith("slider-crank"):
            kw["target_section"] = tuple(args.target_section)
        print(f"\n{table} ({problem}, paper's model preset, overrides {kw})")
        print("| algorithm | paper error | our error | ours / paper | our terms |")
        print("|---|---|---|---|---|")
        for r in paper_row_errors(table, **kw):
            terms = ", ".join(f"{k} {v:.3g}" for k, v in r["terms"].items())
            print(f"| {r['algorithm']} | {r['paper_error']:.4g} | {r['our_error']:.4g} | {r['ratio']:.3g} | {terms} |")


if __name__ == "__main__":
    main()
