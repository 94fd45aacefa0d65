"""Score table of the measurement-chain effects on free decays from the independent rig generator.

Records come from :mod:`generators.rig_generator` (its own integrator, exact
sticking, sharp kinks, its own sensors — not the project's rig code); the base model given
to the workflow is the generator's base rig. Cells (``--seeds`` records each, seeded):

- sensor: ``delay`` (2–18 ms, 0.01–0.1 of the natural period), ``lowpass1`` and
  ``lowpass2`` (corner 0.5–3 × the natural frequency; the 2nd order with a damping ratio
  0.5–1.0 of the generator's own) — pass when named a measurement (sensor) effect;
- out of library: ``backlash`` (half-gap 0.3–1 mm) and ``stiffness_drift`` (K drifting by
  ±5–15 % over the record) — pass when not explained by a physical library effect;
- singles: ``progressive_stiffness`` (k3 1–5·10⁵ N/m³) and ``friction`` (0.1–1 N) — a
  spurious partner when a pair is named (target ≤ 5 %); correct when the effect is named.

Three steps, so that the same records are analysed by two versions of the code::

    .venv/bin/python scripts/sensor_scores.py generate --out /tmp/records --seeds 10
    .venv/bin/python scripts/sensor_scores.py analyse /tmp/records --csv after.csv
    OLD_CHECKOUT/.venv/bin/python scripts/sensor_scores.py analyse /tmp/records --csv before.csv
    .venv/bin/python scripts/sensor_scores.py table before.csv after.csv

``analyse`` imports only ``load_experiment`` and ``diagnose``, which both versions have.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

#: The library effect a cell hides, where its name differs from the cell's.
CELL_EFFECT = {"delay": "sensor_delay", "lowpass1": "sensor_lowpass", "lowpass2": "sensor_lowpass2"}
GROUPS = {
    "sensor": ("delay", "lowpass1", "lowpass2"),
    "out_of_library": ("backlash", "stiffness_drift"),
    "single": ("progressive_stiffness", "friction"),
}


def _case(cell: str, rng: np.random.Generator):
    """(rig, sensor, truth) of one record of a cell, drawn from the cell's range."""
    from generators.rig_generator import Sensor, TrueRig, natural_frequency_hz

    rig, sensor, truth = TrueRig(), Sensor(), {}
    f_n = natural_frequency_hz(rig)
    if cell == "delay":
        truth = {"delay_s": float(rng.uniform(0.01, 0.1) / f_n)}
        sensor = Sensor("delay", delay_s=truth["delay_s"])
    elif cell in ("lowpass1", "lowpass2"):
        # the score table's column keeps its spelling, corner_Hz (a file field)
        truth = {"corner_Hz": float(rng.uniform(0.5, 3.0) * f_n)}
        if cell == "lowpass2":
            truth["damping_ratio"] = float(rng.uniform(0.5, 1.0))
        lag = {"corner_hz" if k == "corner_Hz" else k: v for k, v in truth.items()}
        sensor = Sensor("lag1" if cell == "lowpass1" else "lag2", **lag)
    elif cell == "backlash":
        truth = {"backlash_half_gap_m": float(rng.uniform(3e-4, 1e-3))}
        rig = TrueRig(**truth)
    elif cell == "stiffness_drift":
        truth = {"stiffness_drift_per_record": float(rng.choice([-1, 1]) * rng.uniform(0.05, 0.15))}
        rig = TrueRig(**truth)
    elif cell == "progressive_stiffness":
        truth = {"cubic_N_per_m3": float(rng.uniform(1e5, 5e5))}
        rig = TrueRig(**truth)
    elif cell == "friction":
        truth = {"coulomb_N": float(rng.uniform(0.1, 1.0))}
        rig = TrueRig(**truth)
    return rig, sensor, truth


