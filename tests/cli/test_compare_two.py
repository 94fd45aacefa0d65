"""``panto-doe compare A B``: two results folders side by side (the tiny 2^2 study on the
model as given and with a stiffer head suspension)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, main

TINY = Path(__file__).parent / "data" / "tiny_2x2.yaml"
# two runs of the tiny study (8 simulations and their worker start-ups): ~50 s on the loaded
# two-core machine
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    base = tmp_path_factory.mktemp("two")
    plain, stiff = base / "plain", base / "stiff"
    assert main(["run", str(TINY), "--out", str(plain), "-q"]) == EXIT_OK
    change = ["--set", "head_suspension.stiffness_N_per_m=3000"]
    assert main(["run", str(TINY), "--out", str(stiff), "-q", *change]) == EXIT_OK
    return plain, stiff


def test_two_folders_side_by_side(two_runs: tuple[Path, Path], tmp_path: Path) -> None:
    plain, stiff = two_runs
    out = tmp_path / "cmp"
    code, printed, err = run_cli(["compare", str(plain), f"K3000={stiff}", "--out", str(out)])
    assert code == EXIT_OK, err
    summary = json.loads((out / "side_by_side.json").read_text(encoding="utf-8"))
    assert summary["labels"] == ["plain", "K3000"]
    assert summary["same_design_points"]
    item = summary["sum_std_N"]
    # recomputed here from each folder's own files
    mine = [pd.read_csv(f / "effects.csv").set_index("term")["effect"] for f in (plain, stiff)]
    flips = sorted(t for t in mine[0].index if np.sign(mine[0][t]) != np.sign(mine[1][t]))
    assert sorted(item["sign_flips"]) == flips
    runs = [pd.read_csv(f / "runs.csv").sort_values("std_order")["sum_std_N"] for f in two_runs]
    r = float(np.corrcoef(runs[0], runs[1])[0, 1])
    assert item["per_run"]["pearson_r"] == pytest.approx(r, rel=1e-12)  # same arithmetic
    assert item["mean"]["K3000"] == pytest.approx(float(runs[1].mean()), rel=1e-12)
    effects = pd.read_csv(out / "side_by_side_effects.csv")
    assert {"plain_effect", "plain_verdict", "K3000_effect", "K3000_verdict"} <= set(effects)
    active = [set(json.loads((f / "verdict.json").read_text())["active"]) for f in two_runs]
    first = effects[effects["response"] == "sum_std_N"]
    expected = [(t in active[0]) == (t in active[1]) for t in first["term"]]
    assert first["same_verdict"].tolist() == expected  # active by each study's own rule
    assert set(pd.read_csv(out / "side_by_side_anova.csv")["response"]) == {
        "sum_std_N",
        "total.std_N",
    }
    page = (out / "report.html").read_text(encoding="utf-8")
    for text in ("plain beside K3000", "Key numbers", "where they differ", "ANOVA"):
        assert text in page, text
    assert "sum_std_N: mean plain" in printed
    assert "Table 3" not in page  # not Table 3 studies: no seed section


def test_one_folder_that_is_not_table3_is_refused(two_runs: tuple[Path, Path]) -> None:
    code, _, err = run_cli(["compare", str(two_runs[0]), "--out", "o"])
    assert code == EXIT_BAD_INPUT
    assert "16 runs" in err


def test_labels_must_differ(two_runs: tuple[Path, Path]) -> None:
    code, _, err = run_cli(["compare", f"a={two_runs[0]}", f"a={two_runs[1]}", "--out", "o"])
    assert code == EXIT_BAD_INPUT
    assert "distinct labels" in err
