"""The statistics' low-pass written out in numpy is scipy's ``sosfiltfilt`` of
``butter(2, ...)`` with its defaults (the filter every run's statistics read)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from panto_doe.model.filters import lowpass


@pytest.mark.parametrize("corner_hz", [5.0, 20.0, 150.0])
@pytest.mark.parametrize("sample_hz", [500.0, 1000.0])
def test_lowpass_is_scipy_sosfiltfilt(corner_hz: float, sample_hz: float) -> None:
    rng = np.random.default_rng(7)
    time_s = np.arange(3000) / sample_hz
    force = 120 + 30 * np.sin(2 * np.pi * 3.1 * time_s) + 8 * rng.standard_normal(time_s.size)
    sos = butter(2, corner_hz / (0.5 * sample_hz), btype="low", output="sos")
    expected = sosfiltfilt(sos, force)
    # the same arithmetic in another order: equal to a few ulps of the 120 N level
    assert lowpass(time_s, force, corner_hz) == pytest.approx(expected, rel=0, abs=1e-10)


def test_a_corner_at_or_above_nyquist_leaves_the_series() -> None:
    time_s = np.arange(100) * 1e-3
    force = np.cos(time_s)
    assert np.array_equal(lowpass(time_s, force, 500.0), force)
