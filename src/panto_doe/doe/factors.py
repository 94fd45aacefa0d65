"""Experimental factors: names, units, coded and natural levels, sampling distributions.

A factor maps between *natural* units (what the simulator or the laboratory sets) and
*coded* units (what designs and regression models use): the linear map sends ``low`` to
−1 and ``high`` to +1, so the centre is 0 and axial points of a composite design sit at ±α.

For Latin hypercube sampling a factor also carries a distribution on [low, high]
(uniform, or a normal / lognormal truncated to the bounds and sampled by inverse CDF).

References
----------
Montgomery, D. C. (2013). *Design and Analysis of Experiments*, 8th ed., Wiley,
Section 6.2 (coded variables) and Section 11.4 (coding for response surfaces).
McKay, M. D., Beckman, R. J. & Conover, W. J. (1979). A comparison of three methods for
selecting values of input variables in the analysis of output from a computer code.
*Technometrics* 21(2), 239–245 (inverse-CDF Latin hypercube sampling).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from panto_doe.errors import InputError

if TYPE_CHECKING:
    from scipy import stats

Distribution = Literal["uniform", "normal", "lognormal"]
DISTRIBUTIONS: tuple[str, ...] = ("uniform", "normal", "lognormal")


@dataclass(frozen=True)
class Factor:
    """One experimental factor.

    Parameters
    ----------
    name
        Column name, with its unit in the name where it has one (``speed_kmh``).
    low, high
        Natural values coded −1 and +1. Optional when ``levels`` is given (then they are
        the smallest and largest level).
    levels
        Natural levels for a general (mixed-level) full factorial, e.g. ``[150, 200, 250]``.
        Numeric levels are coded by the same linear map as ``low``/``high``.
    unit
        Unit text for plots and reports (``"km/h"``); ``""`` for dimensionless factors.
    distribution
        Sampling distribution for Latin hypercube designs: ``"uniform"`` on [low, high],
        ``"normal"`` or ``"lognormal"`` truncated to [low, high].
    mean, sd
        Parameters of the normal distribution (natural units), or of ``log(x)`` for the
        lognormal. Defaults: ``mean`` = centre of the range (of ``log`` range for the
        lognormal), ``sd`` = a quarter of the (log) range, so that the bounds are ±2 sd.

    Examples
    --------
    >>> f = Factor("damping_Ns_per_m", 1.0, 10.0, unit="Ns/m")
    >>> float(f.to_coded(5.5)), float(f.to_natural(1.0))
    (0.0, 10.0)
    """

    name: str
    low: float | None = None
    high: float | None = None
    levels: tuple[float, ...] | None = None
    unit: str = ""
    distribution: Distribution = "uniform"
    mean: float | None = None
    sd: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("a factor needs a non-empty name", field="name", value=self.name)
        if self.levels is not None:
            levels = tuple(float(v) for v in self.levels)
            if len(levels) < 2 or len(set(levels)) != len(levels):
                raise InputError(
                    "levels must be at least two distinct numbers",
                    field=f"{self.name}.levels",
                    value=list(self.levels),
                    allowed="e.g. [150, 200, 250]",
                )
            object.__setattr__(self, "levels", levels)
            if self.low is None:
                object.__setattr__(self, "low", min(levels))
            if self.high is None:
                object.__setattr__(self, "high", max(levels))
        if self.low is None or self.high is None:
            raise InputError(
                "a factor needs low and high (or levels)",
                field=self.name,
                value=(self.low, self.high),
                allowed="Factor(name, low, high) or Factor(name, levels=[...])",
            )
        low, high = float(self.low), float(self.high)
        if not (math.isfinite(low) and math.isfinite(high)) or not low < high:
            raise InputError(
                "low must be a finite number smaller than high",
                field=self.name,
                value=(self.low, self.high),
                allowed="low < high",
            )
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        if self.distribution not in DISTRIBUTIONS:
            raise InputError(
                "unknown distribution",
                field=f"{self.name}.distribution",
                value=self.distribution,
                allowed=", ".join(DISTRIBUTIONS),
            )
        if self.distribution == "lognormal" and low <= 0.0:
            raise InputError(
                "a lognormal factor needs low > 0",
                field=f"{self.name}.low",
                value=low,
                allowed="low > 0",
            )
        if self.sd is not None and not self.sd > 0.0:
            raise InputError("sd must be > 0", field=f"{self.name}.sd", value=self.sd)

    @property
    def centre(self) -> float:
        """Natural value coded 0."""
        return 0.5 * (self.low + self.high)  # type: ignore[operator]

    @property
    def half_range(self) -> float:
        """Natural distance from the centre to a ±1 level."""
        return 0.5 * (self.high - self.low)  # type: ignore[operator]

    @property
    def label(self) -> str:
        """Name with unit for plot axes."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def to_coded(self, natural: np.ndarray | float) -> np.ndarray:
        """Map natural values to coded units (low → −1, high → +1)."""
        return (np.asarray(natural, dtype=float) - self.centre) / self.half_range

    def to_natural(self, coded: np.ndarray | float) -> np.ndarray:
        """Map coded values to natural units (−1 → low, +1 → high)."""
        return self.centre + self.half_range * np.asarray(coded, dtype=float)

    def coded_levels(self) -> np.ndarray:
        """Coded values of ``levels`` (or of low, high when no levels were given)."""
        levels = self.levels if self.levels is not None else (self.low, self.high)
        return self.to_coded(np.asarray(levels, dtype=float))

    def _frozen_distribution(self) -> stats.rv_continuous | None:
        from scipy import stats  # deferred: scipy.stats is slow to import

        if self.distribution == "uniform":
            return None
        if self.distribution == "normal":
            mean = self.centre if self.mean is None else float(self.mean)
            sd = 0.5 * self.half_range if self.sd is None else float(self.sd)
            return stats.norm(loc=mean, scale=sd)
        log_low, log_high = math.log(self.low), math.log(self.high)  # type: ignore[arg-type]
        mean = 0.5 * (log_low + log_high) if self.mean is None else float(self.mean)
        sd = 0.25 * (log_high - log_low) if self.sd is None else float(self.sd)
        return stats.lognorm(s=sd, scale=math.exp(mean))

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map probabilities ``u`` in [0, 1) to natural values by the (truncated) inverse CDF.

        The map is monotone, so a Latin hypercube in ``u`` stays a Latin hypercube in
        probability for this factor's distribution truncated to [low, high].
        """
        u = np.asarray(u, dtype=float)
        dist = self._frozen_distribution()
        if dist is None:
            return self.low + (self.high - self.low) * u  # type: ignore[operator]
        p_low, p_high = dist.cdf(self.low), dist.cdf(self.high)
        x = dist.ppf(p_low + u * (p_high - p_low))
        return np.clip(x, self.low, self.high)

    def to_unit(self, natural: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`from_unit`: probability of ``natural`` in the truncated law."""
        natural = np.asarray(natural, dtype=float)
        dist = self._frozen_distribution()
        if dist is None:
            return (natural - self.low) / (self.high - self.low)  # type: ignore[operator]
        p_low, p_high = dist.cdf(self.low), dist.cdf(self.high)
        return (dist.cdf(natural) - p_low) / (p_high - p_low)


def check_factors(factors: Sequence[Factor]) -> tuple[Factor, ...]:
    """Validate a list of factors: at least one, all ``Factor``, unique names."""
    factors = tuple(factors)
    if not factors:
        raise InputError("a design needs at least one factor", field="factors", value=[])
    for f in factors:
        if not isinstance(f, Factor):
            raise InputError(
                "factors must be Factor objects", field="factors", value=f, allowed="Factor(...)"
            )
    names = [f.name for f in factors]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise InputError("factor names must be unique", field="factors", value=duplicates)
    return factors
