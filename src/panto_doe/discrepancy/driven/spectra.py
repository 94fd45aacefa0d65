"""Spectra of a driven record: its 99 % bandwidth, the samples per period there, and the
white-noise level of a channel read above its band."""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy.fitting import noise_std

#: Output error: the force's noise is estimated from the periodogram ordinates this many
#: bins above its 99 % bandwidth (:func:`noise_std_above_band`; Hann leakage of a line
#: there −80 dB) — when there are at least MIN_NOISE_ORDINATES of them (the median of 32
#: exponential ordinates is within ±30 % of ln 2 × their mean at 90 %).
ABOVE_BAND_BINS = 16
MIN_NOISE_ORDINATES = 32


def bandwidth_hz(x: np.ndarray, dt: float) -> float:
    """The frequency below which 99 % of a record's power (less its mean) lies."""
    x = np.asarray(x, float) - np.mean(x)
    p = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    cum = np.cumsum(p[1:]) / max(np.sum(p[1:]), 1e-300)
    return float(f[1:][min(int(np.searchsorted(cum, 0.99)), cum.size - 1)])


def samples_per_period(x: np.ndarray, dt: float) -> float:
    """Samples per period at the frequency below which 99 % of the motion's power lies."""
    return float(1.0 / (max(bandwidth_hz(x, dt), 1e-12) * dt))


def noise_std_above_band(u: np.ndarray, dt: float) -> float | None:
    """White-noise level of a band-limited record from its spectrum above the band, or
    None when too little of the spectrum lies there.

    Hann-windowed periodogram; the ordinates more than :data:`ABOVE_BAND_BINS` bins above
    the 99 % bandwidth (:func:`bandwidth_hz`) and below the Nyquist frequency are noise
    alone (the window's leakage of a line is below −80 dB there); their median is ln 2
    times their mean σ² Σw² (exponential ordinates; the median ignores a stray line).
    Fourth differences (:func:`fitting.noise_std`) cannot be used on a coarse record: at
    3 samples per period of the band edge they pass the signal nearly as much as the noise.
    """
    u = np.asarray(u, float)
    w = np.hanning(u.size)
    power = np.abs(np.fft.rfft(w * (u - np.mean(u)))) ** 2
    first = int(np.ceil(bandwidth_hz(u, dt) * u.size * dt)) + ABOVE_BAND_BINS
    above = power[first:-1]
    if above.size < MIN_NOISE_ORDINATES:
        return None
    return float(np.sqrt(np.median(above) / np.log(2.0) / np.sum(w**2)))


def noise_level(s: np.ndarray, dt: float) -> tuple[float, str]:
    """White-noise level of a channel and how it was estimated: from the spectrum above the
    channel's band (:func:`noise_std_above_band`, which no in-band — e.g. velocity-
    correlated — systematic content reaches), else from fourth differences
    (:func:`fitting.noise_std`) when too little spectrum lies above the band."""
    above = noise_std_above_band(s, dt)
    if above is not None and above > 0.0:
        return above, "periodogram above the channel's 99 % bandwidth"
    return noise_std(s), "fourth differences (too little spectrum above the band)"
