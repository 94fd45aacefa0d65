"""Finite-element simple catenary (``catenary.model: fe``): wires as tensioned beams.

Vertical plane, small displacements. Contact wire (CW) and messenger wire (MW) are
Euler–Bernoulli beams under axial tension, ``EI w'''' − T w'' + ρ ẅ = q``, discretised by
Hermite cubic elements (nodes carry height and slope; consistent mass, bending plus
geometric stiffness). Line of ``n_spans`` spans; supports at every ``span_length_m``:

- interior supports: a steady arm (vertical spring ``steady_arm_stiffness_N_per_m`` to
  ground, point mass ``steady_arm_mass_kg`` on the CW) and a messenger support (vertical
  spring ``messenger_support_stiffness_N_per_m``);
- both line ends: both wires pinned (height fixed, slope free) — the anchors;
- droppers at ``dropper_positions_m`` in every span: tension-only springs
  ``dropper_stiffness_N_per_m`` between MW and CW (slack under compression, smoothed over
  ``DROPPER_SMOOTHING_M``), clamp masses on both wires, half the dropper mass on each;
- gravity on every mass; Rayleigh damping ``D = α M + β K`` of the wires and supports.

Static equilibrium (:func:`static_design`, solved, not assumed): the CW held at the design
heights (0 at the supports, presag ``−p 4ξ(1−ξ)`` at the droppers, ξ = x/L in the span)
under gravity gives the dropper and steady-arm forces; the MW under gravity and the dropper
forces, held at the encumbrance at the supports, gives its shape; the dropper unstretched
lengths and the spring rest heights follow. The Exudyn model (coordinates: CW height, MW
height minus the encumbrance, and their slopes) carries gravity, the rest lengths and the
springs, so the design is its equilibrium — tested by a static solve.

Exudyn: one ``NodeGenericODE2`` per mesh node (4 coordinates: CW w, θ; MW w, θ), one
``ObjectGenericODE2`` with the sparse constant M, K, D and the constant gravity and spring
preload vector (one Jacobian a run: the factorisation is reused), the droppers as
``CoordinateSpringDamper`` user-function connectors, the anchors as coordinate constraints.
Moving contact: the contact point travels at the train speed; a penalty force
(:func:`panto_doe.model.forces.contact_force`, unilateral) acts between the pantograph's
contact marker and the CW at that point, applied to the four coordinates of the element
under it by the Hermite shape functions (consistent) through ``LoadCoordinate`` objects whose
markers move to the current element each step (PreStep). Several pantographs: one contact
point each. Columns: ``contact_force_{name}_N``, ``uplift_at_support_{k}_m`` (CW at support k
above its static height).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.errors import InputError
from panto_doe.model.fields import nonneg, positive, positive_list
from panto_doe.model.forces import (
    PYTHON_MATH,
    MathNamespace,
    contact_force,
    contact_penetration_m,
    smooth_ramp,
)
from panto_doe.model.interface import CatenaryKind, ColumnReader, ContactPoint

if TYPE_CHECKING:
    import scipy.sparse as sp

    from panto_doe.model.builder import Builder

GRAVITY_M_PER_S2 = 9.81
DROPPER_SMOOTHING_M = 1e-5  # slack onset rounded over ±0.01 mm (1 N at 100 kN/m) for Newton
END_MARGIN_M = 1.0  # contact points start/stop this far inside the anchors
CW_W, CW_T, MW_W, MW_T = range(4)  # coordinates of a mesh node
MIN_STEPS_PER_ELEMENT = 2  # a nominal element is crossed in >= 2 time steps (contact resolution)
# A node this far either side of every support: the wires kink there (support forces of
# 200-1300 N) and bending rounds the kink over sqrt(EI/T) ~ 0.1 m, which 1 m Hermite
# elements cannot resolve (the messenger sat 2.5 mm high, droppers 2.6 mm long; with these
# nodes the statics match the independent reference to 0.25 % / 0.2 mm)
SUPPORT_NODE_OFFSET_M = 0.1


def dropper_slack(stretch_m: np.ndarray) -> np.ndarray:
    """Which droppers are slack: those carrying no tension under the smoothed law, their
    stretch at or below the ramp's lower edge (−``DROPPER_SMOOTHING_M``); inside the ramp a
    dropper still carries some (a dropper grazing slack is not counted as slack)."""
    return np.asarray(stretch_m) <= -DROPPER_SMOOTHING_M


@dataclass(frozen=True)
class FECatenary:
    """Parameter block of the finite-element simple catenary (see the module doc)."""

    span_length_m: float = positive()
    encumbrance_m: float = positive()
    presag_m: float = nonneg()
    stagger_m: float = nonneg()
    dropper_positions_m: tuple[float, ...] = positive_list()
    contact_wire_tension_N: float = positive()
    contact_wire_mass_kg_per_m: float = positive()
    contact_wire_bending_stiffness_Nm2: float = nonneg()
    messenger_wire_tension_N: float = positive()
    messenger_wire_mass_kg_per_m: float = positive()
    messenger_wire_bending_stiffness_Nm2: float = nonneg()
    dropper_stiffness_N_per_m: float = positive()
    dropper_mass_kg: float = nonneg()
    contact_wire_clamp_mass_kg: float = nonneg()
    messenger_wire_clamp_mass_kg: float = nonneg()
    steady_arm_stiffness_N_per_m: float = positive()
    steady_arm_mass_kg: float = nonneg()
    messenger_support_stiffness_N_per_m: float = positive()
    rayleigh_mass_coefficient_per_s: float = nonneg()
    rayleigh_stiffness_coefficient_s: float = nonneg()
    contact_stiffness_N_per_m: float = positive()
    contact_smoothing_m: float = positive()
    element_length_m: float = positive()


#: The fields of :class:`FECatenary` the static design, M and K (:func:`static_design`,
#: :func:`taut_stiffness`) do not depend on: the damping, the contact law and the stagger (a
#: lateral position).
OUTSIDE_DESIGN = (
    "stagger_m",
    "rayleigh_mass_coefficient_per_s",
    "rayleigh_stiffness_coefficient_s",
    "contact_stiffness_N_per_m",
    "contact_smoothing_m",
)


def design_key(cp: FECatenary) -> FECatenary:
    """``cp`` with the fields of :data:`OUTSIDE_DESIGN` set to 0: equal for two blocks
    exactly when their static design, M and K are (the key of what those determine)."""
    return replace(cp, **dict.fromkeys(OUTSIDE_DESIGN, 0.0))


@dataclass(frozen=True)
class Mesh:
    """Node positions of the line and what sits at each node."""

    x_m: np.ndarray
    support: np.ndarray  # support index k at support nodes, -1 elsewhere
    dropper: np.ndarray  # bool: a dropper hangs at the node

    @property
    def n_coordinates(self) -> int:
        return 4 * len(self.x_m)


def span_mesh(cp: FECatenary) -> np.ndarray:
    """Node positions in one span [0, L): supports, droppers, elements <= element length."""
    inner = cp.dropper_positions_m
    near = [SUPPORT_NODE_OFFSET_M, cp.span_length_m - SUPPORT_NODE_OFFSET_M]
    fixed = sorted(
        {0.0, *inner, cp.span_length_m}
        | {x for x in near if 0 < x < inner[0] or inner[-1] < x < cp.span_length_m}
    )
    nodes = []
    for a, b in itertools.pairwise(fixed):
        n = max(1, math.ceil((b - a) / cp.element_length_m - 1e-9))
        nodes.extend(a + (b - a) * np.arange(n) / n)
    return np.asarray(nodes)


def mesh(cp: FECatenary, n_spans: int) -> Mesh:
    """The line's mesh: ``n_spans`` spans, a node at every support and dropper."""
    one = span_mesh(cp)
    L = cp.span_length_m
    x = np.concatenate([k * L + one for k in range(n_spans)] + [np.array([n_spans * L])])
    support = np.full(len(x), -1)
    support[np.isclose(np.mod(x + 1e-9, L), 0.0, atol=1e-6)] = 0
    support[support == 0] = np.rint(x[support == 0] / L).astype(int)
    local = np.mod(x + 1e-9, L) - 1e-9
    dropper = np.zeros(len(x), bool)
    for d in cp.dropper_positions_m:
        dropper |= np.isclose(local, d, atol=1e-6)
    return Mesh(x, support, dropper)


