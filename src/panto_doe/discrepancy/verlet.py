"""The compiled (numba) Störmer–Verlet integrator of a one-degree-of-freedom mechanism.

``m ẍ = u(t) − F_e(x) − F_d(ẋ)``: the elastic part F_e tabulated on a uniform x grid (read
by linear interpolation, :func:`lookup_uniform`), the force u given at every step, the
dissipative part F_d in one of two forms, each with its velocity half-step:

- tabulated (the fast rig, :mod:`panto_doe.discrepancy.rig_fast`): F_d on an asinh-spaced
  velocity grid that resolves the friction regularisation, both half-steps implicit in it
  (a monotone scalar equation, solved by safeguarded Newton; second order, stable for the
  stiff regularised friction);
- analytic (the driven kind's output error, :mod:`panto_doe.discrepancy.driven`):
  C ẋ + c2 ẋ|ẋ| + F tanh(ẋ/v_reg) (:func:`analytic_dissipative`) by the trapezoidal rule,
  its implicit half linearly implicit (one Newton step; second order).

:func:`stormer_verlet` is the one loop both use (compiled once per form); which form applies
is the law's: a non-empty velocity table is the tabulated form, an empty one the analytic.

References
----------
E. Hairer, C. Lubich, G. Wanner, "Geometric numerical integration", Springer 2006, §I.1.4
(Störmer–Verlet).
"""

from __future__ import annotations

import numba
import numpy as np

#: An empty velocity table: the dissipative law is the analytic one.
NO_TABLE = np.zeros(0)


@numba.njit(cache=True)
def lookup_uniform(x0, dx, table, x):
    """Linear interpolation on a uniform grid, linear extrapolation beyond its ends."""
    n = table.shape[0]
    s = (x - x0) / dx
    i = int(np.floor(s))
    i = min(max(i, 0), n - 2)
    w = s - i
    slope = (table[i + 1] - table[i]) / dx
    return table[i] + w * (table[i + 1] - table[i]), slope


@numba.njit(cache=True)
def tabulated_dissipative(v0, u0, du, table, v):
    """Dissipative force and its slope d/dv from the asinh-spaced table."""
    u = np.arcsinh(v / v0)
    f, slope_u = lookup_uniform(u0, du, table, u)
    dudv = 1.0 / np.sqrt(v * v + v0 * v0)
    return f, slope_u * dudv


@numba.njit(cache=True)
def analytic_dissipative(v, damping, quadratic, friction, v_reg):
    """C ẋ + c2 ẋ|ẋ| + F tanh(ẋ/v_reg) and its slope (the law's dissipative part, the same
    terms as :func:`panto_doe.model.forces.suspension_force`; a test checks they agree)."""
    f = damping * v + quadratic * v * abs(v)
    df = damping + 2.0 * quadratic * abs(v)
    if friction != 0.0:  # without friction its terms are exact zeros: tanh skipped
        th = np.tanh(v / v_reg)
        f += friction * th
        df += friction * (1.0 - th * th) / v_reg
    return f, df


@numba.njit(cache=True)
def newton_half_step(v_old, rhs, half_h, mass, v0, u0, du, dtab):
    """Solve m (v − v_old) + half_h F_d(v) = half_h rhs for v (monotone; safeguarded Newton)."""
    # g(v) = m (v − v_old) + half_h (F_d(v) − rhs) has g' ≥ m, so the root lies between
    # v_old and v_old − g(v_old)/m: a bracket for the safeguarded Newton iteration.
    fd, _ = tabulated_dissipative(v0, u0, du, dtab, v_old)
    g_old = half_h * (fd - rhs)
    lo = min(v_old, v_old - g_old / mass)
    hi = max(v_old, v_old - g_old / mass)
    if hi - lo < 1e-15:
        return v_old
    v = v_old - g_old / mass
    for _ in range(80):
        fd, dfd = tabulated_dissipative(v0, u0, du, dtab, v)
        g = mass * (v - v_old) + half_h * (fd - rhs)
        if g > 0.0:
            hi = v
        else:
            lo = v
        dg = mass + half_h * dfd
        step = g / dg
        v_new = v - step
        if v_new <= lo or v_new >= hi:
            v_new = 0.5 * (lo + hi)
        if abs(v_new - v) < 1e-13:
            return v_new
        v = v_new
    return v


@numba.njit(cache=True)
def linear_half_step(v, rhs, half_h, mass, damping, quadratic, friction, v_reg, first):
    """Velocity half-step of the analytic law, explicit in the dissipative force in the
    first half and linearly implicit in the second (one Newton step of
    m (v − v_old) + h/2 F_d(v) = h/2 rhs from v_old): the trapezoidal rule on F_d, second
    order for every law (one Newton step leaves an O(h³) local error) and A-stable, so the
    stiff regularised friction needs no iterations. For C ẋ alone the second half is
    exactly implicit. Implicit in both halves (backward Euler twice) is first order: at
    ω h = 0.05 it biases the refitted mass of the 50 Hz records of
    scripts/interval_coverage.py by −0.5 % beside quadratic damping, 8 × its 95 % interval."""
    fd, dfd = analytic_dissipative(v, damping, quadratic, friction, v_reg)
    if first:
        return v + half_h * (rhs - fd) / mass
    return v + half_h * (rhs - fd) / (mass + half_h * dfd)


@numba.njit(cache=True)
def _half_step(v, rhs, half_h, mass, law, dtab, first):
    """The half-step of the law's form: ``law`` is (v0, u0, du) of the table ``dtab``, or
    (C, c2, F, v_reg) when ``dtab`` is None."""
    if dtab is None:
        return linear_half_step(v, rhs, half_h, mass, law[0], law[1], law[2], law[3], first)
    return newton_half_step(v, rhs, half_h, mass, law[0], law[1], law[2], dtab)


@numba.njit(cache=True)
def stormer_verlet(x_init, v_init, mass, h, n_sub, drive, x0, dx, etab, law, dtab):
    """x at every sample from (x_init, v_init), ``n_sub`` steps of ``h`` a sample, the force
    ``drive`` given at every step (``(n − 1) · n_sub + 1`` values for n samples), the
    elastic table ``etab`` on the grid ``x0 + k dx``, the dissipative law ``law``/``dtab``
    (:func:`_half_step`; an empty ``dtab``: the analytic law)."""
    # the loop compiled once per form, the analytic one with dtab None: a branch on None is
    # resolved as it is compiled, one on the table's length is taken at every half-step
    if dtab.shape[0] > 0:
        return _integrate(x_init, v_init, mass, h, n_sub, drive, x0, dx, etab, law, dtab)
    return _integrate(x_init, v_init, mass, h, n_sub, drive, x0, dx, etab, law, None)


@numba.njit(cache=True)
def _integrate(x_init, v_init, mass, h, n_sub, drive, x0, dx, etab, law, dtab):
    """The loop of :func:`stormer_verlet` (``dtab`` None: the analytic law)."""
    n = (drive.shape[0] - 1) // n_sub + 1
    out = np.empty(n)
    x = x_init
    v = v_init
    out[0] = x
    half_h = 0.5 * h
    fel, _ = lookup_uniform(x0, dx, etab, x)
    for k in range(n - 1):
        for j in range(n_sub):
            ua = drive[k * n_sub + j]
            ub = drive[k * n_sub + j + 1]
            v = _half_step(v, ua - fel, half_h, mass, law, dtab, True)
            x = x + h * v
            fel, _ = lookup_uniform(x0, dx, etab, x)
            v = _half_step(v, ub - fel, half_h, mass, law, dtab, False)
        out[k + 1] = x
    return out
