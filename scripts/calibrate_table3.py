"""Calibrate the unknown catenary/head values so the model reproduces the paper's Table 3.

Rerun (anyone, not by hand)::

    python scripts/calibrate_table3.py            # search, verify, write, apply
    python scripts/calibrate_table3.py --no-apply # leave the parameter set alone
    python scripts/calibrate_table3.py --apply-recorded  # apply the recorded result

What it does (details and the result: data/calibration/README.md, written by this script):

* **Unknowns** (4, chosen from the feasibility probe in data/model_assumptions.md and a
  one-at-a-time screen of the 2x2 C/F corner, see the README): ``catenary.presag_m`` (sets the
  span-periodic, C/F-insensitive part of σ, i.e. the level), ``catenary.pole_stiffness_peak``
  and ``catenary.pole_peak_half_width_m`` (the pole peak's 3rd–4th span harmonics excite the
  head mode that C and F damp), ``head.mass_kg`` (tunes that mode). Derived, not free:
  ``catenary.mean_stiffness_N_per_m`` holds the mid-span stiffness at
  :data:`MID_SPAN_STIFFNESS_N_PER_M`; the head inertias scale with the head mass (their
  sources say "5.7 kg spread over ...").
* **Objective** (minimised, :func:`objective`) on the 2^4 of Larsson & Drugge Table 2 at 220 km/h::

      J = V + (1 − r) + 0.5 |ln(ȳ / ȳ_paper)| + 0.5 max(0, 1 − m / 1 N)

  V = number of violated criteria among the signs C −, K +, F −, S +, C×F + and "|C|, |F| are
  the two largest main effects" (0–6); r = Pearson correlation of the 16 values with Table 3;
  ȳ = mean of the 16 values (paper 21.5 N); m = smallest margin [N] of those six criteria
  (sign × effect, and min(|C|, |F|) − max(|K|, |S|)), so a result that only just passes is
  penalised (the test runs the 12-span model, the search the 7-span one).
* **Search**: a Latin hypercube of :data:`N_COARSE` points over the bounds
  (``doe.latin_hypercube``, fixed seed), then :data:`REFINE_ROUNDS` rounds of a 2^(4−1)
  resolution-IV design (``doe.fractional_factorial``) centred on the incumbent with half-widths
  :data:`REFINE_HALF_WIDTHS` of the bounds (clipped). Every 2^4 runs through
  ``doe.runner.run_batch`` (2 workers, cache: a rerun only computes what changed).
  The search simulates 7 spans: the response over spans 5–7 is causal, so spans 8–12 do
  not change it (the step count rounds differently: 0.02 % in σ, measured).
* **Verification**: the chosen point is run with the paper's 12 spans and analysed with
  ``doe.analyze_factorial``; that table is the reported result.
* **Apply**: the chosen values are written in place into the ``value``/``source`` of their
  entries in data/parameter_sets/larsson_drugge_table1.yaml (only those lines).

References
----------
Larsson, T. & Drugge, L., "Dynamic behaviour of pantographs due to different wear
situations", Luleå University of Technology, Tables 1–3.
McKay, Beckman & Conover (1979), Technometrics 21(2) (Latin hypercube);
Montgomery (2013), Design and Analysis of Experiments, 8th ed., ch. 6 and 8.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import re
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from panto_doe import doe
from panto_doe.doe.runner import run_batch
from panto_doe.errors import InputError
from panto_doe.io import atomic_write_text
from panto_doe.model import evaluate, load_parameter_set, load_table2_ranges
from panto_doe.model.catenary import lumped as cat
from panto_doe.model.forces import NUMPY_MATH
from panto_doe.model.parameters import PARAMETER_SET_DIR, Parameters
from panto_doe.report import reference

REPO = Path(__file__).resolve().parents[1]
PARAMETER_SET = "larsson_drugge_table1"
PARAMETER_SET_FILE = PARAMETER_SET_DIR / f"{PARAMETER_SET}.yaml"
#: The paper's Table 3 as transcribed by the project's statistician (citation in the file).
OUT_DIR = REPO / "data" / "calibration"
DEFAULT_CACHE = REPO / "results" / "cache" / "calibrate_table3"
SPEED_KMH = 220.0  # seed: "The factorial design study was performed for a speed of 220 km/h"
EVAL_SPANS = (5, 7)  # seed: "evaluated for the two intermediate spans" of 12
SEARCH_SPANS = 7  # causal window: simulate up to its end only (see module docstring)
SEED_SPANS = 12  # seed: "The simulations were run for 12 spans"
RESPONSE = "sum_std_N"
#: The paper's Table 3: expected sign of these effects.
EXPECTED_SIGNS = {"C": -1, "K": +1, "F": -1, "S": +1, "C:F": +1}
#: Mid-span catenary stiffness held fixed while the pole peak varies [N/m]: probe best
#: region 1900–2300 N/m, 4 (T_c + T_m) / L = 2000 N/m for ST15/15 on 60 m
#: (data/model_assumptions.md).
MID_SPAN_STIFFNESS_N_PER_M = 2100.0
#: Head inertias scale with the head mass (same geometry): their value at this mass.
HEAD_INERTIAS_AT_MASS_KG = 5.7
HEAD_INERTIAS_KGM2 = {
    "head.roll_inertia_kgm2": 0.7,
    "head.pitch_inertia_kgm2": 0.2,
    "head.yaw_inertia_kgm2": 0.85,
}
N_COARSE = 12
COARSE_SEED = 3
REFINE_ROUNDS = 2
REFINE_HALF_WIDTHS = (0.2, 0.1)  # fraction of each bound's width, per round
WEIGHT_LEVEL = 0.5
WEIGHT_MARGIN = 0.5
#: A criterion met by less than this margin is penalised (12- vs 7-span runs, model edits).
MARGIN_SCALE_N = 1.0
SOURCE_TEXT = "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md"
DERIVED_REASONS = {
    "catenary.mean_stiffness_N_per_m": (
        f" (derived: holds the mid-span stiffness at {MID_SPAN_STIFFNESS_N_PER_M:g} N/m)"
    ),
    **{
        path: f" (derived: {value} kgm2 at {HEAD_INERTIAS_AT_MASS_KG} kg, scaled with head.mass_kg)"
        for path, value in HEAD_INERTIAS_KGM2.items()
    },
}


@dataclass(frozen=True)
class Unknown:
    """One calibrated value: dotted path, bounds and why these bounds."""

    path: str
    low: float
    high: float
    unit: str
    reason: str


UNKNOWNS = (
    Unknown(
        "catenary.presag_m",
        0.0,
        0.03,
        "m",
        "0 (flat) to 30 mm; probe best 25 mm; sets the span-periodic, C/F-insensitive level",
    ),
    Unknown(
        "catenary.pole_stiffness_peak",
        0.5,
        2.0,
        "-",
        "pole/mid-span stiffness ratio about 1.6-4 (alpha 0.3-0.6 without stitch wire)",
    ),
    Unknown(
        "catenary.pole_peak_half_width_m",
        1.0,
        2.5,
        "m",
        "peak 2-5 m wide (probe 2-3 m); wider = stronger 3rd-4th span harmonics",
    ),
    Unknown(
        "head.mass_kg",
        5.0,
        12.0,
        "kg",
        "head frame without strips; with 2 x 1.3 kg strips 7.6-14.6 kg (EN 50318 m1 = 7.2 kg)",
    ),
)


def table2_design() -> doe.Design:
    """The 2^4 full factorial of Larsson & Drugge Table 2 in standard (Yates) order."""
    ranges = load_table2_ranges()
    factors = [doe.Factor(s, r.low, r.high, unit=r.unit) for s, r in ranges.items()]
    return doe.full_factorial_2level(factors, seed=220)


def seed_table3() -> pd.DataFrame:
    """The paper's Table 3 (16 runs, standard order): coded C, K, F, S and ``sum_std_N``."""
    table = pd.DataFrame(
        [[1 if (run >> bit) & 1 else -1 for bit in range(4)] for run in range(16)],
        columns=list(reference.FACTORS),
    )
    table.insert(0, "run", range(1, 17))
    table[RESPONSE] = reference.TABLE3_VALUES_N
    return table


