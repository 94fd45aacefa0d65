"""Sampling-based sensitivity of a response to its inputs (Latin hypercube designs).

* SRC: standardised regression coefficients, b_j · s_xj / s_y of a linear fit; meaningful
  when the linear model explains most of the variance (R² reported; Σ SRC² ≈ R² for
  uncorrelated inputs).
* PCC: partial correlation of x_j and y after removing the linear effect of the other
  inputs from both.
* PRCC: the PCC of the ranks, for monotone but non-linear relations.

p-values test zero partial correlation with t = r √((n − 2 − p) / (1 − r²)), n − 2 − p df
(p = number of other inputs).

References
----------
Saltelli, A., Chan, K. & Scott, E. M. (2000). *Sensitivity Analysis*. Wiley, Chapter 6.
Marino, S., Hogue, I. B., Ray, C. J. & Kirschner, D. E. (2008). A methodology for
performing global uncertainty and sensitivity analysis in systems biology.
*J. Theor. Biol.* 254(1), 178–196.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from panto_doe.errors import InputError


def _partial_correlations(X: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from scipy import stats  # deferred: scipy.stats is slow to import

    n, k = X.shape
    r = np.empty(k)
    for j in range(k):
        others = np.column_stack([np.ones(n), np.delete(X, j, axis=1)])
        ex = X[:, j] - others @ np.linalg.lstsq(others, X[:, j], rcond=None)[0]
        ey = y - others @ np.linalg.lstsq(others, y, rcond=None)[0]
        denom = np.sqrt(ex @ ex * (ey @ ey))
        r[j] = ex @ ey / denom if denom > 0 else np.nan
    df = n - 2 - (k - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = r * np.sqrt(df / (1.0 - r**2))
    return r, 2.0 * stats.t.sf(np.abs(t), df)


def lhs_sensitivity(data: pd.DataFrame, factors: Sequence[str], response: str) -> pd.DataFrame:
    """SRC, PCC and PRCC of each factor (rows with a NaN response are dropped).

    Returns
    -------
    DataFrame with columns term, src, pcc, pcc_p, prcc, prcc_p and the attribute
    ``attrs["r2"]`` (R² of the linear fit behind the SRC).
    """
    from scipy import stats  # deferred: scipy.stats is slow to import

    factors = list(factors)
    missing = [c for c in (*factors, response) if c not in data]
    if missing:
        raise InputError("missing column", field=missing[0], allowed=", ".join(map(str, data)))
    used = data.loc[np.isfinite(pd.to_numeric(data[response], errors="coerce"))]
    X = used[factors].to_numpy(dtype=float)
    y = used[response].to_numpy(dtype=float)
    n, k = X.shape
    if n < k + 3:
        raise InputError(
            "too few runs for sensitivity indices", field=response, value=n, allowed=f">= {k + 3}"
        )
    A = np.column_stack([np.ones(n), X])
    beta = np.linalg.lstsq(A, y, rcond=None)[0]
    src = beta[1:] * X.std(axis=0, ddof=1) / y.std(ddof=1)
    r2 = 1.0 - np.sum((y - A @ beta) ** 2) / np.sum((y - y.mean()) ** 2)
    pcc, pcc_p = _partial_correlations(X, y)
    ranks = np.column_stack([stats.rankdata(X[:, j]) for j in range(k)])
    prcc, prcc_p = _partial_correlations(ranks, stats.rankdata(y))
    table = pd.DataFrame(
        {"term": factors, "src": src, "pcc": pcc, "pcc_p": pcc_p, "prcc": prcc, "prcc_p": prcc_p}
    )
    table.attrs["r2"] = float(r2)
    return table
