"""The SALib problem of a sample: made once from the factors, used to draw the sample and
stored with the design (``Design.info["salib_problem"]``), so that its analysis reads the
very definition the sample was drawn from (SALib's ``problem`` dictionary: ``num_vars``,
``names``, ``bounds``).

The designs of SALib samples (:mod:`.sobol_design`, :mod:`.morris_design`) keep SALib's row
order as the standard order: their analyses read the responses in that order
(:func:`ordered_runs`).

References
----------
Herman, J. & Usher, W. (2017). SALib: An open-source Python library for sensitivity
analysis. *J. Open Source Software* 2(9), 97.
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from panto_doe.doe.designs.design import RUN_ORDER, Design, package_versions, resolve_seed
from panto_doe.doe.factors import Factor, check_factors
from panto_doe.errors import InputError

#: Key of the problem in ``Design.info`` (and so in a results folder's ``study.lock.yaml``).
PROBLEM_KEY = "salib_problem"
STD_ORDER = "std_order"
#: Bootstrap resamples of the analyses' confidence intervals: a half-width's own sampling
#: error is about 1 / √(2 · 1000) ≈ 2 % (SALib's default of 100 leaves 7 %).
RESAMPLES = 1000
CONF_LEVEL = 0.95


def salib_problem(factors: Sequence[Factor]) -> dict[str, Any]:
    """SALib's problem definition of uniform factors on [low, high]."""
    for f in factors:
        if f.distribution != "uniform":
            raise InputError(
                "a SALib sample takes uniform factors",
                field=f"{f.name}.distribution",
                value=f.distribution,
                allowed="uniform",
            )
    return {
        "num_vars": len(factors),
        "names": [f.name for f in factors],
        "bounds": [[float(f.low), float(f.high)] for f in factors],
    }


def salib_design(
    kind: str,
    factors: Sequence[Factor],
    draw: Callable[[dict[str, Any], int], np.ndarray],
    seed: int | None,
    info: Mapping[str, object],
) -> Design:
    """A :class:`Design` of the SALib sample ``draw(problem, seed)`` (natural units, SALib's
    row order as standard order, a run order drawn from ``seed`` — drawn and stored when
    None; coded −1 = low, +1 = high); ``info`` goes to ``Design.info`` with the problem."""
    factors = check_factors(factors)
    seed = resolve_seed(seed)
    sample = draw(salib_problem(factors), seed)
    n = len(sample)
    rng = np.random.default_rng(seed)
    meta = pd.DataFrame({STD_ORDER: np.arange(1, n + 1), RUN_ORDER: 1 + rng.permutation(n)})
    coded, natural = meta.copy(), meta.copy()
    for j, f in enumerate(factors):
        natural[f.name] = sample[:, j]
        coded[f.name] = f.to_coded(sample[:, j])
    versions = {**package_versions(), "SALib": importlib.metadata.version("SALib")}
    details = {"versions": versions, PROBLEM_KEY: salib_problem(factors), **info}
    return Design(kind, factors, coded, natural, seed, details)


def ordered_runs(
    data: pd.DataFrame,
    problem: Mapping[str, Any],
    response: str,
    n_runs: int,
    method: str,
    source: str | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The sample ``X`` (natural units) and the responses ``y`` of a run table, in SALib's
    row order (``std_order`` 1 … n_runs).

    Raises
    ------
    InputError
        A missing column, a table that is not the whole sample, or runs without a finite
        response (``method`` names the analysis in the message).
    """
    names = list(problem["names"])
    for column in (STD_ORDER, *names, response):
        if column not in data.columns:
            raise InputError(
                "missing column", file=source, field=column, allowed=", ".join(map(str, data))
            )
    order = pd.to_numeric(data[STD_ORDER], errors="coerce").to_numpy()
    if len(data) != n_runs or sorted(order.tolist()) != list(range(1, n_runs + 1)):
        raise InputError(
            f"{method} needs the whole sample in its rows ({STD_ORDER} 1 … {n_runs} once "
            f"each), found {len(data)} row(s)",
            file=source,
            field=STD_ORDER,
            allowed=f"the {n_runs} rows of the design",
        )
    table = data.sort_values(STD_ORDER)
    y = pd.to_numeric(table[response], errors="coerce").to_numpy(dtype=float)
    missing = ~np.isfinite(y)
    if missing.any():
        ids = table["run_id"] if "run_id" in table else table[STD_ORDER]
        lost = [str(i) for i in ids[missing]]
        raise InputError(
            f"{method} needs a response for every run of the sample; {len(lost)} of "
            f"{n_runs} have none ({', '.join(lost[:5])}{' …' if len(lost) > 5 else ''})",
            file=source,
            field=response,
            allowed="a finite value in every row (a study: rerun failed runs with --retry-failed)",
        )
    if np.ptp(y) == 0.0:
        raise InputError(
            f"{response} is the same in every run: no variance to apportion",
            file=source,
            field=response,
            value=float(y[0]),
            allowed="a response that varies over the sample",
        )
    return table[names].to_numpy(dtype=float), y