def table3_runs(overrides: Mapping[str, float], n_spans: int) -> list[dict[str, Any]]:
    """Inputs of ``model.evaluate`` for the 16 runs of Table 3 with extra ``overrides``."""
    ranges = load_table2_ranges()
    natural = table2_design().natural.sort_values("std_order")
    runs = []
    for _, row in natural.iterrows():
        point = {r.path: float(row[s]) for s, r in ranges.items()}
        runs.append(
            {
                "parameter_set": PARAMETER_SET,
                "overrides": {**dict(overrides), **point},
                "run": {
                    "speed_kmh": SPEED_KMH,
                    "n_spans": n_spans,
                    "eval_spans": list(EVAL_SPANS),
                },
            }
        )
    return runs


def table3_analysis(values_N: Sequence[float]) -> doe.FactorialAnalysis:
    """The project's factorial analysis (effects, Lenth, ANOVA) of 16 standard-order values."""
    coded = table2_design().coded.sort_values("std_order").reset_index(drop=True)
    data = coded[["std_order", "C", "K", "F", "S"]].copy()
    data[RESPONSE] = np.asarray(values_N, dtype=float)
    return doe.analyze_factorial(data, ["C", "K", "F", "S"], RESPONSE, coded=True)


def effects_of(values_N: Sequence[float]) -> dict[str, float]:
    """The 15 effects of a 2^4 (standard order values) as ``{term: effect}``."""
    table = table3_analysis(values_N).effects.table
    return dict(zip(table["term"], table["effect"].astype(float), strict=True))


