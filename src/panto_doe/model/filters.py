"""Signal processing of time series: the statistics' low-pass filter.

EN 50318 evaluates the contact force in the 0–20 Hz band. :func:`lowpass` applies a
zero-phase 4th-order Butterworth low-pass (the 2nd-order design run forward and backward, so
no phase lag shifts the extremes) at the given corner, as ``scipy.signal.sosfiltfilt`` does
with its defaults (odd extension of 9 samples at each end, each pass started in the steady
state of its first sample) — written out here, since every run's statistics read it and
``scipy.signal`` is slow to import in each process (tests/model/test_filters.py
checks it against scipy).
"""

from __future__ import annotations

import math

import numpy as np

#: Samples of odd extension at each end: scipy's default for one second-order section,
#: 3 · (2 · sections + 1).
PAD_SAMPLES = 3 * (2 * 1 + 1)


def butterworth2(corner_hz: float, sample_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of the 2nd-order Butterworth low-pass by the bilinear transform, the corner
    pre-warped (the design of ``scipy.signal.butter(2, ...)``), ``a[0] = 1``."""
    k = math.tan(math.pi * corner_hz / sample_hz)
    norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    a = np.array([1.0, 2.0 * (k * k - 1.0) * norm, (1.0 - math.sqrt(2.0) * k + k * k) * norm])
    return np.array([b0, 2.0 * b0, b0]), a


def _biquad(b: np.ndarray, a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """One pass of the section (direct form II transposed) started in the steady state of
    ``x[0]`` (``scipy.signal.lfilter_zi`` scaled by it)."""
    gain = float(np.sum(b) / np.sum(a))  # the output of a constant input, per unit
    z2 = b[2] - a[2] * gain
    z1 = b[1] - a[1] * gain + z2
    s1, s2 = z1 * x[0], z2 * x[0]
    b0, b1, b2, a1, a2 = float(b[0]), float(b[1]), float(b[2]), float(a[1]), float(a[2])
    out = np.empty_like(x)
    for i, xi in enumerate(x.tolist()):
        yi = b0 * xi + s1
        s1 = b1 * xi - a1 * yi + s2
        s2 = b2 * xi - a2 * yi
        out[i] = yi
    return out


def lowpass(time_s: np.ndarray, values: np.ndarray, corner_hz: float) -> np.ndarray:
    """Zero-phase Butterworth low-pass of ``values`` sampled at ``time_s`` (uniform steps)."""
    x = np.asarray(values, float)
    dt = float(np.median(np.diff(time_s)))
    sample_hz = 1.0 / dt
    if corner_hz >= 0.5 * sample_hz:
        return x
    if len(x) <= PAD_SAMPLES:
        raise ValueError(f"{len(x)} samples: the filter needs more than {PAD_SAMPLES}")
    b, a = butterworth2(corner_hz, sample_hz)
    n = PAD_SAMPLES
    ext = np.concatenate((2 * x[0] - x[n:0:-1], x, 2 * x[-1] - x[-2 : -n - 2 : -1]))
    forward = _biquad(b, a, ext)
    both = _biquad(b, a, forward[::-1])[::-1]
    return both[n:-n]
