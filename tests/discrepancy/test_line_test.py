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
from generators.synthetic import FE_LINE, LUMPED_LINE, write_line_experiment

from panto_doe.cli import EXIT_OK, main
from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.fitting import Problem, fit
from panto_doe.discrepancy.line_problem import (
    SPAN_STRUCTURE_P,
    STRIPS,
    aero_uplift_seed,
    line_fingerprint,
    line_problem,
    outcome_structure,
    review_line_outcome,
    span_structure,
    spans_of_record,
)
from panto_doe.discrepancy.search import Candidate, SearchOutcome
from panto_doe.model.run import middle_spans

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
    """A `panto-doe simulate` record read unfiltered (as a line test reads its runs: sample by
    sample, at the unfiltered band's step) and an experiment file with no conditions: the
    conditions the record implies reproduce the run, so the base model's residual is zero."""
    assert (
        main(
            [
                "simulate",
                "--speed",
                "180",
                "--spans",
                "4",
                "--lowpass-hz",
                "0",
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
    # simulate's run ends after its window (the middle spans 1-3 of 4): the record implies
    # and the problem reads spans 1-3
    first, last = middle_spans(4)
    assert np.ptp(problem.t) * 180 / 3.6 == pytest.approx((last - first) * span, rel=0.01)
    # same model, same conditions, same sampling: the difference is exactly 0 (measured);
    # 1e-6 of the range only leaves room for the CSV round trip of another pandas version
    assert np.max(np.abs(problem.y - problem.predict({}))) < 1e-6 * np.ptp(problem.y)


def _two_strip_problem(residual_of_x, rng, speed_kmh=200.0, sigma=1.0):
    """Two channels over two 60 m spans at ``speed_kmh``, white noise σ plus a residual."""
    t = np.arange(0.0, 120.0 / (speed_kmh / 3.6), 0.002)
    x = t * speed_kmh / 3.6
    r = np.concatenate([residual_of_x(x) + rng.normal(0, sigma, t.size) for _ in STRIPS])
    problem = Problem(
        "line_test",
        {"catenary.span_length_m": 60.0},
        np.tile(t, 2),
        r,
        np.repeat([0, 1], t.size),
        lambda values: np.zeros(2 * t.size),
        0.0,
        0.0,
        sigma=np.array([sigma, sigma]),
    )
    return problem, r


def test_span_structure_false_alarm_rate_on_white_noise():
    """White residuals: p is uniform, so p < 0.05 in about 10 of 200 records (binomial
    standard deviation 3.1: 3-20 allowed) and p < SPAN_STRUCTURE_P (1e-3) in at most 2
    (expected 0.2)."""
    rng = np.random.default_rng(13)
    p = np.array(
        [
            span_structure(*_two_strip_problem(np.zeros_like, rng), [200.0]).p_value
            for _ in range(200)
        ]
    )
    assert 3 <= np.sum(p < 0.05) <= 20
    assert np.sum(p < SPAN_STRUCTURE_P) <= 2


def test_span_structure_finds_span_harmonics_only():
    """A 0.3 σ cosine at the third span harmonic (20 m) is structured and carries the
    variance above noise; the same cosine at 24 m (5 cycles in the two spans: not a span
    harmonic) is not."""
    rng = np.random.default_rng(7)
    periodic = span_structure(
        *_two_strip_problem(lambda x: 0.3 * np.cos(2 * np.pi * x / 20.0), rng), [200.0]
    )
    assert periodic.structured
    assert periodic.peak_wavelength_m == pytest.approx(20.0)
    assert periodic.peak_amplitude_N == pytest.approx(0.3, rel=0.2)  # noise: σ√(2/n)/0.3 ≈ 8 %
    assert periodic.share > 0.5
    other = span_structure(
        *_two_strip_problem(lambda x: 0.3 * np.cos(2 * np.pi * x / 24.0), rng), [200.0]
    )
    assert not other.structured


@pytest.mark.parametrize(("line", "structured"), [(FE_LINE, True), (LUMPED_LINE, False)])
def test_fe_line_leaves_a_span_periodic_residual_on_the_lumped_base(tmp_path, line, structured):
    """The same pantograph on the FE catenary, analysed with the lumped base model (one run
    at 200 km/h, no hidden effect): the base model's residual is periodic in the span far
    beyond noise, an unexplained verdict says so and a nothing_missing one is refused; on
    the lumped line it made itself only noise and sensor error are left."""
    path = write_line_experiment((), 4000, tmp_path, tmp_path, "line", (200.0,), line=line)
    exp = load_experiment(path)
    problem = line_problem(exp)
    null = fit(problem, [], [{}])
    unexplained = SearchOutcome("unexplained", null, [], None, 0.0, 0.0)
    s = outcome_structure(exp, problem, unexplained)
    assert s.structured is structured
    review_line_outcome(exp, problem, unexplained)
    (note,) = unexplained.notes
    assert note.startswith("the residual is structured" if structured else "no span-periodic")
    if structured:  # a harmonic of the catenary's model form, far above the noise level
        assert s.peak_amplitude_N > 5 * problem.sigma.max()  # measured: 12.7 N, σ̂ 0.7 N
    # a candidate that did not pay (ΔBIC above the margin): the search said nothing_missing
    weak = Candidate("head_friction", (), null, -5.0, 0.0, "parameter_drift")
    quiet = SearchOutcome("nothing_missing", null, [weak], None, 0.0, None)
    review_line_outcome(exp, problem, quiet)
    assert quiet.verdict == ("unexplained" if structured else "nothing_missing")
    assert (quiet.chosen is weak) is structured
