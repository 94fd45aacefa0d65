"""Current-collection quality criteria: their limits and the EN 50367 target (the table of
every run's criteria is computed by :mod:`panto_doe.study.criteria`).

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

import numpy as np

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
