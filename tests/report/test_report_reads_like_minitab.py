"""The analysis report reads like a statistics package's: a table of contents, human column
titles with units, yes/no for true/false, an ANOVA with its Total row, and the coded
coefficients with their standard errors and t-values."""

from __future__ import annotations

import html
import itertools
import re

import pandas as pd
import pytest

from panto_doe.doe.analysis import analyze_table
from panto_doe.report.page import column_title, table, with_contents
from panto_doe.report.table_report import build_table_report


def test_contents_link_every_section():
    body = "<h1>T</h1><h2>Study</h2><p>x</p><h2>Runs</h2><h2>Analysis of y</h2><h2>Runs</h2>"
    page = with_contents(body)
    assert page.index("<nav") > page.index("</h1>")
    ids = re.findall(r'<a id="([^"]+)"></a><h2>', page)
    assert ids == ["study", "runs", "analysis-of-y", "runs-2"]
    assert all(f'href="#{i}"' in page for i in ids)
    assert "<nav" not in with_contents("<h1>T</h1><h2>Only</h2>")  # no contents for one


@pytest.mark.parametrize(
    ("name", "title"),
    [
        ("contrast_ss", "contrast SS"),
        ("lenth_t", "Lenth t"),
        ("F", "F"),  # a factor named F keeps its name (F-value is the ANOVA's own title)
        ("std_err", "SE Coef"),
        ("sum_std_N", "sum_std_N [N]"),
        ("head_suspension.stiffness_N_per_m", "head_suspension.stiffness_N_per_m [N/m]"),
        ("effect [N]", "effect [N]"),
        ("total.loss_share", "total.loss_share"),
    ],
)
def test_column_titles(name, title):
    assert column_title(name) == title


def test_tables_say_yes_and_no_and_a_dash_for_nothing():
    text = table(pd.DataFrame({"active_me": [True, False], "aliases": [None, "A:B"]}))
    assert "<th>active at ME</th>" in text
    assert ">yes<" in text and ">no<" in text and ">—<" in text
    assert "True" not in text and "None" not in text


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> tuple[str, pd.DataFrame]:
    """A replicated 2^2 (so the ANOVA has an error term) analysed and reported."""
    folder = tmp_path_factory.mktemp("minitab")
    rows = [
        {"A": a, "B": b, "y_N": 10 + 3 * a - 2 * b + a * b + noise}
        for (a, b), noise in zip(
            list(itertools.product([-1, 1], [-1, 1])) * 2,
            [0.3, -0.2, 0.1, -0.4, -0.1, 0.2, -0.3, 0.5],
            strict=True,
        )
    ]
    frame = pd.DataFrame(rows)
    csv = folder / "t.csv"
    frame.to_csv(csv, index=False)
    analyze_table(csv, ["A", "B"], "y_N", folder, plots=False, response_unit="N")
    build_table_report(folder, csv, "y_N")
    return (folder / "report.html").read_text(encoding="utf-8"), frame


def _html_table(page: str, after: str) -> pd.DataFrame:
    """The first table after ``after`` in ``page`` (header row, then rows of cells)."""
    start = page.index("<table", page.index(after))
    chunk = page[start : page.index("</table>", start)]
    rows = [
        [html.unescape(c) for c in re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", row, re.S)]
        for row in re.findall(r"<tr[^>]*>(.*?)</tr>", chunk, re.S)
    ]
    frame = pd.DataFrame(rows[1:], columns=rows[0])
    numeric = [c for c in frame.columns if c != "Term"]  # "—" (nothing) becomes NaN
    frame[numeric] = frame[numeric].apply(pd.to_numeric, errors="coerce")
    return frame


def test_the_anova_ends_with_its_total_row(report):
    page, frame = report
    anova = _html_table(page, "<h3>ANOVA</h3>")
    assert list(anova.columns[:4]) == ["Term", "DF", "Adj SS", "Adj MS"]
    total = anova[anova["Term"] == "Total"].iloc[0]
    assert total["DF"] == len(frame) - 1
    corrected = ((frame["y_N"] - frame["y_N"].mean()) ** 2).sum()
    assert total["Adj SS"] == pytest.approx(corrected, rel=1e-3)  # 4 significant digits shown
    terms = anova[anova["Term"] != "Total"]
    assert terms["Adj SS"].sum() == pytest.approx(corrected, rel=1e-3)  # orthogonal design


def test_coded_coefficients_with_se_and_t(report):
    page, frame = report
    coefficients = _html_table(page, "<h3>Coded coefficients</h3>").set_index("Term")
    assert {"Effect [N]", "Coef [N]", "SE Coef [N]", "T-value", "P-value"} <= set(
        coefficients.columns
    )
    a = coefficients.loc["A"]
    mean = frame.groupby("A")["y_N"].mean()
    assert a["Effect [N]"] == pytest.approx(mean[1] - mean[-1], rel=1e-3)
    assert a["Coef [N]"] == pytest.approx(a["Effect [N]"] / 2, rel=1e-3)
    assert a["T-value"] == pytest.approx(a["Coef [N]"] / a["SE Coef [N]"], rel=1e-3)
    assert coefficients.loc["Constant", "Coef [N]"] == pytest.approx(frame["y_N"].mean(), rel=1e-3)


def test_the_report_has_contents_and_no_python_words(report):
    page, _ = report
    assert '<nav class="contents">' in page
    body = re.sub(r"<[^>]+>", " ", page)
    for word in ("True", "False", "None", "contrast_ss", "lenth_t", "nan"):
        assert not re.search(rf"\b{word}\b", body), word
