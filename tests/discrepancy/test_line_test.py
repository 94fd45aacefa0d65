"""Line tests: the problem aligns measured and simulated contact forces by position.

One base-model run per speed of the shipped example (hidden aerodynamic uplift, see
data/measurements/line_test_aero_uplift.truth.yaml): the mean residual of the total contact
force must be the hidden change of the uplift, Δc·v², at each speed. Tolerance 15 %: the
aerodynamic force reaches the strips through the frame, whose static balance changes the
contact force one to one (seed: static plus aerodynamic uplift), while sensor bias (±0.5 %
of the range per strip, ≈ 0.5 N) and the finite window add a few tenths of a newton. The
line-test fit starts from the same residual regressed on v² (line_problem.aero_uplift_seed),
held to the same tolerance for the same reasons.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from panto_doe.cli import EXIT_OK, main
from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.line_problem import (
    aero_uplift_seed,
    line_fingerprint,
    line_problem,
    spans_of_record,
)

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "data" / "experiments" / "line_test_aero_uplift.yaml"
TRUTH = ROOT / "data" / "measurements" / "line_test_aero_uplift.truth.yaml"


@pytest.mark.slow
def test_mean_residual_is_the_hidden_aero_uplift():
    exp = load_experiment(EXAMPLE)
    problem = line_problem(exp)
    truth = yaml.safe_load(TRUTH.read_text())["values"]
    path = "frame.aero_uplift_coefficient_N_per_kmh2"
    delta_c = truth[path] - problem.base[path]
    residual = problem.y - problem.predict({})
    for i, run in enumerate(exp.runs):
        total = sum(residual[problem.channel == 2 * i + j].mean() for j in (0, 1))
        assert total == pytest.approx(delta_c * run.speed_kmh**2, rel=0.15)
    # the fit's start (same mean residual, regressed on v² through the origin)
    assert aero_uplift_seed(exp, problem) - problem.base[path] == pytest.approx(delta_c, rel=0.15)
    fp = line_fingerprint(exp, problem, residual)
    assert "residual_dropper_amplitude_N@200" in fp
    assert np.isfinite(fp["mean_total_slope_N_per_kmh2"])


@pytest.mark.parametrize(
    ("first_m", "last_m", "expected"),
    [
        (0.0, 240.0, {"n_spans": 4, "eval_spans": (1, 4)}),  # a whole `simulate` run
        (0.0, 239.9, {"n_spans": 4, "eval_spans": (1, 4)}),  # last sample just short
        (0.0, 50.0, {"n_spans": 1, "eval_spans": (0, 1)}),
        (130.0, 300.0, {"n_spans": 5, "eval_spans": (3, 5)}),  # cropped record
    ],
)
def test_spans_of_record(first_m, last_m, expected):
    position = np.linspace(first_m, last_m, 500)
    assert spans_of_record(position, 60.0) == expected


@pytest.mark.slow
def test_simulate_output_without_conditions_is_reproduced(tmp_path):
    """A `panto-doe simulate` record and an experiment file with no conditions: the
    conditions the record implies reproduce the run, so the base model's residual is zero."""
    assert (
        main(
            [
                "simulate",
                "--speed",
                "180",
                "--spans",
                "4",
                "--out",
                str(tmp_path / "sim"),
                "--quiet",
            ]
        )
        == EXIT_OK
    )
    exp_file = tmp_path / "line.yaml"
    exp_file.write_text(
        yaml.safe_dump(
            {
                "kind": "line_test",
                "model": {"parameter_set": "larsson_drugge_table1"},
                "runs": [{"data": "sim/timeseries.csv", "speed_kmh": 180}],
            }
        )
    )
    problem = line_problem(load_experiment(exp_file))
    span = problem.base["catenary.span_length_m"]
    assert problem.t.size > 0
    assert np.ptp(problem.t) * 180 / 3.6 == pytest.approx(3 * span, rel=0.01)  # spans 1-4
    # same model, same conditions, same sampling: the difference is exactly 0 (measured);
    # 1e-6 of the range only leaves room for the CSV round trip of another pandas version
    assert np.max(np.abs(problem.y - problem.predict({}))) < 1e-6 * np.ptp(problem.y)
