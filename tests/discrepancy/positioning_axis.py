"""Independent generator of a motor-driven linear positioning axis (tests of the driven kind).

Written apart from the workflow and from ``scripts/generators/driven_generator.py``: no code shared
with either. The axis is ``m ẍ = u − C ẋ − F_c sign(ẋ)`` with exact Coulomb sticking (at
ẋ = 0 the carriage stays while |u| ≤ F_c), under a digital PD position controller at the
sampling rate: its force command u_k is computed from the encoder reading q_k and held
constant over [t_k, t_k+1) (zero-order hold), which is what the drive applies. Within one
hold interval the motion is solved in closed form (exponential velocity, its zero crossing
found exactly), so the record has no integration error. The encoder quantises the position
to whole steps; the recorded force is the command plus a constant sensor bias and white noise.

Defaults after the EMPS benchmark's reference model (A. Janot, M. Gautier, M. Brunot, "Data
Set and Reference Models of EMPS", Workshop on Nonlinear System Identification Benchmarks,
Eindhoven, 2019: M = 95.1 kg, F_v = 203.5 N s/m, F_c = 20.4 N, offset −3.2 N, 1 kHz,
24.8 s); controller gains, encoder step and reference are assumed (stated below).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Axis:
    """The axis and its drive (SI units)."""

    mass_kg: float = 95.1
    viscous_Ns_per_m: float = 203.5
    coulomb_N: float = 20.4
    # assumed: a stiff PD loop (bandwidth ≈ 6 Hz for 95 kg), as a positioning drive has
    kp_N_per_m: float = 1.5e5
    kd_Ns_per_m: float = 4.0e3
    # assumed: a motor encoder through a ball screw, 1 µm a step at the carriage
    encoder_step_m: float = 1e-6
    force_limit_N: float = 400.0


def _hold_interval(axis: Axis, x: float, v: float, u: float, h: float) -> tuple[float, float]:
    """Exact (x, v) after ``h`` s under the constant force ``u`` from (x, v)."""
    m, c, f = axis.mass_kg, axis.viscous_Ns_per_m, axis.coulomb_N
    tau = m / c
    left = h
    while left > 0.0:
        if v == 0.0:
            if abs(u) <= f:  # stuck for the rest of the interval
                return x, 0.0
            s = np.sign(u)
        else:
            s = np.sign(v)
        v_inf = (u - f * s) / c
        # time to the velocity's zero crossing (only when it decays towards the other sign)
        t_stop = np.inf
        if v != 0.0 and np.sign(v_inf) != s:
            t_stop = tau * np.log((v - v_inf) / (-v_inf))
        step = min(left, t_stop)
        decay = np.exp(-step / tau)
        x = x + v_inf * step + (v - v_inf) * tau * (1.0 - decay)
        v = v_inf + (v - v_inf) * decay
        left -= step
        if step == t_stop:
            v = 0.0
    return x, v


def reference(t: np.ndarray, amplitude_m: float, rng: np.random.Generator) -> np.ndarray:
    """A smooth reference with many reversals: five sines of 0.15–1.2 Hz, random phases."""
    freqs = np.array([0.15, 0.31, 0.53, 0.8, 1.2])
    amps = amplitude_m * np.array([1.0, 0.6, 0.4, 0.25, 0.15]) / 2.4
    phases = rng.uniform(0, 2 * np.pi, freqs.size)
    return np.sum(amps * np.sin(2 * np.pi * np.multiply.outer(t, freqs) + phases), axis=1)


def record(
    axis: Axis,
    seed: int,
    n: int = 25_000,
    fs_hz: float = 1000.0,
    amplitude_m: float = 0.1,
    force_bias_N: float = -3.2,
    force_noise_N: float = 0.5,
) -> dict[str, np.ndarray]:
    """A closed-loop record: time, measured force (command + bias + noise), encoder position.

    The controller acts on the quantised reading (as a real drive does), so the command
    carries the quantisation through its derivative term.
    """
    rng = np.random.default_rng(seed)
    h = 1.0 / fs_hz
    t = np.arange(n) * h
    r = reference(t, amplitude_m, rng)
    x, v = r[0], 0.0
    q_prev = np.round(x / axis.encoder_step_m) * axis.encoder_step_m
    q = np.empty(n)
    u = np.empty(n)
    for k in range(n):
        qk = np.round(x / axis.encoder_step_m) * axis.encoder_step_m
        dr = (r[k] - r[k - 1]) / h if k else 0.0
        cmd = axis.kp_N_per_m * (r[k] - qk) + axis.kd_Ns_per_m * (dr - (qk - q_prev) / h)
        u[k] = np.clip(cmd, -axis.force_limit_N, axis.force_limit_N)
        q[k], q_prev = qk, qk
        x, v = _hold_interval(axis, x, v, u[k], h)
    measured = u + force_bias_N + rng.normal(0.0, force_noise_N, n)
    return {"time_s": t, "force_N": measured, "position_m": q, "force_true_N": u}
