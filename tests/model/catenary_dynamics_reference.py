"""Independent transient of a simple catenary under a moving constant force (finite differences).

Written for the tests of ``panto_doe`` separately from ``src/panto_doe/model/catenary/fe.py``
(the Exudyn finite-element line): it shares no code with it. It extends the separately
written static reference :mod:`catenary_reference` (its uniform grid, its difference
operators and its static design) to the dynamics, with a different discretisation and time
integration from the Exudyn model's:

* space: the same finite differences as :mod:`catenary_reference` (uniform grid ``dx``,
  second-order central differences of ``EI w'''' − T w''``, pinned ends by ghost points),
  the equation of each node multiplied by ``dx`` to give nodal forces; **lumped** masses
  (``ρ dx`` a node, plus clamp + half dropper at dropper nodes and the steady-arm mass at
  interior supports) — the Exudyn line has consistent Hermite masses on 1 m elements;
* droppers: tension-only springs between the two wires' nodes, ``k max(0, stretch)``,
  exactly (the Exudyn line rounds the slack onset over 0.01 mm);
* steady arms and messenger supports: linear springs to ground at the interior supports;
  both line ends held;
* damping: Rayleigh ``C = α M + β K`` with ``K`` the wires and the support springs (no
  droppers), as the parameter set defines it;
* time: explicit central differences (leap-frog; the damping force from the half-step
  velocity), half the step of its stability limit (bounded from the largest
  eigenvalue) — the Exudyn model integrates implicitly (generalized-α);
* load: a force of constant magnitude moving at constant speed, shared between the two
  nodes either side of it (linear weights), from ``t = 0`` with the line at rest in its
  static design.

Displacements are about the static design (gravity balanced there; :func:`catenary_reference.
static_design` solves it), so the uplift of a node is its coordinate.
"""

from __future__ import annotations

from dataclasses import dataclass

import catenary_reference as cr
import numpy as np
import scipy.sparse as sp

STABILITY_MARGIN = 0.5  # the step is at most half the explicit stability limit
#: and at most this [s]: ω dt ≤ 0.013 up to 20 Hz (central differences' period error
#: (ω dt)²/24 < 1e-5), the force moving ≤ 8.4 mm a step at 300 km/h
MAX_STEP_S = 1e-4


@dataclass(frozen=True)
class Line:
    """Both wires on one grid: nodes ``0..N`` of the CW, then the same of the MW."""

    grid: object
    stiffness: sp.csr_matrix  # nodal forces per displacement, droppers excluded
    mass_kg: np.ndarray
    held: np.ndarray  # the four end coordinates
    dropper_cw: np.ndarray
    dropper_mw: np.ndarray
    dropper_stretch_m: np.ndarray  # static stretch F/k of each dropper
    dropper_stiffness_N_per_m: float


def build_line(cat: dict, n_spans: int, dx_m: float) -> Line:
    """Grid, stiffness, lumped masses and droppers of ``n_spans`` spans (``cat`` as in
    :mod:`catenary_reference`)."""
    grid = cr._Grid(cat, n_spans, dx_m)
    n = grid.N + 1
    a_c, a_m = cr._wire_ops(cat, grid)
    springs = np.zeros(2 * n)
    springs[grid.interior_support_nodes] = cat["steady_arm_stiffness_N_per_m"]
    springs[n + grid.interior_support_nodes] = cat["messenger_support_stiffness_N_per_m"]
    stiffness = (sp.block_diag([dx_m * a_c, dx_m * a_m]) + sp.diags(springs)).tocsr()
    mass = np.concatenate(
        [
            np.full(n, cat["contact_wire_mass_kg_per_m"] * dx_m),
            np.full(n, cat["messenger_wire_mass_kg_per_m"] * dx_m),
        ]
    )
    half_dropper = 0.5 * cat["dropper_mass_kg"]
    np.add.at(mass, grid.dropper_nodes, cat["contact_wire_clamp_mass_kg"] + half_dropper)
    np.add.at(mass, n + grid.dropper_nodes, cat["messenger_wire_clamp_mass_kg"] + half_dropper)
    np.add.at(mass, grid.interior_support_nodes, cat["steady_arm_mass_kg"])
    design = cr.static_design(cat, n_spans, dx_m)
    assert not design["slack"].any()  # the design holds every dropper taut
    k = float(cat["dropper_stiffness_N_per_m"])
    return Line(
        grid,
        stiffness,
        mass,
        np.array([0, grid.N, n, n + grid.N]),
        grid.dropper_nodes,
        n + grid.dropper_nodes,
        design["dropper_force_N"] / k,
        k,
    )


def stable_step_s(line: Line, alpha: float, beta: float) -> float:
    """A stable central-difference step [s]: ``2/ω (√(1 + ζ²) − ζ)`` with ω bounded from
    above by the largest row sum of ``|M⁻¹ K|`` (Gershgorin; droppers taut, free nodes)."""
    k = line.dropper_stiffness_N_per_m
    row_sum = abs(line.stiffness) @ np.ones(line.stiffness.shape[0])
    row_sum[line.dropper_cw] += 2 * k
    row_sum[line.dropper_mw] += 2 * k
    free = np.setdiff1d(np.arange(len(row_sum)), line.held)
    omega = float(np.sqrt(np.max(row_sum[free] / line.mass_kg[free])))
    zeta = 0.5 * (alpha / omega + beta * omega)
    return 2.0 / omega * (np.sqrt(1.0 + zeta**2) - zeta)


@dataclass(frozen=True)
class Transient:
    """Largest uplift [m] of the CW at the probe positions over the run, and the step used."""

    probes_m: tuple[float, ...]
    max_uplift_m: np.ndarray
    time_step_s: float


def moving_force(
    line: Line,
    force_N: float,
    speed_m_per_s: float,
    x0_m: float,
    end_time_s: float,
    probes_m: tuple[float, ...],
    alpha: float,
    beta: float,
) -> Transient:
    """Integrate the line under an upward ``force_N`` at ``x0_m + v t`` until ``end_time_s``."""
    grid = line.grid
    dt_limit = stable_step_s(line, alpha, beta)
    steps = int(np.ceil(end_time_s / min(STABILITY_MARGIN * dt_limit, MAX_STEP_S)))
    dt = end_time_s / steps
    probe_nodes = np.array([grid.node_of(x) for x in probes_m])
    u = np.zeros(line.stiffness.shape[0])
    v = np.zeros_like(u)  # velocity at the half step before the current one
    inv_mass = 1.0 / line.mass_kg
    inv_mass[line.held] = 0.0  # held coordinates never move
    k = line.dropper_stiffness_N_per_m
    static = k * line.dropper_stretch_m
    largest = np.zeros(len(probe_nodes))
    for step in range(steps):
        x = x0_m + speed_m_per_s * step * dt
        j = int(x // grid.dx)
        w = x / grid.dx - j
        f = -(line.stiffness @ (u + beta * v)) - alpha * line.mass_kg * v
        tension = k * np.maximum(
            line.dropper_stretch_m + u[line.dropper_mw] - u[line.dropper_cw], 0
        )
        f[line.dropper_cw] += tension - static
        f[line.dropper_mw] -= tension - static
        f[j] += (1.0 - w) * force_N
        f[j + 1] += w * force_N
        v += dt * inv_mass * f
        u += dt * v
        np.maximum(largest, u[probe_nodes], out=largest)
    return Transient(tuple(probes_m), largest, dt)
