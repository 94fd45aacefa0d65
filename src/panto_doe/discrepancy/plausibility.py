"""Checks before a physical effect is named: plausible values, white residual.

Rules, each with its reason:

- **End stop engaged where the record goes.** A fitted stop at S is a kink: the record must
  reach beyond S + 5σ̂ and stay below S − 5σ̂ (5σ̂: the level at which fingerprints.py counts
  an extremum as signal) with at least :data:`MIN_SIDE_SAMPLES` samples each side. A stop
  the record never passes acts on nothing; one passed everywhere is a changed stiffness
  plus a constant force, not a stop.
- **Quadratic damping comparable to the viscous one.** At the record's largest velocity
  ``c2 |v|max`` must not exceed the viscous C by more than :data:`MAX_QUADRATIC_RATIO`
  (two orders of magnitude): a c2 that dwarfs C would change the decay from exponential to
  hyperbolic and a measured envelope shows that directly — a fit that needs it is using
  c2 to mimic something else (a sensor's phase lag damps an oscillation too).
- **A Stribeck curve the record sees fall.** The Stribeck velocity v_S must be at most half
  the record's largest speed (:data:`MIN_STRIBECK_FALL`): the excess exp(−(ż/v_S)²) then
  falls below 2 % within the record. A v_S the record never outruns makes the term a
  constant friction at every speed it has — Coulomb friction under another name, not
  breakaway friction.
- **White residual at the dominant frequency.** A spectral peak ratio: the mean periodogram
  ordinate of the residual in a band of ±:data:`BAND_SHARE` around the record's dominant
  frequency f0, against the mean over its neighbourhood (f0/2 … 2 f0 outside the band). The
  reference is local because residual noise need not be white over the whole spectrum (the
  inverse-dynamics filter, the smoothing of an imposed displacement colour it) but is smooth
  across an octave. With no structure at f0 the ratio of the two means of b and r
  exponential ordinates is F(2b, 2r)-distributed; the threshold is its 1 − :data:`WHITE_ALPHA`
  quantile (one false alarm in a thousand residuals without a peak). A significant peak
  alone is not an objection: a long record resolves model-form differences of a few per
  cent (regularised against exact sticking, a real circuit against its idealisation), and
  these sit at the resonance. The check asks what the search asks of the whole gap (the
  80 % rule) at the dominant frequency: the candidate objects when it leaves more than
  ``max_left`` of the base model's residual there (the peak's excess band power over the
  neighbourhood against the base residual's band power, compared as amplitudes) — the
  closure then happened elsewhere. Where the model is driven by a measured input
  (output_error) the input's noise passes through the model and peaks at the resonance
  whatever the model: at 50 Hz on the driven generator's records it kept 23–87 % of the
  base residual there with the hidden effect fitted to its true value. The peak the input
  noise is expected to put there is then allowed (``input_response``): the model's
  response δy to a realisation δu of the input's noise at its estimated level gives the
  expected band power ``E_band = mean_band|δY|² · n·mean(δu²) / mean_band|δU|²`` (the
  realisation's own band power divided out: for a linear model it is ``n σ_u² |H|²``
  averaged over the band, whatever the draw) and likewise ``E_near``; the reference of the
  band becomes the neighbourhood level plus ``E_band − E_near``, and only an excess beyond
  it objects (the F threshold is then conservative: part of the reference is computed, not
  estimated from ordinates).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.signal import savgol_filter
from scipy.stats import f as f_dist

from panto_doe.discrepancy.fingerprints import dominant_frequency_hz
from panto_doe.discrepancy.fitting import noise_std
from panto_doe.discrepancy.stribeck import EXCESS as STRIBECK_EXCESS
from panto_doe.discrepancy.stribeck import VELOCITY as STRIBECK_VELOCITY

MIN_SIDE_SAMPLES = 20
ENGAGE_SIGMAS = 5.0
MAX_QUADRATIC_RATIO = 100.0
MIN_STRIBECK_FALL = 2.0  # the record's largest speed over v_S (exp(-4) < 2 %)
BAND_SHARE = 0.1
WHITE_ALPHA = 1e-3


def _end_stop(values: dict[str, float], position: np.ndarray, sigma: float) -> str:
    if "end_stop_distance_m" not in values or values.get("end_stop_stiffness_N_per_m") == 0.0:
        return ""
    s = values["end_stop_distance_m"]
    beyond = int(np.sum(position > s + ENGAGE_SIGMAS * sigma))
    below = int(np.sum(position < s - ENGAGE_SIGMAS * sigma))
    if min(beyond, below) >= MIN_SIDE_SAMPLES:
        return ""
    return (
        f"end stop at S = {s:.4g} m: the record has {beyond} samples beyond S + 5σ̂ and "
        f"{below} below S − 5σ̂ (a stop needs {MIN_SIDE_SAMPLES} on each side)"
    )


def _quadratic(values: dict[str, float], base: dict[str, float], v_max: float) -> str:
    c2 = values.get("quadratic_damping_Ns2_per_m2", 0.0)
    c = values.get("viscous_damping_Ns_per_m", base.get("viscous_damping_Ns_per_m", 0.0))
    if c2 <= 0.0 or c <= 0.0 or c2 * v_max <= MAX_QUADRATIC_RATIO * c:
        return ""
    return (
        f"quadratic damping c2 = {c2:.4g} gives {c2 * v_max / c:.3g} × the viscous C = "
        f"{c:.4g} at the record's {v_max:.3g} m/s (allowed {MAX_QUADRATIC_RATIO:g} ×)"
    )


def _stribeck(values: dict[str, float], v_max: float) -> str:
    v_s = values.get(STRIBECK_VELOCITY, 0.0)
    if values.get(STRIBECK_EXCESS, 0.0) <= 0.0 or v_s * MIN_STRIBECK_FALL <= v_max:
        return ""
    return (
        f"Stribeck velocity {v_s:.3g} m/s against the record's largest speed {v_max:.3g} m/s: "
        f"the curve does not fall within the record (needs v_S ≤ 1/{MIN_STRIBECK_FALL:g} of "
        "it), the term is a constant friction there"
    )


def mechanism_checks(
    time_s: np.ndarray, position: np.ndarray, base: dict[str, float]
) -> Callable[[dict[str, float]], str]:
    """Plausibility of fitted values on a measured ``position`` record.

    σ̂ from fourth differences (fitting.noise_std); the largest speed from a cubic
    Savitzky–Golay derivative over 2 % of the record (at least 7 samples), which smooths
    the noise without flattening the record's motion.
    """
    position = np.asarray(position, float)
    sigma = noise_std(position)
    window = max(7, int(0.02 * position.size) | 1)
    dt = float(np.median(np.diff(time_s)))
    v_max = float(np.max(np.abs(savgol_filter(position, window, 3, deriv=1, delta=dt))))

    def check(values: dict[str, float]) -> str:
        reasons = [
            _end_stop(values, position, sigma),
            _quadratic(values, base, v_max),
            _stribeck(values, v_max),
        ]
        return "; ".join(r for r in reasons if r)

    return check


def _bands(t: np.ndarray, size: int, f0: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(band, neighbourhood) masks of the rfft frequencies of ``size`` samples at f0, or
    None when the neighbourhood has fewer than two ordinates."""
    freqs = np.fft.rfftfreq(size, float(np.median(np.diff(t))))
    half = max(BAND_SHARE * f0, 1.5 * freqs[1])
    band = np.abs(freqs - f0) <= half
    near = (freqs >= 0.5 * f0) & (freqs <= 2.0 * f0) & ~band & (freqs > 0)
    return (band, near) if int(near.sum()) >= 2 else None


