"""Reduced finite-element catenary (``catenary.model: fe_modal``): the FE line in its modes.

The same line, inputs and static design as :mod:`.fe` (the block's fields are those of
``model: fe``), held in the modes of its linear form: wires, steady arms, messenger supports
and every dropper as a linear spring, anchors pinned. The modes (mass-normalised, M φ = 1)
are computed once per line with scipy (dense symmetric eigensolver) and every mode up to
:data:`MODE_CUTOFF_HZ` is kept; the coordinates η are the modal amplitudes of the motion
about the static design, so the design is the equilibrium at η = 0.

Exudyn: one ``NodeGenericODE2`` with the modal coordinates and one ``ObjectGenericODE2`` with
the diagonal M = I, K = diag(ω²), D = diag(α + β ω²). What the linear form lacks is added by
one vectorised force function of η (:class:`_LineForces`), each Newton iterate:

- dropper slackening: each dropper's stretch s = s₀ + (φ_MW − φ_CW)·η at its node; a slack
  dropper's linear spring force is taken back, k (r(s) − s) with the smoothed ramp r of the
  full line, projected through the dropper's two mode-shape rows;
- the Rayleigh damping of the full line, whose stiffness part excludes the droppers (its
  droppers are undamped connectors): β k (φ_MW − φ_CW)ᵀ ṡ is given back to every dropper;
- the moving contact: the CW height under each contact point is the static design's plus
  φ(x)·η, φ(x) the mode shapes interpolated by the element's Hermite functions (updated
  each step); the penalty force (:func:`panto_doe.model.forces.contact_force`) acts on the
  pantograph's marker and, through φ(x), on the modes.

The Jacobian handed to Exudyn is that of the linear form (the force function's own terms are
left out of the iteration matrix, as the full line's contact loads are; Newton converges on
them because the mass term dominates it). Validity and its limits: docs/fe_modal.md.
Columns: those of the full line (``contact_force_{name}_N``, ``uplift_at_support_{k}_m``)
and ``slack_droppers`` (droppers slack at each sample).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.model.catenary import fe
from panto_doe.model.catenary.interface import CatenaryKind, ColumnReader, ContactPoint
from panto_doe.model.forces import (
    NUMPY_MATH,
    PYTHON_MATH,
    contact_force,
    contact_penetration_m,
    smooth_ramp,
)

if TYPE_CHECKING:
    from panto_doe.model.builder import Builder

#: Cut-off of the kept modes over the band the wire carries ahead of the contact
#: (:func:`cutoff_hz`; docs/fe_modal.md: the EN 50318 statistics against the full line as
#: the margin rises).
DOPPLER_MARGIN = 1.25


@dataclass(frozen=True)
class FEModalCatenary(fe.FECatenary):
    """Parameter block of the reduced line: the fields of ``model: fe`` (``fe.FECatenary``)."""


@dataclass(frozen=True)
class ModalLine:
    """The static design and the kept modes of the linear line.

    Attributes
    ----------
    design : fe.StaticDesign
        The full line's static design (mesh, matrices, coordinates, dropper forces).
    omega_rad_per_s : numpy.ndarray
        Natural circular frequencies of the kept modes, ascending.
    shapes : numpy.ndarray
        Mass-normalised mode shapes, one column per mode, over every coordinate of the mesh
        (zero at the pinned anchors).
    """

    design: fe.StaticDesign
    omega_rad_per_s: np.ndarray
    shapes: np.ndarray
    residual_flexibility: np.ndarray  # (elements, 4, 4) [m/N], see residual_flexibility()

    @property
    def dropper_shapes(self) -> np.ndarray:
        """(droppers × modes): the dropper stretch (MW − CW height) per unit modal amplitude."""
        nodes = 4 * self.design.dropper_nodes
        return self.shapes[nodes + fe.MW_W] - self.shapes[nodes + fe.CW_W]


def cutoff_hz(cp: fe.FECatenary, speed_m_per_s: float, band_hz: float) -> float:
    """Cut-off of the kept modes: the band seen from the wire ahead of the contact, with margin.

    A wave the contact point leaves ahead of it at frequency f (in the pantograph's frame)
    runs at the wave speed c = √(T/ρ) of the slower wire, so the wire carries it at
    f c / (c − v): :data:`DOPPLER_MARGIN` times ``band_hz`` c / (c − v); infinite (every mode)
    for a raw band (0) or a speed at or above c.
    """
    c = min(
        math.sqrt(cp.contact_wire_tension_N / cp.contact_wire_mass_kg_per_m),
        math.sqrt(cp.messenger_wire_tension_N / cp.messenger_wire_mass_kg_per_m),
    )
    if band_hz <= 0 or speed_m_per_s >= c:
        return math.inf
    return DOPPLER_MARGIN * band_hz * c / (c - speed_m_per_s)


def _eigenmodes(K: Any, M: Any, top_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Modes of K φ = ω² M φ up to ``top_hz``: ω and the M-normalised shapes."""
    # deferred: scipy.linalg costs import time a run on another kind need not pay
    import scipy.linalg as sla

    w2, shapes = sla.eigh(K.toarray(), M.toarray())
    keep = w2 <= (2.0 * math.pi * top_hz) ** 2
    return np.sqrt(w2[keep]), shapes[:, keep]


def _with_dropper_shapes(
    K: Any, M: Any, shapes: np.ndarray, drop_cw: np.ndarray, drop_mw: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rayleigh–Ritz on the modes plus each dropper's static shape under a unit tension.

    A slack dropper lets the two wires part at its node, a shape the modes of the taut line
    hold only through modes far above the cut-off; its static shape adds it (the modal
    truncation augmentation of a point load). The Ritz modes are M- and K-orthogonal again.
    """
    import scipy.linalg as sla  # deferred: as in _eigenmodes
    import scipy.sparse.linalg as spla  # deferred: as in _eigenmodes

    loads = np.zeros((K.shape[0], len(drop_cw)))
    loads[drop_cw, np.arange(len(drop_cw))] = 1.0
    loads[drop_mw, np.arange(len(drop_mw))] = -1.0
    attached = spla.splu(K.tocsc()).solve(loads)
    basis, _ = np.linalg.qr(np.column_stack([shapes, attached]))
    w2, x = sla.eigh(basis.T @ (K @ basis), basis.T @ (M @ basis))
    return np.sqrt(w2), basis @ x


def residual_flexibility(
    K: Any, cw_w: np.ndarray, cw_t: np.ndarray, omega: np.ndarray, shapes: np.ndarray
) -> np.ndarray:
    """Static CW flexibility the kept modes miss, per element (CW w, θ at both nodes).

    ``K⁻¹ − Σ φ φᵀ/ω²`` on the element's four CW coordinates (``cw_w``, ``cw_t``: their
    indices in K, −1 where an anchor holds them): a force at a point of the element deflects
    the wire by ``Nᵀ R N`` more than the modes do. Quasi-static: the dropped modes lie above
    the cut-off, which keeps what the contact excites :data:`DOPPLER_MARGIN` below it.
    """
    import scipy.sparse.linalg as spla  # deferred: as in _eigenmodes

    cw = np.column_stack([cw_w, cw_t]).ravel()  # w0, θ0, w1, θ1, ... along the line
    held = cw < 0
    unit = np.zeros((K.shape[0], int((~held).sum())))
    unit[cw[~held], np.arange(unit.shape[1])] = 1.0
    flexibility = np.zeros((len(cw), len(cw)))
    flexibility[np.ix_(~held, ~held)] = spla.splu(K.tocsc()).solve(unit)[cw[~held]]
    modal = np.where(held[:, None], 0.0, shapes[np.maximum(cw, 0)])
    residual = flexibility - (modal / omega**2) @ modal.T
    first = 2 * np.arange(len(cw_w) - 1)
    index = first[:, None] + np.arange(4)
    return residual[index[:, :, None], index[:, None, :]]


@lru_cache(maxsize=4)
def modal_line(cp: fe.FECatenary, n_spans: int, top_hz: float) -> ModalLine:
    """Static design, modes up to ``top_hz`` and dropper shapes of an ``n_spans`` line."""
    design = fe.static_design(cp, n_spans)
    m = design.mesh
    free = fe.free_coordinates(m)
    position = np.full(m.n_coordinates, -1)
    position[free] = np.arange(len(free))
    K = fe.taut_stiffness(cp, m, design.matrices.K)[free][:, free]
    M = design.matrices.M[free][:, free]
    omega, modes = _eigenmodes(K, M, top_hz)
    nodes = 4 * design.dropper_nodes
    omega, modes = _with_dropper_shapes(
        K, M, modes, position[nodes + fe.CW_W], position[nodes + fe.MW_W]
    )
    shapes = np.zeros((m.n_coordinates, len(omega)))
    shapes[free] = modes
    every = 4 * np.arange(len(m.x_m))
    residual = residual_flexibility(
        K, position[every + fe.CW_W], position[every + fe.CW_T], omega, modes
    )
    return ModalLine(design, omega, shapes, residual)


@dataclass
class _ContactState:
    """One contact point's element, shapes and force (updated each step and iterate)."""

    point: ContactPoint
    offset_m: float
    element: int
    shape: np.ndarray  # φ(x) of the modes at the contact point
    static_height_m: float  # the design's CW height at the contact point
    compliance: float = 1.0  # 1 / (1 + k_c g): the contact in series with g, the residual
    force_N: float = 0.0


class _LineForces:
    """The force function of the modal object (see the module doc) and the contacts' state."""

    def __init__(self, b: Builder, cp: fe.FECatenary, line: ModalLine) -> None:
        self.mbs, self.cp, self.line = b.mbs, cp, line
        self.dropper_shapes = line.dropper_shapes
        self.stretch0_m = line.design.dropper_force_N / cp.dropper_stiffness_N_per_m
        self.slackening = b.backend != "linear"
        self.damping = cp.rayleigh_stiffness_coefficient_s * cp.dropper_stiffness_N_per_m
        self.contacts: list[_ContactState] = []
        self.coords = b.exu.OutputVariableType.Coordinates
        cw = line.shapes.reshape(-1, 4, line.shapes.shape[1])
        self.cw_shapes = cw[:, [fe.CW_W, fe.CW_T], :]  # (nodes, 2, modes)
        self.cw_static = line.design.q_m.reshape(-1, 4)[:, [fe.CW_W, fe.CW_T]]
        # as sparse triplets (row, column, value), the format of the object's matrices: one
        # zero entry (Exudyn refuses a dense Jacobian beside sparse matrices in some calls)
        self.zero_jacobian = np.zeros((1, 3))

    def place(self, state: _ContactState, x_m: float) -> None:
        """Move a contact point to ``x_m``: its element's mode shapes and static height."""
        x = self.line.design.mesh.x_m
        e = state.element
        while e < len(x) - 2 and x_m >= x[e + 1]:  # the contact only moves forward
            e += 1
        le = x[e + 1] - x[e]
        N = fe.hermite((x_m - x[e]) / le, le)
        state.element = e
        state.shape = N @ self.cw_shapes[e : e + 2].reshape(4, -1)
        state.static_height_m = float(N @ self.cw_static[e : e + 2].ravel())
        g = float(N @ self.line.residual_flexibility[e] @ N)
        state.compliance = 1.0 / (1.0 + self.cp.contact_stiffness_N_per_m * g)

    def dropper_force(self, eta: np.ndarray, eta_t: np.ndarray) -> np.ndarray:
        """Generalised force of the dropper terms the linear form lacks."""
        k = self.cp.dropper_stiffness_N_per_m
        force = self.damping * (self.dropper_shapes @ eta_t)
        if self.slackening:
            s = self.stretch0_m + self.dropper_shapes @ eta
            force -= k * (smooth_ramp(NUMPY_MATH, s, fe.DROPPER_SMOOTHING_M) - s)
        return self.dropper_shapes.T @ force

    def jacobian(self, mbs: Any, t: float, item: Any, *args: Any) -> np.ndarray:
        """Zero: the force function's terms stay out of the iteration matrix (module doc)."""
        return self.zero_jacobian

    def __call__(self, mbs: Any, t: float, item: Any, q: Any, q_t: Any) -> list[float]:
        eta = np.array(q)
        out = self.dropper_force(eta, np.array(q_t))
        for c in self.contacts:
            w = c.static_height_m + float(c.shape @ eta)
            z = self.mbs.GetMarkerOutput(c.point.marker, self.coords)[0]
            penetration = float(z - w) - c.offset_m
            c.force_N = c.compliance * contact_force(PYTHON_MATH, penetration, self.cp)
            out += c.force_N * c.shape
        return out.tolist()


def _diagonal(b: Builder, values: np.ndarray) -> Any:
    container = b.exu.MatrixContainer()
    triplets = [[i, i, float(v)] for i, v in enumerate(values)]
    container.SetWithSparseMatrixCSR(len(values), len(values), triplets, useDenseMatrix=False)
    return container


def add(b: Builder, cp: fe.FECatenary, contacts: list[ContactPoint]) -> ColumnReader:
    """Add the reduced line under the contact points; return the reader of the columns."""
    fe.check_time_step(b, cp)
    line = modal_line(cp, b.run.n_spans, cutoff_hz(cp, b.run.speed_m_per_s, b.run.lowpass_hz))
    n = len(line.omega_rad_per_s)
    forces = _LineForces(b, cp, line)
    node = b.mbs.AddNode(
        b.ii.NodeGenericODE2(
            referenceCoordinates=[0.0] * n,
            initialCoordinates=[0.0] * n,
            initialCoordinates_t=[0.0] * n,
            numberOfODE2Coordinates=n,
        )
    )
    w2 = line.omega_rad_per_s**2
    alpha, beta = cp.rayleigh_mass_coefficient_per_s, cp.rayleigh_stiffness_coefficient_s
    b.mbs.AddObject(
        b.ii.ObjectGenericODE2(
            nodeNumbers=[node],
            massMatrix=_diagonal(b, np.ones(n)),
            stiffnessMatrix=_diagonal(b, w2),
            dampingMatrix=_diagonal(b, alpha + beta * w2),
            forceUserFunction=forces,
            jacobianUserFunction=forces.jacobian,
        )
    )
    b.keep_alive.append(forces)
    for c in contacts:
        _add_contact(b, cp, forces, c)
    b.sensor_node("modes", node)
    b.drawing["line"] = {"sparse": True, "design": line.design, "catenary": cp}
    return _column_reader(forces, [c.name for c in contacts])


def _add_contact(b: Builder, cp: fe.FECatenary, forces: _LineForces, c: ContactPoint) -> None:
    """The penalty contact of one contact point: its state, its load, its motion."""
    state = _ContactState(c, 0.0, 0, np.zeros(0), 0.0)
    forces.place(state, c.x0_m)
    state.offset_m = (
        c.position[2]
        - state.static_height_m
        - contact_penetration_m(cp, c.static_force_N / state.compliance)
    )
    forces.contacts.append(state)

    def on_pantograph(mbs: Any, t: float, load: Any) -> float:
        """The force the modal object's function computed at this iterate (evaluated first)."""
        return -state.force_N

    load = b.mbs.AddLoad(b.ii.LoadCoordinate(markerNumber=c.marker, loadUserFunction=on_pantograph))
    b.sensors[f"{c.name}_contact_force"] = b.mbs.AddSensor(
        b.ii.SensorLoad(loadNumber=load, storeInternal=True, writeToFile=False)
    )
    speed = b.run.speed_m_per_s
    if c.set_lateral is not None:
        c.set_lateral(fe.stagger_m(cp, c.x0_m))

    def move(t: float) -> None:
        x = c.x0_m + speed * t
        forces.place(state, x)
        if c.set_lateral is not None:
            c.set_lateral(fe.stagger_m(cp, x))

    b.prestep_actions.append(move)


def _column_reader(forces: _LineForces, names: list[str]) -> ColumnReader:
    """Contact forces, CW uplift at the supports and slack droppers from the modal record."""
    line = forces.line
    m = line.design.mesh
    supports = [(int(k), i) for i, k in enumerate(m.support) if k >= 0]

    def columns(series: Any) -> dict[str, np.ndarray]:
        out = {"time_s": series(f"{names[0]}_contact_force")[:, 0]}
        out.update({f"contact_force_{n}_N": -series(f"{n}_contact_force")[:, 1] for n in names})
        eta = series("modes")[:, 1:]
        for k, i in supports:
            w = eta @ line.shapes[4 * i + fe.CW_W]
            out[f"uplift_at_support_{k}_m"] = w - w[0]
        stretch = forces.stretch0_m + eta @ forces.dropper_shapes.T
        out["slack_droppers"] = np.sum(stretch <= 0.0, axis=1).astype(float)
        return out

    return columns


KIND = CatenaryKind(
    name="fe_modal",
    parameters=FEModalCatenary,
    check=fe.check,
    start_position_m=fe.start_position_m,
    travel_m=fe.travel_m,
    add=add,
    tail_after_window_m=fe.KIND.tail_after_window_m,
)
