"""Verified solver steps: for each catenary kind and statistics band, the coarsest step whose
statistics stay within 1 % of a quarter of that step at every cell.

Cells. Lumped line (``--kind lumped``): the WBL88 of ``larsson_drugge_table1`` at Table 1 and
at the 16 corners of Table 2 (``data/table2_ranges.yaml``), at 220 and 300 km/h, 12 spans with
the two middle spans evaluated — 34 cells; statistics compared: F_m and σ of each strip and of
their total. FE line (``--kind fe``): the EN 50318 reference (``en50318_2002_reference``, 10
spans) at 250 and 300 km/h with its 16 quantities (F_m, σ, F_m ± 3σ, actual max and min,
contact loss, the largest uplift at a support — within 0.5 mm instead of 1 %), and the WBL88 on
it (``larsson_drugge_table1_fe``) at 220 and 300 km/h with F_m and σ per strip and total.

Every cell is run once at each candidate step and at a quarter of it; each run is read in both
bands — the contact force low-pass filtered 0–20 Hz, and unfiltered — from the same record
(the run goes on past the window by the filter's tail, which the unfiltered window does not
read). A deviation is ``100 (x_h / x_{h/4} − 1)`` [%], for the uplift ``x_h − x_{h/4}`` [mm],
for the contact loss the difference in percentage points.

The chaotic cell (C−K+F−S− at 300 km/h on the lumped line: a 1e-6 change of the preload grows
~1000× in a second, ``data/model_assumptions.md``) has no converged σ at any step; it is
printed and written with its deviation but does not decide the verified step.

``--write`` replaces the kind's entry of ``data/verified_time_steps.yaml`` (the one file the
model reads its default steps from) and rewrites ``docs/time_steps.md`` from that file.

Usage: ``python benchmarks/convergence_defaults.py --kind lumped [--workers 2] [--write]
[--cache DIR]`` (``--cache``: each run's result kept in DIR, so a stopped measurement
resumes where it stopped).
"""

from __future__ import annotations

import argparse
import itertools
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import yaml

from panto_doe.doe.cache import cache_key
from panto_doe.io import atomic_write_text
from panto_doe.model import RunConditions, load_parameter_set, load_table2_ranges, simulate
from panto_doe.model.simulate import compute_metrics
from panto_doe.model.time_steps import BANDS, STEP_FILE, band_corner_hz, band_words

ROOT = Path(__file__).resolve().parents[1]
GOAL_PERCENT = 1.0  # the owner's convergence criterion: within 1 % of a quarter step
UPLIFT_GOAL_MM = 0.5  # EN 50318 uplift: 0.5 mm, half the ranges' 1 mm resolution
#: Candidate steps [s]: each divides the 1 ms output period (a step that does not, 7.5e-4 s,
#: samples the record unevenly and the statistics' filter misreads it: measured ~1 % off in σ
#: at every cell). The FE line refuses 1e-3 s at 250–300 km/h: its 0.1 m elements beside the
#: supports must be crossed in >= 2 steps (h <= 6e-4 s at 300 km/h).
#: The reduced line (``fe_modal``) has no element check (its modes are interpolated within
#: an element): its candidates are the lumped line's.
CANDIDATES_S = {
    "lumped": (1e-3, 5e-4, 2.5e-4),
    "fe": (5e-4, 2.5e-4, 1.25e-4),
    "fe_modal": (1e-3, 5e-4, 2.5e-4),
}
CHAOTIC = {("lumped", "C-K+F-S- 300")}  # data/model_assumptions.md: chaotic bouncing
#: Wall-time guard of a run [s]: the quarter steps run for minutes on a shared machine.
WALL_LIMIT_S = 7200.0
EN50318_TOTAL = ("mean_N", "std_N", "stat_max_N", "stat_min_N", "max_N", "min_N")


def table2_corners() -> list[tuple[str, dict[str, float]]]:
    """Table 1 (no overrides) and the 16 corners of Table 2, each named like ``C-K+F-S+``."""
    ranges = load_table2_ranges()
    points: list[tuple[str, dict[str, float]]] = [("Table1", {})]
    for levels in itertools.product((False, True), repeat=len(ranges)):
        name = "".join(f"{s}{'+' if hi else '-'}" for s, hi in zip(ranges, levels, strict=True))
        overrides = {
            r.path: r.high if hi else r.low for r, hi in zip(ranges.values(), levels, strict=True)
        }
        points.append((name, overrides))
    return points


