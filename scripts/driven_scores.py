"""Hidden-effect score table of the ``driven`` kind on records of an independent generator.

Records come from :mod:`generators.driven_generator` (scipy DOP853, exact
Coulomb sticking, sharp end-stop kink — no code shared with the workflow's model). Each
case hides one library effect (or none: the controls) in a mass–spring–damper driven by a
random-phase multisine force, writes the record and an experiment file, and runs the
workflow's decision part (``diagnose``).

    python scripts/driven_scores.py --seeds 10 --method inverse_dynamics \
        --out data/experiments/discrepancy_scores/driven_inverse_dynamics.csv
    python scripts/driven_scores.py --seeds 10 --method output_error --fs 50 \
        --out data/experiments/discrepancy_scores/driven_output_error_50Hz.csv

``--fs`` is the sampling rate of the records: the default 500 Hz gives ≈ 62 samples per
period at the motion's 99 % bandwidth (driven.spectra.samples_per_period, measured on seeds 5000
and 6000), 50 Hz ≈ 6, as coarse as the Silverbox record (README). The generator
integrates each record on its own, so only the sampling changes (and with it the number of
samples: 20 s at 50 Hz is 1000).

Cells: the seven library effects (magnitudes drawn per seed, ranges below) and controls.
Pass: a single is the hidden effect named with verdict ``explained``; a control is
``nothing_missing``.
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from generators.driven_generator import TrueSystem, generate, multisine

#: base model declared to the workflow (and the generator's system before the hidden change)
BASE = {
    "mass_kg": 2.0,
    "stiffness_N_per_m": 2000.0,
    "viscous_damping_Ns_per_m": 20.0,
    "friction_N": 0.0,
}
FORCE_RMS_N = 50.0
DURATION_S, FS_HZ = 20.0, 500.0
FORCE_NOISE, POSITION_NOISE = 0.003, 0.0005  # of each channel's range (assumed: load cell, encoder)
BIAS, DRIFT = 0.01, 0.005  # bounds of the generated force bias/drift = the declared accuracy
EFFECTS = (
    "friction",
    "viscous_damping",
    "stiffness",
    "preload",
    "end_stop",
    "progressive_stiffness",
    "quadratic_damping",
)
X_AMP_M = 0.08  # ≈ the base system's largest |x| for this input (measured: ±0.08–0.11 m)
V_AMP = 1.5  # ≈ its largest |ẋ| [m/s]


def hidden(effect: str, rng: np.random.Generator) -> dict[str, float]:
    """The hidden change of one effect (ranges: assumed, a clear but not dominant change)."""
    k, c = BASE["stiffness_N_per_m"], BASE["viscous_damping_Ns_per_m"]
    if effect == "friction":
        return {"friction_N": rng.uniform(0.02, 0.06) * FORCE_RMS_N}
    if effect == "viscous_damping":
        return {"viscous_damping_Ns_per_m": c * rng.uniform(1.5, 2.5)}
    if effect == "stiffness":
        return {"stiffness_N_per_m": k * rng.uniform(1.15, 1.4)}
    if effect == "preload":
        return {"preload_N": rng.choice([-1, 1]) * rng.uniform(0.1, 0.2) * FORCE_RMS_N}
    if effect == "end_stop":
        return {
            "end_stop_distance_m": rng.uniform(0.4, 0.6) * X_AMP_M,
            "end_stop_stiffness_N_per_m": k * rng.uniform(1.0, 3.0),
        }
    if effect == "progressive_stiffness":
        return {"progressive_stiffness_N_per_m3": rng.uniform(0.15, 0.4) * k / X_AMP_M**2}
    if effect == "quadratic_damping":
        return {"quadratic_damping_Ns2_per_m2": rng.uniform(0.3, 0.8) * c / V_AMP}
    if effect == "control":
        return {}
    raise KeyError(effect)


def write_experiment(folder: Path, t, u, x, method: str, **more) -> Path:
    """The record (``drive.csv``) and its experiment file (``drive.yaml``, the declared base
    model, the mass refitted, the sensor's accuracy; ``more`` fields added) in ``folder``."""
    pd.DataFrame({"time_s": t, "force_N": u, "position_m": x}).to_csv(
        folder / "drive.csv", index=False
    )
    doc = {
        "kind": "driven",
        "method": method,
        "data": "drive.csv",
        "system": BASE,
        "refit": ["mass_kg"],
        "sensor": {"bias_fraction": BIAS, "drift_fraction": DRIFT},
        **more,
    }
    path = folder / "drive.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def run_case(args: tuple[str, int, str, float]) -> dict:
    """Generate one record, diagnose it and judge the outcome against the hidden truth."""
    effect, seed, method, fs_hz = args
    from panto_doe.discrepancy import load_experiment
    from panto_doe.discrepancy.driven.spectra import samples_per_period
    from panto_doe.discrepancy.workflow import diagnose

    rng = np.random.default_rng(seed)
    truth = hidden(effect, rng)
    sys_ = TrueSystem(**{**BASE, **truth})
    u = multisine(rng, 0.5, 15.0, FORCE_RMS_N)
    t0 = time.perf_counter()
    rec = generate(sys_, u, DURATION_S, fs_hz, rng, FORCE_NOISE, POSITION_NOISE, BIAS, DRIFT)
    with tempfile.TemporaryDirectory() as tmp:
        exp_path = write_experiment(Path(tmp), rec.t, rec.u, rec.x, method)
        t1 = time.perf_counter()
        _case, outcome = diagnose(load_experiment(exp_path))
    chosen = outcome.chosen if outcome.verdict == "explained" else None
    named = chosen.name if chosen else ""
    ok = (named == effect) if effect != "control" else outcome.verdict == "nothing_missing"
    fitted = chosen.result.values if chosen else {}
    return {
        "method": method,
        "fs_hz": fs_hz,
        "samples_per_period": round(samples_per_period(rec.x, 1.0 / fs_hz), 1),
        "hidden": effect,
        "seed": seed,
        "verdict": outcome.verdict,
        "named": named,
        "best": outcome.chosen.name if outcome.chosen else "",
        "correct": int(ok),
        "delta_bic": chosen.delta_bic if chosen else "",
        "gap_before": outcome.gap_before,
        "gap_after": chosen.gap_after if chosen else "",
        "truth": yaml.safe_dump(
            {k: float(v) for k, v in truth.items()}, default_flow_style=True
        ).strip(),
        "fitted": yaml.safe_dump(
            {k: float(f"{v:.5g}") for k, v in fitted.items()}, default_flow_style=True
        ).strip(),
        "stuck_share": rec.info["stuck_share"],
        "generate_s": round(t1 - t0, 2),
        "diagnose_s": round(time.perf_counter() - t1, 2),
    }


def table(rows: list[dict]) -> str:
    """The score table: correct / cases per cell."""
    df = pd.DataFrame(rows)
    # rows written before --fs existed were sampled at the default rate
    df["fs_hz"] = pd.to_numeric(df.get("fs_hz", FS_HZ)).fillna(FS_HZ)
    lines = [
        "| method | fs [Hz] | hidden | correct | named (wrong or verdict) |",
        "|---|---|---|---|---|",
    ]
    for (method, fs, effect), g in df.groupby(["method", "fs_hz", "hidden"], sort=False):
        wrong = g[g["correct"] == 0]
        what = ", ".join(f"{r.seed}: {r.verdict} {r.named or r.best}" for r in wrong.itertuples())
        cell = f"| {method} | {float(fs):g} | {effect} |"
        lines.append(f"{cell} {int(g['correct'].sum())}/{len(g)} | {what} |")
    return "\n".join(lines)


def _cases(args: argparse.Namespace) -> list[tuple[str, int, str, float]]:
    """Cases seed-major (every cell's first seed, then the second, ...; controls as many
    seeds as they have, two a round at the defaults), so a run stopped early covers every
    cell evenly. A cell's seeds are 5000 + 100 × its place in :data:`EFFECTS` + s, whichever
    cells ``--effects`` selects (the same records as in the full table), plus
    ``--seed-offset`` (fresh records)."""
    effects = [e for e in args.effects.split(",") if e]
    unknown = sorted(set(effects) - set(EFFECTS))
    if unknown:
        raise SystemExit(f"--effects: unknown {', '.join(unknown)}; allowed: {', '.join(EFFECTS)}")
    per_round = max(1, round(args.controls / max(args.seeds, 1)))
    cases = []
    for s in range(max(args.seeds, -(-args.controls // per_round))):
        if s < args.seeds:
            seeds = [args.seed_offset + 5000 + 100 * EFFECTS.index(e) + s for e in effects]
            cases += [
                (e, seed, args.method, args.fs) for e, seed in zip(effects, seeds, strict=True)
            ]
        controls = range(per_round * s, min(per_round * (s + 1), args.controls))
        cases += [("control", args.seed_offset + 6000 + c, args.method, args.fs) for c in controls]
    return cases


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--controls", type=int, default=20)
    ap.add_argument("--method", default="inverse_dynamics")
    ap.add_argument("--fs", type=float, default=FS_HZ, help="sampling rate of the records [Hz]")
    ap.add_argument("--effects", default=",".join(EFFECTS))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed-offset", type=int, default=0, help="shift every seed (fresh records)")
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument(
        "--resume", action="store_true", help="keep the rows of --out, run only the cases missing"
    )
    ap.add_argument("--merge", nargs="*", type=Path, default=None, help="print the table of CSVs")
    args = ap.parse_args(argv)
    if args.merge:
        rows = [r for f in args.merge for r in csv.DictReader(f.open())]
        for r in rows:
            r["correct"] = int(r["correct"])
        print(table(rows))
        return 0
    rows = (
        []
        if not args.resume
        else list(pd.read_csv(args.out, keep_default_na=False).to_dict("records"))
    )
    done = {(r["hidden"], int(r["seed"])) for r in rows}
    cases = [c for c in _cases(args) if c[:2] not in done]
    with ProcessPoolExecutor(args.workers) as pool:
        for row in pool.map(run_case, cases):
            rows.append(row)
            print(
                f"{row['hidden']:>22} {row['seed']} {row['verdict']:>15} {row['named']:>22}"
                f" ok={row['correct']} {row['diagnose_s']} s",
                flush=True,
            )
            if args.out:
                with args.out.open("w", newline="") as fh:
                    w = csv.DictWriter(fh, fieldnames=list(rows[0]))
                    w.writeheader()
                    w.writerows(rows)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
