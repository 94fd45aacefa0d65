"""The EN 50318 validation report and its uplift figure (renders what it is handed)."""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from panto_doe.report.figures import FIGURE_SIZE_IN
from panto_doe.report.page import image as _image
from panto_doe.report.page import table as _table
from panto_doe.report.page import write_page

UPLIFT_PREFIX = "uplift_at_support_"


def support_uplift_figure(
    timeseries: pd.DataFrame, span_length_m: float, eval_spans: tuple[int, int]
) -> Figure:
    """Largest contact-wire uplift at every support against its position; window shaded."""
    columns = [c for c in timeseries.columns if c.startswith(UPLIFT_PREFIX)]
    index = np.array([int(c[len(UPLIFT_PREFIX) : -len("_m")]) for c in columns])
    uplift_mm = 1e3 * timeseries[columns].to_numpy().max(axis=0)
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    axes.plot(index * span_length_m, uplift_mm, "o-", label="max uplift at support")
    axes.axvspan(
        eval_spans[0] * span_length_m,
        eval_spans[1] * span_length_m,
        color="tab:green",
        alpha=0.08,
        label="evaluation window",
    )
    axes.set_xlabel("support position along the line [m]")
    axes.set_ylabel("max uplift of the contact wire [mm]")
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    return figure


def validation_report(
    out_dir: Path,
    rows: pd.DataFrame,
    figures: list[tuple[Path, str]],
    sources: pd.DataFrame,
    ranges_source: str,
    overrides: dict[str, float],
    sources_note: str = "",
) -> Path:
    """Write ``report.html``: verdict, the table of every quantity, figures, the inputs
    (``sources_note``, e.g. their counts by source class, above their table)."""
    inside = int(rows["inside"].sum())
    verdict = (
        "every quantity inside its range"
        if inside == len(rows)
        else f"{len(rows) - inside} of {len(rows)} quantities outside their ranges"
    )
    shown = rows.assign(inside=rows["inside"].map({True: "yes", False: "NO"}))
    changed = ", ".join(f"{k} = {v}" for k, v in overrides.items()) or "none"
    sections = [
        "<h1>EN 50318:2002 reference model</h1>",
        f"<p><b>Verdict:</b> {html.escape(verdict)}. Overrides: {html.escape(changed)}.</p>",
        f"<p>Ranges: {html.escape(ranges_source)}. Contact force low-pass 20 Hz; statistics "
        "over the two middle spans of 10.</p>",
        "<h2>Results against the ranges</h2>" + _table(shown),
        "<h2>Figures</h2>" + "".join(_image(path, alt) for path, alt in figures),
        f"<h2>Inputs and their sources</h2><p>{html.escape(sources_note)}</p>" + _table(sources),
    ]
    return write_page(out_dir, "EN 50318 validation — panto_doe", sections)
