"""``figure_files.save_figure``: one tight-box measurement for both formats, the same PNG as
matplotlib's own ``bbox_inches="tight"``, the same bytes for the same figure."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from panto_doe import figure_files


def _figure() -> Figure:
    """Two panels with titles, labels, a legend and a suptitle (text reaching the edges)."""
    fig = figure_files.new_figure((6.8, 3.6))
    axes = fig.subplots(1, 2, sharey=True)
    x = np.linspace(0.0, 1.0, 11)
    for k, ax in enumerate(axes):
        ax.plot(x, x**k, "o-", label=f"level {k}")
        ax.set_xlabel("C [Ns/m]")
        ax.set_title(f"panel {k}: C:K = F:S", fontsize=8)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("mean sum_std_N [N]")
    fig.suptitle("Interaction plots (one y-scale)")
    return fig


def test_png_is_the_one_savefig_tight_writes(tmp_path: Path) -> None:
    written = figure_files.save_figure(_figure(), tmp_path / "panels")
    assert [p.name for p in written] == ["panels.png", "panels.svg"]
    reference = io.BytesIO()
    _figure().savefig(
        reference,
        format="png",
        dpi=figure_files.DPI,
        bbox_inches="tight",
        metadata=figure_files.METADATA["png"],
    )
    assert (tmp_path / "panels.png").read_bytes() == reference.getvalue()
    assert (tmp_path / "panels.svg").read_text().lstrip().startswith("<?xml")


def test_the_same_figure_gives_the_same_bytes_in_both_formats(tmp_path: Path) -> None:
    first = [p.read_bytes() for p in figure_files.save_figure(_figure(), tmp_path / "a")]
    second = [p.read_bytes() for p in figure_files.save_figure(_figure(), tmp_path / "b")]
    assert first == second  # no date stamp, fixed SVG ids
    assert b"<dc:date>" not in first[1]
