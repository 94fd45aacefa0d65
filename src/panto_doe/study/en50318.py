"""``panto-doe en50318``: the EN 50318:2002 reference model against its acceptance ranges.

Runs the reference parameter set (``en50318_2002_reference``: FE catenary, two-mass
pantograph) at each speed of the ranges file on a 10-span line (the reference model's span
count), statistics of the 0–20 Hz contact force over the two middle spans, and writes into
the output folder: ``en50318.csv`` (``speed_kmh, quantity, value, low, high, inside``),
``timeseries_{v}kmh.csv``, ``metrics_{v}kmh.json``, ``sources.csv`` (every input with its
value, source class and source), the figures (contact force with the evaluation window;
uplift at every support) and ``report.html``, which with the command's printout gives the
count of the inputs of each source class (``standard``, ``literature``, ``public
implementation``, ``assumed``). Every value in the ranges file is transcribed with its
citation (``data/en50318_2002_ranges.yaml``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from panto_doe import resources
from panto_doe.io import atomic_write_text, output_folder

REFERENCE_SET = "en50318_2002_reference"
REFERENCE_SPANS = 10  # the reference line's span count (docs/en50318_reference_sources.md)
#: Band [Hz] of the reference runs, set here and not left to the default: EN 50318 evaluates
#: the contact force 0–20 Hz. The step is the one verified for that band on the FE line, whose
#: cells include this run's 16 quantities (docs/time_steps.md).
REFERENCE_LOWPASS_HZ = 20.0  # EN 50318 evaluates the contact force 0-20 Hz
RESULT_FILE = "en50318.csv"
RANGES_NAME = "en50318_2002_ranges.yaml"  # in the package data (panto_doe.resources)
SOURCES_FILE = "sources.csv"


@dataclass(frozen=True)
class Validation:
    """Rows of ``en50318.csv``, the inputs' source-class counts and where the files went;
    ``passed`` when all rows are inside."""

    rows: pd.DataFrame
    out_dir: Path
    source_counts: dict[str, int]

    @property
    def passed(self) -> bool:
        return bool(self.rows["inside"].all())

    def summary(self) -> str:
        """One line: how many quantities are inside, the inputs by source class, the files."""
        inside = int(self.rows["inside"].sum())
        return (
            f"{inside} of {len(self.rows)} inside; inputs by source class: "
            f"{counts_text(self.source_counts)}; {self.out_dir / RESULT_FILE}, "
            f"report {self.out_dir / 'report.html'}"
        )


def counts_text(counts: dict[str, int]) -> str:
    """``"standard 0, literature 0, ..."``, or "none classed" for a set without classes."""
    return ", ".join(f"{name} {n}" for name, n in counts.items()) or "none classed"


def load_ranges(path: Path | None = None) -> dict[str, Any]:
    """The acceptance ranges: ``{"source", "speeds_kmh", "quantities": {q: {...}}}``."""
    path = path or resources.data_dir() / RANGES_NAME
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def _value(metrics: dict[str, Any], quantity: str) -> float:
    if quantity == "loss_percent":
        return 100.0 * metrics["total"]["loss_share"]
    if quantity in metrics["total"]:
        return float(metrics["total"][quantity])
    return float(metrics[quantity])


def _rows(speed_kmh: float, metrics: dict[str, Any], ranges: dict[str, Any]) -> list[dict]:
    rows = []
    for quantity, spec in ranges["quantities"].items():
        low, high = spec[int(speed_kmh)]
        value = _value(metrics, quantity)
        rows.append(
            {
                "speed_kmh": speed_kmh,
                "quantity": quantity,
                "value": value,
                "low": low,
                "high": high,
                "inside": bool(low <= round(value, 1) <= high),
            }
        )
    return rows


def validate_reference(
    out: str | Path,
    overrides: dict[str, float] | None = None,
    parameter_set: str = REFERENCE_SET,
) -> Validation:
    """Run the reference model at every speed of the ranges and write the results folder.

    A value is inside when, rounded to 0.1 (the ranges' resolution is 1 N, 1 mm), it lies
    within [low, high].
    """
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds),
    # the report matplotlib
    from panto_doe.figure_files import write_figure
    from panto_doe.model import RunConditions, load_parameter_set, simulate
    from panto_doe.model.filters import lowpass
    from panto_doe.report.en50318_page import support_uplift_figure, validation_report
    from panto_doe.report.figures import contact_force_figure

    ranges = load_ranges()
    parameters = load_parameter_set(parameter_set).with_overrides(dict(overrides or {}))
    folder = output_folder(out)
    rows, figures = [], []
    span = parameters.catenary.span_length_m
    for speed in ranges["speeds_kmh"]:
        run = RunConditions.from_dict(
            {
                "speed_kmh": float(speed),
                "n_spans": REFERENCE_SPANS,
                "lowpass_hz": REFERENCE_LOWPASS_HZ,
            }
        )
        result = simulate(parameters, run)
        stem = f"{int(speed)}kmh"
        atomic_write_text(folder / f"timeseries_{stem}.csv", result.timeseries.to_csv(index=False))
        document = json.dumps(result.metrics_document(), indent=2)
        atomic_write_text(folder / f"metrics_{stem}.json", document)
        window = (run.eval_spans[0] * span, run.eval_spans[1] * span)
        ts = result.timeseries
        corner = run.lowpass_hz
        smooth = lowpass(ts["time_s"].to_numpy(), ts["contact_force_total_N"].to_numpy(), corner)
        label = f"0-{corner:g} Hz (statistics)"
        fig = contact_force_figure(ts, result.metrics, window, {label: smooth})
        figures.append(
            (
                write_figure(fig, folder / f"contact_force_{stem}")[0],
                f"Contact force at {speed} km/h (raw, and 0-20 Hz as the statistics use it)",
            )
        )
        fig = support_uplift_figure(result.timeseries, span, run.eval_spans)
        figures.append(
            (
                write_figure(fig, folder / f"uplift_{stem}")[0],
                f"Contact-wire uplift at the supports, {speed} km/h",
            )
        )
        rows += _rows(speed, result.metrics, ranges)
    table = pd.DataFrame(rows)
    atomic_write_text(folder / RESULT_FILE, table.to_csv(index=False))
    sources = pd.DataFrame(
        [
            {
                "parameter": k,
                "value": v,
                "class": parameters.source_classes.get(k, ""),
                "source": parameters.source(k),
            }
            for k, v in parameters.to_dict().items()
        ]
    )
    atomic_write_text(folder / SOURCES_FILE, sources.to_csv(index=False))
    counts = parameters.source_class_counts()
    validation_report(
        folder,
        table,
        figures,
        sources,
        ranges["source"],
        overrides or {},
        f"Inputs by source class: {counts_text(counts)}.",
    )
    return Validation(table, folder, counts)
