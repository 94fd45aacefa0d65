"""The ``analysis.optimize`` block of a study: a good one validates, each bad one gives one
InputError naming file, line, field, value and what is allowed."""

from __future__ import annotations

from pathlib import Path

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
