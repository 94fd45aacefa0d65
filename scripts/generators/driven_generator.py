"""Independent generator of ``driven`` records with hidden effects.

Shares no code with the workflow's model (:mod:`panto_doe.discrepancy.driven`) nor with the
project's force law: the law is written here again, with a *sharp* end-stop kink and *exact*
Coulomb friction, and integrated by scipy's ``solve_ivp`` (DOP853) phase by phase —

- slipping: ``m ẍ = u(t) − f_e(x) − C ẋ − c2 ẋ|ẋ| − F s``, s = ±1 fixed, until ẋ = 0;
- at ẋ = 0: the mass sticks when |u − f_e(x)| ≤ F (then x stays and the friction force
  balances the load) until |u(t) − f_e(x)| exceeds F, found by a root of the smooth input;
  otherwise it slips on in the direction of u − f_e(x) (a slip shorter than the solver's
  first step, whose stop event would fire at the phase's own start, is redone with a
  first step that stays on the slip's side of ẋ = 0: :func:`_first_steps`),

``f_e(x) = P + K x + K_B max(x − S, 0) + k3 x³`` (K_B adds to K beyond S). The force u(t) is
a random-phase multisine; sensors add white noise and a bias (and drift) within given bounds.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


@dataclass(frozen=True)
class TrueSystem:
    """The generator's system (its own names; 0 = absent)."""

    mass_kg: float
    stiffness_N_per_m: float
    viscous_damping_Ns_per_m: float
    friction_N: float = 0.0
    preload_N: float = 0.0
    end_stop_distance_m: float = 0.0
    end_stop_stiffness_N_per_m: float = 0.0
    progressive_stiffness_N_per_m3: float = 0.0
    quadratic_damping_Ns2_per_m2: float = 0.0

    def elastic(self, x):
        f = self.preload_N + self.stiffness_N_per_m * x + self.progressive_stiffness_N_per_m3 * x**3
        if self.end_stop_stiffness_N_per_m:
            f = f + self.end_stop_stiffness_N_per_m * np.maximum(x - self.end_stop_distance_m, 0.0)
        return f

    def damping(self, v):
        return self.viscous_damping_Ns_per_m * v + self.quadratic_damping_Ns2_per_m2 * v * abs(v)


@dataclass(frozen=True)
class Multisine:
    """u(t) = offset + Σ a_k cos(2π f_k t + φ_k)."""

    freqs_hz: np.ndarray
    amps: np.ndarray
    phases: np.ndarray
    offset: float = 0.0

    def __call__(self, t):
        t = np.asarray(t, float)
        arg = 2 * np.pi * np.multiply.outer(t, self.freqs_hz) + self.phases
        return self.offset + np.sum(self.amps * np.cos(arg), axis=-1)

    def derivative(self, t):
        arg = 2 * np.pi * np.multiply.outer(np.asarray(t, float), self.freqs_hz) + self.phases
        return np.sum(-2 * np.pi * self.freqs_hz * self.amps * np.sin(arg), axis=-1)


def multisine(
    rng: np.random.Generator, f_lo: float, f_hi: float, rms: float, n: int = 40, offset: float = 0.0
) -> Multisine:
    """Random-phase multisine of ``n`` log-spaced lines in [f_lo, f_hi] with RMS ``rms``."""
    freqs = np.geomspace(f_lo, f_hi, n) * rng.uniform(0.97, 1.03, n)
    amps = np.full(n, rms * np.sqrt(2.0 / n))
    return Multisine(freqs, amps, rng.uniform(0, 2 * np.pi, n), offset)


@dataclass
class Record:
    """A generated record: time, true force and position, measured force and position."""

    t: np.ndarray
    u_true: np.ndarray
    x_true: np.ndarray
    u: np.ndarray
    x: np.ndarray
    info: dict = field(default_factory=dict)


