"""``panto-doe compare``: the paper's Table 3 beside the same 2^4 run on several models.

Reads what each study's results folder holds (``runs.csv``: the 16 runs in standard order,
``effects.csv`` and ``lenth.json`` of ``sum_std_N``) and writes into the output folder:

- ``table3_runs.csv``: run, C, K, F, S, the paper's value and each model's;
- ``table3_effects.csv``: every term, the paper's effect (from its 16 values and as printed)
  and each model's, with each model's Lenth ME/SME and whether the sign is the paper's;
- ``table3_summary.json``: per model Pearson r and Spearman ρ against the paper's values, the
  mean level, the signs that hold and flip (main effects and two-factor interactions), and
  whether C and F are still the two largest effects;
- ``report.html``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text
from panto_doe.report.reference import (
    FACTORS,
    TABLE3_PRINTED_EFFECTS_N,
    TABLE3_RESPONSE,
    TABLE3_VALUES_N,
    compare_runs,
    effects_from_values,
    normalise_term,
    run_agreement,
)
from panto_doe.results_folder import RUNS_FILE

LOW_ORDER = 2  # the summary's signs: main effects and two-factor interactions


def _study(folder: Path) -> tuple[pd.DataFrame, dict[str, float], dict]:
    """(runs.csv, effects by term, Lenth dict) of one results folder."""
    runs_file, effects_file = folder / RUNS_FILE, folder / "effects.csv"
    for path in (runs_file, effects_file, folder / "lenth.json"):
        if not path.is_file():
            raise InputError(
                "not a finished 2^4 results folder",
                file=str(path),
                allowed="a folder written by 'panto-doe run' of a Table 3 study",
            )
    runs = pd.read_csv(runs_file).sort_values("std_order")
    if list(runs["std_order"]) != list(range(1, 17)) or (runs["status"] != "ok").any():
        raise InputError(
            "needs all 16 runs ok, in standard order",
            file=str(runs_file),
            field="std_order/status",
            allowed="16 runs with status ok",
        )
    effects = pd.read_csv(effects_file)
    by_term = {
        normalise_term(str(t)): float(e)
        for t, e in zip(effects["term"], effects["effect"], strict=True)
    }
    lenth = json.loads((folder / "lenth.json").read_text(encoding="utf-8"))
    return runs, by_term, lenth


def _summary(runs: pd.DataFrame, effects: dict[str, float], lenth: dict) -> dict:
    agreement = run_agreement(compare_runs(runs, TABLE3_RESPONSE))
    seed_effects = effects_from_values()
    low = [t for t in seed_effects if t.count(":") < LOW_ORDER]
    held = [t for t in low if np.sign(effects[t]) == np.sign(seed_effects[t])]
    largest = sorted(effects, key=lambda t: -abs(effects[t]))[:2]
    return {
        "pearson_r": agreement["pearson_r"],
        "spearman_rho": agreement["spearman_rho"],
        "rmse_N": agreement["rmse_N"],
        "mean_N": agreement["mean_model_N"],
        "seed_mean_N": agreement["mean_seed_N"],
        "lenth_me_N": float(lenth["me"]),
        "lenth_sme_N": float(lenth["sme"]),
        "signs_held": held,
        "signs_flipped": [t for t in low if t not in held],
        "two_largest": largest,
        "C_and_F_two_largest": set(largest) == {"C", "F"},
    }


def compare_table3(folders: dict[str, Path], out: Path) -> dict[str, dict]:
    """Compare the Table 3 studies in ``folders`` (label → results folder) with the seed:
    the tables, ``table3_summary.json`` and ``report.html``."""
    # deferred: the report loads matplotlib
    from panto_doe.report.comparison import comparison_report

    summary, runs, effects = table3_tables(folders, out)
    comparison_report(out, runs, effects, summary)
    return summary


def table3_tables(
    folders: dict[str, Path], out: Path
) -> tuple[dict[str, dict], pd.DataFrame, pd.DataFrame]:
    """Write the comparison's tables and summary into ``out``; return (summary, runs,
    effects) for the report."""

    studies = {label: _study(Path(folder)) for label, folder in folders.items()}
    signs = np.array([[1 if (r >> b) & 1 else -1 for b in range(4)] for r in range(16)])
    runs = pd.DataFrame(signs, columns=list(FACTORS)).assign(seed_N=TABLE3_VALUES_N)
    runs.insert(0, "run", range(1, 17))
    seed_effects = effects_from_values()
    effects = pd.DataFrame(
        {
            "term": list(seed_effects),
            "seed_from_values_N": seed_effects.values(),
            "seed_printed_N": [TABLE3_PRINTED_EFFECTS_N[t] for t in seed_effects],
        }
    )
    summary = {}
    for label, (study_runs, by_term, lenth) in studies.items():
        runs[f"{label}_N"] = study_runs[TABLE3_RESPONSE].to_numpy(float)
        effects[f"{label}_N"] = [by_term[t] for t in seed_effects]
        effects[f"{label}_same_sign"] = np.sign(effects[f"{label}_N"]) == np.sign(
            effects["seed_from_values_N"]
        )
        effects[f"{label}_beyond_me"] = effects[f"{label}_N"].abs() > lenth["me"]
        summary[label] = _summary(study_runs, by_term, lenth)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "table3_runs.csv", runs.to_csv(index=False))
    atomic_write_text(out / "table3_effects.csv", effects.to_csv(index=False))
    atomic_write_text(out / "table3_summary.json", json.dumps(summary, indent=2) + "\n")
    return summary, runs, effects
