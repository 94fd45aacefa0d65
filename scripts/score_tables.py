"""Every score table of the discrepancy workflow, run from the current code by one command.

    python scripts/score_tables.py run                       # every table, its own seeds
    python scripts/score_tables.py run --fresh               # the same on fresh seeds
    python scripts/score_tables.py run --tables rig_force_displacement --fresh
    python scripts/score_tables.py run --tables driven_output_error_500Hz --fresh \
        --seeds 2 --controls 2                               # a subset (costly tables)
    python scripts/score_tables.py render                    # the table file from the CSVs

``run`` runs each table's script (``discrepancy_scores.py``, ``driven_scores.py``,
``sensor_scores.py``) on this checkout and writes one CSV per table and seed set to
``data/experiments/discrepancy_scores/``: ``current_<table>.csv`` on the table's own seeds,
``fresh_<table>.csv`` on seeds shifted by :data:`FRESH_SEED_OFFSET`, which no development
run used (tests/discrepancy/test_score_tables.py checks them against every recorded CSV):
the decision rules of ``discrepancy/search.py`` and ``plausibility.py`` were written while
particular seeds of the tables failed, so their score on records never seen is the honest
one. The command of each CSV is recorded in ``tables.yaml`` beside them. ``render`` writes
``data/experiments/discrepancy_score_table.txt``: every table from its CSVs with its
command, whether its records come from the project's own model or from an independent
generator, and the fresh seeds' score beside the table seeds'. A table not rerun shows the
rows recorded in ``recorded:`` (:data:`TABLES`), marked as such.
"""

from __future__ import annotations

import argparse
import contextlib
import fcntl
import importlib
import io
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import yaml

from panto_doe.doe.executors.sandbox import SINGLE_THREADED_BLAS
from panto_doe.io import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]
SCORES = ROOT / "data" / "experiments" / "discrepancy_scores"
TABLE_FILE = ROOT / "data" / "experiments" / "discrepancy_score_table.txt"
MANIFEST = SCORES / "tables.yaml"
#: added to every seed of a fresh run; development runs used seeds below 10 000
FRESH_SEED_OFFSET = 100_000
MODEL = "model (records from the project's own Exudyn model: not independent of the fit)"
INDEPENDENT = "independent generator ({})"


@dataclass(frozen=True)
class Table:
    """One score table: the script that scores it, its options, where its records come from.

    ``recorded``: the CSVs of earlier runs, shown (marked) while the table is not rerun.
    """

    script: str
    options: tuple[str, ...]
    generator: str
    recorded: tuple[str, ...] = ()


TABLES = {
    "rig_force_displacement": Table(
        "discrepancy_scores.py", ("--kinds", "force_displacement", "--seeds", "10"), MODEL,
        ("force_displacement.csv",),
    ),
    "rig_free_decay": Table(
        "discrepancy_scores.py", ("--kinds", "free_decay", "--seeds", "10"), MODEL,
        ("free_decay_singles.csv", "free_decay_out_of_library.csv",
         "free_decay_controls_pairs.csv", "free_decay_white_controls.csv"),
    ),
    "line_test": Table(
        "discrepancy_scores.py",
        ("--kinds", "line_test", "--seeds", "10", "--groups", "single", "control", "pair"),
        MODEL,
        ("line_test_singles_seeds_0_2.csv", "line_test_singles_seeds_3_9.csv",
         "line_test_controls_pairs.csv", "line_test_sensor_inertia.csv"),
    ),
    "line_test_fe_control": Table(
        "discrepancy_scores.py", ("--kinds", "line_test", "--seeds", "10", "--groups",
                                  "fe_control"), MODEL, ("line_test_fe_controls.csv",),
    ),
    "line_test_fe_reduced": Table(
        "discrepancy_scores.py",
        ("--kinds", "line_test", "--seeds", "3", "--controls", "10", "--groups", "fe_single",
         "fe_nothing"),
        MODEL,
    ),
    "driven_inverse_dynamics": Table(
        "driven_scores.py", ("--method", "inverse_dynamics", "--seeds", "10", "--controls", "20"),
        INDEPENDENT.format("scripts/generators/driven_generator.py"),
        ("driven_inverse_dynamics.csv",),
    ),
    "driven_output_error_50Hz": Table(
        "driven_scores.py",
        ("--method", "output_error", "--fs", "50", "--seeds", "10", "--controls", "20"),
        INDEPENDENT.format("scripts/generators/driven_generator.py"),
        ("driven_output_error_50Hz.csv",),
    ),
    "driven_output_error_500Hz": Table(
        "driven_scores.py",
        ("--method", "output_error", "--fs", "500", "--seeds", "10", "--controls", "20"),
        INDEPENDENT.format("scripts/generators/driven_generator.py"),
        ("driven_output_error_500Hz_preload_controls.csv", "driven_output_error_500Hz_others.csv"),
    ),
    "sensor_free_decay": Table(
        "sensor_scores.py", ("--seeds", "10"),
        INDEPENDENT.format("scripts/generators/rig_generator.py"), ("sensor_free_decay.csv",),
    ),
}  # fmt: skip


