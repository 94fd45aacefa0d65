"""Figures: a new one on its own canvas, and writing one to files — the one place for both.

Figures are ``matplotlib.figure.Figure`` objects on an explicit Agg canvas, never pyplot:
no global figure state, no GUI backend, nothing left open after a figure is saved. Files
are written atomically (:func:`panto_doe.io.atomic_write_bytes`) and are the same bytes
for the same figure (:data:`METADATA`, :data:`FIXED_IDS`). Imported only by the modules
that draw (it imports matplotlib).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

from matplotlib import rc_context, rcParams
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox

from panto_doe.io import atomic_write_bytes

FORMATS = ("png", "svg")
DPI = 110
#: File metadata: no date stamp in the SVG, and with :data:`FIXED_IDS` its element ids are
#: fixed too, so the same figure gives the same bytes in every run.
METADATA = {"png": {"Software": "panto_doe"}, "svg": {"Date": None}}
FIXED_IDS = {"svg.hashsalt": "panto_doe"}


def new_figure(figsize: tuple[float, float]) -> Figure:
    """A figure on its own Agg canvas."""
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def write_figure(
    fig: Figure,
    stem: str | Path,
    formats: Sequence[str] = FORMATS,
    dpi: float = DPI,
    bbox_inches: Bbox | str | None = None,
) -> list[Path]:
    """Write ``fig`` as ``stem.FORMAT`` for each of ``formats``, atomically, the same bytes
    for the same figure; return the paths."""
    paths = []
    with rc_context(FIXED_IDS):
        for fmt in formats:
            buffer = io.BytesIO()
            fig.savefig(
                buffer, format=fmt, dpi=dpi, bbox_inches=bbox_inches, metadata=METADATA[fmt]
            )
            paths.append(atomic_write_bytes(Path(f"{stem}.{fmt}"), buffer.getvalue()))
    return paths


def save_figure(fig: Figure, stem: str | Path) -> list[Path]:
    """Write ``fig`` as ``stem.png`` and ``stem.svg`` cropped to its tight bounding box, and
    release it.

    The box is measured once with the PNG's renderer: ``savefig(bbox_inches="tight")``
    would lay the figure out once more for each format. The PNG is the same; the SVG's page
    may differ from a box measured with its own text metrics by a fraction of a point.
    """
    fig.set_dpi(DPI)
    box = fig.get_tightbbox(fig.canvas.get_renderer()).padded(rcParams["savefig.pad_inches"])
    paths = write_figure(fig, stem, FORMATS, DPI, bbox_inches=box)
    fig.clear()
    return paths
