"""Coverage of the 95 % parameter intervals on records with known hidden values.

Records of the independent driven generator (:mod:`generators.driven_generator`,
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
import dataclasses
import resource
import signal
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
import yaml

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
from generators.driven_generator import TrueSystem, generate, multisine


def ar1(rng: np.random.Generator, n: int, rho: float, rms: float) -> np.ndarray:
    """A stationary AR(1) sequence of RMS ``rms``: e_i = ρ e_{i−1} + w_i."""
    w = rng.normal(0.0, rms * np.sqrt(1 - rho**2), n)
    e = np.empty(n)
    e[0] = rng.normal(0.0, rms)
    for i in range(1, n):
        e[i] = rho * e[i - 1] + w[i]
    return e


class Case(NamedTuple):
    """One record of the coverage table and how it is analysed."""

    kind: str
    effect: str
    seed: int
    method: str = "output_error"
    fs_hz: float = 50.0
    rho: float = 0.8
    #: driven records: the experiment file's ``substeps`` (0: the workflow's default)
    substeps: int = 0
    #: CPU bound of the record's process (0: none)
    cpu_s: float = 0.0
    #: driven records: white force noise as a share of the force's range (the score
    #: table's; 0: the force recorded exactly, no error in the input variable)
    force_noise: float = FORCE_NOISE


class CpuLimit(Exception):
    """A record's process reached its CPU bound (``--cpu-seconds``)."""


def _raise_cpu_limit(signum, frame) -> None:
    raise CpuLimit


def run_bounded(case: Case) -> list[dict]:
    """:func:`run_case` in a process of its own (the pool starts one per record) bounded to
    ``case.cpu_s`` CPU seconds (RLIMIT_CPU: SIGXCPU at the bound, a kill a minute later);
    one row ``named: cpu_limit`` when the bound is reached. Every row has the record's CPU
    time."""
    if case.cpu_s > 0:
        signal.signal(signal.SIGXCPU, _raise_cpu_limit)
        used = int(time.process_time()) + 1
        bound = used + int(case.cpu_s)
        resource.setrlimit(resource.RLIMIT_CPU, (bound, bound + 60))
    start = time.process_time()
    try:
        rows = run_case(case)
    except CpuLimit:
        rows = [
            {
                "kind": case.kind,
                "hidden": case.effect,
                "seed": case.seed,
                "named": "cpu_limit",
            }
        ]
    cpu = round(time.process_time() - start, 1)
    return [{**row, "cpu_s": cpu} for row in rows]


#: Free-decay cells: the driven cells whose effect the rig generator's law has
#: (:class:`generators.rig_generator.TrueRig` has no quadratic damping).
FREE_DECAY_EFFECTS = tuple(e for e in EFFECTS if e != "quadratic_damping")
#: The rig generator's name of each of their parameters.
RIG_NAMES = {
    "friction_N": "coulomb_N",
    "viscous_damping_Ns_per_m": "damping_Ns_per_m",
    "stiffness_N_per_m": "stiffness_N_per_m",
    "preload_N": "preload_N",
    "progressive_stiffness_N_per_m3": "cubic_N_per_m3",
    "end_stop_distance_m": "stop_at_m",
    "end_stop_stiffness_N_per_m": "stop_stiffness_N_per_m",
}
#: The cells and the first seed of each kind (a cell's seeds: first + 100 × its place + s).
KINDS = {"driven": (EFFECTS, 7000), "free_decay": (FREE_DECAY_EFFECTS, 8000)}


def driven_record(folder: Path, case: Case, rng: np.random.Generator) -> tuple[Path, dict]:
    """A driven record of the independent generator and its experiment file in ``folder``;
    the true values by the workflow's names (the hidden change and the mass)."""
    change = hidden(case.effect, rng)
    sys_ = TrueSystem(**{**BASE, **change})
    truth = {**change, "mass_kg": BASE["mass_kg"]}
    if "end_stop_stiffness_N_per_m" in change:  # the generator's K_B adds to K beyond S; the
        # workflow's law (driven/law.py, f = … + (K_B − K) ramp(x − S)) names the total K_B
        truth["end_stop_stiffness_N_per_m"] += BASE["stiffness_N_per_m"]
    u = multisine(rng, 0.5, 15.0, FORCE_RMS_N)
    rec = generate(sys_, u, DURATION_S, case.fs_hz, rng, case.force_noise, 0.0, BIAS, DRIFT)
    x = rec.x + ar1(rng, rec.x.size, case.rho, POSITION_NOISE * np.ptp(rec.x_true))
    more = {
        "candidates": [case.effect],
        **({"substeps": case.substeps} if case.substeps else {}),
    }
    return write_experiment(folder, rec.t, rec.u, x, case.method, **more), truth


