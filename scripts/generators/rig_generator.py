"""Independent generator of free-decay rig records: hidden effects and sensors.

Written for scoring the workflow on records it did not make. It shares no code with the
workflow's rig (:mod:`panto_doe.model.rig`, :mod:`panto_doe.discrepancy.rig_fast`), its
force law (:mod:`panto_doe.model.forces`) or its sensor models
(:mod:`panto_doe.discrepancy.measurement`):

- the law is written again with a *sharp* end-stop kink, a stiff top stop with a sharp
  onset and *exact* Coulomb friction: while the mass is at rest it sticks as long as the
  net elastic force is within ±F; a velocity that changes sign within a step comes to
  rest at the crossing (found by linear interpolation) and sticks or slips on from there
  for the rest of the step;
- classic fourth-order Runge–Kutta at a fixed step (the workflow: Störmer–Verlet with
  implicit half-steps on tabulated forces);
- its own continuous-time sensors, integrated with the state: a pure delay (a history of
  the true displacement, read back by interpolation), a first-order lag τ ṡ = z − s and a
  second-order low-pass s̈ + 2ζω ṡ + ω² s = ω² z with a damping ratio ζ of its own (the
  workflow's fixes 1/√2); white noise and a bias are added last;
- effects outside the workflow's library: a backlash (a gap ±δ in the spring linkage
  around the static position, no spring force inside it) and a stiffness that drifts
  linearly during the record.

The rig is the workflow's (mass on one head suspension, released from rest at
``initial_compression_m`` under ``static_load_N``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TrueRig:
    """The generator's rig and suspension (its own names; 0 = absent)."""

    mass_kg: float = 0.8
    load_N: float = 25.0
    release_m: float = 0.025
    preload_N: float = 10.0
    stiffness_N_per_m: float = 1000.0
    stop_at_m: float = 0.0335
    stop_stiffness_N_per_m: float = 7550.0
    damping_Ns_per_m: float = 2.6
    coulomb_N: float = 0.0
    cubic_N_per_m3: float = 0.0
    backlash_half_gap_m: float = 0.0
    stiffness_drift_per_record: float = 0.0
    top_stiffness_N_per_m: float = 1e7


def natural_frequency_hz(rig: TrueRig) -> float:
    """√(K/m) / 2π of the base rig [Hz] (5.63 Hz for the default)."""
    return float(np.sqrt(rig.stiffness_N_per_m / rig.mass_kg) / (2.0 * np.pi))


def experiment_blocks(rig: TrueRig | None = None) -> dict[str, dict[str, float]]:
    """The ``rig:`` and ``suspension:`` blocks of an experiment file stating ``rig``'s base
    model (default the generator's base rig; its hidden effects are left out)."""
    rig = rig or TrueRig()
    return {
        "rig": {
            "mass_kg": rig.mass_kg,
            "static_load_N": rig.load_N,
            "initial_compression_m": rig.release_m,
        },
        "suspension": {
            "preload_N": rig.preload_N,
            "stiffness_N_per_m": rig.stiffness_N_per_m,
            "end_stop_distance_m": rig.stop_at_m,
            "end_stop_stiffness_N_per_m": rig.stop_stiffness_N_per_m,
            "viscous_damping_Ns_per_m": rig.damping_Ns_per_m,
            "friction_N": 0.0,
        },
    }


@dataclass(frozen=True)
class Sensor:
    """The displacement sensor: ``kind`` none | delay | lag1 | lag2, its constants."""

    kind: str = "none"
    delay_s: float = 0.0
    corner_hz: float = 0.0
    damping_ratio: float = 0.7
    noise_fraction: float = 0.002
    bias_fraction: float = 0.003


def _spring(rig: TrueRig, z: float, share: float) -> float:
    """Elastic force at compression z; ``share`` of the record elapsed (stiffness drift)."""
    k = rig.stiffness_N_per_m * (1.0 + rig.stiffness_drift_per_record * share)
    if rig.backlash_half_gap_m > 0.0:
        centre = (rig.load_N - rig.preload_N) / rig.stiffness_N_per_m
        x, gap = z - centre, rig.backlash_half_gap_m
        stretch = x - gap if x > gap else (x + gap if x < -gap else 0.0)
        force = rig.preload_N + k * centre + k * stretch
    else:
        force = rig.preload_N + k * z
    if z > rig.stop_at_m and rig.stop_stiffness_N_per_m > 0.0:
        force += (rig.stop_stiffness_N_per_m - rig.stiffness_N_per_m) * (z - rig.stop_at_m)
    if z < 0.0:
        force += rig.top_stiffness_N_per_m * z
    return force + rig.cubic_N_per_m3 * z**3


