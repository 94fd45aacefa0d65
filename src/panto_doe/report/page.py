"""The page of every panto_doe report: tables, embedded figures and the self-contained
``report.html`` in the project's style."""

from __future__ import annotations

import base64
import html
from importlib import resources
from pathlib import Path

import pandas as pd

from panto_doe.io import atomic_write_text
from panto_doe.results_folder import REPORT_FILE

#: Tables longer than this are folded (``<details>``) in the report.
FOLD_ROWS = 20


def table(frame: pd.DataFrame, caption: str | None = None) -> str:
    """An HTML table of ``frame`` (cells escaped; numbers to 4 significant digits)."""
    text = frame.to_html(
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


def write_page(out_dir: Path, title: str, sections: list[str]) -> Path:
    """Write ``out_dir/report.html``: the sections in the project's page and style."""
    style = (
        resources.files("panto_doe.report")
        .joinpath("templates/report.css")
        .read_text(encoding="utf-8")
    )
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title>"
        f"<style>{style}</style></head><body>{''.join(sections)}</body></html>\n"
    )
    return atomic_write_text(out_dir / REPORT_FILE, page)
