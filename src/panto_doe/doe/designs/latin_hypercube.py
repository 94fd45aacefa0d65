"""Latin hypercube designs with per-factor distributions.

``scipy.stats.qmc.LatinHypercube`` draws n points in [0, 1)^k with exactly one point in
each of the n equal-probability strata of every factor; ``optimization="random-cd"``
improves the centred discrepancy by coordinate permutations, which keep that property.
(Lloyd-type optimisation moves points off the strata and is therefore not offered.) Each
factor's probabilities are mapped to natural units by its (truncated) inverse CDF
(:meth:`Factor.from_unit`), so the stratification is by probability of that distribution.

References
----------
McKay, M. D., Beckman, R. J. & Conover, W. J. (1979). *Technometrics* 21(2), 239–245.
Fang, K.-T., Li, R. & Sudjianto, A. (2006). *Design and Modeling for Computer
Experiments*. Chapman & Hall (centred discrepancy).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
import pandas as pd

from panto_doe.doe.designs.design import Design, check_count, package_versions, resolve_seed
from panto_doe.doe.factors import Factor, check_factors
from panto_doe.errors import InputError

OPTIMIZATIONS = (None, "random-cd")


def latin_hypercube(
    factors: Sequence[Factor],
    n_runs: int,
    *,
    seed: int | None = None,
    optimization: Literal["random-cd"] | None = "random-cd",
) -> Design:
    """Latin hypercube sample of ``n_runs`` points.

    Parameters
    ----------
    factors
        Factors with their ``distribution`` (uniform, normal, lognormal; truncated to
        [low, high]).
    n_runs
        Number of points (= number of strata per factor).
    seed
        Seed of the sample and of the run order (drawn and stored when None).
    optimization
        ``"random-cd"`` (default) or None, passed to ``scipy.stats.qmc.LatinHypercube``.

    Returns
    -------
    Design whose ``coded`` columns are the linear coding of the natural values (−1 = low,
    +1 = high) and ``info["unit_sample"]`` the [0, 1) sample before the inverse CDF.
    """
    factors = check_factors(factors)
    n_runs = check_count(n_runs, "n_runs", 2)
    if optimization not in OPTIMIZATIONS:
        raise InputError(
            "unknown LHS optimization",
            field="optimization",
            value=optimization,
            allowed="'random-cd' or None",
        )
    seed = resolve_seed(seed)
    rng = np.random.default_rng(seed)
    from scipy.stats import qmc  # deferred: scipy.stats is slow to import

    sampler = qmc.LatinHypercube(d=len(factors), optimization=optimization, rng=rng)
    unit = sampler.random(n_runs)
    run_order = 1 + rng.permutation(n_runs)
    meta = pd.DataFrame({"std_order": np.arange(1, n_runs + 1), "run_order": run_order})
    coded, natural = meta.copy(), meta.copy()
    for j, f in enumerate(factors):
        values = f.from_unit(unit[:, j])
        natural[f.name] = values
        coded[f.name] = f.to_coded(values)
    info = {
        "versions": package_versions(),
        "optimization": optimization,
        "distributions": {f.name: f.distribution for f in factors},
        "unit_sample": unit.tolist(),
    }
    return Design("latin_hypercube", factors, coded, natural, seed, info)