def _accel(rig: TrueRig, z: float, v: float, direction: float, share: float) -> float:
    drag = rig.damping_Ns_per_m * v + rig.coulomb_N * direction
    return (rig.load_N - _spring(rig, z, share) - drag) / rig.mass_kg


def _rk4(rig: TrueRig, z: float, v: float, direction: float, share: float, h: float):
    k1z, k1v = v, _accel(rig, z, v, direction, share)
    k2z, k2v = (
        v + 0.5 * h * k1v,
        _accel(rig, z + 0.5 * h * k1z, v + 0.5 * h * k1v, direction, share),
    )
    k3z, k3v = (
        v + 0.5 * h * k2v,
        _accel(rig, z + 0.5 * h * k2z, v + 0.5 * h * k2v, direction, share),
    )
    k4z, k4v = v + h * k3v, _accel(rig, z + h * k3z, v + h * k3v, direction, share)
    return (
        z + h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z),
        v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v),
    )


def true_motion(rig: TrueRig, duration_s: float, h: float = 2e-5) -> tuple[np.ndarray, np.ndarray]:
    """(time, compression) on the fine grid of step h, with exact Coulomb sticking."""
    n = int(np.ceil(duration_s / h)) + 1
    z, v = rig.release_m, 0.0
    out = np.empty(n)
    for i in range(n):
        out[i] = z
        z, v = _coulomb_step(rig, z, v, i * h / duration_s, h)
    return np.arange(n) * h, out


def _direction(rig: TrueRig, z: float, v: float, share: float) -> float:
    """Sign of the friction force's velocity: ẋ's, or at rest the net force's (0: sticks)."""
    if v != 0.0:
        return float(np.sign(v))
    net = rig.load_N - _spring(rig, z, share)
    return 0.0 if abs(net) <= rig.coulomb_N else float(np.sign(net))


def _coulomb_step(rig: TrueRig, z: float, v: float, share: float, h: float):
    """One step of h. A velocity that changes sign within the step comes to rest at the
    crossing (θ h, θ by linear interpolation of ẋ; the motion to it by a step of θ h) and
    the rest of the step, (1 − θ) h, sticks or slips from there as the net force says —
    ending the whole step at rest would lose (1 − θ) h of motion at every reversal, a
    first-order error (5·10⁻⁴ of the range at h = 2·10⁻⁵ s on a friction record)."""
    direction = _direction(rig, z, v, share)
    if direction == 0.0:
        return z, 0.0  # sticking: friction balances the net force
    z_new, v_new = _rk4(rig, z, v, direction, share, h)
    if rig.coulomb_N == 0.0 or np.sign(v_new) == direction:
        return z_new, v_new
    theta = v / (v - v_new) if v != 0.0 else 0.0
    z_rest, _ = _rk4(rig, z, v, direction, share, theta * h)
    direction = _direction(rig, z_rest, 0.0, share)
    if direction == 0.0 or theta >= 1.0:
        return z_rest, 0.0
    z_new, v_new = _rk4(rig, z_rest, 0.0, direction, share, (1.0 - theta) * h)
    if np.sign(v_new) != direction:  # a slip shorter than the step's remainder: at rest
        return z_rest, 0.0
    return z_new, v_new


def sense(t: np.ndarray, z: np.ndarray, sensor: Sensor) -> np.ndarray:
    """The sensor's output on the fine grid (before noise), started at rest at z[0]."""
    if sensor.kind == "none":
        return z.copy()
    if sensor.kind == "delay":
        return np.interp(t - sensor.delay_s, t, z, left=z[0])
    h = float(t[1] - t[0])
    w = 2.0 * np.pi * sensor.corner_hz
    s, ds = z[0], 0.0
    out = np.empty_like(z)
    for i in range(z.size):  # semi-implicit Euler at the fine step (ω h ≪ 1)
        out[i] = s
        if sensor.kind == "lag1":
            s += h * w * (z[i] - s)
        else:
            ds += h * (w * w * (z[i] - s) - 2.0 * sensor.damping_ratio * w * ds)
            s += h * ds
    return out


def record(
    rig: TrueRig,
    sensor: Sensor,
    rng: np.random.Generator,
    duration_s: float = 3.0,
    dt: float = 2e-3,
) -> tuple[np.ndarray, np.ndarray]:
    """(time, measured compression) sampled every dt: sensor, then noise and bias."""
    t_fine, z_fine = true_motion(rig, duration_s)
    sensed = sense(t_fine, z_fine, sensor)
    t = np.arange(0.0, duration_s, dt)
    y = np.interp(t, t_fine, sensed)
    spread = float(np.ptp(y))
    y = y + rng.normal(0.0, sensor.noise_fraction * spread, y.size)
    return t, y + sensor.bias_fraction * spread
