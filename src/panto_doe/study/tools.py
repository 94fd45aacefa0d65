"""Single-run and table tools behind ``panto-doe simulate`` and ``analyze``.

``simulate`` runs the model once and writes ``timeseries.csv`` and ``metrics.json``, and
the contact-force figure when asked; ``analyze`` hands over to the DOE analysis.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text, timeseries_csv
from panto_doe.resources import DEFAULT_PARAMETER_SET
from panto_doe.study.owner import hold_output

if TYPE_CHECKING:
    from panto_doe.model.run import RunConditions
    from panto_doe.model.simulate import SimulationResult

TIMESERIES_FILE = "timeseries.csv"
METRICS_FILE = "metrics.json"
#: ``simulate``'s figure choices → the files written (``contact_force.<format>``). The SVG
#: holds the same picture as the PNG and about doubles the cost of writing it.
FIGURE_FORMATS = {"png": ("png",), "svg": ("svg",), "both": ("png", "svg"), "none": ()}
#: No figure unless asked: importing matplotlib, drawing the samples and writing the PNG
#: cost more than everything else the command does besides the simulation
#: (benchmarks/bench_command.py), and the data files hold it all.
DEFAULT_FIGURE = "none"


def parse_assignments(assignments: Sequence[str], option: str = "--set") -> dict[str, float]:
    """``["head_suspension.friction_N=0.5", ...]`` → ``{path: 0.5, ...}``.

    Raises
    ------
    InputError
        For an item without ``=``, a value that is not a finite number, or a path given
        twice.
    """
    parsed: dict[str, float] = {}
    for item in assignments:
        path, sep, text = item.partition("=")
        path = path.strip()
        if not sep or not path:
            raise InputError(
                "expected PATH=VALUE",
                field=option,
                value=item,
                allowed="e.g. head_suspension.friction_N=0.5",
            )
        try:
            value = float(text)
        except ValueError:
            value = float("nan")
        if value != value or value in (float("inf"), float("-inf")):
            raise InputError(
                "the value is not a finite number",
                field=f"{option} {path}",
                value=text,
                allowed="a number",
            )
        if path in parsed:
            raise InputError("path given twice", field=option, value=path, allowed="each once")
        parsed[path] = value
    return parsed


#: The ``panto-doe simulate`` option of each run condition it sets.
SIMULATE_OPTIONS = {
    "run.n_spans": "--spans",
    "run.eval_spans": "--eval-spans",
    "run.time_step_s": "--time-step",
    "run.lowpass_hz": "--lowpass-hz",
}


def _run_conditions(
    speed_kmh: float,
    n_spans: int | None,
    eval_spans: Sequence[int] | None,
    time_step_s: float | None,
    lowpass_hz: float | None,
) -> RunConditions:
    """The run conditions of ``simulate`` by the model's rules; errors name the option."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model import RunConditions

    given = {
        "n_spans": n_spans,
        "eval_spans": eval_spans,
        "time_step_s": time_step_s,
        "lowpass_hz": lowpass_hz,
    }
    conditions = {
        k: (tuple(v) if k == "eval_spans" else v) for k, v in given.items() if v is not None
    }
    try:
        return RunConditions(speed_kmh=float(speed_kmh), **conditions)
    except InputError as error:
        option = SIMULATE_OPTIONS.get(error.field or "", error.field)
        raise InputError(
            error.message,
            field=f"{option} ({error.field})",
            value=error.value,
            allowed=error.allowed,
        ) from None


