"""Score table of the discrepancy workflow on synthetic rig data with hidden effects.

A single effect counts as found when it is named and the gap (the NRMSE of the model error,
search.nrmse: sensor bias/drift and the white-noise floor, which no model can remove, taken
out) shrinks by ≥ 80 % or what is left is below the resolution of the noise estimate; the
raw NRMSE shrink (noise left in) is printed as well.
Every library effect × N seeds at random magnitudes in its physical range, negative
controls (white and coloured noise), pairs, and out-of-library effects (sensor delay, low-pass), for
both rig kinds. Data come from the Exudyn rig, the workflow fits the fast rig (see
generators.synthetic). Prints the table; ``--csv`` writes one row per case.
Line tests (``--kinds line_test``): data from the full Exudyn pantograph model at 200 and
250 km/h over 3 spans (synthetic.write_line_experiment), the line-test library's effects
and the load cells' inertia (``sensor_inertia``, synthetic.LINE_SENSOR_EFFECTS; a single
found when named as such) (``--labels`` to choose) and white-noise controls; each case
costs a few minutes of CPU.
FE-line negative controls (group ``fe_control``): the same pantograph on the FE catenary
(synthetic.FE_LINE) with a hidden head-suspension change (``fe_head_friction``,
``fe_stiffness``) or none (``fe_none``), analysed with the lumped base model; passed when
the verdict is ``unexplained`` and the residual is span-structured
(line_problem.span_structure) — the catenary's model form dominates, no library effect
explains it.
The full FE line analysed on the reduced one (groups ``fe_single``, one effect of
:data:`FE_SINGLES` hidden, passed as ``single``; ``fe_nothing``, nothing hidden, passed as
``control``; synthetic.FE_LINE_REDUCED; ``--controls`` sets the number of ``fe_nothing``).

    python scripts/discrepancy_scores.py            # full table
    python scripts/discrepancy_scores.py --seeds 2 --kinds free_decay
    python scripts/discrepancy_scores.py --kinds line_test --seeds 3 \
        --groups single control --labels aero_uplift head_friction white
    python scripts/discrepancy_scores.py --kinds line_test --seeds 10 \
        --groups fe_control
    python scripts/discrepancy_scores.py --kinds line_test --seeds 3 --controls 10 \
        --groups fe_single fe_nothing
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from generators.synthetic import (
    BASE,
    FE_LINE,
    FE_LINE_REDUCED,
    LINE_SENSOR_EFFECTS,
    LUMPED_LINE,
    OUT_OF_LIBRARY,
    Scenario,
    write_experiment,
    write_line_experiment,
)

from panto_doe.discrepancy.effect_types import Effect
from panto_doe.discrepancy.effects import effects_for
from panto_doe.discrepancy.line_problem import line_library, outcome_structure
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.search import noise_resolution, raw_nrmse, systematic
from panto_doe.discrepancy.workflow import diagnose
from panto_doe.io import atomic_write_text
from panto_doe.model import load_parameter_set

PAIRS = {
    "free_decay": [
        ("friction", "stiffness"),
        ("viscous_damping", "preload"),
        ("end_stop", "friction"),
        ("quadratic_damping", "stiffness"),
        ("progressive_stiffness", "viscous_damping"),
    ],
    "force_displacement": [
        ("friction", "stiffness"),
        ("end_stop", "friction"),
        ("progressive_stiffness", "friction"),
        ("stiffness", "end_stop"),
        ("preload", "friction"),
    ],
}
LINE_PAIRS = [
    ("aero_uplift", "head_friction"),
    ("catenary_damping", "dropper_stiffness"),
    ("aero_uplift", "contact_wire_mass_variation"),
    ("head_friction", "catenary_damping"),
    ("dropper_stiffness", "aero_uplift"),
]
#: Effects a quasi-static force–displacement test cannot see (damping forces ∝ ż, ż|ż| at
#: mm/s are far below the force noise): expected verdict nothing_missing, a free decay
#: is the measurement that shows them.
NOT_IDENTIFIABLE = {"force_displacement": ("viscous_damping", "quadratic_damping")}
#: Columns that name one case of the table (a row of a --csv file).
KEY = ("kind", "group", "label", "seed")
#: Hidden pantograph effects of the FE-line negative controls (line-library names; none).
FE_HIDDEN = ((), ("head_friction",), ("stiffness",))
#: Effects hidden one at a time in records of the full FE line analysed on the reduced one
#: (group ``fe_single``; synthetic.FE_LINE_REDUCED): the pantograph's, the FE line's own
#: catenary effects and two of the load cells' chain.
FE_SINGLES = (
    "aero_uplift",
    "head_friction",
    "viscous_damping",
    "catenary_mass_damping",
    "contact_wire_mass",
    "contact_wire_tension",
    "sensor_inertia",
    "sensor_lowpass",
)
#: The line each group's records are generated on and analysed with.
LINE_OF_GROUP = {"fe_control": FE_LINE, "fe_single": FE_LINE_REDUCED, "fe_nothing": FE_LINE_REDUCED}


def line_scenarios(
    n_seeds: int, offset: int = 0, n_controls: int | None = None
) -> list[tuple[str, str, Scenario]]:
    """Line tests: every lumped-line effect and line sensor effect × seeds, white-noise
    controls and pairs, the FE-line groups (every seed shifted by ``offset``; ``n_controls``
    records with nothing hidden on the reduced FE line, default ``n_seeds``)."""
    out = []
    lumped = line_library(load_parameter_set(LUMPED_LINE.parameter_set).to_dict())
    names = [*(eff.name for eff in lumped), *LINE_SENSOR_EFFECTS]
    for i, name in enumerate(names):
        for s in range(n_seeds):
            out.append(
                ("single", name, Scenario("line_test", (name,), seed=offset + 3000 + 100 * i + s))
            )
    for s in range(n_seeds):
        out.append(("control", "white", Scenario("line_test", seed=offset + 3900 + s)))
    for s in range(n_seeds):
        a, b = LINE_PAIRS[s % len(LINE_PAIRS)]
        out.append(("pair", f"{a}+{b}", Scenario("line_test", (a, b), seed=offset + 3800 + s)))
    for i, hidden in enumerate(FE_HIDDEN):
        for s in range(n_seeds):
            sc = Scenario("line_test", hidden, seed=offset + 4000 + 100 * i + s, fe_line=True)
            out.append(("fe_control", f"fe_{'+'.join(hidden) or 'none'}", sc))
    for s in range(n_seeds if n_controls is None else n_controls):
        sc = Scenario("line_test", seed=offset + 5900 + s, fe_line=True)
        out.append(("fe_nothing", "white", sc))
    for i, name in enumerate(FE_SINGLES):
        for s in range(n_seeds):
            sc = Scenario("line_test", (name,), seed=offset + 5000 + 100 * i + s, fe_line=True)
            out.append(("fe_single", name, sc))
    return out


def rig_can_hide(eff: Effect) -> bool:
    """Whether the Exudyn rig that generates the records carries the effect: its parameters
    are fields of the rig's suspension (an effect with its own force term, like
    ``stribeck_friction``, reaches the fast rig the search fits only)."""
    fields = {f.name for f in dataclasses.fields(BASE)}
    return all(p.name in fields for p in eff.params)


def scenarios(
    kind: str, n_seeds: int, offset: int = 0, n_controls: int | None = None
) -> list[tuple[str, str, Scenario]]:
    """(group, label, scenario) for one kind; seeds are fixed so the table is reproducible,
    shifted by ``offset`` (``--seed-offset``: records never seen before)."""
    if kind == "line_test":
        return line_scenarios(n_seeds, offset, n_controls)
    out = []
    base_seed = offset + (1000 if kind == "free_decay" else 2000)
    for i, eff in enumerate(effects_for(kind)):
        if not rig_can_hide(eff):
            continue
        for s in range(n_seeds):
            out.append(
                ("single", eff.name, Scenario(kind, (eff.name,), seed=base_seed + 100 * i + s))
            )
    for s in range(n_seeds):
        out.append(("control", "white", Scenario(kind, seed=base_seed + 900 + s)))
        out.append(
            ("control", "coloured", Scenario(kind, coloured_noise=True, seed=base_seed + 950 + s))
        )
    pairs = PAIRS[kind]
    for s in range(max(2 * n_seeds, len(pairs))):
        a, b = pairs[s % len(pairs)]
        out.append(("pair", f"{a}+{b}", Scenario(kind, (a, b), seed=base_seed + 800 + s)))
    for s in range(n_seeds):
        which = OUT_OF_LIBRARY[s % 2]
        out.append(
            (
                "out_of_library",
                which,
                Scenario(kind, out_of_library=which, seed=base_seed + 700 + s),
            )
        )
    return out


#: the measurement-chain effect (discrepancy.measurement) each out-of-library sensor error
#: of synthetic.OUT_OF_LIBRARY is, now that the chain is in the library
SENSOR_CHAIN_NAME = {"sensor_delay": "sensor_delay", "low_pass": "sensor_lowpass"}


def _hidden_values(experiment: Path) -> dict[str, float]:
    """The hidden parameter values of a synthetic record (its ``.truth.yaml``: a line
    test's ``values``, a rig's ``hidden.values``)."""
    doc = yaml.safe_load(experiment.with_suffix(".truth.yaml").read_text())
    return doc["values"] if "values" in doc else doc["hidden"]["values"]


def _values_text(values: dict[str, float]) -> str:
    """Parameter values as a JSON object, six significant digits (a CSV cell)."""
    return json.dumps({k: float(f"{v:.6g}") for k, v in values.items()})


def score_case(group: str, label: str, scenario: Scenario, folder: Path) -> dict:
    """Run one case and judge it against its hidden truth.

    Line tests share the noise-free runs of ``folder/runs`` (synthetic.line_run: records
    that differ only in their noise seed are simulated once). ``gen_cpu_s`` and ``cpu_s``
    are the worker's CPU time of generating the record and of analysing it; ``fitted`` the
    best candidate's values, ``truth`` the hidden ones.
    """
    stem = f"{scenario.kind}_{group}_{label}_{scenario.seed}".replace("+", "_")
    c0 = time.process_time()
    if scenario.kind == "line_test":
        line = LINE_OF_GROUP.get(group, LUMPED_LINE)
        path = write_line_experiment(
            scenario.effects, scenario.seed, folder, folder, stem, line=line, cache=folder / "runs"
        )
    else:
        path = write_experiment(scenario, folder, folder, stem)
    exp = load_experiment(path)
    t0, c1 = time.time(), time.process_time()
    case, outcome = diagnose(exp)
    cpu_s = time.process_time() - c1
    chosen = outcome.chosen if outcome.verdict == "explained" else None
    named = chosen.name if chosen else None
    gap_after = chosen.gap_after if chosen else outcome.gap_before
    after = chosen.result if chosen else outcome.null
    shrink = 1.0 - gap_after / max(outcome.gap_before, 1e-300)
    raw_shrink = 1.0 - raw_nrmse(case.problem, after) / raw_nrmse(case.problem, outcome.null)
    structure = (
        outcome_structure(exp, case.problem, outcome) if scenario.kind == "line_test" else None
    )
    if group == "single" and label in NOT_IDENTIFIABLE.get(scenario.kind, ()):
        ok = outcome.verdict == "nothing_missing"
    elif group in ("single", "fe_single"):
        resolved = systematic(case.problem, after) <= noise_resolution(case.problem.y.size) * float(
            np.sqrt(np.mean(case.problem.sigma**2))
        )
        ok = named == label and (shrink >= 0.8 or resolved)
    elif group in ("control", "fe_nothing"):
        ok = outcome.verdict == "nothing_missing"
    elif group == "fe_control":
        ok = outcome.verdict == "unexplained" and structure.structured
    elif group == "pair":
        ok = named is not None and set(named.split("+")) == set(label.split("+"))
    else:  # hidden in the sensor: not explained, or named as the chain effect it is
        ok = outcome.verdict != "explained" or named == SENSOR_CHAIN_NAME.get(label)
    best = outcome.chosen
    return {
        "kind": scenario.kind,
        "group": group,
        "label": label,
        "seed": scenario.seed,
        "verdict": outcome.verdict,
        "named": named,
        "ok": ok,
        "best": best.name if best else None,
        "best_delta_bic": best.delta_bic if best else np.nan,
        "fitted": _values_text(best.result.values) if best else "",
        "truth": _values_text(_hidden_values(path)),
        "closure": outcome.systematic_closure,
        "span_p": structure.p_value if structure else np.nan,
        "span_share": structure.share if structure else np.nan,
        "gap_before": outcome.gap_before,
        "gap_after": gap_after,
        "shrink": shrink,
        "raw_shrink": raw_shrink,
        "wall_s": time.time() - t0,
        "gen_cpu_s": c1 - c0,
        "cpu_s": cpu_s,
    }


def summarise(rows: pd.DataFrame) -> pd.DataFrame:
    """Success share per kind, group and label; shrinks are medians over the cases in which
    an effect was named (with nothing named there is no gap to shrink)."""
    rows = rows.copy()
    unnamed = rows["named"].isna()
    rows.loc[unnamed, ["shrink", "raw_shrink"]] = np.nan
    g = rows.groupby(["kind", "group", "label"], sort=False)
    return pd.DataFrame(
        {
            "n": g.size(),
            "success_%": 100 * g["ok"].mean(),
            "median_shrink_%": 100 * g["shrink"].median(),
            "min_shrink_%": 100 * g["shrink"].min(),
            "median_raw_shrink_%": 100 * g["raw_shrink"].median(),
            "verdicts": g["verdict"].agg(
                lambda v: ", ".join(f"{k}:{n}" for k, n in v.value_counts().items())
            ),
        }
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--controls", type=int, default=None, help="fe_nothing records (default: --seeds)"
    )
    parser.add_argument("--kinds", nargs="+", default=["free_decay", "force_displacement"])
    parser.add_argument("--csv", type=Path, default=None)
    parser.add_argument("--jobs", type=int, default=1, help="worker processes")
    parser.add_argument("--labels", nargs="+", default=None, help="only these labels")
    parser.add_argument(
        "--skip-first",
        type=int,
        default=0,
        help="skip the first K seeds of every label (extend a run that did them)",
    )
    parser.add_argument(
        "--done",
        nargs="+",
        type=Path,
        default=(),
        help="skip the cases that have a row in these earlier --csv files (same kind, group, "
        "label and seed)",
    )
    parser.add_argument(
        "--merge",
        nargs="+",
        type=Path,
        default=None,
        help="print the table of earlier --csv files (a later file's row replaces an earlier "
        "row of the same kind, group, label and seed)",
    )
    parser.add_argument(
        "--groups", nargs="+", default=["single", "control", "pair", "out_of_library"]
    )
    parser.add_argument(
        "--seed-offset", type=int, default=0, help="shift every seed (fresh records)"
    )
    parser.add_argument(
        "--resume", action="store_true", help="keep the rows of --csv, run only the cases missing"
    )
    args = parser.parse_args(argv)
    if args.merge:
        merged = pd.concat([pd.read_csv(p) for p in args.merge])
        merged = merged.drop_duplicates(list(KEY), keep="last")
        print_table(merged)
        return
    kept = args.resume and args.csv is not None and args.csv.exists()
    rows = pd.read_csv(args.csv).to_dict("records") if kept else []
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(args.jobs) as pool:
        cases = [
            c
            for kind in args.kinds
            for c in scenarios(kind, args.seeds, args.seed_offset, args.controls)
            if c[0] in args.groups and (args.labels is None or c[1] in args.labels)
        ]
        # seed-major order, so a run stopped early has covered every label evenly
        index: dict[tuple[str, str], int] = {}
        ordered = []
        for c in cases:
            index[c[:2]] = index.get(c[:2], -1) + 1
            if index[c[:2]] >= args.skip_first:
                ordered.append((index[c[:2]], c))
        cases = [c for _, c in sorted(ordered, key=lambda item: item[0])]
        done = {tuple(r) for p in args.done for r in pd.read_csv(p)[list(KEY)].to_numpy()}
        done |= {tuple(r[k] for k in KEY) for r in rows}
        cases = [c for c in cases if (c[2].kind, c[0], c[1], c[2].seed) not in done]
        futures = [pool.submit(score_case, g, label, sc, Path(tmp)) for g, label, sc in cases]
        for future in as_completed(futures):  # as each finishes, not in submission order
            row = future.result()
            rows.append(row)
            if args.csv:  # after every case, so a long run that stops keeps what it did
                atomic_write_text(args.csv, pd.DataFrame(rows).to_csv(index=False))
            print(
                f"{row['kind']:18s} {row['group']:15s} {row['label']:40s} seed {row['seed']}: "
                f"{row['verdict']:15s} named={row['named']} ok={row['ok']} "
                f"shrink={row['shrink']:.2f} raw_shrink={row['raw_shrink']:.2f} "
                f"({row['wall_s']:.1f} s)",
                flush=True,
            )
    print_table(pd.DataFrame(rows))


def print_table(table: pd.DataFrame) -> None:
    """Print the per-label summary and the success share per kind and group."""
    pd.set_option("display.width", 200)
    pd.set_option("display.max_colwidth", 60)
    groups = [
        "single",
        "control",
        "pair",
        "out_of_library",
        "fe_control",
        "fe_single",
        "fe_nothing",
    ]
    kinds = list(dict.fromkeys(table["kind"]))  # as they come; merged files keep their order
    table = table.sort_values(
        ["kind", "group"],
        key=lambda col: col.map(
            {k: i for i, k in enumerate(kinds if col.name == "kind" else groups)}
        ),
        kind="stable",
    )
    print()
    print(summarise(table).to_string(float_format=lambda x: f"{x:.0f}"))
    by_group = table.groupby(["kind", "group"])["ok"].mean() * 100
    print()
    print(by_group.to_string(float_format=lambda x: f"{x:.0f} %"))


if __name__ == "__main__":
    main()
