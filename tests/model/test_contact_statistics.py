"""The contact-force statistics every study reports (``contact_statistics``,
``compute_metrics``) and the 0–20 Hz low-pass they are computed in (``model/filters.py``),
against signals whose statistics and filtered amplitudes are known by hand.

Claims guarded: σ is the population standard deviation, F_m ± 3σ uses exactly 3σ, max/min
are the extremes, the loss share is the fraction of samples at zero force; the filter is a
2nd-order Butterworth run forward and backward (|H|² of the 2nd-order design, zero phase)
with its corner where the caller says.

Expected numbers come from closed forms, not from the code under test:
- a sum of sines over whole periods on a uniform grid has mean F0 and variance Σ A²/2
  exactly (discrete orthogonality of the sampled sines);
- sin x + a sin 5x peaks at x = π/2 with 1 + a and dips at 3π/2 to −(1 + a) (both sines
  reach their extremes there);
- the digital Butterworth low-pass of order n (bilinear transform, prewarped corner) has
  |H(f)|² = 1 / (1 + (tan(π f / fs) / tan(π f_c / fs))^(2n)); filtered forward and
  backward the gain is |H|², the phase 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from panto_doe.model.filters import lowpass
from panto_doe.model.simulate import compute_metrics, contact_statistics

FS_HZ = 1000.0  # the model's sensor rate (run.output_period_s = 1e-3 s)
CORNER_HZ = 20.0  # the EN 50318 band, 0–20 Hz


def butterworth_gain(f_hz: float, order: int = 2, corner_hz: float = CORNER_HZ) -> float:
    """|H(f)|² of the digital order-``order`` Butterworth: the gain of the design applied
    forward and backward (textbook formula, bilinear transform with a prewarped corner)."""
    ratio = math.tan(math.pi * f_hz / FS_HZ) / math.tan(math.pi * corner_hz / FS_HZ)
    return 1.0 / (1.0 + ratio ** (2 * order))


def _grid(n: int, periods: int = 1) -> np.ndarray:
    """Phase x of n uniform samples over ``periods`` whole periods (endpoint excluded)."""
    return 2.0 * np.pi * periods * np.arange(n) / n


def test_sum_of_sines_statistics_are_exact() -> None:
    """F = F0 + A1 sin x + A2 sin 5x over one period: F_m = F0, σ = √((A1² + A2²)/2),
    max/min = F0 ± (A1 + A2), F_m ± 3σ from that σ, no contact loss."""
    f0, a1, a2 = 120.0, 30.0, 8.0
    x = _grid(4000)  # a multiple of 4: x = π/2 and 3π/2 are samples
    stats = contact_statistics(f0 + a1 * np.sin(x) + a2 * np.sin(5 * x))
    sigma = math.sqrt((a1**2 + a2**2) / 2.0)
    # rel 1e-12: the closed forms are exact; what is left is float rounding over 4000 terms
    assert stats["mean_N"] == pytest.approx(f0, rel=1e-12)
    assert stats["std_N"] == pytest.approx(sigma, rel=1e-12)
    assert stats["max_N"] == pytest.approx(f0 + a1 + a2, rel=1e-12)
    assert stats["min_N"] == pytest.approx(f0 - a1 - a2, rel=1e-12)
    assert stats["stat_max_N"] == pytest.approx(f0 + 3.0 * sigma, rel=1e-12)
    assert stats["stat_min_N"] == pytest.approx(f0 - 3.0 * sigma, rel=1e-12)
    assert stats["loss_share"] == 0.0  # the force never reaches 0 (min 82 N)


def test_loss_share_is_the_fraction_of_samples_at_zero_force() -> None:
    """F0 = A/2: F ≤ 0 where sin x ≤ −1/2, x in [7π/6, 11π/6], a third of the period; the
    force is clipped at 0 as the contact law does (a lost contact carries no force)."""
    n = 1000  # not a multiple of 12: the band's ends (7/12, 11/12 of n) fall between samples
    force = np.maximum(50.0 + 100.0 * np.sin(_grid(n)), 0.0)
    # abs 1/n: the sampled band holds 333 of the 1000 samples (floor(11n/12) − ceil(7n/12) + 1)
    assert contact_statistics(force)["loss_share"] == pytest.approx(1.0 / 3.0, abs=1.0 / n)


def _sine_through_filter(f_hz: float) -> tuple[float, float]:
    """Gain and phase [rad] of :func:`lowpass` at ``f_hz`` on a unit sine: least squares
    of sin and cos over the record's middle 8 s (whole periods), its first and last second
    left out (the filter's start-up decays as exp(−2π·20·0.71 t): e^-89 after 1 s)."""
    t = np.arange(int(10 * FS_HZ)) / FS_HZ
    out = lowpass(t, np.sin(2 * np.pi * f_hz * t), CORNER_HZ)
    middle = slice(int(FS_HZ), int(9 * FS_HZ))
    basis = np.column_stack([np.sin(2 * np.pi * f_hz * t), np.cos(2 * np.pi * f_hz * t)])
    (s, c), *_ = np.linalg.lstsq(basis[middle], out[middle], rcond=None)
    return math.hypot(s, c), math.atan2(c, s)


@pytest.mark.parametrize("f_hz", [5.0, 20.0, 40.0])
def test_lowpass_gain_is_the_zero_phase_2nd_order_butterworth(f_hz: float) -> None:
    """Gain |H|² at 5 Hz (0.996, the band passes), 20 Hz (1/2: the corner) and 40 Hz (0.058).
    A corner 25 % high gives 0.998 / 0.71 / 0.131 (+42 % at 20 Hz), an order halved
    0.941 / 0.5 / 0.199 (−5.5 % at 5 Hz, ×3.4 at 40 Hz)."""
    gain, phase = _sine_through_filter(f_hz)
    # rel 1e-6: the start-up transient is e^-89 of the signal in the fitted part
    assert gain == pytest.approx(butterworth_gain(f_hz), rel=1e-6)
    assert abs(phase) < 1e-6  # zero phase (forward + backward); same transient bound [rad]


def test_lowpass_40_hz_gain_is_the_analogue_butterworth_but_for_prewarping() -> None:
    """At 1 kHz sampling the prewarping moves the 40 Hz gain by 1.6 % from the analogue
    Butterworth 1 / (1 + (f/f_c)⁴) = 1/17: the digital filter is the analogue one."""
    gain, _ = _sine_through_filter(40.0)
    # rel 0.02: tan(π·40/1000) / tan(π·20/1000) = 2.008 instead of 2, so (2.008)⁴ = 16.27
    assert gain == pytest.approx(1.0 / 17.0, rel=0.02)


def _window_series(spans: int, span_m: float, speed_m_per_s: float) -> dict[str, np.ndarray]:
    """Position and two strip forces sampled at FS_HZ: position_m from 0 at ``speed``; the
    front strip 60 + 10 sin(2π·5 t) + 4 sin(2π·40 t), the rear 50 + 6 sin(2π·5 t)."""
    t = np.arange(int(spans * span_m / speed_m_per_s * FS_HZ)) / FS_HZ
    front = 60.0 + 10.0 * np.sin(2 * np.pi * 5 * t) + 4.0 * np.sin(2 * np.pi * 40 * t)
    rear = 50.0 + 6.0 * np.sin(2 * np.pi * 5 * t)
    return {
        "time_s": t,
        "position_m": speed_m_per_s * t,
        "contact_force_front_N": front,
        "contact_force_rear_N": rear,
        "contact_force_total_N": front + rear,
    }


@pytest.mark.parametrize("corner_hz", [0.0, CORNER_HZ])
def test_compute_metrics_on_the_window_raw_and_in_the_20_hz_band(corner_hz: float) -> None:
    """Spans of 50 m at 50 m/s: each span is 1 s, whole periods of 5 and 40 Hz, so over the
    window (spans 2..4, 2 s) σ² = Σ (gain·A)²/2 with the gain 1 (raw) or |H|² (20 Hz band);
    sum_std_N = σ_front + σ_rear, the total the statistics of the summed force."""
    ts = _window_series(spans=6, span_m=50.0, speed_m_per_s=50.0)
    metrics = compute_metrics(ts, 50.0, (2, 4), lowpass_hz=corner_hz)

    def gain(f_hz: float) -> float:
        return butterworth_gain(f_hz) if corner_hz else 1.0

    sigma_front = math.hypot(10.0 * gain(5), 4.0 * gain(40)) / math.sqrt(2.0)
    sigma_rear = 6.0 * gain(5) / math.sqrt(2.0)
    sigma_total = math.hypot(16.0 * gain(5), 4.0 * gain(40)) / math.sqrt(2.0)
    # rel 1e-9: closed forms over whole periods; the filter's start-up is 2 s away (e^-178)
    assert metrics["front"]["std_N"] == pytest.approx(sigma_front, rel=1e-9)
    assert metrics["rear"]["std_N"] == pytest.approx(sigma_rear, rel=1e-9)
    assert metrics["total"]["std_N"] == pytest.approx(sigma_total, rel=1e-9)
    assert metrics["sum_std_N"] == pytest.approx(sigma_front + sigma_rear, rel=1e-9)
    assert metrics["front"]["mean_N"] == pytest.approx(60.0, rel=1e-9)  # the filter passes DC
    assert metrics["total"]["stat_min_N"] == pytest.approx(110.0 - 3 * sigma_total, rel=1e-9)
    # the rear's 5 Hz peaks (t = 2.05 s + k/5 s) are samples; zero phase keeps them there
    assert metrics["rear"]["max_N"] == pytest.approx(50.0 + 6.0 * gain(5), rel=1e-9)


def test_compute_metrics_reads_only_the_window() -> None:
    """A force step outside the window (spans 0–1 and 4–5 at 500 N) changes nothing."""
    ts = _window_series(spans=6, span_m=50.0, speed_m_per_s=50.0)
    inside = compute_metrics(ts, 50.0, (2, 4))
    outside = (ts["position_m"] < 100.0) | (ts["position_m"] >= 200.0)
    for key in ("front", "rear", "total"):
        ts[f"contact_force_{key}_N"] = np.where(outside, 500.0, ts[f"contact_force_{key}_N"])
    assert compute_metrics(ts, 50.0, (2, 4)) == inside
