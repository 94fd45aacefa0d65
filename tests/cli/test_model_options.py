"""``panto-doe run/design/validate STUDY --set PATH=VALUE --param-set NAME|FILE``: model
parameters changed without editing the study file, checked before any run, recorded in
study.lock.yaml and the report. No simulation: ``design`` and ``report``."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK

TINY = Path(__file__).parent / "data" / "tiny_2x2.yaml"


def test_set_and_param_set_reach_the_lock_and_the_report(tmp_path: Path) -> None:
    out = tmp_path / "r"
    code, _, err = run_cli(
        [
            "design",
            str(TINY),
            "--out",
            str(out),
            "--param-set",
            "larsson_drugge_table1",
            "--set",
            "head_suspension.preload_N=12.5",
        ]
    )
    assert code == EXIT_OK, err
    lock = yaml.safe_load((out / "study.lock.yaml").read_text())
    assert lock["study"]["model"]["overrides"] == {"head_suspension.preload_N": 12.5}
    assert lock["command_line"] == {
        "param_set": "larsson_drugge_table1",
        "set": {"head_suspension.preload_N": 12.5},
    }
    assert TINY.read_text().count("preload") == 0  # the file is not edited
    code, _, err = run_cli(["report", str(out)])
    assert code == EXIT_OK, err
    html = (out / "report.html").read_text()
    assert "--set head_suspension.preload_N=12.5" in html
    assert "override 12.5" in html  # the parameter table marks the value


def test_no_options_no_command_line_record(tmp_path: Path) -> None:
    code, _, err = run_cli(["design", str(TINY), "--out", str(tmp_path / "r")])
    assert code == EXIT_OK, err
    lock = yaml.safe_load((tmp_path / "r" / "study.lock.yaml").read_text())
    assert lock["command_line"] is None


def test_set_wins_over_the_study_overrides(tmp_path: Path) -> None:
    study = tmp_path / "s.yaml"
    study.write_text(
        TINY.read_text().replace(
            "model: {parameter_set: larsson_drugge_table1}",
            "model: {parameter_set: larsson_drugge_table1, overrides: "
            "{head_suspension.preload_N: 11.0, frame.frame_damping_Ns_per_m: 5.0}}",
        )
    )
    code, _, err = run_cli(
        ["design", str(study), "--out", str(tmp_path / "r"), "--set", "head_suspension.preload_N=9"]
    )
    assert code == EXIT_OK, err
    lock = yaml.safe_load((tmp_path / "r" / "study.lock.yaml").read_text())
    assert lock["study"]["model"]["overrides"] == {
        "head_suspension.preload_N": 9.0,
        "frame.frame_damping_Ns_per_m": 5.0,
    }


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--set", "head_suspension.prelod_N=1"], ["--set head_suspension.prelod_N", "mean"]),
        (["--set", "head_suspension.friction_N=0.5"], ["is a factor of the study"]),
        (["--set", "head_suspension.preload_N=-3"], ["value not allowed"]),
        (["--set", "head_suspension.preload_N=abc"], ["not a finite number"]),
        (["--set", "head_suspension.preload_N"], ["PATH=VALUE"]),
        (["--param-set", "no_such_set"], ["--param-set", "no_such_set"]),
    ],
)
@pytest.mark.parametrize("command", ["run", "design", "validate"])
def test_bad_options_exit_2_before_any_run(
    tmp_path: Path, command: str, argv: list[str], expected: list[str]
) -> None:
    out = tmp_path / "r"
    extra = ["--out", str(out)] if command != "validate" else []
    code, _, err = run_cli([command, str(TINY), *extra, *argv])
    assert code == EXIT_BAD_INPUT, err
    for text in expected:
        assert text in err
    assert not (out / "runs.csv").exists() and not (out / "study.lock.yaml").exists()


def test_param_set_file_relative_to_the_current_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from panto_doe.resources import data_dir

    source = data_dir() / "parameter_sets" / "larsson_drugge_table1.yaml"
    (tmp_path / "mine.yaml").write_text(source.read_text())
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(["design", str(TINY), "--out", "r", "--param-set", "mine.yaml"])
    assert code == EXIT_OK, err
    lock = yaml.safe_load((tmp_path / "r" / "study.lock.yaml").read_text())
    assert lock["parameter_set"]["reference"] == str((tmp_path / "mine.yaml").resolve())
