"""Parameter sets choose their pantograph and catenary kinds; groups can be borrowed."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from panto_doe.errors import InputError
from panto_doe.model import load_parameter_set
from panto_doe.model.parameters import PARAMETER_SET_DIR


def _write(tmp_path: Path, name: str, parameters: dict) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"name": name, "parameters": parameters}), encoding="utf-8")
    return path


def _reference_block() -> dict:
    text = (PARAMETER_SET_DIR / "en50318_2002_reference.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)["parameters"]


def test_kinds_and_paths_depend_on_the_set():
    lumped = load_parameter_set("larsson_drugge_table1")
    fe = load_parameter_set("en50318_2002_reference")
    assert (lumped.pantograph_kind, lumped.catenary_kind) == ("wbl88", "lumped")
    assert (fe.pantograph_kind, fe.catenary_kind) == ("lumped_mass", "fe")
    assert "catenary.mass_kg" in lumped.to_dict() and "catenary.mass_kg" not in fe.to_dict()
    with pytest.raises(InputError, match=r"did you mean 'catenary\.contact_wire_tension_N'"):
        fe.with_overrides({"catenary.contact_wire_tension": 1.0})
    with pytest.raises(InputError, match=r"catenary\.mass_kg"):
        fe.with_overrides({"catenary.mass_kg": 25.0})  # a lumped path on an FE line


def test_unknown_catenary_model_is_named(tmp_path):
    block = _reference_block()
    block["catenary"]["model"] = "modal"
    with pytest.raises(InputError, match=r"catenary.model.*allowed: lumped, fe"):
        load_parameter_set(_write(tmp_path, "bad_model", block))


def test_borrowed_groups_keep_values_and_sources():
    p = load_parameter_set("larsson_drugge_table1_fe")
    base, line = (
        load_parameter_set("larsson_drugge_table1"),
        load_parameter_set("en50318_2002_reference"),
    )
    assert p.head_suspension == base.head_suspension and p.catenary == line.catenary
    assert p.source("head_suspension.stiffness_N_per_m") == "Larsson & Drugge Table 1 (K)"
    assert p.source("catenary.span_length_m") == line.source("catenary.span_length_m")


def test_borrowing_cycle_and_missing_group_are_input_errors(tmp_path):
    a = _write(tmp_path, "a", {"catenary": {"from": str(tmp_path / "b.yaml")}})
    _write(tmp_path, "b", {"catenary": {"from": str(a)}})
    with pytest.raises(InputError, match="cycle"):
        load_parameter_set(a)
    c = _write(tmp_path, "c", {"frame": {"from": "en50318_2002_reference"}})
    with pytest.raises(InputError, match="has no group 'frame'"):
        load_parameter_set(c)


def test_a_borrowed_line_read_as_its_reduction_keeps_every_value():
    """``catenary: {from: NAME, model: fe_modal}``: the same line's values, another kind."""
    reduced = load_parameter_set("larsson_drugge_table1_fe_modal")
    full = load_parameter_set("larsson_drugge_table1_fe")
    assert (full.catenary_kind, reduced.catenary_kind) == ("fe", "fe_modal")
    assert reduced.to_dict() == full.to_dict()
    assert reduced.source("catenary.span_length_m") == full.source("catenary.span_length_m")


def test_a_borrowed_line_read_as_a_kind_of_other_fields_is_refused(tmp_path):
    line = {"from": "en50318_2002_reference"}
    block = {"catenary": {**line, "model": "lumped"}, "lumped_pantograph": line}
    path = _write(tmp_path, "odd", block)
    with pytest.raises(InputError, match=r"catenary\.model.*other fields than a lumped line"):
        load_parameter_set(path)
    extra = _write(tmp_path, "extra", {"frame": {"from": "larsson_drugge_table1", "model": "fe"}})
    with pytest.raises(InputError, match="a borrowed group holds only 'from: NAME'"):
        load_parameter_set(extra)
