"""Model structure: degrees of freedom, no redundant constraints, backends, failure handling."""

from __future__ import annotations

import numpy as np
import pytest

from panto_doe.model import (
    RunConditions,
    SimulationError,
    build_model,
    evaluate,
    load_parameter_set,
    simulate,
)
from panto_doe.model.pantograph.wbl88_geometry import frame_geometry, head_path

PARAMS = load_parameter_set("larsson_drugge_table1")


@pytest.mark.parametrize(("configuration", "dof"), [("full", 7), ("reduced", 4)])
def test_degrees_of_freedom_and_no_redundant_constraints(configuration, dof):
    # full: frame 1 + 2 strips x (heave, roll) + 2 catenary masses; reduced: 2 heave + 2 masses
    model = build_model(PARAMS, RunConditions(speed_kmh=220, configuration=configuration))
    try:
        info = model.degrees_of_freedom()
    finally:
        model.reset()
    assert info["degreeOfFreedom"] == dof
    assert info["redundantConstraints"] == 0


def test_head_path_is_vertical_and_head_level():
    g = frame_geometry(PARAMS.frame)
    path = head_path(PARAMS.frame, g, np.linspace(-0.03, 0.03, 7))
    assert np.ptp(path[:, 1]) > 0.1  # the head really moves (about 13 cm here)
    assert np.ptp(path[:, 0]) < 1e-3  # and stays within 1 mm of the vertical


def test_linear_floor_variant_runs_and_has_the_same_mean():
    # 6 spans averaged: over 2 spans the calibrated catenary leaves a 2.4 % momentum residue in
    # the mean (0.2 % over spans 2-8); 2 %: the same criterion as test_mean_force.py
    run = RunConditions(speed_kmh=220, n_spans=8, eval_spans=(2, 8), force_backend="linear")
    total = simulate(PARAMS, run).metrics["total"]
    assert total["mean_N"] == pytest.approx(50 + 0.00105 * 220**2, rel=0.02)


def test_time_limit_raises_simulation_error():
    with pytest.raises(SimulationError, match="time limit"):
        simulate(
            PARAMS, RunConditions(speed_kmh=220, n_spans=4, eval_spans=(2, 4), time_limit_s=0.05)
        )


def test_evaluate_returns_flat_responses():
    out = evaluate(
        {
            "parameter_set": "larsson_drugge_table1",
            "overrides": {},
            "run": {"speed_kmh": 220, "n_spans": 3, "eval_spans": [1, 3]},
        }
    )
    assert out["sum_std_N"] == pytest.approx(out["front.std_N"] + out["rear.std_N"])
    assert {"total.mean_N", "total.loss_share", "rear.stat_min_N"} <= set(out)
    assert all(isinstance(v, float) for v in out.values())