def criteria(effects: Mapping[str, float]) -> dict[str, float]:
    """Margin [N] of each Table 3 criterion (> 0: met)."""
    out = {f"sign_{t}": sign * effects[t] for t, sign in EXPECTED_SIGNS.items()}
    out["top_two_CF"] = min(abs(effects["C"]), abs(effects["F"])) - max(
        abs(effects["K"]), abs(effects["S"])
    )
    return out


def objective(values_N: Sequence[float], paper_N: Sequence[float]) -> dict[str, float]:
    """Objective J and its parts (see module docstring) for 16 simulated values."""
    y, p = np.asarray(values_N, float), np.asarray(paper_N, float)
    margins = criteria(effects_of(y))
    violations = sum(m <= 0.0 for m in margins.values())
    r = float(np.corrcoef(y, p)[0, 1])
    level = math.log(float(y.mean()) / float(p.mean()))
    margin = min(margins.values())
    J = (
        violations
        + (1.0 - r)
        + WEIGHT_LEVEL * abs(level)
        + WEIGHT_MARGIN * max(0.0, 1.0 - margin / MARGIN_SCALE_N)
    )
    return {
        "J": J,
        "violations": float(violations),
        "pearson_r": r,
        "mean_N": float(y.mean()),
        "log_level": level,
        "min_margin_N": margin,
        **{f"margin_{k}": v for k, v in margins.items()},
    }


@lru_cache(maxsize=1)
def base_parameters() -> Parameters:
    """The shipped parameter set, read once per process (its file may be edited meanwhile)."""
    return load_parameter_set(PARAMETER_SET)


def mid_span_shape(values: Mapping[str, float]) -> float:
    """K_c(L/2) / K_0 of the base catenary with the candidate's peak values."""
    catenary = (
        base_parameters()
        .with_overrides({**dict(values), "catenary.mean_stiffness_N_per_m": 1.0})
        .catenary
    )
    return float(cat.stiffness_N_per_m(NUMPY_MATH, 0.5 * catenary.span_length_m, catenary))