def free_decay_record(folder: Path, case: Case, rng: np.random.Generator) -> tuple[Path, dict]:
    """A free decay of the independent rig generator with AR(1) noise at the generator's
    white level, and its experiment file.

    The rig conditions and the hidden value are the rig score table's
    (:data:`generators.synthetic.RIG`, :func:`~generators.synthetic.
    draw_truth`): the motion crosses the end stop for every stop distance of its range and
    stays clear of the top stop for every effect — a bounce on the top stop depends on how
    a tool models it (the generator's sharp onset against the law's smoothed one), and a
    preload above 12 N bounces on it in the generator's own default rig (load 25 N,
    release 25 mm).
    """
    from generators.rig_generator import (
        Sensor,
        TrueRig,
        experiment_blocks,
        record,
    )
    from generators.synthetic import RIG, Scenario, draw_truth

    base, truth = draw_truth(Scenario("free_decay", (case.effect,)), rng)
    given = TrueRig(  # the base model given (no end stop when the end stop is hidden)
        mass_kg=RIG.mass_kg,
        load_N=RIG.static_load_N,
        release_m=RIG.initial_compression_m,
        stop_stiffness_N_per_m=base.end_stop_stiffness_N_per_m,
    )
    rig = dataclasses.replace(given, **{RIG_NAMES[name]: value for name, value in truth.items()})
    sensor = Sensor()
    t, y = record(rig, dataclasses.replace(sensor, noise_fraction=0.0), rng)
    y = y + ar1(rng, y.size, case.rho, sensor.noise_fraction * np.ptp(y))
    pd.DataFrame({"time_s": t, "displacement_m": y}).to_csv(folder / "decay.csv", index=False)
    doc = {
        "kind": "free_decay",
        "data": "decay.csv",
        **experiment_blocks(given),
        "sensor": {"bias_fraction": 0.005, "drift_fraction": 0.005},
        "candidates": [case.effect],
    }
    path = folder / "decay.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path, truth


#: A fit started at the true values that ends better than the search's by more than this
#: many effective χ² units (Δrss / σ̂² over τ_int) marks the search's optimum as a local
#: one: strong evidence on the BIC scale (Kass & Raftery 1995: ΔBIC > 10).
LOCAL_OPTIMUM_CHI2 = 10.0


def local_optimum(problem, specs, result, truth: dict[str, float]) -> bool:
    """True when a descent from the true values (the other parameters as fitted) ends
    better than ``result`` by more than :data:`LOCAL_OPTIMUM_CHI2`: the search stopped in a
    local minimum, and an interval about it (local by construction) cannot hold the truth."""
    from panto_doe.discrepancy.fitting import fit

    start = {**result.values, **{k: v for k, v in truth.items() if k in result.values}}
    better = fit(problem, specs, [start])
    chi2 = (result.rss - better.rss) / max(better.rss / better.n, 1e-300)
    return bool(chi2 * better.n_eff / better.n > LOCAL_OPTIMUM_CHI2)


def run_case(case: Case) -> list[dict]:
    """One record: generate, diagnose, and one row per checked parameter (none when the
    hidden effect is not named); ``local_optimum`` of the record (:func:`local_optimum`)."""
    from panto_doe.discrepancy import load_experiment
    from panto_doe.discrepancy.intervals import summary_entries
    from panto_doe.discrepancy.workflow import diagnose

    rng = np.random.default_rng(case.seed)
    with tempfile.TemporaryDirectory() as tmp:
        if case.kind == "driven":
            path, truth = driven_record(Path(tmp), case, rng)
        else:
            path, truth = free_decay_record(Path(tmp), case, rng)
        exp = load_experiment(path)
        diagnosed, outcome = diagnose(exp)
    named = outcome.chosen.name if outcome.verdict == "explained" else ""
    row = {"kind": case.kind, "hidden": case.effect, "seed": case.seed}
    if named != case.effect:
        return [{**row, "named": named or outcome.verdict}]
    chosen = outcome.chosen
    entries = summary_entries(
        diagnosed.problem, chosen.effects, diagnosed.refit, chosen.result, exp.refit, {}
    )["parameters"]
    own = [p for e in chosen.effects for p in e.params]
    specs = [*own, *(s for s in diagnosed.refit if s.name not in {p.name for p in own})]
    local = local_optimum(diagnosed.problem, specs, chosen.result, truth)
    return [
        {
            **row,
            "named": named,
            "parameter": e["name"],
            "true": truth[e["name"]],
            "value": e["value"],
            "lo": e["ci95"][0],
            "hi": e["ci95"][1],
            "covered": int(e["ci95"][0] <= truth[e["name"]] <= e["ci95"][1]),
            "relative_width": (e["ci95"][1] - e["ci95"][0]) / abs(truth[e["name"]]),
            "identifiable": int(e["identifiable"]),
            "local_optimum": int(local),
        }
        for e in entries
        if e["name"] in truth
    ]


