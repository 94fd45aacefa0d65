"""``candidates:`` of an experiment file: the effects to search, checked against the kind's
candidate effects before any fit (unknown name → InputError naming file, field, value and
the names allowed), and the search limited to them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from panto_doe.discrepancy.candidates import candidate_names, restrict
from panto_doe.discrepancy.effects import effects_for
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.workflow import diagnose
from panto_doe.errors import InputError
from panto_doe.resources import experiments_dir


def _experiment(tmp_path: Path, name: str, extra: str) -> Path:
    """The shipped experiment ``name`` with its data path made absolute, plus ``extra``."""
    shipped = experiments_dir() / f"{name}.yaml"
    text = re.sub(
        r"data: (\S+)",
        lambda m: f"data: {(shipped.parent / m.group(1)).resolve()}",
        shipped.read_text(encoding="utf-8"),
    )
    path = tmp_path / f"{name}.yaml"
    path.write_text(text + extra, encoding="utf-8")
    return path


def test_absent_means_every_candidate(tmp_path):
    assert load_experiment(_experiment(tmp_path, "free_decay_friction", "")).candidates == ()


def test_named_candidates_are_kept_in_order(tmp_path):
    path = _experiment(tmp_path, "free_decay_friction", "candidates: [stiffness, friction]\n")
    assert load_experiment(path).candidates == ("stiffness", "friction")


@pytest.mark.parametrize(
    ("extra", "field", "value"),
    [
        ("candidates: [friction, frictoin]\n", "candidates[1]", "frictoin"),
        ("candidates: [aero_uplift]\n", "candidates[0]", "aero_uplift"),  # a line-test effect
        ("candidates: [friction, friction]\n", "candidates[1]", "friction"),
        ("candidates: friction\n", "candidates", "friction"),
        ("candidates: []\n", "candidates", []),
    ],
)
def test_bad_candidates_name_file_field_value_and_allowed(tmp_path, extra, field, value):
    path = _experiment(tmp_path, "free_decay_friction", extra)
    with pytest.raises(InputError) as caught:
        load_experiment(path)
    error = caught.value
    assert (error.file, error.field, error.value) == (str(path), field, value)
    assert error.line == len(path.read_text(encoding="utf-8").splitlines())  # the last line
    if field != "candidates[1]" or value != "friction":
        assert "viscous_damping" in error.allowed and "sensor_delay" in error.allowed
    assert "did you mean 'friction'" in str(error) or value != "frictoin"


def test_a_line_test_takes_its_own_effects(tmp_path):
    path = _experiment(
        tmp_path, "line_test_aero_uplift", "candidates: [aero_uplift, sensor_inertia]\n"
    )
    assert load_experiment(path).candidates == ("aero_uplift", "sensor_inertia")


def test_a_driven_experiment_takes_candidates(tmp_path):
    assert "sensor_gain" in candidate_names("driven")
    path = _experiment(tmp_path, "silverbox", "candidates: [stiffness, sensor_gain]\n")
    assert load_experiment(path).candidates == ("stiffness", "sensor_gain")


def test_restrict_keeps_the_named_effects_only():
    library = effects_for("free_decay")
    assert restrict(library, ()) == library
    assert [e.name for e in restrict(library, ("stiffness", "friction"))] == [
        "friction",
        "stiffness",
    ]


def test_the_search_tries_only_the_candidates(tmp_path):
    path = _experiment(tmp_path, "free_decay_friction", "candidates: [friction, stiffness]\n")
    _, outcome = diagnose(load_experiment(path))
    tried = {name for c in outcome.candidates for name in c.name.split("+")}
    assert tried <= {"friction", "stiffness"} and "friction" in tried


def test_an_effect_the_model_cannot_take_is_refused_not_dropped(tmp_path):
    """A lumped line has no FE contact-wire mass: naming it is an error before any fit,
    listing the effects this record's model takes."""
    path = _experiment(
        tmp_path, "line_test_aero_uplift", "candidates: [aero_uplift, contact_wire_mass]\n"
    )
    with pytest.raises(InputError) as caught:
        diagnose(load_experiment(path))
    error = caught.value
    assert (error.file, error.field, error.value) == (
        str(path),
        "candidates",
        ["contact_wire_mass"],
    )
    allowed = error.allowed.split(", ")
    assert "aero_uplift" in allowed and "contact_wire_mass" not in allowed
