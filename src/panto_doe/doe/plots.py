"""Plots of designs and analyses, written as PNG and SVG.

Figures are ``matplotlib.figure.Figure`` objects on an explicit Agg canvas, never pyplot:
no global figure state, no GUI backend, nothing left open after a figure is saved.

Every function takes an output *stem* (``out/half_normal``) and returns the written paths
(``out/half_normal.png``, ``out/half_normal.svg``), written by
:func:`panto_doe.figure_files.save_figure`.

References
----------
Daniel, C. (1959). Use of half-normal plots in interpreting factorial two-level
experiments. *Technometrics* 1(4), 311–341.
Lenth, R. V. (1989). *Technometrics* 31(4), 469–473 (Pareto/bar chart with ME and SME).
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Sections 3.4 (residual plots), 5.3 (interaction plots), 11.3 (contour plots).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.transforms import Bbox

from panto_doe.figure_files import new_figure, save_figure

if TYPE_CHECKING:  # annotations only: analysis imports this module to write its figures,
    # and a figure of a single run (panto-doe simulate --figure) needs no pandas
    import pandas as pd

    from panto_doe.doe.analysis.anova import AnovaResult
    from panto_doe.doe.analysis.lenth import LenthResult
    from panto_doe.doe.analysis.response_surface import ResponseSurfaceResult
    from panto_doe.doe.analysis.two_level_effects import EffectsResult


def half_normal_scores(m: int) -> np.ndarray:
    """Half-normal quantiles Φ⁻¹(0.5 + 0.5 (i − 0.5) / m), i = 1..m (Daniel 1959)."""
    from scipy import stats  # deferred: scipy.stats is slow to import

    return stats.norm.ppf(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m)


@dataclass(frozen=True)
class PlotLabels:
    """How factors and the response are named on axes: units and natural levels.

    Attributes
    ----------
    units
        Unit of each factor (``{"C": "Ns/m"}``); a factor without one is shown bare.
    natural
        Natural (low, high) of each factor: level axes are drawn at these values instead
        of the coded −1/+1 (0 → the midpoint).
    response_unit
        Unit of the response (``"N"``).
    text_levels
        (low, high) text levels of a categorical factor (``{"wear": ("new", "worn")}``),
        shown at its coded −1/+1 instead of numbers.
    """

    units: Mapping[str, str] = field(default_factory=dict)
    natural: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    response_unit: str | None = None
    text_levels: Mapping[str, tuple[str, str]] = field(default_factory=dict)

    def factor(self, name: str) -> str:
        """``"C [Ns/m]"`` (or ``"C"`` without a unit)."""
        unit = self.units.get(name)
        return f"{name} [{unit}]" if unit else name

    def response(self, response: str, prefix: str = "") -> str:
        """``"mean sum_std_N [N]"``."""
        text = f"{prefix}{response}"
        return f"{text} [{self.response_unit}]" if self.response_unit else text

    def level(self, name: str, coded: float) -> float:
        """Natural value of a coded level (the coded value when no natural range is known)."""
        if name not in self.natural:
            return float(coded)
        low, high = self.natural[name]
        return (low + high) / 2.0 + float(coded) * (high - low) / 2.0

    def tick(self, name: str, coded: float) -> str:
        """Tick label of a level: its text level, or its natural value."""
        if name in self.text_levels and coded in (-1.0, 1.0):
            return self.text_levels[name][int(coded > 0)]
        return f"{self.level(name, coded):g}"

    def level_text(self, name: str, coded: float) -> str:
        """``"K = 950 N/m"`` (``"wear = worn"`` for a text level)."""
        unit = self.units.get(name) if name in self.natural else None
        return f"{name} = {self.tick(name, coded)}" + (f" {unit}" if unit else "")


def place_labels(
    ax: Axes,
    points: Sequence[tuple[float, float]],
    texts: Sequence[str],
    *,
    fontsize: float = 8,
    offsets: Sequence[tuple[float, float]] = ((5, -3), (5, 7), (5, -13), (-5, -3), (5, 17)),
) -> list[str]:
    """Annotate ``points`` with ``texts`` in the given priority order, never overlapping.

    Each label tries the offsets (points) in turn and is placed at the first one whose box
    overlaps no marker and no label placed before; a label that fits nowhere is left out.
    Call it after the axis limits are final. Returns the texts that were placed.
    """
    figure = ax.get_figure(root=True)
    if not isinstance(figure.canvas, FigureCanvasAgg):
        FigureCanvasAgg(figure)
    figure.draw_without_rendering()  # run the layout engine: final axes positions
    renderer = figure.canvas.get_renderer()
    radius = 4.0  # the markers are obstacles too (display pixels around each point)
    centres = ax.transData.transform(np.asarray(points, dtype=float).reshape(-1, 2))
    placed_boxes = [
        Bbox.from_extents(x - radius, y - radius, x + radius, y + radius) for x, y in centres
    ]
    placed = []
    for (x, y), text in zip(points, texts, strict=True):
        for dx, dy in offsets:
            label = ax.annotate(
                text,
                (x, y),
                xytext=(dx, dy),
                textcoords="offset points",
                fontsize=fontsize,
                ha="left" if dx >= 0 else "right",
            )
            box = label.get_window_extent(renderer).expanded(1.05, 1.1)
            if not any(box.overlaps(other) for other in placed_boxes):
                placed_boxes.append(box)
                placed.append(text)
                break
            label.remove()
    return placed


def _beyond(table: pd.DataFrame, limit: float) -> list[str]:
    return table.loc[table["abs_effect"] > limit, "term"].tolist()


def lenth_caption(table: pd.DataFrame, lenth_result: LenthResult, unit: str | None) -> str:
    """``"beyond ME (23.1 N): C, F; beyond SME (46.9 N): none"`` (+ effect sparsity)."""
    u = f" {unit}" if unit else ""
    me, sme = _beyond(table, lenth_result.me), _beyond(table, lenth_result.sme)
    text = (
        f"beyond ME ({lenth_result.me:.3g}{u}): {', '.join(me) or 'none'}; "
        f"beyond SME ({lenth_result.sme:.3g}{u}): {', '.join(sme) or 'none'}"
    )
    largest = float(table["abs_effect"].max())
    if lenth_result.me > largest:
        text += (
            f"\neffect sparsity fails: ME > largest |effect| ({largest:.3g}{u}); "
            "Lenth can call no term active"
        )
    return text


def half_normal_plot(
    effects: EffectsResult,
    lenth_result: LenthResult | None,
    stem: str | Path,
    *,
    labels: PlotLabels | None = None,
    term_labels: Mapping[str, str] | None = None,
) -> list[Path]:
    """Half-normal plot of |effects|: every point labelled where the labels do not
    overlap (largest first), points beyond Lenth's ME / SME coloured, those terms named."""
    labels = labels or PlotLabels()
    table = effects.table.sort_values("abs_effect")
    scores = half_normal_scores(len(table))
    fig = new_figure((6.5, 5))
    ax = fig.subplots()
    colours = np.full(len(table), "tab:blue", dtype=object)
    if lenth_result is not None:
        colours[table["abs_effect"].to_numpy() > lenth_result.me] = "tab:orange"
        colours[table["abs_effect"].to_numpy() > lenth_result.sme] = "tab:red"
    ax.scatter(table["abs_effect"], scores, c=list(colours), zorder=3)
    if lenth_result is not None:
        slope_x = np.array([0.0, scores[-1] * lenth_result.pse])
        ax.plot(slope_x, [0.0, scores[-1]], "--", color="grey", label="PSE reference line")
        ax.axvline(lenth_result.me, color="tab:orange", lw=1, label=f"ME = {lenth_result.me:.3g}")
        ax.axvline(lenth_result.sme, color="tab:red", lw=1, label=f"SME = {lenth_result.sme:.3g}")
        ax.legend(fontsize=8, loc="lower right")
        ax.set_title(
            "Half-normal plot of effects\n"
            + lenth_caption(table, lenth_result, labels.response_unit),
            fontsize=9,
        )
    else:
        ax.set_title("Half-normal plot of effects")
    ax.set_xlim(left=0.0, right=ax.get_xlim()[1] * 1.12)
    names = term_labels or {}
    order = list(range(len(table)))[::-1]  # largest first: they get their label
    place_labels(
        ax,
        [(table["abs_effect"].iloc[i], scores[i]) for i in order],
        [names.get(table["term"].iloc[i], table["term"].iloc[i]) for i in order],
        fontsize=7.5,
    )
    ax.set_xlabel(f"|effect| on {labels.response(effects.response)}")
    ax.set_ylabel("half-normal score")
    return save_figure(fig, stem)


