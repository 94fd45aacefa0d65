"""Run conditions of one pantograph–catenary simulation (speed, length, solver settings)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from panto_doe.errors import InputError, nearest
from panto_doe.model.time_steps import FILTERED_CORNER_HZ, verified_step_s

FORCE_BACKENDS = ("symbolic", "python", "linear")
CONFIGURATIONS = ("full", "reduced")
ROTATION_NODES = ("RotationRxyz", "RotationEulerParameters")


#: Spans of a run by default (Larsson & Drugge: "run for 12 spans").
DEFAULT_N_SPANS = 12
#: Fewest spans of a run: the start-up span (span 0, where the pantograph is set onto the
#: line and the transient decays) and a window of two spans after it.
MIN_SPANS = 3
#: Most spans of a run (200 spans of 60 m are 12 km: far longer than any evaluation needs).
MAX_SPANS = 200
#: Solver steps [s] a run may take: h ≤ 1e-3 s the coarsest candidate measured
#: (benchmarks/convergence_defaults.py), h ≥ 3.125e-5 s the smallest step run and measured
#: (benchmarks/contact_loss_probe.py). Inside it, the default step is the one verified for the
#: catenary kind and the band read (data/verified_time_steps.yaml,
#: :func:`panto_doe.model.time_steps.verified_step_s`); a coarser one is allowed with a warning.
TIME_STEP_RANGE_S = (3.125e-5, 1e-3)
#: Default low-pass corner [Hz] of the contact force before the statistics: the 0–20 Hz band
#: EN 50317, EN 50318 and EN 50367 read. 0 reads the unfiltered force (Larsson & Drugge's σ).
DEFAULT_LOWPASS_HZ = FILTERED_CORNER_HZ
#: Default Newton relative tolerance: 1e-4 instead of 1e-5 moves σ by −0.11 % at C−K+F−S+
#: 220 km/h and F_m and σ by ≤ 0.01 % at Table 1 (data/model_assumptions.md;
#: benchmarks/bench_model.py, lever ``tolerance``), and saves ~10 % of the CPU time.
DEFAULT_NEWTON_TOLERANCE = 1e-4
#: Default output (sensor) period [s]: the time series at 1 kHz, not every solver step
#: (F_m and σ move ≤ 0.01 % at Table 1, benchmarks/bench_model.py, lever ``output``).
DEFAULT_OUTPUT_PERIOD_S = 1e-3


def middle_spans(n_spans: int) -> tuple[int, int]:
    """Default statistics window of an ``n_spans`` run: the two middle spans, clear of the
    line's ends as the paper's (spans 5–7 of 12) and never the start-up span 0."""
    first = max(1, (n_spans - 2) // 2)
    return (first, first + 2)


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def check_spans(n_spans: object, eval_spans: object = None) -> tuple[int, int]:
    """The one rule for a run's length and evaluation window (API, CLI and study files).

    Parameters
    ----------
    n_spans : int
        Spans simulated, ``MIN_SPANS ≤ n_spans ≤ MAX_SPANS``.
    eval_spans : pair of int or None
        ``[first, last)`` with ``1 ≤ first < last ≤ n_spans`` (span 0 carries the start-up
        transient); None takes :func:`middle_spans`.

    Returns
    -------
    tuple of int
        The evaluation window.

    Raises
    ------
    InputError
        Naming ``run.n_spans`` or ``run.eval_spans``, the value and what is allowed.
    """
    if not _is_int(n_spans) or not MIN_SPANS <= n_spans <= MAX_SPANS:
        raise InputError(
            "bad number of spans",
            field="run.n_spans",
            value=n_spans,
            allowed=f"a whole number {MIN_SPANS}–{MAX_SPANS} (span 0 is the start-up, "
            "the evaluation window follows it)",
        )
    if eval_spans is None:
        return middle_spans(n_spans)
    spans = tuple(eval_spans) if isinstance(eval_spans, list | tuple) else (eval_spans,)
    if len(spans) != 2 or not all(map(_is_int, spans)) or not 1 <= spans[0] < spans[1] <= n_spans:
        raise InputError(
            "evaluation window outside the run or on its start-up span",
            field="run.eval_spans",
            value=list(spans),
            allowed=f"[first, last) with 1 ≤ first < last ≤ n_spans = {n_spans} (span 0 "
            "is the start-up transient); omit it for the two middle spans",
        )
    return (int(spans[0]), int(spans[1]))


def check_time_step(time_step_s: object) -> float:
    """The one rule for the solver step: a number inside :data:`TIME_STEP_RANGE_S`.

    Raises
    ------
    InputError
        Naming ``run.time_step_s``, the value and the verified range.
    """
    low, high = TIME_STEP_RANGE_S
    if (
        isinstance(time_step_s, bool)
        or not isinstance(time_step_s, int | float)
        or not low <= time_step_s <= high
    ):
        raise InputError(
            "time step outside the range the model is verified at",
            field="run.time_step_s",
            value=time_step_s,
            allowed=f"{low:g} ≤ h ≤ {high:g} s (the steps measured, docs/time_steps.md), or "
            "omit it for the step verified for the line and the band read",
        )
    return float(time_step_s)


@dataclass(frozen=True)
class RunConditions:
    """Conditions of one run.

    Attributes
    ----------
    speed_kmh : float
        Train speed [km/h].
    n_spans : int
        Number of spans of the line (the paper: 12). The run ends once the last contact point
        has passed the evaluation window and the tail its statistics read
        (:func:`panto_doe.model.assembly.window_travel_m`): the spans after that are
        built (the FE line's waves reflect from them) but not run.
    eval_spans : tuple[int, int] or None
        ``[first, last)`` span indices of the evaluation window of the head centre; None
        (default) takes the two middle spans of ``n_spans`` (:func:`middle_spans`: 5 and 6,
        0-based, of the paper's 12, "the two intermediate spans"). A tuple after construction;
        :func:`check_spans` states the rule.
    time_step_s : float or None
        Constant step of the generalized-α integrator [s], allowed :data:`TIME_STEP_RANGE_S`
        (:func:`check_time_step`); None (default) takes the step verified for the catenary
        kind and the band read, set by :meth:`resolved` when the model is built.
    newton_relative_tolerance : float
        Newton relative tolerance (default :data:`DEFAULT_NEWTON_TOLERANCE`, Exudyn's 1e-8).
    spectral_radius : float
        Generalized-α spectral radius at infinity (Exudyn default 0.9).
    rotation_node : str
        ``RotationRxyz`` (project) or ``RotationEulerParameters`` (Exudyn default).
    force_backend : str
        ``symbolic`` (default), ``python`` user functions, or ``linear`` built-in connectors
        (the benchmark's floor variant; drops friction, end stops and contact loss).
    configuration : str
        ``full`` 3D pantograph or ``reduced`` (frame locked, strips in pure heave).
    output_period_s : float
        Sensor sampling period [s] (default :data:`DEFAULT_OUTPUT_PERIOD_S`); 0 means
        every time step.
    time_limit_s : float
        Wall-time guard [s]; a run that exceeds it stops and raises SimulationError.
    trailing_pantographs_m : tuple of float
        Distances [m] of further pantographs behind the leading one (empty: one pantograph).
    lowpass_hz : float
        Low-pass corner [Hz] of the contact force before the statistics (zero-phase):
        :data:`DEFAULT_LOWPASS_HZ` (the standards' 0–20 Hz band) by default, 0 unfiltered.
    """

    speed_kmh: float
    n_spans: int = DEFAULT_N_SPANS
    eval_spans: tuple[int, int] | None = None
    time_step_s: float | None = None
    newton_relative_tolerance: float = DEFAULT_NEWTON_TOLERANCE
    spectral_radius: float = 0.9
    rotation_node: str = "RotationRxyz"
    force_backend: str = "symbolic"
    configuration: str = "full"
    output_period_s: float = DEFAULT_OUTPUT_PERIOD_S
    time_limit_s: float = 300.0
    trailing_pantographs_m: tuple[float, ...] = ()
    lowpass_hz: float = DEFAULT_LOWPASS_HZ

    def __post_init__(self) -> None:
        def bad(name: str, allowed: str) -> InputError:
            return InputError(
                "bad run condition", field=f"run.{name}", value=getattr(self, name), allowed=allowed
            )

        for name in ("speed_kmh", "newton_relative_tolerance", "time_limit_s"):
            value = getattr(self, name)
            if not _is_number(value) or value <= 0:
                raise bad(name, "number > 0")
        if self.time_step_s is not None:
            check_time_step(self.time_step_s)
        if not _is_number(self.output_period_s) or self.output_period_s < 0:
            raise bad("output_period_s", "number >= 0")
        if not _is_number(self.spectral_radius) or not 0.0 <= self.spectral_radius <= 1.0:
            raise bad("spectral_radius", "0 <= value <= 1")
        object.__setattr__(self, "eval_spans", check_spans(self.n_spans, self.eval_spans))
        trailing = self.trailing_pantographs_m
        if not isinstance(trailing, list | tuple) or not all(
            _is_number(d) and d > 0 for d in trailing
        ):
            raise bad("trailing_pantographs_m", "list of distances > 0 [m]")
        object.__setattr__(self, "trailing_pantographs_m", tuple(float(d) for d in trailing))
        if not _is_number(self.lowpass_hz) or self.lowpass_hz < 0:
            raise bad("lowpass_hz", "0 (unfiltered) or a corner > 0 [Hz] (default 20)")
        for name, allowed in (
            ("force_backend", FORCE_BACKENDS),
            ("configuration", CONFIGURATIONS),
            ("rotation_node", ROTATION_NODES),
        ):
            if getattr(self, name) not in allowed:
                raise bad(name, ", ".join(allowed))

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> RunConditions:
        """Build from a plain dict (unknown keys → InputError naming the nearest field)."""
        names = [f.name for f in dataclasses.fields(cls)]
        for key in values:
            if key not in names:
                guess = nearest(str(key), names)
                hint = f"; did you mean '{guess}'?" if guess else ""
                raise InputError(
                    f"unknown run condition{hint}", field=f"run.{key}", allowed=", ".join(names)
                )
        if "speed_kmh" not in values:
            raise InputError("missing run condition", field="run.speed_kmh", allowed="number > 0")
        return cls(**values)

    def to_dict(self) -> dict[str, Any]:
        """Plain, picklable dict of the fields."""
        out = dataclasses.asdict(self)
        out["eval_spans"] = list(self.eval_spans)
        out["trailing_pantographs_m"] = list(self.trailing_pantographs_m)
        return out

    def resolved(self, catenary_kind: str, step_band_hz: float | None = None) -> RunConditions:
        """These conditions with the step set: the run's, or the one verified for
        ``catenary_kind`` and the band ``step_band_hz`` the line carries (the catenary
        kind's ``step_band_hz``; None: the band read)
        (:func:`~panto_doe.model.time_steps.verified_step_s`)."""
        if self.time_step_s is not None:
            return self
        band = self.lowpass_hz if step_band_hz is None else step_band_hz
        step = verified_step_s(catenary_kind, band)
        return dataclasses.replace(self, time_step_s=step)

    @property
    def speed_m_per_s(self) -> float:
        """Speed [m/s]."""
        return self.speed_kmh / 3.6
