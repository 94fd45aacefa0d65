"""Source classes of parameter values: the reference set's, the loader's rules, the counts.

A value's ``class`` (standard, literature, public implementation, assumed) says what kind of
source stands behind it; the EN 50318 reference set classes every input, and the en50318
printout and report count them (docs/validation.md).
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest
import yaml

from panto_doe.errors import InputError
from panto_doe.model import load_parameter_set
from panto_doe.model.parameters import PARAMETER_SET_DIR, SOURCE_CLASSES
from panto_doe.study import validate
from panto_doe.study.en50318 import Validation, counts_text

REFERENCE = "en50318_2002_reference"
REFERENCE_TEXT = (PARAMETER_SET_DIR / f"{REFERENCE}.yaml").read_text(encoding="utf-8")


def test_every_reference_input_has_a_class_and_none_is_the_standard():
    p = load_parameter_set(REFERENCE)
    assert set(p.source_classes) == set(p.sources)  # every value classed
    counts = p.source_class_counts()
    assert sum(counts.values()) == len(p.sources) and set(counts) == set(SOURCE_CLASSES)
    # Annex A could not be read (docs/en50318_reference_sources.md): no value may claim it
    assert counts["standard"] == 0


def test_reference_classes_of_the_inputs_the_standard_does_not_give():
    p = load_parameter_set(REFERENCE)
    # no source gives an EN 50318 contact stiffness: an assumption, and cited to no note
    assert p.source_classes["catenary.contact_stiffness_N_per_m"] == "assumed"
    # the 2015 benchmark's values, as one open UI gives them
    for path in (
        "catenary.encumbrance_m",
        "catenary.contact_wire_clamp_mass_kg",
        "catenary.messenger_wire_clamp_mass_kg",
    ):
        assert p.source_classes[path] == "public implementation"
        assert "vivek-nexus/pantograph-catenary-model-ui" in p.source(path)
    for path, name in p.source_classes.items():
        if name == "public implementation":  # names the repository
            assert re.search(r"faraway|vivek-nexus", p.source(path)), path


def test_no_source_names_a_machine_path_or_an_issue():
    for path in PARAMETER_SET_DIR.glob("*.yaml"):  # a path of one machine helps no reader
        assert not re.search(r"/(work|tmp|home|root)/", path.read_text(encoding="utf-8"))
    assert not re.search(r"\bissue \d", REFERENCE_TEXT)  # a source, not a tracker


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "set.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _entry_edit(old: str, new: str) -> str:
    assert REFERENCE_TEXT.count(old) == 1, old
    return REFERENCE_TEXT.replace(old, new)


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        (  # not one of the four
            "steady_arm_mass_kg: {value: 1.0, class: assumed,",
            "steady_arm_mass_kg: {value: 1.0, class: guessed,",
            "catenary.steady_arm_mass_kg.class",
            "unknown source class",
        ),
        (  # 'assumed' without its reason
            "steady_arm_stiffness_N_per_m: {value: 300.0, class: public implementation,",
            "steady_arm_stiffness_N_per_m: {value: 300.0, class: assumed,",
            "catenary.steady_arm_stiffness_N_per_m.class",
            "disagree",
        ),
        (  # an assumption called something else
            "steady_arm_mass_kg: {value: 1.0, class: assumed,",
            "steady_arm_mass_kg: {value: 1.0, class: literature,",
            "catenary.steady_arm_mass_kg.class",
            "disagree",
        ),
        (  # the standard, not quoted
            "span_length_m: {value: 60.0, class: public implementation,",
            "span_length_m: {value: 60.0, class: standard,",
            "catenary.span_length_m.source",
            "quotes the standard",
        ),
        (  # one value of a classed set without a class
            "presag_m: {value: 0.055, class: public implementation,",
            "presag_m: {value: 0.055,",
            "catenary.presag_m.class",
            "classes every value",
        ),
    ],
)
def test_bad_class_names_the_field(tmp_path, old, new, field, words):
    with pytest.raises(InputError) as info:
        load_parameter_set(_write(tmp_path, _entry_edit(old, new)))
    assert info.value.field == field and words in str(info.value)


def test_a_quoted_standard_value_loads(tmp_path):
    text = _entry_edit(
        'span_length_m: {value: 60.0, class: public implementation, source: "',
        "span_length_m: {value: 60.0, class: standard, source: \"EN xxx A.1: 'span 60 m'; ",
    )
    p = load_parameter_set(_write(tmp_path, text))
    assert p.source_class_counts()["standard"] == 1


def test_overrides_and_borrowed_groups_in_the_counts(tmp_path):
    base = load_parameter_set(REFERENCE).source_class_counts()
    changed = (
        load_parameter_set(REFERENCE)
        .with_overrides({"catenary.steady_arm_mass_kg": 2.0})
        .source_class_counts()
    )
    assert changed["assumed"] == base["assumed"] - 1 and changed["override"] == 1
    # a set without classes borrowing the classed catenary: its own values are unclassed
    doc = yaml.safe_load(REFERENCE_TEXT)
    doc["parameters"] = {
        "lumped_pantograph": {
            k: {"value": v["value"], "source": v["source"]}
            for k, v in doc["parameters"]["lumped_pantograph"].items()
        },
        "catenary": {"from": REFERENCE},
    }
    path = _write(tmp_path, yaml.safe_dump(doc))
    counts = load_parameter_set(path).source_class_counts()
    assert counts["unclassed"] == 5 and sum(counts.values()) == sum(base.values())
    assert load_parameter_set("larsson_drugge_table1").source_class_counts() == {}


def test_printout_counts_each_class():
    counts = load_parameter_set(REFERENCE).source_class_counts()
    rows = pd.DataFrame({"inside": [True, False]})
    line = Validation(rows, Path("out"), counts).summary()
    assert line.startswith("1 of 2 inside; inputs by source class: standard 0, literature 0, ")
    for name, n in counts.items():
        assert f"{name} {n}" in line
    assert counts_text({}) == "none classed"


STUDIES = Path(__file__).parents[2] / "studies"
MISSES_STUDIES = ("en50318_misses_250kmh", "en50318_misses_300kmh")


@pytest.mark.parametrize("name", MISSES_STUDIES)
def test_misses_study_varies_uncertain_inputs_around_the_set(name):
    loaded, _ = validate(STUDIES / f"{name}.yaml")
    study = loaded.study
    p = load_parameter_set(REFERENCE)
    values = p.to_dict()
    for factor in study.factors:  # an input without a firm source, its set value inside
        assert p.source_classes[factor.path] in ("assumed", "public implementation")
        assert factor.low <= values[factor.path] <= factor.high, factor.name
    quantities = {f"total.{q}" for q in ("mean_N", "std_N", "stat_max_N", "stat_min_N")}
    quantities |= {"total.max_N", "total.min_N", "uplift_at_support_max_mm"}
    # the EN 50318 quantities of its speed but contact loss (0 in every run: in runs.csv)
    assert set(study.responses) == quantities
    assert study.run.n_spans == 10 and list(study.run.eval_spans) == [4, 6]
    assert study.run.time_step_s is not None  # explicit: the default step may move
    assert study.run.lowpass_hz == 20.0  # EN 50318 reads the 0-20 Hz force
