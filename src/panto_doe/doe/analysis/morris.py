"""Morris's elementary-effects statistics of a response from a Morris sample
(:mod:`panto_doe.doe.designs.morris_design`), computed by SALib (``SALib.analyze.morris``) with
the problem the sample was drawn from.

μ* is the mean absolute elementary effect of a factor (its overall influence, in units of
the response per Δ of the factor's range), σ the standard deviation of its effects
(non-linearity or interactions), ``mu_star_conf`` the half-width of μ*'s bootstrap
confidence interval (95 %, 1000 resamples). The runs are read in the sample's
standard order, every run present (:func:`panto_doe.doe.designs.salib_problem.ordered_runs`).

References
----------
Morris, M. D. (1991). *Technometrics* 33(2), 161–174.
Campolongo, F., Cariboni, J. & Saltelli, A. (2007). *Environ. Model. Softw.* 22(10),
1509–1518 (μ*).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from panto_doe.doe.designs.morris_design import morris_runs
from panto_doe.doe.designs.salib_problem import CONF_LEVEL, PROBLEM_KEY, RESAMPLES, ordered_runs

#: Columns of ``sensitivity.csv`` of a Morris sample.
COLUMNS = ("factor", "mu_star", "mu_star_conf", "sigma")


def morris_indices(
    data: pd.DataFrame,
    response: str,
    info: Mapping[str, Any],
    *,
    seed: int,
    source: str | None = None,
) -> dict[str, pd.DataFrame]:
    """μ*, its confidence half-width and σ of ``response`` per factor over the run table
    ``data`` of the Morris sample whose ``Design.info`` is ``info`` (its SALib problem,
    trajectories, levels): the table ``sensitivity`` (:data:`COLUMNS`) by its file stem.
    ``seed`` draws the bootstrap."""
    problem = dict(info[PROBLEM_KEY])
    n_runs = morris_runs(int(problem["num_vars"]), int(info["trajectories"]))
    x, y = ordered_runs(data, problem, response, n_runs, "a Morris analysis", source)
    from SALib.analyze import morris  # deferred: SALib loads scipy.stats and pandas

    result = morris.analyze(
        problem,
        x,
        y,
        num_resamples=RESAMPLES,
        conf_level=CONF_LEVEL,
        num_levels=int(info["levels"]),
        seed=np.random.default_rng(seed),
    )
    columns = {c: np.asarray(result[c]) for c in COLUMNS[1:]}
    return {"sensitivity": pd.DataFrame({"factor": list(problem["names"]), **columns})}
