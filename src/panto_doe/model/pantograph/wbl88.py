"""Exudyn model of the WBL88/X2-like pantograph on the lumped catenary.

Full configuration (3D rigid bodies, x running direction, y lateral, z up):
lower arm (revolute to the base at A), upper arm (revolute at the elbow B), coupling rod from
the base point A2 to the upper-arm extension D (spherical + universal joint: closes the
four-bar without redundant constraints), head frame (revolute at the head pivot E), head-
levelling link from the lower arm (G) to the head (H) (spherical + universal), front and rear
collector strips, each guided on the head in heave and roll (generic joint) and held at its
left and right end by a head suspension (:func:`panto_doe.model.forces.suspension_force`
through a ``MarkerBodiesRelativeTranslationCoordinate`` + ``CoordinateSpringDamper`` user
function). Geometry: :mod:`.wbl88_geometry`; parameter groups: :mod:`.wbl88_groups`,
:class:`panto_doe.model.suspension.HeadSuspension`.

Forces on the frame (the paper's Table 1): the frame damper C_F (and optional frame friction) acts
between the base and the lower arm at ``frame.damper_lever_arm_m`` from the base hinge, on the
stroke along that point's path (as the damper of a single-arm frame sits near the base hinge;
its effect at the head is C_F (r / (dz_E/dθ1))², see data/model_assumptions.md); the static
uplift and the aerodynamic uplift 0.00105 v² act as a vertical force at the head pivot E.
Justification:
the paper states both as forces at the head/contact level (they add up to the mean contact
force, Fig. 8); a raising device with a flat static characteristic is what a pantograph is
designed for, so an ideal constant force at E models it without inventing a torque curve.
Gravity acts on the head and the strips (it sets the static compression of the suspensions)
and is compensated by the same raising force; the arms' weight and its balancing by the
raising device cancel at every height and are left out. The long-time mean of the total
contact force is therefore 50 + 0.00105 v² N (tests/model/test_mean_force.py).

Catenary (:mod:`panto_doe.model.catenary`): one 1-DOF mass per strip, wire height change w,
on the spring-damper K_c(x(t)), Y(x(t)), C_c; x_front(t) = v t + s/2, x_rear = x_front − s
(rear trails by the strip spacing s). The contact point on each strip moves laterally with
the zig-zag y(x(t)) (marker position updated each step in PreStep), so the contact load
splits between left and right suspension. Unilateral penalty contact
(:func:`panto_doe.model.forces.contact_force`) can be lost.

Reduced configuration (verification): the head is locked to ground, strips move in pure heave
(no roll), same suspensions, contact and catenary; its equations and an independent scipy
solution are in tests/model/test_verification.py.

``force_backend``: ``symbolic`` (Exudyn symbolic user functions), ``python`` (Python user
functions, same code) or ``linear`` (built-in linear connectors only: K/C suspension with
preload, linear frame damper, bilateral contact spring, catenary stiffness and rest height
updated once per step in PreStep; the benchmark's floor variant).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from panto_doe.model.builder import GRAVITY_M_PER_S2, Builder
from panto_doe.model.forces import NUMPY_MATH, MathNamespace, frame_force, suspension_force
from panto_doe.model.interface import ColumnReader, ContactPoint, PantographKind
from panto_doe.model.pantograph.wbl88_geometry import FrameGeometry, frame_geometry
from panto_doe.model.pantograph.wbl88_groups import Frame, Head
from panto_doe.model.roots import find_root
from panto_doe.model.suspension import HeadSuspension

STRIPS = ("front", "rear")
SIDES = ("left", "right")
REDUCED_PIVOT_HEIGHT_M = 2.0  # locked head of the reduced configuration (height is arbitrary)


def strip_acceleration_column(strip: str) -> str:
    """Time-series column of a strip's vertical acceleration [m/s², z up]: its centre of
    mass's, the solver's own acceleration (not a difference quotient of the height), so
    Σ suspension forces − weight − contact force = strip mass × it at every sample."""
    return f"strip_acceleration_{strip}_m_per_s2"


@dataclass(frozen=True)
class Wbl88:
    """The WBL88's parameter groups, as the kind is handed them."""

    head_suspension: HeadSuspension
    frame: Frame
    head: Head


