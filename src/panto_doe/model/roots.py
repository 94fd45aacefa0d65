"""Scalar root finding for the static solves of a model build, without SciPy.

Building a model solves a few scalar equations (the four-bar's closing angle, the coupling
rod's base point, the static suspension compression, the contact penetration).
``scipy.optimize.brentq`` did this, but importing ``scipy.optimize`` costs more than
everything else ``panto-doe simulate`` does besides the simulation
(benchmarks/bench_command.py). :func:`find_root` is Brent's method (R. P. Brent,
*Algorithms for Minimization without Derivatives*, 1973, ch. 4: inverse quadratic
interpolation or secant steps, kept inside a sign-changing bracket, bisection whenever
they would not shrink it fast enough) with brentq's stopping rule, so it returns a root to
the same tolerance (tests/model/test_roots.py compares the two).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

#: Relative part of the stopping tolerance, as brentq's default ``rtol`` (4 ε).
RELATIVE_TOLERANCE = 4.0 * sys.float_info.epsilon


def find_root(
    f: Callable[[float], float], a: float, b: float, xtol: float, max_iterations: int = 100
) -> float:
    """A root of ``f`` in [a, b], where ``f(a)`` and ``f(b)`` differ in sign.

    Parameters
    ----------
    f : callable
        Continuous function of one float.
    a, b : float
        Bracket ends.
    xtol : float
        Absolute tolerance: the returned x lies within ``xtol + 4 ε |x|`` of a sign change
        of ``f`` (brentq's rule).
    max_iterations : int
        Evaluations of ``f`` allowed after the two at the ends.

    Returns
    -------
    float
        The root.

    Raises
    ------
    ValueError
        When ``f(a)`` and ``f(b)`` have the same sign.
    RuntimeError
        When ``max_iterations`` evaluations do not reach the tolerance.
    """
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if fa * fb > 0.0:
        raise ValueError(f"f({a}) = {fa} and f({b}) = {fb} have the same sign")
    c, fc = a, fa
    step = previous = b - a
    for _ in range(max_iterations):
        if fb * fc > 0.0:  # keep the root between b and c
            c, fc = a, fa
            step = previous = b - a
        if abs(fc) < abs(fb):  # b is the best estimate so far
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 0.5 * (xtol + RELATIVE_TOLERANCE * abs(b))
        half = 0.5 * (c - b)
        if abs(half) <= tol or fb == 0.0:
            return b
        step, previous = _next_step(a, b, c, fa, fb, fc, half, tol, step, previous)
        a, fa = b, fb
        b += step if abs(step) > tol else math.copysign(tol, half)
        fb = f(b)
    raise RuntimeError(f"no root to {xtol:g} in {max_iterations} iterations (last x = {b})")


def _next_step(
    a: float,
    b: float,
    c: float,
    fa: float,
    fb: float,
    fc: float,
    half: float,
    tol: float,
    step: float,
    previous: float,
) -> tuple[float, float]:
    """Brent's (step, previous step): interpolation when it lands well inside the bracket
    and the steps shrink fast enough, else bisection (``half`` = midpoint − b)."""
    if abs(previous) < tol or abs(fa) <= abs(fb):
        return half, half
    s = fb / fa
    if a == c:  # two points: secant
        p, q = 2.0 * half * s, 1.0 - s
    else:  # three points: inverse quadratic interpolation
        q, r = fa / fc, fb / fc
        p = s * (2.0 * half * q * (q - r) - (b - a) * (r - 1.0))
        q = (q - 1.0) * (r - 1.0) * (s - 1.0)
    if p > 0.0:
        q = -q
    else:
        p = -p
    if 2.0 * p < min(3.0 * half * q - abs(tol * q), abs(previous * q)):
        return p / q, step
    return half, half
