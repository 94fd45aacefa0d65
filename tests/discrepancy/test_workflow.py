"""Fixed subset of the score table (scripts/discrepancy_scores.py runs the full one).

Data come from the Exudyn rig with a hidden effect, noise, bias and drift; the workflow
fits the fast rig. Each case asserts the verdict the issue requires.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from generators.synthetic import RIG, Scenario, write_experiment

from panto_doe.discrepancy import load_experiment, run_discrepancy
from panto_doe.discrepancy.search import noise_resolution, systematic
from panto_doe.discrepancy.workflow import diagnose
from panto_doe.model import load_parameter_set
from panto_doe.model import rig as exudyn_rig
from panto_doe.model.suspension import SUSPENSION_FIELDS, HeadSuspension


def _diagnose(tmp_path, scenario):
    exp = load_experiment(write_experiment(scenario, tmp_path, tmp_path, "case"))
    return diagnose(exp)


@pytest.mark.slow
def test_end_stop_named_outputs_written_and_corrected_model_runs_in_exudyn(tmp_path):
    scenario = Scenario("force_displacement", ("end_stop",), seed=2401)
    yaml_path = write_experiment(scenario, tmp_path / "data", tmp_path / "exp", "fd")
    summary = run_discrepancy(yaml_path, tmp_path / "out")
    assert summary["verdict"] == "explained"
    assert summary["named_effect"] == "end_stop"
    assert 1 - summary["gap_after"] / summary["gap_before"] >= 0.8
    for name in (
        "discrepancy.json",
        "corrected_model.yaml",
        "comparison.png",
        "residual_fingerprint.png",
        "candidate_ranking.png",
        "report.html",
    ):
        assert (tmp_path / "out" / name).is_file()
    doc = json.loads((tmp_path / "out" / "discrepancy.json").read_text())
    assert {
        "verdict",
        "named_effect",
        "fitted",
        "gap_metric",
        "gap_before",
        "gap_after",
        "gap_before_raw",
        "gap_after_raw",
        "candidates",
    } <= set(doc)
    # the corrected model is a parameter set: load it, run the Exudyn rig, close the gap
    params = load_parameter_set(tmp_path / "out" / "corrected_model.yaml")
    hs = params.head_suspension
    susp = HeadSuspension(**{f: getattr(hs, f) for f in SUSPENSION_FIELDS})
    exp = load_experiment(yaml_path)
    table = exp.runs[0].table
    t = table["time_s"].to_numpy()
    # z < 0 is blocked by the rig's top stop: negative measured values are sensor noise
    z = np.maximum(table["displacement_m"].to_numpy(), 0.0)
    force = exudyn_rig.simulate_force_displacement(susp, RIG, t, z)
    measured = table["force_N"].to_numpy()
    nrmse = np.sqrt(np.mean((force - measured) ** 2)) / np.ptp(measured)
    # Exudyn reads the noisy displacement directly (the fit smooths it): K_B·σ_z adds
    # ≈ 0.3 % of the range, so the bound is the fast model's raw gap + 0.5 % of the range
    assert nrmse < summary["gap_after_raw"] + 0.005
    assert nrmse < 0.2 * summary["gap_before_raw"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scenario", "expected"),
    [
        (Scenario("force_displacement", seed=2950, coloured_noise=True), "nothing_missing"),
        (Scenario("force_displacement", seed=2900), "nothing_missing"),
        (
            Scenario("force_displacement", ("stiffness", "end_stop"), seed=2803),
            "end_stop+stiffness",
        ),
        (Scenario("force_displacement", ("friction",), seed=2003), "friction"),
        (Scenario("free_decay", ("friction",), seed=1000), "friction"),
        # a sensor low-pass is in the library: named as the sensor
        (Scenario("force_displacement", out_of_library="low_pass", seed=2701), "sensor_lowpass"),
    ],
    ids=lambda x: (
        x
        if isinstance(x, str)
        else f"{x.kind}-{'+'.join(x.effects) or x.out_of_library or 'control'}"
    ),
)
def test_score_subset(tmp_path, scenario, expected):
    case, outcome = _diagnose(tmp_path, scenario)
    if expected == "nothing_missing":
        assert outcome.verdict == "nothing_missing"
    elif expected == "not explained":
        assert outcome.verdict != "explained"
    else:
        assert outcome.verdict == "explained"
        assert set(outcome.chosen.name.split("+")) == set(expected.split("+"))
        sys_before = systematic(case.problem, outcome.null)
        sys_after = systematic(case.problem, outcome.chosen.result)
        noise = float(np.sqrt(np.mean(case.problem.sigma**2)))
        assert (
            sys_after <= 0.2 * sys_before
            or sys_after <= noise_resolution(case.problem.y.size) * noise
        )
