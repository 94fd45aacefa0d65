"""The side-by-side report of two studies (renders the tables and summary that
``panto_doe.study.side_by_side`` wrote and hands over)."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from panto_doe.figure_files import write_figure
from panto_doe.report.figures import FIGURE_SIZE_IN
from panto_doe.report.page import image, table

SHOWN_TERMS = 15
"""Effects figure: the largest terms of the first study."""


def effects_figure(
    effects: pd.DataFrame, labels: list[str], response: str, unit: str | None = None
) -> Figure:
    """The largest effects of both studies as paired bars."""
    top = effects.head(SHOWN_TERMS)
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    x = np.arange(len(top))
    for i, label in enumerate(labels):
        axes.bar(x + (i - 0.5) * 0.4, top[f"{label}_effect"].fillna(0.0), 0.4, label=label)
    axes.axhline(0.0, color="k", lw=0.8)
    axes.set_xticks(x, top["term"], rotation=45, ha="right", fontsize=8)
    axes.set_ylabel(f"effect on {response}" + (f" [{unit}]" if unit else ""))
    axes.grid(alpha=0.3, axis="y")
    axes.legend(fontsize=8)
    return figure


def runs_figure(runs: pd.DataFrame, labels: list[str], response: str) -> Figure:
    """Each design point: the second study's value against the first's."""
    a, b = (runs[f"{label}_{response}"] for label in labels)
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    low, high = float(min(a.min(), b.min())), float(max(a.max(), b.max()))
    axes.plot([low, high], [low, high], color="grey", lw=0.8, label="equal")
    axes.scatter(a, b, s=28)
    for order, x, y in zip(runs["std_order"], a, b, strict=True):
        axes.annotate(str(order), (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    axes.set_xlabel(f"{labels[0]}: {response}")
    axes.set_ylabel(f"{labels[1]}: {response}")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    return figure


def _list(items: object) -> str:
    return html.escape(", ".join(map(str, items or [])) or "none")


def _differences(response: str, item: dict[str, Any], labels: list[str]) -> str:
    a, b = labels
    mean = item["mean"]
    lines = [
        f"Mean {html.escape(response)}: {a} {mean[a]:.4g}, {b} {mean[b]:.4g} "
        f"({mean[b] - mean[a]:+.3g}).",
        "Verdict rule: "
        + "; ".join(
            f"{k} {html.escape(str(v or '— (no two-level analysis)'))}"
            for k, v in item["rule"].items()
        )
        + "; Lenth ME: "
        + "; ".join(
            f"{k} {v:.3g}" if isinstance(v, (int, float)) else f"{k} —"
            for k, v in item["lenth_me"].items()
        )
        + ".",
    ]
    if "active" in item:
        lines += [
            f"Active: {a} {_list(item['active'][a])}; {b} {_list(item['active'][b])}.",
            f"Three largest: {a} {_list(item['largest'][a])}; {b} {_list(item['largest'][b])}.",
            f"Signs that differ: {_list(item['sign_flips'])}.",
            f"Verdicts that differ: {_list(item['verdict_changes'])}.",
        ]
    for label, c in (item.get("surface") or {}).items():
        lines.append(
            f"Response surface of {html.escape(label)}: {html.escape(str(c['nature']))}; lowest "
            f"in its region {c['region_minimum']['response']:.4g} at "
            + ", ".join(f"{k} = {v:.4g}" for k, v in c["region_minimum"]["natural"].items())
            + "."
        )
    if "per_run" in item:
        r = item["per_run"]
        lines.append(
            f"Per design point ({r['n_runs']} runs): r = {r['pearson_r']:.3f}, Spearman ρ = "
            f"{r['spearman_rho']:.3f}, RMSE {r['rmse']:.3g}."
        )
    return "<ul>" + "".join(f"<li>{x}</li>" for x in lines) + "</ul>"


def _read(out_dir: Path, kind: str, response: str) -> pd.DataFrame | None:
    path = out_dir / f"side_by_side_{kind}.csv"
    if not path.is_file():
        return None
    frame = pd.read_csv(path)
    frame = frame[frame["response"] == response].drop(columns="response").dropna(axis=1, how="all")
    return frame if len(frame) else None


def side_by_side_sections(
    out_dir: Path, summary: dict[str, Any], studies: list[dict[str, Any]]
) -> list[str]:
    """Sections of the two-study report; its figures are written into ``out_dir``."""
    labels = list(summary["labels"])
    facts = (
        pd.DataFrame([{k: v for k, v in s.items() if k != "key_results"} for s in studies])
        .set_index("label")
        .T.reset_index(names="")
    )
    keys = "".join(
        f"<h3>{html.escape(s['label'])}</h3><ul>"
        + "".join(f"<li>{html.escape(k)}</li>" for k in s["key_results"])
        + "</ul>"
        for s in studies
    )
    sections = [
        f"<h1>{html.escape(labels[0])} beside {html.escape(labels[1])}</h1>",
        "<h2>Studies</h2>" + table(facts),
        "<h2>Key numbers</h2>" + keys,
    ]
    for response, item in summary.items():
        if not isinstance(item, dict) or "mean" not in item:
            continue
        stem = response.replace(".", "_")
        parts = [f"<h2>{html.escape(response)}: where they differ</h2>"]
        parts.append(_differences(response, item, labels))
        effects = _read(out_dir, "effects", response)
        if effects is not None:
            png = write_figure(
                effects_figure(effects, labels, response, item.get("unit")),
                out_dir / f"effects_{stem}",
            )
            parts += ["<h3>Effects and verdicts</h3>", table(effects), image(png[0], "effects")]
        anova = _read(out_dir, "anova", response)
        if anova is not None:
            parts += ["<h3>ANOVA</h3>", table(anova)]
        runs = _read(out_dir, "runs", response)
        if runs is not None:
            png = write_figure(runs_figure(runs, labels, response), out_dir / f"runs_{stem}")
            parts += ["<h3>Per design point</h3>", image(png[0], "runs"), table(runs)]
        sections.append("".join(parts))
    return sections