def pareto_plot(
    effects: EffectsResult,
    lenth_result: LenthResult | None,
    stem: str | Path,
    *,
    labels: PlotLabels | None = None,
    term_labels: Mapping[str, str] | None = None,
) -> list[Path]:
    """Pareto chart of |effects| (sign by colour, value at the bar end) with Lenth's ME and
    SME lines; the terms beyond them are named in the title."""
    labels = labels or PlotLabels()
    table = effects.table.sort_values("abs_effect")
    names = term_labels or {}
    ticks = [names.get(t, t) for t in table["term"]]
    width = 6.5 + 0.05 * max(len(t) for t in ticks)
    fig = new_figure((width, 0.3 * len(table) + 1.9))
    ax = fig.subplots()
    colours = np.where(table["effect"] >= 0, "tab:blue", "tab:red")
    ax.barh(ticks, table["abs_effect"], color=colours)
    for y, (value, effect) in enumerate(zip(table["abs_effect"], table["effect"], strict=True)):
        ax.annotate(
            f"{effect:+.3g}",
            (value, y),
            xytext=(3, 0),
            textcoords="offset points",
            va="center",
            fontsize=7,
        )
    title = "Pareto chart of effects"
    if lenth_result is not None:
        ax.axvline(
            lenth_result.me, color="tab:orange", ls="--", label=f"ME = {lenth_result.me:.3g}"
        )
        ax.axvline(lenth_result.sme, color="black", ls=":", label=f"SME = {lenth_result.sme:.3g}")
        ax.legend(fontsize=8, loc="lower right")
        title += "\n" + lenth_caption(table, lenth_result, labels.response_unit)
    ax.set_xlim(0.0, ax.get_xlim()[1] * 1.08)
    ax.tick_params(axis="y", labelsize=8)
    ax.set_xlabel(f"|effect| on {labels.response(effects.response)} (blue +, red −)")
    ax.set_title(title, fontsize=9)
    return save_figure(fig, stem)


