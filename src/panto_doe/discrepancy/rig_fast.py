"""Fast simulation of the head-suspension rig for fitting (the Exudyn rig is ``model.rig``).

The suspension law is the project's one law, :func:`panto_doe.model.forces.suspension_force`,
evaluated with the numpy namespace. It is separable, ``F(z, ż) = F(z, 0) + F(0, ż) − F(0, 0)``
(spring and stops depend on z only, damping and friction on ż only; a test checks this), so
the law is tabulated once per parameter vector, with any velocity-only force term an effect
brings (:attr:`panto_doe.discrepancy.effects.Effect.velocity_force`) — the elastic part on a
fine z grid, the dissipative part on an asinh-spaced ż grid that resolves the friction
regularisation — and the compiled integrator (:func:`panto_doe.discrepancy.verlet.
stormer_verlet`, both velocity half-steps implicit in the tabulated dissipative force)
reads the tables, driven by the constant static load from rest. The Exudyn rig
(generalized-α) and this one agree within the tolerance stated in
tests/discrepancy/test_rig_agreement.py.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from panto_doe.discrepancy.verlet import stormer_verlet
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.rig import RigConditions
from panto_doe.model.suspension import HeadSuspension

#: A velocity-only force term [N] of the compression velocity [m/s].
VelocityTerm = Callable[[np.ndarray], np.ndarray]
#: Time step of the fast integrator [s]; a test halves it and compares (step convergence).
STEP_S = 2e-4
#: Spacing of the elastic table [m], at most half the end-stop smoothing (the table's
#: linear interpolation then follows the rounded kink: error ≤ (K_B − K) e/64, a sixteenth
#: of the rounding's own (K_B − K) e/4).
_Z_SPACING_M = 5e-6
_V_MAX_M_PER_S = 20.0
_N_V = 4001


def _tables(susp: HeadSuspension, z_max_m: float, extra: Sequence[VelocityTerm] = ()):
    """Tabulate the elastic and dissipative parts of the law for one parameter vector;
    ``extra`` velocity-only force terms (effects' own, effects.force_terms) join the latter."""
    law = susp.law()
    dz = min(_Z_SPACING_M, law.end_stop_smoothing_m / 2.0)  # the rounded kink resolved
    z_grid = np.arange(-0.005, z_max_m + 0.005, dz)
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
    return z_grid[0], dz, elastic, v0, u_grid[0], u_grid[1] - u_grid[0], dissipative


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
    traj = stormer_verlet(
        rig.initial_compression_m,
        0.0,
        rig.mass_kg,
        step_s,
        1,
        np.full(n_steps + 1, rig.static_load_N),
        z0,
        dz,
        etab,
        np.array([v0, u0, du]),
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