def _power(signal: np.ndarray) -> np.ndarray:
    """Periodogram ordinates |rfft|² of a signal less its mean."""
    s = np.asarray(signal, float)
    return np.abs(np.fft.rfft(s - np.mean(s))) ** 2


def input_noise_peak(
    t: np.ndarray, input_response: tuple[np.ndarray, np.ndarray], f0: float
) -> float:
    """Expected band power at f0 over the neighbourhood's of the response to input noise,
    ``E_band − E_near`` (module docstring), from ``(δu, δy)``: a realisation of the input's
    noise at every sample and the model's response to it."""
    du, dy = (np.asarray(a, float) for a in input_response)
    masks = _bands(t, du.size, f0)
    if masks is None or not np.any(du):
        return 0.0
    pu, py = _power(du), _power(dy)
    nominal = du.size * float(np.mean((du - du.mean()) ** 2))
    band, near = masks
    e_band = float(np.mean(py[band])) * nominal / max(float(np.mean(pu[band])), 1e-300)
    e_near = float(np.mean(py[near])) * nominal / max(float(np.mean(pu[near])), 1e-300)
    return e_band - e_near


def _peak(
    t: np.ndarray, residual: np.ndarray, f0: float, allowed: float = 0.0
) -> tuple[float, float, float, float]:
    """(band over reference power ratio, its F threshold, excess band power, band power) of
    a residual at f0 — the reference is the neighbourhood's mean plus ``allowed`` (the
    input noise's expected peak); (0, inf, 0, 0) when the record is too short to tell."""
    r = np.asarray(residual, float)
    masks = _bands(t, r.size, f0) if r.size >= 16 and np.any(r - np.mean(r)) else None
    if masks is None:
        return 0.0, np.inf, 0.0, 0.0
    band, near = masks
    power = _power(r)
    in_band = float(np.mean(power[band]))
    reference = max(float(np.mean(power[near])) + max(allowed, 0.0), 1e-300)
    threshold = float(f_dist.ppf(1.0 - WHITE_ALPHA, 2 * int(band.sum()), 2 * int(near.sum())))
    return in_band / reference, threshold, max(in_band - reference, 0.0), in_band


def structure_at_dominant_frequency(
    t: np.ndarray,
    residual: np.ndarray,
    measured: np.ndarray,
    base_residual: np.ndarray | None = None,
    max_left: float = 0.2,
    input_response: tuple[np.ndarray, np.ndarray] | None = None,
) -> str:
    """Why a residual keeps structure at the measured record's dominant frequency, or "".

    With ``base_residual`` (the base model's), a significant peak objects only when its
    excess amplitude is more than ``max_left`` of the base residual's amplitude there.
    With ``input_response`` (``(δu, δy)``, :func:`input_noise_peak`) the peak the measured
    input's noise is expected to leave there is allowed.
    """
    f0 = dominant_frequency_hz(t, measured)
    if f0 <= 0.0:
        return ""
    allowed = input_noise_peak(t, input_response, f0) if input_response is not None else 0.0
    ratio, threshold, excess, _ = _peak(t, residual, f0, allowed)
    if ratio <= threshold:
        return ""
    left = ""
    if base_residual is not None:
        base_power = _peak(t, base_residual, f0)[3]
        share = np.sqrt(excess / base_power) if base_power > 0 else np.inf
        if share <= max_left:
            return ""
        left = f", {share:.0%} of the base model's residual there (at most {max_left:.0%})"
    reference = "that of the neighbouring octave"
    if input_response is not None:
        reference += " plus the peak the input's noise is expected to leave there"
    return (
        f"the residual is not white at the dominant frequency {f0:.4g} Hz: its power there is "
        f"{ratio:.3g} × {reference} (threshold {threshold:.3g}, false "
        f"alarm {WHITE_ALPHA:g} without a peak){left}"
    )