def simulate_to_folder(
    out: str | Path,
    *,
    speed_kmh: float,
    parameter_set: str = DEFAULT_PARAMETER_SET,
    overrides: Mapping[str, float] | None = None,
    n_spans: int | None = None,
    eval_spans: Sequence[int] | None = None,
    time_step_s: float | None = None,
    lowpass_hz: float | None = None,
    figure: str = DEFAULT_FIGURE,
) -> tuple[Path, SimulationResult]:
    """Run the model once; write ``timeseries.csv``, ``metrics.json`` and the figure asked for.

    Parameters
    ----------
    out : path
        Output folder (created).
    speed_kmh : float
        Train speed.
    parameter_set : str
        A parameter-set name or a YAML path (e.g. a discrepancy ``corrected_model.yaml``).
    overrides : mapping
        Dotted parameter path → value.
    n_spans, eval_spans, time_step_s, lowpass_hz : optional
        Run conditions; the model's defaults when None (the 0–20 Hz band, the step verified
        for the line and the band).
    figure : {"png", "svg", "both", "none"}
        The contact-force figure's formats (:data:`FIGURE_FORMATS`); "none" (the default,
        :data:`DEFAULT_FIGURE`) writes none.

    Returns
    -------
    (Path, SimulationResult)
        The output folder and the run (its metrics and the band they read).
    """
    if not 0 < speed_kmh <= 600:
        raise InputError(
            "speed out of range", field="--speed", value=speed_kmh, allowed="0 < v ≤ 600 km/h"
        )
    if figure not in FIGURE_FORMATS:
        raise InputError(
            "unknown figure format",
            field="--figure",
            value=figure,
            allowed=", ".join(FIGURE_FORMATS),
        )
    run = _run_conditions(speed_kmh, n_spans, eval_spans, time_step_s, lowpass_hz)
    with hold_output(out, "simulate") as folder:
        # deferred: panto_doe.model is slow to import (scipy, the catenary kinds),
        # the report matplotlib
        from panto_doe.model import load_parameter_set
        from panto_doe.model import simulate as simulate_model
        from panto_doe.model.time_steps import coarse_step_message

        parameters = load_parameter_set(parameter_set).with_overrides(dict(overrides or {}))
        warning = coarse_step_message(parameters.catenary_kind, run.lowpass_hz, run.time_step_s)
        if warning:
            print(warning, file=sys.stderr)
        result = simulate_model(parameters, run)
        span = parameters.catenary.span_length_m
        write_run(folder, result)
        if FIGURE_FORMATS[figure]:
            window = (run.eval_spans[0] * span, run.eval_spans[1] * span)
            write_run_figure(folder, result, window, FIGURE_FORMATS[figure])
    return folder, result


def write_run(folder: Path, result: SimulationResult) -> None:
    """Write the time series (once, as CSV: :func:`panto_doe.io.timeseries_csv`) and the
    metrics of one run into ``folder``."""
    atomic_write_text(folder / TIMESERIES_FILE, timeseries_csv(result.columns))
    document = json.dumps(result.metrics_document(), indent=2)
    atomic_write_text(folder / METRICS_FILE, document + "\n")


def write_run_figure(
    folder: Path, result: SimulationResult, window_m: tuple[float, float], formats: Sequence[str]
) -> None:
    """Write the contact-force figure of one run (evaluation window ``window_m`` shaded)."""
    # deferred: the report's figures load matplotlib, not needed without one
    from panto_doe.figure_files import write_figure
    from panto_doe.report.figures import contact_force_figure

    figure = contact_force_figure(result.columns, result.metrics, window_m)
    write_figure(figure, folder / "contact_force", formats)


def analyze(
    table_csv: str | Path,
    factors: Sequence[str] | None,
    response: str,
    out: str | Path,
    text_levels: Mapping[str, tuple[str, str]] | None = None,
) -> Path:
    """Analyse a design table and write its ``report.html`` (the analysis sections of a
    study's report): a SALib sample beside the ``study.lock.yaml`` of its design by that
    design's analysis (:mod:`panto_doe.study.sample_table`), any other table as a
    two-level design of ``factors`` (:func:`panto_doe.doe.analysis.analyze_table`;
    ``text_levels``: (low, high) of factors given as two text levels, default
    alphabetical)."""
    # deferred: doe.analysis loads statsmodels, scipy.stats and matplotlib
    from panto_doe.doe.analysis import analyze_table
    from panto_doe.study.analysis import response_unit, sample_tables, write_sample_tables
    from panto_doe.study.sample_table import factors_table, read_sample_table, sample_of

    table = Path(table_csv)
    if table.is_dir():
        raise InputError("is a folder, not a file", file=str(table), allowed="a CSV file")
    if not table.is_file():
        raise InputError("file not found", file=str(table), allowed="an existing CSV file")
    sample = sample_of(table, factors)
    # deferred: the report modules load matplotlib
    from panto_doe.report.table_report import build_table_report

    if sample is None:
        with hold_output(out, "analyze") as folder:
            unit = response_unit(response)
            analyze_table(
                table,
                list(factors or ()),
                response,
                folder,
                response_unit=unit,
                text_levels=text_levels,
            )
            build_table_report(Path(folder), table, response)
        return Path(out)
    design = sample.design
    data = read_sample_table(table, sample)
    info, source = dict(design.info), str(table)
    tables = sample_tables(sample.analysis, data, response, info, design.seed, source)
    # after the analysis: a refused table leaves no folder
    with hold_output(out, "analyze") as folder:
        write_sample_tables(tables, folder)
        described = f"{design.kind} sample of {design.n_runs} runs ({sample.lock.name})"
        build_table_report(folder, table, response, factors=factors_table(design), design=described)
    return Path(out)
