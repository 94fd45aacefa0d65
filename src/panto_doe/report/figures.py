"""Figures of single runs, speed sweeps and the Table 3 comparison (PNG and SVG).

Figures are built on :class:`matplotlib.figure.Figure` (no pyplot state, no GUI backend);
the callers write them with :func:`panto_doe.figure_files.write_figure`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from panto_doe.doe.plots import place_labels
from panto_doe.report.criteria import (
    EN50367_MIN_SPEED_KMH,
    SIGMA_LIMIT_RATIO,
    en50367_target_mean_force_N,
)

if TYPE_CHECKING:  # annotations only: a single run's figure is drawn without pandas
    import pandas as pd
    from matplotlib.axes import Axes

FIGURE_SIZE_IN = (7.5, 4.2)


def contact_force_figure(
    timeseries: Mapping[str, np.ndarray] | pd.DataFrame,
    metrics: dict,
    window_m: tuple[float, float] | None = None,
    filtered: dict[str, object] | None = None,
) -> Figure:
    """Contact force of every contact point against position, each with its own F_m (solid)
    and F_m ± 3σ (dashed) in its colour (statistics as computed, e.g. after a low-pass), the
    total's F_m and σ in the title, the evaluation window shaded and ``filtered`` series
    (label → values, e.g. the 0–20 Hz force the statistics use) on top.

    ``timeseries``: the columns by name (``SimulationResult.columns``) or a DataFrame."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    position = timeseries["position_m"]
    for column in timeseries:
        if column.startswith("contact_force_") and column != "contact_force_total_N":
            name = column[len("contact_force_") : -len("_N")]
            (line,) = axes.plot(position, timeseries[column], lw=0.8, label=name.replace("_", " "))
            _strip_statistics(axes, metrics.get(name, {}), line.get_color(), name)
    for label, values in (filtered or {}).items():
        axes.plot(position, values, lw=0.9, color="tab:red", label=label)
    if window_m is not None:
        axes.axvspan(*window_m, color="tab:green", alpha=0.08, label="evaluation window")
    total = metrics.get("total", {})
    if "mean_N" in total and "std_N" in total:
        axes.set_title(
            f"all contacts together: F_m = {total['mean_N']:.1f} N, σ = {total['std_N']:.1f} N",
            fontsize=9,
        )
    axes.set_xlabel("position [m]")
    axes.set_ylabel("contact force [N]")
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    return figure


def _strip_statistics(axes: Axes, statistics: dict, colour: str, name: str) -> None:
    """F_m (solid) and F_m ± 3σ (dashed) of one contact point, in its curve's colour."""
    label = name.replace("_", " ")
    for key, style, text in (
        ("mean_N", "-", f"{label} F_m"),
        ("stat_max_N", "--", f"{label} F_m ± 3σ"),
        ("stat_min_N", "--", None),
    ):
        if key in statistics:
            axes.axhline(statistics[key], color=colour, ls=style, lw=1.0, label=text)


def _by_case(runs: pd.DataFrame, group: str | None) -> list[tuple[object, pd.DataFrame]]:
    """(case name or None, its runs sorted by speed) for each case of a sweep."""
    groups = [(None, runs)] if group is None else list(runs.groupby(group, sort=False))
    return [(name, part.sort_values("speed_kmh")) for name, part in groups]


