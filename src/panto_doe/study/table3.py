"""The paper's Table 3 beside a study that reproduces it (``reference: larsson_drugge_table3``).

Written by the analysis stage, read by the report:

- ``table3_comparison.csv``: every effect of ``sum_std_N`` beside the printed one and the one
  recomputed from the paper's 16 values, whether the sign agrees and whether the printed
  value differs from the recomputed one;
- ``table3_runs.csv`` and ``table3_agreement.json``: the 16 runs beside the paper's values
  (Pearson r, Spearman ρ, RMSE, means).

References
----------
Larsson & Drugge, "Dynamic behaviour of pantographs due to different wear situations"
(the paper), Table 3.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from panto_doe.io import atomic_write_text
from panto_doe.report.reference import (
    REFERENCE_NAME,
    TABLE3_RESPONSE,
    compare_effects,
    compare_runs,
    printed_differs,
    run_agreement,
)
from panto_doe.results_folder import (
    TABLE3_AGREEMENT_FILE,
    TABLE3_COMPARISON_FILE,
    TABLE3_RUNS_FILE,
)


def compares_with_table3(reference: str | None, response: str) -> bool:
    """A study's response that is compared with the paper's Table 3."""
    return reference == REFERENCE_NAME and response == TABLE3_RESPONSE


def write_table3(out_dir: Path, effects: pd.DataFrame, runs: pd.DataFrame) -> None:
    """Write the Table 3 files of a results folder from the effects of ``sum_std_N``
    (columns ``term``, ``effect``) and the run table."""
    comparison = compare_effects(effects)
    comparison["printed_differs"] = printed_differs(comparison)
    atomic_write_text(out_dir / TABLE3_COMPARISON_FILE, comparison.to_csv(index=False))
    if not {"std_order", TABLE3_RESPONSE} <= set(runs.columns):
        return
    table = compare_runs(runs)
    agreement = run_agreement(table)
    atomic_write_text(out_dir / TABLE3_RUNS_FILE, table.to_csv(index=False))
    atomic_write_text(
        out_dir / TABLE3_AGREEMENT_FILE,
        json.dumps(
            {k: (v if v == v else None) for k, v in agreement.items()}, indent=2, allow_nan=False
        )
        + "\n",
    )
