"""The current-collection criteria of every finished run, computed once for the report.

* Criterion of the paper (Larsson & Drugge, Eq. 1, after Scott & Cook 1996): contact loss is
  likely when F_m − 3σ < 0, so the pass condition is F_m − 3σ > 0.
* TSI / EN 50367: the standard deviation of the contact force must not exceed 0.3 F_m
  (:data:`panto_doe.report.criteria.SIGMA_LIMIT_RATIO`).

The table is written beside the run table (``criteria.csv``); the report renders it.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from panto_doe.io import atomic_write_text
from panto_doe.report.criteria import SIGMA_LIMIT_RATIO
from panto_doe.results_folder import CRITERIA_FILE

#: Run-table columns carried into the criteria table when the study has them.
CONTEXT_COLUMNS = ("case", "speed_kmh")


def criteria_table(runs: pd.DataFrame, signal: str = "total") -> pd.DataFrame:
    """Per run: F_m, σ, F_m − 3σ, σ / F_m and whether each criterion passes.

    Parameters
    ----------
    runs : DataFrame
        Run table with ``{signal}.mean_N`` and ``{signal}.std_N``.
    signal : str
        ``total`` (sum of both strips), ``front`` or ``rear``.

    Returns
    -------
    DataFrame
        Columns ``run_id``, ``mean_N``, ``std_N``, ``stat_min_N`` (F_m − 3σ), ``std_ratio``
        (σ / F_m), ``no_contact_loss_risk`` (F_m − 3σ > 0), ``std_within_0.3_mean``.
    """
    mean = runs[f"{signal}.mean_N"].astype(float)
    std = runs[f"{signal}.std_N"].astype(float)
    stat_min = mean - 3.0 * std
    ratio = std / mean
    return pd.DataFrame(
        {
            "run_id": runs["run_id"],
            "mean_N": mean,
            "std_N": std,
            "stat_min_N": stat_min,
            "std_ratio": ratio,
            "no_contact_loss_risk": stat_min > 0.0,
            "std_within_0.3_mean": ratio <= SIGMA_LIMIT_RATIO,
        }
    )


def write_criteria(out_dir: Path, runs: pd.DataFrame) -> Path | None:
    """``criteria.csv``: the finished runs' criteria of both strips together, with the
    :data:`CONTEXT_COLUMNS` of the run table; None (and no file) when the runs give no
    ``total.mean_N`` / ``total.std_N``."""
    path = out_dir / CRITERIA_FILE
    if "total.mean_N" not in runs or "total.std_N" not in runs:
        path.unlink(missing_ok=True)
        return None
    ok = runs[runs["status"] == "ok"]
    keep = [c for c in CONTEXT_COLUMNS if c in ok]
    table = pd.concat(
        [ok[keep].reset_index(drop=True), criteria_table(ok).reset_index(drop=True)], axis=1
    )
    return atomic_write_text(path, table.to_csv(index=False))