def _beam_element(le: float, EI: float, T: float, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """Element stiffness (bending + tension) and consistent mass, dofs (w0, θ0, w1, θ1)."""
    kb = (
        EI
        / le**3
        * np.array(
            [
                [12, 6 * le, -12, 6 * le],
                [6 * le, 4 * le * le, -6 * le, 2 * le * le],
                [-12, -6 * le, 12, -6 * le],
                [6 * le, 2 * le * le, -6 * le, 4 * le * le],
            ]
        )
    )
    kg = (
        T
        / (30 * le)
        * np.array(
            [
                [36, 3 * le, -36, 3 * le],
                [3 * le, 4 * le * le, -3 * le, -le * le],
                [-36, -3 * le, 36, -3 * le],
                [3 * le, -le * le, -3 * le, 4 * le * le],
            ]
        )
    )
    me = (
        rho
        * le
        / 420
        * np.array(
            [
                [156, 22 * le, 54, -13 * le],
                [22 * le, 4 * le * le, 13 * le, -3 * le * le],
                [54, 13 * le, 156, -22 * le],
                [-13 * le, -3 * le * le, -22 * le, 4 * le * le],
            ]
        )
    )
    return kb + kg, me


def hermite(xi: float, le: float) -> np.ndarray:
    """Hermite shape functions at ξ ∈ [0, 1] of an element of length le (w0, θ0, w1, θ1)."""
    return np.array(
        [
            1 - 3 * xi**2 + 2 * xi**3,
            le * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            le * (-(xi**2) + xi**3),
        ]
    )


@dataclass(frozen=True)
class Matrices:
    """Sparse constant matrices and the gravity load of the whole line (springs included)."""

    M: sp.csr_matrix
    K: sp.csr_matrix
    gravity_N: np.ndarray


def matrices(cp: FECatenary, m: Mesh) -> Matrices:
    """Assemble M, K (wires, steady arms, messenger supports) and the gravity load vector."""
    # deferred: scipy.sparse costs ~0.45 s CPU to import, and a run on the lumped line
    # (the catenary/__init__ registry imports this module) needs none of it
    import scipy.sparse as sp

    n = m.n_coordinates
    rows, cols, kv, mv = [], [], [], []
    gravity = np.zeros(n)
    for wire, (EI, T, rho) in (
        (
            CW_W,
            (
                cp.contact_wire_bending_stiffness_Nm2,
                cp.contact_wire_tension_N,
                cp.contact_wire_mass_kg_per_m,
            ),
        ),
        (
            MW_W,
            (
                cp.messenger_wire_bending_stiffness_Nm2,
                cp.messenger_wire_tension_N,
                cp.messenger_wire_mass_kg_per_m,
            ),
        ),
    ):
        for e in range(len(m.x_m) - 1):
            le = float(m.x_m[e + 1] - m.x_m[e])
            ke, me = _beam_element(le, EI, T, rho)
            idx = np.array([4 * e + wire, 4 * e + wire + 1, 4 * e + 4 + wire, 4 * e + 5 + wire])
            r, c = np.meshgrid(idx, idx, indexing="ij")
            rows.append(r.ravel()), cols.append(c.ravel())
            kv.append(ke.ravel()), mv.append(me.ravel())
            gravity[idx] -= rho * GRAVITY_M_PER_S2 * le * np.array([0.5, le / 12, 0.5, -le / 12])
    point_mass = np.zeros(n)
    spring = np.zeros(n)
    interior = (m.support > 0) & (m.support < m.support.max())
    point_mass[4 * np.flatnonzero(interior) + CW_W] += cp.steady_arm_mass_kg
    spring[4 * np.flatnonzero(interior) + CW_W] += cp.steady_arm_stiffness_N_per_m
    spring[4 * np.flatnonzero(interior) + MW_W] += cp.messenger_support_stiffness_N_per_m
    drop = np.flatnonzero(m.dropper)
    point_mass[4 * drop + CW_W] += cp.contact_wire_clamp_mass_kg + 0.5 * cp.dropper_mass_kg
    point_mass[4 * drop + MW_W] += cp.messenger_wire_clamp_mass_kg + 0.5 * cp.dropper_mass_kg
    gravity -= GRAVITY_M_PER_S2 * point_mass
    K = sp.coo_matrix((np.concatenate(kv), (np.concatenate(rows), np.concatenate(cols))), (n, n))
    M = sp.coo_matrix((np.concatenate(mv), (np.concatenate(rows), np.concatenate(cols))), (n, n))
    return Matrices((M + sp.diags(point_mass)).tocsr(), (K + sp.diags(spring)).tocsr(), gravity)


def design_height_m(cp: FECatenary, x_m: np.ndarray) -> np.ndarray:
    """Design CW height [m] at the droppers: −presag 4ξ(1 − ξ), ξ = x/L within the span."""
    xi = np.mod(np.asarray(x_m, float) + 1e-9, cp.span_length_m) / cp.span_length_m
    return -cp.presag_m * 4.0 * xi * (1.0 - xi)


@dataclass(frozen=True)
class StaticDesign:
    """The solved static state: coordinates, dropper and support forces, rest lengths."""

    mesh: Mesh
    matrices: Matrices
    q_m: np.ndarray  # all coordinates (CW height, MW height − encumbrance, slopes)
    dropper_nodes: np.ndarray
    dropper_force_N: np.ndarray
    dropper_length_m: np.ndarray
    dropper_unstretched_m: np.ndarray
    preload_N: np.ndarray  # spring preloads: k r at the steady arms and messenger supports


def _held_solve(K: sp.csr_matrix, f: np.ndarray, held: np.ndarray, values: np.ndarray) -> tuple:
    """Solve K q = f + R with q[held] = values; R (reactions) nonzero only at ``held``."""
    import scipy.sparse.linalg as spla  # deferred: as in matrices()

    n = K.shape[0]
    free = np.setdiff1d(np.arange(n), held)
    q = np.zeros(n)
    q[held] = values
    rhs = f[free] - K[free][:, held] @ values
    q[free] = spla.spsolve(K[free][:, free].tocsc(), rhs)
    return q, (K @ q - f)[held]


def static_design(cp: FECatenary, n_spans: int) -> StaticDesign:
    """Solve the static equilibrium of the design (see the module doc)."""
    m = mesh(cp, n_spans)
    mats = matrices(cp, m)
    wires = mats.K.copy().tolil()
    interior = (m.support > 0) & (m.support < m.support.max())
    for k in 4 * np.flatnonzero(interior):  # springs act on held coordinates only: drop them
        wires[k + CW_W, k + CW_W] -= cp.steady_arm_stiffness_N_per_m
        wires[k + MW_W, k + MW_W] -= cp.messenger_support_stiffness_N_per_m
    wires = wires.tocsr()
    supports = np.flatnonzero(m.support >= 0)
    drops = np.flatnonzero(m.dropper)
    cw = np.arange(len(m.x_m)) * 4
    cw_held = np.concatenate([cw[supports] + CW_W, cw[drops] + CW_W])
    cw_values = np.concatenate([np.zeros(len(supports)), design_height_m(cp, m.x_m[drops])])
    cw_idx = np.sort(np.concatenate([cw + CW_W, cw + CW_T]))
    mw_idx = np.sort(np.concatenate([cw + MW_W, cw + MW_T]))
    K_cw = wires[cw_idx][:, cw_idx]
    pos = {c: i for i, c in enumerate(cw_idx)}
    q_cw, reaction = _held_solve(
        K_cw, mats.gravity_N[cw_idx], np.array([pos[c] for c in cw_held]), cw_values
    )
    dropper_force = reaction[len(supports) :]
    f_mw = mats.gravity_N[mw_idx].copy()
    mpos = {c: i for i, c in enumerate(mw_idx)}
    for node, force in zip(drops, dropper_force, strict=True):
        f_mw[mpos[4 * node + MW_W]] -= force
    mw_held = np.array([mpos[4 * s + MW_W] for s in supports])
    q_mw, mw_reaction = _held_solve(
        wires[mw_idx][:, mw_idx], f_mw, mw_held, np.zeros(len(supports))
    )
    q = np.zeros(m.n_coordinates)
    q[cw_idx], q[mw_idx] = q_cw, q_mw
    preload = np.zeros(m.n_coordinates)
    is_interior = interior[supports]
    preload[4 * supports[is_interior] + CW_W] = reaction[: len(supports)][is_interior]
    preload[4 * supports[is_interior] + MW_W] = mw_reaction[is_interior]
    length = cp.encumbrance_m + q[4 * drops + MW_W] - q[4 * drops + CW_W]
    return StaticDesign(
        m,
        mats,
        q,
        drops,
        dropper_force,
        length,
        length - dropper_force / cp.dropper_stiffness_N_per_m,
        preload,
    )


def elasticity_m_per_N(cp: FECatenary, n_spans: int, x_m: np.ndarray) -> np.ndarray:
    """Static CW uplift per unit upward force [m/N] at ``x_m``, droppers taut, anchors pinned."""
    import scipy.sparse.linalg as spla  # deferred: as in matrices()

    m = mesh(cp, n_spans)
    K = taut_stiffness(cp, m, matrices(cp, m).K)
    free = free_coordinates(m)
    lu = spla.splu(K[free][:, free].tocsc())
    out = []
    for x in np.atleast_1d(x_m):
        e, N = _element_at(m, float(x))
        f = np.zeros(m.n_coordinates)
        f[4 * e + np.array([CW_W, CW_T, 4 + CW_W, 4 + CW_T])] = N
        q = np.zeros(m.n_coordinates)
        q[free] = lu.solve(f[free])
        out.append(float(N @ q[4 * e + np.array([CW_W, CW_T, 4 + CW_W, 4 + CW_T])]))
    return np.asarray(out)


def taut_stiffness(cp: FECatenary, m: Mesh, K: sp.csr_matrix) -> sp.csr_matrix:
    """``K`` plus every dropper as a linear spring between its MW and CW heights."""
    import scipy.sparse as sp  # deferred: as in matrices()

    drops = 4 * np.flatnonzero(m.dropper)
    cw, mw = drops + CW_W, drops + MW_W
    k = np.full(len(drops), cp.dropper_stiffness_N_per_m)
    rows = np.concatenate([cw, mw, cw, mw])
    cols = np.concatenate([cw, mw, mw, cw])
    springs = sp.coo_matrix((np.concatenate([k, k, -k, -k]), (rows, cols)), K.shape)
    return (K + springs).tocsr()


def free_coordinates(m: Mesh) -> np.ndarray:
    """Coordinates not held by the anchors (both wires' heights pinned at both line ends)."""
    ends = np.array([0, 4 * (len(m.x_m) - 1)])
    return np.setdiff1d(np.arange(m.n_coordinates), np.concatenate([ends + CW_W, ends + MW_W]))


def _element_at(m: Mesh, x_m: float) -> tuple[int, np.ndarray]:
    """Element index under ``x_m`` and its Hermite shape functions there."""
    e = int(np.clip(np.searchsorted(m.x_m, x_m, side="right") - 1, 0, len(m.x_m) - 2))
    le = float(m.x_m[e + 1] - m.x_m[e])
    return e, hermite((x_m - m.x_m[e]) / le, le)


@lru_cache(maxsize=8)
def _probe_design(cp: FECatenary) -> StaticDesign:
    return static_design(cp, 3)


def check(cp: FECatenary) -> list[tuple[str, Any, str]]:
    """Cross-field problems: dropper positions, element length, a reachable presag."""
    bounds = (0.0, *cp.dropper_positions_m, cp.span_length_m)
    if not all(a < b for a, b in itertools.pairwise(bounds)):
        return [
            (
                "dropper_positions_m",
                list(cp.dropper_positions_m),
                f"increasing positions inside (0, {cp.span_length_m})",
            )
        ]
    if cp.element_length_m > cp.span_length_m / 4:
        return [("element_length_m", cp.element_length_m, f"<= span/4 = {cp.span_length_m / 4}")]
    design = _probe_design(cp)
    if design.dropper_unstretched_m.min() <= 0 or design.dropper_force_N.min() <= 0:
        return [
            (
                "presag_m",
                cp.presag_m,
                "a sag the droppers can hold (every dropper taut with a positive length; "
                f"here min length {design.dropper_length_m.min():.3f} m, min force "
                f"{design.dropper_force_N.min():.1f} N)",
            )
        ]
    return []


def start_position_m(cp: FECatenary, behind_m: float) -> float:
    """The leading head centre starts so that the last contact point is inside the line."""
    return behind_m + END_MARGIN_M


def travel_m(cp: FECatenary, n_spans: int, behind_m: float) -> float:
    """The head centre runs until the leading contact point nears the far anchor."""
    return n_spans * cp.span_length_m - 2.0 * END_MARGIN_M - behind_m


def stagger_m(cp: FECatenary, x_m: float) -> float:
    """Lateral CW position [m]: triangle wave of period 2L, ±stagger at the supports."""
    return cp.stagger_m * (2.0 / math.pi) * math.asin(math.cos(math.pi * x_m / cp.span_length_m))


def _dropper_law(cp: FECatenary, rest_m: float) -> Any:
    """u = MW − CW coordinate; tension k·r(u − rest) (tension-only, smoothed onset)."""
    k = cp.dropper_stiffness_N_per_m

    def law(mm: MathNamespace, t: Any, u: Any, v: Any, offset: Any) -> Any:
        return k * smooth_ramp(mm, u - rest_m, DROPPER_SMOOTHING_M)

    return law


def _matrix_container(b: Builder, A: sp.spmatrix) -> Any:
    A = A.tocoo()
    container = b.exu.MatrixContainer()
    triplets = np.column_stack([A.row, A.col, A.data]).tolist()
    container.SetWithSparseMatrixCSR(A.shape[0], A.shape[1], triplets, useDenseMatrix=False)
    return container


def _add_line(b: Builder, cp: FECatenary, design: StaticDesign) -> list[Any]:
    """Nodes, the GenericODE2 object, droppers, anchors; returns the node numbers."""
    mats = design.matrices
    q0 = design.q_m.reshape(-1, 4)
    nodes = [
        b.mbs.AddNode(
            b.ii.NodeGenericODE2(
                referenceCoordinates=[0.0] * 4,
                initialCoordinates=list(map(float, q)),
                initialCoordinates_t=[0.0] * 4,
                numberOfODE2Coordinates=4,
            )
        )
        for q in q0
    ]
    D = cp.rayleigh_mass_coefficient_per_s * mats.M + cp.rayleigh_stiffness_coefficient_s * mats.K
    b.mbs.AddObject(
        b.ii.ObjectGenericODE2(
            nodeNumbers=nodes,
            massMatrix=_matrix_container(b, mats.M),
            stiffnessMatrix=_matrix_container(b, mats.K),
            dampingMatrix=_matrix_container(b, D),
            forceVector=list(map(float, mats.gravity_N + design.preload_N)),
        )
    )
    for node, rest in zip(design.dropper_nodes, design.dropper_unstretched_m, strict=True):
        cw = b.mbs.AddMarker(b.ii.MarkerNodeCoordinate(nodeNumber=nodes[node], coordinate=CW_W))
        mw = b.mbs.AddMarker(b.ii.MarkerNodeCoordinate(nodeNumber=nodes[node], coordinate=MW_W))
        linear = b.backend == "linear"
        b.coordinate_connector(
            [cw, mw],
            _dropper_law(cp, float(rest - cp.encumbrance_m)),
            stiffness=cp.dropper_stiffness_N_per_m if linear else 0.0,
            damping=0.0,
            offset=float(rest - cp.encumbrance_m) if linear else 0.0,
        )
    for node in (nodes[0], nodes[-1]):
        for coordinate in (CW_W, MW_W):
            marker = b.mbs.AddMarker(
                b.ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate)
            )
            b.mbs.AddObject(
                b.ii.ObjectConnectorCoordinate(markerNumbers=[b.ground_coordinate, marker])
            )
    return nodes


