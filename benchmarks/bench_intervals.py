"""Cost of the parameter intervals against the analysis they follow, side by side.

For each shipped experiment: the workflow's decision part (``diagnose``: every candidate
fitted, the verdict) and then the intervals of the chosen explanation
(:func:`panto_doe.discrepancy.intervals.summary_entries`), each timed in CPU seconds of this
process (the machine is shared: CPU time is what the work costs) and in wall seconds, and
their ratio. The target: intervals ≤ 20 % of the analysis.

    python benchmarks/bench_intervals.py free_decay_friction silverbox

A copy of an experiment file with fewer ``candidates:`` makes the analysis shorter and the
ratio a harder test.
"""

from __future__ import annotations

import argparse
import sys
import time
from functools import partial

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.driven.schema import parameter_units
from panto_doe.discrepancy.intervals import summary_entries
from panto_doe.discrepancy.outputs import interval_text
from panto_doe.discrepancy.workflow import diagnose
from panto_doe.resources import resolve_experiment


def _timed(fn):
    cpu, wall = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - cpu, time.perf_counter() - wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiments", nargs="+", help="shipped experiment names or files")
    args = ap.parse_args(argv)
    print("| experiment | named | k | analysis CPU s | intervals CPU s | CPU ratio | wall ratio |")
    print("|---|---|---|---|---|---|---|")
    for name in args.experiments:
        exp = load_experiment(resolve_experiment(name))
        (case, outcome), cpu_a, wall_a = _timed(partial(diagnose, exp))
        units = parameter_units(exp) if exp.kind == "driven" else {}
        chosen = outcome.chosen if outcome.verdict == "explained" else None
        if chosen is None:
            print(f"| {name} | {outcome.verdict} | 0 | {cpu_a:.1f} | – | – | – |")
            continue
        entries, cpu_i, wall_i = _timed(
            partial(
                summary_entries,
                case.problem,
                chosen.effects,
                case.refit,
                chosen.result,
                exp.refit,
                units,
            )
        )
        print(
            f"| {name} | {chosen.name} | {len(entries['parameters'])} | {cpu_a:.1f} | "
            f"{cpu_i:.2f} | {cpu_i / cpu_a:.1%} | {wall_i / wall_a:.1%} |",
            flush=True,
        )
        for entry in entries["parameters"]:  # the intervals themselves, as the CLI prints them
            print(f"    {entry['role']}: {interval_text(entry, units)} {entry.get('why', '')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
