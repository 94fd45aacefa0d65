"""Report sections of a response surface's ridge analysis and of the desirability optimum
(renders ``ridge.csv`` and ``desirability.json`` as the analysis wrote them)."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

import pandas as pd
from matplotlib.figure import Figure

from panto_doe.figure_files import write_figure
from panto_doe.report.page import image, table
from panto_doe.results_folder import DESIRABILITY_FILE, RIDGE_FILE


def ridge_figure(
    ridge: pd.DataFrame, factors: list[str], response: str, unit: str | None = None
) -> Figure:
    """Predicted response and factor settings along the maximum and minimum ridges."""
    figure = Figure(figsize=(9.0, 3.6), layout="constrained")
    left, right = figure.subplots(1, 2)
    for sense, style in (("maximum", "-o"), ("minimum", "--s")):
        path = ridge[ridge["sense"] == sense]
        left.plot(path["radius_coded"], path["predicted"], style, ms=4, label=f"{sense} ridge")
        for factor in factors:
            right.plot(
                path["radius_coded"],
                path[f"{factor}_coded"],
                style,
                ms=4,
                label=f"{factor} ({sense})",
            )
    left.set(
        xlabel="radius (coded units)",
        ylabel=f"predicted {response}" + (f" [{unit}]" if unit else ""),
        title="Ridge",
    )
    right.set(xlabel="radius (coded units)", ylabel="coded setting", title="Where the ridge goes")
    right.axhline(1.0, color="grey", lw=0.6)
    right.axhline(-1.0, color="grey", lw=0.6)
    for axes in (left, right):
        axes.grid(alpha=0.3)
        axes.legend(fontsize=7)
    return figure


def ridge_section(folder: Path, response: str, figures_dir: Path, unit: str | None) -> str:
    """The ridge analysis of ``folder/ridge.csv`` (empty when there is none)."""
    path = folder / RIDGE_FILE
    if not path.is_file():
        return ""
    ridge = pd.read_csv(path)
    factors = [
        c[: -len("_coded")] for c in ridge.columns if c.endswith("_coded") and c != "radius_coded"
    ]
    stem = f"ridge_{response}".replace(".", "_")
    png = write_figure(ridge_figure(ridge, factors, response, unit), figures_dir / stem)[0]
    u = f" {unit}" if unit else ""
    edge = ridge[ridge["radius_coded"] == ridge["radius_coded"].max()].set_index("sense")
    lines = [
        f"On the sphere of radius {edge['radius_coded'].iloc[0]:.3g} (coded) the predicted "
        f"{html.escape(response)} ranges from {edge.loc['minimum', 'predicted']:.4g}{u} to "
        f"{edge.loc['maximum', 'predicted']:.4g}{u}.",
    ]
    outside = ridge.loc[~ridge["inside_cube"].astype(bool), "radius_coded"]
    if len(outside):
        lines.append(
            f"From radius {outside.min():.3g} on, a ridge leaves the factor ranges (a coded "
            "setting beyond ±1): extrapolation."
        )
    shown = ridge[["sense", "radius_coded", *factors, "predicted", "inside_cube"]]
    return (
        "<h3>Ridge analysis</h3><p>The highest and lowest predicted response on spheres of "
        "growing radius around the design centre (coded units; Hoerl 1959, Myers, Montgomery "
        "& Anderson-Cook, ch. 6): the direction in which to move the factors.</p><ul>"
        + "".join(f"<li>{x}</li>" for x in lines)
        + "</ul>"
        + image(png, f"{response}: maximum and minimum ridges")
        + f"<details><summary>{RIDGE_FILE} ({len(ridge)} rows)</summary>{table(shown)}</details>"
    )


def _goal_text(name: str, item: dict[str, Any]) -> str:
    if item["goal"] == "target":
        want = f"target {item['target']:.4g} within [{item['low']:.4g}, {item['high']:.4g}]"
    else:
        want = f"{item['goal']} from {item['low']:.4g} to {item['high']:.4g}"
    return (
        f"<tr><td>{html.escape(name)}</td><td>{html.escape(want)}</td>"
        f"<td>{item['weight']:.3g}</td><td>{item['predicted']:.4g}</td><td>{item['d']:.3f}</td></tr>"
    )


def _optimum(out_dir: Path) -> tuple[dict[str, Any], str] | None:
    """``desirability.json`` and its point in natural units as text (None without one)."""
    path = out_dir / DESIRABILITY_FILE
    if not path.is_file():
        return None
    best = json.loads(path.read_text(encoding="utf-8"))
    units = best.get("units") or {}
    point = ", ".join(
        f"{k} = {v:.4g}" + (f" {units[k]}" if k in units else "")
        for k, v in best["natural"].items()
    )
    return best, point


def desirability_key(out_dir: Path) -> str | None:
    """The desirability optimum in one line (for the key results), None without one."""
    found = _optimum(out_dir)
    if found is None:
        return None
    best, point = found
    predicted = ", ".join(f"{r} {v['predicted']:.4g}" for r, v in best["responses"].items())
    return f"Desirability D = {best['desirability']:.3f} at {point} ({predicted})."


def desirability_section(out_dir: Path) -> str:
    """The desirability optimum of ``out_dir/desirability.json`` (empty when there is none)."""
    found = _optimum(out_dir)
    if found is None:
        return ""
    best, point = found
    point = html.escape(point)
    rows = "".join(_goal_text(name, item) for name, item in best["responses"].items())
    verdict = (
        "every response inside its limits"
        if best["desirability"] > 0
        else "no point of the region puts every response inside its limits (D = 0): widen "
        "the limits or the region"
    )
    return (
        "<h2>Several responses: desirability</h2><p>Derringer &amp; Suich (1980): each "
        "predicted response mapped to d in [0, 1] by its goal, D the geometric mean; the "
        f"largest D within the {html.escape(best['region'])}.</p>"
        f"<p><b>D = {best['desirability']:.3f}</b> at {point} ({verdict}).</p>"
        '<div class="scroll"><table class="data"><thead><tr><th>response</th><th>goal</th>'
        "<th>weight</th><th>predicted</th><th>d</th></tr></thead>"
        f"<tbody>{rows}</tbody></table></div>"
    )
