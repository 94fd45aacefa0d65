"""Experiment kind ``driven``: a one-DOF mechanism driven by a measured force.

Model: ``m ẍ + f(x, ẋ) = u(t)`` with u (the force, measured) and x (the position,
measured), f the project's suspension law
(:func:`panto_doe.model.forces.suspension_force`, the one law written once; its top stop is
switched off — a drive has no stop at x = 0) plus the candidate effects of the library::

    f = P + K x + (K_B − K) ramp(x − S) + k3 x³ + C ẋ + c2 ẋ|ẋ| + F sign(ẋ)

Experiment file (names fixed so that other tools can write it)::

    kind: driven
    method: inverse_dynamics        # default; or output_error
    data: ../measurements/drive.csv # columns time_s, force_N, position_m
    rows: [0, 40000]                # optional: 0-based data rows [first, last) of the record
    columns: {force_N: input_V, position_m: output_V}   # optional: CSV names
    units: {force_N: V, position_m: V}                   # optional: units of the columns
    system: {mass_kg: 90.0, stiffness_N_per_m: 0.0, viscous_damping_Ns_per_m: 150.0,
             friction_N: 0.0}       # the base model (0 = absent)
    refit: [mass_kg, viscous_damping_Ns_per_m]   # refitted in the base model and every candidate
    sensor: {bias_fraction: 0.02, drift_fraction: 0.0}  # of the force record's range
    tolerance: {viscous_damping_Ns_per_m: 0.1}  # optional: accuracy of base values (fraction)
    validate: ../measurements/other.csv     # optional; or {data: ..., rows: [a, b]}
    substeps: 8                     # optional, output_error: integration steps per sample
    input_interpolation: bandlimited  # optional, output_error: the force between samples

Units: force columns in N, kN, V or mV; position in m, mm, um, V or mV (converted to the
first of each family). When a column is not in N or m (an electronic analogue in volts),
the parameter names keep their canonical spelling and mean *per unit of the record*:
``mass_kg`` is then [force unit · s² / position unit], ``stiffness_N_per_m`` [force unit /
position unit], ``friction_N`` [force unit] and so on — ``discrepancy.json`` lists the unit
of every parameter under ``parameter_units``.

Methods
-------
``inverse_dynamics`` (default): the force the model needs to move as measured against the
measured force, both filtered by one zero-phase Gaussian filter L
(:class:`InverseDynamics`): ``L u`` against ``m L(ẍ) + P + K L(x) + C L(ẋ) +
L(non-linear terms)``, where L(ẋ) and L(ẍ) are the exact derivatives of the filtered
position (the Gaussian's derivative kernels), so the comparison is exact for a linear model
whatever the width. The width puts L's gain at one half at the wider of the force's and the
motion's 99 % bandwidths (:func:`inverse_dynamics_width`: a zero-phase low-pass of the
position before exact differentiation, and the same low-pass of the force, as parallel
filtering in identification practice; the cut-off is stated in the notes); the ends (8
widths) are trimmed. The white-noise levels of force and position are read from their
spectra above their bands (:func:`noise_level`), where no systematic, velocity-correlated
residual reaches. The parameters linear in the law (mass, K, C, P, k3, c2, and F through
the sign of the velocity) are solved by a least-squares step from every start of every fit
(:func:`linear_step`), jointly with the refitted base values and the sensor bias, so no
base refit absorbs an effect before the effect is fitted. Coulomb friction is
set-valued: where the velocity is within its noise of zero the mechanism may stick, and the
model's friction force is the value in [−F, F] nearest the measured force. Robust when
there is no restoring spring (a drive); it needs several samples per period of the motion
(the report says when the record is too coarse, :func:`samples_per_period`).

``output_error``: the position the model computes when driven by the measured force,
against the measured position, from an initial state fitted in every model
(:func:`initial_state_specs`). The force between samples
(:mod:`panto_doe.discrepancy.resample`): ``input_interpolation`` as declared, else
band-limited (Whittaker–Shannon, a windowed sinc) when the record is coarse — fewer than
:data:`MIN_SAMPLES_PER_PERIOD` samples per period of the force's 99 % bandwidth, where a
linear hold's gain error at the band edge exceeds 0.8 % (at 3 samples a period it is 26 %
and leaves several times the position noise at the true parameters,
``scripts/driven_input_hold.py``) — and linear otherwise (no assumption about the
acquisition, no ringing next to steps). The band-limited one assumes the record's force
was band-limited below the Nyquist frequency (an anti-aliased acquisition); a drive switched
by a digital controller and recorded without anti-aliasing is not, and wants ``linear``.
Störmer–Verlet, the dissipative force (damping, friction, quadratic damping) by the
trapezoidal rule, its implicit half linearly implicit (second order), ``substeps`` steps
per sample
(default: ω h ≤ :data:`OMEGA_STEP`, ω the fastest natural frequency of the base law). A
force-sensor bias and drift, bounded as declared, are input parameters of every model.
Needs a restoring force (or the position wanders with any force error).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numba
import numpy as np
import pandas as pd
import yaml
from scipy.fft import irfft, next_fast_len, rfft
from scipy.ndimage import gaussian_filter1d

from panto_doe.discrepancy import measurement, resample
from panto_doe.discrepancy.case import Case
from panto_doe.discrepancy.effects import Effect, ParamSpec, category, effect
from panto_doe.discrepancy.experiment import Run, SensorPrior, tolerances, unknown_field
from panto_doe.discrepancy.fitting import Problem, fit, integrated_time, noise_std
from panto_doe.discrepancy.plausibility import mechanism_checks
from panto_doe.discrepancy.rig_fast import _lookup_uniform
from panto_doe.errors import InputError
from panto_doe.model.forces import NUMPY_MATH, suspension_force
from panto_doe.model.suspension import end_stop_stiffness

KIND = "driven"
METHODS = ("inverse_dynamics", "output_error")
COLUMNS = ("time_s", "force_N", "position_m")
UNITS: dict[str, dict[str, float]] = {
    "time_s": {"s": 1.0, "ms": 1e-3},
    "force_N": {"N": 1.0, "kN": 1e3, "V": 1.0, "mV": 1e-3},
    "position_m": {"m": 1.0, "mm": 1e-3, "um": 1e-6, "V": 1.0, "mV": 1e-3},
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
#: Output error: the fitted initial state (position, velocity) of the record.
INITIAL_STATE = ("initial_position_m", "initial_velocity_m_per_s")
#: Gaussian kernels are truncated at this many widths (beyond: e^−32 of the peak; at 4 the
#: truncated second-derivative kernel has a non-zero sum, a 9 % error at 2 Hz, width 3).
TRUNCATE = 8.0
#: Width of the velocity inside the non-linear terms (friction sign), a share of L's: the
#: sign needs the reversals of the unfiltered motion (L's own velocity, share 1, missed them
#: on a 15 Hz-wide spring record: friction unexplained), and little noise. Chosen between
#: 0.25 and 0.5 on four records (two friction seeds and one control of the score table, and
#: the drive of the tests): 0.25 named friction+preload on the drive, 0.5 all four right.
VELOCITY_WIDTH_SHARE = 0.5
#: σ dt f of a Gaussian whose gain at f is one half: exp(−(2π f σ dt)²/2) = ½.
HALF_GAIN_SIGMA_S = float(np.sqrt(2 * np.log(2)) / (2 * np.pi))
#: Narrowest width of the filter L [samples].
MIN_WIDTH_SAMPLES = 1.5
#: Output error: friction regularisation velocity as a share of the velocity range (the
#: tanh law reaches 76 % of F at v_reg; a stuck mass creeps at ≲ v_reg). 10⁻³: at 10⁻⁶ a
#: Silverbox simulation took 1.2 s instead of 0.03 s (stiff Newton solves), for a law that
#: differs from Coulomb's only within a thousandth of the speeds the record reaches.
V_REG_SHARE = 1e-3
#: Output error: ω h of the integration step (Störmer–Verlet's relative frequency error is
#: (ω h)²/24: 10⁻⁴ at 0.05).
OMEGA_STEP = 0.05
#: Base-model force over measured force (RMS) beyond which the record's scale is implausible.
SCALE_RATIO = 30.0
#: A record is coarse below this many samples per period (99 % bandwidth): inverse dynamics
#: is flagged as biased (of the motion), output_error reconstructs the force band-limited.
MIN_SAMPLES_PER_PERIOD = 20.0
#: Output error: the force's noise is estimated from the periodogram ordinates this many
#: bins above its 99 % bandwidth (:func:`noise_std_above_band`; Hann leakage of a line
#: there −80 dB) — when there are at least MIN_NOISE_ORDINATES of them (the median of 32
#: exponential ordinates is within ±30 % of ln 2 × their mean at 90 %).
ABOVE_BAND_BINS = 16
MIN_NOISE_ORDINATES = 32
#: Seed of the force-noise realisation whose response the plausibility check allows
#: (fixed: a record's verdict does not depend on the run).
INPUT_NOISE_SEED = 0
#: Parameters whose filtered regressor enters the inverse-dynamics force linearly.
LINEAR_NAMES = (
    "mass_kg",
    "stiffness_N_per_m",
    "viscous_damping_Ns_per_m",
    "progressive_stiffness_N_per_m3",
    "quadratic_damping_Ns2_per_m2",
    "friction_N",
)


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
    rig = None
    parameter_set = None


# --------------------------------------------------------------------------- loading
def _err(path: Path, fieldname: str, value: object, message: str, allowed: str, line=None):
    return InputError(
        message, file=str(path), line=line, field=fieldname, value=value, allowed=allowed
    )


def _number(path: Path, fieldname: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
        raise _err(path, fieldname, value, "not a finite number", "a number")
    return float(value)


def _mapping(path: Path, fieldname: str, value: object) -> dict:
    if not isinstance(value, dict):
        raise _err(path, fieldname, value, "must be a mapping", "a mapping {name: value}")
    return value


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
        raise _err(path, fieldname, value, "not a row range", "[first, last) 0-based, first < last")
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
        raise _err(path, fieldname, file_value, "must be a CSV path", "a path relative to the YAML")
    csv = (path.parent / file_value).resolve()
    if not csv.is_file():
        raise _err(path, fieldname, file_value, f"file not found ({csv})", "an existing CSV file")
    try:
        raw = pd.read_csv(csv, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, UnicodeDecodeError, pd.errors.EmptyDataError, OSError) as exc:
        raise _err(path, fieldname, file_value, f"not a readable CSV: {exc}", "a CSV file") from exc
    out = {}
    for canonical in COLUMNS:
        name = columns.get(canonical, canonical)
        if name not in raw.columns:
            raise _err(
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
            raise _err(
                path,
                fieldname.replace("data", "rows"),
                list(rows),
                f"beyond the record ({len(table)} data rows)",
                f"0 <= first < last <= {len(table)}",
            )
        table = table.iloc[rows[0] : rows[1]].reset_index(drop=True)
    if len(table) < 50:
        raise _err(path, fieldname, file_value, "too few rows", ">= 50 samples")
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
        raise _err(path, fieldname, file_value, "not uniformly sampled", "a constant time step")
    return table


def load_driven(path: Path, raw: dict) -> DrivenExperiment:
    """Validate the mapping of a ``kind: driven`` experiment file (InputError on bad input)."""
    for key in raw:
        if key not in _TOP_KEYS:
            raise unknown_field(path, key, raw[key], _TOP_KEYS)
    method = raw.get("method", "inverse_dynamics")
    if method not in METHODS:
        raise _err(path, "method", method, "unknown method", ", ".join(METHODS))
    columns = _mapping(path, "columns", raw.get("columns", {}) or {})
    units_raw = _mapping(path, "units", raw.get("units", {}) or {})
    for block, values in (("columns", columns), ("units", units_raw)):
        for key in values:
            if key not in COLUMNS:
                raise _err(
                    path, f"{block}.{key}", values[key], "unknown column", ", ".join(COLUMNS)
                )
    units = {}
    for canonical in COLUMNS:
        unit = units_raw.get(canonical, next(iter(UNITS[canonical])))
        if unit not in UNITS[canonical]:
            raise _err(
                path, f"units.{canonical}", unit, "unknown unit", ", ".join(UNITS[canonical])
            )
        units[canonical] = unit
    system_raw = _mapping(path, "system", raw.get("system"))
    allowed = SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS
    system = {name: 0.0 for name in OPTIONAL_SYSTEM_FIELDS}
    for key, value in system_raw.items():
        if key not in allowed:
            raise unknown_field(path, key, value, allowed, "system.")
        system[key] = _number(path, f"system.{key}", value)
    missing = [n for n in SYSTEM_FIELDS if n not in system_raw]
    if missing:
        raise _err(path, "system", None, f"missing fields {missing}", ", ".join(allowed))
    for name, value in system.items():
        if value < 0 and name not in ("preload_N", "end_stop_distance_m"):
            raise _err(path, f"system.{name}", value, "must not be negative", ">= 0 (0 = absent)")
    if system["mass_kg"] <= 0:
        raise _err(path, "system.mass_kg", system["mass_kg"], "must be positive", "> 0")
    refit = raw.get("refit", []) or []
    if not isinstance(refit, list) or not all(isinstance(r, str) for r in refit):
        raise _err(path, "refit", refit, "must be a list of parameter names", "[name, ...]")
    for name in refit:
        if name not in allowed:
            raise _err(path, "refit", name, "not a system parameter", ", ".join(allowed))
    sensor_raw = _mapping(path, "sensor", raw.get("sensor", {}) or {})
    sensor_values = {}
    for key, value in sensor_raw.items():
        if key not in ("bias_fraction", "drift_fraction"):
            raise _err(
                path, f"sensor.{key}", value, "unknown field", "bias_fraction, drift_fraction"
            )
        number = _number(path, f"sensor.{key}", value)
        if not 0.0 <= number <= 0.5:
            raise _err(path, f"sensor.{key}", value, "out of range", "0 to 0.5 of the range")
        sensor_values[key] = number
    substeps = raw.get("substeps")
    if substeps is not None and (
        isinstance(substeps, bool) or not isinstance(substeps, int) or not 1 <= substeps <= 1000
    ):
        raise _err(path, "substeps", substeps, "not a step count", "an integer 1–1000")
    interpolation = raw.get("input_interpolation")
    if interpolation is not None and interpolation not in resample.INTERPOLATIONS:
        raise _err(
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
        entry = _mapping(path, "validate", entry)
        for key in entry:
            if key not in ("data", "rows"):
                raise _err(path, f"validate.{key}", entry[key], "unknown field", "data, rows")
        vrows = _rows(path, "validate.rows", entry.get("rows"))
        vtable = read_record(path, "validate.data", entry.get("data"), columns, units, vrows)
        validation = Run(path.parent / str(entry.get("data")), vtable)
    exp = DrivenExperiment(
        path=path,
        kind=KIND,
        runs=(Run(path.parent / str(raw["data"]), table),),
        system=system,
        method=method,
        refit=tuple(refit),
        sensor=SensorPrior(**sensor_values),
        tolerance=tolerances(path, raw, SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS),
        units=units,
        validation=validation,
        substeps=substeps,
        input_interpolation=interpolation,
        rows=rows,
        validation_rows=vrows if validation is not None else None,
        method_given="method" in raw,
    )
    why = plausibility(exp)
    if why:
        raise _err(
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


# --------------------------------------------------------------------------- the law
def _law(values: dict[str, float], smoothing: float) -> SimpleNamespace:
    """Parameters as :func:`suspension_force` reads them: no top stop, friction apart."""
    return SimpleNamespace(
        preload_N=values["preload_N"],
        stiffness_N_per_m=values["stiffness_N_per_m"],
        end_stop_distance_m=values["end_stop_distance_m"],
        end_stop_stiffness_N_per_m=end_stop_stiffness(
            values["end_stop_stiffness_N_per_m"], values["stiffness_N_per_m"]
        ),
        end_stop_smoothing_m=smoothing,
        progressive_stiffness_N_per_m3=values["progressive_stiffness_N_per_m3"],
        top_stop_stiffness_N_per_m=0.0,
        viscous_damping_Ns_per_m=values["viscous_damping_Ns_per_m"],
        friction_N=0.0,
        friction_regularisation_velocity_m_per_s=1.0,
        quadratic_damping_Ns2_per_m2=values["quadratic_damping_Ns2_per_m2"],
    )


def smooth_force(values: dict[str, float], x, v, smoothing: float):
    """The law without friction: elastic and viscous/quadratic parts at (x, ẋ)."""
    return suspension_force(NUMPY_MATH, x, v, _law(values, smoothing))


# --------------------------------------------------------------------------- differentiator
def filter_width_samples(x: np.ndarray, dt: float) -> float:
    """Width σ (samples) of the Gaussian filter L: its gain at the motion's 99 % bandwidth
    f₉₉ is one half, exp(−(2π f₉₉ σ dt)²/2) = ½, i.e. σ dt = √(2 ln 2)/(2π f₉₉) = 0.187/f₉₉;
    at least :data:`MIN_WIDTH_SAMPLES` (a narrower sampled kernel is no longer a good
    quadrature of its derivatives)."""
    f99 = 1.0 / (samples_per_period(x, dt) * dt)
    return float(max(HALF_GAIN_SIGMA_S / (f99 * dt), MIN_WIDTH_SAMPLES))


def inverse_dynamics_width(u: np.ndarray, x: np.ndarray, dt: float) -> tuple[float, float]:
    """Width σ (samples) of L for ``method: inverse_dynamics`` and its half-gain frequency
    [Hz]: the gain is one half at the wider of the force's and the motion's 99 % bandwidths
    (:func:`bandwidth_Hz`), σ dt = 0.187/f.

    Inverse dynamics compares forces, so L must pass the band the force carries: on a
    positioning axis the position's power lies in its slow travel (1.2 Hz on the tests'
    axis) while friction reversals and the controller put the force's up to ten times
    higher (14.5 Hz); a filter at the position's band made the sign term of friction look
    like viscous damping and mass (the base refit took it: viscous damping × 2) and left
    some 35 effective samples in 22 500. Identification practice filters the position
    zero-phase well above the dynamics' band before differentiating and filters the force
    and the regressors alike (parallel filtering); L is that low-pass, differentiated
    exactly (its derivative kernels are the limit of central differences of the filtered
    position)."""
    f = max(bandwidth_Hz(u, dt), bandwidth_Hz(x, dt), 1e-12)
    width = max(HALF_GAIN_SIGMA_S / (f * dt), MIN_WIDTH_SAMPLES)
    return float(width), float(HALF_GAIN_SIGMA_S / (width * dt))


def noise_level(s: np.ndarray, dt: float) -> tuple[float, str]:
    """White-noise level of a channel and how it was estimated: from the spectrum above the
    channel's band (:func:`noise_std_above_band`, which no in-band — e.g. velocity-
    correlated — systematic content reaches), else from fourth differences
    (:func:`fitting.noise_std`) when too little spectrum lies above the band."""
    above = noise_std_above_band(s, dt)
    if above is not None and above > 0.0:
        return above, "periodogram above the channel's 99 % bandwidth"
    return noise_std(s), "fourth differences (too little spectrum above the band)"


def gaussian(signal: np.ndarray, width: float, dt: float, order: int = 0) -> np.ndarray:
    """L s (order 0) or the exact derivative of the filtered signal, d^k/dt^k (L s) =
    L(s^(k)): the sampled Gaussian's derivative convolved with s (``scipy.ndimage``,
    truncated at :data:`TRUNCATE` σ; the ends are trimmed by the caller)."""
    out = gaussian_filter1d(
        np.asarray(signal, float), width, order=order, truncate=TRUNCATE, mode="nearest"
    )
    return out / dt**order


def gaussian_gain(width: float, order: int, dt: float) -> float:
    """White-noise gain √Σc² of the order-``order`` Gaussian filter [1/s^order]."""
    n = 2 * int(np.ceil(TRUNCATE * width)) + 1
    impulse = np.zeros(4 * n)
    impulse[2 * n] = 1.0
    return float(np.sqrt(np.sum(gaussian(impulse, width, dt, order) ** 2)))


def edge_samples(width: float) -> int:
    """Samples trimmed at each end of the record (the kernel's half-length)."""
    return int(np.ceil(TRUNCATE * width))


class InverseDynamics:
    """The force the model needs to move as measured, both sides filtered by one L.

    ``L u = m L(ẍ) + P + K L(x) + C L(ẋ) + L(f_nl(x, v̂) + friction)``: the linear terms
    use the exact derivatives of the filtered position (:func:`gaussian`), so the
    comparison is exact for a linear model whatever the width; the non-linear terms
    (end stop, k3 x³, c2 ẋ|ẋ|, Coulomb friction) are evaluated at the measured x and the
    velocity v̂ of a Gaussian half as wide as L (:data:`VELOCITY_WIDTH_SHARE`; zero phase:
    its zero crossings are the motion's reversals) and then filtered by L, as the measured
    force is. Friction is
    set-valued: where |v̂| is below three times its noise the mechanism may stick, and the
    friction force is the value in [−F, F] nearest the measured force less the rest of the
    law (m L(ẍ) + f(x, v̂)).
    """

    def __init__(
        self, t, u, x, dt, width: float | None = None, sigma_x: float | None = None
    ) -> None:
        self.dt = dt
        self.width = filter_width_samples(x, dt) if width is None else width
        e = edge_samples(self.width)
        self.keep = slice(e, len(t) - e)
        self.t = t[self.keep]
        self.u, self.x = u, x
        self.Lu = gaussian(u, self.width, dt)
        self.Lx, self.Lv, self.La = (gaussian(x, self.width, dt, k) for k in (0, 1, 2))
        self.sigma_x = noise_std(x) if sigma_x is None else sigma_x
        narrow = max(VELOCITY_WIDTH_SHARE * self.width, MIN_WIDTH_SAMPLES)
        self.v_hat = gaussian(x, narrow, dt, 1)
        self.v_stick = 3.0 * self.sigma_x * gaussian_gain(narrow, 1, dt)
        self.stuck = np.abs(self.v_hat) < self.v_stick
        self.smoothing = 1e-3 * max(float(np.ptp(x)), 1e-12)
        radius = int(TRUNCATE * self.width + 0.5)  # scipy.ndimage's kernel radius
        impulse = np.zeros(2 * radius + 1)
        impulse[radius] = 1.0
        kernel = gaussian_filter1d(impulse, self.width, truncate=TRUNCATE, mode="constant")
        self._fft_size = next_fast_len(len(t) + kernel.size - 1, real=True)
        self._kernel_spectrum = rfft(kernel, self._fft_size)
        # the full convolution's sample j + radius is the filtered sample j
        self._valid = slice(e + radius, len(t) - e + radius)
        self._regressors = self._filtered_regressors()

    def filtered_kept(self, s: np.ndarray) -> np.ndarray:
        """(L s) on the kept samples: L's kernel applied by FFT convolution (its spectrum
        computed once) where it lies inside the record — the same values as
        :func:`gaussian` there (no edge mode enters), at a cost independent of the width."""
        spectrum = rfft(s, self._fft_size) * self._kernel_spectrum
        return irfft(spectrum, self._fft_size)[self._valid]

    @property
    def y(self) -> np.ndarray:
        return self.Lu[self.keep]

    def predict(self, values: dict[str, float]) -> np.ndarray:
        """The filtered force of the law: a combination of the filtered regressors
        (:meth:`regressors`) plus, filtered, the end stop's part and friction's set-valued
        part on the samples where the mechanism may stick."""
        reg = self._regressors
        out = values["preload_N"] + sum(values[name] * reg[name] for name in LINEAR_NAMES)
        raw = None
        if values["end_stop_stiffness_N_per_m"] != 0.0:
            law = values | {"progressive_stiffness_N_per_m3": 0.0}
            law |= {"quadratic_damping_Ns2_per_m2": 0.0}
            raw = smooth_force(law, self.x, self.v_hat, self.smoothing) - (
                values["preload_N"]
                + values["stiffness_N_per_m"] * self.x
                + values["viscous_damping_Ns_per_m"] * self.v_hat
            )
        f = values["friction_N"]
        if f != 0.0 and self.stuck.any():
            stuck = self.stuck
            law = smooth_force(values, self.x[stuck], self.v_hat[stuck], self.smoothing)
            rest = values["mass_kg"] * self.La[stuck] + law
            raw = np.zeros_like(self.x) if raw is None else raw
            raw[stuck] += np.clip(self.u[stuck] - rest, -f, f) - f * np.sign(self.v_hat[stuck])
        return out if raw is None else out + self.filtered_kept(raw)

    def _noise_kernels(self, values: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """Impulse responses of L u − model to the force's and to the position's noise: L,
        and the model's linear kernel m L″ + C L′ + K L (one kernel: its parts are
        correlated)."""
        n = 2 * edge_samples(self.width) + 1
        impulse = np.zeros(2 * n)
        impulse[n] = 1.0
        position = (
            values["mass_kg"] * gaussian(impulse, self.width, self.dt, 2)
            + values["viscous_damping_Ns_per_m"] * gaussian(impulse, self.width, self.dt, 1)
            + values["stiffness_N_per_m"] * gaussian(impulse, self.width, self.dt, 0)
        )
        return gaussian(impulse, self.width, self.dt, 0), position

    def residual_sigma(self, values: dict[str, float], sigma_u: float) -> float:
        """Noise of L u − model: white noise of u through L, of x through the model's
        linear kernel (:meth:`_noise_kernels`)."""
        force, position = self._noise_kernels(values)
        return float(
            np.hypot(
                sigma_u * np.sqrt(np.sum(force**2)), self.sigma_x * np.sqrt(np.sum(position**2))
            )
        )

    def noise_n_eff_share(self, values: dict[str, float], sigma_u: float) -> float:
        """n_eff/n of a residual of the white noise alone (:meth:`_noise_kernels`), by the
        same integrated time as a fit's residual (:func:`fitting.integrated_time`): L
        correlates it over ≈ 3.5 σ samples (σ its width), so a residual of filtered noise
        is far from white and no sign of structure by itself."""
        force, position = self._noise_kernels(values)
        acov = sigma_u**2 * np.correlate(force, force, "full")
        acov = acov + self.sigma_x**2 * np.correlate(position, position, "full")
        rho = acov[acov.size // 2 :] / acov[acov.size // 2]
        return 1.0 / integrated_time(rho)

    def _filtered_regressors(self) -> dict[str, np.ndarray]:
        v = self.v_hat
        return {
            "mass_kg": self.La[self.keep],
            "stiffness_N_per_m": self.Lx[self.keep],
            "viscous_damping_Ns_per_m": self.Lv[self.keep],
            "preload_N": np.ones(self.t.size),
            "progressive_stiffness_N_per_m3": self.filtered_kept(self.x**3),
            "quadratic_damping_Ns2_per_m2": self.filtered_kept(v * np.abs(v)),
            "friction_N": self.filtered_kept(np.sign(v)),
        }

    def regressors(self) -> dict[str, np.ndarray]:
        """Filtered regressors of the parameters linear in the law (equation error), on the
        kept samples; friction's is L(sign v̂) (sliding everywhere)."""
        return self._regressors


def bandwidth_Hz(x: np.ndarray, dt: float) -> float:
    """The frequency below which 99 % of a record's power (less its mean) lies."""
    x = np.asarray(x, float) - np.mean(x)
    p = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    cum = np.cumsum(p[1:]) / max(np.sum(p[1:]), 1e-300)
    return float(f[1:][min(int(np.searchsorted(cum, 0.99)), cum.size - 1)])


def samples_per_period(x: np.ndarray, dt: float) -> float:
    """Samples per period at the frequency below which 99 % of the motion's power lies."""
    return float(1.0 / (max(bandwidth_Hz(x, dt), 1e-12) * dt))


def noise_std_above_band(u: np.ndarray, dt: float) -> float | None:
    """White-noise level of a band-limited record from its spectrum above the band, or
    None when too little of the spectrum lies there.

    Hann-windowed periodogram; the ordinates more than :data:`ABOVE_BAND_BINS` bins above
    the 99 % bandwidth (:func:`bandwidth_Hz`) and below the Nyquist frequency are noise
    alone (the window's leakage of a line is below −80 dB there); their median is ln 2
    times their mean σ² Σw² (exponential ordinates; the median ignores a stray line).
    Fourth differences (:func:`fitting.noise_std`) cannot be used on a coarse record: at
    3 samples per period of the band edge they pass the signal nearly as much as the noise.
    """
    u = np.asarray(u, float)
    w = np.hanning(u.size)
    power = np.abs(np.fft.rfft(w * (u - np.mean(u)))) ** 2
    first = int(np.ceil(bandwidth_Hz(u, dt) * u.size * dt)) + ABOVE_BAND_BINS
    above = power[first:-1]
    if above.size < MIN_NOISE_ORDINATES:
        return None
    return float(np.sqrt(np.median(above) / np.log(2.0) / np.sum(w**2)))


# --------------------------------------------------------------------------- output error
@numba.njit(cache=True)
def _dissipative(v, damping, quadratic, friction, v_reg):
    """C ẋ + c2 ẋ|ẋ| + F tanh(ẋ/v_reg) and its slope (the law's dissipative part, the same
    terms as :func:`panto_doe.model.forces.suspension_force`; a test checks they agree)."""
    th = np.tanh(v / v_reg)
    f = damping * v + quadratic * v * abs(v) + friction * th
    df = damping + 2.0 * quadratic * abs(v) + friction * (1.0 - th * th) / v_reg
    return f, df


@numba.njit(cache=True)
def _half_step(v, rhs, half_h, mass, damping, quadratic, friction, v_reg, first):
    """Velocity half-step, explicit in the dissipative force in the first half and linearly
    implicit in the second (one Newton step of m (v − v_old) + h/2 F_d(v) = h/2 rhs from
    v_old): the trapezoidal rule on F_d, second order for every law (one Newton step leaves
    an O(h³) local error) and A-stable, so the stiff regularised friction needs no
    iterations. For C ẋ alone the second half is exactly implicit. Implicit in both halves
    (backward Euler twice) is first order: at ω h = 0.05 it biases the refitted mass of the
    50 Hz records of scripts/interval_coverage.py by −0.5 % beside quadratic damping, 8 ×
    its 95 % interval."""
    fd, dfd = _dissipative(v, damping, quadratic, friction, v_reg)
    if first:
        return v + half_h * (rhs - fd) / mass
    return v + half_h * (rhs - fd) / (mass + half_h * dfd)


@numba.njit(cache=True)
def _integrate_driven(
    x_init, v_init, mass, h, n_sub, drive, x0, dx, etab, damping, quadratic, friction, v_reg
):
    """m ẍ = u(t) − F_e(x) − F_d(ẋ), u given at every sub-step; x at every sample."""
    n = (drive.shape[0] - 1) // n_sub + 1
    out = np.empty(n)
    x = x_init
    v = v_init
    out[0] = x
    half_h = 0.5 * h
    fel, _ = _lookup_uniform(x0, dx, etab, x)
    for k in range(n - 1):
        for j in range(n_sub):
            ua = drive[k * n_sub + j]
            ub = drive[k * n_sub + j + 1]
            v = _half_step(v, ua - fel, half_h, mass, damping, quadratic, friction, v_reg, True)
            x = x + h * v
            fel, _ = _lookup_uniform(x0, dx, etab, x)
            v = _half_step(v, ub - fel, half_h, mass, damping, quadratic, friction, v_reg, False)
        out[k + 1] = x
    return out


N_ELASTIC = 20001


def simulate(
    values: dict[str, float],
    force: np.ndarray,
    dt: float,
    x_init: float,
    v_init: float,
    substeps: int,
    x_span: tuple[float, float],
    v_max: float,
    v_reg: float,
    smoothing: float,
    interpolation: str = "linear",
) -> np.ndarray:
    """Position driven by the sampled ``force`` from (x_init, v_init), the force between
    samples reconstructed by ``interpolation`` (:func:`panto_doe.discrepancy.resample.
    upsample`). ``v_max`` is kept for the signature of earlier callers (unused)."""
    del v_max
    drive = resample.upsample(force, substeps, interpolation)
    return simulate_substeps(values, drive, dt, x_init, v_init, substeps, x_span, v_reg, smoothing)


def simulate_substeps(
    values: dict[str, float],
    drive: np.ndarray,
    dt: float,
    x_init: float,
    v_init: float,
    substeps: int,
    x_span: tuple[float, float],
    v_reg: float,
    smoothing: float,
) -> np.ndarray:
    """Position at every sample driven by ``drive``, the force at every sub-step
    (``(n − 1) · substeps + 1`` values): the elastic part of the project's law tabulated on
    a uniform x grid three record ranges wide, the dissipative part (friction regularised
    F tanh(ẋ/v_reg)) in the compiled integrator."""
    lo, hi = x_span
    width = max(hi - lo, 1e-12)
    xg = np.linspace(lo - width, hi + width, N_ELASTIC)
    zero = np.zeros_like(xg)
    elastic = {**values, "viscous_damping_Ns_per_m": 0.0, "quadratic_damping_Ns2_per_m2": 0.0}
    etab = smooth_force(elastic, xg, zero, smoothing)
    return _integrate_driven(
        float(x_init),
        float(v_init),
        float(values["mass_kg"]),
        dt / substeps,
        int(substeps),
        np.ascontiguousarray(drive, dtype=float),
        xg[0],
        xg[1] - xg[0],
        etab,
        float(values["viscous_damping_Ns_per_m"]),
        float(values["quadratic_damping_Ns2_per_m2"]),
        float(values["friction_N"]),
        float(v_reg),
    )


# --------------------------------------------------------------------------- effects
def driven_effects(scales: dict[str, float]) -> tuple[Effect, ...]:
    """The library's effects for this record, bounds and scales from the record's ranges.

    ``scales``: ``force`` R_u, ``position`` R_x, ``velocity`` R_v, ``x_min``, ``x_max``.
    A progressive (cubic) term may soften as well as harden here (k3 of either sign): a
    drive's travel is two-sided. The end stop's S may lie anywhere in the travel; a stop
    the record does not pass on both sides is set aside before it is named
    (:mod:`panto_doe.discrepancy.plausibility`: this rule replaces a bound of 10–90 % of the
    samples chosen after seeing table cases).
    """
    ru, rx, rv = scales["force"], scales["position"], scales["velocity"]
    src = "assumed: bounds from the record's ranges (force, position, velocity)"

    def spec(name, lo, hi, sc):
        return ParamSpec(name, lo, hi, sc, (lo, hi), src)

    k_sc = ru / rx
    table = (
        ("friction", (spec("friction_N", 0.0, ru, 0.02 * ru),), "Coulomb friction F sign(ẋ)"),
        (
            "viscous_damping",
            (spec("viscous_damping_Ns_per_m", 0.0, 1e3 * ru / rv, ru / rv),),
            "changed viscous damping C",
        ),
        (
            "stiffness",
            (spec("stiffness_N_per_m", 0.0, 1e3 * k_sc, k_sc),),
            "changed (or missing) spring stiffness K",
        ),
        ("preload", (spec("preload_N", -ru, ru, 0.02 * ru),), "constant force P"),
        (
            "end_stop",
            (
                spec(
                    "end_stop_distance_m",
                    scales["x_min"],
                    scales["x_max"],
                    0.1 * rx,
                ),
                spec("end_stop_stiffness_N_per_m", 0.0, 1e4 * k_sc, 10 * k_sc),
            ),
            "end stop at S (x > S) with stiffness K_B",
        ),
        (
            "progressive_stiffness",
            (
                spec(
                    "progressive_stiffness_N_per_m3",
                    -1e4 * ru / rx**3,
                    1e4 * ru / rx**3,
                    ru / rx**3,
                ),
            ),
            "cubic spring k3 x³ (hardening > 0, softening < 0)",
        ),
        (
            "quadratic_damping",
            (spec("quadratic_damping_Ns2_per_m2", 0.0, 1e3 * ru / rv**2, ru / rv**2),),
            "quadratic damping c2 ẋ|ẋ|",
        ),
    )
    return tuple(
        dataclasses.replace(
            effect(name, "free_decay"), kinds=(KIND,), params=params, description=desc, seeds=()
        )
        for name, params, desc in table
    )


def _mass_spec(scales: dict[str, float]) -> ParamSpec:
    m_sc = scales["force"] / max(scales["acceleration"], 1e-300)
    return ParamSpec("mass_kg", 1e-6 * m_sc, 1e4 * m_sc, m_sc, (0.0, 1e4 * m_sc), "refit")


def refit_specs(exp: DrivenExperiment, effects, scales) -> tuple[ParamSpec, ...]:
    """Specs of the declared refits (the effects' own, the mass from the record's scales)."""
    specs = {p.name: p for e in effects for p in e.params}
    specs["mass_kg"] = _mass_spec(scales)
    return tuple(specs[name] for name in exp.refit)


# --------------------------------------------------------------------------- the problem
@dataclass
class DrivenSetup:
    """What a driven problem is built from (kept for the validation prediction)."""

    method: str
    window: float
    substeps: int
    interpolation: str
    interpolation_reason: str
    scales: dict[str, float]
    smoothing: float
    v_reg: float
    v_stick: float
    notes: list[str]
    #: the record's filtered derivatives and regressors (:class:`InverseDynamics`)
    inverse: InverseDynamics | None = None


def _record_arrays(table: pd.DataFrame):
    t = table["time_s"].to_numpy()
    return (
        t,
        table["force_N"].to_numpy(),
        table["position_m"].to_numpy(),
        float(np.median(np.diff(t))),
    )


def _scales(u, x, v, a) -> dict[str, float]:
    def rng(s):
        return max(float(np.ptp(s)), 1e-12)

    return {
        "force": rng(u),
        "position": rng(x),
        "velocity": rng(v),
        "acceleration": rng(a),
        "x_min": float(np.min(x)),
        "x_max": float(np.max(x)),
    }


def _substeps(exp: DrivenExperiment, scales, dt: float) -> int:
    if exp.substeps:
        return exp.substeps
    base = exp.system
    k_eff = base["stiffness_N_per_m"] + max(base["end_stop_stiffness_N_per_m"], 0.0)
    k_eff += (
        3
        * abs(base["progressive_stiffness_N_per_m3"])
        * max(abs(scales["x_min"]), abs(scales["x_max"])) ** 2
    )
    omega = np.sqrt(max(k_eff, 0.0) / base["mass_kg"])
    return int(np.clip(np.ceil(omega * dt / OMEGA_STEP), 1, 1000))


def input_interpolation(exp: DrivenExperiment, u: np.ndarray, dt: float) -> tuple[str, str]:
    """How output_error reconstructs the force between samples, and why (the rule of the
    module docstring: band-limited on a coarse record, linear otherwise, unless declared)."""
    if exp.input_interpolation:
        return exp.input_interpolation, "declared in the experiment file"
    spp = samples_per_period(u, dt)
    if spp < MIN_SAMPLES_PER_PERIOD:
        return "bandlimited", (
            f"the force has {spp:.1f} samples per period at its 99 % bandwidth "
            f"(< {MIN_SAMPLES_PER_PERIOD:g}): reconstructed band-limited (windowed sinc), "
            "assuming an anti-aliased acquisition"
        )
    return "linear", (
        f"the force has {spp:.1f} samples per period at its 99 % bandwidth "
        f"(>= {MIN_SAMPLES_PER_PERIOD:g}): linear between samples"
    )


def _inverse_dynamics_problem(
    exp: DrivenExperiment, inv: InverseDynamics, base: dict, sigma_u: float, force_range: float
) -> Problem:
    """The inverse-dynamics problem: L u against the model's force, with the exact
    least-squares step of the parameters linear in the law (:func:`linear_step`)."""
    t = exp.runs[0].table["time_s"].to_numpy()
    problem = Problem(
        kind=KIND,
        base=base,
        t=inv.t,
        y=inv.y,
        channel=np.zeros(inv.t.size, int),
        predict=inv.predict,
        bias_fraction=0.0,  # the force sensor's bias: a constant force (bias_spec)
        drift_fraction=exp.sensor.drift_fraction,
        sigma=np.array([max(inv.residual_sigma(base, sigma_u), 1e-12 * force_range)]),
        white_n_eff_share=inv.noise_n_eff_share(base, sigma_u),
        record_range=np.array([float(np.ptp(exp.runs[0].table["force_N"].to_numpy()))]),
        record_time=np.array([(float(np.mean(t)), float(np.ptp(t)))]),
        noise_above_band=True,
    )
    regressors = inv.regressors()
    problem.linear_step = lambda values, names, mask: linear_step(
        problem, regressors, values, names, mask
    )
    return problem


def linear_step(
    problem: Problem,
    regressors: dict[str, np.ndarray],
    values: dict[str, float],
    names: list[str],
    mask: np.ndarray,
) -> dict[str, float]:
    """``values`` with the fitted names that enter the law linearly (mass, K, C, P, k3, c2,
    and F through sign(v̂)) replaced by their least-squares estimate given the others, the
    sensor's bias and drift solved with them (``Problem.linear_step``).

    Inverse dynamics is linear in these parameters (the measurement chain is linear too, so
    its current state is applied to each regressor): one step reaches their optimum from any
    start — a friction fit cannot stay at F = 0 because a finite-difference step there does
    not see the sign term. Not exact only on the samples where the mechanism may stick
    (friction set-valued, :class:`InverseDynamics`), which the descent that follows refines.
    """
    free = [n for n in names if n in regressors]
    if not free:
        return values
    _own, chain = measurement.split({**problem.base, **values})
    fixed = {**values, **{n: 0.0 for n in free}}
    target = (problem.y - problem.output(fixed))[mask]
    cols = [
        measurement.apply_chain(chain, problem.t, regressors[n], problem.channel)[mask]
        for n in free
    ]
    tau = (problem.t - problem.record_time[0][0]) / max(float(problem.record_time[0][1]), 1e-12)
    sensor = [np.ones(tau.size)] if problem.bias_fraction > 0 else []
    sensor += [tau] if problem.drift_fraction > 0 else []
    cols += [c[mask] for c in sensor]
    coef = np.linalg.lstsq(np.column_stack(cols), target, rcond=None)[0]
    return {**values, **dict(zip(free, coef[: len(free)].tolist(), strict=True))}


def driven_problem(exp: DrivenExperiment) -> tuple[Problem, DrivenSetup]:
    """Fitting problem of a driven record by the experiment's method."""
    t, u, x, dt = _record_arrays(exp.runs[0].table)
    notes = []
    if exp.method == "inverse_dynamics":
        width, cutoff = inverse_dynamics_width(u, x, dt)
        (sigma_u, how_u), (sigma_x, how_x) = noise_level(u, dt), noise_level(x, dt)
        inv = InverseDynamics(t, u, x, dt, width=width, sigma_x=sigma_x)
        notes.append(
            f"differentiator: zero-phase Gaussian low-pass, gain 1/2 at {cutoff:.3g} Hz (the "
            "wider of the force's and the motion's 99 % bandwidths), differentiated exactly; "
            f"white-noise levels: force {sigma_u:.3g} ({how_u}), position {sigma_x:.3g} ({how_x})"
        )
    else:
        inv = InverseDynamics(t, u, x, dt)
    scales = _scales(u, x, inv.Lv, inv.La)
    spp = samples_per_period(x, dt)
    if exp.method == "inverse_dynamics" and spp < MIN_SAMPLES_PER_PERIOD:
        notes.append(
            f"inverse_dynamics on a coarsely sampled record ({spp:.1f} samples per period at "
            f"the motion's 99 % bandwidth, < {MIN_SAMPLES_PER_PERIOD:g}): the filter keeps "
            "little of the motion's band and the non-linear terms are evaluated on a rough "
            "velocity — method: output_error avoids differentiating"
        )
    if exp.method == "output_error" and spp < MIN_SAMPLES_PER_PERIOD:
        notes.append(
            "the white-noise level is estimated from fourth differences, which at "
            f"{spp:.1f} samples per period also see the signal: it is an upper bound, and the "
            "noise-removed gaps are lower bounds — the raw gaps are the safe numbers"
        )
    base = dict(exp.system)
    base.update({"force_bias_N": 0.0, "force_drift_N": 0.0})
    setup = DrivenSetup(
        exp.method,
        inv.width,
        1,
        *input_interpolation(exp, u, dt),
        scales,
        inv.smoothing,
        v_reg=V_REG_SHARE * scales["velocity"],
        v_stick=inv.v_stick,
        notes=notes,
        inverse=inv,
    )
    if exp.method == "inverse_dynamics":
        return _inverse_dynamics_problem(exp, inv, base, sigma_u, scales["force"]), setup
    setup.substeps = _substeps(exp, scales, dt)
    tau = (t - t.mean()) / max(float(np.ptp(t)), 1e-12)
    span = (scales["x_min"], scales["x_max"])
    problem_base = {**base, INITIAL_STATE[0]: inv.Lx[0], INITIAL_STATE[1]: inv.Lv[0]}
    # the reconstruction is linear and keeps constants: bias and drift subtracted after it
    u_fine = resample.upsample(u, setup.substeps, setup.interpolation)
    tau_fine = resample.upsample(tau, setup.substeps, "linear")

    def driven_by(values: dict[str, float], force_fine: np.ndarray) -> np.ndarray:
        drive = force_fine - values["force_bias_N"] - values["force_drift_N"] * tau_fine
        x_init, v_init = (values[name] for name in INITIAL_STATE)
        return simulate_substeps(
            values, drive, dt, x_init, v_init, setup.substeps, span, setup.v_reg, inv.smoothing
        )

    def predict(values: dict[str, float]) -> np.ndarray:
        return driven_by(values, u_fine)

    problem = Problem(
        kind=KIND,
        base=problem_base,
        t=t,
        y=x,
        channel=np.zeros(t.size, int),
        predict=predict,
        bias_fraction=0.0,
        drift_fraction=0.0,
        sigma=np.array([inv.sigma_x]),
        measured_input=True,
    )
    problem.input_noise = _input_noise(problem, u, dt, setup, u_fine, driven_by)
    return problem, setup


def _input_noise(
    problem: Problem,
    u: np.ndarray,
    dt: float,
    setup: DrivenSetup,
    u_fine: np.ndarray,
    driven_by: Callable[[dict[str, float], np.ndarray], np.ndarray],
) -> Callable[[dict[str, float]], tuple[np.ndarray, np.ndarray]] | None:
    """``Problem.input_noise`` of an output_error problem: a realisation of the force's
    noise at its level estimated above the force's band (:func:`noise_std_above_band`),
    reconstructed between samples as the force ``u_fine`` is, and the model's response to
    it (through the measurement chain, which is linear); None when the level cannot be
    estimated."""
    sigma_u = noise_std_above_band(u, dt)
    if sigma_u is None:
        return None
    du = np.random.default_rng(INPUT_NOISE_SEED).normal(0.0, sigma_u, u.size)
    noisy = u_fine + resample.upsample(du, setup.substeps, setup.interpolation)

    def response(values: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        own, chain = measurement.split({**problem.base, **values})
        dy = driven_by(own, noisy) - driven_by(own, u_fine)
        return du, measurement.apply_chain(chain, problem.t, dy, problem.channel)

    return response


def bias_spec(declared_N: float, bound_N: float) -> ParamSpec:
    """The force sensor's bias of an inverse-dynamics record as the constant force P within
    the declared accuracy ``bound_N`` of the declared P: refitted with the base values.

    In inverse dynamics a force-sensor bias and a constant force are the same term, except
    where the mechanism may stick: friction there is the measured force less the rest of
    the law (set-valued), which takes the bias along as P, not as a bias added to the
    prediction afterwards (the sticking samples then kept the bias and the sliding ones did
    not, and a ``preload`` of the bias's size was named beside friction). The ``preload``
    candidate is P beyond the sensor's accuracy.
    """
    return ParamSpec(
        "preload_N",
        declared_N - bound_N,
        declared_N + bound_N,
        max(0.1 * bound_N, 1e-12),
        (declared_N - bound_N, declared_N + bound_N),
        "the force sensor's declared bias (of the force record's range)",
    )


def timing_spec(dt: float) -> ParamSpec:
    """The force channel's timing against the position's, within one sampling interval
    ``dt``: a nuisance every inverse-dynamics model refits (as the sensor's bias), not an
    effect.

    A sampled record aligns its channels only to within one interval: a force that is a
    digital drive's command acts over the interval after its sample (zero-order hold: on
    average dt/2 later than its time stamp), a multiplexed acquisition reads its channels up
    to dt apart, and a sample may stand for an instant or for its interval's mean. Inverse
    dynamics compares the force with the position's second derivative sample by sample, so
    such a skew leaves a residual proportional to the force's rate that a long, quiet record
    resolves: half a millisecond at 1 kHz was ΔBIC −314 on a frictionless axis, named as a
    ``sensor_delay`` although nothing was missing (``tests/discrepancy/
    test_positioning_axis.py``). Delays beyond one interval remain the ``sensor_delay``
    candidate's.
    """
    return ParamSpec(
        measurement.DELAY,
        -dt,
        dt,
        0.1 * dt,
        (-dt, dt),
        "the record's sampling: channels aligned to within one sampling interval",
    )


def sensor_specs(exp: DrivenExperiment, scales) -> tuple[ParamSpec, ...]:
    """Output error: the force sensor's bias and drift as bounded input parameters."""
    out = []
    for name, frac in (
        ("force_bias_N", exp.sensor.bias_fraction),
        ("force_drift_N", exp.sensor.drift_fraction),
    ):
        if frac > 0:
            b = frac * scales["force"]
            out.append(ParamSpec(name, -b, b, max(b, 1e-12), (-b, b), "declared sensor accuracy"))
    return tuple(out)


def initial_state_specs(base: dict[str, float], scales) -> tuple[ParamSpec, ...]:
    """Output error: the initial position and velocity, fitted in every model around their
    filtered estimates (the first sample of L x and L ẋ, :class:`InverseDynamics`).

    On a coarse record the filtered velocity at the record's first sample is poor: on four
    records of the score table at 50 Hz (6 samples a period) it was off by 0.01–0.11 m/s of
    a ≈ 3 m/s range, a free oscillation at the resonance of up to 18 × the position noise in
    the first seconds, which a candidate was then judged on (a spectral peak at the dominant
    frequency). Bounds: the estimates ± a tenth of the position range and ± the velocity
    range, wide beside those errors.
    """
    half = {INITIAL_STATE[0]: 0.1 * scales["position"], INITIAL_STATE[1]: scales["velocity"]}
    return tuple(
        ParamSpec(
            name,
            base[name] - h,
            base[name] + h,
            0.01 * h,
            (base[name] - h, base[name] + h),
            "the record's first sample (filtered)",
            off=base[name],
        )
        for name, h in half.items()
    )


# --------------------------------------------------------------------------- seeds
def _linear_estimate(inv: InverseDynamics, names: list[str], problem_values: dict) -> dict:
    """Equation-error least squares of the parameters linear in the law (mass, K, C, P, k3,
    c2, F with the sign of ẋ) from the filtered record ``inv``: the classic start of an
    output-error fit. Other names (S, K_B) keep their values."""
    regressors = inv.regressors()
    free = [n for n in names if n in regressors]
    if not free:
        return {}
    fixed = {**problem_values, **{n: 0.0 for n in free}}
    target = inv.y - inv.predict(fixed)
    coef = np.linalg.lstsq(np.column_stack([regressors[n] for n in free]), target, rcond=None)[0]
    return dict(zip(free, coef.tolist(), strict=True))


def driven_seeds(inv: InverseDynamics, problem: Problem, scales, refit):
    """Start values per effect: the equation-error estimate of the effect's (and refits')
    linear parameters, the base values, and fixed starts across the range."""
    refit_names = [p.name for p in refit]
    seeds: dict[str, list[dict[str, float]]] = {}
    for eff in driven_effects(scales):
        own = list(eff.names)
        lin = _linear_estimate(inv, own + refit_names, problem.base)
        starts = [lin] if lin else []
        if eff.name == "end_stop":
            for s in np.linspace(scales["x_min"], scales["x_max"], 8)[1:-1]:
                for kb in (3.0, 10.0):
                    k = max(problem.base["stiffness_N_per_m"], scales["force"] / scales["position"])
                    starts.append(
                        {
                            "end_stop_distance_m": float(s),
                            "end_stop_stiffness_N_per_m": kb * k,
                            **{n: lin[n] for n in refit_names if n in lin},
                        }
                    )
        else:
            p = eff.params[0]
            for v in np.geomspace(p.scale * 0.05, p.scale * 20, 6):
                starts.append({p.name: float(v)})
        seeds[eff.name] = starts
    return lambda eff: seeds.get(eff.name, [])


def null_start(inv: InverseDynamics, problem: Problem, refit) -> dict[str, float]:
    """Start of the base-model fit: declared values or their equation-error estimate."""
    names = [p.name for p in refit if p.name in SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS]
    lin = _linear_estimate(inv, names, problem.base)
    declared = {p.name: problem.base[p.name] for p in refit}
    if not lin:
        return declared
    candidate = {**declared, **lin}
    specs = list(refit)
    trial = [fit(problem, specs, [s], max_nfev=1) for s in (declared, candidate)]
    return candidate if trial[1].rss < trial[0].rss else declared


# --------------------------------------------------------------------------- validation
def predict_record(exp: DrivenExperiment, setup: DrivenSetup, table: pd.DataFrame, values):
    """(time, measured, predicted) of the frozen model on another record, same method."""
    t, u, x, dt = _record_arrays(table)
    inv = InverseDynamics(t, u, x, dt, width=setup.window)
    own, chain = measurement.split(values)
    if setup.method == "inverse_dynamics":
        return (
            inv.t,
            inv.y,
            measurement.apply_chain(chain, inv.t, inv.predict(own), np.zeros(inv.t.size, int)),
        )
    span = (float(np.min(x)), float(np.max(x)))
    pred = simulate(
        {**own, "force_bias_N": 0.0, "force_drift_N": 0.0},
        u - own.get("force_bias_N", 0.0),
        dt,
        inv.Lx[0],
        inv.Lv[0],
        setup.substeps,
        span,
        max(float(np.ptp(inv.Lv)), 1e-12),
        setup.v_reg,
        setup.smoothing,
        setup.interpolation,
    )
    return t, x, measurement.apply_chain(chain, t, pred, np.zeros(t.size, int))


def gap_of(measured: np.ndarray, predicted: np.ndarray, sigma: float) -> dict[str, float]:
    """Gap of a prediction: noise-removed and raw NRMSE, RMS error (record units)."""
    r = measured - predicted
    rng = max(float(np.ptp(measured)), 1e-300)
    rms = float(np.sqrt(np.mean(r**2)))
    return {
        "nrmse": float(np.sqrt(max(rms**2 - sigma**2, 0.0)) / rng),
        "nrmse_raw": rms / rng,
        "rms": rms,
        "rms_noise_removed": float(np.sqrt(max(rms**2 - sigma**2, 0.0))),
    }


# --------------------------------------------------------------------------- plausibility
def plausibility(exp: DrivenExperiment) -> str:
    """What looks wrong with the record's scale against the experiment, or "".

    The base model's force for the measured motion (inverse dynamics of the declared
    system) must be of the measured force's order: a ratio beyond :data:`SCALE_RATIO`
    either way means the position or force is in other units than declared (mm under an
    _m column gives × 1000), or the declared mass, stiffness and damping are off by as much.
    """
    t, u, x, dt = _record_arrays(exp.runs[0].table)
    inv = InverseDynamics(t, u, x, dt)
    model_rms = float(np.std(inv.predict(exp.system)))
    meas_rms = float(np.std(inv.y))
    if meas_rms <= 0 or model_rms <= 0:
        return ""
    ratio = model_rms / meas_rms
    if ratio > SCALE_RATIO or ratio < 1 / SCALE_RATIO:
        fu, xu = exp.units["force_N"], exp.units["position_m"]
        return (
            f"scale mismatch: for the measured motion the declared system needs a force of "
            f"RMS {model_rms:.4g} {fu}, the measured force has RMS {meas_rms:.4g} {fu} "
            f"(× {ratio:.3g}); check the units of position_m ({xu} declared) and force_N "
            f"({fu} declared) — a position in mm under an m column gives × 1000 — and the "
            "declared mass, stiffness and damping"
        )
    return ""


def with_values(exp: DrivenExperiment, **changes) -> DrivenExperiment:
    """Copy of the experiment with fields replaced (tests)."""
    return dataclasses.replace(exp, **changes)


def corrected_system_doc(exp: DrivenExperiment, values: dict[str, float], summary: dict) -> dict:
    """``corrected_model.yaml`` of a driven experiment: the system block with sources."""
    fitted = set(summary["fitted"])
    if exp.method == "inverse_dynamics" and "preload" not in (summary["named_effect"] or ""):
        fitted.discard("preload_N")  # refitted as the sensor's bias (bias_spec), no force
        values = {**values, "preload_N": exp.system["preload_N"]}
    system = {}
    for name in SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS:
        value = float(values[name])
        src = (
            f"discrepancy: fitted ({summary['named_effect'] or 'base model refit'}) to "
            f"{exp.runs[0].data_path.name}"
            if name in fitted or name in exp.refit
            else f"experiment file {exp.path.name}"
        )
        system[name] = {"value": value, "source": src}
    return {
        "name": f"{exp.path.stem}_corrected",
        "kind": KIND,
        "description": f"driven system corrected by the discrepancy workflow from "
        f"{exp.path.name}: verdict {summary['verdict']}, named effect "
        f"{summary['named_effect']}",
        "units": parameter_units(exp),
        "system": system,
    }


def load_yaml_system(path: Path) -> dict[str, float]:
    """Values of a ``corrected_model.yaml`` written by :func:`corrected_system_doc`."""
    doc = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    return {k: float(v["value"]) for k, v in doc["system"].items()}


def driven_case(exp: DrivenExperiment):
    """The workflow's case of a driven experiment (problem, library, seeds, refits, hooks).

    The refitted base values start from the better of the declared values and their
    equation-error estimate (:func:`null_start`); every candidate refits them too.
    """
    problem, setup = driven_problem(exp)
    effects = driven_effects(setup.scales)
    refit = refit_specs(exp, effects, setup.scales)
    if setup.method == "inverse_dynamics":
        force = exp.runs[0].table["force_N"].to_numpy()
        bias = exp.sensor.bias_fraction * float(np.ptp(force))
        refit = (*refit, bias_spec(problem.base["preload_N"], bias), timing_spec(setup.inverse.dt))
        problem.base[measurement.DELAY] = 0.0
    if setup.method == "output_error":
        refit = (
            refit
            + sensor_specs(exp, setup.scales)
            + initial_state_specs(problem.base, setup.scales)
        )
    problem.base.update(null_start(setup.inverse, problem, refit))
    seeds = driven_seeds(setup.inverse, problem, setup.scales, refit)
    fingerprint = {
        "method": setup.method,
        "filter_width_samples": setup.window,
        "substeps": setup.substeps,
        "input_interpolation": setup.interpolation if setup.method == "output_error" else None,
        "samples_per_period": samples_per_period(
            exp.runs[0].table["position_m"].to_numpy(), float(np.median(np.diff(problem.t)))
        ),
    }
    return Case(
        problem,
        effects,
        seeds,
        refit,
        fingerprint,
        {name: name for name in problem.base},
        # pairs by forward selection (the best single with every other effect, and the
        # pairs among the best singles), as on line tests: output error's evaluations are
        # simulations; inverse dynamics refits every single's linear parameters jointly
        # with the base values (linear_step), so a single is not left biased by a missing
        # partner
        all_pairs=False,
        hooks=DrivenHooks(exp, setup),
        plausible=mechanism_checks(
            exp.runs[0].table["time_s"].to_numpy(),
            exp.runs[0].table["position_m"].to_numpy(),
            problem.base,
        ),
        tolerance=exp.tolerance,
    )


@dataclass
class DrivenHooks:
    """Kind-specific parts of the outputs: corrected model, curves, summary additions."""

    exp: DrivenExperiment
    setup: DrivenSetup

    @property
    def unit(self) -> str:
        return self.exp.units[
            "force_N" if self.setup.method == "inverse_dynamics" else "position_m"
        ]

    def corrected_doc(self, values: dict[str, float], summary: dict) -> dict:
        return corrected_system_doc(self.exp, values, summary)

    def curves(self, problem: Problem, base_pred, corr_pred) -> list[dict]:
        what = "force" if self.setup.method == "inverse_dynamics" else "position"
        return [
            {
                "title": f"driven ({self.setup.method}): {what}",
                "x": problem.t,
                "xlabel": "time [s]",
                "ylabel": f"{what} [{self.unit}]",
                "measured": problem.y,
                "base": base_pred,
                "corrected": corr_pred,
            }
        ]

    def summary(self, problem: Problem, base_values, corrected_values, named) -> dict:
        exp, setup = self.exp, self.setup
        why = (
            "declared in the experiment file"
            if exp.method_given
            else "the default (no method: in the experiment file)"
        )
        out = {
            "method": setup.method,
            "method_reason": why,
            "differentiator": (
                f"Gaussian filter L of width {setup.window:.3g} samples (zero phase, gain 1/2 "
                f"at {HALF_GAIN_SIGMA_S / (setup.window * setup.inverse.dt):.3g} Hz, truncated at "
                f"{TRUNCATE:g} widths) and its exact first and second derivatives; the "
                "measured force filtered by the same L"
            ),
            "substeps": setup.substeps if setup.method == "output_error" else None,
            "input_interpolation": (
                {"method": setup.interpolation, "reason": setup.interpolation_reason}
                if setup.method == "output_error"
                else None
            ),
            "parameter_units": parameter_units(exp),
            "base_refit": {k: v for k, v in base_values.items() if k in exp.refit},
        }
        if setup.method == "inverse_dynamics":  # the nuisances refitted with the base values
            out["force_bias_N"] = base_values["preload_N"] - exp.system["preload_N"]
            out["force_timing_s"] = base_values[measurement.DELAY]
        out["notes"] = list(setup.notes)
        if exp.validation is not None:
            table = exp.validation.table
            sigma = noise_std(
                table["position_m" if setup.method == "output_error" else "force_N"].to_numpy()
            )
            gaps = {}
            for label, values in (("before", base_values), ("after", corrected_values)):
                _, meas, pred = predict_record(exp, setup, table, values)
                gaps[label] = gap_of(meas, pred, sigma)
            out["validation_gap"] = {
                "record": str(exp.validation.data_path),
                "rows": list(exp.validation_rows) if exp.validation_rows else None,
                "before": gaps["before"]["nrmse"],
                "after": gaps["after"]["nrmse"],
                "before_raw": gaps["before"]["nrmse_raw"],
                "after_raw": gaps["after"]["nrmse_raw"],
                "rms_before": gaps["before"]["rms"],
                "rms_after": gaps["after"]["rms"],
                "unit": self.unit,
                "model_after": named or "base model (refitted)",
            }
        return out


__all__ = [
    "KIND",
    "DrivenExperiment",
    "category",
    "driven_case",
    "load_driven",
]
