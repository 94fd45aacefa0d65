"""The discrepancy report opens with a headline (the named effect with its value and unit,
the gap closed, the held-out check), then the measured-vs-model figure; a record's
parameters are shown in the record's own quantities and units."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from panto_doe.discrepancy.outputs import headline, quantity, write_report


@pytest.mark.parametrize(
    ("name", "unit", "shown"),
    [
        ("mass_kg", "V·s^2/V", ("mass", "s^2")),  # a record in volts: no kg
        ("stiffness_N_per_m", "V/V", ("stiffness", "")),  # a ratio: no unit
        ("stiffness_N_per_m", "N/m", ("stiffness_N_per_m", "N/m")),
        ("friction_N", "", ("friction_N", "N")),  # the unit from the name
        ("sensor_gain", "", ("sensor_gain", "")),
    ],
)
def test_quantities_in_the_records_units(name, unit, shown):
    assert quantity(name, unit) == shown


def _summary(**extra) -> dict:
    summary = {
        "experiment": "rig.yaml",
        "kind": "driven",
        "verdict": "explained",
        "named_effect": "stiffness",
        "category": "parameter_drift",
        "fitted": {"stiffness_N_per_m": 2.5, "mass_kg": 4.9e-5},
        "parameter_units": {"stiffness_N_per_m": "V/V", "mass_kg": "V·s^2/V"},
        "gap_before": 0.2,
        "gap_after": 0.01,
        "gap_before_raw": 0.21,
        "gap_after_raw": 0.02,
        "gap_definition": "nrmse",
        "margins": {"delta_bic": 10.0, "systematic_closure": 0.8},
        "candidates": [
            {"name": "stiffness", "delta_bic": -50.0, "gap_after": 0.01, "fitted": {}},
        ],
        "notes": [],
    }
    return {**summary, **extra}


def test_the_headline_names_value_unit_gap_and_held_out_check():
    lines = headline(_summary())
    assert lines[0] == "Missing from the model: stiffness — stiffness = 2.5, mass = 4.9e-05 s^2"
    assert "gap closed 95%" in lines[1]
    assert lines[2] == "No held-out record to check the corrected model on"
    held = {"before": 0.3, "after": 0.03, "rms_before": 0.5, "rms_after": 0.05, "unit": "V"}
    assert headline(_summary(validation_gap=held))[2] == (
        "Held-out record: gap closed 90% (0.3 → 0.03); RMS error 0.5 → 0.05 V"
    )
    assert headline(_summary(verdict="nothing_missing"))[0].startswith("Nothing missing")


def test_the_measured_vs_model_figure_comes_before_the_verdict_and_tables(tmp_path: Path):
    figure = Figure()
    figure.add_subplot().plot(np.arange(3))
    figure.savefig(tmp_path / "comparison.png")
    page = write_report(_summary(), tmp_path).read_text(encoding="utf-8")
    body = page.split("<body>", 1)[1]  # the style and the contents name the sections too
    sections = ("<ul class=headline", "comparison.png", "<h2>Verdict", "<h2>Candidates")
    order = [body.index(s) for s in sections]
    assert order == sorted(order)
    assert "mass_kg" not in page.split("<h2>Candidates")[0]  # the record's quantity: mass
