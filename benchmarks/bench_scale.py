"""How the cost of one run grows with the spans and with the number of pantographs.

Every run with the default :class:`~panto_doe.model.RunConditions` except the varied one:

- spans: WBL88 on the lumped line, Table 1, 220 km/h, 1 (refused by the run rule), 3, 12
  and 48 spans;
- pantographs: 1, 2 and 3 WBL88 pantographs ``TRAILING_SPACING_M`` apart, 12 spans, on the
  lumped line (``larsson_drugge_table1``, 220 km/h) and on the FE line
  (``larsson_drugge_table1_fe``, 300 km/h).

``--dense`` solves the lumped-line runs with Exudyn's dense linear solver (the default picks
the sparse one from ``simulate.SPARSE_FROM_COORDINATES`` coordinates; the FE line is always
sparse): run both to compare.

Prints per run the CPU time (``time.process_time``, median of ``--repeats``), the wall
time, the simulated time, CPU time per simulated second and its ratio to the first row of
its group.

Usage: ``python benchmarks/bench_scale.py [--repeats 1] [--dense]``
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from panto_doe.errors import InputError
from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.exudyn_loader import load_exudyn
from panto_doe.model.simulate import end_time_s, run_model, solver_settings

#: Distance between successive pantographs [m]: the third head's evaluation window (spans
#: 5-7 of 12) is passed before the leading head reaches the line's end.
TRAILING_SPACING_M = 100.0
SPANS = (3, 12, 48)


def _cases() -> dict[str, list[tuple[str, str, dict[str, Any]]]]:
    """Groups of (label, parameter set, run conditions)."""

    def trains(set_name: str, speed: float) -> list[tuple[str, str, dict[str, Any]]]:
        return [
            (
                f"{n} pantograph(s)",
                set_name,
                {
                    "speed_kmh": speed,
                    "trailing_pantographs_m": [TRAILING_SPACING_M * i for i in range(1, n)],
                },
            )
            for n in (1, 2, 3)
        ]

    return {
        "spans, lumped line, 220 km/h": [
            (f"{n} spans", "larsson_drugge_table1", {"speed_kmh": 220.0, "n_spans": n})
            for n in SPANS
        ],
        "pantographs, lumped line, 220 km/h": trains("larsson_drugge_table1", 220.0),
        "pantographs, FE line, 300 km/h": trains("larsson_drugge_table1_fe", 300.0),
    }


def _measure(
    set_name: str, run: dict[str, Any], repeats: int, dense: bool
) -> tuple[float, float, float]:
    """Median CPU time, median wall time and simulated time [s] of build + solve."""
    params = load_parameter_set(set_name)
    cpu, wall = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        model = build_model(params, RunConditions(**run))
        settings = solver_settings(model.run, end_time_s(model), model)
        if dense and not model.drawing.get("line", {}).get("sparse"):
            settings.linearSolver.solverType = load_exudyn().LinearSolverType.EXUdense
        try:
            ts = run_model(model, settings)
        finally:
            model.reset()
        cpu.append(time.process_time() - start_cpu)
        wall.append(time.perf_counter() - start)
    return statistics.median(cpu), statistics.median(wall), float(ts["time_s"][-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1, help="runs per case (median)")
    parser.add_argument("--dense", action="store_true", help="the dense linear solver always")
    args = parser.parse_args()
    try:
        RunConditions(speed_kmh=220.0, n_spans=1)
    except InputError as exc:
        print(f"1 span: refused by the run rule: {exc}")
    solver = "dense" if args.dense else "default (sparse from SPARSE_FROM_COORDINATES)"
    step = RunConditions(speed_kmh=220.0).resolved("lumped").time_step_s
    print(f"default step {step:g} s; {solver} solver")
    print(f"{'case':<18} {'CPU s':>7} {'wall s':>7} {'sim s':>6} {'CPU/sim s':>9} {'vs first':>8}")
    for group, cases in _cases().items():
        print(group)
        first = None
        for label, set_name, run in cases:
            cpu, wall, simulated = _measure(set_name, run, args.repeats, args.dense)
            per_sim = cpu / simulated
            first = first or per_sim
            print(
                f"  {label:<16} {cpu:7.2f} {wall:7.2f} {simulated:6.2f} {per_sim:9.3f} "
                f"{per_sim / first:8.2f}"
            )


if __name__ == "__main__":
    main()
