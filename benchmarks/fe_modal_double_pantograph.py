"""The double pantograph on the reduced FE line against the full line: cut-off and step.

The EN 50318 reference at 300 km/h with a second pantograph 200 m behind (10 spans, 0–20 Hz,
the two middle spans evaluated under each head). The full line at its verified step is the
reference; beside it the full line at half its step and at half its element length (its own
convergence), and the reduced line at each cut-off of ``--cutoffs`` (Hz; ``inf``: every mode)
and each step of ``--steps``. Prints, per run and contact point, the deviation of σ, the
actual maximum and the actual minimum from the reference (% of the value), and the CPU
seconds of the run (``SimulationResult.cpu_time_s``: its modes' set-up included).

Usage: ``python benchmarks/fe_modal_double_pantograph.py [--cutoffs 109.1 158.6 inf]
[--steps 1e-3 5e-4 2.5e-4] [--no-full-variants]``
"""

from __future__ import annotations

import argparse
import math

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.catenary import fe_modal
from panto_doe.model.time_steps import verified_step_s

FE_SET = "en50318_2002_reference"
BAND_HZ, SPEED_KMH, BEHIND_M = 20.0, 300.0, 200.0
HEADS = ("p1_head", "p2_head")
KEYS = ("std_N", "max_N", "min_N")


def conditions(step_s: float) -> RunConditions:
    # the wall-time guard far off: a loaded machine may run these at a fraction of a core
    return RunConditions.from_dict(
        {"speed_kmh": SPEED_KMH, "n_spans": 10, "time_step_s": step_s, "lowpass_hz": BAND_HZ,
         "trailing_pantographs_m": [BEHIND_M], "time_limit_s": 7200.0}
    )  # fmt: skip


def report(label: str, result, reference: dict) -> None:
    """One line per contact point: the deviations from the reference and the run's cost."""
    for head in HEADS:
        words = ", ".join(
            f"{k} {100 * (result.metrics[head][k] / reference[head][k] - 1):+.2f} %" for k in KEYS
        )
        print(f"{label:32s} {head}: {words} ({result.cpu_time_s:.1f} CPU s)", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cutoffs", type=float, nargs="+", default=[109.1, 158.6, math.inf])
    parser.add_argument("--steps", type=float, nargs="+", default=[1e-3, 5e-4, 2.5e-4])
    parser.add_argument("--no-full-variants", action="store_true", help="reference only")
    args = parser.parse_args()
    full = load_parameter_set(FE_SET)
    h = verified_step_s("fe", BAND_HZ)
    reference = simulate(full, conditions(h))
    print(f"full line, step {h:g} s: reference ({reference.cpu_time_s:.1f} CPU s)")
    if not args.no_full_variants:
        report(f"full line, step {h / 2:g} s", simulate(full, conditions(h / 2)),
               reference.metrics)  # fmt: skip
        le = full.catenary.element_length_m
        fine = full.with_overrides({"catenary.element_length_m": le / 2})
        report(f"full line, element {le / 2:g} m", simulate(fine, conditions(h)),
               reference.metrics)  # fmt: skip
    reduced = full.with_catenary_kind("fe_modal")
    cp = reduced.catenary
    rule = fe_modal.DOPPLER_MARGIN
    wake_at_rule = fe_modal.wake_cutoff_hz(cp, SPEED_KMH / 3.6, BAND_HZ)
    print(f"reduced line: the rule's cut-off with a trailing pantograph {wake_at_rule:.1f} Hz")
    for cutoff in args.cutoffs:
        # the kind reads its margin when it builds the line: scaled to give this cut-off
        fe_modal.DOPPLER_MARGIN = rule * cutoff / wake_at_rule
        for step in args.steps:
            result = simulate(reduced, conditions(step))
            report(f"reduced, {cutoff:g} Hz, step {step:g} s", result, reference.metrics)
    fe_modal.DOPPLER_MARGIN = rule


if __name__ == "__main__":
    main()
