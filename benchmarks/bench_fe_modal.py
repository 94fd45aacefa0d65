"""CPU per simulated second of the full and the reduced FE line, side by side in one process.

Variants (each a whole ``simulate`` run: build + solve + statistics)
--------
fe          EN 50318 reference set on the full FE line (``catenary.model: fe``)
fe_modal    the same set on the reduced line (``catenary.model: fe_modal``)

The EN 50318 reference run: 250 and 300 km/h, 10 spans, the two middle spans evaluated,
0–20 Hz, each line at its verified step (``data/verified_time_steps.yaml``) unless
``--time-step`` sets one for both. The reduced line's modes (solved once per line, the dropper
shapes and residual once per cut-off) are computed before the timed runs and reported apart;
the compiled kernel is compiled (or loaded from numba's cache) by a warm-up run.
Prints per variant and speed the median CPU seconds (``time.process_time``: the machine is
shared), the simulated seconds, CPU per simulated second and per step, and the ratio
full / reduced. Runs are interleaved so load changes hit both variants.

Usage: ``python benchmarks/bench_fe_modal.py [--speeds 250 300] [--time-step H] [--repeats 3]``
"""

from __future__ import annotations

import argparse
import statistics
import time

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.catenary import fe_modal
from panto_doe.model.time_steps import verified_step_s

FE_SET = "en50318_2002_reference"
BAND_HZ = 20.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=[250.0, 300.0], help="km/h")
    parser.add_argument("--time-step", type=float, help="one solver step for both lines [s]")
    parser.add_argument("--repeats", type=int, default=3, help="runs per variant (median)")
    args = parser.parse_args()
    full = load_parameter_set(FE_SET)
    variants = {"fe": full, "fe_modal": full.with_catenary_kind("fe_modal")}

    def conditions(name: str, speed: float) -> RunConditions:
        step = args.time_step or verified_step_s(name, BAND_HZ)
        # the wall-time guard far off: a loaded machine may run these at a fraction of a core
        return RunConditions.from_dict(
            {"speed_kmh": speed, "n_spans": 10, "time_step_s": step, "lowpass_hz": BAND_HZ,
             "time_limit_s": 7200.0}
        )  # fmt: skip

    cp = variants["fe_modal"].catenary
    for speed in args.speeds:
        top = fe_modal.cutoff_hz(cp, speed / 3.6, BAND_HZ)
        start = time.process_time()
        line = fe_modal.modal_line(cp, 10, top)
        print(
            f"{speed:g} km/h: {len(line.omega_rad_per_s)} modes up to {top:.1f} Hz "
            f"(modes, dropper shapes, residual: {time.process_time() - start:.1f} CPU s once)"
        )
    simulate(variants["fe_modal"], conditions("fe_modal", args.speeds[0]))  # warm-up
    cpu = {(n, v): [] for n in variants for v in args.speeds}
    simulated: dict[float, float] = {}
    for _ in range(args.repeats):
        for speed in args.speeds:
            for name, params in variants.items():
                start = time.process_time()
                result = simulate(params, conditions(name, speed))
                cpu[name, speed].append(time.process_time() - start)
                simulated[speed] = float(result.columns["time_s"][-1])
    print(f"{'variant':9s} {'km/h':>5s} {'step s':>8s} {'CPU s':>7s} {'sim s':>6s} "
          f"{'CPU/sim s':>9s} {'ms/step':>8s}")  # fmt: skip
    for speed in args.speeds:
        for name in variants:
            h = conditions(name, speed).time_step_s
            median = statistics.median(cpu[name, speed])
            print(
                f"{name:9s} {speed:5g} {h:8.3g} {median:7.2f} {simulated[speed]:6.2f} "
                f"{median / simulated[speed]:9.3f} {1e3 * median * h / simulated[speed]:8.3f}"
            )
        ratio = statistics.median(cpu["fe", speed]) / statistics.median(cpu["fe_modal", speed])
        print(f"{speed:g} km/h: full / reduced CPU {ratio:.1f}")
    total = {n: sum(statistics.median(cpu[n, v]) for v in args.speeds) for n in variants}
    sim = sum(simulated.values())
    print(
        f"EN 50318 reference ({', '.join(f'{v:g}' for v in args.speeds)} km/h): full "
        f"{total['fe'] / sim:.3f}, reduced {total['fe_modal'] / sim:.3f} CPU s per simulated s "
        f"(ratio {total['fe'] / total['fe_modal']:.1f})"
    )


if __name__ == "__main__":
    main()