def cells(kind: str) -> list[tuple[str, str, dict[str, float], dict[str, Any]]]:
    """(label, parameter set, overrides, run conditions without the step) of every cell."""
    if kind in ("fe", "fe_modal"):  # the FE cells; fe_modal reads them on the reduced line
        run = {"n_spans": 10, "eval_spans": (4, 6), "time_limit_s": WALL_LIMIT_S}
        return [
            (f"{name} {v:g}", name, {}, {**run, "speed_kmh": v})
            for name, speeds in (
                ("en50318_2002_reference", (250.0, 300.0)),
                ("larsson_drugge_table1_fe", (220.0, 300.0)),
            )
            for v in speeds
        ]
    return [
        (
            f"{label} {v:g}",
            "larsson_drugge_table1",
            overrides,
            {"speed_kmh": v, "time_limit_s": WALL_LIMIT_S},
        )
        for label, overrides in table2_corners()
        for v in (220.0, 300.0)
    ]


def _quantities(metrics: dict[str, Any], band: str) -> dict[str, float]:
    """The statistics a cell is judged by in a band (see the module docstring)."""
    if band == "filtered" and "head" in metrics:  # the EN 50318 reference's two-mass pantograph
        out = {f"total {q}": float(metrics["total"][q]) for q in EN50318_TOTAL}
        out["loss_percent"] = 100.0 * metrics["total"]["loss_share"]
        out["uplift_mm"] = float(metrics["uplift_at_support_max_mm"])
        return out
    keys = [k for k in metrics if isinstance(metrics[k], dict)]
    return {f"{k} {q}": float(metrics[k][q]) for k in keys for q in ("mean_N", "std_N")}


def _run(task: tuple[str, dict[str, float], dict[str, Any], Path | None, str]) -> dict[str, Any]:
    """Both bands' quantities of one run (the record filtered at 20 Hz runs on by the tail),
    from the cache folder when it holds the run (a measurement stopped half-way resumes)."""
    set_name, overrides, run, cache, kind = task
    key = {"set": set_name, "overrides": overrides, "run": run, "kind": kind}
    path = None if cache is None else cache / f"{cache_key(key)}.json"
    if path is not None and path.exists():
        return json.loads(path.read_text(encoding="utf-8"))
    out = _measure(set_name, overrides, run, kind)
    if path is not None:
        atomic_write_text(path, json.dumps(out))
    return out


def _measure(
    set_name: str, overrides: dict[str, float], run: dict[str, Any], kind: str
) -> dict[str, Any]:
    parameters = load_parameter_set(set_name).with_overrides(overrides)
    if kind == "fe_modal":
        parameters = parameters.with_catenary_kind("fe_modal")
    conditions = RunConditions(**run, lowpass_hz=band_corner_hz("filtered"))
    result = simulate(parameters, conditions)
    raw = compute_metrics(
        result.columns,
        parameters.catenary.span_length_m,
        conditions.eval_spans,
        band_corner_hz("raw"),
    )
    return {"filtered": _quantities(result.metrics, "filtered"), "raw": _quantities(raw, "raw")}


def deviation(name: str, coarse: float, fine: float) -> tuple[float, float]:
    """(deviation, its goal) of one quantity: % relative, mm for uplift, points for loss."""
    if name == "uplift_mm":
        return coarse - fine, UPLIFT_GOAL_MM
    if name == "loss_percent":
        return coarse - fine, GOAL_PERCENT
    if coarse == fine:  # also both 0 (a σ of a cell without any variation)
        return 0.0, GOAL_PERCENT
    return 100.0 * (coarse / fine - 1.0), GOAL_PERCENT


def judge(kind: str, labels: list[str], runs: dict, steps: tuple[float, ...]) -> dict[str, Any]:
    """Per band: worst share of its goal per candidate step, the verified (coarsest) step."""
    out: dict[str, Any] = {}
    for band in BANDS:
        rows = []
        for h in steps:
            worst, worst_cell, worst_name, chaotic = 0.0, "", "", []
            for label in labels:
                coarse, fine = runs[(label, h)][band], runs[(label, h / 4)][band]
                share, name = worst_share(coarse, fine)
                if (kind, label) in CHAOTIC:
                    chaotic.append({"cell": label, "share_of_goal": round(share, 3)})
                elif share > worst:
                    worst, worst_cell, worst_name = share, label, name
            rows.append(
                {
                    "time_step_s": h,
                    "worst_share_of_goal": round(worst, 3),
                    "worst_cell": worst_cell,
                    "worst_quantity": worst_name,
                    "chaotic_cells": chaotic,
                }
            )
        passing = [r["time_step_s"] for r in rows if r["worst_share_of_goal"] <= 1.0]
        out[band] = {"time_step_s": max(passing) if passing else None, "candidates": rows}
    return out