def main_effects_plot(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    stem: str | Path,
    *,
    labels: PlotLabels | None = None,
) -> list[Path]:
    """Mean response at each level of each factor, on natural level axes with units."""
    labels = labels or PlotLabels()
    cols = min(len(factors), 4)
    rows = int(np.ceil(len(factors) / cols))
    fig = new_figure((2.6 * cols + 1, 2.9 * rows + 0.4))
    axes = fig.subplots(rows, cols, sharey=True, squeeze=False)
    for ax, name in zip(axes.flat, factors, strict=False):
        means = data.groupby(name)[response].mean()
        x = [labels.level(name, c) for c in means.index]
        ax.plot(x, means.to_numpy(), "o-")
        ax.set_xticks(x, [labels.tick(name, c) for c in means.index])
        ax.axhline(data[response].mean(), color="grey", lw=0.8, ls="--")
        ax.set_xlabel(labels.factor(name))
    for row in axes:
        row[0].set_ylabel(labels.response(response, "mean "))
    for ax in list(axes.flat)[len(factors) :]:
        ax.set_visible(False)
    fig.suptitle("Main effects (dashed: grand mean)")
    fig.subplots_adjust(hspace=0.45)
    return save_figure(fig, stem)


def interaction_plot(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    stem: str | Path,
    *,
    pairs: Sequence[tuple[str, str]] | None = None,
    titles: Mapping[tuple[str, str], str] | None = None,
    labels: PlotLabels | None = None,
) -> list[Path]:
    """Two-factor interaction plots: mean response vs one factor, a line per level of
    another, all panels on one y-scale.

    ``pairs`` are the interactions to draw (default: every pair; for a fractional design
    pass only the estimable ones, one per alias chain) and ``titles`` their panel titles
    (e.g. the chain ``C:K = F:S``).
    """
    labels = labels or PlotLabels()
    pairs = list(pairs) if pairs is not None else list(itertools.combinations(factors, 2))
    pairs = pairs or [(factors[0], factors[0])]
    cols = min(4, len(pairs))
    rows = int(np.ceil(len(pairs) / cols))
    fig = new_figure((3.4 * cols, 3.0 * rows + 0.6))
    axes = fig.subplots(rows, cols, squeeze=False, sharey=True)
    for ax, (a, b) in zip(axes.flat, pairs, strict=False):
        for level, group in data.groupby(b):
            means = group.groupby(a)[response].mean()
            x = [labels.level(a, c) for c in means.index]
            ax.plot(x, means.to_numpy(), "o-", label=labels.level_text(b, level))
            ax.set_xticks(x, [labels.tick(a, c) for c in means.index])
        ax.set_xlabel(labels.factor(a))
        ax.set_title((titles or {}).get((a, b), f"{a}:{b}"), fontsize=8)
        ax.legend(fontsize=7)
    for row in axes:
        row[0].set_ylabel(labels.response(response, "mean "), fontsize=8)
    for ax in list(axes.flat)[len(pairs) :]:
        ax.set_visible(False)
    fig.suptitle("Interaction plots (one y-scale)")
    fig.subplots_adjust(hspace=0.55, wspace=0.15)
    return save_figure(fig, stem)


