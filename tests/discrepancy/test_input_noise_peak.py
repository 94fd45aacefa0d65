"""The spectral-peak rule where the model is driven by a measured, noisy input (issue 13).

A mass–spring–damper (m 2 kg, K 2000 N/m, C 20 Ns/m: 5.0 Hz, ζ 0.05, the driven score
table's base system) sampled at 50 Hz: the response to the force sensor's white noise
peaks at the resonance whatever the model, and the rule must allow exactly that peak.
"""

from __future__ import annotations

import numpy as np
import pytest

from panto_doe.discrepancy.driven import noise_std_above_band
from panto_doe.discrepancy.fitting import noise_std
from panto_doe.discrepancy.plausibility import structure_at_dominant_frequency

FS, DURATION = 50.0, 20.0
T = np.arange(0.0, DURATION, 1.0 / FS)
M, K, C = 2.0, 2000.0, 20.0
F0 = np.sqrt(K / M) / (2 * np.pi)
SIGMA_U, SIGMA_X = 1.0, 1e-4  # N, m: the score table's force and position noise


def _through_model(du: np.ndarray) -> np.ndarray:
    """Steady response of the linear model to a force sequence (its frequency response,
    circular: a periodic record, no start-up transient)."""
    w = 2 * np.pi * np.fft.rfftfreq(du.size, 1.0 / FS)
    return np.fft.irfft(np.fft.rfft(du) / (K - M * w**2 + 1j * C * w), du.size)


def _residuals(seed: int) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """(residual of the right model: position noise plus the response to the force noise;
    the base model's: the same plus a constant offset, a preload's misfit at 0 Hz;
    (δu, δy) of another noise draw, as Problem.input_noise hands it)."""
    rng = np.random.default_rng(seed)
    right = rng.normal(0.0, SIGMA_X, T.size) - _through_model(rng.normal(0.0, SIGMA_U, T.size))
    du = rng.normal(0.0, SIGMA_U, T.size)
    return right, right + 2e-3, (du, _through_model(du))


MEASURED = np.sin(2 * np.pi * F0 * T)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_input_noise_response_alone_is_allowed(seed: int) -> None:
    right, base, response = _residuals(seed)
    # without the allowance the right model is held back (the miss of the 50 Hz table)
    assert "not white" in structure_at_dominant_frequency(T, right, MEASURED, base)
    assert structure_at_dominant_frequency(T, right, MEASURED, base, input_response=response) == ""


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_missing_effect_at_the_resonance_still_objects(seed: int) -> None:
    """A leftover sinusoid at f0 of half the amplitude of the base residual's there: the
    input noise's peak does not hide it."""
    right, _, response = _residuals(seed)
    missing = 2e-3 * np.sin(2 * np.pi * F0 * T + 0.3)
    base, left = right + missing, right + 0.5 * missing
    why = structure_at_dominant_frequency(T, left, MEASURED, base, input_response=response)
    assert "of the base model's residual there" in why
    assert "the input's noise is expected" in why


def _multisine(t: np.ndarray, f_hi: float, rng: np.random.Generator) -> np.ndarray:
    freqs = np.geomspace(0.5, f_hi, 40)
    phases = rng.uniform(0, 2 * np.pi, 40)
    return (np.sqrt(2.0 / 40) * 50.0 * np.cos(2 * np.pi * np.outer(t, freqs) + phases)).sum(1)


def test_force_noise_level_is_read_above_the_force_band() -> None:
    """A 0.5–15 Hz multisine of 50 N RMS with 1 N white noise at 50 Hz, 200 s (≈ 1700
    ordinates above the band): within 10 % (the median of n exponential ordinates scatters
    by 2.9/√n in power, 3.5 % in the level at n = 1700: 10 % is three of those). Fourth
    differences read the signal there, several times the level."""
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 200.0, 1.0 / FS)
    u = _multisine(t, 15.0, rng) + rng.normal(0.0, 1.0, t.size)
    assert noise_std_above_band(u, 1.0 / FS) == pytest.approx(1.0, rel=0.1)
    assert noise_std(u) > 3.0
    # a force whose band reaches the Nyquist frequency leaves nothing above it
    broadband = _multisine(t, 24.9, rng) + rng.normal(0.0, 1.0, t.size)
    assert noise_std_above_band(broadband, 1.0 / FS) is None
