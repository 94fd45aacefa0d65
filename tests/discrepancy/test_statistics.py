"""Noise level, effective sample size and fingerprints on signals with known answers."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import lfilter

from panto_doe.discrepancy.fingerprints import free_decay_fingerprint
from panto_doe.discrepancy.fitting import effective_sample_size, noise_std


def test_noise_std_recovers_white_noise_under_a_smooth_signal():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 2, 4000)
    y = 0.01 * np.sin(2 * np.pi * 5 * t) + rng.normal(0, 1e-4, t.size)
    # 4000 samples: MAD of overlapping 4th differences has ≈ 3 % standard error; 10 % is 3 SE
    assert noise_std(y) == pytest.approx(1e-4, rel=0.1)


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.9])
def test_effective_sample_size_of_ar1(rho):
    """AR(1): τ_int = (1 + ρ)/(1 − ρ). 20 000 samples: estimate within 25 % (Geyer's
    truncated sum has a relative error ≈ √(2·window/n) ≈ 10 % at ρ = 0.9; 25 % ≈ 2.5 SE)."""
    rng = np.random.default_rng(2)
    e = lfilter([1.0], [1.0, -rho], rng.normal(size=20000))
    expected = 20000 * (1 - rho) / (1 + rho)
    assert effective_sample_size(e) == pytest.approx(expected, rel=0.25)


def test_envelope_tells_coulomb_from_viscous():
    t = np.arange(0, 3, 1e-3)
    w = 2 * np.pi * 5
    linear = np.clip(0.01 - 0.003 * t, 0, None) * np.cos(w * t)
    expo = 0.01 * np.exp(-1.0 * t) * np.cos(w * t)
    assert free_decay_fingerprint(t, linear + 0.02, 1e-6)["envelope"] == "linear"
    fp = free_decay_fingerprint(t, expo + 0.02, 1e-6)
    assert fp["envelope"] == "exponential"
    assert fp["envelope_exponential_rate_per_s"] == pytest.approx(1.0, rel=0.05)
    assert fp["frequency_Hz"] == pytest.approx(5.0, rel=0.01)


def test_sensor_nuisance_of_an_overflowing_residual_is_still_bounded():
    """A diverging candidate (output_error from a far start) can leave a finite residual
    whose square overflows: every edge of the bias/drift box then costs inf, and the
    projection must still return a point of the box (it returned None and stopped the
    output_error score table at 500 Hz, preload seed 5300)."""
    from panto_doe.discrepancy.fitting import _box_lsq

    tau = np.linspace(-0.5, 0.5, 50)
    a = np.column_stack([np.ones_like(tau), tau])
    bound = np.array([1.0, 0.5])
    with np.errstate(over="ignore"):
        coef = _box_lsq(a, np.full(tau.size, 1e200), bound)
    assert coef is not None and np.all(np.abs(coef) <= bound)
