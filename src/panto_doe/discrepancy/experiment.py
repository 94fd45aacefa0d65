"""Experiment files of the discrepancy workflow: schema, loading, validation.

An experiment file names the kind of measurement, its CSV file(s) (paths relative to the
YAML), their columns and units, the test conditions and the base model::

    kind: free_decay                       # | force_displacement | line_test
    data: decay.csv
    columns: {time_s: t, displacement_m: z}   # optional: canonical name -> CSV column
    units: {displacement_m: mm}                # optional: unit of a CSV column
    rig: {mass_kg: 0.8, static_load_N: 25, initial_compression_m: 0.025}
    suspension: {preload_N: 10, stiffness_N_per_m: 1000, end_stop_distance_m: 0.0335,
                 end_stop_stiffness_N_per_m: 7550, viscous_damping_Ns_per_m: 2.6,
                 friction_N: 0}
    refit: [stiffness_N_per_m]                 # optional, default none
    sensor: {bias_fraction: 0.01, drift_fraction: 0.01}   # optional sensor accuracy
    tolerance: {preload_N: 0.1}                # optional accuracy of base values (fraction)

For ``line_test`` the base model is ``model: {parameter_set: NAME, overrides: {...}}`` and the
runs are ``runs: [{data: a.csv, speed_kmh: 200}, ...]`` (or ``data`` + ``speed_kmh``), with
optional ``conditions: {n_spans: 4, eval_spans: [1, 3]}`` (default: those the record implies,
see :func:`panto_doe.discrepancy.line_problem.spans_of_record`). Every error is an
:class:`panto_doe.errors.InputError` naming file, field, value and what is allowed.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.discrepancy.experiment_file import (
    FORCE_UNITS,
    LENGTH_UNITS,
    TIME_UNITS,
    Run,
    SensorPrior,
    field_error,
    mapping,
    number,
    out_of_scale,
    refit_names,
    sensor_prior,
    tolerances,
    unknown_field,
)
from panto_doe.errors import InputError
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.parameters import list_parameter_sets, load_parameter_set
from panto_doe.model.rig import RIG_FIELDS, RigConditions
from panto_doe.model.suspension import (
    OPTIONAL_SUSPENSION_FIELDS,
    SUSPENSION_FIELDS,
    HeadSuspension,
)
from panto_doe.resources import DEFAULT_PARAMETER_SET

KINDS: dict[str, tuple[str, ...]] = {
    "free_decay": ("time_s", "displacement_m"),
    "force_displacement": ("time_s", "displacement_m", "force_N"),
    "line_test": ("time_s", "position_m", "contact_force_front_N", "contact_force_rear_N"),
}
_UNITS: dict[str, dict[str, float]] = {
    "time_s": TIME_UNITS,
    "displacement_m": LENGTH_UNITS,
    "position_m": {"m": 1.0, "km": 1e3},
    "force_N": FORCE_UNITS,
    "contact_force_front_N": FORCE_UNITS,
    "contact_force_rear_N": FORCE_UNITS,
}
_TOP_KEYS = {
    "kind",
    "data",
    "columns",
    "units",
    "rig",
    "suspension",
    "parameter_set",
    "refit",
    "sensor",
    "model",
    "runs",
    "speed_kmh",
    "conditions",
    "description",
    "truth",
    "tolerance",
    "candidates",  # read before the kind's own fields (every kind has it)
}
#: Allowed sensor accuracies (bias, drift) as fractions of the measured range: more than
#: zero (the fit bounds the nuisance by it) and at most 20 % (assumed: a sensor worse than
#: that leaves bias and drift free to absorb the missing effect, so no verdict could be
#: trusted; calibrated displacement and load sensors are at 0.1–2 %).
SENSOR_FRACTION = (1e-6, 0.2)
SENSOR_FRACTION_REASON = (
    "beyond 20 % the bias and drift could absorb the effects the workflow looks for"
)


@dataclass(frozen=True)
class Experiment:
    """A validated experiment file."""

    path: Path
    kind: str
    runs: tuple[Run, ...]
    rig: RigConditions | None = None
    suspension: HeadSuspension | None = None
    parameter_set: str | None = None
    overrides: dict[str, float] = field(default_factory=dict)
    refit: tuple[str, ...] = ()
    sensor: SensorPrior = field(default_factory=SensorPrior)
    conditions: dict[str, object] = field(default_factory=dict)
    suspension_given: tuple[str, ...] = ()
    tolerance: dict[str, float] = field(default_factory=dict)
    candidates: tuple[str, ...] = ()


def _read_csv(
    path: Path, fieldname: str, file_value: object, kind: str, columns: dict, units: dict
) -> pd.DataFrame:
    if not isinstance(file_value, str) or not file_value or "\x00" in file_value:
        raise field_error(
            path, fieldname, file_value, "must be a CSV path", "a path relative to the YAML"
        )
    csv_path = (path.parent / file_value).resolve()
    if not csv_path.is_file():
        raise field_error(
            path, fieldname, file_value, f"file not found ({csv_path})", "an existing CSV file"
        )
    try:
        _check_fields(csv_path)
        raw = pd.read_csv(csv_path, skip_blank_lines=False, dtype=str, keep_default_na=False)
    except (csv.Error, pd.errors.ParserError, UnicodeDecodeError, pd.errors.EmptyDataError) as exc:
        raise field_error(
            path, fieldname, file_value, f"not a readable CSV: {exc}", "a CSV file"
        ) from exc
    out = {}
    for canonical in KINDS[kind]:
        name = columns.get(canonical, canonical)
        if not isinstance(name, str) or name not in raw.columns:
            raise field_error(
                path,
                f"columns.{canonical}",
                name,
                f"column missing in {file_value}",
                ", ".join(map(str, raw.columns)),
            )
        values = _finite_column(csv_path, raw[name], str(name))
        if canonical == "time_s":
            _check_increasing(csv_path, values, str(name))
        unit_key = "force_N" if canonical == "force_N" else canonical
        unit = units.get(canonical, next(iter(_UNITS[unit_key])))
        if not isinstance(unit, str) or unit not in _UNITS[unit_key]:
            raise field_error(
                path, f"units.{canonical}", unit, "unknown unit", ", ".join(_UNITS[unit_key])
            )
        out[canonical] = values * _UNITS[unit_key][unit]
    table = pd.DataFrame(out)
    if len(table) < 20:
        raise field_error(path, fieldname, file_value, "too few rows", ">= 20 samples")
    return table


def _check_fields(csv_path: Path) -> None:
    """Every line has as many fields as the header (else pandas would shift or pad them)."""
    with csv_path.open(newline="", encoding="utf-8") as handle:
        rows = csv.reader(handle)
        header = next(rows, [])
        for row in rows:
            if len(row) != len(header):
                raise InputError(
                    f"{len(row)} field(s) in a table of {len(header)} columns",
                    file=str(csv_path),
                    line=rows.line_num,
                    allowed=f"{len(header)} comma-separated values on every line",
                )


def _csv_line(index: int) -> int:
    """Line in the CSV file of data row ``index`` (line 1 is the header)."""
    return index + 2


def _finite_column(csv: Path, column: pd.Series, name: str) -> np.ndarray:
    """The column as floats; the first empty, non-numeric or non-finite cell is an error
    naming its line and column."""
    values = pd.to_numeric(column, errors="coerce").to_numpy(float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        cell = str(column.iloc[bad[0]])
        raise InputError(
            "not a finite number" if cell.strip() else "empty cell",
            file=str(csv),
            line=_csv_line(int(bad[0])),
            field=name,
            value=cell,
            allowed="a finite number in every row",
        )
    return values


def _check_increasing(csv: Path, time_s: np.ndarray, name: str) -> None:
    """Time strictly increasing; the first row that is not names its line and column."""
    back = np.flatnonzero(np.diff(time_s) <= 0)
    if back.size:
        row = int(back[0]) + 1
        raise InputError(
            "time is not strictly increasing",
            file=str(csv),
            line=_csv_line(row),
            field=name,
            value=float(time_s[row]),
            allowed=f"a time > {time_s[row - 1]:g} (the row before)",
        )


def _parameter_set(path: Path, fieldname: str, value: object) -> str:
    """The parameter set an experiment file names, checked by loading it (an InputError
    naming the field otherwise)."""

    allowed = "a shipped parameter set: " + ", ".join(list_parameter_sets())
    if not isinstance(value, str) or not value or "\x00" in value:
        raise field_error(path, fieldname, value, "not a parameter-set name", allowed)
    try:
        load_parameter_set(value)
    except InputError as error:
        raise field_error(path, fieldname, value, error.message, error.allowed or allowed) from None
    return value


def _suspension(path: Path, raw: dict) -> HeadSuspension:
    block = mapping(path, "suspension", raw.get("suspension"))
    values: dict[str, float] = {}
    if "parameter_set" in raw:
        name = _parameter_set(path, "parameter_set", raw["parameter_set"])
        hs = load_parameter_set(name).to_dict()
        for name in SUSPENSION_FIELDS + OPTIONAL_SUSPENSION_FIELDS:
            if f"head_suspension.{name}" in hs:
                values[name] = hs[f"head_suspension.{name}"]
    allowed = SUSPENSION_FIELDS + OPTIONAL_SUSPENSION_FIELDS
    for key, value in block.items():
        if key not in allowed:
            raise unknown_field(path, key, value, allowed, "suspension.")
        values[key] = number(path, f"suspension.{key}", value, minimum=0.0)
    missing = [n for n in SUSPENSION_FIELDS if n not in values]
    if missing:
        raise field_error(path, "suspension", None, f"missing fields {missing}", ", ".join(allowed))
    for positive in ("stiffness_N_per_m",):
        if values[positive] <= 0:
            raise field_error(
                path, f"suspension.{positive}", values[positive], "must be positive", "> 0"
            )
    return HeadSuspension(**values)


def _rig(path: Path, raw: dict) -> RigConditions:
    block = mapping(path, "rig", raw.get("rig"))
    for key in block:
        if key not in RIG_FIELDS:
            raise field_error(
                path, f"rig.{key}", block[key], "unknown field", ", ".join(RIG_FIELDS)
            )
    missing = [n for n in RIG_FIELDS if n not in block]
    if missing:
        raise field_error(path, "rig", None, f"missing fields {missing}", ", ".join(RIG_FIELDS))
    mass = number(path, "rig.mass_kg", block["mass_kg"], minimum=1e-6)
    return RigConditions(
        mass_kg=mass,
        static_load_N=number(path, "rig.static_load_N", block["static_load_N"]),
        initial_compression_m=number(
            path, "rig.initial_compression_m", block["initial_compression_m"]
        ),
    )


def _line_runs(path: Path, raw: dict, columns: dict, units: dict) -> tuple[Run, ...]:
    entries = raw.get("runs")
    if entries is None:
        if "data" not in raw or "speed_kmh" not in raw:
            raise field_error(
                path,
                "runs",
                None,
                "line_test needs runs or data + speed_kmh",
                "runs: [{data: file.csv, speed_kmh: 220}, ...]",
            )
        entries = [{"data": raw["data"], "speed_kmh": raw["speed_kmh"]}]
    if not isinstance(entries, list) or not entries:
        raise field_error(
            path, "runs", entries, "must be a non-empty list", "[{data, speed_kmh}, ...]"
        )
    runs = []
    for i, entry in enumerate(entries):
        entry = mapping(path, f"runs[{i}]", entry)
        speed = number(path, f"runs[{i}].speed_kmh", entry.get("speed_kmh"), minimum=1.0)
        table = _read_csv(path, f"runs[{i}].data", entry.get("data"), "line_test", columns, units)
        runs.append(Run(data_path=path.parent / entry["data"], table=table, speed_kmh=speed))
    return tuple(runs)


def _check_scale(
    path: Path, kind: str, table: pd.DataFrame, rig: RigConditions, susp: HeadSuspension
) -> None:
    """InputError when the record's scale contradicts the experiment (a unit written wrong).

    Free decay: the record starts at the release, so its first samples must be of the order
    of ``rig.initial_compression_m``. Force–displacement: the base model's spring force over
    the measured travel must be of the order of the measured force. A ratio beyond
    :data:`~panto_doe.discrepancy.experiment_file.SCALE_RATIO` (mm under an _m column gives
    × 1000) is not fitted: no effect of the library explains it, and the fit would only
    report the base model as best.
    """
    z = table["displacement_m"].to_numpy()
    if kind == "free_decay":
        start, declared = float(np.median(np.abs(z[:5]))), rig.initial_compression_m
        what = f"the record starts at {start:.4g} m, rig.initial_compression_m is {declared:g} m"
    else:
        zero = np.zeros_like(z)
        law = susp.law()
        spring = suspension_force(NUMPY_MATH, np.clip(z, 0, None), zero, law)
        start, declared = float(np.ptp(spring)), float(np.ptp(table["force_N"].to_numpy()))
        what = (
            f"the base model's spring force spans {start:.4g} N over the measured travel, "
            f"the measured force {declared:.4g} N"
        )
    if declared <= 0 or start <= 0:
        return
    ratio = start / declared
    if out_of_scale(ratio):
        raise field_error(
            path,
            "units.displacement_m",
            table.attrs.get("unit", "m"),
            f"scale mismatch: {what} (× {ratio:.3g}); a displacement in mm under an m column "
            "gives × 1000 — set units: {displacement_m: mm} or correct the column",
            "the unit the column is written in",
        )


def _file_blocks(path: Path, raw: dict) -> tuple[dict, dict, SensorPrior, tuple[str, ...]]:
    """The blocks every rig and line-test file has (columns, units, sensor, refit), its
    top-level fields checked."""
    for key in raw:
        if key not in _TOP_KEYS:
            raise unknown_field(path, key, raw[key], sorted(_TOP_KEYS))
    kind = raw["kind"]
    columns = mapping(path, "columns", raw.get("columns", {}))
    units = mapping(path, "units", raw.get("units", {}))
    for key in list(columns) + list(units):
        if key not in KINDS[kind]:
            raise field_error(
                path, "columns/units", key, "unknown canonical column", ", ".join(KINDS[kind])
            )
    sensor = sensor_prior(path, raw, SENSOR_FRACTION, SENSOR_FRACTION_REASON)
    return columns, units, sensor, refit_names(path, raw, None, "parameter")


def load_line_test(path: Path, raw: dict) -> Experiment:
    """The experiment of a ``kind: line_test`` file's mapping ``raw``."""
    columns, units, sensor, refit = _file_blocks(path, raw)
    model = mapping(path, "model", raw.get("model", {}))
    overrides = mapping(path, "model.overrides", model.get("overrides", {}) or {})
    return Experiment(
        path=path,
        kind=raw["kind"],
        runs=_line_runs(path, raw, columns, units),
        parameter_set=_parameter_set(
            path, "model.parameter_set", model.get("parameter_set", DEFAULT_PARAMETER_SET)
        ),
        overrides={str(k): number(path, f"model.overrides.{k}", v) for k, v in overrides.items()},
        refit=refit,
        sensor=sensor,
        conditions=mapping(path, "conditions", raw.get("conditions", {})),
    )


def load_rig(path: Path, raw: dict) -> Experiment:
    """The experiment of a ``kind: free_decay`` or ``force_displacement`` file's mapping."""
    kind = raw["kind"]
    columns, units, sensor, refit = _file_blocks(path, raw)
    suspension = _suspension(path, raw)
    refit_names(path, raw, SUSPENSION_FIELDS + OPTIONAL_SUSPENSION_FIELDS, "suspension parameter")
    table = _read_csv(path, "data", raw.get("data"), kind, columns, units)
    table.attrs["unit"] = units.get("displacement_m", "m")
    rig = _rig(path, raw)
    _check_scale(path, kind, table, rig, suspension)
    return Experiment(
        path=path,
        kind=kind,
        runs=(Run(data_path=path.parent / str(raw["data"]), table=table),),
        rig=rig,
        suspension=suspension,
        suspension_given=tuple(raw["suspension"]),
        parameter_set=raw.get("parameter_set"),
        refit=refit,
        sensor=sensor,
        tolerance=tolerances(path, raw, SUSPENSION_FIELDS + OPTIONAL_SUSPENSION_FIELDS),
    )
