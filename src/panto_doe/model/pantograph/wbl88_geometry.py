"""Planar kinematics of the single-arm frame and the hinge points of the built model.

Frame in the x–z plane (x running direction, z up, base hinge A at the origin)::

    B = A + L1 (cos θ1, sin θ1)          elbow (lower arm A–B)
    E = B + L2 (−cos θ2, sin θ2)         head pivot (upper arm B–E)
    D = B − d (−cos θ2, sin θ2)          upper-arm extension beyond the elbow
    coupling rod D–A2 (A2 on the base) closes the four-bar A–B–D–A2
    levelling link G–H, G on the lower arm at fraction f, H on the head

Design rules (reproducible, no free numbers): at the working configuration
θ1 = lower_arm_working_angle_deg and θ2 puts the head pivot E straight above the base hinge
(x_E = 0); the coupling-rod base A2 = (x, coupling_rod_base_z_m) has x solved so that E moves
vertically (dx_E/dθ1 = 0, as a pantograph frame is designed to); the levelling link runs from
H = E − (0, levelling_link_head_drop_m) to G on the lower arm, G's position solved so that the
head pitch is stationary in θ1 (first-order level head, the job of the WBL88 levelling rod).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from panto_doe.model.pantograph.wbl88_groups import Frame
from panto_doe.model.roots import find_root


@dataclass(frozen=True)
class FrameGeometry:
    """Hinge points (x, z) [m] of the frame at the working configuration."""

    theta1_rad: float
    theta2_rad: float
    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    D: np.ndarray
    A2: np.ndarray
    G: np.ndarray
    H: np.ndarray
    coupling_rod_length_m: float
    levelling_link_length_m: float
    levelling_link_lower_arm_fraction: float


def _points(frame: Frame, theta1: float, theta2: float) -> tuple[np.ndarray, ...]:
    A = np.zeros(2)
    B = A + frame.lower_arm_length_m * np.array([math.cos(theta1), math.sin(theta1)])
    u2 = np.array([-math.cos(theta2), math.sin(theta2)])
    E = B + frame.upper_arm_length_m * u2
    D = B - frame.upper_arm_extension_m * u2
    return A, B, E, D


def _theta2_for(frame: Frame, A2: np.ndarray, rod_m: float, theta1: float, guess: float) -> float:
    def residual(theta2: float) -> float:
        D = _points(frame, theta1, theta2)[3]
        return float(np.linalg.norm(D - A2) - rod_m)

    return find_root(residual, guess - 0.5, guess + 0.5, xtol=1e-14)


def _head_velocity(frame: Frame, A2: np.ndarray, theta1: float, theta2: float) -> np.ndarray:
    """dE/dθ1 [m/rad] with the four-bar closed (central differences)."""
    rod = float(np.linalg.norm(_points(frame, theta1, theta2)[3] - A2))
    step = 1e-6
    plus = _points(frame, theta1 + step, _theta2_for(frame, A2, rod, theta1 + step, theta2))[2]
    minus = _points(frame, theta1 - step, _theta2_for(frame, A2, rod, theta1 - step, theta2))[2]
    return (plus - minus) / (2 * step)


def _vertical_path_base_x(frame: Frame, theta1: float, theta2: float) -> float:
    """Coupling-rod base x [m] that makes the head pivot path vertical (dx_E/dθ1 = 0)."""
    z = frame.coupling_rod_base_z_m

    def residual(x: float) -> float:
        return float(_head_velocity(frame, np.array([x, z]), theta1, theta2)[0])

    grid = np.linspace(-0.5, 1.5, 81)
    values = [residual(x) for x in grid]
    for left, right, fl, fr in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if fl * fr < 0 and abs(fl) + abs(fr) < 2.0:  # a root, not the sign flip at a pole
            return find_root(residual, left, right, xtol=1e-12)
    raise ValueError("no coupling-rod base point gives a vertical head path for this geometry")


def frame_geometry(frame: Frame) -> FrameGeometry:
    """Working-configuration geometry (see module docstring)."""
    theta1 = math.radians(frame.lower_arm_working_angle_deg)
    ratio = frame.lower_arm_length_m * math.cos(theta1) / frame.upper_arm_length_m
    if not 0.0 < ratio < 1.0:
        raise ValueError("upper arm too short to bring the head pivot above the base hinge")
    theta2 = math.acos(ratio)
    A, B, E, D = _points(frame, theta1, theta2)
    A2 = np.array([_vertical_path_base_x(frame, theta1, theta2), frame.coupling_rod_base_z_m])
    vE = _head_velocity(frame, A2, theta1, theta2)
    # level head: the link G-H must be normal to v_H - v_G with v_H = v_E (head translating),
    # G = f B on the lower arm (v_G = f J B, J = 90° rotation); J B · B = 0 makes this linear in f
    H = E - np.array([0.0, frame.levelling_link_head_drop_m])
    JB = np.array([-B[1], B[0]])
    fraction = float(vE @ H) / float(vE @ B + JB @ H)
    G = fraction * B
    return FrameGeometry(
        theta1_rad=theta1,
        theta2_rad=theta2,
        A=A,
        B=B,
        E=E,
        D=D,
        A2=A2,
        G=G,
        H=H,
        coupling_rod_length_m=float(np.linalg.norm(D - A2)),
        levelling_link_length_m=float(np.linalg.norm(H - G)),
        levelling_link_lower_arm_fraction=fraction,
    )


def head_path(frame: Frame, geometry: FrameGeometry, delta_theta1_rad: np.ndarray) -> np.ndarray:
    """Head-pivot positions E (x, z) [m] for lower-arm angle changes (four-bar closed)."""
    out = []
    for d in np.atleast_1d(delta_theta1_rad):
        t1 = geometry.theta1_rad + float(d)
        t2 = _theta2_for(
            frame, geometry.A2, geometry.coupling_rod_length_m, t1, geometry.theta2_rad
        )
        out.append(_points(frame, t1, t2)[2])
    return np.array(out)
