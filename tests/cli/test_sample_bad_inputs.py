"""Bad inputs to Sobol' and Morris samples give exit 2 with a clear message and leave
nothing written: a sample size SALib would misuse, too few trajectories, an analysis the
design does not fit, an unknown factor in ``analyze``, a table beside the lock of another
design type, a table that is not the sample."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK

STUDY = """\
name: sample_inputs
model: {parameter_set: larsson_drugge_table1}
run: {speed_kmh: 220}
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
  - {name: F, path: head_suspension.friction_N, low: 0.1, high: 1.0, unit: N}
design: DESIGN
responses: [sum_std_N]
"""
SOBOL = "{type: sobol, options: {base_samples: 8}, seed: 1}"


def _run(argv: list[str]) -> tuple[int, str]:
    code, _, err = run_cli(argv)
    return code, err


def _study(tmp_path: Path, design: str, extra: str = "") -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(STUDY.replace("DESIGN", design) + extra)
    return path


@pytest.mark.parametrize(
    ("design", "extra", "words"),
    [
        ("{type: sobol, options: {base_samples: 100}}", "", ["base_samples", "power of two"]),
        ("{type: sobol, options: {base_samples: 1}}", "", ["base_samples", "power of two"]),
        ("{type: morris, options: {trajectories: 1}}", "", ["trajectories", "r ≥ 2"]),
        ("{type: morris, options: {trajectories: 4, levels: 3}}", "", ["levels", "even"]),
        (SOBOL, "analysis: {models: [morris]}\n", ["does not fit design sobol", "sobol"]),
        ("{type: lhs, options: {samples: 8}}", "analysis: {models: [sobol]}\n", ["lhs"]),
    ],
)
def test_design_refuses_and_writes_nothing(
    tmp_path: Path, design: str, extra: str, words: list[str]
) -> None:
    out = tmp_path / "out"
    code, err = _run(["design", str(_study(tmp_path, design, extra)), "--out", str(out)])
    assert code == EXIT_BAD_INPUT, err
    assert all(w in err for w in words), err
    assert not out.exists()


@pytest.fixture
def sample(tmp_path: Path) -> Path:
    """A Sobol' sample's design.csv with a response y added (as a user would)."""
    out = tmp_path / "sample"
    assert _run(["design", str(_study(tmp_path, SOBOL)), "--out", str(out)])[0] == EXIT_OK
    table = pd.read_csv(out / "design.csv")
    table["y"] = table["C"] ** 2 + table["F"]
    table.to_csv(out / "design.csv", index=False)
    return out / "design.csv"


def _analyze(table: Path, *options: str) -> tuple[int, str, Path]:
    out = table.parent.parent / "analysis"
    code, err = _run(["analyze", str(table), "--response", "y", *options, "--out", str(out)])
    return code, err, out


def test_analyze_names_an_unknown_factor(sample: Path) -> None:
    code, err, out = _analyze(sample, "--factors", "C,G")
    assert code == EXIT_BAD_INPUT and "not a factor of the sample" in err
    assert "'G'" in err and "allowed: C, F" in err and not out.exists()


def test_analyze_asks_for_every_factor_of_the_sample(sample: Path) -> None:
    code, err, out = _analyze(sample, "--factors", "C")
    assert code == EXIT_BAD_INPUT and "every factor of the sample" in err and not out.exists()


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda t: t.iloc[:-1], "31 rows"),
        (lambda t: t.assign(C=t["C"][::-1].to_numpy()), "C differs at std_order"),
        (lambda t: t.assign(y=t["y"].where(t["std_order"] != 5)), "1 of 32 have none"),
        (lambda t: t.drop(columns="y"), "missing column"),
    ],
)
def test_analyze_refuses_a_table_that_is_not_the_whole_sample(
    sample: Path, change: object, words: str
) -> None:
    change(pd.read_csv(sample)).to_csv(sample, index=False)
    code, err, out = _analyze(sample)
    assert code == EXIT_BAD_INPUT and words in err, err
    assert not out.exists()


def test_analyze_without_factors_refuses_a_folder_of_another_design_type(tmp_path: Path) -> None:
    study = _study(tmp_path, "{type: full_factorial_2level, seed: 1}")
    folder = tmp_path / "factorial"
    assert _run(["design", str(study), "--out", str(folder)])[0] == EXIT_OK
    table = pd.read_csv(folder / "design.csv").assign(y=[1.0, 2.0, 3.0, 5.0])
    table.to_csv(folder / "design.csv", index=False)
    code, err, out = _analyze(folder / "design.csv")
    assert code == EXIT_BAD_INPUT, err
    assert "full_factorial_2level, not a SALib sample" in err and "--factors" in err
    assert not out.exists()
    code, err, out = _analyze(folder / "design.csv", "--factors", "C,F")  # a two-level table
    assert code == EXIT_OK, err


def test_analyze_without_factors_or_lock_says_what_to_give(tmp_path: Path) -> None:
    table = tmp_path / "lab" / "t.csv"
    table.parent.mkdir()
    table.write_text("T,y\n1,2\n-1,3\n1,4\n-1,5\n")
    code, err, out = _analyze(table)
    assert code == EXIT_BAD_INPUT and "no --factors given, and no study.lock.yaml" in err
    assert not out.exists()
