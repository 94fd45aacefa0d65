"""Current-collection quality criteria applied to run results.

* Criterion of the paper (Larsson & Drugge, Eq. 1, after Scott & Cook 1996): contact loss is likely
  when F_m − 3σ < 0, so the pass condition is F_m − 3σ > 0.
* TSI / EN 50367: the standard deviation of the contact force must not exceed 0.3 F_m.
* EN 50367 target mean contact force for AC lines above 200 km/h: F_m = 0.00097 v² + 70 N
  (v in km/h), drawn for reference on speed sweeps.

References
----------
Larsson, T. & Drugge, L., Dynamic behaviour of pantographs due to different wear situations
(the paper), Eq. (1). EN 50367:2012, Railway applications — Current collection systems —
Technical criteria for the interaction between pantograph and overhead line, Table 6 (AC).
Commission Regulation (EU) No 1301/2014 (TSI Energy), 4.2.11: σ_max = 0.3 F_m.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

#: EN 50367 AC target: coefficient of v² [N/(km/h)²] and constant [N].
EN50367_V2_COEFFICIENT_N_PER_KMH2 = 0.00097
EN50367_CONSTANT_N = 70.0
#: Speed above which the EN 50367 AC target applies [km/h].
EN50367_MIN_SPEED_KMH = 200.0
#: TSI limit of σ relative to F_m.
SIGMA_LIMIT_RATIO = 0.3


def en50367_target_mean_force_N(speed_kmh: np.ndarray | float) -> np.ndarray:
    """EN 50367 target mean contact force for AC lines, 0.00097 v² + 70 N."""
    speed = np.asarray(speed_kmh, dtype=float)
    return EN50367_V2_COEFFICIENT_N_PER_KMH2 * speed**2 + EN50367_CONSTANT_N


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
    # deferred: pandas costs ~0.35 s CPU; the figures import this module for its limits
    import pandas as pd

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
