"""The default statistics band (0–20 Hz for every kind), the Larsson & Drugge studies' raw band,
and the verified-step table read from its one file (the warning for a coarser step:
tests/cli/test_step_warning.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model import time_steps as steps
from panto_doe.model.simulate import compute_metrics
from panto_doe.study.binding import base_run
from panto_doe.study.loading import load_study
from panto_doe.study.lock import statistics_band, step_warning
from panto_doe.study.schema import RunSpec

ROOT = Path(__file__).parents[2]
STEP_FILE = ROOT / "data" / steps.STEP_FILE
#: The studies that reproduce Larsson & Drugge's own figures on the lumped line.
PAPER_STUDIES = ("larsson_drugge_table3", "speed_sweep_fig8", "wear_states_fig9")
SHORT = {"n_spans": 3, "eval_spans": (1, 2)}


@pytest.mark.parametrize(
    ("set_name", "speed_kmh"),
    [("larsson_drugge_table1", 220.0), ("en50318_2002_reference", 250.0)],
    ids=["WBL88 on the lumped line", "two-mass pantograph on the FE line"],
)
def test_default_statistics_are_of_the_0_20_hz_force(set_name: str, speed_kmh: float) -> None:
    parameters = load_parameter_set(set_name)
    result = simulate(parameters, RunConditions(speed_kmh=speed_kmh, **SHORT))
    span = parameters.catenary.span_length_m
    filtered = compute_metrics(result.columns, span, (1, 2), 20.0)
    raw = compute_metrics(result.columns, span, (1, 2), 0.0)
    assert result.run.lowpass_hz == 20.0
    assert result.band["band"] == "contact force 0–20 Hz"
    # the same series and filter: equal to rounding
    assert result.metrics["total"]["std_N"] == pytest.approx(filtered["total"]["std_N"], rel=1e-12)
    # and not the unfiltered σ (the strip modes above 20 Hz carry part of it)
    assert abs(raw["total"]["std_N"] / filtered["total"]["std_N"] - 1) > 1e-3


@pytest.mark.parametrize("name", PAPER_STUDIES)
def test_the_paper_studies_read_the_unfiltered_force(name: str) -> None:
    loaded = load_study(ROOT / "studies" / f"{name}.yaml")
    assert base_run(loaded)["lowpass_hz"] == 0


@pytest.mark.parametrize("name", [f"{n}_fe" for n in PAPER_STUDIES])
def test_the_fe_line_studies_state_the_band_of_their_recorded_results(name: str) -> None:
    loaded = load_study(ROOT / "studies" / f"{name}.yaml")
    assert base_run(loaded)["lowpass_hz"] == 20


def test_the_default_step_is_the_one_in_the_step_file() -> None:
    table = yaml.safe_load(STEP_FILE.read_text(encoding="utf-8"))
    for kind, entry in table["kinds"].items():
        for band, corner in (("filtered", 20.0), ("raw", 0.0)):
            expected = entry[band]["time_step_s"]
            run = RunConditions(speed_kmh=200.0, lowpass_hz=corner).resolved(kind)
            assert run.time_step_s == expected, (kind, band)


def test_a_changed_step_file_changes_the_default_step(monkeypatch: pytest.MonkeyPatch) -> None:
    table = yaml.safe_load(STEP_FILE.read_text(encoding="utf-8"))
    table["kinds"]["lumped"]["filtered"]["time_step_s"] = 4e-4
    monkeypatch.setattr(steps, "step_table", lambda: table)
    assert RunConditions(speed_kmh=200.0).resolved("lumped").time_step_s == 4e-4
    # a step the user set is kept
    assert RunConditions(speed_kmh=200.0, time_step_s=5e-5).resolved("lumped").time_step_s == 5e-5


def test_a_higher_corner_than_20_hz_is_held_to_the_unfiltered_step() -> None:
    assert steps.band_of(20.0) == "filtered" and steps.band_of(10.0) == "filtered"
    assert steps.band_of(0.0) == "raw" and steps.band_of(50.0) == "raw"


class _Built(Exception):
    """Raised by the stand-in catenary ``add``: carries the conditions the model was built on."""


def _conditions_built(
    monkeypatch: pytest.MonkeyPatch, kind_name: str, run: RunConditions
) -> RunConditions:
    """The resolved conditions build_model hands the catenary (its line is not built)."""
    from panto_doe.model import assembly

    def capture(b, params, contacts):
        raise _Built(b.run)

    kind = dataclasses.replace(assembly.CATENARY_KINDS[kind_name], add=capture)
    monkeypatch.setitem(assembly.CATENARY_KINDS, kind_name, kind)
    parameters = load_parameter_set("en50318_2002_reference").with_catenary_kind(kind_name)
    with pytest.raises(_Built) as built:
        assembly.build_model(parameters, run)
    return built.value.args[0]


def test_a_trailing_pantograph_on_the_reduced_line_takes_the_unfiltered_step(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # with a trailing pantograph the reduced line keeps the modes of its wake cut-off
    # (fe_modal.wake_cutoff_hz: at 300 km/h every mode), a band the filtered row was not
    # verified for: the default step is the unfiltered row's, on the line built and in the
    # study's lock; without one, and on the full line, the band read decides
    double = RunConditions(speed_kmh=300.0, trailing_pantographs_m=[200.0])
    single = RunConditions(speed_kmh=300.0)
    raw, filtered = steps.verified_step_s("fe_modal", 0.0), steps.verified_step_s("fe_modal", 20.0)
    assert raw < filtered  # the two rows differ, so the test tells them apart
    assert _conditions_built(monkeypatch, "fe_modal", double).time_step_s == raw
    assert _conditions_built(monkeypatch, "fe_modal", single).time_step_s == filtered
    fe_step = steps.verified_step_s("fe", 20.0)
    assert _conditions_built(monkeypatch, "fe", double).time_step_s == fe_step
    study = SimpleNamespace(run=RunSpec(trailing_pantographs_m=[200.0]))
    band = statistics_band(SimpleNamespace(study=study), "fe_modal")
    assert band["verified_time_step_s"] == band["time_step_s"] == raw
    assert band["band"] == "contact force 0–20 Hz"  # what the statistics read is unchanged
    coarse = RunSpec(trailing_pantographs_m=[200.0], time_step_s=filtered)
    warning = step_warning(SimpleNamespace(study=SimpleNamespace(run=coarse)), "fe_modal")
    assert warning is not None and f"{raw:g} s verified" in warning