def simulate_exact(sys_: TrueSystem, u: Multisine, t_out: np.ndarray, rtol: float = 1e-9):
    """Exact stick–slip response to ``u`` from rest at the static position; x at ``t_out``."""
    m, friction = sys_.mass_kg, sys_.friction_N
    t_end = float(t_out[-1])
    x0 = _static_position(sys_, float(u(0.0)))
    state = np.array([x0, 0.0])
    t = 0.0
    times, xs = [t], [x0]
    stuck_time = 0.0
    max_step = 0.05 / max(u.freqs_hz.max(), 1e-9)
    while t < t_end - 1e-12:
        net = float(u(t)) - float(sys_.elastic(state[0]))
        if friction > 0 and abs(state[1]) < 1e-12 and abs(net) <= friction:
            # stuck: wait until the load exceeds the friction limit
            t_next = _release_time(sys_, u, state[0], t, t_end, max_step)
            grid = t_out[(t_out > t) & (t_out < t_next)]
            times.extend([*grid.tolist(), t_next])
            xs.extend([state[0]] * (grid.size + 1))
            stuck_time += t_next - t
            t = t_next
            state = np.array([state[0], 0.0])
            continue
        s = np.sign(state[1]) if abs(state[1]) > 1e-12 else np.sign(net)

        def rhs(tt, y, s=s):
            return [
                y[1],
                (float(u(tt)) - sys_.elastic(y[0]) - sys_.damping(y[1]) - friction * s) / m,
            ]

        def stop(tt, y, s=s):
            return y[1]

        stop.terminal = friction > 0
        stop.direction = -s
        grid = t_out[t_out > t]
        for first_step in _first_steps(sys_, u, state, t, s, max_step):
            sol = solve_ivp(
                rhs,
                (t, t_end),
                state,
                method="DOP853",
                t_eval=grid,
                events=stop,
                rtol=rtol,
                atol=1e-12,
                max_step=max_step,
                first_step=first_step,
            )
            if not (sol.status == 1 and sol.t_events[0].size and sol.t_events[0][0] <= t):
                break  # the phase moved on (an event at its own start is no stop: retry)
        else:
            raise RuntimeError(f"stick-slip phase at t = {t} s makes no progress")
        if len(sol.t):  # empty (a list) when the phase ends before the next output sample
            times.extend(sol.t.tolist())
            xs.extend(sol.y[0].tolist())
        if sol.status == 1 and sol.t_events[0].size:
            t = float(sol.t_events[0][0])
            state = np.array([sol.y_events[0][0][0], 0.0])
            times.append(t)
            xs.append(state[0])
        else:
            break
    order = np.argsort(times, kind="stable")
    x = np.interp(t_out, np.asarray(times)[order], np.asarray(xs)[order])
    return x, stuck_time / max(t_end, 1e-12)


#: Retries of a slip phase whose stop event fired at its own start, each with half the
#: previous first step: the analytic first step below leaves v of the slip's sign unless
#: the force's curvature matters within it, and 2⁻²⁰ of it leaves v's sign to rounding.
_FIRST_STEP_RETRIES = 20


def _first_steps(sys_: TrueSystem, u: Multisine, state: np.ndarray, t: float, s: float, max_step):
    """First steps to try for a slip phase from ``state`` at ``t`` in direction ``s``:
    solve_ivp's own choice, then (from rest) steps short enough to stay on this side of v = 0.

    From rest the velocity is v(h) ≈ a h + ȧ h²/2 with a = (u − f_e(x) − F s)/m (sign s)
    and ȧ = (u̇ − C a)/m; a first step beyond 2a/(−ȧ) lands where v has come back through 0
    (a slip shorter than the solver's step), the stop event's sign test then sees the zero
    at the phase's start and returns it — the loop would restart the same phase for ever.
    Half that bound keeps v(h) ≥ a h/2 of sign s, so the event is the true stop.
    """
    yield None
    if abs(state[1]) > 1e-12:
        return
    m = sys_.mass_kg
    a = (float(u(t)) - float(sys_.elastic(state[0])) - sys_.friction_N * s) / m
    a_dot = (float(u.derivative(t)) - sys_.viscous_damping_Ns_per_m * a) / m
    h = min(max_step, abs(a) / max(abs(a_dot), 1e-300))
    for k in range(_FIRST_STEP_RETRIES):
        yield h * 0.5 ** (k + 1)


def _static_position(sys_: TrueSystem, load: float) -> float:
    if sys_.stiffness_N_per_m <= 0 and sys_.progressive_stiffness_N_per_m3 <= 0:
        return 0.0
    return float(brentq(lambda x: sys_.elastic(x) - load, -1e3, 1e3, xtol=1e-14))


def _release_time(sys_, u, x, t0, t_end, max_step) -> float:
    f_el = float(sys_.elastic(x))

    def excess(tt):
        return abs(float(u(tt)) - f_el) - sys_.friction_N

    tt = t0
    step = max_step
    while tt < t_end:
        nxt = min(tt + step, t_end)
        if excess(nxt) > 0:
            return float(brentq(excess, tt, nxt, xtol=1e-13)) + 1e-12
        tt = nxt
    return t_end


def generate(
    sys_: TrueSystem,
    u: Multisine,
    duration_s: float,
    fs_hz: float,
    rng: np.random.Generator,
    force_noise: float,
    position_noise: float,
    force_bias: float = 0.0,
    force_drift: float = 0.0,
) -> Record:
    """A measured record: noise as fractions of each channel's range, a force bias and
    drift as fractions of the force range (uniform within ± the given bound)."""
    t = np.arange(round(duration_s * fs_hz)) / fs_hz
    x, stuck_share = simulate_exact(sys_, u, t)
    ut = u(t)
    ru, rx = np.ptp(ut), np.ptp(x)
    tau = (t - t.mean()) / np.ptp(t)
    bias = rng.uniform(-force_bias, force_bias) * ru
    drift = rng.uniform(-force_drift, force_drift) * ru
    um = ut + bias + drift * tau + rng.normal(0, force_noise * ru, t.size)
    xm = x + rng.normal(0, position_noise * rx, t.size)
    return Record(t, ut, x, um, xm, {"stuck_share": stuck_share, "bias": bias, "drift": drift})
