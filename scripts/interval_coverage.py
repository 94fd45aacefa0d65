"""Coverage of the 95 % parameter intervals on records with known hidden values.

Records of the independent driven generator (:mod:`panto_doe.discrepancy.driven_generator`,
the cells and magnitudes of ``scripts/driven_scores.py``) with *coloured* position noise:
an AR(1) process of the same RMS as the score table's white noise (ρ = ``--rho``, an
integrated autocorrelation time (1 + ρ)/(1 − ρ) samples — the sensor's anti-alias filter
and a drifting encoder, not white noise). Each record is diagnosed by the workflow with
the hidden effect as its one candidate (``candidates:``; whether the search names the right
effect among all is what the score tables count, at many times the cost); where it is
named, each of its parameters and the refitted mass (true 2 kg) is checked: does its
interval (:mod:`panto_doe.discrepancy.intervals`) contain the true value, and how wide is
it against the value.

    python scripts/interval_coverage.py --seeds 6 --method output_error --fs 50 --csv C
    python scripts/interval_coverage.py --merge C        # the table of a CSV

Pass (the targets): ≥ 90 % of the intervals contain the true value, and the
median width is ≤ 20 % of the value in every cell.
"""

from __future__ import annotations

import argparse
import csv
import resource
import signal
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the score table's cells
from driven_scores import (
    BASE,
    BIAS,
    DRIFT,
    DURATION_S,
    EFFECTS,
    FORCE_NOISE,
    FORCE_RMS_N,
    POSITION_NOISE,
    hidden,
    write_experiment,
)

from panto_doe.discrepancy.driven_generator import TrueSystem, generate, multisine


def ar1(rng: np.random.Generator, n: int, rho: float, rms: float) -> np.ndarray:
    """A stationary AR(1) sequence of RMS ``rms``: e_i = ρ e_{i−1} + w_i."""
    w = rng.normal(0.0, rms * np.sqrt(1 - rho**2), n)
    e = np.empty(n)
    e[0] = rng.normal(0.0, rms)
    for i in range(1, n):
        e[i] = rho * e[i - 1] + w[i]
    return e


class CpuLimit(Exception):
    """A record's process reached its CPU bound (``--cpu-seconds``)."""


def _raise_cpu_limit(signum, frame) -> None:
    raise CpuLimit


def run_bounded(args: tuple[str, int, str, float, float, float]) -> list[dict]:
    """:func:`run_case` in a process of its own (the pool starts one per record) bounded to
    ``cpu_s`` CPU seconds (RLIMIT_CPU: SIGXCPU at the bound, a kill a minute later); one
    row ``named: cpu_limit`` when the bound is reached. Every row has the record's CPU time."""
    *case, cpu_s = args
    if cpu_s > 0:
        signal.signal(signal.SIGXCPU, _raise_cpu_limit)
        used = int(time.process_time()) + 1
        resource.setrlimit(resource.RLIMIT_CPU, (used + int(cpu_s), used + int(cpu_s) + 60))
    start = time.process_time()
    try:
        rows = run_case(tuple(case))
    except CpuLimit:
        rows = [{"hidden": case[0], "seed": case[1], "named": "cpu_limit"}]
    cpu = round(time.process_time() - start, 1)
    return [{**row, "cpu_s": cpu} for row in rows]


