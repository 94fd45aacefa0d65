"""The coverage tables of the 95 % intervals (scripts/interval_coverage.py) and their docs.

Guarded: each recorded row is what its numbers say (covered ⇔ lo ≤ true ≤ hi, the width
over the true value), the tables in docs/discrepancy.md are those the script prints from
the recorded CSVs, and (slow) a few records rerun give the recorded intervals.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCORES = ROOT / "data" / "experiments" / "discrepancy_scores"
#: the recorded coverage tables (the docs' commands write them)
TABLES = {
    "driven": SCORES / "interval_coverage_output_error_50Hz.csv",
    "free_decay": SCORES / "interval_coverage_free_decay.csv",
}
#: the driven table at 38 sub-steps (the integrator's bias removed), with the force noisy
#: and exact: the docs quote their summary lines
SUMMARIES = {
    "substeps38": SCORES / "driven_coverage_substeps38.csv",
    "substeps38_exact_force": SCORES / "driven_coverage_substeps38_exact_force.csv",
}


def _script():
    path = ROOT / "scripts" / "interval_coverage.py"
    spec = importlib.util.spec_from_file_location("interval_coverage", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _checked(path: Path) -> pd.DataFrame:
    return pd.read_csv(path).dropna(subset=["parameter"])


@pytest.mark.parametrize("path", [*TABLES.values(), *SUMMARIES.values()], ids=lambda p: p.stem)
def test_recorded_rows_say_what_their_numbers_say(path: Path) -> None:
    rows = _checked(path)
    inside = (rows["lo"] <= rows["true"]) & (rows["true"] <= rows["hi"])
    assert (rows["covered"] == inside.astype(int)).all()
    width = (rows["hi"] - rows["lo"]) / rows["true"].abs()
    np.testing.assert_allclose(rows["relative_width"], width, rtol=1e-9)  # as written


@pytest.mark.parametrize("name", sorted(TABLES))
def test_the_docs_tables_are_the_recorded_ones(name: str) -> None:
    """Every line the script prints for a CSV (``--merge``) stands in docs/discrepancy.md."""
    text = (ROOT / "docs" / "discrepancy.md").read_text(encoding="utf-8")
    rows = pd.read_csv(TABLES[name]).to_dict("records")
    lines = [line for line in _script().table(rows).splitlines() if line.strip()]
    missing = [line for line in lines if line.strip() not in text]
    assert not missing, missing


@pytest.mark.parametrize("name", sorted(SUMMARIES))
def test_the_docs_summaries_are_the_recorded_ones(name: str) -> None:
    """The coverage totals the script prints for these CSVs stand in docs/discrepancy.md."""
    text = (ROOT / "docs" / "discrepancy.md").read_text(encoding="utf-8")
    rows = pd.read_csv(SUMMARIES[name]).to_dict("records")
    lines = [line for line in _script().table(rows).splitlines() if line.startswith(("all", "eff"))]
    assert lines and all(line in text for line in lines), lines


# one cheap record of each kind (a few CPU seconds each): the driven generator's stiffness
# cell and the rig generator's viscous-damping cell
RERUN = [("driven", "stiffness", 7200), ("free_decay", "viscous_damping", 8100)]


@pytest.mark.slow
@pytest.mark.parametrize(("kind", "effect", "seed"), RERUN)
def test_records_rerun_give_the_recorded_intervals(kind: str, effect: str, seed: int) -> None:
    module = _script()
    recorded = _checked(TABLES[kind])
    recorded = recorded[(recorded["hidden"] == effect) & (recorded["seed"] == seed)]
    assert len(recorded) > 0
    case = module.Case(kind, effect, seed)
    rows = {r["parameter"]: r for r in module.run_case(case)}
    for want in recorded.itertuples():
        got = rows[want.parameter]
        width = want.hi - want.lo
        # a thousandth of the interval's width: the fit's stopping tolerance and the
        # summation order, far inside what could move the truth across an end
        assert got["lo"] == pytest.approx(want.lo, abs=1e-3 * width)
        assert got["hi"] == pytest.approx(want.hi, abs=1e-3 * width)
        assert got["covered"] == want.covered
