"""CPU per simulated second of a run at the former defaults and at the new ones, side by side.

Former defaults: the unfiltered band on the lumped line at h = 2.5e-4 s (the step its raw σ
needs), the FE line's 0–20 Hz band at 2.5e-4 s. New defaults: the 0–20 Hz band on every line
at the step verified for it (``data/verified_time_steps.yaml``). Cases: the WBL88 at Table 1
on the lumped line at 220 km/h (12 spans, the two middle spans evaluated: what
``panto-doe simulate --speed 220`` runs), and the EN 50318 reference on the FE line at 250 and
300 km/h (10 spans). Each case is built and solved ``--repeats`` times, former and new
interleaved so both see the same load; printed: the medians of CPU time
(``time.process_time``) per simulated second and their ratio, and the statistics of both.

Usage: ``python benchmarks/bench_default_band.py [--repeats 3] [--no-fe]``
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.simulate import end_time_s, solve_and_evaluate

FORMER_STEP_S = 2.5e-4  # the default step before the band decided it


def _cases(with_fe: bool) -> dict[str, tuple[str, dict[str, Any], dict[str, Any]]]:
    """label → (parameter set, former run conditions, new run conditions)."""
    lumped = {"speed_kmh": 220.0}
    cases = {
        "WBL88 lumped 220": (
            "larsson_drugge_table1",
            {**lumped, "lowpass_hz": 0.0, "time_step_s": FORMER_STEP_S},
            lumped,
        )
    }
    if with_fe:
        for v in (250.0, 300.0):
            run = {"speed_kmh": v, "n_spans": 10}
            former = {**run, "time_step_s": FORMER_STEP_S}
            cases[f"EN 50318 FE {v:g}"] = ("en50318_2002_reference", former, run)
    return cases


def _measure(set_name: str, run: dict[str, Any]) -> tuple[float, float, dict[str, Any]]:
    """(CPU s, simulated s, metrics) of one build and solve."""
    start = time.process_time()
    model = build_model(load_parameter_set(set_name), RunConditions(**run))
    simulated = end_time_s(model)
    _, metrics = solve_and_evaluate(model)
    return time.process_time() - start, simulated, metrics


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-fe", action="store_true", help="leave out the FE line")
    args = parser.parse_args()
    print(f"{'case':<20} {'former ms/s':>12} {'new ms/s':>10} {'ratio':>7}  statistics")
    for label, (set_name, former, new) in _cases(not args.no_fe).items():
        cost: dict[str, list[float]] = {"former": [], "new": []}
        stats: dict[str, dict[str, Any]] = {}
        for _ in range(args.repeats):
            for name, run in (("former", former), ("new", new)):
                cpu, simulated, metrics = _measure(set_name, run)
                cost[name].append(1e3 * cpu / simulated)
                stats[name] = metrics["total"]
        a, b = statistics.median(cost["former"]), statistics.median(cost["new"])
        text = "; ".join(
            f"{n}: F_m {s['mean_N']:.2f} σ {s['std_N']:.2f} N" for n, s in stats.items()
        )
        print(f"{label:<20} {a:12.1f} {b:10.1f} {a / b:7.2f}  {text}")


if __name__ == "__main__":
    main()
