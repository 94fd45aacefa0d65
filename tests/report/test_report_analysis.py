"""The report's analysis sections on results folders filled with known responses (no
simulation): verdicts, the Table 3 per-run agreement, the canonical analysis of a CCD,
strict JSON everywhere, the terminal's key line."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from panto_doe.report import build_report, key_line
from panto_doe.report.reference import (
    TABLE3_VALUES_N,
    compare_effects,
    compare_runs,
    printed_differs,
    run_agreement,
    typo_note,
)
from panto_doe.results_folder import CRITERIA_FILE
from panto_doe.study import design, validate
from panto_doe.study.analysis import analyse
from panto_doe.study.criteria import write_criteria
from panto_doe.study.side_by_side import _agreement as side_by_side_agreement

STUDIES = Path(__file__).parents[2] / "studies"


def strict_load(path: Path) -> object:
    def refuse(token: str) -> None:
        raise ValueError(f"{path}: non-JSON constant {token}")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=refuse)


def fill(study: str, out: Path, response) -> Path:
    """Design the shipped study into ``out``, write runs.csv with ``response(design)``."""
    folder = design(STUDIES / f"{study}.yaml", out)
    runs = pd.read_csv(folder / "design.csv").sort_values("std_order")
    runs["sum_std_N"] = response(runs)
    runs["total.mean_N"] = 100.0 + runs["sum_std_N"]
    runs["total.std_N"] = runs["sum_std_N"] / 2.0
    runs["total.stat_min_N"] = runs["total.mean_N"] - 3 * runs["total.std_N"]
    runs["status"] = "ok"
    runs.to_csv(folder / "runs.csv", index=False)
    write_criteria(folder, runs)  # as the pipeline does beside the run table
    loaded, table = validate(STUDIES / f"{study}.yaml")
    analyse(loaded, folder, runs, table)
    build_report(folder)
    return folder


@pytest.fixture(scope="module")
def seed_folder(tmp_path_factory) -> Path:
    values = np.asarray(TABLE3_VALUES_N, dtype=float)
    return fill("larsson_drugge_table3", tmp_path_factory.mktemp("t3") / "r", lambda r: values)


def test_table3_per_run_agreement_is_written(seed_folder: Path) -> None:
    agreement = strict_load(seed_folder / "table3_agreement.json")
    assert agreement["pearson_r"] == pytest.approx(1.0)  # the paper against itself
    assert agreement["rmse_N"] == pytest.approx(0.0)
    runs = pd.read_csv(seed_folder / "table3_runs.csv")
    assert runs["seed_N"].tolist() == list(map(float, TABLE3_VALUES_N))
    assert (seed_folder / "figures" / "table3_runs.png").stat().st_size > 1000
    text = (seed_folder / "report.html").read_text()
    assert "Pearson r = 1" in text
    assert "C:S: printed +4 N, from its values -3.75 N" in text


def test_run_agreement_on_three_runs_known_by_hand() -> None:
    """Paper (1, 2, 3) against model (1, 3, 2): centred (−1, 0, 1)·(−1, 1, 0) = 1 over a
    variance sum of 2 each, so r = ρ = 1/2; RMSE = √((0 + 1 + 1)/3)."""
    table = pd.DataFrame({"seed_N": [1.0, 2.0, 3.0], "model_N": [1.0, 3.0, 2.0]})
    agreement = run_agreement(table)
    # rel 1e-12: closed forms; only float rounding is left
    assert agreement["pearson_r"] == pytest.approx(0.5, rel=1e-12)
    assert agreement["spearman_rho"] == pytest.approx(0.5, rel=1e-12)
    assert agreement["rmse_N"] == pytest.approx(math.sqrt(2.0 / 3.0), rel=1e-12)
    assert (agreement["mean_seed_N"], agreement["mean_model_N"]) == (2.0, 2.0)


def test_side_by_side_agreement_on_the_same_three_runs() -> None:
    """``compare A B``'s per design point r, ρ, RMSE: the same hand case (a non-finite pair
    is left out)."""
    runs = pd.DataFrame({"a": [1.0, 2.0, 3.0, np.nan], "b": [1.0, 3.0, 2.0, 5.0]})
    agreement = side_by_side_agreement(runs, "a", "b")
    # rel 1e-12: closed forms; only float rounding is left
    assert agreement["pearson_r"] == pytest.approx(0.5, rel=1e-12)
    assert agreement["spearman_rho"] == pytest.approx(0.5, rel=1e-12)
    assert agreement["rmse"] == pytest.approx(math.sqrt(2.0 / 3.0), rel=1e-12)
    assert agreement["n_runs"] == 3


#: Table 3 with ±4 N on standard orders 2 and 10 (both 17 N in the paper): the change has
#: mean 0 and is orthogonal to the paper's deviations from its mean, so the RMSE is
#: √(2·4²/16) = √2 N and r = σ_paper / √(σ_paper² + 2) (σ² population, of the 16 values).
OFF_BY_4_N = [v + {2: 4.0, 10: -4.0}.get(i, 0.0) for i, v in enumerate(TABLE3_VALUES_N, 1)]


@pytest.fixture(scope="module")
def off_folder(tmp_path_factory) -> Path:
    values = np.asarray(OFF_BY_4_N)
    return fill("larsson_drugge_table3", tmp_path_factory.mktemp("off") / "r", lambda r: values)


def test_table3_agreement_of_a_study_off_the_paper(off_folder: Path) -> None:
    agreement = strict_load(off_folder / "table3_agreement.json")
    var_paper = float(np.var(np.asarray(TABLE3_VALUES_N, dtype=float)))
    r = math.sqrt(var_paper / (var_paper + 2.0))
    # rel 1e-12: closed forms; only float rounding is left
    assert agreement["pearson_r"] == pytest.approx(r, rel=1e-12)
    assert agreement["rmse_N"] == pytest.approx(math.sqrt(2.0), rel=1e-12)
    assert agreement["mean_model_N"] == pytest.approx(agreement["mean_seed_N"], rel=1e-12)
    text = (off_folder / "report.html").read_text()
    assert f"Pearson r = {r:.3g}" in text and "RMSE = 1.41 N" in text


def test_seed_typo_is_found_from_its_own_values() -> None:
    effects = pd.DataFrame({"term": ["C"], "effect": [-10.0]})
    comparison = compare_effects(effects)
    assert comparison.loc[printed_differs(comparison), "term"].tolist() == ["C:S"]
    assert "C:S" in typo_note(comparison)


def test_compare_runs_with_a_failed_run() -> None:
    runs = pd.DataFrame(
        {
            "run_id": [f"r{i:04d}" for i in range(1, 17)],
            "std_order": range(1, 17),
            "sum_std_N": np.asarray(TABLE3_VALUES_N, dtype=float) * 1.1,
            "status": ["ok"] * 15 + ["failed"],
        }
    )
    table = compare_runs(runs)
    assert np.isnan(table["model_N"].iloc[-1])
    agreement = run_agreement(table)
    assert agreement["n_runs"] == 15
    assert agreement["pearson_r"] == pytest.approx(1.0)
    assert agreement["spearman_rho"] == pytest.approx(1.0)


def test_the_report_renders_the_criteria_the_study_wrote(seed_folder: Path, tmp_path: Path):
    """The report computes no criteria: it shows the table of ``criteria.csv``."""
    folder = tmp_path / "copy"
    shutil.copytree(seed_folder, folder)
    table = pd.read_csv(folder / CRITERIA_FILE)
    n = len(pd.read_csv(folder / "runs.csv"))
    assert len(table) == n
    assert f"fails in {int((~table['no_contact_loss_risk']).sum())} of {n} runs" in (
        folder / "report.html"
    ).read_text(encoding="utf-8")
    table["no_contact_loss_risk"] = False
    (folder / CRITERIA_FILE).write_text(table.to_csv(index=False), encoding="utf-8")
    build_report(folder)
    assert f"fails in {n} of {n} runs" in (folder / "report.html").read_text(encoding="utf-8")


def test_verdict_section_and_key_line(seed_folder: Path) -> None:
    text = (seed_folder / "report.html").read_text()
    assert "Verdict per term" in text
    assert "Effect sparsity fails" in text  # Lenth ME 11.6 N > |C| = 10.25 N
    assert "Lenth (1989), m = 15 contrasts" in text
    assert "lost_runs = []" not in text  # no raw dump
    line = key_line(seed_folder)
    assert "Largest effects on sum_std_N: F -11 N, C -10." in line  # -10.25 N
    assert "per run r = 1" in line


def test_every_json_file_of_the_folder_is_strict(seed_folder: Path) -> None:
    files = list(seed_folder.rglob("*.json"))
    assert len(files) >= 4
    for file in files:
        strict_load(file)


@pytest.fixture(scope="module")
def ccd_folder(tmp_path_factory) -> Path:
    # a bowl with its minimum at C = 4 Ns/m, F = 0.7 N (inside the Table 2 ranges)
    def bowl(runs: pd.DataFrame) -> np.ndarray:
        return 12.0 + ((runs["C"] - 4.0) / 4.5) ** 2 + 2.0 * ((runs["F"] - 0.7) / 0.45) ** 2

    return fill("ccd_C_F_220kmh", tmp_path_factory.mktemp("ccd") / "r", bowl)


def test_ccd_canonical_analysis(ccd_folder: Path) -> None:
    surface = strict_load(ccd_folder / "response_surface.json")  # one centre point: pred R² null
    canonical = surface["canonical"]
    assert canonical["nature"] == "minimum"
    assert canonical["stationary_natural"]["C"] == pytest.approx(4.0)
    assert canonical["stationary_natural"]["F"] == pytest.approx(0.7)
    assert canonical["stationary_inside_region"] is True
    assert all(v > 0 for v in canonical["eigenvalues"])
    assert canonical["region_minimum"]["response"] == pytest.approx(12.0, abs=1e-4)
    coefficients = pd.read_csv(ccd_folder / "response_surface_coefficients.csv")
    assert list(coefficients.columns) == ["term", "coefficient", "std_err", "t", "p"]
    text = (ccd_folder / "report.html").read_text()
    assert "Canonical analysis" in text
    assert "Unnamed" not in text
    assert "Stationary point: C = 4 Ns/m, F = 0.7 N" in text
    assert "minimum at C = 4 Ns/m, F = 0.7 N" in key_line(ccd_folder)