def derived_overrides(values: Mapping[str, float]) -> dict[str, float]:
    """Free unknowns plus the values derived from them (mean stiffness, head inertias)."""
    out = {u.path: float(values[u.path]) for u in UNKNOWNS}
    out["catenary.mean_stiffness_N_per_m"] = round(
        MID_SPAN_STIFFNESS_N_PER_M / mid_span_shape(out), 3
    )
    scale = out["head.mass_kg"] / HEAD_INERTIAS_AT_MASS_KG
    out.update({path: round(v * scale, 6) for path, v in HEAD_INERTIAS_KGM2.items()})
    return out


def cache_salt() -> dict[str, Any]:
    """What the runs depend on besides their inputs: model code and the other parameters."""
    model_dir = REPO / "src" / "panto_doe" / "model"
    digest = hashlib.sha256()
    for path in sorted(model_dir.glob("*.py")):
        digest.update(path.name.encode() + path.read_bytes())
    base = base_parameters().to_dict()
    varied = set(derived_overrides({u.path: u.low for u in UNKNOWNS})) | {
        r.path for r in load_table2_ranges().values()
    }
    return {
        "model_sha256": digest.hexdigest(),
        "other_parameters": {k: v for k, v in sorted(base.items()) if k not in varied},
    }


def clip(values: Mapping[str, float]) -> dict[str, float]:
    """Candidate values clipped to the bounds and rounded (stable cache keys)."""
    return {u.path: round(min(max(float(values[u.path]), u.low), u.high), 6) for u in UNKNOWNS}


def evaluate_candidates(
    candidates: list[dict[str, float]],
    stage: str,
    n_spans: int,
    *,
    workers: int,
    cache_dir: Path,
    salt: dict[str, Any],
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run the 2^4 at every candidate in one batch; return (points table, runs table)."""
    paper = seed_table3()[RESPONSE].to_numpy(float)
    runs, ids = [], []
    for i, values in enumerate(candidates):
        for j, inputs in enumerate(table3_runs(derived_overrides(values), n_spans)):
            runs.append(inputs)
            ids.append(f"{stage}{i:02d}_run{j + 1:02d}")
    table = run_batch(
        evaluate,
        runs,
        run_ids=ids,
        workers=workers,
        timeout_s=300.0,
        cache_dir=cache_dir,
        cache_salt=salt,
        progress=False,
    )
    rows = []
    for i, values in enumerate(candidates):
        part = table.iloc[16 * i : 16 * (i + 1)]
        row: dict[str, Any] = {"point": f"{stage}{i:02d}", "stage": stage, "n_spans": n_spans}
        row.update(derived_overrides(values))
        y = part[RESPONSE].to_numpy(float)
        if (part["status"] != "ok").any() or not np.isfinite(y).all():
            row.update({"J": math.inf, "failed_runs": int((part["status"] != "ok").sum())})
        else:
            row.update(objective(y, paper))
            row["failed_runs"] = 0
            effects = effects_of(y)
            row.update({f"effect_{t}": effects[t] for t in ("C", "K", "F", "S", "C:F")})
        row.update({f"y{j + 1:02d}": v for j, v in enumerate(y)})
        rows.append(row)
    return pd.DataFrame(rows), table


def coarse_candidates() -> list[dict[str, float]]:
    """Latin hypercube over the unknowns' bounds (the DOE package's builder)."""
    factors = [doe.Factor(u.path, u.low, u.high, unit=u.unit) for u in UNKNOWNS]
    design = doe.latin_hypercube(factors, N_COARSE, seed=COARSE_SEED)
    natural = design.natural.sort_values("std_order")
    return [clip(row) for row in natural[[u.path for u in UNKNOWNS]].to_dict("records")]


def refine_candidates(centre: Mapping[str, float], half_width: float) -> list[dict[str, float]]:
    """2^(4−1) resolution IV around ``centre`` with ± ``half_width`` × each bound's width."""
    factors = []
    for u in UNKNOWNS:
        step = half_width * (u.high - u.low)
        low = max(u.low, centre[u.path] - step)
        high = min(u.high, centre[u.path] + step)
        if high - low < 1e-9:  # centre on a bound and step 0 cannot happen; keep a width
            low, high = u.low, u.high
        factors.append(doe.Factor(u.path, low, high, unit=u.unit))
    design = doe.fractional_factorial(factors, resolution_min=4, seed=COARSE_SEED)
    natural = design.natural.sort_values("std_order")
    return [clip(row) for row in natural[[u.path for u in UNKNOWNS]].to_dict("records")]