@dataclass(frozen=True)
class StaticState:
    """Static equilibrium of the pantograph used as initial state (per strip, stagger ignored)."""

    contact_force_per_strip_N: float
    suspension_compression_m: float
    uplift_force_N: float


def static_state(groups: Wbl88, speed_kmh: float) -> StaticState:
    """Static contact force per strip, suspension compression and contact penetration."""
    frame, head, suspension = groups.frame, groups.head, groups.head_suspension
    total = frame.static_uplift_N + frame.aero_uplift_coefficient_N_per_kmh2 * speed_kmh**2
    per_strip = 0.5 * total
    strip_weight = head.strip_mass_kg * GRAVITY_M_PER_S2

    def residual(z: float) -> float:
        force = suspension_force(NUMPY_MATH, z, 0.0, suspension)
        return float(2.0 * force - per_strip - strip_weight)

    compression = find_root(residual, -0.01, 0.5, xtol=1e-13)
    uplift = total + GRAVITY_M_PER_S2 * (head.mass_kg + 2.0 * head.strip_mass_kg)
    return StaticState(per_strip, compression, uplift)


def _frame_along(direction: np.ndarray) -> np.ndarray:
    """Rotation matrix whose local x is ``direction`` (in the x–z plane), local y = global y."""
    u = direction / np.linalg.norm(direction)
    ez = np.array([-u[2], 0.0, u[0]])
    return np.column_stack([u, [0.0, 1.0, 0.0], ez])


def _xz(point: np.ndarray) -> np.ndarray:
    return np.array([point[0], 0.0, point[1]])


def _box_inertia(mass: float, length: float, width: float, thickness: float) -> np.ndarray:
    return (
        mass
        / 12.0
        * np.diag([width**2 + thickness**2, length**2 + thickness**2, length**2 + width**2])
    )


def _suspension_law(suspension: HeadSuspension) -> Callable[..., Any]:
    """CoordinateSpringDamper law: u = strip rise above its top-stop position, f = −F_susp."""

    def law(m: MathNamespace, t: Any, u: Any, v: Any, offset: Any) -> Any:
        return -suspension_force(m, offset - u, -v, suspension)

    return law


def _frame_law(frame: Frame) -> Callable[..., Any]:
    def law(m: MathNamespace, t: Any, u: Any, v: Any, offset: Any) -> Any:
        return frame_force(m, v, frame)

    return law


def _add_frame(
    b: Builder, groups: Wbl88, g: FrameGeometry, prefix: str, dx_m: float
) -> tuple[Any, np.ndarray]:
    """Frame bodies and joints, shifted ``dx_m`` along the line, names prefixed ``prefix``;
    returns the head body and the head-pivot position E (3D)."""
    frame, head = groups.frame, groups.head
    shift = np.array([dx_m, 0.0, 0.0])
    A, B, E, D, A2, G, H = (_xz(pt) + shift for pt in (g.A, g.B, g.E, g.D, g.A2, g.G, g.H))
    width, tube = frame.arm_lateral_width_m, 0.05
    ground = b.ground

    def arm(name: str, p0: np.ndarray, p1: np.ndarray, mass: float, w: float) -> Any:
        length = float(np.linalg.norm(p1 - p0))
        return b.rigid_body(
            prefix + name,
            0.5 * (p0 + p1),
            _frame_along(p1 - p0),
            mass,
            _box_inertia(mass, length, w, tube),
            gravity=False,
            extent=(p0, p1),
        )

    lower = arm("lower_arm", A, B, frame.lower_arm_mass_kg, width)
    upper = arm("upper_arm", B, E, frame.upper_arm_mass_kg, width)
    b.drawing["bodies"][prefix + "upper_arm"]["extent"] = (D, E)  # drawn with its lever beyond B
    rod = arm("coupling_rod", A2, D, frame.coupling_rod_mass_kg, tube)
    link = arm("levelling_link", G, H, frame.levelling_link_mass_kg, tube)
    half_spacing = np.array([0.5 * head.strip_spacing_m, 0.0, 0.0])
    head_body = b.rigid_body(
        prefix + "head",
        E,
        np.eye(3),
        head.mass_kg,
        np.diag([head.roll_inertia_kgm2, head.pitch_inertia_kgm2, head.yaw_inertia_kgm2]),
        gravity=True,
        extent=(E - half_spacing, E + half_spacing),
    )
    y_axis = [0.0, 1.0, 0.0]
    b.joint("revolute", [ground, lower], A, axis=y_axis)
    b.joint("revolute", [lower, upper], B, axis=y_axis)
    b.joint("revolute", [upper, head_body], E, axis=y_axis)
    # coupling rod and levelling link: spherical at one end, universal (twist about the rod
    # axis locked) at the other: 3 + 4 constraints remove exactly one DOF each
    b.joint("spherical", [ground, rod], A2)
    b.joint(
        "generic",
        [rod, upper],
        D,
        rotationMatrixAxes=_frame_along(D - A2),
        constrainedAxes=[1, 1, 1, 1, 0, 0],
    )
    b.joint("spherical", [lower, link], G)
    b.joint(
        "generic",
        [link, head_body],
        H,
        rotationMatrixAxes=_frame_along(H - G),
        constrainedAxes=[1, 1, 1, 1, 0, 0],
    )
    # frame damper (and hinge friction): acts between the base and the lower arm at
    # damper_lever_arm_m from the base hinge, along the tangent of that point's path
    r = frame.damper_lever_arm_m
    u1 = (B - A) / np.linalg.norm(B - A)
    tangent = np.array([-u1[2], 0.0, u1[0]])
    lower_local = np.array([r - 0.5 * frame.lower_arm_length_m, 0.0, 0.0])
    stroke = b.relative_coordinate(ground, lower, A + r * u1, lower_local, tangent)
    frame_damper = b.coordinate_connector(
        [b.ground_coordinate, stroke],
        _frame_law(frame),
        stiffness=0.0,
        damping=frame.frame_damping_Ns_per_m if b.backend == "linear" else 0.0,
        offset=0.0,
    )
    b.drawing["joints"].append({"kind": "damper", "position": A + r * u1})
    b.sensor_object(prefix + "frame_damper_force_N", frame_damper, "Force")
    return head_body, E


