"""``panto-doe analyze`` writes the study report's analysis sections as report.html and
takes text (categorical, two-level) factor levels."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pandas as pd
import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK


def _wear_table(path: Path) -> pd.DataFrame:
    """A 2^3 in a text factor (wear new/worn), a natural one (C in Ns/m) and a coded one."""
    rows = []
    for wear, c, k in itertools.product(["worn", "new"], [1.0, 10.0], [-1, 1]):
        y = 20 + (6 if wear == "worn" else 0) - 0.5 * c + k + (2 if wear == "worn" and c > 5 else 0)
        rows.append({"wear": wear, "C": c, "K": k, "y_N": y})
    frame = pd.DataFrame(rows)
    frame.to_csv(path, index=False)
    return frame


def test_analyze_writes_the_html_report_with_text_levels(tmp_path: Path) -> None:
    table = tmp_path / "wear.csv"
    frame = _wear_table(table)
    out = tmp_path / "out"
    argv = ["analyze", str(table), "--factors", "wear,C,K", "--response", "y_N", "--out", str(out)]
    code, _, err = run_cli(argv)
    assert code == EXIT_OK, err
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["coding"]["wear"]["levels"] == ["new", "worn"]  # alphabetical: new is −1
    effects = pd.read_csv(out / "effects.csv").set_index("term")["effect"]
    by_wear = frame.groupby("wear")["y_N"].mean()
    # 7.0 from the cell means; the analysis gets it from a least-squares solve, exact only to
    # a few ulp (7.000000000000001 with numpy 2.4): 1e-12 relative is far below any real error
    assert effects["wear"] == pytest.approx(by_wear["worn"] - by_wear["new"], rel=1e-12)
    page = (out / "report.html").read_text(encoding="utf-8")
    for section in ("<h2>Factors</h2>", "<h2>Runs</h2>", "Analysis of y_N", "Verdict rule"):
        assert section in page, section
    assert "y_N: main effects" in page  # the plots are embedded like a study's
    assert page.count("data:image/png;base64,") >= 4


def test_analyze_refuses_three_text_levels(tmp_path: Path) -> None:
    table = tmp_path / "wear.csv"
    frame = _wear_table(table)
    frame.loc[0, "wear"] = "broken"
    frame.to_csv(table, index=False)
    argv = ["analyze", str(table), "--factors", "wear,C,K", "--response", "y_N", "--out", "o"]
    code, _, err = run_cli(argv)
    assert code == EXIT_BAD_INPUT
    assert "wear" in err and "two text levels" in err and "broken" in err
