"""The vocabulary every experiment file shares, whatever its kind.

A measured record (:class:`Run`), the sensor's declared accuracy (:class:`SensorPrior`, the
``sensor:`` block), the declared accuracy of base values (``tolerance:``,
:func:`tolerances`), the ``refit:`` list, the units a column may be written in, the scale
check's ratio, and the field checks behind them: each raises an
:class:`panto_doe.errors.InputError` naming the file, the field, the value and what is
allowed. A leaf: it imports no other module of the workflow.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from pydantic import ConfigDict

from panto_doe.errors import InputError, nearest
from panto_doe.schema_base import StrictModel

#: Units of the time column.
TIME_UNITS: dict[str, float] = {"s": 1.0, "ms": 1e-3}
#: Units of a force column (the first is the one values are converted to).
FORCE_UNITS: dict[str, float] = {"N": 1.0, "kN": 1e3}
#: Units of a displacement column.
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "mm": 1e-3, "um": 1e-6}
#: Units of an electronic analogue's channel (a record in volts).
VOLT_UNITS: dict[str, float] = {"V": 1.0, "mV": 1e-3}
#: A record's scale against the experiment beyond this ratio either way is bad input (a unit
#: written wrong: mm under an _m column gives × 1000).
SCALE_RATIO = 30.0
#: Allowed declared accuracy of a base value, as a fraction of it: above 0 and at most 1
#: (an accuracy of ±100 % declares no value at all).
TOLERANCE_RANGE = (0.0, 1.0)
SENSOR_FIELDS = ("bias_fraction", "drift_fraction")


class SensorPrior(StrictModel):
    """Accuracy of the sensor as fractions of the measured range (bounds of the nuisance).

    A measured channel y is modelled as model + b + d·(t − t̄)/T + noise, with |b| ≤ β R and
    |d| ≤ δ R, R the range of y: β = ``bias_fraction``, δ = ``drift_fraction`` — maximum
    permissible errors, as a calibration certificate states them (a uniform prior).
    Default 1 % each (assumed: accuracy class of common displacement and load sensors).
    """

    bias_fraction: float = 0.01
    drift_fraction: float = 0.01


class Run(StrictModel):
    """One measured record: canonical columns and (line tests) its speed."""

    model_config = ConfigDict(arbitrary_types_allowed=True)

    data_path: Path
    table: pd.DataFrame
    speed_kmh: float | None = None


def field_error(
    path: Path, fieldname: str, value: object, message: str, allowed: str
) -> InputError:
    """The error of field ``fieldname`` of the experiment file ``path``."""
    return InputError(message, file=str(path), field=fieldname, value=value, allowed=allowed)


def unknown_field(
    path: Path, key: object, value: object, allowed: tuple[str, ...] | list[str], block: str = ""
) -> InputError:
    """The error of a field ``key`` (of ``block``, e.g. ``"system."``) not in ``allowed``,
    with the nearest allowed name when one is close."""
    hint = nearest(str(key), allowed)
    message = "unknown field" + (f" (did you mean {hint}?)" if hint else "")
    return field_error(path, f"{block}{key}", value, message, ", ".join(allowed))


def number(path: Path, fieldname: str, value: object, *, minimum: float | None = None) -> float:
    """A finite number (not a bool), at least ``minimum`` when given."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
        raise field_error(path, fieldname, value, "not a finite number", "a number")
    if minimum is not None and value < minimum:
        raise field_error(path, fieldname, value, "out of range", f">= {minimum}")
    return float(value)


def mapping(path: Path, fieldname: str, value: object) -> dict:
    """``value`` when it is a mapping."""
    if not isinstance(value, dict):
        raise field_error(path, fieldname, value, "must be a mapping", "a mapping {name: value}")
    return value


def sensor_prior(
    path: Path, raw: dict, fraction_range: tuple[float, float], why: str
) -> SensorPrior:
    """The ``sensor:`` block: bias and drift as fractions of the measured range, each within
    ``fraction_range`` (``why``: the reason for the range, in the error)."""
    block = mapping(path, "sensor", raw.get("sensor", {}) or {})
    low, high = fraction_range
    values = {}
    for key, value in block.items():
        if key not in SENSOR_FIELDS:
            raise field_error(
                path, f"sensor.{key}", value, "unknown field", ", ".join(SENSOR_FIELDS)
            )
        fraction = number(path, f"sensor.{key}", value)
        if not low <= fraction <= high:
            raise field_error(
                path,
                f"sensor.{key}",
                value,
                "sensor accuracy out of range",
                f"{low:g} ≤ x ≤ {high:g}: a fraction of the measured range; {why}",
            )
        values[key] = fraction
    return SensorPrior(**values)


def refit_names(
    path: Path, raw: dict, allowed: tuple[str, ...] | None, what: str
) -> tuple[str, ...]:
    """The ``refit:`` list: parameter names, each in ``allowed`` (None: checked later)."""
    refit = raw.get("refit", []) or []
    if not isinstance(refit, list) or not all(isinstance(r, str) for r in refit):
        raise field_error(path, "refit", refit, "must be a list of parameter names", "[name, ...]")
    for name in refit if allowed is not None else ():
        if name not in allowed:
            raise field_error(path, "refit", name, f"not a {what}", ", ".join(allowed))
    return tuple(refit)


def tolerances(path: Path, raw: dict, names: tuple[str, ...]) -> dict[str, float]:
    """The ``tolerance:`` block: declared accuracy per base value, a fraction of it in
    (0, 1] (default :data:`panto_doe.discrepancy.case.DEFAULT_TOLERANCE` for the others)."""
    block = mapping(path, "tolerance", raw.get("tolerance", {}) or {})
    out = {}
    low, high = TOLERANCE_RANGE
    for key, value in block.items():
        if key not in names:
            raise unknown_field(path, key, value, names, "tolerance.")
        fraction = number(path, f"tolerance.{key}", value)
        if not low < fraction <= high:
            raise field_error(
                path,
                f"tolerance.{key}",
                value,
                "tolerance out of range",
                f"{low:g} < x ≤ {high:g}: a fraction of the base value",
            )
        out[str(key)] = fraction
    return out


def out_of_scale(ratio: float) -> bool:
    """Whether the record's scale against the experiment, ``ratio``, lies beyond
    :data:`SCALE_RATIO` either way."""
    return ratio > SCALE_RATIO or ratio < 1 / SCALE_RATIO
