"""The Table 3 comparison report: the paper beside several models (renders what it is handed)."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from panto_doe.figure_files import write_figure
from panto_doe.report.figures import FIGURE_SIZE_IN
from panto_doe.report.page import image as _image
from panto_doe.report.page import table as _table
from panto_doe.report.page import write_page


def runs_scatter_figure(runs: pd.DataFrame, labels: list[str]) -> Figure:
    """Each model's 16 values against the paper's, with the line of equality."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    top = max(runs["seed_N"].max(), *(runs[f"{m}_N"].max() for m in labels)) * 1.1
    axes.plot([0, top], [0, top], color="gray", lw=0.8, label="equal")
    for label in labels:
        axes.scatter(runs["seed_N"], runs[f"{label}_N"], label=label, s=28)
    axes.set_xlabel("Larsson & Drugge Table 3: σ_front + σ_rear [N]")
    axes.set_ylabel("model: σ_front + σ_rear [N]")
    axes.grid(alpha=0.3)
    axes.legend(loc="upper left", fontsize=8)
    return figure


def effects_figure(effects: pd.DataFrame, labels: list[str]) -> Figure:
    """Main effects and two-factor interactions: the paper's and each model's, side by side."""
    low = effects[effects["term"].str.count(":") < 2]
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    columns = ["seed_from_values_N", *(f"{m}_N" for m in labels)]
    width = 0.8 / len(columns)
    x = np.arange(len(low))
    for i, column in enumerate(columns):
        name = "seed (from its values)" if column.startswith("seed") else column[:-2]
        axes.bar(x + (i - (len(columns) - 1) / 2) * width, low[column], width, label=name)
    axes.axhline(0.0, color="k", lw=0.8)
    axes.set_xticks(x, low["term"])
    axes.set_ylabel("effect on σ_front + σ_rear [N]")
    axes.grid(alpha=0.3, axis="y")
    axes.legend(loc="best", fontsize=8)
    return figure


def _verdicts(summary: dict[str, dict]) -> str:
    items = []
    for label, s in summary.items():
        items.append(
            f"<li><b>{html.escape(label)}</b>: r = {s['pearson_r']:.3f}, ρ = "
            f"{s['spearman_rho']:.3f}, mean {s['mean_N']:.1f} N (seed {s['seed_mean_N']:.1f} N); "
            f"Lenth ME {s['lenth_me_N']:.1f} N; the paper's signs held: "
            f"{html.escape(', '.join(s['signs_held']) or 'none')}; flipped: "
            f"{html.escape(', '.join(s['signs_flipped']) or 'none')}; two largest effects "
            f"{html.escape(' and '.join(s['two_largest']))}"
            f"{' (C and F, as the paper)' if s['C_and_F_two_largest'] else ' (not C and F)'}</li>"
        )
    return "<ul>" + "".join(items) + "</ul>"


def comparison_sections(
    out_dir: Path, runs: pd.DataFrame, effects: pd.DataFrame, summary: dict[str, dict]
) -> list[str]:
    """The sections of the comparison with the paper; its two figures go into ``out_dir``."""
    labels = list(summary)
    scatter = write_figure(runs_scatter_figure(runs, labels), out_dir / "table3_runs")[0]
    bars = write_figure(effects_figure(effects, labels), out_dir / "table3_effects")[0]
    sections = [
        "<h1>The paper's Table 3 beside the models</h1>",
        "<p>Signs are compared with the effects recomputed from the paper's 16 values (its "
        "printed C:S, +4, contradicts its own values, −3.75). An effect beyond a model's "
        "Lenth ME is distinguishable from noise in that unreplicated 2^4.</p>",
        "<h2>Verdicts</h2>" + _verdicts(summary),
        "<h2>Runs</h2>" + _table(runs) + _image(scatter, "Each model's 16 runs against the paper"),
        "<h2>Effects</h2>"
        + _table(effects)
        + _image(bars, "Main effects and 2-factor interactions"),
        "<h2>Summary (table3_summary.json)</h2><pre>"
        + html.escape(json.dumps(summary, indent=2))
        + "</pre>",
    ]
    return sections


def comparison_report(
    out_dir: Path, runs: pd.DataFrame, effects: pd.DataFrame, summary: dict[str, dict]
) -> Path:
    """Write ``report.html`` and the two figures of the comparison into ``out_dir``."""
    sections = comparison_sections(out_dir, runs, effects, summary)
    return write_page(out_dir, "Table 3 comparison — panto_doe", sections)
