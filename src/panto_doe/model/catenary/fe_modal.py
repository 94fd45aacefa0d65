"""Reduced finite-element catenary (``catenary.model: fe_modal``): the FE line in its modes.

The same line, inputs and static design as :mod:`.fe` (the block's fields are those of
``model: fe``), held in the modes of its linear form: wires, steady arms, messenger supports
and every dropper as a linear spring, anchors pinned. The modes (mass-normalised) are computed
once per static design with scipy (dense symmetric eigensolver); every mode up to
:func:`cutoff_hz` (:func:`wake_cutoff_hz` with a trailing pantograph) is kept, with each
dropper's static shape added (Rayleigh–Ritz); the coordinates η are the modal amplitudes of
the motion about the static design, so the design is the equilibrium at η = 0.

The modes stay outside Exudyn (:class:`_ModalStepper`, kernel :mod:`.modal_steps`): each is
advanced exactly over a solver step for a generalised force linear over the step
(:func:`step_coefficients`), once per step from PreStep. What the linear modes lack is a
force at the step's end: the slack part of each dropper's spring (the full line's smoothed
tension-only law) and the Rayleigh stiffness damping the full line does not give its
droppers. Exudyn sees one penalty contact per contact point
(:func:`panto_doe.model.forces.contact_force`) against the modes' free CW height at the step's
end, the penalty stiffness in series with the modes' one-step compliance there plus the
residual flexibility the kept modes miss. Validity and its limits: docs/fe_modal.md.
Columns: those of the full line (``contact_force_{name}_N``, ``uplift_at_support_{k}_m``)
and ``slack_droppers`` (droppers slack at each sample, :func:`.fe.dropper_slack`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.model.catenary import fe
from panto_doe.model.forces import PYTHON_MATH, contact_force, contact_penetration_m
from panto_doe.model.interface import CatenaryKind, ColumnReader, ContactPoint

if TYPE_CHECKING:
    from panto_doe.model.builder import Builder

#: Cut-off of the kept modes over the band the wire carries ahead of the contact
#: (:func:`cutoff_hz`): the smallest of the margins tried (1.25, 1.5, 1.72, 1.93) whose EN 50318
#: statistics at 250 km/h stay within 1 % of a run with a higher cut-off (docs/fe_modal.md:
#: 1.25 and 1.5 move F_m − 3σ by 1.5 and 2.2 %; at 300 km/h 1.25 already holds).
DOPPLER_MARGIN = 1.72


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


def _wave_speed_m_per_s(cp: fe.FECatenary) -> float:
    """c = √(T/ρ) of the slower wire."""
    return min(
        math.sqrt(cp.contact_wire_tension_N / cp.contact_wire_mass_kg_per_m),
        math.sqrt(cp.messenger_wire_tension_N / cp.messenger_wire_mass_kg_per_m),
    )


def cutoff_hz(cp: fe.FECatenary, speed_m_per_s: float, band_hz: float) -> float:
    """Cut-off of the kept modes: the band seen from the wire ahead of the contact, with margin.

    A wave the contact point leaves ahead of it at frequency f (in the pantograph's frame)
    runs at the wave speed c = √(T/ρ) of the slower wire, so the wire carries it at
    f c / (c − v): :data:`DOPPLER_MARGIN` times ``band_hz`` c / (c − v); infinite (every mode)
    for a raw band (0) or a speed at or above c.
    """
    c = _wave_speed_m_per_s(cp)
    if band_hz <= 0 or speed_m_per_s >= c:
        return math.inf
    return DOPPLER_MARGIN * band_hz * c / (c - speed_m_per_s)


def wake_cutoff_hz(cp: fe.FECatenary, speed_m_per_s: float, band_hz: float) -> float:
    """Cut-off of a line with a trailing pantograph: :func:`cutoff_hz` times (c + v)/(c − v).

    The trailing pantograph overtakes the waves running ahead of it, so a wave of frequency
    f on the wire is in its band when f (c − v)/c is: up to ``band_hz`` c/(c − v). Between
    the pantographs such waves are the leading one's backward waves turned round at the
    droppers and supports, which it left at f (c + v)/c in its own frame: up to ``band_hz``
    (c + v)/(c − v). Its contact force at that frequency is set by the waves it leaves ahead
    at c/(c − v) times it: the cut-off of :func:`cutoff_hz` for that band.
    """
    c = _wave_speed_m_per_s(cp)
    if band_hz <= 0 or speed_m_per_s >= c:
        return math.inf
    return cutoff_hz(cp, speed_m_per_s, band_hz * (c + speed_m_per_s) / (c - speed_m_per_s))


def step_band_hz(lowpass_hz: float, trailing_pantographs_m: tuple[float, ...]) -> float:
    """The band whose verified step a run on the reduced line takes (``CatenaryKind``).

    The band read, as the line keeps the modes of its :func:`cutoff_hz`; with a trailing
    pantograph 0 (the unfiltered row): its line keeps the modes of :func:`wake_cutoff_hz`, a
    band (c + v)/(c − v) times the one read at every speed (at 300 km/h 583 Hz, with the
    dropper shapes the whole space), which the filtered row was not verified for.
    """
    return 0.0 if trailing_pantographs_m else lowpass_hz


def band_hz(lowpass_hz: float, output_period_s: float) -> float:
    """The band of the contact force a run must carry, for :func:`cutoff_hz`.

    The statistics' low-pass when the run filters (``lowpass_hz`` > 0). An unfiltered run
    reports its force sampled every ``output_period_s``, and a record sampled so carries
    0 to its Nyquist frequency ``1 / (2 output_period_s)`` (a line test compared sample by
    sample sees no more); 0 (every mode) when the run reports every step
    (``output_period_s`` 0). docs/fe_modal.md says where this holds.
    """
    if lowpass_hz > 0:
        return lowpass_hz
    return 0.5 / output_period_s if output_period_s > 0 else 0.0


@lru_cache(maxsize=2)
def _taut_line(key: fe.FECatenary, n_spans: int) -> tuple[Any, ...]:
    """Static design, free-coordinate K and M of the taut line, the free coordinates'
    positions, and every mode (ω², M-normalised shapes): solved once per static design
    (``key``: :func:`.fe.design_key`), whatever the cut-off, the damping or the contact law
    (scipy's dense symmetric eigensolver)."""
    # deferred: scipy.linalg costs import time a run on another kind need not pay
    import scipy.linalg as sla

    design = fe.static_design(key, n_spans)
    m = design.mesh
    free = fe.free_coordinates(m)
    position = np.full(m.n_coordinates, -1)
    position[free] = np.arange(len(free))
    K = fe.taut_stiffness(key, m, design.matrices.K)[free][:, free]
    M = design.matrices.M[free][:, free]
    w2, shapes = sla.eigh(K.toarray(), M.toarray())
    return design, K, M, position, w2, shapes


def _with_dropper_shapes(
    K: Any, M: Any, shapes: np.ndarray, drop_cw: np.ndarray, drop_mw: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rayleigh–Ritz on the modes plus each dropper's static shape under a unit tension.

    A slack dropper lets the two wires part at its node, a shape the modes of the taut line
    hold only through modes far above the cut-off; its static shape adds it (the modal
    truncation augmentation of a point load). The Ritz modes are M- and K-orthogonal again.
    """
    import scipy.linalg as sla  # deferred: as in _taut_line
    import scipy.sparse.linalg as spla  # deferred: as in _taut_line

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
    import scipy.sparse.linalg as spla  # deferred: as in _taut_line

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


def modal_line(cp: fe.FECatenary, n_spans: int, top_hz: float) -> ModalLine:
    """Static design, modes up to ``top_hz`` and dropper shapes of an ``n_spans`` line.

    Every mode when the kept modes and the droppers' static shapes together are as many as
    the line's free coordinates (:func:`kept_modes`): the Ritz basis then spans them all,
    and its modes are the line's. Solved once per static design (:func:`.fe.design_key`: a
    change of the damping or the contact law re-solves nothing) and number of kept modes.
    The caches hold the last two static designs and four reduced lines: each is two dense
    arrays of coordinates × modes (9 MB each on four spans of the EN 50318 line).
    """
    key = fe.design_key(cp)
    design, *_, w2, _ = _taut_line(key, n_spans)
    return _reduced_line(key, n_spans, kept_modes(w2, top_hz, len(design.dropper_nodes)))


def kept_modes(w2: np.ndarray, top_hz: float, n_droppers: int) -> int:
    """How many of the modes (ω², ascending) :func:`modal_line` keeps: those up to
    ``top_hz``, or all of them when those and the ``n_droppers`` static shapes are as many."""
    n_kept = int(np.count_nonzero(w2 <= (2.0 * math.pi * top_hz) ** 2))
    return len(w2) if n_kept + n_droppers >= len(w2) else n_kept


@lru_cache(maxsize=4)
def _reduced_line(key: fe.FECatenary, n_spans: int, n_kept: int) -> ModalLine:
    """:func:`modal_line` of the static design ``key`` (:func:`.fe.design_key`) with its
    ``n_kept`` lowest modes (every mode when ``n_kept`` is their number)."""
    design, K, M, position, w2, every_mode = _taut_line(key, n_spans)
    m = design.mesh
    nodes = 4 * design.dropper_nodes
    if n_kept == len(w2):  # every mode: the basis is complete, the dropper shapes are in it
        omega, modes = np.sqrt(w2), every_mode
    else:
        omega, modes = _with_dropper_shapes(
            K, M, every_mode[:, :n_kept], position[nodes + fe.CW_W], position[nodes + fe.MW_W]
        )
    shapes = np.zeros((m.n_coordinates, len(omega)))
    shapes[position >= 0] = modes
    every = 4 * np.arange(len(m.x_m))
    residual = residual_flexibility(
        K, position[every + fe.CW_W], position[every + fe.CW_T], omega, modes
    )
    return ModalLine(design, omega, shapes, residual)


def step_coefficients(omega: np.ndarray, damping: np.ndarray, h: float) -> tuple[np.ndarray, ...]:
    """Exact one-step coefficients of η̈ + c η̇ + ω² η = f, f linear over the step.

    With ``u = f`` and ``u̇ = (f₁ − f₀)/h`` appended to the state (η, η̇), the step is the
    matrix exponential of the augmented 4 × 4 system, one per mode. Returns
    ``(P11, P12, P21, P22, A0, A1, B0, B1)`` (:mod:`.modal_steps`), arrays over the modes.
    """
    import scipy.linalg as sla  # deferred: as in _taut_line

    n = len(omega)
    a = np.zeros((n, 4, 4))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -(omega**2)
    a[:, 1, 1] = -damping
    a[:, 1, 2] = 1.0
    a[:, 2, 3] = 1.0
    e = sla.expm(a * h)
    ramp_q, ramp_v = e[:, 0, 3] / h, e[:, 1, 3] / h
    return tuple(
        np.ascontiguousarray(c)
        for c in (
            e[:, 0, 0], e[:, 0, 1], e[:, 1, 0], e[:, 1, 1],
            e[:, 0, 2] - ramp_q, ramp_q, e[:, 1, 2] - ramp_v, ramp_v,
        )
    )  # fmt: skip


#: A dropper's force [N] is handed to the modes when it has changed by more than this since
#: it last was (and the fixed-point passes of a step stop when none has): the force the
#: modes hold is never further than this from the law's (1e-4 N is 1 nm of stretch at
#: 100 kN/m, 1e-6 of the static contact force).
DROPPER_FORCE_TOLERANCE_N = 1e-4


class _ModalStepper:
    """The modes outside Exudyn: their state, the one-step coefficients, the droppers, the
    contact points' free heights and compliances, and the record of every step
    (:mod:`.modal_steps` holds the arrays' layout)."""

    def __init__(self, b: Builder, cp: fe.FECatenary, line: ModalLine, n_contacts: int) -> None:
        from panto_doe.model.catenary import modal_steps  # deferred: numba, its first compile

        self.kernel, self.cp, self.line = modal_steps, cp, line
        self.h = b.run.time_step_s
        n, nd = len(line.omega_rad_per_s), len(line.design.dropper_nodes)
        w2 = line.omega_rad_per_s**2
        c = cp.rayleigh_mass_coefficient_per_s + cp.rayleigh_stiffness_coefficient_s * w2
        self.coef = np.array(step_coefficients(line.omega_rad_per_s, c, self.h))
        k = cp.dropper_stiffness_N_per_m
        # the linear backend (droppers as springs): the modes alone, nothing to add
        self.drops = np.ascontiguousarray(line.dropper_shapes * (b.backend != "linear"))
        self.dropper = np.zeros((3, nd))
        self.dropper[0] = line.design.dropper_force_N / k
        self.law = np.array(
            [
                k,
                cp.rayleigh_stiffness_coefficient_s * k,
                fe.DROPPER_SMOOTHING_M,
                DROPPER_FORCE_TOLERANCE_N,
            ]
        )
        self.modal = np.zeros((3, n))
        self.contacts_array = np.zeros((n_contacts, modal_steps.CONTACT_FIELDS))
        self.shapes = np.zeros((2, n_contacts, n))
        supports = [(int(k), i) for i, k in enumerate(line.design.mesh.support) if k >= 0]
        self.support_numbers = [k for k, _ in supports]
        self.mesh = (
            np.ascontiguousarray(line.design.mesh.x_m, dtype=float),
            np.ascontiguousarray(line.shapes.reshape(-1, 4, n)[:, [fe.CW_W, fe.CW_T], :]),
            np.ascontiguousarray(line.design.q_m.reshape(-1, 4)[:, [fe.CW_W, fe.CW_T]]),
            np.ascontiguousarray(line.residual_flexibility),
            np.ascontiguousarray(line.shapes[[4 * i + fe.CW_W for _, i in supports]]),
        )
        self.record = np.zeros(len(supports) + 1)  # support CW heights, slack count
        self.contacts: list[_Contact] = []
        self.times: list[float] = [0.0]
        self.rows: list[np.ndarray] = [self.record.copy()]
        self.slack_at: dict[int, np.ndarray] = {}  # step index -> the slack droppers then

    def steps_at(self, t: np.ndarray) -> np.ndarray:
        """Index of the recorded step at each time of ``t`` (the last one up to it; the
        sensors sample at whole steps)."""
        times = np.array(self.times)
        return np.maximum(np.searchsorted(times, t + 0.5 * self.h, side="right") - 1, 0)

    def step(self, t: float, complete: bool) -> None:
        """Complete the step ending at ``t − h`` (``complete``) and predict the one to ``t``."""
        k = self.kernel
        cs = self.contacts_array
        for i, c in enumerate(self.contacts):
            cs[i, k.X_NEXT] = c.x_at(t)
            if complete:
                cs[i, k.FORCE_NEW] = c.evaluate()
        k.advance(
            complete, self.modal, self.coef, self.drops, self.dropper, self.law, cs,
            self.shapes, self.mesh, self.record,
        )  # fmt: skip
        if complete:
            stretch = self.dropper[2]
            # one reduction a step: a dropper is slack only when the least stretched one is
            slack = (
                np.flatnonzero(fe.dropper_slack(stretch)) if fe.dropper_slack(stretch.min()) else ()
            )
            self.record[-1] = len(slack)
            self.times.append(t - self.h)
            self.rows.append(self.record.copy())
            if len(slack):
                self.slack_at[len(self.times) - 1] = slack
        k_c = self.cp.contact_stiffness_N_per_m
        for i, c in enumerate(self.contacts):
            c.height_m, c.series = cs[i, k.HEIGHT], 1.0 / (1.0 + k_c * cs[i, k.COMPLIANCE])
            c.update_connector()


@dataclass
class _Contact:
    """One contact point as Exudyn sees it: a penalty contact with a prescribed wire height
    (the modes' free height at the step's end) and the stiffness in series with the modes'
    one-step compliance and the residual flexibility (``series`` = 1 / (1 + k_c g)).

    In Exudyn the contact is a coordinate spring-damper from the ground to the pantograph's
    contact coordinate whose stiffness and offset parameters carry ``series`` · k_c and the
    wire height of the step (:meth:`update_connector`, once a step): its law is inside
    Exudyn's Newton iteration and Jacobian. :meth:`evaluate` is the same law in Python at
    the step's end, for the modes."""

    point: ContactPoint
    speed_m_per_s: float
    cp: fe.FECatenary
    height_of_marker: Any = None  # () -> the pantograph's contact height now [m]
    set_connector: Any = None  # (stiffness [N/m], offset [m]) -> None: the connector's
    linear: bool = False  # the linear backend: the connector is Exudyn's linear spring
    offset_m: float = 0.0
    height_m: float = 0.0
    series: float = 1.0
    force_N: float = 0.0

    def x_at(self, t: float) -> float:
        return self.point.x0_m + self.speed_m_per_s * t

    def evaluate(self) -> float:
        """The contact force at the pantograph's present state (kept in ``force_N``)."""
        penetration = float(self.height_of_marker()) - self.height_m - self.offset_m
        if self.linear:  # the linear branch of the onset ramp, as the connector's spring
            self.force_N = (
                self.series
                * self.cp.contact_stiffness_N_per_m
                * (penetration - self.cp.contact_smoothing_m)
            )
        else:
            self.force_N = self.series * contact_force(PYTHON_MATH, penetration, self.cp)
        return self.force_N

    def connector_parameters(self) -> tuple[float, float]:
        """The connector's (stiffness, offset) for the present height and series factor (the
        linear spring's offset includes the onset ramp's half-width, as the lumped line's)."""
        shift = self.cp.contact_smoothing_m if self.linear else 0.0
        stiffness = self.series * self.cp.contact_stiffness_N_per_m
        return stiffness, self.height_m + self.offset_m + shift

    def update_connector(self) -> None:
        """Hand the connector the step's stiffness and offset (before it exists: nothing)."""
        if self.set_connector is not None:
            self.set_connector(*self.connector_parameters())


def add(b: Builder, cp: fe.FECatenary, contacts: list[ContactPoint]) -> ColumnReader:
    """Add the reduced line under the contact points; return the reader of the columns.

    No element check on the step (the full line's): the modes are interpolated within an
    element by its Hermite functions, so a contact point may cross elements in one step.
    """
    # a trailing pantograph (a contact behind the leading head) meets the leading one's wake
    cutoff = wake_cutoff_hz if any(c.head_offset_m < 0 for c in contacts) else cutoff_hz
    band = band_hz(b.run.lowpass_hz, b.run.output_period_s)
    line = modal_line(cp, b.run.n_spans, cutoff(cp, b.run.speed_m_per_s, band))
    stepper = _ModalStepper(b, cp, line, len(contacts))
    stepper.contacts = [_Contact(c, b.run.speed_m_per_s, cp) for c in contacts]
    stepper.step(0.0, complete=False)  # heights and compliances at t = 0
    for state in stepper.contacts:
        _add_contact(b, cp, state)
    # at t = 0 the wire holds the static contact forces at the contact points
    forces = np.array([c.point.static_force_N for c in stepper.contacts])
    stepper.shapes[0] = stepper.shapes[1]
    stepper.contacts_array[:, stepper.kernel.FORCE_OLD] = forces
    stepper.modal[2] = forces @ stepper.shapes[1]
    stepper.step(b.run.time_step_s, complete=False)

    def on_step(t: float) -> None:
        if t > 1.5 * stepper.h:  # the first step's start is the initial state
            stepper.step(t, complete=True)

    b.prestep_actions.append(on_step)
    b.keep_alive.append(stepper)
    b.drawing["line"] = {"sparse": False, "design": line.design, "catenary": cp}
    return _column_reader(stepper, [c.name for c in contacts])


def _add_contact(b: Builder, cp: fe.FECatenary, state: _Contact) -> None:
    """The penalty contact of one contact point (:class:`_Contact`): its connector and motion."""
    c, mbs = state.point, b.mbs
    follow_contact(b, cp, state)
    state.linear = b.backend == "linear"
    stiffness, offset = state.connector_parameters()
    connector = b.coordinate_connector(
        [b.ground_coordinate, c.marker],
        _contact_law(cp),
        stiffness=stiffness,
        damping=0.0,
        offset=offset,
        scaled=True,
    )

    def set_connector(stiffness: float, offset: float) -> None:
        mbs.SetObjectParameter(connector, "stiffness", stiffness)
        mbs.SetObjectParameter(connector, "offset", offset)

    state.set_connector = set_connector
    b.sensor_object(f"{c.name}_contact_force", connector, "Force")


def follow_contact(b: Builder, cp: fe.FECatenary, state: _Contact) -> None:
    """A contact point's static offset, its reader of the contact height and its stagger
    (whatever Exudyn item carries the contact force)."""
    c = state.point
    state.offset_m = (
        c.position[2] - state.height_m - contact_penetration_m(cp, c.static_force_N / state.series)
    )
    state.force_N = c.static_force_N
    coords, mbs = b.exu.OutputVariableType.Coordinates, b.mbs
    state.height_of_marker = lambda: mbs.GetMarkerOutput(c.marker, coords)[0]
    if c.set_lateral is not None:
        c.set_lateral(fe.stagger_m(cp, c.x0_m))

        def move(t: float) -> None:
            c.set_lateral(fe.stagger_m(cp, state.x_at(t)))

        b.prestep_actions.append(move)


def _contact_law(cp: fe.FECatenary) -> Any:
    """The connector's law: u the contact coordinate, penetration u − offset, the penalty
    law (:func:`panto_doe.model.forces.contact_force`) at the stiffness ``k`` (k_c in series
    with the wire's compliance, :class:`_Contact`)."""
    k_c = cp.contact_stiffness_N_per_m

    def law(m: Any, t: Any, u: Any, v: Any, k: Any, offset: Any) -> Any:
        return k / k_c * contact_force(m, u - offset, cp)

    return law


def _column_reader(stepper: _ModalStepper, names: list[str]) -> ColumnReader:
    """Contact forces (Exudyn's sensors), CW uplift at the supports and slack droppers (the
    modes' record of every step, at the sensors' times)."""

    def columns(series: Any) -> dict[str, np.ndarray]:
        t = series(f"{names[0]}_contact_force")[:, 0]
        out = {"time_s": t}
        out.update({f"contact_force_{n}_N": series(f"{n}_contact_force")[:, 1] for n in names})
        rows = np.array(stepper.rows)[stepper.steps_at(t)]
        for j, k in enumerate(stepper.support_numbers):
            out[f"uplift_at_support_{k}_m"] = rows[:, j]
        out["slack_droppers"] = rows[:, -1]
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
    step_band_hz=step_band_hz,
)
