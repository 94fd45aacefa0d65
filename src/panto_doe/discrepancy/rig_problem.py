"""Rig measurements (free decay, force–displacement) as fitting problems of the fast rig."""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.signal import savgol_coeffs, savgol_filter

from panto_doe.discrepancy import rig_fast
from panto_doe.discrepancy.effects import Effect, force_terms
from panto_doe.discrepancy.experiment import Experiment
from panto_doe.discrepancy.fingerprints import (
    force_displacement_fingerprint,
    free_decay_fingerprint,
)
from panto_doe.discrepancy.fitting import Problem, evaluate, noise_std
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.rig import RigConditions
from panto_doe.model.suspension import HeadSuspension

#: Savitzky–Golay windows tried for the imposed displacement, as fractions of the record.
WINDOW_LADDER = (0.005, 0.01, 0.02, 0.05, 0.1, 0.2)
#: The velocity window is accepted while the smoothing bias stays below half the
#: displacement noise: mean((z − z_s)²) ≤ (1 − g² + 0.5²) σ̂_z², g² = Σc² of the window.
MAX_VELOCITY_BIAS = 0.5


def _odd_window(fraction: float, n: int) -> int:
    """Odd Savitzky–Golay window of ``fraction`` of ``n`` samples, at least 7."""
    return max(7, int(fraction * n) | 1)


def _windows(n: int) -> list[int]:
    return sorted(w for w in {_odd_window(f, n) for f in WINDOW_LADDER} if w < n)


def _spring_slope(susp: HeadSuspension, z: np.ndarray) -> np.ndarray:
    dz = 1e-6
    zero = np.zeros_like(z)
    law = susp.law()
    return (
        suspension_force(NUMPY_MATH, z + dz, zero, law)
        - suspension_force(NUMPY_MATH, z - dz, zero, law)
    ) / (2 * dz)


def _gain2(window: int) -> float:
    """Σc² of the cubic Savitzky–Golay smoothing weights (= the central weight)."""
    return float(np.sum(savgol_coeffs(window, 3) ** 2))


#: Window of the displacement that enters the spring force, as a fraction of the record.
#: The spring force amplifies a smoothing bias by the slope K(z) — K_B in the end stop —
#: so this one stays narrow: at 2 % the cubic smoother's bias on a quasi-static drive is
#: far below σ_z while the input noise falls by g = √Σc² ≈ 0.2. A window chosen from the
#: data (Mallows' C_p on the displacement record) admitted biases below the resolution of
#: the displacement record but not of the force record (K_B σ_z > σ_F): quasi-static
#: damping cases, in which nothing identifiable is hidden, then gave 7 false alarms in 20.
DISPLACEMENT_WINDOW_FRACTION = 0.02


def displacement_window(n: int) -> int:
    """Savitzky–Golay window (cubic, odd, ≥ 7) of the displacement in the spring force."""
    return _odd_window(DISPLACEMENT_WINDOW_FRACTION, n)


def velocity_window(displacement_m: np.ndarray) -> int:
    """Window (cubic Savitzky–Golay) of the velocity that sets the friction sign.

    The widest window of :data:`WINDOW_LADDER` whose smoothing bias is below half the
    displacement noise: the zero-crossing time of the smoothed velocity at a reversal
    scatters by σ_v / |z̈|, and σ_v falls as window^(−3/2), so a wide window puts the
    friction reversal on the right sample; a fast or kinked drive keeps a narrow one.
    """
    z = np.asarray(displacement_m, float)
    sigma2 = noise_std(z) ** 2
    windows = _windows(z.size)
    chosen = windows[0]
    for window in windows:
        excess = np.mean((z - savgol_filter(z, window, 3)) ** 2) - sigma2 * (1 - _gain2(window))
        if excess > MAX_VELOCITY_BIAS**2 * sigma2:
            break
        chosen = window
    return chosen


