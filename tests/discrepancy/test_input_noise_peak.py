"""The spectral-peak and closure rules where the model is driven by a measured, noisy input.

A mass–spring–damper (m 2 kg, K 2000 N/m, C 20 Ns/m: 5.0 Hz, ζ 0.05, the driven score
table's base system) sampled at 50 Hz: the response to the force sensor's white noise
peaks at the resonance whatever the model, and the peak rule must allow exactly that peak;
no model closes that response, and the closure rule (search rule 5) must not count it as
gap left unclosed.
"""

from __future__ import annotations

import numpy as np
import pytest

from panto_doe.discrepancy.driven.spectra import noise_std_above_band
from panto_doe.discrepancy.effects import Effect, ParamSpec
from panto_doe.discrepancy.fitting import Problem, evaluate, noise_std
from panto_doe.discrepancy.plausibility import structure_at_dominant_frequency
from panto_doe.discrepancy.search import MIN_SYSTEMATIC_CLOSURE, _closure, _named_closure, search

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


#: the position of the driven model without its missing constant (a preload's misfit)
SIGNAL = 0.05 * np.sin(2 * np.pi * F0 * T)
OFFSET = Effect(
    "offset",
    ("toy",),
    (ParamSpec("offset_m", -1.0, 1.0, 1e-3, (-1.0, 1.0), "toy"),),
    "a constant position offset",
)


def _offset_problem(seed: int, leftover: float, with_input_noise: bool) -> Problem:
    """A record of SIGNAL + a constant 3 × the RMS of the force noise's response (the plain
    closure share of the right model is then ≈ 1 − 1/√10 = 68 %, below the 80 % rule, as
    on the 500 Hz preload record 5300: 77 %) + position noise + that response; plus, when
    ``leftover`` > 0, a sine off the resonance (1.7 f0) of RMS ``leftover`` × the constant,
    which the offset model cannot fit. The position noise level is given, not estimated."""
    right, _, response = _residuals(seed)
    offset = 3.0 * float(np.sqrt(np.mean(response[1] ** 2)))
    extra = leftover * offset * np.sqrt(2.0) * np.sin(2 * np.pi * 1.7 * F0 * T + 0.4)
    return Problem(
        kind="toy",
        base={"offset_m": 0.0},
        t=T,
        y=SIGNAL + offset + right + extra,
        channel=np.zeros(T.size, int),
        predict=lambda v: SIGNAL + v["offset_m"],
        bias_fraction=0.0,
        drift_fraction=0.0,
        sigma=np.array([SIGMA_X]),
        measured_input=True,
        input_noise=(lambda values: response) if with_input_noise else None,
    )


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_closure_counts_no_input_noise_response_as_gap(seed: int) -> None:
    """The right model leaves only the force noise's response: unexplained by the plain
    80 % rule, named once that response is not counted as gap."""
    plain = search(_offset_problem(seed, 0.0, False), (OFFSET,), lambda e: [], ())
    assert plain.verdict == "unexplained"
    assert plain.systematic_closure < MIN_SYSTEMATIC_CLOSURE
    out = search(_offset_problem(seed, 0.0, True), (OFFSET,), lambda e: [], ())
    assert (out.verdict, out.chosen.name) == ("explained", "offset")
    assert out.systematic_closure >= MIN_SYSTEMATIC_CLOSURE
    assert "of the systematic gap a model could close" in out.notes[-1]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_real_leftover_still_fails_the_closure(seed: int) -> None:
    """A leftover of half the constant's RMS is 45 % of the gap a model could close in
    amplitude (closure ≈ 1 − √(0.25/1.25) = 55 %): still unexplained with the input noise
    removed, and the share with it removed is never below the plain one."""
    plain = search(_offset_problem(seed, 0.5, False), (OFFSET,), lambda e: [], ())
    out = search(_offset_problem(seed, 0.5, True), (OFFSET,), lambda e: [], ())
    assert out.verdict == "unexplained"
    assert plain.systematic_closure <= out.systematic_closure < MIN_SYSTEMATIC_CLOSURE


def test_no_gap_beyond_the_input_noise_keeps_the_plain_share() -> None:
    """When the input noise is expected to leave more than the base model's whole
    systematic residual, no model could close anything: the plain share stands."""
    problem = _offset_problem(1, 0.0, True)
    null = evaluate(problem, {}, 0)
    best = evaluate(problem, {"offset_m": float(np.mean(problem.y - SIGNAL))}, 1)
    du, dy = problem.input_noise({})
    assert _named_closure(problem, null, best, (du, 4.0 * dy)) == (
        _closure(problem, null, best),
        "",
    )
