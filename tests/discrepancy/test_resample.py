"""The force between samples (discrepancy/resample.py): band-limited and linear."""

from __future__ import annotations

import numpy as np
import pytest

from panto_doe.discrepancy.resample import (
    ATTENUATION_DB,
    BAND_FRACTION,
    HALF_WIDTH,
    upsample,
)


def _multisine(band: float, seed: int = 0):
    """Twelve random components below ``band`` × Nyquist (time in samples) and Σ|a|."""
    rng = np.random.default_rng(seed)
    f = rng.uniform(0.02, band, 12) * 0.5
    a = rng.uniform(0.5, 1.0, 12)
    phase = rng.uniform(0.0, 2.0 * np.pi, 12)

    def signal(t: np.ndarray) -> np.ndarray:
        return (a[:, None] * np.cos(2.0 * np.pi * f[:, None] * t[None, :] + phase[:, None])).sum(0)

    return signal, float(a.sum())


@pytest.mark.parametrize("factor", [3, 8, 16])
def test_bandlimited_reconstruction_within_the_window_bound(factor: int) -> None:
    """Components below 0.75 of Nyquist (inside the window's pass band, BAND_FRACTION =
    0.80): away from the ends each reconstructed point is within n δ Σ|a| of the signal —
    δ = 10^(−A/20) the Kaiser window's ripple, the pass band's ripple plus n − 1 images
    each at most δ. The samples themselves are kept exactly."""
    assert BAND_FRACTION > 0.75
    signal, amplitude = _multisine(0.75)
    t = np.arange(1000.0)
    fine_t = np.arange((t.size - 1) * factor + 1) / factor
    fine = upsample(signal(t), factor, "bandlimited")
    err = np.abs(fine - signal(fine_t))
    inner = slice(HALF_WIDTH * factor, -HALF_WIDTH * factor)
    assert err[inner].max() <= factor * 10 ** (-ATTENUATION_DB / 20) * amplitude
    np.testing.assert_array_equal(fine[::factor], signal(t))
    linear = np.abs(upsample(signal(t), factor, "linear") - signal(fine_t))
    # the ends (point reflection of the record): never worse than the linear hold it replaces
    assert err.max() < linear.max()


def test_linear_is_the_straight_line_between_samples() -> None:
    u = np.random.default_rng(1).normal(size=50)
    fine = upsample(u, 4, "linear")
    np.testing.assert_allclose(fine, np.interp(np.arange(197) / 4, np.arange(50), u), atol=1e-14)


def test_bandlimited_keeps_a_constant_so_a_bias_can_be_removed_after_it() -> None:
    """Every phase's weights sum to one: upsample(u − b) = upsample(u) − b (the output_error
    model subtracts the fitted force bias from the reconstructed force)."""
    signal, _ = _multisine(0.6, seed=2)
    u = signal(np.arange(300.0))
    np.testing.assert_allclose(
        upsample(u - 0.7, 5, "bandlimited"), upsample(u, 5, "bandlimited") - 0.7, atol=1e-12
    )


def test_unknown_interpolation_is_refused() -> None:
    with pytest.raises(ValueError, match="bandlimited"):
        upsample(np.zeros(4), 2, "cubic")