def residual_bins(n: int) -> int:
    """Sturges' rule, ⌈log₂ n⌉ + 1 bins for n values (5 for the 9 runs of a two-factor CCD;
    the former ⌊√n⌋ gave 3 equal bins of 3 there, drawn as one block)."""
    return int(np.ceil(np.log2(max(n, 1)))) + 1


def residual_plots(
    anova: AnovaResult,
    stem: str | Path,
    run_order: Sequence[float] | None = None,
    *,
    unit: str | None = None,
) -> list[Path]:
    """Normal probability plot, residuals vs fitted, histogram, residuals vs run order.

    The histogram has :func:`residual_bins` bins with outlined bars: equal neighbouring
    counts stay visible as separate bins instead of merging into one block.
    """
    from scipy import stats  # deferred: scipy.stats is slow to import

    resid, fitted = anova.residuals, anova.fitted
    u = f" [{unit}]" if unit else ""
    fig = new_figure((8, 6))
    axes = fig.subplots(2, 2)
    stats.probplot(resid, dist="norm", plot=axes[0, 0])
    axes[0, 0].set(
        title="Normal probability plot",
        xlabel="normal quantile",
        ylabel=f"ordered residual{u}",
    )
    axes[0, 1].plot(fitted, resid, "o")
    axes[0, 1].axhline(0.0, color="grey", lw=0.8)
    axes[0, 1].set(xlabel=f"fitted{u}", ylabel=f"residual{u}", title="Residuals vs fitted")
    axes[1, 0].hist(resid, bins=residual_bins(len(resid)), edgecolor="black", linewidth=0.8)
    axes[1, 0].set(xlabel=f"residual{u}", title="Histogram")
    order = np.arange(1, len(resid) + 1) if run_order is None else np.asarray(run_order)
    axes[1, 1].plot(order, resid, "o")
    axes[1, 1].axhline(0.0, color="grey", lw=0.8)
    axes[1, 1].set(xlabel="run order", ylabel=f"residual{u}", title="Residuals vs run order")
    fig.subplots_adjust(hspace=0.4, wspace=0.3)
    return save_figure(fig, stem)


def contour_plot(
    surface: ResponseSurfaceResult,
    stem: str | Path,
    pair: tuple[str, str] | None = None,
    fixed: Mapping[str, float] | None = None,
    resolution: int = 60,
    *,
    labels: PlotLabels | None = None,
    runs_coded: np.ndarray | None = None,
) -> list[Path]:
    """Contours of the fitted surface over two factors (others at ``fixed`` coded values, 0),
    with the runs (``runs_coded``, rows in coded units) drawn as dots."""
    factors = list(surface.factors)
    a, b = pair or (factors[0], factors[1])
    ia, ib = factors.index(a), factors.index(b)
    grid = np.linspace(-1.0, 1.0, resolution)
    ga, gb = np.meshgrid(grid, grid)
    points = np.zeros((ga.size, len(factors)))
    for name, value in (fixed or {}).items():
        points[:, factors.index(name)] = value
    points[:, ia], points[:, ib] = ga.ravel(), gb.ravel()
    z = surface.predict(points).reshape(ga.shape)
    natural = surface.to_natural(points)
    xa, xb = natural[:, ia].reshape(ga.shape), natural[:, ib].reshape(ga.shape)
    fig = new_figure((5.5, 4.5))
    ax = fig.subplots()
    filled = ax.contourf(xa, xb, z, levels=15, cmap="viridis")
    lines = ax.contour(xa, xb, z, levels=15, colors="k", linewidths=0.4)
    ax.clabel(lines, fontsize=6)
    labels = labels or PlotLabels()
    fig.colorbar(filled, ax=ax, label=labels.response(surface.response))
    if runs_coded is not None and len(runs_coded):
        runs = surface.to_natural(np.asarray(runs_coded, dtype=float))
        ax.plot(
            runs[:, ia], runs[:, ib], "o", ms=4, mfc="white", mec="k", label="runs", clip_on=False
        )
    if np.all(np.isfinite(surface.stationary_natural)):
        ax.plot(
            surface.stationary_natural[ia],
            surface.stationary_natural[ib],
            "r*",
            ms=10,
            label=f"stationary point ({surface.nature})",
        )
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set(
        xlabel=labels.factor(a),
        ylabel=labels.factor(b),
        xlim=(xa.min(), xa.max()),
        ylim=(xb.min(), xb.max()),
        title="Fitted response surface",
    )
    return save_figure(fig, stem)
