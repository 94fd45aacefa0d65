"""The ``analysis.optimize`` block of a study: a good one validates, each bad one gives one
InputError naming file, line, field, value and what is allowed."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from study_helpers import assert_refused

from panto_doe.study import validate

GOOD = """\
name: ccd_opt
model:
  parameter_set: larsson_drugge_table1
run:
  speed_kmh: 220
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design:
  type: ccd
  options: {kind: inscribed, alpha: rotatable, center_points: 1}
responses: [sum_std_N, total.stat_min_N]
analysis:
  models: [response_surface]
  optimize:
    goals:
      - {response: sum_std_N, goal: minimize, low: 13.0, high: 55.0}
      - {response: total.stat_min_N, goal: maximize, low: 0.0, high: 40.0}
"""

MAX_GOAL = "{response: total.stat_min_N, goal: maximize, low: 0.0, high: 40.0}"
# (id, text to replace, replacement, field, text on the error line)
CASES = [
    (
        "unknown_goal",
        "goal: maximize",
        "goal: largest",
        "analysis.optimize.goals[1].goal",
        "largest",
    ),
    (
        "unknown_key",
        "low: 0.0, high: 40.0}",
        "low: 0.0, hi: 40.0}",
        "analysis.optimize.goals[1].hi",
        "hi:",
    ),
    (
        "unknown_response",
        "{response: total.stat_min_N,",
        "{response: total.stat_max,",
        "analysis.optimize.goals[1].response",
        "stat_max",
    ),
    (
        "limits_reversed",
        "low: 0.0, high: 40.0}",
        "low: 40.0, high: 0.0}",
        "analysis.optimize.goals[1].high",
        MAX_GOAL[:30],
    ),
    (
        "target_missing",
        "goal: maximize, low: 0.0",
        "goal: target, low: 0.0",
        "analysis.optimize.goals[1].target",
        "goal: target",
    ),
    (
        "target_outside",
        "goal: maximize, low: 0.0, high: 40.0}",
        "goal: target, low: 0.0, high: 40.0, target: 50.0}",
        "analysis.optimize.goals[1].target",
        "target: 50",
    ),
    (
        "twice",
        "{response: total.stat_min_N,",
        "{response: sum_std_N,",
        "analysis.optimize.goals[1].response",
        "goal: maximize",
    ),
    ("no_surface", "models: [response_surface]", "models: []", "analysis.optimize", "optimize:"),
]


def test_good_optimize_block_is_valid(tmp_path: Path) -> None:
    path = tmp_path / "ccd.yaml"
    path.write_text(GOOD)
    loaded, _ = validate(path)
    goals = loaded.study.analysis.optimize.goals
    assert [g.goal for g in goals] == ["minimize", "maximize"]
    assert loaded.study.analysis.optimize.region == "design"


@pytest.mark.parametrize(
    ("case", "old", "new", "field", "marker"), CASES, ids=[c[0] for c in CASES]
)
def test_bad_optimize_block_names_file_line_field(
    tmp_path: Path, case: str, old: str, new: str, field: str, marker: str
) -> None:
    assert old in GOOD, case
    assert_refused(tmp_path / f"{case}.yaml", GOOD.replace(old, new, 1), field, marker)


def _true_surfaces(c_coded, f_coded):
    """Known quadratics of the coded factors standing in for the two responses."""
    sigma = 15 - 3 * c_coded - 2 * f_coded + 1.5 * c_coded**2 + f_coded**2 + c_coded * f_coded
    stat_min = 45 + 6 * c_coded + 4 * f_coded - 3 * c_coded**2 - 2 * f_coded**2
    return sigma, stat_min


def test_analysis_writes_ridge_and_desirability_that_brute_force_confirms(tmp_path: Path) -> None:
    from panto_doe.doe.analysis.desirability import Goal
    from panto_doe.report.optimization import desirability_section
    from panto_doe.study.analysis import analyse

    path = tmp_path / "ccd.yaml"
    path.write_text(GOOD)
    loaded, design = validate(path)
    runs = design.natural.copy()
    c, f = (runs["C"] - 5.5) / 4.5, (runs["F"] - 0.55) / 0.45
    runs["sum_std_N"], runs["total.stat_min_N"] = _true_surfaces(c, f)
    runs["status"] = "ok"
    out = tmp_path / "results"
    out.mkdir()
    runs.to_csv(out / "runs.csv", index=False)
    assert analyse(loaded, out, runs, design) == []
    best = json.loads((out / "desirability.json").read_text(), parse_constant=_refuse)
    # every point of a fine polar grid of the runs' circle (inscribed CCD: radius 1, coded)
    radius, angle = np.meshgrid(np.linspace(0, 1, 401), np.linspace(0, 2 * np.pi, 721))
    cc, ff = (radius * np.cos(angle)).ravel(), (radius * np.sin(angle)).ravel()
    sigma, stat_min = _true_surfaces(cc, ff)
    d = np.sqrt(
        Goal("s", "minimize", 13.0, 55.0).desirability(sigma)
        * Goal("m", "maximize", 0.0, 40.0).desirability(stat_min)
    )
    # the optimiser refines beyond the grid: never below the grid's best by more than the
    # grid's resolution can hide (D changes < 1e-3 across one grid cell here)
    assert best["desirability"] >= d.max() - 1e-3
    assert best["desirability"] <= d.max() + 1e-3
    ridge = pd.read_csv(out / "ridge.csv")
    edge = ridge[(ridge["sense"] == "minimum") & np.isclose(ridge["radius_coded"], 1.0)]
    on_circle = _true_surfaces(np.cos(angle[:, 0]), np.sin(angle[:, 0]))[0]
    # the exact fit's minimum on the unit circle; 721 angles resolve it to ~1e-4 N
    assert float(edge["predicted"].iloc[0]) == pytest.approx(on_circle.min(), abs=1e-3)
    assert "D = " in desirability_section(out)


def _refuse(token: str) -> None:
    raise ValueError(f"non-JSON constant {token}")