def best_point(points: pd.DataFrame) -> dict[str, float]:
    """Unknown values of the point with the smallest J."""
    row = points.loc[points["J"].idxmin()]
    return {u.path: float(row[u.path]) for u in UNKNOWNS}


_ENTRY = re.compile(
    r"^(?P<indent>\s+)(?P<key>\w+): \{value: (?P<value>[^,]+), source: \".*\"\}\s*$"
)


def apply_to_parameter_set(values: Mapping[str, float], path: Path = PARAMETER_SET_FILE) -> None:
    """Write ``values`` into the ``value``/``source`` of their entries (only those lines)."""
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    group, done = None, set()
    for i, line in enumerate(lines):
        header = re.match(r"^  (\w+):\s*$", line)
        if header:
            group = header.group(1)
            continue
        match = _ENTRY.match(line)
        if match and f"{group}.{match['key']}" in values:
            dotted = f"{group}.{match['key']}"
            value = values[dotted]
            source = SOURCE_TEXT + DERIVED_REASONS.get(dotted, "")
            lines[i] = (
                f'{match["indent"]}{match["key"]}: {{value: {value!r}, source: "{source}"}}\n'
            )
            done.add(dotted)
    missing = sorted(set(values) - done)
    if missing:
        raise InputError(
            "parameter entries not found for the calibrated values",
            file=str(path),
            field=", ".join(missing),
            allowed="one-line entries 'name: {value: ..., source: \"...\"}'",
        )
    atomic_write_text(path, "".join(lines))