def speed_sweep_figure(runs: pd.DataFrame, group: str | None) -> Figure:
    """F_m and F_m ± 3σ (total of both strips) against speed, one colour per case.

    The EN 50367 AC target mean force 0.00097 v² + 70 N is drawn for reference (solid where
    it applies, v > 200 km/h; dotted below).
    """
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    for index, (name, part) in enumerate(_by_case(runs, group)):
        colour = f"C{index}"
        label = "" if name is None else f"{name}: "
        speed = part["speed_kmh"]
        axes.plot(speed, part["total.mean_N"], "-o", ms=3, color=colour, label=f"{label}F_m")
        axes.plot(speed, part["total.stat_max_N"], "--", color=colour, label=f"{label}F_m ± 3σ")
        axes.plot(speed, part["total.stat_min_N"], "--", color=colour)
    speeds = np.linspace(runs["speed_kmh"].min(), runs["speed_kmh"].max(), 200)
    target = en50367_target_mean_force_N(speeds)
    applies = speeds > EN50367_MIN_SPEED_KMH
    axes.plot(speeds[~applies], target[~applies], ":", color="grey")
    axes.plot(
        speeds[applies],
        target[applies],
        "-",
        color="grey",
        lw=2,
        alpha=0.6,
        label="EN 50367 target 0.00097 v² + 70 N",
    )
    axes.axhline(0.0, color="red", lw=0.8, label="F_m − 3σ = 0 (criterion of the paper)")
    axes.axvline(210.0, color="k", lw=0.6, ls="-.", label="X2 design speed 210 km/h")
    axes.set_xlabel("speed [km/h]")
    axes.set_ylabel("contact force, both strips [N]")
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize=7)
    return figure


def sigma_ratio_figure(runs: pd.DataFrame, group: str | None) -> Figure:
    """σ / F_m against speed with the TSI limit 0.3."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    for index, (name, part) in enumerate(_by_case(runs, group)):
        ratio = part["total.std_N"] / part["total.mean_N"]
        axes.plot(
            part["speed_kmh"],
            ratio,
            "-o",
            ms=3,
            color=f"C{index}",
            label="σ / F_m" if name is None else str(name),
        )
    axes.axhline(SIGMA_LIMIT_RATIO, color="red", lw=1.0, label="limit σ = 0.3 F_m")
    axes.set_xlabel("speed [km/h]")
    axes.set_ylabel("σ / F_m [−]")
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    return figure


def reference_effects_figure(comparison: pd.DataFrame) -> Figure:
    """Study effects beside the paper's printed Table 3 effects and the effects recomputed
    from the paper's own 16 values (where they differ from the printed row, it is marked)."""
    figure = Figure(figsize=(8.5, 4.4), layout="constrained")
    axes = figure.add_subplot()
    x = np.arange(len(comparison))
    axes.bar(x - 0.27, comparison["seed_printed_N"], width=0.27, label="paper, Table 3 (printed)")
    if "seed_from_values_N" in comparison:
        axes.bar(
            x,
            comparison["seed_from_values_N"],
            width=0.27,
            color="tab:grey",
            label="the paper, recomputed from its 16 values",
        )
    axes.bar(x + 0.27, comparison["effect_N"], width=0.27, label="this study")
    if "printed_differs" in comparison:
        for i in np.flatnonzero(comparison["printed_differs"].to_numpy(dtype=bool)):
            top = max(
                comparison["seed_printed_N"].iloc[i],
                comparison["seed_from_values_N"].iloc[i],
                comparison["effect_N"].iloc[i],
                0,
            )
            axes.annotate(
                "typo in the paper?",
                (x[i], top),
                xytext=(0, 4),
                textcoords="offset points",
                ha="center",
                va="bottom",
                rotation=90,
                fontsize=7,
                color="tab:red",
            )
    axes.set_xticks(x, comparison["term"], rotation=60, fontsize=8)
    axes.axhline(0.0, color="k", lw=0.6)
    axes.set_ylabel("effect on σ_front + σ_rear [N]")
    axes.grid(alpha=0.3, axis="y")
    axes.legend(fontsize=8)
    return figure