def input_noise_force_std(susp: HeadSuspension, displacement_m: np.ndarray) -> float:
    """Force noise caused by the noisy measured displacement after smoothing [N].

    σ_z from fourth differences, reduced by the smoothing gain √Σc² of the Savitzky–Golay
    weights, times the RMS spring slope dF/dz of the base model along the record.
    """
    slope = _spring_slope(susp, spring_displacement(displacement_m))
    gain2 = _gain2(displacement_window(displacement_m.size))
    return float(noise_std(displacement_m) * np.sqrt(gain2 * np.mean(slope**2)))


def spring_displacement(displacement_m: np.ndarray) -> np.ndarray:
    """Smoothed displacement (:func:`displacement_window`) held at z ≥ 0: the rig's top stop
    blocks z < 0, so a negative measured displacement is sensor noise."""
    window = displacement_window(displacement_m.size)
    return np.maximum(savgol_filter(displacement_m, window, 3), 0.0)


def imposed_motion(time_s: np.ndarray, displacement_m: np.ndarray):
    """Smoothed imposed displacement and its first two derivatives (Savitzky–Golay, cubic).

    The displacement from :func:`spring_displacement`, velocity and acceleration with
    :func:`velocity_window`: the measured
    displacement is noisy and the friction sign needs a clean velocity.
    """
    dt = float(np.median(np.diff(time_s)))
    z = spring_displacement(displacement_m)
    wv = velocity_window(displacement_m)
    v = savgol_filter(displacement_m, wv, 3, deriv=1, delta=dt)
    a = savgol_filter(displacement_m, wv, 3, deriv=2, delta=dt)
    return z, v, a


#: RMS difference of the fast rig from a converged solution at its default step, as a
#: fraction of the decay's range (tests/discrepancy/test_rig_agreement.py; measured 2.3·10⁻⁴
#: with friction and an end stop crossed at equilibrium; it falls linearly with the step —
#: friction reversals and the kink make the tabulated integrator first order).
FAST_RIG_RMS_ERROR = 2.5e-4
#: Target RMS numerical error, in units of σ̂: a candidate that mimicked the error exactly
#: would gain n_eff/400 ≈ 5 BIC units on 2000 white samples, half the naming margin.
STEP_ERROR_SHARE = 1.0 / 20.0


def fit_step_s(sigma: float, signal_range: float) -> float:
    """Integration step of the fast rig for a record: RMS numerical error ≤ σ̂/20.

    ``2·10⁻⁴ s · σ̂ / (20 · FAST_RIG_RMS_ERROR · range)``, within [2.5·10⁻⁵, 2·10⁻⁴] s.
    """
    target = STEP_ERROR_SHARE * sigma / max(FAST_RIG_RMS_ERROR * signal_range, 1e-300)
    return float(np.clip(rig_fast.STEP_S * target, 2.5e-5, rig_fast.STEP_S))


#: Step of the fast rig when the record reaches the top stop: the stiff stop (ω = √(K_top/m),
#: ≈ 3500 rad/s at 10⁷ N/m and 0.8 kg) needs ω h ≲ 0.1 to time the bounce.
CONTACT_STEP_S = 2.5e-5


#: Step of the cheap prediction a fit descends on before it finishes at the record's own
#: step (:attr:`panto_doe.discrepancy.fitting.Problem.coarse`): the fast rig's default step,
#: whose RMS error :data:`FAST_RIG_RMS_ERROR` a test states.
COARSE_STEP_S = rig_fast.STEP_S


def touches_top_stop(y: np.ndarray, sigma: float) -> bool:
    """True when a free decay comes within the noise (5 σ̂) of the top stop at z = 0."""
    return bool(np.min(y) < 5.0 * sigma)


