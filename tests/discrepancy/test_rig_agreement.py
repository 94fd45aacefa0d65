"""The fast rig (numba, tabulated law) agrees with the Exudyn rig; the law is separable.

Tolerances: the two integrators differ (Störmer–Verlet on a 5 µm table against
generalized-α) and friction reversals and the end-stop kink make the fast one first order.
The workflow picks the fast rig's step for the record's noise (rig_problem.fit_step_s) so
that the RMS numerical error is σ̂/20; the bound is that target on the synthetic data's
noise (0.3 % of the range): a candidate mimicking the error would gain < 5 BIC units.
A bounce on the stiff top stop is timed at rig_problem.CONTACT_STEP_S; its bound is σ/10
(the Exudyn reference itself moves by ≈ 2·10⁻⁴ of the range when its step is halved).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from generators.rig_generator import TrueRig, true_motion
from generators.synthetic import BASE, RIG

from panto_doe.discrepancy import rig_fast
from panto_doe.discrepancy.rig_problem import (
    CONTACT_STEP_S,
    FAST_RIG_RMS_ERROR,
    STEP_ERROR_SHARE,
    creep_vreg,
    fit_step_s,
    kink_smoothing_m,
)
from panto_doe.model import rig as exudyn_rig
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.rig import RigConditions
from panto_doe.model.suspension import HeadSuspension

#: A release that bounces on the top stop (the synthetic RIG stays clear of it).
BOUNCE = RigConditions(mass_kg=0.8, static_load_N=35.0, initial_compression_m=0.045)
NOISE_SHARE = 0.003  # white noise of the synthetic data, fraction of the range
CASES = {
    "seed_table1_friction": HeadSuspension(10, 1000, 0.0335, 7550, 2.6, 0.5),
    "hardening_quadratic": HeadSuspension(
        10,
        1000,
        0.0335,
        0.0,
        2.6,
        0.0,
        progressive_stiffness_N_per_m3=3e5,
        quadratic_damping_Ns2_per_m2=20.0,
    ),
}


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_free_decay_fast_rig_matches_exudyn(name):
    susp = CASES[name]
    t = np.arange(0, 2.0, 1e-3)
    exu = exudyn_rig.simulate_free_decay(susp, RIG, t, step_s=2.5e-5)
    sigma = NOISE_SHARE * np.ptp(exu)
    fast = rig_fast.simulate_free_decay(susp, RIG, t, fit_step_s(sigma, float(np.ptp(exu))))
    assert _rms(fast, exu) < STEP_ERROR_SHARE * sigma


@pytest.mark.slow
def test_free_decay_bounce_on_the_top_stop():
    susp = CASES["seed_table1_friction"]
    t = np.arange(0, 1.5, 1e-3)
    exu = exudyn_rig.simulate_free_decay(susp, BOUNCE, t, step_s=2.5e-5)
    assert exu.min() < 0  # it does reach the stop
    fast = rig_fast.simulate_free_decay(susp, BOUNCE, t, CONTACT_STEP_S)
    assert _rms(fast, exu) < 0.1 * NOISE_SHARE * np.ptp(exu)


@pytest.mark.slow
def test_fast_rig_error_constant_bounds_the_default_step():
    """rig_problem.FAST_RIG_RMS_ERROR (the step rule's error model) bounds the fast rig's
    RMS error at its default step on every case, and halving the step halves it or better
    (first order at least)."""
    t = np.arange(0, 2.0, 1e-3)
    for susp in CASES.values():
        exu = exudyn_rig.simulate_free_decay(susp, RIG, t, step_s=2.5e-5)
        coarse = _rms(rig_fast.simulate_free_decay(susp, RIG, t), exu) / np.ptp(exu)
        half = rig_fast.simulate_free_decay(susp, RIG, t, step_s=rig_fast.STEP_S / 2)
        assert coarse < FAST_RIG_RMS_ERROR
        assert _rms(half, exu) / np.ptp(exu) < 0.55 * coarse


@pytest.mark.slow
def test_force_displacement_fast_matches_exudyn():
    """Imposed smooth loading/unloading; both give F_susp + m z̈.

    Bound 0.05 N (0.04 % of the 130 N range) away from the turnaround; within ±0.1 s of it
    |ż| < 2 v_reg, friction is switching and the Exudyn constraint follows a piecewise-linear
    drive whose velocity changes sign up to one sample apart from the smooth one.
    """
    susp = CASES["seed_table1_friction"]
    t = np.linspace(0, 20, 2001)
    z = 0.045 * 0.5 * (1 - np.cos(2 * np.pi * t / 20))
    v = 0.045 * 0.5 * (2 * np.pi / 20) * np.sin(2 * np.pi * t / 20)
    a = 0.045 * 0.5 * (2 * np.pi / 20) ** 2 * np.cos(2 * np.pi * t / 20)
    fast = rig_fast.force_displacement(susp, RIG, z, v, a)
    exu = exudyn_rig.simulate_force_displacement(susp, RIG, t, z, step_s=1e-3)
    away = (np.abs(t - 10.0) > 0.1) & (t > 0.05) & (t < 19.95)  # ends: constraint start-up
    assert np.max(np.abs(fast[away] - exu[away])) < 0.05


def test_law_is_separable():
    """rig_fast tabulates F(z, 0) and F(0, ż): the law must be F(z,0) + F(0,ż) − F(0,0)."""
    susp = dataclasses.replace(CASES["hardening_quadratic"], friction_N=0.4).law()
    rng = np.random.default_rng(0)
    z = rng.uniform(-0.002, 0.06, 500)
    v = rng.uniform(-0.5, 0.5, 500)
    zero = np.zeros_like(z)
    full = suspension_force(NUMPY_MATH, z, v, susp)
    split = (
        suspension_force(NUMPY_MATH, z, zero, susp)
        + suspension_force(NUMPY_MATH, zero, v, susp)
        - suspension_force(NUMPY_MATH, zero, zero, susp)
    )
    np.testing.assert_allclose(full, split, rtol=0, atol=1e-9)


def test_zero_end_stop_stiffness_means_no_end_stop():
    susp = HeadSuspension(10, 1000, 0.0335, 0.0, 2.6, 0.0)
    z = np.array([0.02, 0.05])
    f = suspension_force(NUMPY_MATH, z, np.zeros(2), susp.law())
    np.testing.assert_allclose(f, 10 + 1000 * z, atol=1e-9)


@pytest.mark.parametrize("friction_N", [0.0, 0.3])
def test_fast_rig_converges_to_the_sharp_stop_and_exact_sticking(friction_N):
    """A decay whose equilibrium lies 0.04 mm past the end stop (and, with friction, ends
    stuck beside it), against the independent generator's sharp kink and exact Coulomb
    sticking (RK4 at 2·10⁻⁵ s, its error ≈ 10⁻⁷ of the range on decays that stick): at the
    smoothing and regularisation the workflow picks for the generator's noise (kink_smoothing_m,
    creep_vreg) the fast rig's error is below σ/10 at the record's step and falls when the
    step is halved; at the law's default rounding (±0.02 mm) the kink alone leaves more
    than σ/10 (measured 1.73 σ frictionless, 0.14 σ with friction). σ/10 and not the step
    rule's σ/20: the rule's error constant is set on decays that do not linger at the kink
    (measured here 0.06 σ frictionless, 0.03 σ with friction)."""
    stop = {"stop_at_m": 0.0396, "stop_stiffness_N_per_m": 9550.0, "coulomb_N": friction_N}
    true = TrueRig(RIG.mass_kg, RIG.static_load_N, RIG.initial_compression_m, **stop)
    t_fine, z_fine = true_motion(true, 3.0)
    t = np.arange(0.0, 3.0, 2e-3)
    exact = np.interp(t, t_fine, z_fine)
    sigma = 0.002 * np.ptp(exact)  # the generator's default noise (rig_generator.Sensor)
    susp = dataclasses.replace(
        BASE,  # the generator's own rig (TrueRig's defaults), with its end stop and friction
        end_stop_distance_m=true.stop_at_m,
        end_stop_stiffness_N_per_m=true.stop_stiffness_N_per_m,
        friction_N=friction_N,
        friction_regularisation_velocity_m_per_s=creep_vreg(sigma, 3.0),
        end_stop_smoothing_m=kink_smoothing_m(sigma),
    )
    step = fit_step_s(sigma, float(np.ptp(exact)))
    error = _rms(rig_fast.simulate_free_decay(susp, RIG, t, step), exact)
    finer = _rms(rig_fast.simulate_free_decay(susp, RIG, t, step / 2), exact)
    rounded = dataclasses.replace(susp, end_stop_smoothing_m=2e-5)
    assert error < 0.1 * sigma and finer < error
    assert _rms(rig_fast.simulate_free_decay(rounded, RIG, t, step), exact) > 0.1 * sigma
