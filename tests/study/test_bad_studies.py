"""Bad study files: each gives one clean InputError naming file, line and field, and
``panto-doe validate`` exits with code 2 and no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from study_helpers import assert_refused

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, main
from panto_doe.errors import InputError
from panto_doe.study import load_study, validate

GOOD = """\
name: tiny
model:
  parameter_set: larsson_drugge_table1
  overrides: {frame.frame_damping_Ns_per_m: 63.5}
run:
  speed_kmh: 220
  n_spans: 12
  eval_spans: [5, 7]
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design:
  type: full_factorial_2level
  seed: 3
responses: [sum_std_N]
execution:
  backend: local
  timeout_s: 60
"""

# (id, text to replace, replacement, expected field (None: no field), text on the error line)
CASES = [
    ("yaml_syntax", "eval_spans: [5, 7]", "eval_spans: [5, 7", None, "factors:"),
    ("bad_indentation", "  n_spans: 12", "    n_spans: 12", None, "n_spans"),
    (
        "duplicate_key",
        "  n_spans: 12",
        "  n_spans: 12\n  n_spans: 10",
        "run.n_spans",
        "n_spans: 10",
    ),
    ("unknown_top_key", "responses:", "response:", "response", "response:"),
    ("unknown_nested_key", "  speed_kmh: 220", "  speed: 220", "run.speed", "speed: 220"),
    ("string_for_number", "speed_kmh: 220", "speed_kmh: fast", "run.speed_kmh", "speed_kmh"),
    ("quoted_number", "speed_kmh: 220", "speed_kmh: '220'", "run.speed_kmh", "speed_kmh"),
    ("negative_speed", "speed_kmh: 220", "speed_kmh: -5", "run.speed_kmh", "speed_kmh"),
    ("fractional_span_count", "n_spans: 12", "n_spans: 2.5", "run.n_spans", "n_spans"),
    ("nan_value", "low: 0.1,", "low: .nan,", "factors[1].low", "friction_N"),
    ("window_outside_run", "eval_spans: [5, 7]", "eval_spans: [5, 14]", "run.eval_spans", "eval_"),
    (
        "two_speed_forms",
        "  n_spans: 12",
        "  speeds_kmh: [200, 220]\n  n_spans: 12",
        "run.speeds_kmh",
        "speeds_kmh",
    ),
    (
        "missing_design",
        "design:\n  type: full_factorial_2level\n  seed: 3\n",
        "",
        "design",
        "name:",
    ),
    (
        "unknown_design_type",
        "type: full_factorial_2level",
        "type: full_factorial_2lvl",
        "design.type",
        "type:",
    ),
    (
        "unknown_design_option",
        "  seed: 3",
        "  seed: 3\n  options: {centre_points: 2}",
        "design.options.centre_points",
        "options",
    ),
    ("factor_without_unit", ", unit: N}", "}", "factors[1].unit", "friction_N"),
    (
        "low_above_high",
        "low: 1.0, high: 10.0",
        "low: 10.0, high: 1.0",
        "factors[0].high",
        "viscous_damping",
    ),
    (
        "unknown_parameter_path",
        "head_suspension.friction_N",
        "head_suspension.frictn_N",
        "factors[1].path",
        "frictn",
    ),
    ("duplicate_factor_name", "{name: F,", "{name: C,", "factors[1].name", "friction_N"),
    ("bad_factor_name", "{name: F,", "{name: 'F x',", "factors[1].name", "friction_N"),
    ("unknown_response", "[sum_std_N]", "[sum_std]", "responses[0]", "responses"),
    ("unknown_backend", "backend: local", "backend: slurm", "execution.backend", "backend"),
    (
        "scheduler_without_dask",
        "  timeout_s: 60",
        "  timeout_s: 60\n  scheduler: tcp://127.0.0.1:8786",
        "execution.scheduler",
        "scheduler",
    ),
    (
        "zero_workers",
        "  timeout_s: 60",
        "  timeout_s: 60\n  workers: 0",
        "execution.workers",
        "workers",
    ),
    (
        "unknown_override_path",
        "frame.frame_damping_Ns_per_m: 63.5",
        "frame.damping: 63.5",
        "model.overrides.frame.damping",
        "overrides",
    ),
    (
        "value_outside_parameter_range",
        "low: 1.0, high: 10.0",
        "low: -1.0, high: 10.0",
        "factors[0].low",
        "viscous_damping",
    ),
    (
        "unknown_parameter_set",
        "parameter_set: larsson_drugge_table1",
        "parameter_set: larsson_drugge_tabel1",
        "model.parameter_set",
        "parameter_set",
    ),
    (
        "several_speeds_with_factorial",
        "  speed_kmh: 220",
        "  speeds_kmh: [200, 220]",
        "run",
        "run:",
    ),
    (
        "distribution_outside_lhs",
        ", unit: N}",
        ", unit: N, distribution: normal}",
        "factors[1].distribution",
        "friction_N",
    ),
    (
        "lhs_without_samples",
        "type: full_factorial_2level",
        "type: lhs",
        "design.options.samples",
        "design:",
    ),
    ("top_level_list", GOOD, "- tiny\n- study\n", None, "- tiny"),
    (
        "reference_mismatch",
        "name: tiny\n",
        "name: tiny\nreference: larsson_drugge_table3\n",
        "reference",
        "reference",
    ),
    (
        "bad_generator",
        "design:\n  type: full_factorial_2level",
        "  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}\n"
        "design:\n  type: fractional_factorial\n  options: {generators: ['S = C*X']}",
        "design.options.generators",
        "options",
    ),
    (
        "five_pantographs",
        "  n_spans: 12",
        "  n_spans: 12\n  trailing_pantographs_m: [50.0, 100.0, 150.0, 200.0]",
        "run.trailing_pantographs_m",
        "trailing_pantographs_m",
    ),
    (
        "definitive_screening_of_two_factors",
        "type: full_factorial_2level",
        "type: definitive_screening",
        "factors",
        "factors:",
    ),
    (
        "effects_of_a_definitive_screening",
        "design:\n  type: full_factorial_2level\n  seed: 3\n",
        "  - {name: S, path: head_suspension.end_stop_distance_m, low: 0.03, high: 0.04, unit: m}\n"
        "design:\n  type: definitive_screening\n  seed: 3\nanalysis: {models: [effects]}\n",
        "analysis.models[0]",
        "analysis:",
    ),
    (
        "list_for_mapping",
        "  overrides: {frame.frame_damping_Ns_per_m: 63.5}",
        "  overrides: [1, 2]",
        "model.overrides",
        "overrides",
    ),
]


def test_good_study_is_valid(tmp_path: Path) -> None:
    path = tmp_path / "tiny.yaml"
    path.write_text(GOOD)
    loaded, table = validate(path)
    assert loaded.study.name == "tiny"
    assert len(table.natural) == 4


@pytest.mark.parametrize(
    ("case", "old", "new", "field", "marker"), CASES, ids=[c[0] for c in CASES]
)
def test_bad_study_names_file_line_field(
    tmp_path: Path, case: str, old: str, new: str, field: str | None, marker: str
) -> None:
    assert old in GOOD, f"case {case}: {old!r} not in the good study"
    assert_refused(tmp_path / f"{case}.yaml", GOOD.replace(old, new, 1), field, marker)


@pytest.mark.parametrize("case", ["unknown_top_key", "unknown_nested_key"])
def test_unknown_key_suggests_nearest_name(tmp_path: Path, case: str) -> None:
    _, old, new, _, _ = next(c for c in CASES if c[0] == case)
    path = tmp_path / "s.yaml"
    path.write_text(GOOD.replace(old, new, 1))
    with pytest.raises(InputError, match=r"did you mean '(responses|speed_kmh)'"):
        load_study(path)


def test_several_problems_are_all_reported(tmp_path: Path) -> None:
    text = GOOD.replace("backend: local", "backend: slurm").replace("n_spans: 12", "n_spans: 2.5")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        load_study(path)
    assert len(caught.value.problems) == 2  # type: ignore[attr-defined]
    assert "also:" in str(caught.value)


def test_non_utf8_and_missing_files(tmp_path: Path) -> None:
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(InputError, match="UTF-8"):
        load_study(binary)
    with pytest.raises(InputError, match="file not found"):
        load_study(tmp_path / "absent.yaml")


def test_alias_bomb_is_refused(tmp_path: Path) -> None:
    lines = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [
        f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}, "
        f"*a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}]"
        for i in range(1, 9)
    ]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="expands to more than"):
        load_study(path)


def test_python_tags_are_not_evaluated(tmp_path: Path) -> None:
    path = tmp_path / "tag.yaml"
    path.write_text(GOOD.replace("name: tiny", "name: !!python/object/apply:os.getcwd []"))
    with pytest.raises(InputError, match="YAML syntax error") as caught:
        load_study(path)
    assert caught.value.line == 1


@pytest.mark.parametrize("case", ["yaml_syntax", "unknown_nested_key", "unknown_parameter_path"])
def test_cli_validate_exit_code_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    _, old, new, _, _ = next(c for c in CASES if c[0] == case)
    path = tmp_path / f"{case}.yaml"
    path.write_text(GOOD.replace(old, new, 1))
    assert main(["validate", str(path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert f"{path}:" in err


def test_cli_validate_good_study(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "tiny.yaml"
    path.write_text(GOOD)
    assert main(["validate", str(path)]) == EXIT_OK
    assert "4 run(s)" in capsys.readouterr().out
