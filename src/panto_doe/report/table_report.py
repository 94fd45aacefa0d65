"""The ``report.html`` of ``panto-doe analyze``: the same analysis sections as a study's
report (verdicts, effects, Lenth, aliases, ANOVA, plots; Sobol' or Morris indices of a
SALib sample), headed by the table analysed and the coding (or range) of each factor
instead of a study's description."""

from __future__ import annotations

import html
import json
from pathlib import Path

import pandas as pd

from panto_doe.report.html import _analysis
from panto_doe.report.page import table, write_page

SUMMARY_FILE = "summary.json"


def _coding_rows(coding: dict[str, dict]) -> pd.DataFrame:
    """One row per factor: its low and high level (text, natural or coded)."""
    rows = []
    for name, c in coding.items():
        low, high = c.get("levels") or (c.get("low"), c.get("high"))
        kind = "text" if "levels" in c else "coded" if c.get("coded_input") else "natural"
        rows.append({"factor": name, "low (−1)": low, "high (+1)": high, "given as": kind})
    return pd.DataFrame(rows)


def build_table_report(
    out_dir: Path,
    table_csv: Path,
    response: str,
    *,
    factors: pd.DataFrame | None = None,
    design: str | None = None,
) -> Path:
    """Write ``out_dir/report.html`` for the analysis of ``table_csv`` written into
    ``out_dir`` by :func:`panto_doe.doe.analysis.analyze_table`, or, given the ``factors``
    (factor, low, high, unit) and the ``design`` in words, of a SALib sample."""
    summary_path = out_dir / SUMMARY_FILE
    summary = json.loads(summary_path.read_text(encoding="utf-8")) if summary_path.is_file() else {}
    runs = pd.read_csv(table_csv)
    coding = summary.get("coding") or {}
    if factors is None:
        factor_section = (
            table(_coding_rows(coding))
            + "<p>Text levels: low (−1) and high (+1) as --levels gives them, else in "
            "alphabetical order (the first is low).</p>"
        )
    else:
        factor_section = table(factors) + f"<p>Design: {html.escape(str(design))}.</p>"
    sections = [
        f"<h1>Analysis of {html.escape(table_csv.name)}</h1>",
        f'<p class="meta">Table {html.escape(str(table_csv))}, response '
        f"{html.escape(response)}, {len(runs)} runs; written by panto-doe analyze.</p>",
        "<h2>Factors</h2>" + factor_section,
        "<h2>Runs</h2>" + table(runs),
        _analysis(out_dir, response, False, out_dir),
    ]
    return write_page(out_dir, f"{table_csv.name} — panto_doe analysis", sections)
