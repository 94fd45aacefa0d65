"""Effects and interactions of two-level designs by least squares on coded ±1 columns.

The effect of a term is the difference between the mean response at its + and − level,
which on orthogonal ±1 columns equals twice the least-squares coefficient. Computing the
effects as 2 × OLS coefficients also covers the cases where the classical contrast formula
does not apply: centre points (rows of zeros leave the factorial coefficients unchanged),
replicates, and failed or missing runs, where the design is no longer orthogonal and the
regression on the runs that exist is the least-squares estimate (a warning names the lost
runs; terms that become inestimable are dropped and listed).

In a fractional design each alias chain is estimated once, under its lowest-order member;
the aliases are listed with their sign.

References
----------
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Sections 6.2–6.5 (effects, regression model) and 8.2 (aliases).
Box, G. E. P., Hunter, J. S. & Hunter, W. G. (2005). *Statistics for Experimenters*,
2nd ed., Wiley, Chapter 5.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from panto_doe.doe.analysis.terms import (
    estimable_terms,
    interaction_terms,
    model_matrix,
    term_order,
)
from panto_doe.doe.designs.design import RUN_ORDER
from panto_doe.errors import InputError

ID_COLUMNS = ("run_id", "std_order")


class LostRunsWarning(UserWarning):
    """Some runs of the design have no response: effects come from the runs that exist."""


@dataclass(frozen=True)
class EffectsResult:
    """Effects of a two-level design.

    Attributes
    ----------
    table
        One row per estimated term: ``term``, ``order``, ``effect`` (= 2 × coefficient),
        ``coefficient``, ``abs_effect``, ``aliases`` (``"+C:E; -B:D"``).
    intercept
        Least-squares intercept (grand mean for a complete orthogonal design).
    factors, response
        Column names analysed.
    data
        Rows used: coded factor columns and the response (plus the id column).
    lost_runs
        Ids of the runs without a response (NaN or missing from ``expected_ids``).
    dropped_terms
        Terms requested but not estimable from the runs that exist.
    id_column
        Column that identifies runs (``run_id`` / ``std_order``), or None (row numbers).
    """

    table: pd.DataFrame
    intercept: float
    factors: tuple[str, ...]
    response: str
    data: pd.DataFrame
    lost_runs: list[object] = field(default_factory=list)
    dropped_terms: list[str] = field(default_factory=list)
    id_column: str | None = None

    @property
    def terms(self) -> list[str]:
        """Estimated terms, in table order."""
        return self.table["term"].tolist()

    def effect(self, term: str) -> float:
        """Effect of one term (``"A"``, ``"A:C"``)."""
        row = self.table.loc[self.table["term"] == term, "effect"]
        if row.empty:
            raise InputError(
                "term not estimated", field="term", value=term, allowed=", ".join(self.terms)
            )
        return float(row.iloc[0])


def check_coded_two_level(data: pd.DataFrame, factors: Sequence[str], source: str | None) -> None:
    """Require coded columns with values −1, +1 (and 0 for centre points only)."""
    for name in factors:
        if name not in data:
            raise InputError(
                "missing factor column", file=source, field=name, allowed=", ".join(map(str, data))
            )
        values = pd.to_numeric(data[name], errors="coerce")
        bad = data[name][values.isna() | ~values.isin((-1.0, 0.0, 1.0))]
        if not bad.empty:
            raise InputError(
                "a coded two-level factor column holds a value other than -1, 0 (centre), +1",
                file=source,
                field=name,
                value=bad.iloc[0],
                allowed="-1, +1 (0 for centre points)",
            )


def split_lost_runs(
    data: pd.DataFrame,
    response: str,
    id_column: str | None,
    expected_ids: Sequence[object] | None,
) -> tuple[pd.DataFrame, list[object]]:
    """Separate the runs with a finite response from the lost ones (NaN or absent)."""
    y = pd.to_numeric(data[response], errors="coerce")
    ok = np.isfinite(y.to_numpy(dtype=float))
    ids = data[id_column].tolist() if id_column else list(data.index)
    lost = [i for i, good in zip(ids, ok, strict=True) if not good]
    if expected_ids is not None:
        present = set(ids)
        lost += [i for i in expected_ids if i not in present]
    used = data.loc[ok].copy()
    used[response] = y[ok].astype(float)
    return used, lost


def factorial_effects(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    *,
    max_order: int | None = None,
    id_column: str | None = None,
    expected_ids: Sequence[object] | None = None,
    source: str | None = None,
) -> EffectsResult:
    """Effects of all estimable main effects and interactions of a two-level design.

    Parameters
    ----------
    data
        One row per run, factor columns coded −1/+1 (0 = centre point), the response.
    factors
        Factor column names (term names use them: ``A``, ``A:B``).
    response
        Response column; NaN marks a failed run.
    max_order
        Highest interaction order (default: all).
    id_column
        Column naming runs in warnings (default: ``run_id`` or ``std_order`` if present).
    expected_ids
        Ids of all runs of the design, so that rows missing from ``data`` count as lost.
    source
        File name for error messages.

    Returns
    -------
    EffectsResult
    """
    factors = tuple(factors)
    check_coded_two_level(data, factors, source)
    if response not in data:
        raise InputError(
            "missing response column",
            file=source,
            field=response,
            allowed=", ".join(map(str, data)),
        )
    if id_column is None:
        id_column = next((c for c in ID_COLUMNS if c in data), None)
    used, lost = split_lost_runs(data, response, id_column, expected_ids)
    if lost:
        warnings.warn(
            f"{len(lost)} run(s) without a response ({id_column or 'row'}: "
            f"{', '.join(map(str, lost))}); effects are least-squares estimates from the "
            f"{len(used)} runs that exist",
            LostRunsWarning,
            stacklevel=2,
        )
    coded = used[list(factors)].astype(float)
    requested = interaction_terms(factors, max_order)
    kept, aliases = estimable_terms(coded, requested)
    aliased = {t for chain in aliases.values() for _, t in chain}
    dropped = [t for t in requested if t not in kept and t not in aliased]
    if len(used) <= len(factors):
        raise InputError(
            "too few runs with a response to estimate the main effects",
            file=source,
            field=response,
            value=len(used),
            allowed=f"more than {len(factors)} runs",
        )
    X = model_matrix(coded, kept).to_numpy()
    y = used[response].to_numpy(dtype=float)
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    table = pd.DataFrame(
        {
            "term": kept,
            "order": [term_order(t) for t in kept],
            "effect": 2.0 * beta[1:],
            "coefficient": beta[1:],
            "abs_effect": np.abs(2.0 * beta[1:]),
            "aliases": [
                "; ".join(("-" if s < 0 else "+") + a for s, a in aliases[t]) for t in kept
            ],
        }
    )
    order = [RUN_ORDER] if RUN_ORDER in used and RUN_ORDER != id_column else []
    keep_columns = [*([id_column] if id_column else []), *order, *factors, response]
    return EffectsResult(
        table,
        float(beta[0]),
        factors,
        response,
        used[keep_columns].reset_index(drop=True),
        lost,
        dropped,
        id_column,
    )