def _add_strip(
    b: Builder,
    groups: Wbl88,
    name: str,
    carrier: Any,
    carrier_origin: np.ndarray,
    pivot: np.ndarray,
    x_offset_m: float,
    static: StaticState,
) -> ContactPoint:
    """Strip body, guidance, two suspensions and the strip's contact point.

    ``carrier`` is the head (full) or the ground (reduced), ``carrier_origin`` its reference
    position, ``pivot`` the head-pivot point E the strips are placed from.
    """
    head, suspension = groups.head, groups.head_suspension
    reduced = b.run.configuration == "reduced"
    top = pivot + np.array([x_offset_m, 0.0, head.strip_height_above_pivot_m])
    position = top - np.array([0.0, 0.0, static.suspension_compression_m])
    half_length = np.array([0.0, 0.5 * head.strip_length_m, 0.0])
    strip = b.rigid_body(
        f"{name}_strip",
        position,
        np.eye(3),
        head.strip_mass_kg,
        _box_inertia(head.strip_mass_kg, 0.04, head.strip_length_m, 0.04),
        gravity=True,
        extent=(position - half_length, position + half_length),
    )
    b.joint(
        "generic",
        [carrier, strip],
        position,
        constrainedAxes=[1, 1, 0, 1, 1, 1] if reduced else [1, 1, 0, 0, 1, 1],
    )
    # suspensions: u = rise of the strip end above its top-stop point on the head (offset 0)
    law = _suspension_law(suspension)
    for side, y in zip(
        SIDES, (head.suspension_lateral_offset_m, -head.suspension_lateral_offset_m), strict=True
    ):
        local_head = top - carrier_origin + np.array([0.0, y, 0.0])
        marker = b.relative_coordinate(
            carrier, strip, local_head, np.array([0.0, y, 0.0]), np.array([0, 0, 1.0])
        )
        linear = b.backend == "linear"
        k = suspension.stiffness_N_per_m
        connector = b.coordinate_connector(
            [b.ground_coordinate, marker],
            law,
            stiffness=k if linear else 0.0,
            damping=suspension.viscous_damping_Ns_per_m if linear else 0.0,
            offset=suspension.preload_N / k if linear and k else 0.0,
        )
        b.sensor_object(f"{name}_{side}_suspension_u", connector, "Displacement")
        b.sensor_object(f"{name}_{side}_suspension_f", connector, "Force")
        b.drawing["suspensions"].append(
            {"top": carrier_origin + local_head, "bottom": position + np.array([0.0, y, 0.0])}
        )
    b.sensor_body(f"{name}_strip_position", strip)
    b.sensor_body(f"{name}_strip_acceleration", strip, "Acceleration")
    # contact point on the strip surface: u = its absolute height (ground origin → strip point)
    contact_marker = b.relative_coordinate(
        b.ground, strip, np.zeros(3), np.zeros(3), np.array([0, 0, 1.0])
    )
    mbs = b.mbs

    def set_lateral(y: float) -> None:
        mbs.SetMarkerParameter(contact_marker, "localPosition1", [0.0, float(y), 0.0])

    return ContactPoint(
        name=name,
        x0_m=x_offset_m,
        marker=contact_marker,
        position=(float(position[0]), 0.0, float(position[2])),
        static_force_N=static.contact_force_per_strip_N,
        set_lateral=set_lateral,
    )


