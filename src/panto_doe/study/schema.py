"""The study file schema (pydantic): what a railway engineer writes to describe a study.

A study names a parameter set and its overrides, the run conditions, the factors (each a
dotted path into the parameters or into the run conditions), the design, the responses, the
analysis and how to execute the runs. Every model refuses unknown keys (``extra='forbid'``),
non-finite numbers and implicit type conversions (``strict``): a YAML ``"220"`` is not a
speed.

References
----------
Larsson & Drugge, "Dynamic behaviour of pantographs due to different wear situations"
(the paper): Table 2 ranges, the 2^4 design of Table 3 at 220 km/h, 12 spans with the two
intermediate spans evaluated.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from panto_doe.doe.designs.registry import ANALYSES, DESIGN_TYPES
from panto_doe.report.reference import REFERENCE_NAME
from panto_doe.schema_base import NAME_PATTERN, StrictModel

STUDY_NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
KEEP_PATTERN = r"^(worst|r[0-9]{4,6})$"
MAX_KEPT_TIMESERIES = 20
SCHEDULER_PATTERN = r"^(tcp|tls|ws|wss|inproc|ucx)://[^\s/]+(:[0-9]{1,5})?/?$"

#: The ``design.type`` names (:data:`panto_doe.doe.designs.registry.DESIGN_TYPES`).
DesignType = Literal[tuple(DESIGN_TYPES)]  # type: ignore[valid-type]
AnalysisModel = Literal[ANALYSES]  # type: ignore[valid-type]
ReferenceName = Literal[REFERENCE_NAME]  # type: ignore[valid-type]


class ModelSpec(StrictModel):
    """The model: a parameter set and overrides by dotted path."""

    parameter_set: str = Field(
        min_length=1,
        pattern=r"^[^\x00-\x1f]+$",
        description="a parameter-set name (data/parameter_sets/NAME.yaml) or a YAML path "
        "relative to the study file",
    )
    overrides: dict[str, float] = Field(
        default_factory=dict, description="dotted parameter path → number"
    )


class SpeedSweepSpec(StrictModel):
    """Speeds from ``start_kmh`` to ``stop_kmh`` inclusive in steps of ``step_kmh``."""

    start_kmh: float = Field(gt=0, le=600, description="a speed in km/h, 0 < v ≤ 600")
    stop_kmh: float = Field(gt=0, le=600, description="a speed in km/h, 0 < v ≤ 600")
    step_kmh: float = Field(gt=0, le=600, description="a speed step in km/h, > 0")


class RunSpec(StrictModel):
    """Run conditions: one speed, a list of speeds or a sweep; spans; evaluation window."""

    speed_kmh: float | None = Field(
        default=None, gt=0, le=600, description="a speed in km/h, 0 < v ≤ 600"
    )
    speeds_kmh: list[float] | None = Field(
        default=None, min_length=1, description="a list of speeds in km/h"
    )
    speed_sweep_kmh: SpeedSweepSpec | None = Field(
        default=None, description="{start_kmh, stop_kmh, step_kmh}"
    )
    n_spans: int | None = Field(
        default=None,
        description="a whole number of spans, the same rule as panto-doe simulate --spans; "
        "the model's default (12) when omitted",
    )
    eval_spans: list[int] | None = Field(
        default=None,
        description="[first, last) span indices of the evaluation window; the two middle "
        "spans when omitted",
    )
    time_step_s: float | None = Field(
        default=None,
        description="a solver step in s, 3.125e-5 ≤ h ≤ 1e-3; the step verified for the "
        "line and the band read when omitted (docs/time_steps.md)",
    )
    lowpass_hz: float | None = Field(
        default=None,
        ge=0,
        description="low-pass corner in Hz of the contact force the statistics read: 0 for "
        "the unfiltered force; the standards' 0–20 Hz band when omitted",
    )
    trailing_pantographs_m: list[float] = Field(
        default_factory=list,
        description="distances [m] of further pantographs behind the leading one (a list "
        "longer than the model takes is refused, naming its limit)",
    )
    configuration: Literal["full", "reduced"] | None = Field(
        default=None,
        description="full 3D pantograph or reduced (frame locked, strips in heave); "
        "the model's default (full) when omitted",
    )


class DistributionSpec(StrictModel):
    """Distribution of a factor in a Latin hypercube (sampled by inverse CDF, within bounds)."""

    kind: Literal["uniform", "normal", "lognormal"] = Field(
        description="uniform, normal or lognormal"
    )
    mean: float | None = Field(
        default=None, description="normal: mean of the value; lognormal: mean of its log"
    )
    sd: float | None = Field(
        default=None, gt=0, description="normal: sd of the value; lognormal: sd of its log"
    )


class FactorSpec(StrictModel):
    """One factor: a name, a dotted path, two levels (low/high) or a list of levels, a unit."""

    name: str = Field(pattern=NAME_PATTERN, max_length=40, description="a name like C or K_c")
    path: str = Field(
        min_length=1,
        description="a dotted parameter path (head_suspension.viscous_damping_Ns_per_m) or "
        "run.speed_kmh",
    )
    unit: str = Field(min_length=1, max_length=40, description="the unit, e.g. Ns/m")
    low: float | None = Field(default=None, description="the low (−) level")
    high: float | None = Field(default=None, description="the high (+) level")
    levels: list[float] | None = Field(
        default=None, min_length=2, description="a list of at least two levels"
    )
    distribution: Literal["uniform", "normal", "lognormal"] | DistributionSpec = Field(
        default="uniform", description="uniform, normal, lognormal or {kind, mean, sd}"
    )
    description: str = Field(default="", description="free text")


class DesignSpec(StrictModel):
    """The design: its type, its options (checked per type) and the seed of the run order."""

    type: DesignType = Field(description="the design type")
    options: dict[str, Any] = Field(default_factory=dict, description="options of the type")
    seed: int = Field(default=0, ge=0, le=2**32 - 1, description="a whole number ≥ 0")
    randomize: bool = Field(default=True, description="randomise the run order (true/false)")


class PoolingSpec(StrictModel):
    """How an unreplicated two-level design gets error degrees of freedom for its ANOVA
    (:func:`panto_doe.doe.analysis.factorial_anova`)."""

    rule: Literal["order", "lenth", "auto", "none"] = Field(
        default="auto",
        description="order (pool interactions of that order and above), lenth (pool the "
        "terms inside Lenth's margin of error), auto (lenth when saturated) or none",
    )
    order: int = Field(default=3, ge=2, le=10, description="interaction order ≥ 2")


class GoalSpec(StrictModel):
    """The desirability of one response (Derringer & Suich 1980)."""

    response: str = Field(min_length=1, description="one of the study's responses")
    goal: Literal["maximize", "minimize", "target"] = Field(
        description="maximize, minimize or target"
    )
    low: float = Field(description="lower limit (d = 0 below it for maximize and target)")
    high: float = Field(description="upper limit (d = 0 above it for minimize and target)")
    target: float | None = Field(
        default=None, description="only for goal target: low < target < high"
    )
    weight: float = Field(default=1.0, gt=0, le=10, description="exponent of d, 0 < weight ≤ 10")


class OptimizeSpec(StrictModel):
    """Several responses at once: desirability goals and the region searched."""

    goals: list[GoalSpec] = Field(min_length=1, description="a list of {response, goal, low, high}")
    region: Literal["design", "cube"] = Field(
        default="design",
        description="design (the factor ranges within the runs' largest distance from the "
        "centre) or cube (the factor ranges)",
    )


class AnalysisSpec(StrictModel):
    """Which analyses to run (default: those that fit the design), the pooling rule and the
    multi-response optimisation of response surfaces."""

    models: list[AnalysisModel] | None = Field(default=None, description=", ".join(ANALYSES))
    pooling: PoolingSpec = Field(default_factory=PoolingSpec, description="{rule, order}")
    optimize: OptimizeSpec | None = Field(
        default=None, description="{goals: [{response, goal, low, high, target, weight}], region}"
    )


class ExecutionSpec(StrictModel):
    """How runs are executed."""

    backend: Literal["local", "serial", "dask"] = Field(
        default="local", description="local, serial or dask"
    )
    workers: int | None = Field(default=None, ge=1, le=1024, description="workers, 1–1024")
    scheduler: str | None = Field(
        default=None,
        pattern=SCHEDULER_PATTERN,
        description="a Dask scheduler address like tcp://127.0.0.1:8786",
    )
    timeout_s: float | None = Field(
        default=900.0, gt=0, description="per-run time limit in s, > 0, or null"
    )
    retries: int = Field(default=0, ge=0, le=10, description="retries per run, 0–10")


class Study(StrictModel):
    """A complete study file."""

    name: str = Field(
        pattern=STUDY_NAME_PATTERN, max_length=80, description="a name like table3_220kmh"
    )
    description: str = Field(default="", description="free text")
    reference: ReferenceName | None = Field(
        default=None, description="larsson_drugge_table3 when the study reproduces it"
    )
    model: ModelSpec = Field(description="{parameter_set, overrides}")
    run: RunSpec = Field(description="{speed_kmh | speeds_kmh | speed_sweep_kmh, n_spans, ...}")
    factors: list[FactorSpec] = Field(default_factory=list, description="a list of factors")
    design: DesignSpec = Field(description="{type, options, seed}")
    responses: list[str] = Field(min_length=1, description="metric names like sum_std_N")
    analysis: AnalysisSpec = Field(default_factory=AnalysisSpec, description="{models, pooling}")
    execution: ExecutionSpec = Field(
        default_factory=ExecutionSpec,
        description="{backend, workers, scheduler, timeout_s, retries}",
    )
    output: str | None = Field(
        default=None,
        min_length=1,
        description="results folder (relative to the current folder); default results/NAME",
    )
    keep_timeseries: list[Annotated[str, Field(pattern=KEEP_PATTERN)]] = Field(
        default_factory=list,
        max_length=MAX_KEPT_TIMESERIES,
        description="runs whose time series are written to timeseries/<run_id>.csv: 'worst' "
        "(the run with the largest first response) and run ids like r0011",
    )