def creep_vreg(sigma: float, duration_s: float) -> float:
    """Friction regularisation velocity for fitting a free decay [m/s].

    A tanh law lets a "stuck" mass creep at up to ≈ v_reg; other tools may model exact
    stiction. Creep over the record stays below the step rule's share of the noise, σ̂/20
    (:data:`STEP_ERROR_SHARE`): v_reg = σ̂ / (20 T), at most the rig default 10⁻⁴ m/s and
    at least 10⁻⁸ m/s (the implicit integrator takes any value). At σ̂ / T a decay that
    sticks near its equilibrium for 2 s left 0.48 σ̂ RMS against exact sticking
    (noise-free; tests/discrepancy/test_rig_agreement.py), at σ̂ / (20 T) 0.03 σ̂."""
    return float(np.clip(STEP_ERROR_SHARE * sigma / max(duration_s, 1e-9), 1e-8, 1e-4))


def kink_smoothing_m(sigma: float) -> float:
    """End-stop smoothing for fitting a free decay [m].

    The rig's end stop is a sharp kink; the law rounds it over ±e, which moves the
    compression by up to ≈ e/4 where the motion lingers near the kink (a decaying motion
    whose equilibrium lies near S ends there). That error stays below the step rule's share
    of the noise, σ̂/20 (:data:`STEP_ERROR_SHARE`): e = σ̂/5, at most the rig default
    2·10⁻⁵ m and at least 5·10⁻⁷ m (the elastic table's spacing follows e,
    :mod:`panto_doe.discrepancy.rig_fast`). At the default, a record of noise 6 µm whose
    equilibrium is 0.04 mm past S fitted K_B +0.94 % off (noise-free, 3.3 σ̂ RMS residual),
    at 1 µm +0.007 % (0.006 σ̂)."""
    default = HeadSuspension.__dataclass_fields__["end_stop_smoothing_m"].default
    return float(np.clip(4.0 * STEP_ERROR_SHARE * sigma, 5e-7, default))


def predict_rig(
    kind: str,
    susp: HeadSuspension,
    rig: RigConditions,
    time_s: np.ndarray,
    motion: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    step_s: float = rig_fast.STEP_S,
    extra: tuple[rig_fast.VelocityTerm, ...] = (),
) -> np.ndarray:
    """Fast-rig output for one kind: compression [m] (free decay) or force [N]; ``extra``
    are effects' own velocity-only force terms."""
    if kind == "free_decay":
        return rig_fast.simulate_free_decay(susp, rig, time_s, step_s, extra)
    z, v, a = motion
    return rig_fast.force_displacement(susp, rig, z, v, a, extra)


def rig_problem(exp: Experiment) -> Problem:
    """Fitting problem of a rig experiment; parameters are the ``suspension`` field names.

    A free decay integrated below :data:`COARSE_STEP_S` carries a coarse copy at that step
    (:attr:`~panto_doe.discrepancy.fitting.Problem.coarse`): fits descend on it and finish
    at the record's own step (same verdict and fitted values, for less CPU:
    ``benchmarks/bench_rig_fit.py``)."""
    table = exp.runs[0].table
    t = table["time_s"].to_numpy()
    motion = None
    step = rig_fast.STEP_S
    susp, rig = exp.suspension, exp.rig
    if exp.kind == "free_decay":
        y = table["displacement_m"].to_numpy()
        sigma_y = noise_std(y)
        step = fit_step_s(sigma_y, float(np.ptp(y)))
        if touches_top_stop(y, sigma_y):
            step = min(step, CONTACT_STEP_S)
        if "friction_regularisation_velocity_m_per_s" not in exp.suspension_given:
            vreg = creep_vreg(sigma_y, float(np.ptp(t)))
            susp = susp.with_values({"friction_regularisation_velocity_m_per_s": vreg})
        if "end_stop_smoothing_m" not in exp.suspension_given:
            susp = susp.with_values({"end_stop_smoothing_m": kink_smoothing_m(sigma_y)})
    else:
        y = table["force_N"].to_numpy()
        motion = imposed_motion(t, table["displacement_m"].to_numpy())

    fields = set(susp.to_dict())

    def predict_at(step_s: float):
        def predict(values: dict[str, float]) -> np.ndarray:
            own = {k: v for k, v in values.items() if k in fields}
            terms = tuple(force_terms(values))  # effects' own terms, e.g. Stribeck
            return predict_rig(exp.kind, susp.with_values(own), rig, t, motion, step_s, terms)

        return predict

    sigma = None
    if exp.kind == "force_displacement":  # force noise plus the propagated input noise
        sigma = np.array(
            [
                np.hypot(
                    noise_std(y), input_noise_force_std(susp, table["displacement_m"].to_numpy())
                )
            ]
        )
    problem = Problem(
        kind=exp.kind,
        base=susp.to_dict(),
        t=t,
        y=y,
        channel=np.zeros(y.size, int),
        predict=predict_at(step),
        bias_fraction=exp.sensor.bias_fraction,
        drift_fraction=exp.sensor.drift_fraction,
        sigma=sigma,
    )
    if step < COARSE_STEP_S:
        problem.coarse = dataclasses.replace(problem, predict=predict_at(COARSE_STEP_S))
    return problem


