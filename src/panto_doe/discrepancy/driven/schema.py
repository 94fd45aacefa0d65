"""The ``driven`` experiment file: its fields, units and checks (:func:`load_driven`), the
unit of every parameter in the record's units, and the record's scale against the declared
system (:func:`scale_mismatch`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.discrepancy import resample
from panto_doe.discrepancy.driven.filtering import InverseDynamics
from panto_doe.discrepancy.experiment_file import (
    FORCE_UNITS,
    LENGTH_UNITS,
    TIME_UNITS,
    VOLT_UNITS,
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

NAME = "driven"
METHODS = ("inverse_dynamics", "output_error")
COLUMNS = ("time_s", "force_N", "position_m")
UNITS: dict[str, dict[str, float]] = {
    "time_s": TIME_UNITS,
    "force_N": FORCE_UNITS | VOLT_UNITS,
    "position_m": LENGTH_UNITS | VOLT_UNITS,
}
#: Base-unit name of each unit family (what the values are converted to).
_BASE_UNIT = {"N": "N", "kN": "N", "V": "V", "mV": "V", "m": "m", "mm": "m", "um": "m"}
SYSTEM_FIELDS: tuple[str, ...] = (
    "mass_kg",
    "stiffness_N_per_m",
    "viscous_damping_Ns_per_m",
    "friction_N",
)
OPTIONAL_SYSTEM_FIELDS: tuple[str, ...] = (
    "preload_N",
    "end_stop_distance_m",
    "end_stop_stiffness_N_per_m",
    "progressive_stiffness_N_per_m3",
    "quadratic_damping_Ns2_per_m2",
)
#: unit of each parameter: (power of the force unit, of the position unit, of seconds)
_DIMENSIONS = {
    "mass_kg": (1, -1, 2),
    "stiffness_N_per_m": (1, -1, 0),
    "viscous_damping_Ns_per_m": (1, -1, 1),
    "friction_N": (1, 0, 0),
    "preload_N": (1, 0, 0),
    "end_stop_distance_m": (0, 1, 0),
    "end_stop_stiffness_N_per_m": (1, -1, 0),
    "progressive_stiffness_N_per_m3": (1, -3, 0),
    "quadratic_damping_Ns2_per_m2": (1, -2, 2),
    "force_bias_N": (1, 0, 0),
    "force_drift_N": (1, 0, 0),
    "initial_position_m": (0, 1, 0),
    "initial_velocity_m_per_s": (0, 1, -1),
}
_TOP_KEYS = (
    "kind",
    "description",
    "method",
    "data",
    "rows",
    "columns",
    "units",
    "system",
    "refit",
    "sensor",
    "validate",
    "substeps",
    "input_interpolation",
    "tolerance",
)
#: Allowed sensor accuracies (bias, drift) as fractions of the force record's range: a drift
#: of 0 declares none; beyond one half the bounds no longer bound anything.
SENSOR_FRACTION = (0.0, 0.5)


@dataclass(frozen=True)
class DrivenExperiment:
    """A validated ``driven`` experiment file (the fields the workflow reads)."""

    path: Path
    kind: str
    runs: tuple[Run, ...]
    system: dict[str, float]
    method: str
    refit: tuple[str, ...]
    sensor: SensorPrior
    units: dict[str, str]
    validation: Run | None = None
    substeps: int | None = None
    input_interpolation: str | None = None
    rows: tuple[int, int] | None = None
    validation_rows: tuple[int, int] | None = None
    method_given: bool = False
    tolerance: dict[str, float] = dataclasses.field(default_factory=dict)
    candidates: tuple[str, ...] = ()


def _rows(path: Path, fieldname: str, value: object) -> tuple[int, int] | None:
    if value is None:
        return None
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        and 0 <= value[0] < value[1]
    )
    if not ok:
        raise field_error(
            path, fieldname, value, "not a row range", "[first, last) 0-based, first < last"
        )
    return int(value[0]), int(value[1])


def read_record(
    path: Path,
    fieldname: str,
    file_value: object,
    columns: dict[str, str],
    units: dict[str, str],
    rows: tuple[int, int] | None,
) -> pd.DataFrame:
    """Read one CSV record: canonical columns in base units, rows [first, last) kept.

    Every bad cell is reported with the CSV file and its line (header = line 1).
    """
    if not isinstance(file_value, str):
        raise field_error(
            path, fieldname, file_value, "must be a CSV path", "a path relative to the YAML"
        )
    csv = (path.parent / file_value).resolve()
    if not csv.is_file():
        raise field_error(
            path, fieldname, file_value, f"file not found ({csv})", "an existing CSV file"
        )
    try:
        raw = pd.read_csv(csv, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, UnicodeDecodeError, pd.errors.EmptyDataError, OSError) as exc:
        raise field_error(
            path, fieldname, file_value, f"not a readable CSV: {exc}", "a CSV file"
        ) from exc
    out = {}
    for canonical in COLUMNS:
        name = columns.get(canonical, canonical)
        if name not in raw.columns:
            raise field_error(
                path,
                f"columns.{canonical}",
                name,
                f"column missing in {file_value}",
                ", ".join(map(str, raw.columns)),
            )
        values = pd.to_numeric(raw[name].str.strip(), errors="coerce").to_numpy(float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            raise InputError(
                f"not a finite number ({bad.size} bad cells in this column)",
                file=str(csv),
                line=i + 2,
                field=name,
                value=raw[name].iloc[i],
                allowed="a finite number in every row",
            )
        out[canonical] = values * UNITS[canonical][units[canonical]]
    table = pd.DataFrame(out)
    if rows is not None:
        if rows[1] > len(table):
            raise field_error(
                path,
                fieldname.replace("data", "rows"),
                list(rows),
                f"beyond the record ({len(table)} data rows)",
                f"0 <= first < last <= {len(table)}",
            )
        table = table.iloc[rows[0] : rows[1]].reset_index(drop=True)
    if len(table) < 50:
        raise field_error(path, fieldname, file_value, "too few rows", ">= 50 samples")
    dt = np.diff(table["time_s"].to_numpy())
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0]) + 1 + (rows[0] if rows else 0)
        raise InputError(
            "time is not strictly increasing",
            file=str(csv),
            line=i + 2,
            field=columns.get("time_s", "time_s"),
            value=raw[columns.get("time_s", "time_s")].iloc[i],
            allowed="strictly increasing time",
        )
    if np.ptp(dt) > 0.01 * np.median(dt):
        raise field_error(
            path, fieldname, file_value, "not uniformly sampled", "a constant time step"
        )
    return table


def load_driven(path: Path, raw: dict) -> DrivenExperiment:
    """Validate the mapping of a ``kind: driven`` experiment file (InputError on bad input)."""
    for key in raw:
        if key not in _TOP_KEYS:
            raise unknown_field(path, key, raw[key], _TOP_KEYS)
    method = raw.get("method", "inverse_dynamics")
    if method not in METHODS:
        raise field_error(path, "method", method, "unknown method", ", ".join(METHODS))
    columns = mapping(path, "columns", raw.get("columns", {}) or {})
    units_raw = mapping(path, "units", raw.get("units", {}) or {})
    for block, values in (("columns", columns), ("units", units_raw)):
        for key in values:
            if key not in COLUMNS:
                raise field_error(
                    path, f"{block}.{key}", values[key], "unknown column", ", ".join(COLUMNS)
                )
    units = {}
    for canonical in COLUMNS:
        unit = units_raw.get(canonical, next(iter(UNITS[canonical])))
        if unit not in UNITS[canonical]:
            raise field_error(
                path, f"units.{canonical}", unit, "unknown unit", ", ".join(UNITS[canonical])
            )
        units[canonical] = unit
    system_raw = mapping(path, "system", raw.get("system"))
    allowed = SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS
    system = {name: 0.0 for name in OPTIONAL_SYSTEM_FIELDS}
    for key, value in system_raw.items():
        if key not in allowed:
            raise unknown_field(path, key, value, allowed, "system.")
        system[key] = number(path, f"system.{key}", value)
    missing = [n for n in SYSTEM_FIELDS if n not in system_raw]
    if missing:
        raise field_error(path, "system", None, f"missing fields {missing}", ", ".join(allowed))
    for name, value in system.items():
        if value < 0 and name not in ("preload_N", "end_stop_distance_m"):
            raise field_error(
                path, f"system.{name}", value, "must not be negative", ">= 0 (0 = absent)"
            )
    if system["mass_kg"] <= 0:
        raise field_error(path, "system.mass_kg", system["mass_kg"], "must be positive", "> 0")
    refit = refit_names(path, raw, allowed, "system parameter")
    sensor = sensor_prior(path, raw, SENSOR_FRACTION, "a drift of 0 declares none")
    substeps = raw.get("substeps")
    if substeps is not None and (
        isinstance(substeps, bool) or not isinstance(substeps, int) or not 1 <= substeps <= 1000
    ):
        raise field_error(path, "substeps", substeps, "not a step count", "an integer 1–1000")
    interpolation = raw.get("input_interpolation")
    if interpolation is not None and interpolation not in resample.INTERPOLATIONS:
        raise field_error(
            path,
            "input_interpolation",
            interpolation,
            "unknown interpolation",
            ", ".join(resample.INTERPOLATIONS),
        )
    rows = _rows(path, "rows", raw.get("rows"))
    table = read_record(path, "data", raw.get("data"), columns, units, rows)
    validation, vrows = None, None
    if raw.get("validate") is not None:
        entry = raw["validate"]
        if isinstance(entry, str):
            entry = {"data": entry}
        entry = mapping(path, "validate", entry)
        for key in entry:
            if key not in ("data", "rows"):
                raise field_error(
                    path, f"validate.{key}", entry[key], "unknown field", "data, rows"
                )
        vrows = _rows(path, "validate.rows", entry.get("rows"))
        vtable = read_record(path, "validate.data", entry.get("data"), columns, units, vrows)
        validation = Run(data_path=path.parent / str(entry.get("data")), table=vtable)
    exp = DrivenExperiment(
        path=path,
        kind=NAME,
        runs=(Run(data_path=path.parent / str(raw["data"]), table=table),),
        system=system,
        method=method,
        refit=refit,
        sensor=sensor,
        tolerance=tolerances(path, raw, SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS),
        units=units,
        validation=validation,
        substeps=substeps,
        input_interpolation=interpolation,
        rows=rows,
        validation_rows=vrows if validation is not None else None,
        method_given="method" in raw,
    )
    why = scale_mismatch(exp)
    if why:
        raise field_error(
            path,
            "units.position_m",
            units["position_m"],
            why,
            "units that the columns are written in, and a system of the record's scale",
        )
    return exp


def parameter_units(exp: DrivenExperiment) -> dict[str, str]:
    """Unit of every parameter in the record's units (``V/V`` for a volt analogue)."""
    fu, xu = _BASE_UNIT[exp.units["force_N"]], _BASE_UNIT[exp.units["position_m"]]
    out = {}
    for name, (pf, px, ps) in _DIMENSIONS.items():
        num = [fu] * pf + ["s"] * max(ps, 0) + [xu] * max(px, 0)
        den = [xu] * max(-px, 0) + ["s"] * max(-ps, 0)
        text = "·".join(_powers(num)) or "1"
        if den:
            text += "/" + "·".join(_powers(den))
        out[name] = text
    return out


