"""The fitting problem of a driven record by the experiment's method: inverse dynamics (the
filtered force against the law's, with the exact least-squares step of its linear
parameters) or output error (the simulated position against the measured one)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from panto_doe.discrepancy import measurement, resample
from panto_doe.discrepancy.driven.filtering import InverseDynamics, inverse_dynamics_width
from panto_doe.discrepancy.driven.law import position_response_fine
from panto_doe.discrepancy.driven.library import INITIAL_STATE
from panto_doe.discrepancy.driven.schema import NAME, DrivenExperiment, record_arrays
from panto_doe.discrepancy.driven.spectra import (
    noise_level,
    noise_std_above_band,
    samples_per_period,
)
from panto_doe.discrepancy.fitting import Problem

#: Output error: friction regularisation velocity as a share of the velocity range (the
#: tanh law reaches 76 % of F at v_reg; a stuck mass creeps at ≲ v_reg). 10⁻³: a smaller
#: share makes the regularised law stiffer and the simulation costlier, for a law that
#: differs from Coulomb's only within a thousandth of the speeds the record reaches.
V_REG_SHARE = 1e-3
#: Output error: ω h of the integration step (Störmer–Verlet's relative frequency error is
#: (ω h)²/24: 10⁻⁴ at 0.05).
OMEGA_STEP = 0.05
#: A record is coarse below this many samples per period (99 % bandwidth): inverse dynamics
#: is flagged as biased (of the motion), output_error reconstructs the force band-limited.
MIN_SAMPLES_PER_PERIOD = 20.0
#: Seed of the force-noise realisation whose response the plausibility check allows
#: (fixed: a record's verdict does not depend on the run).
INPUT_NOISE_SEED = 0


@dataclass
class DrivenSetup:
    """What a driven problem is built from (kept for the validation prediction)."""

    method: str
    window: float
    substeps: int
    interpolation: str
    interpolation_reason: str
    scales: dict[str, float]
    smoothing: float
    v_reg: float
    v_stick: float
    notes: list[str]
    #: the record's filtered derivatives and regressors (:class:`InverseDynamics`)
    inverse: InverseDynamics | None = None


def _scales(u, x, v, a) -> dict[str, float]:
    def rng(s):
        return max(float(np.ptp(s)), 1e-12)

    return {
        "force": rng(u),
        "position": rng(x),
        "velocity": rng(v),
        "acceleration": rng(a),
        "x_min": float(np.min(x)),
        "x_max": float(np.max(x)),
    }


def _substeps(exp: DrivenExperiment, scales, dt: float) -> int:
    if exp.substeps:
        return exp.substeps
    base = exp.system
    k_eff = base["stiffness_N_per_m"] + max(base["end_stop_stiffness_N_per_m"], 0.0)
    k_eff += (
        3
        * abs(base["progressive_stiffness_N_per_m3"])
        * max(abs(scales["x_min"]), abs(scales["x_max"])) ** 2
    )
    omega = np.sqrt(max(k_eff, 0.0) / base["mass_kg"])
    return int(np.clip(np.ceil(omega * dt / OMEGA_STEP), 1, 1000))


def input_interpolation(exp: DrivenExperiment, u: np.ndarray, dt: float) -> tuple[str, str]:
    """How output_error reconstructs the force between samples, and why (the rule of the
    module docstring: band-limited on a coarse record, linear otherwise, unless declared)."""
    if exp.input_interpolation:
        return exp.input_interpolation, "declared in the experiment file"
    spp = samples_per_period(u, dt)
    if spp < MIN_SAMPLES_PER_PERIOD:
        return "bandlimited", (
            f"the force has {spp:.1f} samples per period at its 99 % bandwidth "
            f"(< {MIN_SAMPLES_PER_PERIOD:g}): reconstructed band-limited (windowed sinc), "
            "assuming an anti-aliased acquisition"
        )
    return "linear", (
        f"the force has {spp:.1f} samples per period at its 99 % bandwidth "
        f"(>= {MIN_SAMPLES_PER_PERIOD:g}): linear between samples"
    )


def _inverse_dynamics_problem(
    exp: DrivenExperiment, inv: InverseDynamics, base: dict, sigma_u: float, force_range: float
) -> Problem:
    """The inverse-dynamics problem: L u against the model's force, with the exact
    least-squares step of the parameters linear in the law (:func:`linear_step`)."""
    t = exp.runs[0].table["time_s"].to_numpy()
    problem = Problem(
        kind=NAME,
        base=base,
        t=inv.t,
        y=inv.y,
        channel=np.zeros(inv.t.size, int),
        predict=inv.predict,
        bias_fraction=0.0,  # the force sensor's bias: a constant force (bias_spec)
        drift_fraction=exp.sensor.drift_fraction,
        sigma=np.array([max(inv.residual_sigma(base, sigma_u), 1e-12 * force_range)]),
        white_n_eff_share=inv.noise_n_eff_share(base, sigma_u),
        record_range=np.array([float(np.ptp(exp.runs[0].table["force_N"].to_numpy()))]),
        record_time=np.array([(float(np.mean(t)), float(np.ptp(t)))]),
        noise_above_band=True,
    )
    regressors = inv.regressors()
    problem.linear_step = lambda values, names, mask: linear_step(
        problem, regressors, values, names, mask
    )
    return problem


def linear_step(
    problem: Problem,
    regressors: dict[str, np.ndarray],
    values: dict[str, float],
    names: list[str],
    mask: np.ndarray,
) -> dict[str, float]:
    """``values`` with the fitted names that enter the law linearly (mass, K, C, P, k3, c2,
    and F through sign(v̂)) replaced by their least-squares estimate given the others, the
    sensor's bias and drift solved with them (``Problem.linear_step``).

    Inverse dynamics is linear in these parameters (the measurement chain is linear too, so
    its current state is applied to each regressor): one step reaches their optimum from any
    start — a friction fit cannot stay at F = 0 because a finite-difference step there does
    not see the sign term. Not exact only on the samples where the mechanism may stick
    (friction set-valued, :class:`InverseDynamics`), which the descent that follows refines.
    """
    free = [n for n in names if n in regressors]
    if not free:
        return values
    _own, chain = measurement.split({**problem.base, **values})
    fixed = {**values, **{n: 0.0 for n in free}}
    target = (problem.y - problem.output(fixed))[mask]
    cols = [
        measurement.apply_chain(chain, problem.t, regressors[n], problem.channel)[mask]
        for n in free
    ]
    tau = (problem.t - problem.record_time[0][0]) / max(float(problem.record_time[0][1]), 1e-12)
    sensor = [np.ones(tau.size)] if problem.bias_fraction > 0 else []
    sensor += [tau] if problem.drift_fraction > 0 else []
    cols += [c[mask] for c in sensor]
    coef = np.linalg.lstsq(np.column_stack(cols), target, rcond=None)[0]
    return {**values, **dict(zip(free, coef[: len(free)].tolist(), strict=True))}


def driven_problem(exp: DrivenExperiment) -> tuple[Problem, DrivenSetup]:
    """Fitting problem of a driven record by the experiment's method."""
    t, u, x, dt = record_arrays(exp.runs[0].table)
    notes = []
    if exp.method == "inverse_dynamics":
        width, cutoff = inverse_dynamics_width(u, x, dt)
        (sigma_u, how_u), (sigma_x, how_x) = noise_level(u, dt), noise_level(x, dt)
        inv = InverseDynamics(t, u, x, dt, width=width, sigma_x=sigma_x)
        notes.append(
            f"differentiator: zero-phase Gaussian low-pass, gain 1/2 at {cutoff:.3g} Hz (the "
            "wider of the force's and the motion's 99 % bandwidths), differentiated exactly; "
            f"white-noise levels: force {sigma_u:.3g} ({how_u}), position {sigma_x:.3g} ({how_x})"
        )
    else:
        inv = InverseDynamics(t, u, x, dt)
    scales = _scales(u, x, inv.Lv, inv.La)
    spp = samples_per_period(x, dt)
    if exp.method == "inverse_dynamics" and spp < MIN_SAMPLES_PER_PERIOD:
        notes.append(
            f"inverse_dynamics on a coarsely sampled record ({spp:.1f} samples per period at "
            f"the motion's 99 % bandwidth, < {MIN_SAMPLES_PER_PERIOD:g}): the filter keeps "
            "little of the motion's band and the non-linear terms are evaluated on a rough "
            "velocity — method: output_error avoids differentiating"
        )
    if exp.method == "output_error" and spp < MIN_SAMPLES_PER_PERIOD:
        notes.append(
            "the white-noise level is estimated from fourth differences, which at "
            f"{spp:.1f} samples per period also see the signal: it is an upper bound, and the "
            "noise-removed gaps are lower bounds — the raw gaps are the safe numbers"
        )
    base = dict(exp.system)
    base.update({"force_bias_N": 0.0, "force_drift_N": 0.0})
    setup = DrivenSetup(
        exp.method,
        inv.width,
        1,
        *input_interpolation(exp, u, dt),
        scales,
        inv.smoothing,
        v_reg=V_REG_SHARE * scales["velocity"],
        v_stick=inv.v_stick,
        notes=notes,
        inverse=inv,
    )
    if exp.method == "inverse_dynamics":
        return _inverse_dynamics_problem(exp, inv, base, sigma_u, scales["force"]), setup
    setup.substeps = _substeps(exp, scales, dt)
    tau = (t - t.mean()) / max(float(np.ptp(t)), 1e-12)
    span = (scales["x_min"], scales["x_max"])
    problem_base = {**base, INITIAL_STATE[0]: inv.Lx[0], INITIAL_STATE[1]: inv.Lv[0]}
    # the reconstruction is linear and keeps constants: bias and drift subtracted after it
    u_fine = resample.upsample(u, setup.substeps, setup.interpolation)
    tau_fine = resample.upsample(tau, setup.substeps, "linear")

    def driven_by(values: dict[str, float], force_fine: np.ndarray) -> np.ndarray:
        bias, drift = values["force_bias_N"], values["force_drift_N"]
        drive = force_fine
        if bias or drift:  # zero: the force as it is (the subtraction would copy it twice)
            drive = force_fine - bias - drift * tau_fine
        x_init, v_init = (values[name] for name in INITIAL_STATE)
        return position_response_fine(
            values, drive, dt, x_init, v_init, setup.substeps, span, setup.v_reg, inv.smoothing
        )

    def predict(values: dict[str, float]) -> np.ndarray:
        return driven_by(values, u_fine)

    problem = Problem(
        kind=NAME,
        base=problem_base,
        t=t,
        y=x,
        channel=np.zeros(t.size, int),
        predict=predict,
        bias_fraction=0.0,
        drift_fraction=0.0,
        sigma=np.array([inv.sigma_x]),
        measured_input=True,
    )
    problem.input_noise = _input_noise(problem, u, dt, setup, u_fine, driven_by)
    return problem, setup


def _input_noise(
    problem: Problem,
    u: np.ndarray,
    dt: float,
    setup: DrivenSetup,
    u_fine: np.ndarray,
    driven_by: Callable[[dict[str, float], np.ndarray], np.ndarray],
) -> Callable[[dict[str, float]], tuple[np.ndarray, np.ndarray]] | None:
    """``Problem.input_noise`` of an output_error problem: a realisation of the force's
    noise at its level estimated above the force's band (:func:`noise_std_above_band`),
    reconstructed between samples as the force ``u_fine`` is, and the model's response to
    it (through the measurement chain, which is linear); None when the level cannot be
    estimated."""
    sigma_u = noise_std_above_band(u, dt)
    if sigma_u is None:
        return None
    du = np.random.default_rng(INPUT_NOISE_SEED).normal(0.0, sigma_u, u.size)
    noisy = u_fine + resample.upsample(du, setup.substeps, setup.interpolation)

    def response(values: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        own, chain = measurement.split({**problem.base, **values})
        dy = driven_by(own, noisy) - driven_by(own, u_fine)
        return du, measurement.apply_chain(chain, problem.t, dy, problem.channel)

    return response
