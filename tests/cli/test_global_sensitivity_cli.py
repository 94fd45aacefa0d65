"""Outside evaluation of a SALib sample: ``panto-doe design`` writes the sample, any code
adds a response column to ``design.csv``, and ``panto-doe analyze`` recognises the design
from the ``study.lock.yaml`` beside it (no --factors) and writes ``sensitivity.csv`` and the
report; a Morris study runs through the pipeline (runner, cache, analysis, report)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_OK

FACTORS = """\
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: K, path: head_suspension.stiffness_N_per_m, low: 950.0, high: 1250.0, unit: N/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
"""
HEAD = "model: {parameter_set: larsson_drugge_table1}\nrun: {speed_kmh: 220}\n"
#: y = Σ bᵢ uᵢ on the factors coded to [−1, 1]: uniform independent inputs, so
#: S1ᵢ = STᵢ = bᵢ² / Σ b² (no interactions).
SLOPES = {"C": 3.0, "K": 1.0, "F": 0.0}


def _design(tmp_path: Path, design: str) -> Path:
    study = tmp_path / "s.yaml"
    study.write_text(f"name: outside\n{HEAD}{FACTORS}design: {design}\nresponses: [sum_std_N]\n")
    out = tmp_path / "sample"
    code, _, err = run_cli(["design", str(study), "--out", str(out), "-q"])
    assert code == EXIT_OK, err
    return out / "design.csv"


def _add_linear_response(table: Path) -> None:
    data = pd.read_csv(table)
    bounds = {"C": (1.0, 10.0), "K": (950.0, 1250.0), "F": (0.1, 1.0)}
    coded = {n: (2.0 * data[n] - lo - hi) / (hi - lo) for n, (lo, hi) in bounds.items()}
    data["y"] = sum(b * coded[n] for n, b in SLOPES.items())
    data.to_csv(table, index=False)


def test_sobol_sample_evaluated_outside_is_analysed_from_its_lock(tmp_path: Path) -> None:
    table = _design(tmp_path, "{type: sobol, options: {base_samples: 128}, seed: 4}")
    _add_linear_response(table)
    out = tmp_path / "analysis"
    code, _, err = run_cli(["analyze", str(table), "--response", "y", "--out", str(out), "-q"])
    assert code == EXIT_OK, err
    indices = pd.read_csv(out / "sensitivity.csv")
    assert list(indices.columns) == ["factor", "S1", "S1_conf", "ST", "ST_conf"]
    total = sum(b * b for b in SLOPES.values())
    for row in indices.itertuples():
        share = SLOPES[row.factor] ** 2 / total
        assert abs(row.S1 - share) <= row.S1_conf and abs(row.ST - share) <= row.ST_conf
    assert not (out / "sensitivity_s2.csv").exists()  # no second order asked
    report = (out / "report.html").read_text(encoding="utf-8")
    assert "Sobol&#x27; indices S1 and ST" in report and "sobol sample of 640 runs" in report
    assert (out / "figures" / "sensitivity_y.png").is_file()


def test_morris_sample_evaluated_outside_ranks_the_slopes(tmp_path: Path) -> None:
    table = _design(tmp_path, "{type: morris, options: {trajectories: 10, levels: 4}, seed: 2}")
    _add_linear_response(table)
    out = tmp_path / "analysis"
    code, _, err = run_cli(
        ["analyze", str(table), "--factors", "F,K,C", "--response", "y", "--out", str(out)]
    )
    assert code == EXIT_OK, err
    indices = pd.read_csv(out / "sensitivity.csv").set_index("factor")
    assert list(indices.columns) == ["mu_star", "mu_star_conf", "sigma"]
    # a linear y: every elementary effect of a factor is its slope over the coded range 2,
    # so μ* = 2 bᵢ exactly and σ = 0 (to rounding of the 12 digits of design.csv)
    assert np.allclose(indices["mu_star"], [2.0 * SLOPES[n] for n in indices.index], atol=1e-6)
    assert np.allclose(indices["sigma"], 0.0, atol=1e-6)
    assert "Morris screening" in (out / "report.html").read_text(encoding="utf-8")


# 2 factors, 3 trajectories: 9 runs at 3 spans and a 1 ms step (≈ 0.6 s each)
MORRIS_STUDY = """\
name: morris_tiny
model: {parameter_set: larsson_drugge_table1}
run: {speed_kmh: 220, n_spans: 3, eval_spans: [1, 2], time_step_s: 0.001}
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design: {type: morris, options: {trajectories: 3, levels: 4}, seed: 1}
responses: [total.std_N, total.stat_min_N]
execution: {backend: local, workers: 2, timeout_s: 120}
"""


@pytest.mark.slow
def test_morris_study_runs_analyses_and_resumes_from_its_cache(tmp_path: Path) -> None:
    study = tmp_path / "m.yaml"
    study.write_text(MORRIS_STUDY)
    out = tmp_path / "results"
    assert run_cli(["run", str(study), "--out", str(out), "-q"])[0] == EXIT_OK
    first = pd.read_csv(out / "sensitivity.csv")
    second_response = out / "analysis" / "total.stat_min_N" / "sensitivity.csv"
    assert list(first.columns) == ["factor", "mu_star", "mu_star_conf", "sigma"]
    assert pd.read_csv(second_response)["mu_star"].gt(0).all()
    assert "Morris screening" in (out / "report.html").read_text(encoding="utf-8")
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) == 9 and (runs["status"] == "ok").all()
    cached = sorted((out / "cache").glob("*.json"))
    # trajectories may share a grid point: the cache holds each distinct point once
    assert len(cached) == len(runs.drop_duplicates(subset=["C", "F"]))
    mtimes = [p.stat().st_mtime_ns for p in cached]
    assert run_cli(["run", str(study), "--out", str(out), "-q"])[0] == EXIT_OK
    assert [p.stat().st_mtime_ns for p in cached] == mtimes  # every run from the cache
    pd.testing.assert_frame_equal(pd.read_csv(out / "sensitivity.csv"), first)
