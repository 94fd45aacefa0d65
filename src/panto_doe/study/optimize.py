"""Ridge analysis and desirability of a study's response surfaces (``ridge.csv``,
``desirability.json``): the generic methods of :mod:`panto_doe.doe.analysis.ridge` and
:mod:`panto_doe.doe.analysis.desirability` applied to the study's runs and its
``analysis.optimize`` block."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.doe.analysis.desirability import Goal, optimize_desirability
from panto_doe.doe.analysis.response_surface import ResponseSurfaceResult, fit_response_surface
from panto_doe.doe.analysis.ridge import SENSES, ridge_path
from panto_doe.io import atomic_write_text, write_json
from panto_doe.results_folder import DESIRABILITY_FILE, RIDGE_FILE
from panto_doe.study.binding import to_factor
from panto_doe.study.loading import LoadedStudy

RIDGE_STEPS = 10
"""Radii from the centre to the region's edge in this many equal steps."""


def region_radius(surface: ResponseSurfaceResult, runs: pd.DataFrame) -> float:
    """Largest distance of a run from the design centre (coded units)."""
    ok = runs.loc[np.isfinite(pd.to_numeric(runs[surface.response], errors="coerce"))]
    coded = surface.to_coded(ok[list(surface.factors)].to_numpy(dtype=float))
    return float(np.max(np.linalg.norm(coded, axis=1)))


def write_ridge(surface: ResponseSurfaceResult, radius: float, folder: Path) -> Path:
    """``ridge.csv``: the maximum and minimum ridges from the centre to ``radius``."""
    radii = np.linspace(0.0, radius, RIDGE_STEPS + 1)
    table = pd.concat(
        [ridge_path(surface, radii, sense).assign(sense=sense) for sense in SENSES],
        ignore_index=True,
    )
    return atomic_write_text(folder / RIDGE_FILE, table.to_csv(index=False))


def surfaces_of(loaded: LoadedStudy, runs: pd.DataFrame, responses: list[str]) -> dict:
    """Quadratic surfaces of ``responses`` fitted on the study's factors (natural units)."""
    doe_factors = [to_factor(f) for f in loaded.study.factors]  # levels → low/high
    bounds = {f.name: (float(f.low), float(f.high)) for f in doe_factors}
    factors = [f.name for f in loaded.study.factors]
    return {r: fit_response_surface(runs, factors, r, bounds=bounds) for r in responses}


def write_desirability(loaded: LoadedStudy, runs: pd.DataFrame, out_dir: Path) -> Path | None:
    """``desirability.json``: the optimum of the study's ``analysis.optimize`` goals (None
    when the study has no such block)."""
    optimize = loaded.study.analysis.optimize
    if optimize is None:
        return None
    goals = [Goal(g.response, g.goal, g.low, g.high, g.target, g.weight) for g in optimize.goals]
    surfaces = surfaces_of(loaded, runs, [g.response for g in goals])
    first = surfaces[goals[0].response]
    radius = region_radius(first, runs) if optimize.region == "design" else None
    best = optimize_desirability(surfaces, goals, radius=radius)
    units = {f.name: f.unit for f in loaded.study.factors if f.unit}
    return write_json(out_dir / DESIRABILITY_FILE, {**best, "units": units})