def add(
    b: Builder, groups: dict[str, Any], x_offsets_m: tuple[float, ...]
) -> tuple[list[ContactPoint], ColumnReader]:
    """Build one WBL88 pantograph per head-centre offset along the line; its contact points.

    ``groups``: the kind's groups by name (:data:`KIND`). ``full``: the 3D frame, head,
    strips (front strip half the strip spacing ahead of the head centre); ``reduced``: the
    strips on a head locked to ground. One pantograph keeps the plain names (``front``,
    ``rear``); several are prefixed ``p1_``, ``p2_``, ….
    """
    wbl88 = Wbl88(**groups)
    static = static_state(wbl88, b.run.speed_kmh)
    prefixes = [""] if len(x_offsets_m) == 1 else [f"p{i + 1}_" for i in range(len(x_offsets_m))]
    contacts: list[ContactPoint] = []
    for prefix, dx in zip(prefixes, x_offsets_m, strict=True):
        contacts += _add_one(b, wbl88, static, prefix, float(dx))
    return contacts, _column_reader(prefixes)


def _add_one(
    b: Builder, groups: Wbl88, static: StaticState, prefix: str, dx_m: float
) -> list[ContactPoint]:
    if b.run.configuration == "full":
        geometry = frame_geometry(groups.frame)
        head_body, E = _add_frame(b, groups, geometry, prefix, dx_m)
        b.mbs.CreateForce(itemNumber=head_body, loadVector=[0.0, 0.0, static.uplift_force_N])
        b.sensor_body(prefix + "head_position", head_body)
        b.drawing.setdefault("geometry", geometry)
    else:
        head_body, E = b.ground, np.array([dx_m, 0.0, REDUCED_PIVOT_HEIGHT_M])
    origin = E if b.run.configuration == "full" else np.zeros(3)
    half = 0.5 * groups.head.strip_spacing_m
    contacts = [
        _add_strip(b, groups, prefix + strip, head_body, origin, E, sign * half, static)
        for strip, sign in zip(STRIPS, (1.0, -1.0), strict=True)
    ]
    return [dataclasses.replace(c, x0_m=c.x0_m + dx_m, head_offset_m=dx_m) for c in contacts]


def _column_reader(prefixes: list[str]) -> ColumnReader:
    """Time-series columns of the WBL88 pantographs (suspensions, strips, head, frame)."""

    def columns(series: Any) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        for prefix in prefixes:
            strips = [prefix + strip for strip in STRIPS]
            for strip in strips:
                for side in SIDES:
                    key = f"{strip}_{side}"
                    out[f"travel_{key}_m"] = -series(f"{key}_suspension_u")[:, 1]
                    out[f"suspension_force_{key}_N"] = -series(f"{key}_suspension_f")[:, 1]
            for strip in strips:
                out[f"strip_height_{strip}_m"] = series(f"{strip}_strip_position")[:, 3]
                acceleration = series(f"{strip}_strip_acceleration")[:, 3]
                out[strip_acceleration_column(strip)] = acceleration
            if series.has(prefix + "head_position"):
                out[f"{prefix}head_height_m"] = series(prefix + "head_position")[:, 3]
                damper = series(prefix + "frame_damper_force_N")[:, 1]
                out[f"{prefix}frame_damper_force_N"] = damper
        return out

    return columns


KIND = PantographKind(
    name="wbl88",
    groups={"head_suspension": HeadSuspension, "frame": Frame, "head": Head},
    add=add,
)