def csv_path(name: str, fresh: bool) -> Path:
    """Where ``run`` writes a table's rows."""
    return SCORES / f"{'fresh' if fresh else 'current'}_{name}.csv"


def _options(table: Table, seeds: int | None, controls: int | None) -> list[str]:
    """The table's options with ``--seeds`` / ``--controls`` replaced when given."""
    out, given = list(table.options), {"--seeds": seeds, "--controls": controls}
    for flag, value in given.items():
        if value is None:
            continue
        if flag in out:
            out[out.index(flag) + 1] = str(value)
        elif flag == "--seeds" or table.script == "driven_scores.py":
            out += [flag, str(value)]
    return out


def _python(script: str, *args: str) -> list[str]:
    return [sys.executable, str(ROOT / "scripts" / script), *args]


def command_line(name: str, fresh: bool, seeds: int | None, controls: int | None) -> str:
    """The ``run`` command that makes one table's CSV."""
    words = ["python scripts/score_tables.py run --tables", name]
    words += ["--fresh"] * fresh + [f"--seeds {seeds}"] * (seeds is not None)
    return " ".join(words + [f"--controls {controls}"] * (controls is not None))


def run_table(
    name: str, fresh: bool, seeds: int | None, controls: int | None, jobs: int, resume: bool
) -> None:
    """Run one table's cases on this checkout (``resume``: keep the rows its CSV has), one
    BLAS thread a process, as the DOE workers have: the reduced FE line's 4 × 4 matrix
    exponentials (one per mode and run) otherwise wake a thread pool per call."""
    table, out = TABLES[name], csv_path(name, fresh)
    offset = ["--seed-offset", str(FRESH_SEED_OFFSET)] if fresh else []
    resumable = resume and out.exists() and table.script != "sensor_scores.py"
    env = {**os.environ, **SINGLE_THREADED_BLAS}
    options = _options(table, seeds, controls) + ["--resume"] * resumable
    if table.script == "sensor_scores.py":
        with tempfile.TemporaryDirectory() as records:
            subprocess.run(_python(table.script, "generate", "--out", records, *options,
                                   *offset), check=True, env=env)  # fmt: skip
            subprocess.run(_python(table.script, "analyse", records, "--csv", str(out),
                                   "--workers", str(jobs)), check=True, env=env)  # fmt: skip
    else:
        flags = (
            ("--csv", "--jobs")
            if table.script == "discrepancy_scores.py"
            else ("--out", "--workers")
        )
        subprocess.run(
            _python(table.script, *options, *offset, flags[0], str(out), flags[1], str(jobs)),
            check=True,
            env=env,
        )


def _script(name: str):
    """One of the table scripts, imported as a module."""
    if str(ROOT / "scripts") not in sys.path:
        sys.path.insert(0, str(ROOT / "scripts"))
    return importlib.import_module(name.removesuffix(".py"))


def _rendered(table: Table, csvs: list[Path]) -> str:
    """The table script's own rendering of its CSVs (what its ``--merge``/``table`` prints)."""
    paths = [str(p) for p in csvs]
    argv = ["table", *paths] if table.script == "sensor_scores.py" else ["--merge", *paths]
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        _script(table.script).main(argv)
    return text.getvalue().strip("\n").rstrip().replace(str(ROOT) + "/", "")


#: columns naming one case in each script's CSVs (a later file's row replaces an earlier)
CASE_KEYS = {
    "discrepancy_scores.py": ["kind", "group", "label", "seed"],
    "driven_scores.py": ["hidden", "seed"],
    "sensor_scores.py": ["stem"],
}