def worst_share(coarse: dict[str, float], fine: dict[str, float]) -> tuple[float, str]:
    """Largest |deviation| / goal over a cell's quantities (≤ 1: the cell is converged), and
    the quantity it is of."""
    shares = {
        n: abs(d) / g for n, (d, g) in ((n, deviation(n, v, fine[n])) for n, v in coarse.items())
    }
    name = max(shares, key=shares.__getitem__)
    return shares[name], name


def render_markdown(table: dict[str, Any]) -> str:
    """``docs/time_steps.md`` from the step table."""
    lines = [
        "# Verified solver steps",
        "",
        table["description"].strip(),
        "",
        f"Regenerate: `{table['command']}` (one line per catenary kind; it rewrites "
        f"`data/{STEP_FILE}` and this page).",
        "",
    ]
    for kind, entry in table["kinds"].items():
        lines += [f"## {kind} line ({entry['cells']} cells)", ""]
        lines += [
            "| band | step h [s] | largest deviation / goal | at cell | of | chaotic cell |",
            "|---|---|---|---|---|---|",
        ]
        for band in BANDS:
            verified = entry[band]["time_step_s"]
            if "argument" in entry[band]:
                words, argument = band_words(band_corner_hz(band)), entry[band]["argument"]
                lines.append(f"| {words} | {verified:g} **argued** | – | – | {argument} | – |")
            for row in entry[band]["candidates"]:
                mark = " **verified**" if row["time_step_s"] == verified else ""
                chaotic = ", ".join(
                    f"{c['cell']} {c['share_of_goal']:.2f}" for c in row["chaotic_cells"]
                )
                lines.append(
                    f"| {band_words(band_corner_hz(band))} | {row['time_step_s']:g}{mark} | "
                    f"{row['worst_share_of_goal']:.2f} | {row['worst_cell']} | "
                    f"{row['worst_quantity']} | {chaotic or '–'} |"
                )
        lines.append("")
    return "\n".join(lines)


def reduced_raw_row(data: dict[str, Any]) -> dict[str, Any]:
    """The reduced line's unfiltered row, by argument (its runs here hold the 0–20 Hz band's
    modes, so their unfiltered reading is not the unfiltered line): unfiltered, the reduced
    line keeps every mode, the full line's linear dynamics integrated exactly, with the full
    line's droppers, contact and pantograph; it takes the full line's unfiltered step."""
    return {
        "time_step_s": data["kinds"]["fe"]["raw"]["time_step_s"],
        "candidates": [],
        "argument": "every mode kept unfiltered: the fe line's unfiltered step (not measured)",
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kind", choices=sorted(CANDIDATES_S), default="lumped")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--write", action="store_true", help=f"update data/{STEP_FILE}")
    parser.add_argument("--cache", type=Path, help="folder keeping each run's result")
    args = parser.parse_args()
    steps = CANDIDATES_S[args.kind]
    table = cells(args.kind)
    grid = sorted({s for h in steps for s in (h, h / 4)}, reverse=True)
    keys = [(label, s) for label, *_ in table for s in grid]
    if args.cache is not None:
        args.cache.mkdir(parents=True, exist_ok=True)
    tasks = [
        (name, o, {**r, "time_step_s": s}, args.cache, args.kind)
        for _, name, o, r in table
        for s in grid
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        runs = dict(zip(keys, pool.map(_run, tasks), strict=True))
    labels = [label for label, *_ in table]
    for band in BANDS:
        print(f"\n{args.kind}, {band}: deviation at h against h/4, largest share of the goal")
        print(f"{'cell':<34}" + "".join(f"{h:>7g} {'(quantity)':<15}" for h in steps))
        for label in labels:
            worst = [worst_share(runs[label, h][band], runs[label, h / 4][band]) for h in steps]
            mark = "  (chaotic)" if (args.kind, label) in CHAOTIC else ""
            text = "".join(f"{share:7.3f} {name[-14:]:<15}" for share, name in worst)
            print(f"{label:<34}{text}{mark}")
    verdict = judge(args.kind, labels, runs, steps)
    for band, entry in verdict.items():
        print(f"{args.kind} {band}: verified step {entry['time_step_s']}")
    if args.write:
        path = ROOT / "data" / STEP_FILE
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        if args.kind == "fe_modal":
            verdict["raw"] = reduced_raw_row(data)
        data["kinds"][args.kind] = {"cells": len(labels), **verdict}
        path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True), "utf-8")
        (ROOT / "docs" / "time_steps.md").write_text(render_markdown(data), encoding="utf-8")
        print(f"wrote {path} and docs/time_steps.md")


if __name__ == "__main__":
    main()
