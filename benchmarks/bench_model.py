"""Benchmark of the WBL88 model's solver levers, side by side in one process.

One reference run (Table 1, 12 spans, 220 km/h) per variant. Every lever is measured alone,
applied to ``step``: today's settings except for the converged default step. The deviations
are of F_m and σ per strip against ``reference`` (h = 1e-4 s, Exudyn's default nodes and
Newton tolerance); the ratio is today's CPU time per simulated second over the variant's.

Variants
--------
today        h = 1e-3 s, Newton relative tolerance 1e-5, sensors every step, dense linear
             solver (the former default)
step         today at the default step of :class:`~panto_doe.model.RunConditions`
reference    h = 1e-4 s, Euler-parameter nodes, Newton relative tolerance 1e-8 (Exudyn defaults),
             sensors every step
tolerance    ``step`` with the default Newton relative tolerance
output       ``step`` with sensors sampled at the default output period, not every step
sparse       ``step`` with Exudyn's sparse linear solver (EigenSparse) instead of the dense one
             (the default from ``simulate.SPARSE_FROM_COORDINATES`` coordinates)
jac_step     ``step`` with a Jacobian update every step (modifiedNewtonJacUpdatePerStep)
full_newton  ``step`` with full Newton (useModifiedNewton = False)
residual     ``step`` with Newton's error measured on the solution increment
             (newton.residualMode = 1) instead of the residual
index2       ``step`` with Newmark and index-2 (velocity-level) constraints
abs_tol      ``step`` with a Newton absolute tolerance of 1e-6 instead of 1e-10
euler        ``step`` with Euler-parameter rotation nodes instead of Rxyz
python       ``step`` with Python user functions instead of symbolic ones
floor        ``step`` with built-in linear connectors (changes the physics: the floor only)
default      every default of RunConditions (the kept levers together)
default_5e-4 ``default`` at h = 5e-4 s, the default before the contact-mode analysis
             (benchmarks/contact_loss_probe.py): the CPU cost of the 2.5e-4 s default

Prints the median CPU time (``time.process_time``) of ``--repeats`` interleaved runs: the
machine is shared (2 cores), so wall time also counts the wait for a core.

Usage: ``python benchmarks/bench_model.py [--repeats 3]``
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.simulate import compute_metrics, end_time_s, run_model, solver_settings

SPEED_KMH = 220.0
STRIPS = ("front", "rear")
TODAY = {"time_step_s": 1e-3, "newton_relative_tolerance": 1e-5, "output_period_s": 0.0}
DEFAULT = RunConditions(speed_kmh=SPEED_KMH).resolved("lumped")
STEP = {**TODAY, "time_step_s": DEFAULT.time_step_s}


def _dense(s: Any) -> None:
    s.linearSolver.solverType = load_exudyn().LinearSolverType.EXUdense


def _sparse(s: Any) -> None:
    s.linearSolver.solverType = load_exudyn().LinearSolverType.EigenSparse


def _jacobian_every_step(s: Any) -> None:
    _dense(s)
    s.timeIntegration.newton.modifiedNewtonJacUpdatePerStep = True


def _full_newton(s: Any) -> None:
    _dense(s)
    s.timeIntegration.newton.useModifiedNewton = False


def _increment_residual(s: Any) -> None:
    _dense(s)
    s.timeIntegration.newton.residualMode = 1


def _index2(s: Any) -> None:
    _dense(s)
    s.timeIntegration.generalizedAlpha.useNewmark = True
    s.timeIntegration.generalizedAlpha.useIndex2Constraints = True


def _absolute_tolerance(s: Any) -> None:
    _dense(s)
    s.timeIntegration.newton.absoluteTolerance = 1e-6


Tweak = Callable[[Any], None] | None
VARIANTS: dict[str, tuple[dict[str, Any], Tweak]] = {
    "today": (TODAY, _dense),
    "step": (STEP, _dense),
    "reference": (
        {
            "time_step_s": 1e-4,
            "rotation_node": "RotationEulerParameters",
            "newton_relative_tolerance": 1e-8,
            "output_period_s": 0.0,
        },
        None,
    ),
    "tolerance": ({**STEP, "newton_relative_tolerance": DEFAULT.newton_relative_tolerance}, _dense),
    "output": ({**STEP, "output_period_s": DEFAULT.output_period_s}, _dense),
    "sparse": (STEP, _sparse),
    "jac_step": (STEP, _jacobian_every_step),
    "full_newton": (STEP, _full_newton),
    "residual": (STEP, _increment_residual),
    "index2": (STEP, _index2),
    "abs_tol": (STEP, _absolute_tolerance),
    "euler": ({**STEP, "rotation_node": "RotationEulerParameters"}, _dense),
    "python": ({**STEP, "force_backend": "python"}, _dense),
    "floor": ({**STEP, "force_backend": "linear"}, _dense),
    "default": ({}, None),
    "default_5e-4": ({"time_step_s": 5e-4}, None),
}


def _run(params: Any, settings: dict[str, Any], tweak: Tweak) -> tuple[float, float, dict]:
    """CPU time [s], simulated time [s] and metrics of one build + solve + statistics."""
    start = time.process_time()
    run = RunConditions(speed_kmh=SPEED_KMH, **settings)
    model = build_model(params, run)
    solver = solver_settings(run, end_time_s(model), model)
    if tweak is not None:
        tweak(solver)
    try:
        ts = run_model(model, solver)
    finally:
        model.reset()
    metrics = compute_metrics(ts, params.catenary.span_length_m, run.eval_spans)
    return time.process_time() - start, float(ts["time_s"][-1]), metrics


def _deviation(m: dict, ref: dict, statistic: str) -> float:
    """Largest |relative deviation| [%] of ``statistic`` over the strips."""
    return max(abs(100 * (m[s][statistic] / ref[s][statistic] - 1)) for s in STRIPS)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs per variant (median)")
    args = parser.parse_args()
    params = load_parameter_set("larsson_drugge_table1")
    cpu: dict[str, list[float]] = {name: [] for name in VARIANTS}
    simulated: dict[str, float] = {}
    metrics: dict[str, dict] = {}
    for _ in range(args.repeats):  # interleaved, so a load change hits every variant alike
        for name, (settings, tweak) in VARIANTS.items():
            seconds, simulated[name], metrics[name] = _run(params, settings, tweak)
            cpu[name].append(seconds)
    per_sim = {n: statistics.median(t) / simulated[n] for n, t in cpu.items()}
    ref = metrics["reference"]
    print(
        f"Table 1, 12 spans, {SPEED_KMH:g} km/h; default step {DEFAULT.time_step_s:g} s; "
        f"medians of {args.repeats} runs; deviations against 'reference'"
    )
    print(
        f"{'variant':<12} {'CPU ms/sim s':>12} {'today/variant':>13} "
        f"{'max|dF_m| %':>11} {'max|dsig| %':>11}  CPU s of the runs"
    )
    for name in VARIANTS:
        runs = ", ".join(f"{t:.2f}" for t in cpu[name])
        print(
            f"{name:<12} {1e3 * per_sim[name]:12.1f} {per_sim['today'] / per_sim[name]:13.2f} "
            f"{_deviation(metrics[name], ref, 'mean_N'):11.3f} "
            f"{_deviation(metrics[name], ref, 'std_N'):11.3f}  {runs}"
        )
    ratio = per_sim["today"] / per_sim["default"]
    verdict = "met" if ratio >= 3.0 else f"MISSED by {3.0 / ratio:.2f}x"
    print(f"default vs today per simulated second (CPU): {ratio:.2f}x (goal >= 3x: {verdict})")


if __name__ == "__main__":
    main()
