"""Test functions of global sensitivity analysis with their analytic indices, as
module-level functions the runner's worker processes can import.

References
----------
Ishigami, T. & Homma, T. (1990). An importance quantification technique in uncertainty
analysis for computer models. *Proc. ISUMA '90*, 398–403; variances as in Sobol', I. M. &
Levitan, Y. L. (1999), *Comput. Phys. Commun.* 117, 52–61, and Saltelli et al. (2008),
*Global Sensitivity Analysis. The Primer*, Wiley, §4.
Sobol', I. M. (1993). Sensitivity estimates for nonlinear mathematical models.
*Math. Model. Comput. Exp.* 1, 407–414 (the g-function); its coefficients
a = (0, 0.5, 3, 9, 99, 99) as in Saltelli et al. (2010), *Comput. Phys. Commun.* 181,
259–270.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1
G_COEFFICIENTS = (0.0, 0.5, 3.0, 9.0, 99.0, 99.0)


def ishigami(inputs: dict[str, Any]) -> dict[str, float]:
    """sin x1 + a sin² x2 + b x3⁴ sin x1 on [−π, π]³."""
    x1, x2, x3 = inputs["x1"], inputs["x2"], inputs["x3"]
    y = math.sin(x1) + ISHIGAMI_A * math.sin(x2) ** 2 + ISHIGAMI_B * x3**4 * math.sin(x1)
    return {"y": y}


def ishigami_indices() -> dict[str, tuple[float, float]]:
    """(S1, ST) of each input of :func:`ishigami`, from its partial variances."""
    a, b, pi = ISHIGAMI_A, ISHIGAMI_B, math.pi
    v1 = 0.5 * (1.0 + b * pi**4 / 5.0) ** 2
    v2 = a**2 / 8.0
    v13 = b**2 * pi**8 * (1.0 / 18.0 - 1.0 / 50.0)
    total = v1 + v2 + v13
    return {
        "x1": (v1 / total, (v1 + v13) / total),
        "x2": (v2 / total, v2 / total),
        "x3": (0.0, v13 / total),
    }


def g_function(inputs: dict[str, Any]) -> dict[str, float]:
    """Sobol's g-function Π (|4 xᵢ − 2| + aᵢ) / (1 + aᵢ) on [0, 1]⁶."""
    terms = [
        (abs(4.0 * inputs[f"x{i + 1}"] - 2.0) + a) / (1.0 + a) for i, a in enumerate(G_COEFFICIENTS)
    ]
    return {"y": float(np.prod(terms))}


def g_indices() -> dict[str, tuple[float, float]]:
    """(S1, ST) of each input of :func:`g_function`: Vᵢ = 1 / (3 (1 + aᵢ)²),
    V = Π (1 + Vᵢ) − 1, STᵢ = Vᵢ Π_{j≠i} (1 + Vⱼ) / V."""
    partial = [1.0 / (3.0 * (1.0 + a) ** 2) for a in G_COEFFICIENTS]
    product = math.prod(1.0 + v for v in partial)
    total = product - 1.0
    return {
        f"x{i + 1}": (v / total, v * product / (1.0 + v) / total) for i, v in enumerate(partial)
    }
