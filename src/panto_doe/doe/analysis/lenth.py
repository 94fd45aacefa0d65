"""Lenth's pseudo standard error for unreplicated two-level designs.

With m contrasts (effects) c_1..c_m:

* s0 = 1.5 · median |c_j|
* PSE = 1.5 · median{ |c_j| : |c_j| < 2.5 · s0 }
* ME = t(1 − α/2; d) · PSE, SME = t(γ; d) · PSE, d = m / 3, γ = (1 + (1 − α)^(1/m)) / 2.

Effects beyond ME are active individually at level α; beyond SME, simultaneously for all m.

References
----------
Lenth, R. V. (1989). Quick and easy analysis of unreplicated factorials.
*Technometrics* 31(4), 469–473.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from panto_doe.errors import InputError

MIN_CONTRASTS = 3


@dataclass(frozen=True)
class LenthResult:
    """Lenth's statistics for a set of contrasts."""

    pse: float
    me: float
    sme: float
    s0: float
    df: float
    alpha: float
    m: int
    t_me: float
    t_sme: float

    def to_dict(self) -> dict[str, float]:
        """Plain dictionary (for ``lenth.json``)."""
        return {
            "pse": self.pse,
            "me": self.me,
            "sme": self.sme,
            "s0": self.s0,
            "df": self.df,
            "alpha": self.alpha,
            "m": self.m,
            "t_me": self.t_me,
            "t_sme": self.t_sme,
        }


def lenth(effects: Sequence[float] | np.ndarray, alpha: float = 0.05) -> LenthResult:
    """Lenth's PSE, ME and SME of the given effects (or contrasts).

    Parameters
    ----------
    effects
        The m estimated effects (at least three, not all zero).
    alpha
        Significance level of ME and SME.

    Examples
    --------
    >>> r = lenth([21.625, 3.125, 9.875, 14.625, 0.125, -18.125, 16.625, 2.375,
    ...            -0.375, -1.125, 1.875, 4.125, -1.625, -2.625, 1.375])
    >>> round(r.pse, 4), round(r.me, 2)
    (2.625, 6.75)
    """
    from scipy import stats  # deferred: scipy.stats is slow to import

    c = np.abs(np.asarray(effects, dtype=float))
    if c.ndim != 1 or len(c) < MIN_CONTRASTS or not np.all(np.isfinite(c)):
        raise InputError(
            "Lenth's method needs at least three finite effects",
            field="effects",
            value=len(c),
            allowed=f">= {MIN_CONTRASTS} finite values",
        )
    if not 0.0 < alpha < 1.0:
        raise InputError("alpha must be in (0, 1)", field="alpha", value=alpha)
    m = len(c)
    s0 = 1.5 * float(np.median(c))
    trimmed = c[c < 2.5 * s0]
    if len(trimmed) == 0:
        raise InputError("all effects are zero: no pseudo standard error", field="effects")
    pse = 1.5 * float(np.median(trimmed))
    df = m / 3.0
    gamma = (1.0 + (1.0 - alpha) ** (1.0 / m)) / 2.0
    t_me = float(stats.t.ppf(1.0 - alpha / 2.0, df))
    t_sme = float(stats.t.ppf(gamma, df))
    return LenthResult(pse, t_me * pse, t_sme * pse, s0, df, alpha, m, t_me, t_sme)