def score(table: Table, csvs: list[Path]) -> dict[str, tuple[int, int]]:
    """(passed, cases) per group of the rows of ``csvs`` (each script's own pass rule)."""
    rows = pd.concat([pd.read_csv(p, keep_default_na=False) for p in csvs])
    rows = rows.drop_duplicates(CASE_KEYS[table.script], keep="last")
    if table.script == "driven_scores.py":
        group = rows["hidden"].where(rows["hidden"] == "control", "single")
        ok = rows["correct"].astype(int) == 1
    elif table.script == "sensor_scores.py":
        group, ok = rows["group"], rows.apply(_script(table.script)._passes, axis=1)
    else:
        group, ok = rows["group"], rows["ok"].astype(str) == "True"
    return {g: (int(ok[group == g].sum()), int((group == g).sum())) for g in dict.fromkeys(group)}


def _beside(table: Table, old_csvs: list[Path], fresh: Path) -> str:
    """The fresh seeds' score beside the table seeds' score, per group."""
    old, new = score(table, old_csvs), score(table, [fresh])
    lines = ["# passed/cases by group: table seeds | fresh seeds"]
    for group in dict.fromkeys([*old, *new]):
        a, b = old.get(group, (0, 0)), new.get(group, (0, 0))
        lines.append(f"#   {group}: {a[0]}/{a[1]} | {b[0]}/{b[1]}")
    return "\n".join(lines)


def render() -> str:
    """The whole table file: each table's rows with the command that produced them."""
    commands = yaml.safe_load(MANIFEST.read_text()) if MANIFEST.exists() else {}
    parts = [
        "# Score tables of the discrepancy workflow: python scripts/score_tables.py render",
        "# (rows: data/experiments/discrepancy_scores/; each section names its command)",
    ]
    for name, table in TABLES.items():
        parts.append(f"\n## {name}\n# records: {table.generator}")
        current, fresh = csv_path(name, False), csv_path(name, True)
        if current.name in commands and current.exists():
            table_csvs = [current]
            parts += [f"#   {commands[current.name]}", _rendered(table, table_csvs)]
        elif table.recorded:
            table_csvs = [SCORES / f for f in table.recorded]
            rerun, files = command_line(name, False, None, None), [p.name for p in table_csvs]
            parts.append(f"# NOT RERUN ({rerun}): the rows recorded in {', '.join(files)}")
            parts.append(_rendered(table, table_csvs))
        else:
            parts.append(f"# NOT RUN ({command_line(name, False, None, None)}): no rows yet")
            continue
        if fresh.name in commands and fresh.exists():
            parts += [f"# fresh seeds:\n#   {commands[fresh.name]}", _rendered(table, [fresh])]
            parts.append(_beside(table, table_csvs, fresh))
    return "\n".join(parts) + "\n"


def record(csv_name: str, command: str) -> None:
    """Note the command that makes ``csv_name`` in the manifest (locked: runs may overlap)."""
    folder = os.open(SCORES, os.O_RDONLY)  # the folder is the lock: no file left behind
    try:
        fcntl.flock(folder, fcntl.LOCK_EX)
        commands = yaml.safe_load(MANIFEST.read_text()) if MANIFEST.exists() else {}
        atomic_write_text(MANIFEST, yaml.safe_dump({**commands, csv_name: command}, sort_keys=True))
    finally:
        os.close(folder)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="step", required=True)
    r = sub.add_parser("run")
    r.add_argument("--tables", nargs="+", choices=list(TABLES), default=list(TABLES))
    r.add_argument("--fresh", action="store_true", help=f"seeds + {FRESH_SEED_OFFSET}")
    r.add_argument("--seeds", type=int, default=None, help="seeds a cell (default: the table's)")
    r.add_argument("--controls", type=int, default=None, help="controls (driven tables)")
    r.add_argument("--jobs", type=int, default=1)
    r.add_argument("--resume", action="store_true", help="keep the rows a CSV has (rigs, driven)")
    sub.add_parser("render")
    args = parser.parse_args()
    if args.step == "render":
        atomic_write_text(TABLE_FILE, render())
        return
    for name in args.tables:
        # recorded first: a run stopped early leaves its rows with the command that made them
        record(
            csv_path(name, args.fresh).name,
            command_line(name, args.fresh, args.seeds, args.controls),
        )
        run_table(name, args.fresh, args.seeds, args.controls, args.jobs, args.resume)
    atomic_write_text(TABLE_FILE, render())


if __name__ == "__main__":
    main()