def reference_runs_figure(table: pd.DataFrame, agreement: dict) -> Figure:
    """Per-run scatter: the paper's Table 3 value against this study's, each run labelled by
    its standard order, with the 1:1 line and r, ρ, RMSE."""
    figure = Figure(figsize=(5.8, 5.2), layout="constrained")
    axes = figure.add_subplot()
    pairs = table.dropna(subset=["model_N"])
    axes.plot(pairs["seed_N"], pairs["model_N"], "o", color="tab:blue")
    values = np.concatenate([pairs["seed_N"], pairs["model_N"]]) if len(pairs) else np.array([0, 1])
    low, high = 0.0, float(np.max(values)) * 1.08
    axes.plot([low, high], [low, high], "--", color="grey", lw=1, label="1:1")
    axes.set(xlim=(low, high), ylim=(low, high))
    axes.set_aspect("equal")
    # labels once the limits are final; in the cluster of small values some are left out
    by_size = pairs.sort_values("model_N", ascending=False)  # outliers get their label first
    place_labels(
        axes,
        list(zip(by_size["seed_N"], by_size["model_N"], strict=True)),
        [str(o) for o in by_size["std_order"]],
        fontsize=7,
    )
    axes.set_xlabel("Larsson & Drugge Table 3: σ_front + σ_rear [N]")
    axes.set_ylabel("this study: σ_front + σ_rear [N]")
    axes.set_title(
        f"Per run (label = standard order): r = {agreement['pearson_r']:.3f}, "
        f"ρ = {agreement['spearman_rho']:.3f}, RMSE = {agreement['rmse_N']:.3g} N",
        fontsize=9,
    )
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8, loc="upper left")
    return figure


def sensitivity_figure(indices: pd.DataFrame, response: str) -> Figure:
    """Standardised regression coefficients and partial rank correlations per factor."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    x = np.arange(len(indices))
    axes.bar(x - 0.2, indices["src"], width=0.4, label="SRC")
    axes.bar(x + 0.2, indices["prcc"], width=0.4, label="PRCC")
    axes.set_xticks(x, indices["term"])
    axes.axhline(0.0, color="k", lw=0.6)
    axes.set_ylim(-1.05, 1.05)
    axes.set_ylabel(f"sensitivity of {response} [−]")
    axes.grid(alpha=0.3, axis="y")
    axes.legend(fontsize=8)
    return figure


def sobol_figure(indices: pd.DataFrame, response: str) -> Figure:
    """First-order and total Sobol' indices per factor with their confidence intervals."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    x = np.arange(len(indices))
    for shift, name, label in ((-0.2, "S1", "S1 (alone)"), (0.2, "ST", "ST (with interactions)")):
        axes.bar(x + shift, indices[name], width=0.4, yerr=indices[f"{name}_conf"], label=label)
    axes.set_xticks(x, indices["factor"])
    axes.axhline(0.0, color="k", lw=0.6)
    axes.set_ylabel(f"share of the variance of {response} [−]")
    axes.grid(alpha=0.3, axis="y")
    axes.legend(fontsize=8, title="95 % bootstrap intervals", title_fontsize=8)
    return figure


def morris_figure(indices: pd.DataFrame, response: str) -> Figure:
    """Morris's μ*–σ plane: each factor at its mean absolute elementary effect (with its
    confidence interval) and the spread of its effects, both in the unit of the response
    (its name) per step Δ of a factor's range."""
    figure = Figure(figsize=FIGURE_SIZE_IN, layout="constrained")
    axes = figure.add_subplot()
    mu_star, sigma = indices["mu_star"].to_numpy(float), indices["sigma"].to_numpy(float)
    axes.errorbar(mu_star, sigma, xerr=indices["mu_star_conf"], fmt="o", capsize=3)
    top = 1.1 * max(mu_star.max() + indices["mu_star_conf"].max(), sigma.max())
    axes.set_xlim(0.0, top)
    axes.set_ylim(0.0, top)
    axes.plot([0.0, top], [0.0, top], color="0.6", lw=0.8, ls="--", label="σ = μ*")
    axes.set_xlabel(f"μ*: mean |elementary effect| on {response} per step Δ")
    axes.set_ylabel("σ of the elementary effects")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    place_labels(axes, list(zip(mu_star, sigma, strict=True)), list(indices["factor"]))
    return figure
