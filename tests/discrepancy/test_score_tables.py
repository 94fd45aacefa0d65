"""The score tables: made by one command from the CSVs, fresh seeds unseen, rows reproducible.

``scripts/score_tables.py`` runs every table's script and renders
``data/experiments/discrepancy_score_table.txt`` from the CSVs it wrote
(``data/experiments/discrepancy_scores/``).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"


def _script(name: str):
    if str(SCRIPTS) not in sys.path:
        sys.path.insert(0, str(SCRIPTS))
    return importlib.import_module(name)


def _development_seeds() -> set[tuple[str, int]]:
    """(kind, seed) of every row of the CSVs recorded before the fresh runs (the ones the
    decision rules were written against): rigs and line tests by kind, driven as
    ``driven``."""
    seen = set()
    for path in (ROOT / "data/experiments/discrepancy_scores").glob("*.csv"):
        if path.name.startswith("fresh_"):
            continue
        rows = pd.read_csv(path)
        if "seed" not in rows:
            continue  # sensor_scores records: seeded by index (0-9), see the test below
        kinds = rows["kind"] if "kind" in rows else pd.Series(["driven"] * len(rows))
        seen |= {(str(k), int(s)) for k, s in zip(kinds, rows["seed"], strict=True)}
    return seen


def test_fresh_seeds_were_never_used_in_development() -> None:
    """Every seed a ``--fresh`` run draws, in every table at its full size, is absent from
    every recorded CSV: the fresh score is on records the rules never saw."""
    tables, scores, driven = (
        _script("score_tables"),
        _script("discrepancy_scores"),
        _script("driven_scores"),
    )
    offset = tables.FRESH_SEED_OFFSET
    fresh = {
        (sc.kind, sc.seed)
        for kind in ("force_displacement", "free_decay", "line_test")
        for _, _, sc in scores.scenarios(kind, 10, offset)
    }
    args = argparse.Namespace(
        effects=",".join(driven.EFFECTS), seeds=10, controls=20, method="output_error",
        fs=500.0, seed_offset=offset,
    )  # fmt: skip
    fresh |= {("driven", seed) for _, seed, _, _ in driven._cases(args)}
    seen = _development_seeds()
    kinds = {"force_displacement", "free_decay", "line_test", "driven"}
    assert {kind for kind, _ in seen} == kinds  # every recorded table was read
    assert not fresh & seen
    # sensor_scores draws from default_rng([17, seed + offset, index]); development used
    # seeds 0-9 (record names end in the seed)
    assert offset > 9


def test_table_file_is_the_rendering_of_the_csvs() -> None:
    """The table file is what ``score_tables.py render`` makes of the CSVs and the commands
    recorded beside them: no row is typed in by hand."""
    tables = _script("score_tables")
    assert tables.TABLE_FILE.read_text(encoding="utf-8") == tables.render()


def test_table_file_holds_results_and_commands_only() -> None:
    """No commit hashes or dates in the table file, and every table rerun names the command
    that made its rows."""
    tables = _script("score_tables")
    text = tables.TABLE_FILE.read_text(encoding="utf-8")
    hashes = re.findall(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b", text)
    assert not hashes
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", text)
    sections = text.split("\n## ")[1:]
    assert len(sections) == len(tables.TABLES)
    for name, section in zip(tables.TABLES, sections, strict=True):
        assert section.startswith(f"{name}\n# records: ")
        assert f"python scripts/score_tables.py run --tables {name}" in section


@pytest.mark.slow
def test_rerun_of_force_displacement_rows_matches_the_table(tmp_path: Path) -> None:
    """Two rows of the regenerated force-displacement table — friction (named) and viscous
    damping (which a quasi-static test cannot see: nothing_missing) — come out the same
    when rerun: the table is the current code's."""
    scores, tables = _script("discrepancy_scores"), _script("score_tables")
    rows = pd.read_csv(tables.csv_path("rig_force_displacement", False))
    cases = {(g, label, sc.seed): sc for g, label, sc in scores.scenarios("force_displacement", 10)}
    for label, verdict in (("friction", "explained"), ("viscous_damping", "nothing_missing")):
        row = rows[rows["label"] == label].sort_values("seed").iloc[0]
        assert row["verdict"] == verdict  # the table's row is the case this test means
        key = (row["group"], label, int(row["seed"]))
        again = scores.score_case(*key[:2], cases[key], tmp_path)
        assert again["verdict"] == verdict
        assert again["named"] == (None if pd.isna(row["named"]) else row["named"])
        assert again["ok"] == bool(row["ok"])
        # 1e-6: the same records and fits on the same code; the fits stop at their
        # tolerance, so only a different BLAS could move the last digits
        assert again["shrink"] == pytest.approx(row["shrink"], abs=1e-6, nan_ok=True)
