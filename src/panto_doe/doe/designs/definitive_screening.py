"""Definitive screening designs (three levels, 2m + 1 runs for m factors, m even).

A conference matrix C of order m (zero diagonal, ±1 elsewhere, CᵀC = (m − 1) I) gives
the design ``[C; −C; 0]`` (Xiao, Lin & Bai 2012): its fold-over makes every main effect
orthogonal to every two-factor interaction and every quadratic effect; main effects are
orthogonal to each other; every column holds three zeros, so quadratic effects are
estimable. C comes from Paley's construction on the finite field of q = m − 1 elements
(a Jacobsthal matrix), for q an odd prime or the square of one. k factors take the first k
columns of the smallest such order m ≥ k (m even): 2k + 1 runs for k even when q = k − 1
is such a prime power, 2k + 3 for k odd as in Jones & Nachtsheim; orders 16, 22 and 28
have no Paley matrix here, so 15–16 factors take order 18 and 21–22 order 24.

References
----------
Jones, B. & Nachtsheim, C. J. (2011). A class of three-level designs for definitive
screening in the presence of second-order effects. *J. Quality Technology* 43(1), 1–15.
Xiao, L., Lin, D. K. J. & Bai, F. (2012). Constructing definitive screening designs using
conference matrices. *J. Quality Technology* 44(1), 2–8.
Paley, R. E. A. C. (1933). On orthogonal matrices. *J. Math. Phys.* 12, 311–320.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydantic import Field

from panto_doe.doe.designs.design import Design, DesignType, assemble
from panto_doe.doe.factors import Factor, check_factors
from panto_doe.errors import InputError
from panto_doe.schema_base import StrictModel

#: Largest conference-matrix order searched (a design of up to 2 · 200 + 1 runs).
MAX_ORDER = 200


def _prime(n: int) -> bool:
    return n >= 2 and all(n % d for d in range(2, int(n**0.5) + 1))


def _field(q: int) -> tuple[int, int] | None:
    """``(p, e)`` with q = pᵉ, p an odd prime and e ∈ {1, 2}; None for any other q."""
    if _prime(q) and q > 2:
        return q, 1
    root = round(q**0.5)
    return (root, 2) if root * root == q and _prime(root) and root > 2 else None


def conference_order(k: int) -> int:
    """The smallest even order m ≥ max(k, 4) with a Paley conference matrix here."""
    for m in range(max(k + k % 2, 4), MAX_ORDER + 1, 2):
        if _field(m - 1) is not None:
            return m
    raise InputError(
        "too many factors for a definitive screening design",
        field="factors",
        value=k,
        allowed=f"at most {MAX_ORDER} factors",
    )


def _quadratic_character(p: int, e: int) -> np.ndarray:
    """χ(x − y) for all elements x, y of GF(pᵉ) (element a + b·i stored as a + b·p, with
    i² = n the least quadratic non-residue mod p when e = 2)."""
    n = next(r for r in range(2, p) if pow(r, (p - 1) // 2, p) == p - 1) if e == 2 else 0
    index = np.arange(p**e)
    a, b = index % p, index // p  # b = 0 in GF(p)
    squares = {
        int((x * x + n * y * y) % p + (2 * x * y % p) * p) for x, y in zip(a, b, strict=True)
    }
    squares.discard(0)
    da = (a[:, None] - a[None, :]) % p
    db = (b[:, None] - b[None, :]) % p
    code = da + db * p
    chi = np.where(np.isin(code, list(squares)), 1, -1)
    return np.where(code == 0, 0, chi)


def conference_matrix(m: int) -> np.ndarray:
    """Paley's conference matrix of order m (q = m − 1 an odd prime or its square):
    symmetric for q ≡ 1 (mod 4), antisymmetric for q ≡ 3 (mod 4); CCᵀ = (m − 1) I."""
    field = _field(m - 1)
    if field is None:
        raise InputError(
            "no Paley conference matrix of this order",
            field="order",
            value=m,
            allowed="m with m − 1 an odd prime or the square of one",
        )
    q = m - 1
    sign = 1 if q % 4 == 1 else -1
    matrix = np.zeros((m, m), dtype=int)
    matrix[0, 1:] = 1
    matrix[1:, 0] = sign
    matrix[1:, 1:] = _quadratic_character(*field)
    return matrix


def definitive_screening(
    factors: Sequence[Factor], *, center_points: int = 1, seed: int | None = None
) -> Design:
    """Definitive screening design of k ≥ 3 factors: ``[C; −C]`` on the first k columns
    of a conference matrix C, plus ``center_points`` centre runs (the construction has one).
    """
    factors = check_factors(factors)
    if len(factors) < 3:
        raise InputError(
            "a definitive screening design needs at least three factors",
            field="factors",
            value=len(factors),
        )
    c = conference_matrix(conference_order(len(factors)))[:, : len(factors)]
    return assemble(
        "definitive_screening",
        factors,
        np.vstack([c, -c]),
        center_points=center_points,
        seed=seed,
        info={"conference_order": len(c)},
    )


class DefinitiveScreeningOptions(StrictModel):
    """Options of a definitive screening design."""

    center_points: int = Field(
        default=1, ge=1, le=100, description="centre runs, 1–100 (the design has one)"
    )


DEFINITIVE_SCREENING = DesignType(
    name="definitive_screening",
    options=DefinitiveScreeningOptions,
    build=lambda f, o, seed: definitive_screening(f, center_points=o.center_points, seed=seed),
    points=lambda levels, o: 2 * conference_order(len(levels)) + o.center_points,
    analyses=("sensitivity",),  # three levels, 2k + 1 runs: a main-effect (linear) screening
    min_factors=3,
)
