"""Several responses at once: Derringer–Suich desirability and its optimum in the design region.

Each response ŷ_i gets a desirability d_i in [0, 1] (Derringer & Suich 1980):

* ``maximize`` between ``low`` (d = 0 at and below) and ``high`` (d = 1 at and above):
  d = ((ŷ − low) / (high − low))^weight;
* ``minimize``: d = 1 at and below ``low``, 0 at and above ``high``,
  d = ((high − ŷ) / (high − low))^weight;
* ``target`` (two-sided): d = 1 at ``target``, 0 outside [low, high],
  ((ŷ − low) / (target − low))^weight below the target and
  ((high − ŷ) / (high − target))^weight above it.

The overall desirability is the geometric mean D = (Π d_i)^(1/m): any response outside its
limits makes D = 0. D is maximised over the region (the coded cube [−1, 1]^k, optionally
within a sphere) from a grid of starts refined by SLSQP; D is not smooth, so several starts.

References
----------
Derringer, G. & Suich, R. (1980). Simultaneous optimization of several response variables.
*Journal of Quality Technology* 12(4), 214–219.
Myers, R. H., Montgomery, D. C. & Anderson-Cook, C. M. (2016). *Response Surface
Methodology*, 4th ed., Wiley, Chapter 7 (multiple responses, desirability functions).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from panto_doe.doe.analysis.response_surface import ResponseSurfaceResult
from panto_doe.errors import InputError

GOALS = ("maximize", "minimize", "target")
GRID_POINTS_PER_AXIS = {1: 201, 2: 41, 3: 17, 4: 9}
"""Starts per coded axis by number of factors (≤ ~6600 grid points); 5 per axis beyond."""
LOCAL_STARTS = 8
"""Best grid points refined by SLSQP."""


@dataclass(frozen=True)
class Goal:
    """The desirability of one response.

    Attributes
    ----------
    response
        Response name.
    goal
        ``"maximize"``, ``"minimize"`` or ``"target"``.
    low, high
        Limits: d is 0 beyond them (on the side the goal rejects).
    target
        Only for ``"target"``: low < target < high.
    weight
        Exponent of d (1 linear; > 1 insists on getting close to the ideal; < 1 less).
    """

    response: str
    goal: str
    low: float
    high: float
    target: float | None = None
    weight: float = 1.0

    def __post_init__(self) -> None:
        problems = []
        if self.goal not in GOALS:
            problems.append(("goal", self.goal, ", ".join(GOALS)))
        elif not self.low < self.high:
            problems.append(("high", self.high, f"a number > low ({self.low})"))
        elif self.goal == "target" and (
            self.target is None or not self.low < self.target < self.high
        ):
            problems.append(("target", self.target, f"a number in ({self.low}, {self.high})"))
        elif self.goal != "target" and self.target is not None:
            problems.append(("target", self.target, "only with goal target"))
        if not (np.isfinite(self.weight) and self.weight > 0):
            problems.append(("weight", self.weight, "a number > 0"))
        if problems:
            field, value, allowed = problems[0]
            raise InputError(
                f"desirability of {self.response}", field=field, value=value, allowed=allowed
            )

    def desirability(self, y: np.ndarray) -> np.ndarray:
        """d of predicted responses ``y`` (array)."""
        y = np.asarray(y, dtype=float)
        span = self.high - self.low
        if self.goal == "maximize":
            d = (y - self.low) / span
        elif self.goal == "minimize":
            d = (self.high - y) / span
        else:
            assert self.target is not None  # checked in __post_init__
            d = np.where(
                y <= self.target,
                (y - self.low) / (self.target - self.low),
                (self.high - y) / (self.high - self.target),
            )
        return np.clip(d, 0.0, 1.0) ** self.weight


def overall_desirability(ds: Sequence[np.ndarray]) -> np.ndarray:
    """Geometric mean of the individual desirabilities (0 when any is 0)."""
    stacked = np.vstack([np.asarray(d, dtype=float) for d in ds])
    return np.prod(stacked, axis=0) ** (1.0 / len(stacked))


def _in_region(x: np.ndarray, radius: float | None) -> np.ndarray:
    inside = np.all(np.abs(x) <= 1.0 + 1e-9, axis=1)
    return inside if radius is None else inside & (np.linalg.norm(x, axis=1) <= radius + 1e-9)


def optimize_desirability(
    surfaces: Mapping[str, ResponseSurfaceResult],
    goals: Sequence[Goal],
    *,
    radius: float | None = None,
) -> dict[str, object]:
    """The point of the largest overall desirability within the region.

    Parameters
    ----------
    surfaces
        Fitted surfaces by response name, all on the same factors and coding.
    goals
        One goal per response to optimise (each in ``surfaces``).
    radius
        The region is the coded cube [−1, 1]^k, within this distance of the centre if given.

    Returns
    -------
    dict with ``desirability`` (D), ``coded`` and ``natural`` (factor → value), and per
    response its ``predicted`` value and ``d``; ``region`` in words.
    """
    from scipy.optimize import minimize  # deferred: scipy.optimize loads slowly

    missing = [g.response for g in goals if g.response not in surfaces]
    if missing or not goals:
        raise InputError(
            "no fitted response surface for a desirability goal",
            field="responses",
            value=missing[0] if missing else None,
            allowed=", ".join(surfaces),
        )
    fitted = [surfaces[g.response] for g in goals]
    factors = fitted[0].factors
    if any(s.factors != factors for s in fitted):
        raise InputError("response surfaces on different factors", field="factors", value=factors)

    def total(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        return overall_desirability(
            [g.desirability(s.predict(x)) for g, s in zip(goals, fitted, strict=True)]
        )

    k = len(factors)
    axis = np.linspace(-1.0, 1.0, GRID_POINTS_PER_AXIS.get(k, 5))
    grid = np.array(list(itertools.product(axis, repeat=k)))
    grid = grid[_in_region(grid, radius)]
    values = total(grid)
    starts = grid[np.argsort(-values)[:LOCAL_STARTS]]
    best, best_value = starts[0], float(values.max())
    constraints = (
        [{"type": "ineq", "fun": lambda x: radius**2 - float(x @ x)}] if radius is not None else []
    )
    for start in starts:
        found = minimize(
            lambda x: -float(total(x)[0]),
            start,
            bounds=[(-1.0, 1.0)] * k,
            constraints=constraints,
            method="SLSQP",
        )
        if _in_region(found.x[None, :], radius)[0] and -found.fun > best_value:
            best, best_value = found.x, float(-found.fun)
    natural = fitted[0].to_natural(best)[0]
    return {
        "desirability": best_value,
        "coded": dict(zip(factors, best.tolist(), strict=True)),
        "natural": dict(zip(factors, natural.tolist(), strict=True)),
        "responses": {
            g.response: {
                "goal": g.goal,
                "low": g.low,
                "high": g.high,
                "target": g.target,
                "weight": g.weight,
                "predicted": float(s.predict(best)[0]),
                "d": float(g.desirability(s.predict(best))[0]),
            }
            for g, s in zip(goals, fitted, strict=True)
        },
        "region": f"coded cube [-1, 1]^{k}"
        + (f" within radius {radius:.4g} of the centre" if radius is not None else ""),
    }
