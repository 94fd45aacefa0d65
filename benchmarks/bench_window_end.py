"""The run ends after the evaluation window, measured side by side.

Every case is run twice in one process, interleaved: ``line`` — the head runs to the end of
the line, as before (the built model's ``travel_m`` set to its ``line_travel_m``) — and
``window`` — the default, the run ends once the statistics have what they read
(:func:`panto_doe.model.assembly.window_travel_m`). Printed per case: simulated time and CPU
time (median of ``--repeats``) of both, the ratio line/window, and the largest relative
deviation of the window's statistics (F_m, σ, max, min per contact point and the total; the
largest support uplift on the FE line) of ``window`` against ``line``. By causality the
window's samples cannot depend on the run after it (both runs take the same steps up to the
window's end); what can differ is what is read after it: the zero-phase filter's tail and
the support uplift's tail.

Cases: WBL88 on the lumped line (Table 1, 220 and 300 km/h; the least-damped Table 2
corner C−K−F−S+ at 220 km/h; two pantographs 20 m apart), and the EN 50318 reference set on
the FE line (10 spans) at its speeds (``--no-fe`` leaves those out: ~20 CPU-s a run).

Usage: ``python benchmarks/bench_window_end.py [--repeats 1] [--no-fe]``
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from convergence_defaults import table2_corners

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.simulate import solve_and_evaluate
from panto_doe.study.en50318 import REFERENCE_SET, REFERENCE_SPANS, load_ranges

STATISTICS = ("mean_N", "std_N", "max_N", "min_N")

#: label → (parameter set, overrides, run conditions)
Case = tuple[str, dict[str, float], dict[str, Any]]


def _cases(with_fe: bool) -> dict[str, Case]:
    corner = dict(table2_corners())["C-K-F-S+"]
    cases: dict[str, Case] = {
        "table1_220": ("larsson_drugge_table1", {}, {"speed_kmh": 220.0}),
        "table1_300": ("larsson_drugge_table1", {}, {"speed_kmh": 300.0}),
        "C-K-F-S+_220": ("larsson_drugge_table1", corner, {"speed_kmh": 220.0}),
        "two_pantographs_220": (
            "larsson_drugge_table1",
            {},
            {"speed_kmh": 220.0, "trailing_pantographs_m": [20.0]},
        ),
    }
    if with_fe:
        for speed in load_ranges()["speeds_kmh"]:
            run = {"speed_kmh": float(speed), "n_spans": REFERENCE_SPANS}
            cases[f"en50318_{int(speed)}"] = (REFERENCE_SET, {}, run)
    return cases


def _run(case: Case, to_line_end: bool) -> tuple[float, float, dict[str, Any]]:
    """CPU time [s], simulated time [s] and metrics of one build + solve + statistics."""
    name, overrides, conditions = case
    params = load_parameter_set(name).with_overrides(overrides)
    run = RunConditions.from_dict(conditions)
    start = time.process_time()
    model = build_model(params, run)
    if to_line_end:
        model.travel_m = model.line_travel_m
    ts, metrics = solve_and_evaluate(model)
    return time.process_time() - start, float(ts["time_s"][-1]), metrics


def _deviation(window: dict[str, Any], line: dict[str, Any]) -> float:
    """Largest |relative deviation| of the window's statistics of ``window`` vs ``line``."""
    pairs = [
        (window[key][s], line[key][s])
        for key, values in line.items()
        if isinstance(values, dict)
        for s in STATISTICS
    ]
    pairs += [(window[k], line[k]) for k, v in line.items() if not isinstance(v, dict)]
    return max(abs(a - b) / max(abs(b), 1e-12) for a, b in pairs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1, help="runs per variant (median)")
    parser.add_argument("--no-fe", action="store_true", help="leave out the FE-line cases")
    args = parser.parse_args()
    print(
        f"{'case':<20} {'sim s line':>10} {'sim s window':>12} {'CPU s line':>10} "
        f"{'CPU s window':>12} {'line/window':>11} {'max |rel dev|':>13}"
    )
    for label, case in _cases(not args.no_fe).items():
        cpu: dict[bool, list[float]] = {True: [], False: []}
        results: dict[bool, tuple[float, dict[str, Any]]] = {}
        for _ in range(args.repeats):  # interleaved: a load change hits both alike
            for to_line_end in (True, False):
                seconds, simulated, metrics = _run(case, to_line_end)
                cpu[to_line_end].append(seconds)
                results[to_line_end] = (simulated, metrics)
        line, window = statistics.median(cpu[True]), statistics.median(cpu[False])
        print(
            f"{label:<20} {results[True][0]:10.2f} {results[False][0]:12.2f} {line:10.2f} "
            f"{window:12.2f} {line / window:11.2f} "
            f"{_deviation(results[False][1], results[True][1]):13.2e}",
            flush=True,
        )


if __name__ == "__main__":
    main()