def run_case(args: tuple[str, int, str, float, float]) -> list[dict]:
    """One record: generate, diagnose, and one row per checked parameter (none when the
    hidden effect is not named)."""
    effect, seed, method, fs_hz, rho = args
    from panto_doe.discrepancy import load_experiment
    from panto_doe.discrepancy.intervals import summary_entries
    from panto_doe.discrepancy.workflow import diagnose

    rng = np.random.default_rng(seed)
    change = hidden(effect, rng)
    sys_ = TrueSystem(**{**BASE, **change})
    truth = {**change, "mass_kg": BASE["mass_kg"]}
    if "end_stop_stiffness_N_per_m" in change:  # the generator's K_B adds to K beyond S; the
        # workflow's law (driven.py, f = … + (K_B − K) ramp(x − S)) names the total K_B
        truth["end_stop_stiffness_N_per_m"] += BASE["stiffness_N_per_m"]
    u = multisine(rng, 0.5, 15.0, FORCE_RMS_N)
    rec = generate(sys_, u, DURATION_S, fs_hz, rng, FORCE_NOISE, 0.0, BIAS, DRIFT)
    x = rec.x + ar1(rng, rec.x.size, rho, POSITION_NOISE * np.ptp(rec.x_true))
    with tempfile.TemporaryDirectory() as tmp:
        path = write_experiment(Path(tmp), rec.t, rec.u, x, method, candidates=[effect])
        exp = load_experiment(path)
        case, outcome = diagnose(exp)
    named = outcome.chosen.name if outcome.verdict == "explained" else ""
    if named != effect:
        return [{"hidden": effect, "seed": seed, "named": named or outcome.verdict}]
    chosen = outcome.chosen
    entries = summary_entries(
        case.problem, chosen.effects, case.refit, chosen.result, exp.refit, {}
    )["parameters"]
    return [
        {
            "hidden": effect,
            "seed": seed,
            "named": named,
            "parameter": e["name"],
            "true": truth[e["name"]],
            "value": e["value"],
            "lo": e["ci95"][0],
            "hi": e["ci95"][1],
            "covered": int(e["ci95"][0] <= truth[e["name"]] <= e["ci95"][1]),
            "relative_width": (e["ci95"][1] - e["ci95"][0]) / abs(truth[e["name"]]),
            "identifiable": int(e["identifiable"]),
        }
        for e in entries
        if e["name"] in truth
    ]


def table(rows: list[dict]) -> str:
    """Coverage and median relative width per hidden effect and parameter."""
    df = pd.DataFrame(rows)
    lines = [
        "| hidden | named right | parameter | covered | median width / value |",
        "|---|---|---|---|---|",
    ]
    checked = df.dropna(subset=["parameter"]) if "parameter" in df else df.iloc[:0]
    for effect, g in df.groupby("hidden", sort=False):
        records = g.drop_duplicates("seed")
        right = int((records["named"] == effect).sum())
        for name, p in checked[checked["hidden"] == effect].groupby("parameter", sort=False):
            covered = int(pd.to_numeric(p["covered"]).sum())
            width = float(pd.to_numeric(p["relative_width"]).median())
            lines.append(
                f"| {effect} | {right}/{len(records)} | {name} | {covered}/{len(p)} | {width:.1%} |"
            )
    covered = pd.to_numeric(checked["covered"])
    lines.append(f"\nall intervals: {int(covered.sum())}/{len(covered)} contain the true value")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=0, help="a cell's seeds from this one")
    ap.add_argument("--method", default="output_error")
    ap.add_argument("--fs", type=float, default=50.0, help="sampling rate [Hz]")
    ap.add_argument("--rho", type=float, default=0.8, help="AR(1) coefficient of the noise")
    ap.add_argument("--effects", default=",".join(EFFECTS))
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument(
        "--cpu-seconds", type=float, default=360.0, help="CPU bound of a record (0: none)"
    )
    ap.add_argument("--csv", type=Path, default=None)
    ap.add_argument("--merge", nargs="*", type=Path, default=None, help="print the table of CSVs")
    args = ap.parse_args(argv)
    if args.merge:
        print(table([r for f in args.merge for r in csv.DictReader(f.open())]))
        return 0
    effects = [e for e in args.effects.split(",") if e]
    cases = [
        (e, 7000 + 100 * EFFECTS.index(e) + s, args.method, args.fs, args.rho, args.cpu_seconds)
        for s in range(args.first_seed, args.first_seed + args.seeds)
        for e in effects
    ]
    rows: list[dict] = []
    with ProcessPoolExecutor(args.workers, max_tasks_per_child=1) as pool:
        for out in pool.map(run_bounded, cases):
            rows += out
            print(out, flush=True)
            if args.csv:  # after every record: a run stopped early keeps what it has
                pd.DataFrame(rows).to_csv(args.csv, index=False)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
