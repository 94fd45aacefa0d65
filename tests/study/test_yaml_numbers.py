"""Numbers as YAML 1.2 reads them in study, experiment and parameter-set files: ``1e-1`` and
``1e9`` (an exponent without a decimal point) are numbers, not the strings PyYAML's YAML 1.1
resolver makes of them; integers stay integers and quoted text stays text."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from panto_doe.discrepancy.loading import load_experiment
from panto_doe.errors import InputError
from panto_doe.model.parameters import load_parameter_set
from panto_doe.resources import experiments_dir, parameter_set_dir, shipped_studies
from panto_doe.study import parse_study
from panto_doe.yamlsource import parse_yaml


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1e-1", 0.1),
        ("1e9", 1e9),
        ("-2E-3", -2e-3),
        ("+3e2", 300.0),
        ("1.5", 1.5),
        (".5", 0.5),
        ("1.0e+3", 1000.0),
        ("10", 10),
        ("1_000", 1000),
    ],
)
def test_plain_numbers(text, expected):
    value = parse_yaml(f"x: {text}", "t.yaml").data["x"]
    assert value == expected
    assert type(value) is type(expected)  # 10 stays an int, 1e9 becomes a float


@pytest.mark.parametrize("text", ['"1e9"', "1e", "e9", "1e9x", "abc"])
def test_text_stays_text(text):
    assert isinstance(parse_yaml(f"x: {text}", "t.yaml").data["x"], str)


def test_infinity_and_nan_as_before():
    data = parse_yaml("a: .inf\nb: -.inf\nc: .nan", "t.yaml").data
    assert data["a"] == math.inf and data["b"] == -math.inf and math.isnan(data["c"])


def test_a_study_takes_exponent_levels_and_speed():
    text = shipped_studies()["quick_check"].read_text(encoding="utf-8")
    text = text.replace("low: 1.0, high: 10.0", "low: 1e0, high: 1e1").replace(
        "speed_kmh: 200", "speed_kmh: 2e2"
    )
    assert "low: 1e0" in text and "speed_kmh: 2e2" in text
    loaded = parse_study(text, "quick_1e.yaml")
    factor = loaded.study.factors[0]
    assert (factor.low, factor.high) == (1.0, 10.0)
    assert loaded.study.run.speed_kmh == 200.0


def test_an_absurd_exponent_speed_is_refused_as_out_of_range_not_as_text():
    text = shipped_studies()["quick_check"].read_text(encoding="utf-8")
    with pytest.raises(InputError) as caught:
        parse_study(text.replace("speed_kmh: 200", "speed_kmh: 1e9"), "quick_1e9.yaml")
    assert "not a valid number" not in str(caught.value)
    assert caught.value.field is not None and "speed_kmh" in caught.value.field


def test_an_experiment_takes_exponent_numbers(tmp_path: Path):
    shipped = experiments_dir() / "free_decay_friction.yaml"
    text = shipped.read_text(encoding="utf-8")
    data = (shipped.parent / "../measurements/free_decay_friction.csv").resolve()
    text = text.replace("../measurements/free_decay_friction.csv", str(data))
    text = text.replace("bias_fraction: 0.005", "bias_fraction: 5e-3")
    text = text.replace("stiffness_N_per_m: 1000.0", "stiffness_N_per_m: 1e3")
    path = tmp_path / "decay.yaml"
    path.write_text(text, encoding="utf-8")
    exp = load_experiment(path)
    assert exp.sensor.bias_fraction == 0.005
    assert exp.suspension.stiffness_N_per_m == 1000.0


def test_a_parameter_set_takes_exponent_numbers(tmp_path: Path):
    text = (parameter_set_dir() / "larsson_drugge_table1.yaml").read_text(encoding="utf-8")
    marker = "stiffness_N_per_m: {value: 1000.0,"
    assert marker in text
    path = tmp_path / "set.yaml"
    path.write_text(text.replace(marker, "stiffness_N_per_m: {value: 1.1e3,", 1), "utf-8")
    assert load_parameter_set(path).to_dict()["head_suspension.stiffness_N_per_m"] == 1100.0