def rig_fingerprint(exp: Experiment, problem: Problem) -> dict[str, float]:
    """Fingerprint of the measured signal (see :mod:`panto_doe.discrepancy.fingerprints`)."""
    table = exp.runs[0].table
    if exp.kind == "free_decay":
        return free_decay_fingerprint(problem.t, problem.y, float(problem.sigma[0]))
    z, v, _ = imposed_motion(problem.t, table["displacement_m"].to_numpy())
    return force_displacement_fingerprint(z, v, problem.y)


#: Levels and points of a start's zoom (:func:`zoomed_start`).
ZOOM_LEVELS, ZOOM_POINTS = 3, 12
#: Free-decay effects whose cost has basins narrower than their starts' spacing, each
#: started from :func:`zoomed_start` over its physical range and fixed starts: friction
#: (the reversals before sticking), stiffness (the phase a frequency error piles up over
#: the record's cycles), preload (it moves the equilibrium against the end stop, and with
#: it the frequency) and progressive stiffness (a frequency that changes with the
#: amplitude). Records of scripts/interval_coverage.py, the search's fit against the
#: zoom's: 8201 K = 1119 against 1219.3 N/m (true 1219.3); 8301 P = 12.37 against 13.663 N
#: (13.663); 8503 k3 = 1.881e5 against 2.1348e5 N/m³ (2.1343e5).
ZOOMED_EFFECTS = ("friction", "stiffness", "preload", "progressive_stiffness")


def zoomed_start(problem: Problem, name: str, low: float, high: float) -> dict[str, float]:
    """The best value of one parameter on a log grid that zooms in on its best point.

    A free decay that sticks has a cost with many local minima in the friction force:
    the number of reversals before the mass sticks, and with it the rest position, jumps
    with F, leaving basins a few per cent wide (±3 % about the true value on the noisy
    record 8005 of scripts/interval_coverage.py) — narrower than the effect's fixed starts
    (ratio 1.7), so a descent from the best of those ended in a neighbouring minimum on two
    records in seven. Each level evaluates :data:`ZOOM_POINTS` values log-spaced between
    the previous best's neighbours (ratios 1.7, 1.1, 1.02 after three levels, one cheap
    evaluation each: the problem's coarse prediction when it has one)."""
    cheap = problem.coarse or problem
    mask = np.ones(problem.y.size, bool)
    for _ in range(ZOOM_LEVELS):
        grid = np.geomspace(low, high, ZOOM_POINTS)
        cost = [evaluate(cheap, {name: float(v)}, 1, mask).rss for v in grid]
        best = int(np.argmin(cost))
        low, high = grid[max(best - 1, 0)], grid[min(best + 1, grid.size - 1)]
    return {name: float(grid[best])}