def check_time_step(b: Builder, cp: FECatenary) -> None:
    """InputError when the run's step cannot resolve the element length at its speed."""
    l_min = cp.element_length_m
    if l_min < MIN_STEPS_PER_ELEMENT * b.run.speed_m_per_s * b.run.time_step_s:
        raise InputError(
            "the time step cannot resolve the element length at this speed",
            field="catenary.element_length_m",
            value=cp.element_length_m,
            allowed=f"elements crossed in >= {MIN_STEPS_PER_ELEMENT} steps: element "
            f"{l_min:.3f} m needs time_step_s <= "
            f"{l_min / (MIN_STEPS_PER_ELEMENT * b.run.speed_m_per_s):.2e} s",
        )


def add(b: Builder, cp: FECatenary, contacts: list[ContactPoint]) -> ColumnReader:
    """Add the line under the contact points; return the reader of the columns."""
    check_time_step(b, cp)
    design = static_design(cp, b.run.n_spans)
    m = design.mesh
    nodes = _add_line(b, cp, design)
    markers = {
        (i, c): b.mbs.AddMarker(b.ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=c))
        for i, node in enumerate(nodes)
        for c in (CW_W, CW_T)
    }
    for c in contacts:
        _add_contact(b, cp, design, nodes, markers, c)
    supports = [(int(k), nodes[i]) for i, k in enumerate(m.support) if k >= 0]
    for k, node in supports:
        b.sensor_node(f"support_{k}", node)
    b.drawing["line"] = {"sparse": True, "design": design, "catenary": cp}
    names = [c.name for c in contacts]

    def columns(series: Any) -> dict[str, np.ndarray]:
        out = {"time_s": series(f"{names[0]}_contact_force")[:, 0]}
        out.update({f"contact_force_{n}_N": -series(f"{n}_contact_force")[:, 1] for n in names})
        for k, _ in supports:
            w = series(f"support_{k}")[:, 1 + CW_W]
            out[f"uplift_at_support_{k}_m"] = w - w[0]
        return out

    return columns


