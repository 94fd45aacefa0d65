"""Measurement-chain effects, plausibility rules and tolerances."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from generators.rig_generator import (
    Sensor,
    TrueRig,
    experiment_blocks,
    natural_frequency_hz,
    record,
)
from generators.synthetic import Scenario, write_experiment

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.effects import LIBRARY, category
from panto_doe.discrepancy.fitting import evaluate, fit
from panto_doe.discrepancy.measurement import (
    DELAY,
    GAIN,
    LOWPASS,
    LOWPASS2,
    LOWPASS2_DAMPING,
    apply_chain,
    measurement_effects,
)
from panto_doe.discrepancy.plausibility import (
    mechanism_checks,
    structure_at_dominant_frequency,
)
from panto_doe.discrepancy.rig_problem import rig_problem
from panto_doe.discrepancy.search import _starts, _structured_gap, noise_resolution, systematic
from panto_doe.discrepancy.workflow import diagnose
from panto_doe.errors import InputError

T = np.arange(0.0, 2.0, 1e-3)
CHANNEL = np.zeros(T.size, int)


def test_first_order_lowpass_matches_the_exact_ramp_response():
    """Input a ramp from rest: the lag's exact output is t − τ (1 − e^(−t/τ)); the
    first-order hold is exact for an input linear between samples, so only rounding is
    left (10⁻⁹ of the ramp's range)."""
    tau = 0.05
    out = apply_chain({LOWPASS: tau}, T, T.copy(), CHANNEL)
    exact = T - tau * (1.0 - np.exp(-T / tau))
    assert np.max(np.abs(out - exact)) < 1e-9 * np.ptp(T)


def test_second_order_lowpass_has_unit_dc_gain_and_its_corner():
    """A sine at the corner of the Butterworth low-pass leaves with gain 1/√2 (after the
    start transient, ten time constants); a constant passes unchanged."""
    tau = 1.0 / (2 * np.pi * 5.0)
    sine = np.sin(2 * np.pi * 5.0 * T)
    out = apply_chain({LOWPASS2: tau}, T, sine, CHANNEL)
    steady = T > 10 * tau
    # amplitude from the projection on the sine and cosine: 2 % covers the discretisation
    # of a 5 Hz sine at 1 kHz (first-order hold error ∝ (ω dt)²) and the window's ends
    a = 2 * np.mean(out[steady] * np.sin(2 * np.pi * 5.0 * T[steady]))
    b = 2 * np.mean(out[steady] * np.cos(2 * np.pi * 5.0 * T[steady]))
    assert np.hypot(a, b) == pytest.approx(1 / np.sqrt(2), rel=0.02)
    assert np.allclose(apply_chain({LOWPASS2: tau}, T, np.full(T.size, 3.0), CHANNEL), 3.0)


@pytest.mark.parametrize("tau", [5.7e-24, 1e-300])
def test_lowpass_at_a_vanishing_time_constant_is_the_identity(tau):
    """The fit's lower bound τ = 0 is approached (5.7e-24 s: the second-order fit on a
    generator record with drifting stiffness, where 1/τ² overflowed the filter's
    discretisation); the output is finite and the input to 1e-9 of its amplitude."""
    sine = np.sin(2 * np.pi * 5.0 * T)
    for values in ({LOWPASS: tau}, {LOWPASS2: tau, LOWPASS2_DAMPING: 0.2}):
        assert np.max(np.abs(apply_chain(values, T, sine, CHANNEL) - sine)) < 1e-9


def test_delay_and_gain_act_per_channel():
    y = np.concatenate([T, 2 * T])
    t = np.concatenate([T, T])
    ch = np.repeat([0, 1], T.size)
    out = apply_chain({DELAY: 0.1, GAIN: 2.0}, t, y, ch)
    late = T > 0.1
    assert np.allclose(out[: T.size][late], 2.0 * (T[late] - 0.1))
    assert np.allclose(out[T.size :][late], 4.0 * (T[late] - 0.1))


def test_measurement_effects_declare_their_category():
    for eff in measurement_effects(("free_decay",), 0.2):
        assert category(eff, {}) == "measurement"
    drift = {e.name for e in LIBRARY if category(e, {}) == "parameter_drift"}
    assert {"stiffness", "viscous_damping", "preload"} <= drift


def test_end_stop_must_be_passed_on_both_sides():
    t = np.arange(0.0, 1.0, 1e-3)
    z = 0.01 + 0.01 * np.sin(2 * np.pi * 3 * t)  # 0 … 20 mm
    check = mechanism_checks(t, z, {"viscous_damping_Ns_per_m": 2.6})
    inside = {"end_stop_distance_m": 0.015, "end_stop_stiffness_N_per_m": 5000.0}
    assert check(inside) == ""
    assert "beyond S" in check({**inside, "end_stop_distance_m": 0.03})  # never reached
    assert "beyond S" in check({**inside, "end_stop_distance_m": -0.005})  # passed always


def test_quadratic_damping_far_above_the_viscous_is_implausible():
    t = np.arange(0.0, 1.0, 1e-3)
    z = 0.01 * np.sin(2 * np.pi * 5 * t)  # |v|max ≈ 0.31 m/s
    check = mechanism_checks(t, z, {"viscous_damping_Ns_per_m": 2.6})
    assert check({"quadratic_damping_Ns2_per_m2": 20.0}) == ""  # 2.4 × C
    assert "viscous" in check({"quadratic_damping_Ns2_per_m2": 2000.0})  # 240 × C


def test_peak_at_the_dominant_frequency_is_structure():
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 4.0, 2e-3)
    measured = np.sin(2 * np.pi * 5 * t)
    white = rng.normal(0.0, 0.01, t.size)
    assert structure_at_dominant_frequency(t, white, measured) == ""
    left = white + 0.01 * np.sin(2 * np.pi * 5 * t + 0.3)
    assert "not white" in structure_at_dominant_frequency(t, left, measured)