def rig_seeds(exp: Experiment, problem: Problem, fp: dict[str, float]):
    """Start values per effect informed by the fingerprint (the effects' own fixed starts
    across the range, :attr:`Effect.seeds`, are added by the search).

    Free decay: Coulomb friction removes 2F/K of amplitude per half cycle (linear
    envelope); viscous damping gives an exponential envelope of rate C/(2m); the frequency
    gives K = m (2π f)²; the equilibrium gives P = load − K z_eq. Force–displacement: the
    half-gap between branches is F, the low slope K, the intercept P, the kink S and the
    high slope K_B. End stops start on a grid of six S between the equilibrium (or 10 % of
    the travel) and the largest compression, each with K_B = 3 K and 8 K (local minima).
    A free decay's :data:`ZOOMED_EFFECTS` also start from :func:`zoomed_start` (computed
    once, when the search first asks).
    """
    base = problem.base
    m, load = exp.rig.mass_kg, exp.rig.static_load_N
    k = base["stiffness_N_per_m"]
    z_max = (
        float(np.max(exp.runs[0].table["displacement_m"]))
        if exp.kind != "free_decay"
        else max(exp.rig.initial_compression_m, 1e-3)
    )
    z_low = fp.get("equilibrium_m", 0.0) if exp.kind == "free_decay" else 0.1 * z_max
    s_grid = np.linspace(z_low, z_max, 8)[1:-1]
    seeds: dict[str, list[dict[str, float]]] = {
        "friction": [],
        "viscous_damping": [{"viscous_damping_Ns_per_m": base["viscous_damping_Ns_per_m"] + 1}],
        "stiffness": [{"stiffness_N_per_m": k}],
        "preload": [{"preload_N": base["preload_N"]}],
        "end_stop": [
            {"end_stop_distance_m": float(s), "end_stop_stiffness_N_per_m": kb}
            for s in s_grid
            for kb in (3 * k, 8 * k)
        ],
    }
    if exp.kind == "free_decay" and fp.get("envelope") not in (None, "none"):
        f_hz = fp["frequency_Hz"]
        seeds["friction"].append(
            {"friction_N": k * max(fp["envelope_linear_rate_m_per_s"], 0) / (4 * f_hz)}
        )
        seeds["viscous_damping"].append(
            {"viscous_damping_Ns_per_m": 2 * m * max(fp["envelope_exponential_rate_per_s"], 0)}
        )
        k_fp = m * (2 * np.pi * f_hz) ** 2
        seeds["stiffness"].append({"stiffness_N_per_m": k_fp})
        seeds["preload"].append({"preload_N": load - k * fp["equilibrium_m"]})
    elif exp.kind == "force_displacement":
        seeds["friction"].append({"friction_N": max(fp.get("half_gap_N", 0.3), 0.01)})
        seeds["stiffness"].append({"stiffness_N_per_m": max(fp["slope_low_N_per_m"], 150.0)})
        seeds["preload"].append({"preload_N": max(fp["intercept_N"], 0.0)})
        if "kink_m" in fp:
            seeds["end_stop"].append(
                {
                    "end_stop_distance_m": fp["kink_m"],
                    "end_stop_stiffness_N_per_m": max(fp["slope_high_N_per_m"], k),
                }
            )
    zoomed: dict[str, dict[str, float]] = {}  # once per record and effect

    def seeds_of(eff: Effect) -> list[dict[str, float]]:
        if exp.kind != "free_decay" or eff.name not in ZOOMED_EFFECTS:
            return list(seeds.get(eff.name, []))
        if eff.name not in zoomed:
            (spec,) = eff.params
            span = [*spec.physical, *(seed[spec.name] for seed in eff.seeds)]
            zoomed[eff.name] = zoomed_start(problem, spec.name, min(span), max(span))
        return [*seeds.get(eff.name, []), zoomed[eff.name]]

    return seeds_of
