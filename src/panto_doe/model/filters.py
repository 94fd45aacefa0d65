"""Signal processing of time series: the statistics' low-pass filter.

EN 50318 evaluates the contact force in the 0–20 Hz band. :func:`lowpass` applies a
zero-phase 4th-order Butterworth low-pass (scipy ``sosfiltfilt``: the 2nd-order design run
forward and backward, so no phase lag shifts the extremes) at the given corner.
"""

from __future__ import annotations

import numpy as np

FILTER_ORDER = 2  # per pass; forward + backward give 4th-order magnitude, zero phase


def lowpass(time_s: np.ndarray, values: np.ndarray, corner_hz: float) -> np.ndarray:
    """Zero-phase Butterworth low-pass of ``values`` sampled at ``time_s`` (uniform steps)."""
    from scipy.signal import butter, sosfiltfilt  # deferred: scipy.signal is ~0.8 s to import
    dt = float(np.median(np.diff(time_s)))
    nyquist_hz = 0.5 / dt
    if corner_hz >= nyquist_hz:
        return np.asarray(values, float)
    sos = butter(FILTER_ORDER, corner_hz / nyquist_hz, btype="low", output="sos")
    return sosfiltfilt(sos, np.asarray(values, float))