#: The refitted base values the driven records check beside the effect's parameters.
REFITTED = ("mass_kg",)


def table(rows: list[dict]) -> str:
    """Coverage and median relative width per kind, hidden effect and parameter (rows
    without a kind are driven records), and beside them the coverage where the search
    reached its optimum (not a :func:`local_optimum`; "–" for a table without the check)."""
    df = pd.DataFrame(rows).replace("", np.nan)  # a CSV's empty cells: no value
    df["kind"] = df["kind"].fillna("driven") if "kind" in df else "driven"
    lines = [
        "| kind | hidden | named right | parameter | covered | median width / value "
        "| covered, search at its optimum |",
        "|---|---|---|---|---|---|---|",
    ]
    checked = df.dropna(subset=["parameter"]) if "parameter" in df else df.iloc[:0]
    for (kind, effect), g in df.groupby(["kind", "hidden"], sort=False):
        records = g.drop_duplicates("seed")
        right = f"{int((records['named'] == effect).sum())}/{len(records)}"
        mine = checked[(checked["kind"] == kind) & (checked["hidden"] == effect)]
        for name, p in mine.groupby("parameter", sort=False):
            width = float(pd.to_numeric(p["relative_width"]).median())
            lines.append(
                f"| {kind} | {effect} | {right} | {name} | {_share(p)} | {width:.1%} "
                f"| {_share(p, at_optimum=True)} |"
            )
    lines.append(f"\nall intervals: {_share(checked)} contain the true value")
    refits = checked["parameter"].isin(REFITTED)
    if refits.any():
        lines.append(
            f"effects' parameters: {_share(checked[~refits])}; "
            f"refitted ({', '.join(REFITTED)}): {_share(checked[refits])}"
        )
    if "local_optimum" in checked:
        lines.append(f"where the search reached its optimum: {_share(checked, True)}")
    return "\n".join(lines)


def _share(rows: pd.DataFrame, at_optimum: bool = False) -> str:
    """'covered/checked' of ``rows`` (those at the search's optimum only, "–" without the
    check on any of them)."""
    if at_optimum:
        if "local_optimum" not in rows or rows["local_optimum"].isna().any():
            return "–"
        rows = rows[pd.to_numeric(rows["local_optimum"]) == 0]
    return f"{int(pd.to_numeric(rows['covered']).sum())}/{len(rows)}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=0, help="a cell's seeds from this one")
    ap.add_argument("--kind", choices=tuple(KINDS), default="driven")
    ap.add_argument("--method", default="output_error", help="driven records' method")
    ap.add_argument("--fs", type=float, default=50.0, help="sampling rate [Hz]")
    ap.add_argument("--rho", type=float, default=0.8, help="AR(1) coefficient of the noise")
    ap.add_argument("--effects", default=None, help="cells (default: every cell of the kind)")
    ap.add_argument(
        "--substeps",
        type=int,
        default=0,
        help="driven: integration steps per sample (0: default)",
    )
    ap.add_argument(
        "--force-noise",
        type=float,
        default=FORCE_NOISE,
        help="driven: white force noise, share of the force's range",
    )
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument(
        "--cpu-seconds",
        type=float,
        default=360.0,
        help="CPU bound of a record (0: none)",
    )
    ap.add_argument("--csv", type=Path, default=None)
    ap.add_argument("--merge", nargs="*", type=Path, default=None, help="print the table of CSVs")
    args = ap.parse_args(argv)
    if args.merge:
        print(table([r for f in args.merge for r in csv.DictReader(f.open())]))
        return 0
    cells, first = KINDS[args.kind]
    effects = [e for e in (args.effects or ",".join(cells)).split(",") if e]
    cases = [
        Case(
            args.kind,
            e,
            first + 100 * cells.index(e) + s,
            args.method,
            args.fs,
            args.rho,
            args.substeps,
            args.cpu_seconds,
            args.force_noise,
        )
        for s in range(args.first_seed, args.first_seed + args.seeds)
        for e in effects
    ]
    rows: list[dict] = []
    with ProcessPoolExecutor(args.workers, max_tasks_per_child=1) as pool:
        # as each record ends (a slow one holds up no other), the CSV in the cases' order
        futures = {pool.submit(run_bounded, case): i for i, case in enumerate(cases)}
        for done in as_completed(futures):
            rows += [{**row, "order": futures[done]} for row in done.result()]
            print(rows[-1], flush=True)
            if args.csv:  # after every record: a run stopped early keeps what it has
                ordered = pd.DataFrame(rows).sort_values("order", kind="stable")
                ordered.drop(columns="order").to_csv(args.csv, index=False)
    rows = sorted(rows, key=lambda row: row.pop("order"))
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
