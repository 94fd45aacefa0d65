"""Fast simulation of the head-suspension rig for fitting (the Exudyn rig is ``model.rig``).

The suspension law is the project's one law, :func:`panto_doe.model.forces.suspension_force`,
evaluated with the numpy namespace. It is separable, ``F(z, ż) = F(z, 0) + F(0, ż) − F(0, 0)``
(spring and stops depend on z only, damping and friction on ż only; a test checks this), so
the law is tabulated once per parameter vector, with any velocity-only force term an effect
brings (:attr:`panto_doe.discrepancy.effects.Effect.velocity_force`) — the elastic part on a
fine z grid, the dissipative part on an asinh-spaced ż grid that resolves the friction
regularisation — and a compiled (numba) integrator reads the tables.

Integrator: Störmer–Verlet with both velocity half-steps implicit in the dissipative force
(a monotone scalar equation, solved by safeguarded Newton), second order and stable for the
stiff regularised friction. The Exudyn rig (generalized-α) and this one agree within the
tolerance stated in tests/discrepancy/test_rig_agreement.py.

References
----------
E. Hairer, C. Lubich, G. Wanner, "Geometric numerical integration", Springer 2006, §I.1.4
(Störmer–Verlet).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numba
import numpy as np

from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.rig import RigConditions
from panto_doe.model.suspension import HeadSuspension

#: A velocity-only force term [N] of the compression velocity [m/s].
VelocityTerm = Callable[[np.ndarray], np.ndarray]
#: Time step of the fast integrator [s]; a test halves it and compares (step convergence).
STEP_S = 2e-4
_Z_SPACING_M = 5e-6
_V_MAX_M_PER_S = 20.0
_N_V = 4001


def _tables(susp: HeadSuspension, z_max_m: float, extra: Sequence[VelocityTerm] = ()):
    """Tabulate the elastic and dissipative parts of the law for one parameter vector;
    ``extra`` velocity-only force terms (effects' own, effects.force_terms) join the latter."""
    law = susp.law()
    z_grid = np.arange(-0.005, z_max_m + 0.005, _Z_SPACING_M)
    elastic = suspension_force(NUMPY_MATH, z_grid, np.zeros_like(z_grid), law)
    v0 = max(law.friction_regularisation_velocity_m_per_s, 1e-9) / 20.0
    u_max = np.arcsinh(_V_MAX_M_PER_S / v0)
    u_grid = np.linspace(-u_max, u_max, _N_V)
    v_grid = v0 * np.sinh(u_grid)
    zero = np.zeros_like(v_grid)
    dissipative = suspension_force(NUMPY_MATH, zero, v_grid, law) - suspension_force(
        NUMPY_MATH, zero, zero, law
    )
    for term in extra:
        dissipative = dissipative + term(v_grid) - term(np.zeros(1))[0]
    return z_grid[0], _Z_SPACING_M, elastic, v0, u_grid[0], u_grid[1] - u_grid[0], dissipative


@numba.njit(cache=True)
def _lookup_uniform(x0, dx, table, x):
    """Linear interpolation on a uniform grid, linear extrapolation beyond its ends."""
    n = table.shape[0]
    s = (x - x0) / dx
    i = int(np.floor(s))
    i = min(max(i, 0), n - 2)
    w = s - i
    slope = (table[i + 1] - table[i]) / dx
    return table[i] + w * (table[i + 1] - table[i]), slope


@numba.njit(cache=True)
def _dissipative(v0, u0, du, table, v):
    """Dissipative force and its slope d/dv from the asinh-spaced table."""
    u = np.arcsinh(v / v0)
    f, slope_u = _lookup_uniform(u0, du, table, u)
    dudv = 1.0 / np.sqrt(v * v + v0 * v0)
    return f, slope_u * dudv


@numba.njit(cache=True)
def _implicit_half_step(v_old, rhs, half_h, mass, v0, u0, du, dtab):
    """Solve m (v − v_old) + half_h F_d(v) = half_h rhs for v (monotone; safeguarded Newton)."""
    # g(v) = m (v − v_old) + half_h (F_d(v) − rhs) has g' ≥ m, so the root lies between
    # v_old and v_old − g(v_old)/m: a bracket for the safeguarded Newton iteration.
    fd, _ = _dissipative(v0, u0, du, dtab, v_old)
    g_old = half_h * (fd - rhs)
    lo = min(v_old, v_old - g_old / mass)
    hi = max(v_old, v_old - g_old / mass)
    if hi - lo < 1e-15:
        return v_old
    v = v_old - g_old / mass
    for _ in range(80):
        fd, dfd = _dissipative(v0, u0, du, dtab, v)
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
def _integrate(z_init, mass, load, h, n_steps, z0, dz, etab, v0, u0, du, dtab):
    """Free motion ``m z̈ = load − F(z, ż)`` from rest; returns z at t = k h, k = 0..n_steps."""
    out = np.empty(n_steps + 1)
    z = z_init
    v = 0.0
    out[0] = z
    half_h = 0.5 * h
    fel, _ = _lookup_uniform(z0, dz, etab, z)
    for k in range(n_steps):
        v = _implicit_half_step(v, load - fel, half_h, mass, v0, u0, du, dtab)
        z = z + h * v
        fel, _ = _lookup_uniform(z0, dz, etab, z)
        v = _implicit_half_step(v, load - fel, half_h, mass, v0, u0, du, dtab)
        out[k + 1] = z
    return out


def simulate_free_decay(
    susp: HeadSuspension,
    rig: RigConditions,
    time_s: np.ndarray,
    step_s: float = STEP_S,
    extra: Sequence[VelocityTerm] = (),
) -> np.ndarray:
    """Compression [m] at ``time_s`` after release from rest at ``initial_compression_m``
    (``extra``: velocity-only force terms added to the law)."""
    t_end = float(np.max(time_s))
    n_steps = int(np.ceil(t_end / step_s)) + 1
    static = max(rig.static_load_N - susp.preload_N, 0.0) / max(susp.stiffness_N_per_m, 1.0)
    z_max = max(2.0 * rig.initial_compression_m, 2.0 * static, susp.end_stop_distance_m) + 0.02
    z0, dz, etab, v0, u0, du, dtab = _tables(susp, z_max, extra)
    traj = _integrate(
        rig.initial_compression_m,
        rig.mass_kg,
        rig.static_load_N,
        step_s,
        n_steps,
        z0,
        dz,
        etab,
        v0,
        u0,
        du,
        dtab,
    )
    grid = np.arange(n_steps + 1) * step_s
    return np.interp(time_s, grid, traj)


def force_displacement(
    susp: HeadSuspension,
    rig: RigConditions,
    displacement_m: np.ndarray,
    velocity_m_per_s: np.ndarray,
    acceleration_m_per_s2: np.ndarray,
    extra: Sequence[VelocityTerm] = (),
) -> np.ndarray:
    """Measured force of the imposed-displacement test, ``F_susp(z, ż) + m z̈`` [N]
    (``extra``: velocity-only force terms added to the law).

    Algebraic: the imposed motion fixes the state, no integration is needed.
    """
    law = susp.law()
    force = (
        suspension_force(NUMPY_MATH, displacement_m, velocity_m_per_s, law)
        + rig.mass_kg * acceleration_m_per_s2
    )
    return force + sum(term(velocity_m_per_s) for term in extra)
