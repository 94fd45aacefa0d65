"""Ridge analysis of a second-order response surface (Hoerl 1959).

On the sphere ‖x‖ = R (coded units, centred on the design centre) the constrained extremes of
ŷ = b0 + xᵀb + xᵀBx satisfy (B − μI) x = −b/2 with a Lagrange multiplier μ. The maximum on
the sphere takes μ > λ_max (the largest eigenvalue of B), the minimum μ < λ_min; along that
branch ‖x(μ)‖ grows monotonically from 0 (μ → ±∞) to ∞ (μ → λ_max or λ_min), so each radius
has exactly one point, found here by bisection on μ. When b has no component along the
extreme eigenvector, ‖x(μ)‖ stays bounded; beyond that bound the point is the bounded limit
plus the eigenvector (the "hard case" of the trust-region problem).

References
----------
Hoerl, A. E. (1959). Optimum solution of many variables equations. *Chemical Engineering
Progress* 55(11), 69–78.
Myers, R. H., Montgomery, D. C. & Anderson-Cook, C. M. (2016). *Response Surface
Methodology*, 4th ed., Wiley, Chapter 6 (ridge analysis).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from panto_doe.doe.analysis.response_surface import ResponseSurfaceResult
from panto_doe.errors import InputError

SENSES = ("maximum", "minimum")
#: Relative size of b's component along the extreme eigenvector treated as zero (hard case).
HARD_CASE_TOLERANCE = 1e-10
BISECTION_STEPS = 200
"""Halvings of the μ bracket: 200 take any bracket below double precision."""


def _radius(mu: float, eigenvalues: np.ndarray, projected: np.ndarray) -> float:
    """‖x(μ)‖ with x(μ) = ½ (μI − B)⁻¹ b written in the eigenbasis of B."""
    return float(np.linalg.norm(0.5 * projected / (mu - eigenvalues)))


def ridge_point(b: np.ndarray, B: np.ndarray, radius: float, sense: str) -> np.ndarray:
    """The coded point of the largest (``sense="maximum"``) or smallest predicted response
    on the sphere of ``radius`` around the centre.

    Parameters
    ----------
    b, B
        Linear coefficients and the symmetric quadratic matrix (coded units).
    radius
        Sphere radius ≥ 0 in coded units.
    sense
        ``"maximum"`` or ``"minimum"``.
    """
    if sense not in SENSES:
        raise InputError(
            "unknown ridge direction", field="sense", value=sense, allowed="maximum, minimum"
        )
    if radius <= 0:
        return np.zeros(len(b))
    sign = 1.0 if sense == "maximum" else -1.0
    # the minimum of ŷ is the maximum of −ŷ: one branch for both senses
    eigenvalues, vectors = np.linalg.eigh(sign * np.asarray(B, dtype=float))
    projected = vectors.T @ (sign * np.asarray(b, dtype=float))
    top = eigenvalues[-1]
    scale = max(float(np.abs(projected).max()), 1e-300)
    edge = np.abs(eigenvalues - top) <= 1e-12 * max(abs(top), 1.0)
    if np.all(np.abs(projected[edge]) <= HARD_CASE_TOLERANCE * scale):
        rest = ~edge
        limit = np.zeros(len(b))
        limit[rest] = 0.5 * projected[rest] / (top - eigenvalues[rest])
        if np.linalg.norm(limit) <= radius:
            along = np.zeros(len(b))
            along[np.flatnonzero(edge)[0]] = np.sqrt(radius**2 - float(limit @ limit))
            return vectors @ (limit + along)
    low = top  # ‖x‖ → ∞ (or its bound) as μ ↓ λ_max
    high = top + 0.5 * float(np.linalg.norm(projected)) / radius + 1.0  # here ‖x‖ < radius
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (low + high)
        if _radius(mid, eigenvalues, projected) > radius:
            low = mid
        else:
            high = mid
    mu = 0.5 * (low + high)
    return vectors @ (0.5 * projected / (mu - eigenvalues))


def ridge_path(surface: ResponseSurfaceResult, radii: Sequence[float], sense: str) -> pd.DataFrame:
    """The ridge of a fitted surface: one row per radius.

    Parameters
    ----------
    surface
        A fitted second-order model.
    radii
        Sphere radii in coded units (e.g. 0 to the largest distance of a run from the centre).
    sense
        ``"maximum"`` or ``"minimum"``.

    Returns
    -------
    DataFrame with ``radius_coded``, each factor coded (``<name>_coded``) and natural
    (``<name>``), the predicted response (``predicted``) and ``inside_cube`` (every coded
    coordinate within [−1, 1]: inside the factor ranges).
    """
    rows = []
    for radius in radii:
        x = ridge_point(surface.b, surface.B, float(radius), sense)
        natural = surface.to_natural(x)[0]
        row: dict[str, float | bool] = {"radius_coded": float(radius)}
        row.update({f"{f}_coded": float(v) for f, v in zip(surface.factors, x, strict=True)})
        row.update({f: float(v) for f, v in zip(surface.factors, natural, strict=True)})
        row["predicted"] = float(surface.predict(x)[0])
        row["inside_cube"] = bool(np.all(np.abs(x) <= 1.0 + 1e-9))
        rows.append(row)
    return pd.DataFrame(rows)
