"""Stribeck friction: static friction above the Coulomb level at low sliding speed.

``ΔF(ż) = F_S exp(−(ż / v_S)²) tanh(ż / v_reg)`` added to the Coulomb friction F of the
suspension law, so the friction force falls from F + F_S at breakaway to F when sliding
faster than v_S (the exponential Stribeck curve of Armstrong-Hélouvry et al. 1994, Eq. 2
with δ = 2); v_reg is the law's own friction regularisation velocity (10⁻⁴ m/s unless the
experiment file sets it), so the term is as sharp as the Coulomb one.

References
----------
B. Armstrong-Hélouvry, P. Dupont, C. Canudas de Wit, "A survey of models, analysis tools
and compensation methods for the control of machines with friction", Automatica 30 (1994)
1083–1138.
"""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy.effect_types import Effect, ParamSpec

EXCESS = "stribeck_excess_N"
VELOCITY = "stribeck_velocity_m_per_s"
#: friction regularisation velocity when the values hold none [m/s] (the rig's default)
V_REG_DEFAULT = 1e-4


def stribeck_force(values: dict[str, float], zdot: np.ndarray) -> np.ndarray:
    """The Stribeck excess force [N] at compression velocity ``zdot`` [m/s]."""
    v_reg = values.get("friction_regularisation_velocity_m_per_s", V_REG_DEFAULT)
    v_s = max(values[VELOCITY], 1e-9)
    return values[EXCESS] * np.exp(-((zdot / v_s) ** 2)) * np.tanh(zdot / v_reg)


STRIBECK = Effect(
    "stribeck_friction",
    ("free_decay", "force_displacement"),
    (
        ParamSpec(
            EXCESS, 0.0, 10.0, 0.3, (0.05, 0.5), "assumed: 10–50 % above F of the paper's Table 2"
        ),
        ParamSpec(
            VELOCITY,
            1e-4,
            0.1,
            5e-3,
            (1e-3, 2e-2),
            "assumed: 1–20 mm/s, the range Armstrong-Hélouvry et al. (1994) survey",
        ),
    ),
    "Stribeck friction: breakaway force above Coulomb's at low speed",
    seeds=tuple({EXCESS: f, VELOCITY: v} for f in (0.1, 0.5) for v in (2e-3, 1e-2)),
    velocity_force=stribeck_force,
    degenerates_to="friction",  # v_S beyond the record's speeds: F + F_S, a constant friction
)
