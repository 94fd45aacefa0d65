"""Benchmark of the FE catenary beside the lumped one, measured side by side in one process.

Variants (each a whole ``simulate`` run, build + solve + statistics)
--------
fe_reference     EN 50318 reference set (FE line, 2-mass pantograph), 300 km/h, 10 spans
fe_linear        the same with built-in linear dropper springs (the floor: no slack law)
lumped_wbl88     the paper's reference run: WBL88 pantograph on the lumped line, 220 km/h
fe_wbl88         the WBL88 pantograph on the FE line at 300 km/h (any pantograph on any line)

Prints per variant the median CPU time per simulated second (target for fe_reference: ≤ 1,
faster than real time on one core), per time step, per element-step (FE: mesh elements of
both wires × steps) and the ratios to lumped_wbl88. CPU time (``time.process_time``) because
the machine is shared (2 cores); runs are interleaved so load changes hit every variant.

Usage: ``python benchmarks/bench_fe.py [--repeats 3]``
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.catenary import fe

FE_SET = "en50318_2002_reference"


def _variants() -> dict[str, tuple]:
    reference = load_parameter_set(FE_SET)
    wbl88 = load_parameter_set("larsson_drugge_table1")
    line_sources = {k: v for k, v in reference.sources.items() if k.startswith("catenary.")}
    wbl88_on_fe = dataclasses.replace(
        wbl88,
        groups={**wbl88.groups, "catenary": reference.catenary},
        sources={**wbl88.sources, **line_sources},
    )
    return {
        "fe_reference": (reference, RunConditions(speed_kmh=300.0, n_spans=10, eval_spans=(4, 6))),
        "fe_linear": (
            reference,
            RunConditions(speed_kmh=300.0, n_spans=10, eval_spans=(4, 6), force_backend="linear"),
        ),
        "lumped_wbl88": (wbl88, RunConditions(speed_kmh=220.0)),
        "fe_wbl88": (wbl88_on_fe, RunConditions(speed_kmh=300.0, n_spans=10, eval_spans=(4, 6))),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs per variant (median)")
    args = parser.parse_args()
    variants = _variants()
    cpu: dict[str, list[float]] = {name: [] for name in variants}
    simulated: dict[str, float] = {}
    for _ in range(args.repeats):
        for name, (params, run) in variants.items():
            start = time.process_time()
            result = simulate(params, run)
            cpu[name].append(time.process_time() - start)
            simulated[name] = float(result.timeseries["time_s"].iloc[-1])
    base = statistics.median(cpu["lumped_wbl88"]) / simulated["lumped_wbl88"]
    print(
        f"{'variant':14s} {'CPU s':>7s} {'sim s':>6s} {'CPU/sim s':>9s} {'ms/step':>8s} "
        f"{'us/elem-step':>12s} {'vs lumped':>9s}"
    )
    for name, (params, run) in variants.items():
        median = statistics.median(cpu[name])
        steps = simulated[name] / run.resolved(params.catenary_kind).time_step_s
        per_sim = median / simulated[name]
        elements = (
            2 * (len(fe.mesh(params.catenary, run.n_spans).x_m) - 1)
            if (params.catenary_kind == "fe")
            else 0
        )
        per_elem = f"{1e6 * median / (steps * elements):12.3f}" if elements else f"{'-':>12s}"
        print(
            f"{name:14s} {median:7.2f} {simulated[name]:6.2f} {per_sim:9.3f} "
            f"{1e3 * median / steps:8.3f} {per_elem} {per_sim / base:9.2f}"
        )


if __name__ == "__main__":
    main()