def _add_contact(
    b: Builder,
    cp: FECatenary,
    design: StaticDesign,
    nodes: list[Any],
    markers: dict[tuple[int, int], Any],
    c: ContactPoint,
) -> None:
    """The penalty contact of one contact point with the CW under it (see the module doc)."""
    m, exu, mbs = design.mesh, b.exu, b.mbs
    speed = b.run.speed_m_per_s
    e0, N0 = _element_at(m, c.x0_m)
    q0 = design.q_m[4 * e0 + np.array([CW_W, CW_T, 4 + CW_W, 4 + CW_T])]
    penetration = contact_penetration_m(cp, c.static_force_N)
    offset = c.position[2] - float(N0 @ q0) - penetration
    state: dict[str, Any] = {"e": e0, "N": tuple(map(float, N0)), "f": 0.0}
    coords = exu.OutputVariableType.Coordinates

    def on_pantograph(mb: Any, t: float, load: Any) -> float:
        """The contact force from the current iterate, kept for the wire's four loads."""
        e, (n0, n1, n2, n3) = state["e"], state["N"]
        a, b1 = mbs.GetNodeOutput(nodes[e], coords), mbs.GetNodeOutput(nodes[e + 1], coords)
        w = n0 * a[CW_W] + n1 * a[CW_T] + n2 * b1[CW_W] + n3 * b1[CW_T]
        z = mbs.GetMarkerOutput(c.marker, coords)[0]
        state["f"] = contact_force(PYTHON_MATH, float(z - w) - offset, cp)
        return -state["f"]

    # Exudyn evaluates the loads of a residual in the order they were added, all at the
    # same iterate: the pantograph's load (added first) computes the force, the wire's four
    # loads spread it. Checked: the reference run (300 km/h, 10 spans) gives the same σ and
    # maximum to 12 digits as evaluating the force in each load; 1.2 s less CPU time
    panto_load = mbs.AddLoad(
        b.ii.LoadCoordinate(markerNumber=c.marker, loadUserFunction=on_pantograph)
    )
    loads = []
    for k in range(4):
        node, coordinate = e0 + k // 2, k % 2

        def on_wire(mb: Any, t: float, load: Any, k: int = k) -> float:
            return state["N"][k] * state["f"]

        loads.append(
            mbs.AddLoad(
                b.ii.LoadCoordinate(
                    markerNumber=markers[(node, coordinate)], loadUserFunction=on_wire
                )
            )
        )
    b.sensors[f"{c.name}_contact_force"] = mbs.AddSensor(
        b.ii.SensorLoad(loadNumber=panto_load, storeInternal=True, writeToFile=False)
    )
    if c.set_lateral is not None:
        c.set_lateral(stagger_m(cp, c.x0_m))

    x_nodes = m.x_m.tolist()

    def move(t: float) -> None:
        x = c.x0_m + speed * t
        e = state["e"]
        while e < len(x_nodes) - 2 and x >= x_nodes[e + 1]:  # the contact only moves forward
            e += 1
        if e != state["e"]:
            for k, load in enumerate(loads):
                mbs.SetLoadParameter(load, "markerNumber", markers[(e + k // 2, k % 2)])
        le = x_nodes[e + 1] - x_nodes[e]
        state["e"], state["N"] = e, tuple(hermite((x - x_nodes[e]) / le, le).tolist())
        if c.set_lateral is not None:
            c.set_lateral(stagger_m(cp, x))

    b.prestep_actions.append(move)


KIND = CatenaryKind(
    name="fe",
    parameters=FECatenary,
    check=check,
    start_position_m=start_position_m,
    travel_m=travel_m,
    add=add,
    tail_after_window_m=lambda cp: cp.span_length_m,  # the window's last support: its uplift
    # peaks as the head passes it, while the static uplift under the head (about a span
    # either side) reaches it; one span on, it has passed (benchmarks/bench_window_end.py)
)
