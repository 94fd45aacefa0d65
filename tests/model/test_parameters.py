"""(f) Parameter sets: loading, sources, overrides and bad input → InputError."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import pytest
import yaml

from panto_doe.errors import InputError
from panto_doe.model import (
    RunConditions,
    list_parameter_sets,
    load_parameter_set,
    load_table2_ranges,
)
from panto_doe.model.parameters import PARAMETER_SET_DIR, VALID_PATHS, table2_range
from panto_doe.model.suspension import (
    OPTIONAL_SUSPENSION_FIELDS,
    SUSPENSION_FIELDS,
    HeadSuspension,
)

REQUIRED_HEAD_SUSPENSION = (
    "preload_N",
    "stiffness_N_per_m",
    "end_stop_distance_m",
    "end_stop_stiffness_N_per_m",
    "viscous_damping_Ns_per_m",
    "friction_N",
    "friction_regularisation_velocity_m_per_s",
    "end_stop_smoothing_m",
    "progressive_stiffness_N_per_m3",
    "quadratic_damping_Ns2_per_m2",
)
SEED_TABLE1 = {  # transcribed from the paper's Table 1
    "head_suspension.stiffness_N_per_m": 1000.0,
    "head_suspension.end_stop_stiffness_N_per_m": 7550.0,
    "head_suspension.end_stop_distance_m": 0.0335,
    "head_suspension.viscous_damping_Ns_per_m": 2.6,
    "head_suspension.friction_N": 0.15,
    "frame.frame_damping_Ns_per_m": 63.5,
    "frame.static_uplift_N": 50.0,
    "frame.aero_uplift_coefficient_N_per_kmh2": 0.00105,
    "catenary.mass_kg": 25.0,
    "catenary.damping_Ns_per_m": 5.0,
}


def test_table1_values_and_sources():
    p = load_parameter_set("larsson_drugge_table1")
    assert "larsson_drugge_table1" in list_parameter_sets()
    values = p.to_dict()
    for path, value in SEED_TABLE1.items():
        assert values[path] == value
        assert p.source(path).startswith("Larsson & Drugge Table 1")
    for name in REQUIRED_HEAD_SUSPENSION:
        assert f"head_suspension.{name}" in values
    for path in VALID_PATHS:
        src = p.source(path)
        assert src.startswith(
            ("Larsson & Drugge", "assumed:", "calibrated:", "Trafikverket", "Norwegian", "EN ")
        ), path
    assert values["catenary.mass_variation"] == 0.0
    assert pickle.loads(pickle.dumps(p)) == p


def test_table2_ranges():
    ranges = load_table2_ranges()
    assert {k: (r.path, r.low, r.high) for k, r in ranges.items()} == {
        "C": ("head_suspension.viscous_damping_Ns_per_m", 1.0, 10.0),
        "K": ("head_suspension.stiffness_N_per_m", 950.0, 1250.0),
        "F": ("head_suspension.friction_N", 0.1, 1.0),
        "S": ("head_suspension.end_stop_distance_m", 0.03, 0.04),
    }


def test_a_set_gives_the_suspension_fields_a_rig_may_leave_out(tmp_path: Path):
    """The rig's defaults of :class:`HeadSuspension` do not stand in for a parameter set's
    value: a set without one of those fields is refused."""
    assert SUSPENSION_FIELDS[:2] == ("preload_N", "stiffness_N_per_m")
    assert {*SUSPENSION_FIELDS, *OPTIONAL_SUSPENSION_FIELDS} == {
        f.name for f in dataclasses.fields(HeadSuspension)
    }
    document = yaml.safe_load((PARAMETER_SET_DIR / "larsson_drugge_table1.yaml").read_text())
    for name in OPTIONAL_SUSPENSION_FIELDS:
        del document["parameters"]["head_suspension"][name]
    path = tmp_path / "no_options.yaml"
    path.write_text(yaml.safe_dump(document), encoding="utf-8")
    with pytest.raises(InputError, match="missing parameter"):
        load_parameter_set(path)


def test_table2_range_by_path():
    assert table2_range("head_suspension.friction_N") == (0.1, 1.0)
    with pytest.raises(InputError, match="no range"):
        table2_range("head_suspension.preload_N")


def test_overrides_apply_and_keep_original():
    p = load_parameter_set("larsson_drugge_table1")
    q = p.with_overrides(
        {"head_suspension.viscous_damping_Ns_per_m": 10, "catenary.presag_m": 0.05}
    )
    assert q.head_suspension.viscous_damping_Ns_per_m == 10.0
    assert q.catenary.presag_m == 0.05
    assert p.head_suspension.viscous_damping_Ns_per_m == 2.6
    assert q.source("catenary.presag_m") == "override"


@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        (
            {"head_suspension.viscous_damping_Ns_per_mm": 1.0},
            "head_suspension.viscous_damping_Ns_per_m",
        ),
        ({"head_suspension.viscous_damping_Ns_per_m": -1.0}, ">= 0"),
        ({"head_suspension.friction_N": "a lot"}, "number"),
        ({"head_suspension.friction_N": True}, "number"),
        ({"catenary.span_length_m": 0.0}, "> 0"),
        ({"catenary.presag_m": float("nan")}, "finite"),
        ({"frame.nonsense": 1.0}, "frame."),
    ],
)
def test_bad_overrides_raise_input_error(overrides, fragment):
    p = load_parameter_set("larsson_drugge_table1")
    with pytest.raises(InputError) as info:
        p.with_overrides(overrides)
    assert fragment in str(info.value)


def test_bad_files_raise_input_error(tmp_path: Path):
    with pytest.raises(InputError, match="did you mean 'larsson_drugge_table1'"):
        load_parameter_set("larsson_druge_table1")
    doc = yaml.safe_load((PARAMETER_SET_DIR / "larsson_drugge_table1.yaml").read_text())
    del doc["parameters"]["catenary"]["presag_m"]["source"]
    bad = tmp_path / "no_source.yaml"
    bad.write_text(yaml.safe_dump(doc))
    with pytest.raises(InputError, match=r"catenary\.presag_m"):
        load_parameter_set(bad)
    doc["parameters"]["catenary"]["presag_m"]["source"] = "assumed: test"
    doc["parameters"]["catenary"]["typo_m"] = {"value": 1.0, "source": "x"}
    bad.write_text(yaml.safe_dump(doc))
    with pytest.raises(InputError, match=r"catenary\.typo_m"):
        load_parameter_set(bad)


def test_bad_run_conditions_raise_input_error():
    with pytest.raises(InputError, match="eval_spans"):
        RunConditions(speed_kmh=220, n_spans=12, eval_spans=(7, 5))
    with pytest.raises(InputError, match="speed_kmh"):
        RunConditions(speed_kmh=-1)
    with pytest.raises(InputError, match="did you mean 'time_step_s'"):
        RunConditions.from_dict({"speed_kmh": 220, "time_step": 1e-3})
    with pytest.raises(InputError, match="force_backend"):
        RunConditions(speed_kmh=220, force_backend="fortran")
