"""The run count of a study is known from its options before any design is built:
it matches the built design, and a study over the limit is refused in milliseconds with the
line of its design block."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml
from scipy import stats  # noqa: F401  (loaded here: the timed checks must not count its import)

from panto_doe.errors import InputError
from panto_doe.model import load_parameter_set
from panto_doe.study import load_study, parse_study, validate
from panto_doe.study.checks import MAX_RUNS, design_points, speed_count

STUDIES = sorted((Path(__file__).parents[2] / "studies").glob("*.yaml"))
VALUES = load_parameter_set("larsson_drugge_table1").to_dict()
PATHS = [p for p, v in VALUES.items() if v > 0]


def _study(k: int, design: str, options: dict | None = None, levels: int = 0) -> dict:
    factors = []
    for i, path in enumerate(PATHS[:k]):
        v = VALUES[path]
        factor = {"name": f"X{i}", "path": path, "unit": "u"}
        if levels:
            factor["levels"] = [v * (0.9 + 0.2 * j / (levels - 1)) for j in range(levels)]
        else:
            factor.update(low=v * 0.95, high=v * 1.05)
        factors.append(factor)
    return {
        "name": f"size_{design}_{k}",
        "model": {"parameter_set": "larsson_drugge_table1"},
        "run": {"speed_kmh": 220.0},
        "factors": factors,
        "design": {"type": design, "options": options or {}},
        "responses": ["sum_std_N"],
    }


CASES = [
    _study(3, "full_factorial_2level", {"center_points": 2, "replicates": 2}),
    _study(3, "full_factorial", {"replicates": 2}, levels=3),
    _study(5, "fractional_factorial", {"resolution": 3}),
    _study(6, "fractional_factorial", {"resolution": 4, "center_points": 3, "fold_over": True}),
    _study(5, "fractional_factorial", {"generators": ["X4 = X0*X1*X2*X3"]}),
    *[_study(k, "plackett_burman", {"center_points": 1}) for k in (2, 4, 7, 11, 12, 40)],
    _study(2, "lhs", {"samples": 17}),
    *[
        _study(k, "sobol", {"base_samples": 8, "second_order": s})
        for k, s in ((2, False), (5, True))
    ],
    _study(4, "morris", {"trajectories": 3, "levels": 6}),
    *[_study(k, "ccd", {"center_points": 3}) for k in (2, 5)],
    *[_study(k, "box_behnken") for k in (3, 4, 5, 7, 12)],
    *[_study(k, "definitive_screening", {"center_points": 2}) for k in (3, 6, 9, 16)],
]


@pytest.mark.parametrize("data", CASES, ids=lambda d: d["name"])
def test_counted_points_match_the_built_design(tmp_path: Path, data: dict) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    loaded, table = validate(path)
    count = design_points(loaded.study, loaded.options) * speed_count(loaded.study)
    assert count == len(table.natural)


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.stem)
def test_counted_runs_match_the_shipped_studies(path: Path) -> None:
    loaded, table = validate(path)
    count = design_points(loaded.study, loaded.options) * speed_count(loaded.study)
    assert count == len(table.natural)


@pytest.mark.parametrize(
    ("k", "design", "options"),
    [
        (15, "full_factorial_2level", {}),
        (20, "full_factorial_2level", {}),
        (30, "full_factorial_2level", {}),
        (30, "fractional_factorial", {"resolution": 3}),
        (20, "ccd", {}),
        (14, "full_factorial_2level", {"replicates": 2}),
    ],
)
def test_too_large_designs_are_refused_before_building(tmp_path, k, design, options) -> None:
    text = yaml.safe_dump(_study(k, design, options), sort_keys=False)
    start = time.process_time()
    with pytest.raises(InputError) as caught:
        parse_study(text, tmp_path / "big.yaml")
    assert time.process_time() - start < 1.0
    error = caught.value
    assert error.field == "design" and error.line == text.splitlines().index("design:") + 1
    assert f"at most {MAX_RUNS} runs" in str(error) and "runs" in error.message


def test_a_long_sweep_is_counted_not_listed(tmp_path: Path) -> None:
    data = {**_study(0, "speed_sweep"), "factors": []}
    data["run"] = {"speed_sweep_kmh": {"start_kmh": 1.0, "stop_kmh": 600.0, "step_kmh": 1e-9}}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    start = time.process_time()
    with pytest.raises(InputError, match="runs per study"):
        load_study(path)
    assert time.process_time() - start < 1.0
