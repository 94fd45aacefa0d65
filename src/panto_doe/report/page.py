"""The page of every panto_doe report: tables, embedded figures and the self-contained
``report.html`` in the project's style, with a table of contents of its sections.

Tables show human column titles (:data:`COLUMN_TITLES`: ``contrast_ss`` → "contrast SS",
``p`` → "P-value", as Minitab titles them) with the unit a column's name carries
(``sum_std_N`` → "sum_std_N [N]"), and yes/no for true/false."""

from __future__ import annotations

import base64
import html
import re
from importlib import resources
from pathlib import Path

import pandas as pd

from panto_doe.io import atomic_write_text
from panto_doe.results_folder import REPORT_FILE
from panto_doe.units import unit_of

#: Tables longer than this are folded (``<details>``) in the report.
FOLD_ROWS = 20
#: Column names of the analysis files → the titles a reader of a statistics package expects
#: (only names no factor or response can carry; an ANOVA's ``F``, ``p`` and ``t`` are titled
#: in its own section, :data:`ANOVA_TITLES`, since ``F`` may be a factor elsewhere).
COLUMN_TITLES = {
    "sum_sq": "Adj SS",
    "mean_sq": "Adj MS",
    "abs_effect": "|Effect|",
    "coefficient": "Coef",
    "std_err": "SE Coef",
    "contrast_ss": "contrast SS",
    "ss_share": "share of SS",
    "lenth_t": "Lenth t",
    "lenth_p": "Lenth p",
    "lenth": "Lenth verdict",
    "anova_p": "ANOVA P-value",
    "anova": "ANOVA verdict",
    "active_me": "active at ME",
    "active_sme": "active at SME",
    "run_id": "run",
    "std_order": "std order",
    "run_order": "run order",
    "wall_time_s": "wall time [s]",
}
#: Titles of the columns of an ANOVA or coefficients table.
ANOVA_TITLES = {
    "term": "Term",
    "df": "DF",
    "F": "F-value",
    "p": "P-value",
    "t": "T-value",
    "effect": "Effect",
}


def column_title(name: str) -> str:
    """The title of a column: :data:`COLUMN_TITLES`, else the name with its unit."""
    if name in COLUMN_TITLES:
        return COLUMN_TITLES[name]
    unit = unit_of(name)
    return f"{name} [{unit}]" if unit and "[" not in name else name


def _shown(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with titled columns, yes/no for true/false cells and "—" for none."""
    shown = frame.rename(columns={c: column_title(str(c)) for c in frame.columns})
    for column in shown.columns:
        values = shown[column]
        if values.dtype == bool or (
            values.dtype == object and values.map(lambda v: isinstance(v, bool)).all()
        ):
            shown[column] = values.map({True: "yes", False: "no"})
        elif values.dtype == object:
            shown[column] = values.map(lambda v: "—" if v is None else v)
    return shown


def table(frame: pd.DataFrame, caption: str | None = None) -> str:
    """An HTML table of ``frame`` (titled columns, cells escaped; numbers to 4 significant
    digits; yes/no for true/false)."""
    text = _shown(frame).to_html(
        index=False,
        escape=True,
        border=0,
        na_rep="—",
        float_format=lambda v: f"{v:.4g}",
        classes="data",
    )
    if caption:
        text = text.replace("<thead>", f"<caption>{html.escape(caption)}</caption><thead>", 1)
    text = f'<div class="scroll">{text}</div>'
    if len(frame) > FOLD_ROWS:
        return f"<details><summary>{len(frame)} rows (click to show)</summary>{text}</details>"
    return text


def image(path: Path, alt: str) -> str:
    """An ``<img>`` with the PNG at ``path`` embedded."""
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (
        f'<figure><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{html.escape(alt)}</figcaption></figure>"
    )


def _slug(text: str, taken: set[str]) -> str:
    base = re.sub(r"[^a-z0-9]+", "-", re.sub(r"<[^>]+>", "", text).lower()).strip("-") or "s"
    slug, n = base, 2
    while slug in taken:
        slug, n = f"{base}-{n}", n + 1
    taken.add(slug)
    return slug


def with_contents(body: str) -> str:
    """``body`` with an anchor before every ``<h2>`` and, after the first ``<h1>`` (or at the
    top), a table of contents linking them (none for fewer than three sections)."""
    taken: set[str] = set()
    entries: list[tuple[str, str]] = []

    def anchor(match: re.Match[str]) -> str:
        slug = _slug(match.group(1), taken)
        entries.append((slug, match.group(1)))
        return f'<a id="{slug}"></a><h2>{match.group(1)}</h2>'

    body = re.sub(r"<h2>(.*?)</h2>", anchor, body, flags=re.S)
    if len(entries) < 3:
        return body
    items = "".join(f'<li><a href="#{slug}">{text}</a></li>' for slug, text in entries)
    contents = f'<nav class="contents"><strong>Contents</strong><ol>{items}</ol></nav>'
    end = body.find("</h1>")
    if end < 0:
        return contents + body
    cut = end + len("</h1>")
    return body[:cut] + contents + body[cut:]


def write_page(out_dir: Path, title: str, sections: list[str]) -> Path:
    """Write ``out_dir/report.html``: the sections in the project's page and style, with
    a table of contents (:func:`with_contents`)."""
    style = (
        resources.files("panto_doe.report")
        .joinpath("templates/report.css")
        .read_text(encoding="utf-8")
    )
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title>"
        f"<style>{style}</style></head><body>{with_contents(''.join(sections))}</body></html>\n"
    )
    return atomic_write_text(out_dir / REPORT_FILE, page)