def _powers(symbols: list[str]) -> list[str]:
    out = []
    for s in dict.fromkeys(symbols):
        k = symbols.count(s)
        out.append(s if k == 1 else f"{s}^{k}")
    return out


def record_arrays(table: pd.DataFrame):
    t = table["time_s"].to_numpy()
    return (
        t,
        table["force_N"].to_numpy(),
        table["position_m"].to_numpy(),
        float(np.median(np.diff(t))),
    )


def scale_mismatch(exp: DrivenExperiment) -> str:
    """What looks wrong with the record's scale against the experiment, or "".

    The base model's force for the measured motion (inverse dynamics of the declared
    system) must be of the measured force's order: a ratio beyond :data:`SCALE_RATIO`
    either way means the position or force is in other units than declared (mm under an
    _m column gives × 1000), or the declared mass, stiffness and damping are off by as much.
    """
    t, u, x, dt = record_arrays(exp.runs[0].table)
    inv = InverseDynamics(t, u, x, dt)
    model_rms = float(np.std(inv.predict(exp.system)))
    meas_rms = float(np.std(inv.y))
    if meas_rms <= 0 or model_rms <= 0:
        return ""
    ratio = model_rms / meas_rms
    if out_of_scale(ratio):
        fu, xu = exp.units["force_N"], exp.units["position_m"]
        return (
            f"scale mismatch: for the measured motion the declared system needs a force of "
            f"RMS {model_rms:.4g} {fu}, the measured force has RMS {meas_rms:.4g} {fu} "
            f"(× {ratio:.3g}); check the units of position_m ({xu} declared) and force_N "
            f"({fu} declared) — a position in mm under an m column gives × 1000 — and the "
            "declared mass, stiffness and damping"
        )
    return ""
