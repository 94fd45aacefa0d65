"""Sobol' indices of a response from Saltelli's sample (:mod:`panto_doe.doe.designs.sobol_design`),
computed by SALib (``SALib.analyze.sobol``) with the problem the sample was drawn from.

S1 is the share of the response's variance due to a factor alone, ST the share due to it
with all its interactions, S2 the share of a pair's interaction (when the sample has
second order); each with the half-width of its bootstrap confidence interval
(``*_conf``, 95 %, from 1000 resamples of the N base points). The responses
are read in the sample's standard order, every run present
(:func:`panto_doe.doe.designs.salib_problem.ordered_runs`).

References
----------
Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M. & Tarantola, S. (2010).
Variance based sensitivity analysis of model output. *Comput. Phys. Commun.* 181(2),
259–270 (S1, ST).
Saltelli, A. (2002). *Comput. Phys. Commun.* 145(2), 280–297 (S2).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from panto_doe.doe.designs.salib_problem import CONF_LEVEL, PROBLEM_KEY, RESAMPLES, ordered_runs
from panto_doe.doe.designs.sobol_design import sobol_runs

#: Columns of ``sensitivity.csv`` of a Sobol' sample, and of ``sensitivity_s2.csv``.
COLUMNS = ("factor", "S1", "S1_conf", "ST", "ST_conf")
S2_COLUMNS = ("factor_1", "factor_2", "S2", "S2_conf")


def sobol_indices(
    data: pd.DataFrame,
    response: str,
    info: Mapping[str, Any],
    *,
    seed: int,
    source: str | None = None,
) -> dict[str, pd.DataFrame]:
    """S1, ST (and S2) of ``response`` over the run table ``data`` of Saltelli's sample
    whose ``Design.info`` is ``info`` (its SALib problem, base samples, second order).

    Returns
    -------
    The tables by file stem: ``sensitivity`` (:data:`COLUMNS`, one row per factor) and,
    for a sample with second order, ``sensitivity_s2`` (:data:`S2_COLUMNS`, one row per
    pair). ``seed`` draws the bootstrap.
    """
    problem, second_order = dict(info[PROBLEM_KEY]), bool(info["second_order"])
    n_runs = sobol_runs(int(problem["num_vars"]), int(info["base_samples"]), second_order)
    _, y = ordered_runs(data, problem, response, n_runs, "a Sobol' analysis", source)
    from SALib.analyze import sobol  # deferred: SALib loads scipy.stats and pandas

    result = sobol.analyze(
        problem,
        y,
        calc_second_order=second_order,
        num_resamples=RESAMPLES,
        conf_level=CONF_LEVEL,
        seed=np.random.default_rng(seed),  # a generator: SALib reads seed 0 as "no seed"
    )
    names = list(problem["names"])
    tables = {"sensitivity": pd.DataFrame({"factor": names, **{c: result[c] for c in COLUMNS[1:]}})}
    if second_order:
        pairs = list(itertools.combinations(range(len(names)), 2))
        tables["sensitivity_s2"] = pd.DataFrame(
            {
                "factor_1": [names[i] for i, _ in pairs],
                "factor_2": [names[j] for _, j in pairs],
                "S2": [result["S2"][i, j] for i, j in pairs],
                "S2_conf": [result["S2_conf"][i, j] for i, j in pairs],
            }
        )
    return tables
