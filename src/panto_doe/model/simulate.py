"""Run one pantograph–catenary simulation and compute the paper's contact-force statistics.

Project solver settings (defaults in :mod:`panto_doe.model.run`, steps checked by
tests/model/test_convergence.py and benchmarks/convergence_defaults.py): generalized-α,
constant step ``run.time_step_s`` (by default the step verified for the catenary kind and the
band read, :mod:`panto_doe.model.time_steps`), Rxyz rotation nodes, Newton relative tolerance
1e-4, sensors sampled every ``run.output_period_s`` (1e-3 s), the fast Exudyn module
(``sys.exudynFast = True``, :mod:`panto_doe.model.exudyn_loader`), no solution file,
sensors stored internally. The system is ``SC.Reset()`` after each run (memory leak with
symbolic user functions otherwise, tests/model/test_memory.py).

Statistics (Larsson & Drugge, eq. 1 and Table 3) of the contact force in the band
``run.lowpass_hz`` (by default 0–20 Hz, zero-phase; 0 unfiltered): over the evaluation
window (head centre in spans ``run.eval_spans``), for the front strip, the rear strip and
their sum: mean F_m, standard deviation σ (population), max, min, F_m ± 3σ and the loss share
(fraction of samples with zero contact force). ``sum_std_N`` = σ_front + σ_rear (the
response of Larsson & Drugge's Table 3).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from panto_doe.model.assembly import BuiltModel, build_model
from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.filters import lowpass
from panto_doe.model.metrics import SUM_STD, SUPPORT_UPLIFT
from panto_doe.model.parameters import Parameters
from panto_doe.model.run import RunConditions
from panto_doe.model.time_steps import band_record

if TYPE_CHECKING:
    import pandas as pd

#: A time series as its columns: name → values, one per sample, in the order written.
#: What the solve returns and the CSV is written from; a DataFrame of the same columns is
#: accepted wherever one is read (``ts[name]``, iteration over the names).
Columns = Mapping[str, np.ndarray]

#: Fewest system coordinates (ODE2 + algebraic) solved with Exudyn's sparse linear solver:
#: one WBL88 on the lumped line (44 + 45) and more solve faster sparse than dense
#: (benchmarks/bench_model.py lever ``sparse``, benchmarks/bench_scale.py with and without
#: ``--dense``); smaller systems were not measured and stay dense.
SPARSE_FROM_COORDINATES = 89


class SimulationError(RuntimeError):
    """A run that did not converge, hit its time limit or produced non-finite forces."""


@dataclass(frozen=True)
class SimulationResult:
    """Time series and metrics of one run.

    Attributes
    ----------
    columns : dict[str, numpy.ndarray]
        The time series (:data:`Columns`): ``time_s, position_m`` (head centre, x = 0 at a
        pole), ``contact_force_{front,rear,total}_N``, ``travel_{front,rear}_{left,right}_m``
        (suspension compression from the top stop), ``suspension_force_..._N``,
        ``strip_height_{front,rear}_m``, ``strip_acceleration_{front,rear}_m_per_s2``
        (:func:`~panto_doe.model.pantograph.wbl88.strip_acceleration_column`), ``head_height_m``
        and ``frame_damper_force_N`` (full configuration), ``catenary_w_{front,rear}_m``.
    metrics : dict
        ``{"total"|"front"|"rear": {statistic: value}, "sum_std_N": float}``.
    wall_time_s : float
        Build + solve wall time.
    run : RunConditions
        The conditions as run: the step resolved (:meth:`RunConditions.resolved`).
    """

    columns: dict[str, np.ndarray]
    metrics: dict[str, Any]
    wall_time_s: float
    run: RunConditions

    @property
    def band(self) -> dict[str, Any]:
        """What the statistics read: the band in words, its corner and the solver step
        (:func:`~panto_doe.model.time_steps.band_record`)."""
        return band_record(self.run)

    def metrics_document(self) -> dict[str, Any]:
        """The metrics as a results file holds them: what they read (``statistics_band``)
        next to the numbers."""
        return {"statistics_band": self.band, **self.metrics}

    @cached_property
    def timeseries(self) -> pd.DataFrame:
        """The time series as a DataFrame (built on first use: pandas is slow to import, and
        ``panto-doe simulate`` needs none)."""
        # deferred: pandas is slow to import, not needed to write or evaluate a run
        import pandas as pd

        return pd.DataFrame(self.columns)


def solver_settings(run: RunConditions, end_time_s: float, model: BuiltModel | None = None) -> Any:
    """Exudyn SimulationSettings for ``run`` (project settings unless ``run`` says otherwise).

    A model with a sparse catenary (``model.drawing["line"]["sparse"]``) or at least
    :data:`SPARSE_FROM_COORDINATES` system coordinates gets Exudyn's sparse linear solver;
    smaller systems keep the dense default.
    """
    exu = load_exudyn()
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = end_time_s
    ti.numberOfSteps = round(end_time_s / run.time_step_s)
    ti.newton.relativeTolerance = run.newton_relative_tolerance
    ti.generalizedAlpha.spectralRadius = run.spectral_radius
    ti.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = run.output_period_s or run.time_step_s
    s.show.statistics = False
    s.show.computationTime = False
    if model is not None and (
        model.drawing.get("line", {}).get("sparse")
        or _coordinates(model) >= SPARSE_FROM_COORDINATES
    ):
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s


def _coordinates(model: BuiltModel) -> int:
    """Coordinates the solver iterates on: ODE2 and algebraic (an assembled system)."""
    data = model.mbs.systemData
    return len(data.GetODE2Coordinates()) + len(data.GetAECoordinates())


def end_time_s(model: BuiltModel) -> float:
    """Simulated time [s]: the head centre travels ``model.travel_m`` (the window and its
    tail, or the line), rounded up to a whole number of steps of ``run.time_step_s``."""
    run = model.run
    steps = math.ceil(model.travel_m / run.speed_m_per_s / run.time_step_s - 1e-9)
    return steps * run.time_step_s


def _timeseries(model: BuiltModel) -> dict[str, np.ndarray]:
    """Tidy time series: time, head-centre position, contact forces and total, the rest."""
    columns = model.columns()
    time_s = columns.pop("time_s")
    forces = {c.name: columns.pop(f"contact_force_{c.name}_N") for c in model.contacts}
    out: dict[str, np.ndarray] = {
        "time_s": time_s,
        "position_m": model.start_position_m + model.run.speed_m_per_s * time_s,
        **{f"contact_force_{name}_N": f for name, f in forces.items()},
        "contact_force_total_N": np.sum(list(forces.values()), axis=0),
        **columns,
    }
    return out


def contact_statistics(force_N: np.ndarray) -> dict[str, float]:
    """Seed statistics of one contact-force series (mean, σ, extremes, F_m ± 3σ, loss share)."""
    mean = float(np.mean(force_N))
    std = float(np.std(force_N))
    return {
        "mean_N": mean,
        "std_N": std,
        "max_N": float(np.max(force_N)),
        "min_N": float(np.min(force_N)),
        "stat_max_N": mean + 3.0 * std,
        "stat_min_N": mean - 3.0 * std,
        "loss_share": float(np.mean(force_N <= 0.0)),
    }


def contact_names(timeseries: Columns | pd.DataFrame) -> list[str]:
    """Contact points of a time series (``contact_force_{name}_N`` columns, not the total)."""
    return [
        c[len("contact_force_") : -len("_N")]
        for c in timeseries
        if c.startswith("contact_force_") and c != "contact_force_total_N"
    ]


def compute_metrics(
    timeseries: Columns | pd.DataFrame,
    span_length_m: float,
    eval_spans: tuple[int, int],
    lowpass_hz: float = 0.0,
    head_offsets_m: dict[str, float] | None = None,
) -> dict[str, Any]:
    """Metrics over the evaluation window ``eval_spans`` (head-centre position, [first, last)).

    A contact point of a trailing pantograph (``head_offsets_m[name]`` < 0, its head centre's
    distance ahead of the leading one) is evaluated while its own head is in the window; the
    total (sum over every contact point) while the leading head is.

    Each contact force (and their total) is low-pass filtered at ``lowpass_hz`` (0: raw)
    over the whole record before the window is cut (no filter start-up in the window).
    ``sum_std_N`` is the sum of σ over the contact points (the paper's Table 3 response);
    ``uplift_at_support_max_mm`` (when the catenary records support uplift) the largest
    uplift of the contact wire at the supports inside the window, whole run long.
    """
    x = np.asarray(timeseries["position_m"])
    time_s = np.asarray(timeseries["time_s"])
    names = contact_names(timeseries)
    offsets = head_offsets_m or {}
    metrics: dict[str, Any] = {}
    for key in ("total", *names):
        head = x + offsets.get(key, 0.0)
        window = (head >= eval_spans[0] * span_length_m) & (head < eval_spans[1] * span_length_m)
        if window.sum() < 2:
            raise SimulationError(f"evaluation window of {key} holds fewer than 2 samples")
        force = np.asarray(timeseries[f"contact_force_{key}_N"])
        if lowpass_hz > 0:
            force = lowpass(time_s, force, lowpass_hz)
        metrics[key] = contact_statistics(force[window])
    metrics[SUM_STD] = float(sum(metrics[n]["std_N"] for n in names))
    uplift = _support_uplift_mm(timeseries, span_length_m, eval_spans)
    if uplift is not None:
        metrics[SUPPORT_UPLIFT] = uplift
    return metrics


def _support_uplift_mm(
    timeseries: Columns | pd.DataFrame, span_length_m: float, eval_spans: tuple[int, int]
) -> float | None:
    """Largest uplift [mm] at the supports ``eval_spans[0] .. eval_spans[1]`` (None: none)."""
    prefix = "uplift_at_support_"
    supports = [c for c in timeseries if c.startswith(prefix)]
    inside = [
        c for c in supports if eval_spans[0] <= int(c[len(prefix) : -len("_m")]) <= eval_spans[1]
    ]
    if not inside:
        return None
    return float(1e3 * max(np.max(timeseries[c]) for c in inside))


def run_model(model: BuiltModel, settings: Any = None) -> dict[str, np.ndarray]:
    """Solve an assembled model and return its time series' columns (SimulationError on
    failure).

    ``settings``: Exudyn SimulationSettings to solve with (None: :func:`solver_settings`;
    benchmarks/bench_model.py passes modified ones to measure solver levers).
    """
    exu = load_exudyn()
    run = model.run
    t_end = end_time_s(model)
    if settings is None:
        settings = solver_settings(run, t_end, model)
    model.deadline_s[0] = time.perf_counter() + run.time_limit_s
    try:
        ok = exu.SolveDynamic(
            model.mbs,
            settings,
            solverType=exu.DynamicSolverType.GeneralizedAlpha,
            showHints=False,
            showCausingItems=False,
        )
    except Exception as exc:  # Exudyn raises RuntimeError/ValueError from C++ on failure
        raise SimulationError(f"solver failed at {run}: {exc}") from exc
    if model.deadline_hit[0]:
        raise SimulationError(f"time limit {run.time_limit_s} s exceeded at {run}")
    if ok is False:
        raise SimulationError(f"solver did not converge at {run}")
    ts = _timeseries(model)
    sample_s = max(run.time_step_s, settings.solution.sensors.writePeriod)
    finite = all(np.isfinite(values).all() for values in ts.values())
    if not finite or ts["time_s"][-1] < t_end - 1.5 * sample_s:
        raise SimulationError(f"incomplete or non-finite solution at {run}")
    return ts


def solve_and_evaluate(model: BuiltModel) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Solve a built model, reset it, and return its time series and window metrics."""
    run, parameters = model.run, model.parameters
    offsets = {c.name: c.head_offset_m for c in model.contacts}
    try:
        ts = run_model(model)
    finally:
        model.reset()
    span = parameters.catenary.span_length_m
    metrics = compute_metrics(ts, span, run.eval_spans, run.lowpass_hz, offsets)
    return ts, metrics


def simulate(parameters: Parameters, run: RunConditions) -> SimulationResult:
    """Build, solve and evaluate one run; the Exudyn system is reset afterwards.

    Raises
    ------
    SimulationError
        When the solver fails, the time limit is hit or the solution is not finite.
    """
    start = time.perf_counter()
    model = build_model(parameters, run)
    ts, metrics = solve_and_evaluate(model)
    return SimulationResult(ts, metrics, time.perf_counter() - start, model.run)