def generate(out: Path, n_seeds: int, offset: int = 0) -> None:
    """Write every cell's records (CSV + experiment YAML) and ``manifest.csv``; ``offset``
    shifts the seeds of the random draws (fresh records), not the records' names."""
    from generators.rig_generator import experiment_blocks, record

    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for group, cells in GROUPS.items():
        for cell in cells:
            for seed in range(n_seeds):
                rng = np.random.default_rng([17, seed + offset, len(rows)])
                rig, sensor, truth = _case(cell, rng)
                t, y = record(rig, sensor, rng)
                stem = f"{cell}_{seed:02d}"
                pd.DataFrame({"time_s": t, "displacement_m": y}).to_csv(
                    out / f"{stem}.csv", index=False
                )
                doc = {
                    "kind": "free_decay",
                    "data": f"{stem}.csv",
                    **experiment_blocks(),
                    "sensor": {"bias_fraction": 0.005, "drift_fraction": 0.005},
                    "truth": {"cell": cell, **truth},
                }
                (out / f"{stem}.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
                rows.append({"stem": stem, "group": group, "cell": cell, **truth})
    pd.DataFrame(rows).to_csv(out / "manifest.csv", index=False)


def _fitted(chosen) -> str:
    """The best candidate's fitted effect parameters, ``name=value`` (6 digits), or ""."""
    if chosen is None:
        return ""
    own = [p.name for e in chosen.effects for p in e.params]
    return ";".join(f"{n}={chosen.result.values[n]:.6g}" for n in own)


def analyse_one(path: Path) -> dict:
    """Verdict of one record (CPU time included)."""
    from panto_doe.discrepancy import load_experiment
    from panto_doe.discrepancy.workflow import diagnose

    start = time.process_time()
    outcome = diagnose(load_experiment(path))[1]
    chosen = outcome.chosen
    return {
        "stem": path.stem,
        "verdict": outcome.verdict,
        "named": chosen.name if chosen is not None and outcome.verdict == "explained" else "",
        "best": chosen.name if chosen is not None else "",
        "category": chosen.category if chosen is not None else "",
        "closure": outcome.systematic_closure,
        "drift": ";".join(getattr(chosen, "drift", {}) or {}) if chosen is not None else "",
        "values": _fitted(chosen),
        "notes": " | ".join(outcome.notes),
        "cpu_s": time.process_time() - start,
    }


def analyse(folder: Path, csv: Path, workers: int) -> None:
    """Diagnose every record, seed by seed across the cells (a partial run covers every
    cell); the CSV is rewritten after each record."""
    manifest = pd.read_csv(folder / "manifest.csv")
    seed = manifest["stem"].str[-2:].astype(int)
    order = manifest.assign(seed=seed).sort_values(["seed", "group"], kind="stable")
    paths = [folder / f"{stem}.yaml" for stem in order["stem"]]
    rows = []
    with ProcessPoolExecutor(workers) as pool:
        for row in pool.map(analyse_one, paths):
            rows.append(row)
            manifest.merge(pd.DataFrame(rows), on="stem").to_csv(csv, index=False)


def _passes(row: pd.Series) -> bool:
    """The cell's criterion for one record (module docstring)."""
    explained = row["verdict"] == "explained"
    category = str(row["category"]) if isinstance(row["category"], str) else ""
    if row["group"] == "sensor":
        return explained and category == "measurement"
    physical = explained and category != "measurement"
    if row["group"] == "out_of_library":
        return not physical
    return not (explained and "+" in str(row["named"]))


def _scored(csv: Path) -> pd.DataFrame:
    """The records of a CSV with ``pass`` (the cell's criterion) and ``right_name`` (the
    hidden effect named exactly, alone)."""
    rows = pd.read_csv(csv, keep_default_na=False)
    rows["pass"] = rows.apply(_passes, axis=1)
    rows["right_name"] = rows["named"] == rows["cell"].map(lambda c: CELL_EFFECT.get(c, c))
    return rows


def score(csv: Path) -> pd.DataFrame:
    """Per cell: records, share passed (sensor cells: any sensor effect named), share named
    exactly, share explained, median CPU seconds."""
    return (
        _scored(csv)
        .groupby(["group", "cell"], sort=False)
        .agg(
            n=("pass", "size"),
            passed=("pass", "mean"),
            named_exactly=("right_name", "mean"),
            explained=("verdict", lambda v: float(np.mean(v == "explained"))),
            cpu_s_median=("cpu_s", "median"),
        )
    )


def totals(csv: Path) -> str:
    """Per group: passed k/n, and (sensor, singles) named exactly k/n — the targets' counts."""
    lines = []
    for group, rows in _scored(csv).groupby("group", sort=False):
        k, n, exact = int(rows["pass"].sum()), len(rows), int(rows["right_name"].sum())
        text = f"{csv.stem}: {group}: passed {k}/{n} = {k / n:.0%}"
        if group != "out_of_library":
            text += f", named exactly {exact}/{n} = {exact / n:.0%}"
        lines.append(text)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="step", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--out", type=Path, required=True)
    g.add_argument("--seeds", type=int, default=10)
    g.add_argument("--seed-offset", type=int, default=0, help="shift the draws (fresh records)")
    a = sub.add_parser("analyse")
    a.add_argument("folder", type=Path)
    a.add_argument("--csv", type=Path, required=True)
    a.add_argument("--workers", type=int, default=1)
    t = sub.add_parser("table")
    t.add_argument("csvs", type=Path, nargs="+", help="before.csv after.csv (or one)")
    args = parser.parse_args(argv)
    if args.step == "generate":
        generate(args.out, args.seeds, args.seed_offset)
    elif args.step == "analyse":
        analyse(args.folder, args.csv, args.workers)
    else:
        tables = [score(c).add_prefix(f"{c.stem}:") for c in args.csvs]
        with pd.option_context("display.width", 200, "display.max_columns", 20):
            print(pd.concat(tables, axis=1).round(2).to_string())
        print("\n".join(totals(c) for c in args.csvs))
        print(
            "pass = sensor: named a measurement effect, any of them (target ≥ 0.9; "
            "named_exactly: the hidden one); out_of_library: not "
            "explained by a physical effect (≥ 0.95); single: no pair named (spurious partner "
            "≤ 0.05, i.e. pass ≥ 0.95)"
        )


if __name__ == "__main__":
    main()
