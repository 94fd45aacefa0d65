"""``panto-doe`` end to end on a tiny study (2^2, 3 spans, coarse step) and one run."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
import yaml

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_RUNS_FAILED, main
from panto_doe.model import RunConditions, flatten_metrics, load_parameter_set
from panto_doe.model.simulate import compute_metrics
from panto_doe.report.reference import (
    TABLE3_PRINTED_EFFECTS_N,
    TABLE3_VALUES_N,
    effects_from_values,
)

TINY = (Path(__file__).parent / "data" / "tiny_2x2.yaml").read_text()
SIMULATE = ["--speed", "220", "--spans", "3", "--eval-spans", "1", "2", "--time-step", "0.001"]


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp("tiny")
    study_file = base / "tiny.yaml"
    study_file.write_text(TINY)
    out = base / "results"
    assert main(["run", str(study_file), "--out", str(out), "--quiet"]) == EXIT_OK
    return out


def test_run_writes_the_results_folder(tiny_run: Path) -> None:
    for name in (
        "design.csv",
        "design_coded.csv",
        "runs.csv",
        "effects.csv",
        "anova.csv",
        "lenth.json",
        "report.html",
        "study.lock.yaml",
        "pareto.png",
        "pareto.svg",
        "analysis/total.std_N/effects.csv",
    ):
        assert (tiny_run / name).is_file(), name
    runs = pd.read_csv(tiny_run / "runs.csv")
    assert list(runs["run_id"]) == ["r0001", "r0002", "r0003", "r0004"]
    assert set(runs["status"]) == {"ok"}
    assert {"C", "F", "speed_kmh", "sum_std_N", "total.mean_N", "front.std_N"} <= set(runs)
    assert sorted(runs["C"].unique()) == [1.0, 10.0]
    # sum_std_N is σ_front + σ_rear (model contract); checks the columns are not mixed up
    assert (runs["sum_std_N"] - runs["front.std_N"] - runs["rear.std_N"]).abs().max() < 1e-9
    effects = pd.read_csv(tiny_run / "effects.csv")
    assert list(effects["term"]) == ["C", "F", "C:F"]
    lock = yaml.safe_load((tiny_run / "study.lock.yaml").read_text())
    assert lock["seed"] == 1
    assert lock["study"]["execution"]["retries"] == 0  # defaults are resolved in the lock
    assert lock["versions"]["exudyn"] != "not installed"
    assert lock["parameter_set"]["sources"]["head_suspension.stiffness_N_per_m"]


def test_report_is_rebuilt_from_the_folder_alone(tiny_run: Path, tmp_path: Path) -> None:
    copy = tmp_path / "moved"
    shutil.copytree(tiny_run, copy)
    (copy / "report.html").unlink()
    shutil.rmtree(copy / "cache")
    assert main(["report", str(copy), "--quiet"]) == EXIT_OK
    text = (copy / "report.html").read_text()
    assert "Analysis of sum_std_N" in text and "data:image/png;base64," in text
    assert "<script" not in text  # self-contained and static


def test_rerun_uses_the_cache(tiny_run: Path, tmp_path: Path) -> None:
    before = pd.read_csv(tiny_run / "runs.csv")
    study_file = tmp_path / "tiny.yaml"
    study_file.write_text(TINY)
    assert main(["run", str(study_file), "--out", str(tiny_run), "--quiet"]) == EXIT_OK
    after = pd.read_csv(tiny_run / "runs.csv")
    # cached runs keep their recorded wall time: nothing was run again
    pd.testing.assert_frame_equal(before, after)


def test_design_and_validate(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    study_file = tmp_path / "tiny.yaml"
    study_file.write_text(TINY)
    assert main(["design", str(study_file), "--out", str(tmp_path / "d")]) == EXIT_OK
    design = pd.read_csv(tmp_path / "d" / "design.csv")
    assert len(design) == 4 and sorted(design["run_order"]) == [1, 2, 3, 4]
    assert main(["validate", str(study_file)]) == EXIT_OK
    assert "4 run(s)" in capsys.readouterr().out


def test_simulate_writes_timeseries_and_metrics_and_no_figure_unless_asked(tmp_path: Path) -> None:
    out = tmp_path / "one"
    assert main(["simulate", *SIMULATE, "--out", str(out), "--quiet"]) == EXIT_OK
    series = pd.read_csv(out / "timeseries.csv")
    for column in ("time_s", "position_m", "contact_force_front_N", "contact_force_rear_N"):
        assert column in series
    metrics = json.loads((out / "metrics.json").read_text())
    band = metrics.pop("statistics_band")
    assert band == {"band": "contact force 0–20 Hz", "lowpass_hz": 20.0, "time_step_s": 1e-3}
    # The written series (9 significant digits, a relative rounding ≤ 5e-9 per sample) gives
    # the metrics computed from the full-precision one to 1e-6 (rounding plus margin).
    parameters = load_parameter_set("larsson_drugge_table1")
    run = RunConditions(speed_kmh=220, n_spans=3, eval_spans=(1, 2), time_step_s=1e-3)
    again = compute_metrics(series, parameters.catenary.span_length_m, (1, 2), run.lowpass_hz)
    assert flatten_metrics(again) == pytest.approx(flatten_metrics(metrics), rel=1e-6, abs=1e-9)
    for signal in ("total", "front", "rear"):
        assert set(metrics[signal]) >= {
            "mean_N",
            "std_N",
            "max_N",
            "min_N",
            "stat_max_N",
            "stat_min_N",
            "loss_share",
        }
    assert metrics["sum_std_N"] == pytest.approx(
        metrics["front"]["std_N"] + metrics["rear"]["std_N"], rel=1e-12
    )
    assert sorted(p.name for p in out.glob("contact_force.*")) == []  # --figure none default


@pytest.mark.parametrize(
    ("choice", "files"), [("png", ["png"]), ("both", ["png", "svg"]), ("none", [])]
)
def test_simulate_figure_choice(tmp_path: Path, choice: str, files: list[str]) -> None:
    out = tmp_path / choice
    assert main(["simulate", *SIMULATE, "--figure", choice, "--out", str(out), "-q"]) == EXIT_OK
    assert sorted(p.suffix[1:] for p in out.glob("contact_force.*")) == files
    assert (out / "timeseries.csv").is_file() and (out / "metrics.json").is_file()


def test_simulate_overrides_and_parameter_file(tmp_path: Path) -> None:
    base, changed = tmp_path / "base", tmp_path / "changed"
    assert main(["simulate", *SIMULATE, "--out", str(base), "-q"]) == EXIT_OK
    stiff = [
        "--set",
        "head_suspension.viscous_damping_Ns_per_m=10",
        "--set",
        "frame.static_uplift_N=80",
    ]
    assert main(["simulate", *SIMULATE, *stiff, "--out", str(changed), "-q"]) == EXIT_OK
    mean_base = json.loads((base / "metrics.json").read_text())["total"]["mean_N"]
    mean_changed = json.loads((changed / "metrics.json").read_text())["total"]["mean_N"]
    # 30 N more static uplift: the mean force rises by about that much (the frame transmits
    # it; aerodynamic terms are unchanged) — 10 N of slack covers the model's lever ratios
    assert 20.0 < mean_changed - mean_base < 40.0
    from panto_doe.model.parameters import PARAMETER_SET_DIR

    copy = tmp_path / "corrected_model.yaml"
    shutil.copy(PARAMETER_SET_DIR / "larsson_drugge_table1.yaml", copy)
    from_file = tmp_path / "from_file"
    assert (
        main(["simulate", *SIMULATE, "--param-set", str(copy), "--out", str(from_file), "-q"])
        == EXIT_OK
    )
    assert json.loads((from_file / "metrics.json").read_text()) == json.loads(
        (base / "metrics.json").read_text()
    )


def test_analyze_the_seed_table3_values(tmp_path: Path) -> None:
    """The paper's 16 printed values through ``panto-doe analyze`` give the effects those
    values imply (and the printed signs everywhere except the paper's own C:S slip)."""
    rows = [
        {
            "C": (-1) ** (1 + (i & 1)),
            "K": (-1) ** (1 + (i >> 1 & 1)),
            "F": (-1) ** (1 + (i >> 2 & 1)),
            "S": (-1) ** (1 + (i >> 3 & 1)),
            "y_N": value,
        }
        for i, value in enumerate(TABLE3_VALUES_N)
    ]
    table = tmp_path / "table3.csv"
    pd.DataFrame(rows).to_csv(table, index=False)
    out = tmp_path / "analysis"
    assert (
        main(
            [
                "analyze",
                str(table),
                "--factors",
                "C,K,F,S",
                "--response",
                "y_N",
                "--out",
                str(out),
                "-q",
            ]
        )
        == EXIT_OK
    )
    effects = pd.read_csv(out / "effects.csv").set_index("term")["effect"]
    for term, value in effects_from_values().items():
        assert effects[term] == pytest.approx(value, abs=1e-9)
        if term != "C:S":
            assert (effects[term] > 0) == (TABLE3_PRINTED_EFFECTS_N[term] > 0)


def test_timeouts_give_exit_code_1_and_a_report(tmp_path: Path) -> None:
    study_file = tmp_path / "slow.yaml"
    # 0.05 s cannot hold a run (≈ 0.3 s): every run times out
    study_file.write_text(TINY.replace("timeout_s: 120", "timeout_s: 0.05"))
    out = tmp_path / "r"
    assert main(["run", str(study_file), "--out", str(out), "-q"]) == EXIT_RUNS_FAILED
    runs = pd.read_csv(out / "runs.csv")
    assert set(runs["status"]) == {"timeout"}
    report = (out / "report.html").read_text()
    assert "4 run(s) failed or timed out" in report
    assert (out / "analysis_errors.txt").is_file()


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--out", "x"],  # no --speed
        ["simulate", "--speed", "fast", "--out", "x"],
        ["simulate", "--speed", "220", "--set", "frame.static_uplift_N", "--out", "x"],
        ["simulate", "--speed", "220", "--set", "frame.nothing=1", "--out", "x"],
        ["simulate", "--speed", "220", "--param-set", "no_such_set", "--out", "x"],
        ["report", "."],
        ["analyze", "missing.csv", "--factors", "A,B", "--response", "y", "--out", "x"],
        ["run", "missing.yaml"],
        ["run", "studies/larsson_drugge_table3.yaml", "--workers", "0"],
        ["frobnicate"],
    ],
)
def test_bad_command_lines_exit_2(
    argv: list[str],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    repo = Path(__file__).parents[2]
    monkeypatch.chdir(tmp_path)
    argv = [str(repo / a) if a.startswith("studies/") else a for a in argv]
    assert main(argv) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.strip()


def test_help_lists_examples_and_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == EXIT_OK
    text = capsys.readouterr().out
    assert "panto-doe run studies/larsson_drugge_table3.yaml" in text
    assert "exit codes" in text and "130" in text
    for command in ("run", "validate", "design", "report", "simulate", "analyze", "discrepancy"):
        assert command in text


@pytest.mark.slow
def test_discrepancy_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The command hands over to the workflow and writes its outputs: the record hides
    friction (the scenario's one effect), so the verdict is ``explained`` by friction (the
    workflow's scores on other records are tested in tests/discrepancy/)."""
    from generators.synthetic import Scenario, write_experiment

    experiment = write_experiment(
        Scenario(kind="free_decay", effects=("friction",), seed=3), tmp_path, tmp_path, "decay"
    )
    out = tmp_path / "out"
    assert main(["discrepancy", str(experiment), "--out", str(out)]) == EXIT_OK
    summary = json.loads((out / "discrepancy.json").read_text())
    assert (summary["verdict"], summary["named_effect"]) == ("explained", "friction")
    assert "verdict explained: friction" in capsys.readouterr().out
    assert main(["discrepancy", str(tmp_path / "absent.yaml"), "--out", str(out)]) == 2


def test_mixed_level_factorial_gets_a_response_surface(tmp_path: Path) -> None:
    study_file = tmp_path / "gff.yaml"
    study_file.write_text(
        TINY.replace("low: 1.0, high: 10.0", "levels: [1.0, 5.5, 10.0]")
        .replace("low: 0.1, high: 1.0", "levels: [0.1, 0.55, 1.0]")
        .replace("type: full_factorial_2level", "type: full_factorial")
    )
    out = tmp_path / "r"
    assert main(["run", str(study_file), "--out", str(out), "-q"]) == EXIT_OK
    assert len(pd.read_csv(out / "runs.csv")) == 9
    summary = json.loads((out / "response_surface.json").read_text())
    assert set(summary["stationary_natural"]) == {"C", "F"}
    assert (out / "contour_C_F.png").is_file()
