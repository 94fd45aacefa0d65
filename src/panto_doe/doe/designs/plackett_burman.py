"""Plackett–Burman screening designs (two levels, N a multiple of 4 runs, N − 1 factors).

The matrix comes from ``pydoe.pbdesign`` (Hadamard construction); its first k columns are
used. Columns are orthogonal; for N not a power of two (12, 20, 24, …) main effects are
*partially* aliased with two-factor interactions, so there is no defining relation.

References
----------
Plackett, R. L. & Burman, J. P. (1946). The design of optimum multifactorial experiments.
*Biometrika* 33(4), 305–325.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from panto_doe.doe.designs.design import Design, assemble
from panto_doe.doe.factors import Factor, check_factors


def plackett_burman(
    factors: Sequence[Factor],
    *,
    center_points: int = 0,
    replicates: int = 1,
    seed: int | None = None,
) -> Design:
    """Plackett–Burman design for the given factors (smallest N ≥ k + 1 that pydoe builds).

    Parameters
    ----------
    factors
        The k factors (−1 = low, +1 = high).
    center_points, replicates, seed
        As in :func:`~panto_doe.doe.designs.full_factorial.full_factorial_2level`.
    """
    factors = check_factors(factors)
    import pydoe  # deferred: pydoe imports scipy.stats (slow to import)

    matrix = np.asarray(pydoe.pbdesign(len(factors)), dtype=float)[:, : len(factors)]
    return assemble(
        "plackett_burman",
        factors,
        matrix,
        center_points=center_points,
        replicates=replicates,
        seed=seed,
        info={"n_base_runs": len(matrix)},
    )
