"""Messages in the user's terms: what a study file's field allows (the schema's descriptions,
shown in every error about that field) names no internal module, constant or function."""

from __future__ import annotations

import re

import pytest

from panto_doe.errors import InputError
from panto_doe.resources import shipped_studies
from panto_doe.schema_base import StrictModel
from panto_doe.study import parse_study, schema

INTERNAL = re.compile(r"panto_doe\.|\b[A-Z][A-Z0-9]*_[A-Z0-9_]+\b|\w+\(\)|\.py\b")


def _models() -> list[type[StrictModel]]:
    return [
        value
        for value in vars(schema).values()
        if isinstance(value, type) and issubclass(value, StrictModel) and value is not StrictModel
    ]


@pytest.mark.parametrize("model", _models(), ids=lambda m: m.__name__)
def test_field_descriptions_name_nothing_internal(model):
    for name, field in model.model_fields.items():
        assert not INTERNAL.search(field.description or ""), (model.__name__, name)


@pytest.mark.parametrize(
    ("old", "new"), [("n_spans: 5", "n_spans: 2"), ("n_spans: 5", "time_step_s: 1.0")]
)
def test_a_bad_run_field_is_explained_without_internals(old, new):
    text = shipped_studies()["quick_check"].read_text(encoding="utf-8").replace(old, new)
    with pytest.raises(InputError) as caught:
        parse_study(text, "quick.yaml")
    assert not INTERNAL.search(str(caught.value)), str(caught.value)
