"""Morris's elementary-effects sample, drawn by SALib (``SALib.sample.morris``).

r trajectories of k + 1 points on a grid of p levels per factor: each step of a
trajectory moves one factor by Δ = p / (2 (p − 1)) of its range, so every trajectory
gives one elementary effect per factor; r (k + 1) runs in SALib's row order, which is the
design's standard order and the order its analysis (:mod:`panto_doe.doe.analysis.morris`)
reads them in. σ is the spread of a factor's r effects, so r ≥ 2; p is even, as Morris's
Δ = p / (2 (p − 1)) samples the grid levels with equal probability only then.

References
----------
Morris, M. D. (1991). Factorial sampling plans for preliminary computational experiments.
*Technometrics* 33(2), 161–174.
Campolongo, F., Cariboni, J. & Saltelli, A. (2007). An effective screening design for
sensitivity analysis of large models. *Environ. Model. Softw.* 22(10), 1509–1518.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import Field

from panto_doe.doe.designs.design import Design, DesignType, OptionsProblem
from panto_doe.doe.designs.salib_problem import salib_design
from panto_doe.doe.factors import Factor
from panto_doe.errors import InputError
from panto_doe.schema_base import StrictModel

TRAJECTORIES = "r ≥ 2 trajectories (σ is the spread of r elementary effects per factor)"
LEVELS = "an even number of grid levels p, 2 … 100 (4 is Morris's usual choice)"
MAX_TRAJECTORIES = 10_000


def morris_runs(k: int, trajectories: int) -> int:
    """Runs of a Morris sample: r (k + 1)."""
    return trajectories * (k + 1)


def morris_sample(
    factors: Sequence[Factor], trajectories: int, *, levels: int = 4, seed: int | None = None
) -> Design:
    """Morris sample of ``trajectories`` trajectories on a grid of ``levels`` levels.

    ``seed`` draws the trajectories and the run order (drawn and stored when None).
    ``Design.info`` holds the SALib problem, ``trajectories`` and ``levels``.
    """
    if isinstance(trajectories, bool) or not 2 <= trajectories <= MAX_TRAJECTORIES:
        raise InputError(
            "too few trajectories", field="trajectories", value=trajectories, allowed=TRAJECTORIES
        )
    if levels % 2 or not 2 <= levels <= 100:
        raise InputError("an odd number of levels", field="levels", value=levels, allowed=LEVELS)

    def draw(problem: dict[str, Any], seed: int) -> np.ndarray:
        from SALib.sample import morris  # deferred: SALib loads scipy.stats and pandas

        return morris.sample(problem, trajectories, num_levels=levels, seed=seed)

    info = {"trajectories": trajectories, "levels": levels}
    return salib_design("morris", factors, draw, seed, info)


class MorrisOptions(StrictModel):
    """Options of a Morris sample."""

    trajectories: int = Field(le=MAX_TRAJECTORIES, description=TRAJECTORIES)  # ≥ 2: below
    levels: int = Field(default=4, ge=2, le=100, description=LEVELS)


def _check(options: MorrisOptions) -> list[OptionsProblem]:
    problems: list[OptionsProblem] = []
    if options.trajectories < 2:
        message = f"too few trajectories ({options.trajectories}): σ needs two effects or more"
        problems.append((("trajectories",), message, TRAJECTORIES))
    if options.levels % 2:
        message = f"{options.levels} levels: Morris's grid needs an even number"
        problems.append((("levels",), message, LEVELS))
    return problems


MORRIS = DesignType(
    name="morris",
    options=MorrisOptions,
    build=lambda f, o, seed: morris_sample(f, o.trajectories, levels=o.levels, seed=seed),
    points=lambda levels, o: morris_runs(len(levels), o.trajectories),
    analyses=("morris",),
    check=_check,
)
