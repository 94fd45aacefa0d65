"""Residual fingerprints and fit seeds derived from them .

- free decay: equilibrium offset, envelope decay (linear → Coulomb friction, exponential →
  viscous; Den Hartog's classic criterion), amplitude-dependent frequency, dominant
  frequency of the residual against the measured one;
- force–displacement: hysteresis area and half-gap between loading and unloading branches,
  slopes below and above the kink, kink position;
- every kind: residual mean, RMS, dominant residual frequency.

References
----------
J. P. Den Hartog, "Forced vibrations with combined Coulomb and viscous friction",
Trans. ASME 53 (1931) 107–115 (linear envelope under Coulomb friction).
"""

from __future__ import annotations

import numpy as np


def dominant_frequency_hz(t: np.ndarray, x: np.ndarray) -> float:
    """Frequency of the largest Hann-windowed periodogram peak of x (mean removed) [Hz]."""
    x = np.asarray(x, float) - np.mean(x)
    if x.size < 8 or not np.any(x):
        return 0.0
    dt = float(np.median(np.diff(t)))
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size)))
    freqs = np.fft.rfftfreq(x.size, dt)
    return float(freqs[1 + np.argmax(spec[1:])])


def decay_extrema(t: np.ndarray, y: np.ndarray, sigma: float):
    """Equilibrium and the extrema of a free decay (peaks beyond 5σ of the equilibrium)."""
    tail = y[int(0.8 * y.size) :]
    z_eq = float(np.median(tail))
    dev = y - z_eq
    idx = [
        i
        for i in range(1, y.size - 1)
        if abs(dev[i]) > 5 * sigma
        and abs(dev[i]) >= abs(dev[i - 1])
        and abs(dev[i]) >= abs(dev[i + 1])
        and np.sign(dev[i]) != 0
    ]
    keep = []
    for i in idx:  # one extremum per half cycle: merge neighbours of the same sign
        if keep and np.sign(dev[keep[-1]]) == np.sign(dev[i]):
            if abs(dev[i]) > abs(dev[keep[-1]]):
                keep[-1] = i
        else:
            keep.append(i)
    return z_eq, np.array(keep, int)


def free_decay_fingerprint(t: np.ndarray, y: np.ndarray, sigma: float) -> dict[str, float]:
    """Envelope, frequency and offset features of a measured free decay."""
    z_eq, ext = decay_extrema(t, y, sigma)
    out: dict[str, float] = {"equilibrium_m": z_eq, "n_half_cycles": float(ext.size)}
    if ext.size >= 4:
        amp = np.abs(y[ext] - z_eq)
        te = t[ext]
        lin = np.polyfit(te, amp, 1)
        expo = np.polyfit(te, np.log(amp), 1)
        res_lin = np.sum((amp - np.polyval(lin, te)) ** 2)
        res_exp = np.sum((amp - np.exp(np.polyval(expo, te))) ** 2)
        half = np.diff(te)
        freq = 0.5 / half
        amp_mid = 0.5 * (amp[1:] + amp[:-1])
        slope = np.polyfit(amp_mid, freq, 1)[0] if amp_mid.size >= 3 else 0.0
        out.update(
            {
                "envelope": "linear" if res_lin < res_exp else "exponential",
                "envelope_linear_rate_m_per_s": float(-lin[0]),
                "envelope_exponential_rate_per_s": float(-expo[0]),
                "frequency_Hz": float(np.median(freq)),
                "frequency_amplitude_slope_Hz_per_m": float(slope),
                "first_amplitude_m": float(amp[0]),
            }
        )
    else:
        out.update({"envelope": "none", "frequency_Hz": dominant_frequency_hz(t, y)})
    return out


def force_displacement_fingerprint(z: np.ndarray, v: np.ndarray, f: np.ndarray) -> dict[str, float]:
    """Hysteresis and slope features of a measured force–displacement loop."""
    load, unload = v > 0, v < 0
    out: dict[str, float] = {"loop_area_J": float(-np.trapezoid(f, z))}
    if load.sum() > 10 and unload.sum() > 10:
        grid = np.linspace(np.percentile(z, 20), np.percentile(z, 80), 25)
        up = np.interp(grid, *_sorted(z[load], f[load]))
        down = np.interp(grid, *_sorted(z[unload], f[unload]))
        out["half_gap_N"] = float(np.median(up - down) / 2)
    zl, fl = _sorted(z[load], f[load]) if load.sum() > 10 else _sorted(z, f)
    n = zl.size
    lo = slice(0, max(n // 3, 2))
    hi = slice(max(2 * n // 3, 0), n)
    out["slope_low_N_per_m"] = float(np.polyfit(zl[lo], fl[lo], 1)[0])
    out["slope_high_N_per_m"] = float(np.polyfit(zl[hi], fl[hi], 1)[0])
    out["intercept_N"] = float(np.polyval(np.polyfit(zl[lo], fl[lo], 1), 0.0))
    zu, first = np.unique(zl, return_index=True)  # z held at the top stop repeats
    if zu.size > 30:
        sm = np.convolve(fl[first], np.ones(9) / 9, mode="same")
        curv = np.gradient(np.gradient(sm, zu), zu)
        inner = slice(zu.size // 10, zu.size - zu.size // 10)
        out["kink_m"] = float(zu[inner][np.argmax(curv[inner])])
    return out


def _sorted(x: np.ndarray, y: np.ndarray):
    order = np.argsort(x)
    return x[order], y[order]


def residual_fingerprint(t: np.ndarray, residual: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """Mean, RMS (absolute and normalised by the measured range) and dominant frequency."""
    rng = max(float(np.ptp(y)), 1e-12)
    return {
        "mean": float(np.mean(residual)),
        "rms": float(np.sqrt(np.mean(residual**2))),
        "nrmse": float(np.sqrt(np.mean(residual**2)) / rng),
        "dominant_frequency_Hz": dominant_frequency_hz(t, residual),
    }
