"""Saltelli's sample for Sobol' indices, drawn by SALib (``SALib.sample.sobol``).

Two matrices A and B of N points each come from one scrambled Sobol' sequence in 2k
dimensions; for every factor j the matrix A with its column j taken from B follows
(and, for second-order indices, B with column j from A): N (k + 2) runs, or N (2k + 2)
with second order, in SALib's row order, which is the design's standard order and the
order its analysis (:mod:`panto_doe.doe.analysis.sobol`) reads the responses in. The
Sobol' sequence keeps its balance only for N a power of two (scipy.stats.qmc), so any
other N is refused.

References
----------
Saltelli, A. (2002). Making best use of model evaluations to compute sensitivity indices.
*Comput. Phys. Commun.* 145(2), 280–297.
Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M. & Tarantola, S. (2010).
Variance based sensitivity analysis of model output. *Comput. Phys. Commun.* 181(2),
259–270.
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

#: Largest N: 2^16 base samples are already ≥ 4 · 10^5 runs for 6 factors.
MAX_BASE_SAMPLES = 2**16
POWER_OF_TWO = f"a power of two, 2 … {MAX_BASE_SAMPLES} (e.g. 64, 256, 1024)"


def _power_of_two(n: int) -> bool:
    return n >= 2 and n & (n - 1) == 0


def sobol_runs(k: int, base_samples: int, second_order: bool) -> int:
    """Runs of Saltelli's sample: N (k + 2), or N (2k + 2) with second-order indices."""
    return base_samples * ((2 * k if second_order else k) + 2)


def sobol_sample(
    factors: Sequence[Factor],
    base_samples: int,
    *,
    second_order: bool = False,
    seed: int | None = None,
) -> Design:
    """Saltelli's sample of N = ``base_samples`` (a power of two) on uniform factors.

    ``seed`` scrambles the Sobol' sequence and draws the run order (drawn and stored when
    None). ``Design.info`` holds the SALib problem, ``base_samples`` and ``second_order``.
    """
    if not _power_of_two(base_samples) or base_samples > MAX_BASE_SAMPLES:
        raise InputError(
            "Sobol' points keep their balance only for N a power of two",
            field="base_samples",
            value=base_samples,
            allowed=POWER_OF_TWO,
        )

    def draw(problem: dict[str, Any], seed: int) -> np.ndarray:
        from SALib.sample import sobol  # deferred: SALib loads scipy.stats and pandas

        return sobol.sample(problem, base_samples, calc_second_order=second_order, seed=seed)

    info = {"base_samples": base_samples, "second_order": second_order}
    return salib_design("sobol", factors, draw, seed, info)


class SobolOptions(StrictModel):
    """Options of a Sobol' (Saltelli) sample."""

    base_samples: int = Field(le=MAX_BASE_SAMPLES, description=POWER_OF_TWO)  # checked below
    second_order: bool = Field(
        default=False, description="true: also S2 of every pair (N (2k + 2) runs, not N (k + 2))"
    )


def _check(options: SobolOptions) -> list[OptionsProblem]:
    if _power_of_two(options.base_samples):
        return []
    message = (
        f"N = {options.base_samples}: Sobol' points keep their balance only for N a power of two"
    )
    return [(("base_samples",), message, POWER_OF_TWO)]


SOBOL = DesignType(
    name="sobol",
    options=SobolOptions,
    build=lambda f, o, seed: sobol_sample(
        f, o.base_samples, second_order=o.second_order, seed=seed
    ),
    points=lambda levels, o: sobol_runs(len(levels), o.base_samples, o.second_order),
    analyses=("sobol",),
    check=_check,
)
