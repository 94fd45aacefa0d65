"""Box–Behnken designs (three levels, no corner points, k ≥ 3).

Edge-midpoint runs from ``pydoe.bbdesign`` (without its centre points) plus the requested
centre points. All runs lie within [low, high].

References
----------
Box, G. E. P. & Behnken, D. W. (1960). Some new three level designs for the study of
quantitative variables. *Technometrics* 2(4), 455–475.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from panto_doe.doe.designs.design import Design, assemble
from panto_doe.doe.factors import Factor, check_factors
from panto_doe.errors import InputError


def box_behnken(
    factors: Sequence[Factor], *, center_points: int = 3, seed: int | None = None
) -> Design:
    """Box–Behnken design for k ≥ 3 factors with ``center_points`` centre runs."""
    factors = check_factors(factors)
    if len(factors) < 3:
        raise InputError(
            "a Box-Behnken design needs at least three factors", field="factors", value=len(factors)
        )
    import pydoe  # deferred: pydoe imports scipy.stats (slow to import)

    base = np.asarray(pydoe.bbdesign(len(factors), center=0), dtype=float)
    return assemble("box_behnken", factors, base, center_points=center_points, seed=seed)
