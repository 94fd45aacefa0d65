"""The load cells' own inertia as a measurement-chain effect of line tests.

A line test's contact force is read by load cells under each strip, which carry the strip's
mass: an uncorrected or wrongly corrected record is the contact force plus m·a (a the
strip's vertical acceleration, z up; panto_doe.discrepancy.measurement).
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from generators.synthetic import write_line_experiment

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.effects import category
from panto_doe.discrepancy.fitting import Problem
from panto_doe.discrepancy.measurement import (
    GAIN,
    INERTIA,
    LOWPASS,
    apply_chain,
    measurement_effects,
)
from panto_doe.discrepancy.search import DELTA_BIC_MARGIN
from panto_doe.discrepancy.workflow import diagnose

T = np.arange(0.0, 1.0, 2e-3)
CHANNEL = np.repeat([0, 1], T.size // 2)
FORCE = 100.0 + 10.0 * np.sin(2 * np.pi * 3.0 * T)
ACCELERATION = 4.0 * np.cos(2 * np.pi * 17.0 * T)


def test_inertia_adds_mass_times_acceleration_first_in_the_chain():
    """Exact for a known acceleration; the mass loads the cell before its gain and filter."""
    out = apply_chain({INERTIA: 0.7}, T, FORCE, CHANNEL, ACCELERATION)
    np.testing.assert_array_equal(out, FORCE + 0.7 * ACCELERATION)
    gained = apply_chain({INERTIA: -0.4, GAIN: 1.1}, T, FORCE, CHANNEL, ACCELERATION)
    np.testing.assert_allclose(gained, 1.1 * (FORCE - 0.4 * ACCELERATION), rtol=1e-15)
    chained = apply_chain({INERTIA: 0.7, LOWPASS: 0.01}, T, FORCE, CHANNEL, ACCELERATION)
    np.testing.assert_array_equal(chained, apply_chain({LOWPASS: 0.01}, T, out, CHANNEL))
    with pytest.raises(ValueError, match=INERTIA):
        apply_chain({INERTIA: 0.7}, T, FORCE, CHANNEL)


def test_inertia_is_offered_only_with_a_sensed_mass_and_scaled_by_it():
    names = [e.name for e in measurement_effects(("line_test",), 0.5)]
    assert "sensor_inertia" not in names
    (inertia,) = (
        e for e in measurement_effects(("line_test",), 0.5, 1.3) if e.name == "sensor_inertia"
    )
    (spec,) = inertia.params
    assert (spec.lower, spec.upper) == pytest.approx((-3.9, 3.9), rel=1e-15)  # 3 × 1.3 kg
    assert spec.physical == (-1.3, 1.3)
    assert category(inertia, {}) == "measurement"
    assert all(spec.lower <= s[INERTIA] <= spec.upper for s in inertia.seeds)


def test_problem_output_feeds_the_models_acceleration_to_the_chain():
    problem = Problem(
        kind="line_test",
        base={"k": 1.0},
        t=T,
        y=FORCE,
        channel=CHANNEL,
        predict=lambda values: values["k"] * FORCE,
        bias_fraction=0.005,
        drift_fraction=0.005,
        sensed_mass_kg=1.3,
        acceleration=lambda values: values["k"] * ACCELERATION,
    )
    np.testing.assert_array_equal(
        problem.output({"k": 2.0, INERTIA: 0.5}), 2.0 * FORCE + 0.5 * 2.0 * ACCELERATION
    )
    np.testing.assert_array_equal(problem.output({}), FORCE)


#: A short record: one speed, the generator's shortest line (3 spans, 2 analysed).
SPEEDS_KMH = (200.0,)


def _diagnosed(tmp_path, effects: tuple[str, ...], seed: int):
    path = write_line_experiment(effects, seed, tmp_path, tmp_path, "line", SPEEDS_KMH)
    truth = yaml.safe_load((tmp_path / "line.truth.yaml").read_text())["values"]
    return truth, diagnose(load_experiment(path))[1]


@pytest.mark.slow
def test_a_hidden_load_cell_mass_error_is_named_the_sensor(tmp_path):
    """An over-corrected record (seed 5001: m = −0.698 kg, the strip 1.3 kg) is named
    ``sensor_inertia``, category measurement, with m within 0.02 kg: the fit is linear in m
    and its noise-limited standard error σ/√Σa² is 0.0024 kg here (white noise σ 0.28 N,
    a 2.5 m/s² RMS over 2 × 1080 samples of the noise-free run); 0.02 kg is 8 of those and
    6 % of the smallest error the generator hides (0.325 kg)."""
    truth, outcome = _diagnosed(tmp_path, ("sensor_inertia",), 5001)
    assert outcome.verdict == "explained"
    assert outcome.chosen.name == "sensor_inertia"
    assert outcome.chosen.category == "measurement"
    fitted = outcome.chosen.result.values[INERTIA]
    assert fitted == pytest.approx(truth[INERTIA], abs=0.02)


@pytest.mark.slow
def test_a_white_control_is_not_a_load_cell_mass_error(tmp_path):
    """No hidden effect: nothing is named, and sensor_inertia does not pay its ΔBIC."""
    _, outcome = _diagnosed(tmp_path, (), 5100)
    assert outcome.verdict == "nothing_missing"
    (inertia,) = (c for c in outcome.candidates if c.name == "sensor_inertia")
    assert inertia.delta_bic > -DELTA_BIC_MARGIN
