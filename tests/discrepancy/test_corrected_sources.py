"""Sources in ``corrected_model.yaml`` and in the shipped parameter sets: a value
is credited to the experiment file only when the file gives it, and every file a source
cites exists in the project."""

from __future__ import annotations

import re
from pathlib import Path

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.rig_kind import rig_outputs
from panto_doe.model import list_parameter_sets, load_parameter_set
from panto_doe.model.suspension import HeadSuspension

ROOT = Path(__file__).parents[2]
EXPERIMENT = ROOT / "data" / "experiments" / "free_decay_friction.yaml"
#: A file of this project cited in a source (other repositories are cited by their name).
CITED_FILE = re.compile(
    r"(?<![\w/])(?:data|docs|notes|scripts|src|studies|tests|benchmarks)/[\w./-]+\.(?:md|py|yaml)"
)


def test_only_values_the_experiment_gives_are_credited_to_it():
    exp = load_experiment(EXPERIMENT)
    values = {**HeadSuspension(**vars(exp.suspension)).to_dict(), "friction_N": 0.31}
    outputs = rig_outputs(exp, {name: f"head_suspension.{name}" for name in values})
    summary = {"fitted": {"friction_N": 0.31}, "named_effect": "friction", "verdict": "explained"}
    doc = outputs.corrected_doc(values, summary)
    suspension = doc["parameters"]["head_suspension"]
    base = load_parameter_set("larsson_drugge_table1")
    for name, entry in suspension.items():
        if name == "friction_N":
            assert entry["source"].startswith("discrepancy: fitted (friction)")
        elif name in exp.suspension_given:
            assert entry["source"] == f"experiment file {EXPERIMENT.name}", name
        else:  # rig defaults (end_stop_smoothing_m, top_stop_stiffness_N_per_m, ...)
            path = f"head_suspension.{name}"
            assert entry == {"value": base.to_dict()[path], "source": base.source(path)}, name
    assert "end_stop_smoothing_m" not in exp.suspension_given


def test_parameter_sources_cite_files_of_the_project():
    for name in list_parameter_sets():
        params = load_parameter_set(name)
        for path in params.to_dict():
            for cited in CITED_FILE.findall(params.source(path)):
                assert (ROOT / cited).exists(), f"{name} {path}: cites {cited}"