def markdown_table(frame: pd.DataFrame, digits: int = 3) -> str:
    """A DataFrame as a GitHub markdown table (no tabulate dependency)."""

    def cell(v: Any) -> str:
        return f"{v:.{digits}g}" if isinstance(v, float) else str(v)

    head = "| " + " | ".join(map(str, frame.columns)) + " |"
    rule = "|" + "---|" * len(frame.columns)
    body = ["| " + " | ".join(cell(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join([head, rule, *body])


def write_outputs(
    points: pd.DataFrame,
    runs: pd.DataFrame,
    chosen: dict[str, float],
    verify: pd.DataFrame,
    analysis: doe.FactorialAnalysis,
    salt: Mapping[str, Any],
) -> None:
    """CSV files and README.md of the calibration in data/calibration/."""
    paper = seed_table3()
    paper_effects = pd.DataFrame(
        list(reference.TABLE3_PRINTED_EFFECTS_N.items()), columns=["term", "printed_effect_N"]
    )
    effects = analysis.effects_table()
    effects = effects.merge(
        paper_effects.rename(columns={"printed_effect_N": "paper_printed_N"}), on="term"
    )
    effects["paper_from_values_N"] = [effects_of(paper[RESPONSE])[t] for t in effects["term"]]
    values = paper.rename(columns={RESPONSE: "paper_N"})
    values["model_N"] = verify[RESPONSE].to_numpy(float)
    keep = [
        "run_id",
        "status",
        "wall_time_s",
        RESPONSE,
        "total.mean_N",
        "total.std_N",
        "total.loss_share",
        *[c for c in runs.columns if c.startswith(("overrides.", "run."))],
    ]
    atomic_write_text(OUT_DIR / "table3_points.csv", points.to_csv(index=False))
    atomic_write_text(
        OUT_DIR / "table3_runs.csv", runs[[c for c in keep if c in runs]].to_csv(index=False)
    )
    atomic_write_text(OUT_DIR / "table3_values.csv", values.to_csv(index=False))
    atomic_write_text(OUT_DIR / "table3_effects.csv", effects.to_csv(index=False))
    unknowns = pd.DataFrame(
        [
            {
                "path": u.path,
                "low": u.low,
                "high": u.high,
                "unit": u.unit,
                "chosen": derived_overrides(chosen)[u.path],
                "bounds reason": u.reason,
            }
            for u in UNKNOWNS
        ]
    )
    derived = {k: v for k, v in derived_overrides(chosen).items() if k not in chosen}
    v = objective(values["model_N"], values["paper_N"])
    top = points.sort_values("J").head(8)
    cols = [
        "point",
        "J",
        "violations",
        "pearson_r",
        "mean_N",
        "min_margin_N",
        *[u.path for u in UNKNOWNS],
    ]
    text = f"""# Calibration of the unknowns against the paper's Table 3

Written by `scripts/calibrate_table3.py`
(rerun: `python scripts/calibrate_table3.py`;
{len(points)} candidate points, {len(runs)} runs, most
from the DOE runner's cache on a rerun; model source sha256 {salt["model_sha256"][:12]}).
Reference: Larsson & Drugge Table 3 as transcribed in
`src/panto_doe/report/reference.py` (Larsson & Drugge, 2^4 of Table 2 at 220 km/h, response
σ_front + σ_rear over the two intermediate spans of 12).

## Unknowns and bounds
{markdown_table(unknowns)}

Derived (not free): `catenary.mean_stiffness_N_per_m` holds the mid-span stiffness K_c(L/2) at
{MID_SPAN_STIFFNESS_N_PER_M:.0f} N/m (probe best region 1900–2300 N/m; 4(T_c+T_m)/L = 2000 N/m),
and the head inertias scale with `head.mass_kg` (same geometry). Chosen derived values:
{json.dumps(derived)}. Everything else stays as in the parameter set.

Why these four: the probe (data/model_assumptions.md) found the pole stiffness peak is what
makes C and F matter. An exploratory screen (by hand, before this script; 4 runs each: C, F at
their Table 2 levels with K, S high, 7 spans, frame damper on the lower arm at 0.6 m)
gave, as σ-sum at (C−F−, C+F−, C−F+, C+F+) [N]: initial values 19.6/17.2/17.4/16.1
(C −1.9, F −1.7); presag 10 mm 10.7/7.7/8.3/6.9 (level halves, C and F unchanged); pole peak
1.5 over 2 m half width 32.5/31.0/27.7/25.3 (F −5.2); head 9 kg 31.5/27.4/27.6/25.5 (C −3.1);
all four together 40.5/23.3/21.0/13.4 (C −12.4, F −14.7, C×F +4.8; paper 55/22/22/17). Strip
mass 2 kg and preload 20 N moved C and F by < 0.7 N and stay as they are.

## Objective (minimised, 2^4 of Table 2 at 220 km/h)
J = V + (1 − r) + {WEIGHT_LEVEL}·|ln(ȳ/21.5 N)|
    + {WEIGHT_MARGIN}·max(0, 1 − m/{MARGIN_SCALE_N:g} N),
with V the number of violated criteria (signs C −, K +, F −, S +, C×F +; |C|, |F| the two
largest main effects), r the Pearson correlation of the 16 values with Table 3, ȳ their mean, m the
smallest criterion margin in N (sign × effect; min(|C|,|F|) − max(|K|,|S|)).

## Search
{N_COARSE}-point Latin hypercube (seed {COARSE_SEED}) over the bounds, then {REFINE_ROUNDS} rounds
of a 2^(4−1) resolution-IV design centred on the incumbent with half-widths
{REFINE_HALF_WIDTHS} of each bound's width; search runs simulate {SEARCH_SPANS} spans (the
window 5–7 is causal), the chosen point is verified with {SEED_SPANS} spans. Every point:
`table3_points.csv`; every run: `table3_runs.csv`. Best points:

{markdown_table(top[cols])}

## Result ({SEED_SPANS} spans, chosen point)
J = {v["J"]:.3f}, violations {v["violations"]:.0f}, Pearson r = {v["pearson_r"]:.3f},
mean {v["mean_N"]:.1f} N (paper 21.5 N), smallest margin {v["min_margin_N"]:.2f} N.

16 values (`table3_values.csv`):

{markdown_table(values[["run", "C", "K", "F", "S", "paper_N", "model_N"]])}

15 effects by the project's analysis (`table3_effects.csv`; the paper's printed C:S +4
disagrees with its own values, −3.75):

{markdown_table(effects[["term", "effect", "paper_printed_N", "paper_from_values_N", "active_me"]])}

Lenth (model): PSE {analysis.lenth.pse:.2f} N, ME {analysis.lenth.me:.2f} N. With one
unreplicated run per cell even the paper's own C and F sit near its margin of error
(PSE ≈ 4.5, ME ≈ 11.6 N).
"""
    atomic_write_text(OUT_DIR / "README.md", text)


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: search, verify, write data/calibration/, apply to the parameter set."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cache-dir", type=Path, default=DEFAULT_CACHE)
    parser.add_argument("--no-apply", action="store_true", help="do not edit the parameter set")
    parser.add_argument(
        "--apply-recorded",
        action="store_true",
        help="only apply the verified point recorded in data/calibration/table3_points.csv",
    )
    args = parser.parse_args(argv)
    if args.apply_recorded:
        points = pd.read_csv(OUT_DIR / "table3_points.csv")
        chosen = best_point(points[points["stage"] == "verify"])
        apply_to_parameter_set(derived_overrides(chosen))
        print(json.dumps(derived_overrides(chosen), indent=1))
        return 0
    start = time.perf_counter()
    salt = cache_salt()
    kwargs = {"workers": args.workers, "cache_dir": args.cache_dir, "salt": salt}
    points, runs = evaluate_candidates(coarse_candidates(), "coarse", SEARCH_SPANS, **kwargs)
    all_points, all_runs = [points], [runs]
    print(f"coarse: best J {points['J'].min():.3f} ({time.perf_counter() - start:.0f} s)")
    for k, width in enumerate(REFINE_HALF_WIDTHS[:REFINE_ROUNDS]):
        centre = best_point(pd.concat(all_points, ignore_index=True))
        points, runs = evaluate_candidates(
            refine_candidates(centre, width), f"refine{k + 1}_", SEARCH_SPANS, **kwargs
        )
        all_points.append(points)
        all_runs.append(runs)
        print(
            f"refine {k + 1}: best J {points['J'].min():.3f} ({time.perf_counter() - start:.0f} s)"
        )
    points = pd.concat(all_points, ignore_index=True)
    chosen = best_point(points)
    verify_points, verify = evaluate_candidates([chosen], "verify", SEED_SPANS, **kwargs)
    points = pd.concat([points, verify_points], ignore_index=True)
    runs = pd.concat([*all_runs, verify], ignore_index=True)
    analysis = table3_analysis(verify[RESPONSE].to_numpy(float))
    write_outputs(points, runs, chosen, verify, analysis, salt)
    print(verify_points[["J", "violations", "pearson_r", "mean_N", "min_margin_N"]].to_string())
    print(json.dumps(derived_overrides(chosen), indent=1))
    if not args.no_apply:
        apply_to_parameter_set(derived_overrides(chosen))
        print(f"applied to {PARAMETER_SET_FILE.relative_to(REPO)}")
    print(f"wall {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