def _experiment(tmp_path, y, t, **extra):
    pd.DataFrame({"time_s": t, "displacement_m": y}).to_csv(tmp_path / "m.csv", index=False)
    doc = {"kind": "free_decay", "data": "m.csv", **experiment_blocks(), **extra}
    (tmp_path / "e.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "e.yaml"


@pytest.mark.parametrize(
    ("tolerance", "message"),
    [
        ({"preload_n": 0.1}, "unknown"),
        ({"preload_N": 0.0}, "out of range"),
        ({"preload_N": "x"}, "finite number"),
    ],
)
def test_tolerance_is_validated(tmp_path, tolerance, message):
    t, y = record(TrueRig(), Sensor(), np.random.default_rng(1), duration_s=0.5)
    with pytest.raises(InputError, match=message) as info:
        load_experiment(_experiment(tmp_path, y, t, tolerance=tolerance))
    assert "tolerance" in str(info.value)


@pytest.mark.slow
def test_sensor_lowpass_from_the_independent_generator_is_named_the_sensor(tmp_path):
    """A first-order sensor with its corner at the rig's natural frequency (5.63 Hz),
    recorded by the independent generator: named the sensor, corner within 2 % (noise
    0.2 % of the range on 1500 samples resolves τ to a fraction of a per cent)."""
    corner = np.sqrt(1000.0 / 0.8) / (2 * np.pi)
    t, y = record(TrueRig(), Sensor("lag1", corner_hz=corner), np.random.default_rng(3))
    sensor = {"bias_fraction": 0.005, "drift_fraction": 0.005}
    outcome = diagnose(load_experiment(_experiment(tmp_path, y, t, sensor=sensor)))[1]
    assert outcome.verdict == "explained"
    assert outcome.chosen.category == "measurement"
    tau = outcome.chosen.result.values[LOWPASS]
    assert 1 / (2 * np.pi * tau) == pytest.approx(corner, rel=0.02)


@pytest.mark.parametrize("damping_ratio", [0.55, 0.95])
def test_sensor_lowpass2_fits_its_damping_ratio(tmp_path, damping_ratio):
    """A free decay from the independent generator seen through its own second-order sensor
    (corner at the rig's natural frequency, ζ off the Butterworth 1/√2 either way): the
    effect's fit, from its declared starts, recovers ζ within 0.02 — a tenth of the gap
    between the nearest common designs (Butterworth 0.707, Bessel 0.866), so the fitted
    value tells them apart — and the corner within 2 % (as the first-order test)."""
    corner = natural_frequency_hz(TrueRig())
    sensor = Sensor("lag2", corner_hz=corner, damping_ratio=damping_ratio)
    t, y = record(TrueRig(), sensor, np.random.default_rng(5))
    declared = {"bias_fraction": 0.005, "drift_fraction": 0.005}
    problem = rig_problem(load_experiment(_experiment(tmp_path, y, t, sensor=declared)))
    (eff,) = (
        e for e in measurement_effects(("free_decay",), 1 / corner) if e.name == "sensor_lowpass2"
    )
    specs = list(eff.params)
    res = fit(problem, specs, _starts(specs, list(eff.seeds), problem.base))
    assert res.values[LOWPASS2_DAMPING] == pytest.approx(damping_ratio, abs=0.02)
    assert 1 / (2 * np.pi * res.values[LOWPASS2]) == pytest.approx(corner, rel=0.02)


def test_a_peak_the_candidate_has_mostly_closed_is_no_objection():
    """Against the base residual a significant leftover peak objects only when it keeps more
    than max_left of the base model's amplitude there (the 80 % rule at f0)."""
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 20.0, 2e-3)  # long record: a 3 % leftover is significant
    measured = np.sin(2 * np.pi * 5 * t)
    noise = rng.normal(0.0, 0.01, t.size)
    base = noise + 0.1 * np.sin(2 * np.pi * 5 * t + 0.3)
    small = noise + 0.003 * np.sin(2 * np.pi * 5 * t + 0.3)  # 3 % of the base amplitude
    large = noise + 0.05 * np.sin(2 * np.pi * 5 * t + 0.3)  # 50 %
    assert "not white" in structure_at_dominant_frequency(t, small, measured)  # significant
    assert structure_at_dominant_frequency(t, small, measured, base, max_left=0.2) == ""
    why = structure_at_dominant_frequency(t, large, measured, base, max_left=0.2)
    assert "of the base model's residual" in why


def test_a_stiffness_drifting_during_the_record_leaves_a_structured_gap(tmp_path):
    """The structured-residual rule on the independent generator: K drifting by 10 % over a
    free decay leaves the base model a residual far above the noise at the dominant frequency, which
    search._structured_gap refuses to call nothing missing; the Exudyn rig's coloured-noise
    control (AR(1), ρ = 0.9: several σ̂ above the fourth-difference estimate) does not."""
    t, y = record(TrueRig(stiffness_drift_per_record=0.1), Sensor(), np.random.default_rng(2))
    problem = rig_problem(load_experiment(_experiment(tmp_path, y, t)))
    assert "not nothing_missing" in _structured_gap(problem, evaluate(problem, {}, 0))
    control = write_experiment(
        Scenario("free_decay", coloured_noise=True, seed=1950), tmp_path, tmp_path, "c"
    )
    problem = rig_problem(load_experiment(control))
    null = evaluate(problem, {}, 0)
    assert systematic(problem, null) > noise_resolution(problem.y.size) * problem.sigma[0]
    assert _structured_gap(problem, null) == ""
