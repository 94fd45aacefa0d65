"""Package data: data/ and studies/ are read through panto_doe.resources, ship in the wheel,
and shipped studies, experiments and parameter sets load by name."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

from panto_doe import resources
from panto_doe.cli import EXIT_BAD_INPUT, main
from panto_doe.discrepancy import load_experiment
from panto_doe.errors import InputError
from panto_doe.model import list_parameter_sets, load_parameter_set, load_table2_ranges
from panto_doe.study import load_study

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))

#: Files of the checkout the installed package needs, as (repo path glob, package folder).
SHIPPED = (
    ("data/*.yaml", "panto_doe/data"),
    ("data/*.md", "panto_doe/data"),
    ("data/parameter_sets/*.yaml", "panto_doe/data/parameter_sets"),
    ("data/experiments/*.yaml", "panto_doe/data/experiments"),
    ("data/measurements/*", "panto_doe/data/measurements"),
    ("studies/*.yaml", "panto_doe/studies"),
    ("src/panto_doe/report/templates/*", "panto_doe/report/templates"),
)


#: Files of data/ that stay in the repository only (analyses and records the code never
#: reads); every other file of data/ must be in SHIPPED, so that new data is a decision.
REPOSITORY_ONLY = (
    "data/calibration/*",
    "data/experiments/discrepancy_scores/*",
    "data/experiments/discrepancy_score_table.txt",
)


def test_every_data_file_is_shipped_or_declared_repository_only() -> None:
    shipped = {p for pattern, _ in SHIPPED for p in ROOT.glob(pattern)}
    kept = {p for pattern in REPOSITORY_ONLY for p in ROOT.glob(pattern)}
    files = {
        p
        for p in (ROOT / "data").rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.name != "__init__.py"
    }
    undecided = sorted(str(p.relative_to(ROOT)) for p in files - shipped - kept)
    assert not undecided, (
        f"add to SHIPPED (and pyproject package-data) or REPOSITORY_ONLY: {undecided}"
    )


def _expected_wheel_files() -> set[str]:
    expected = {
        f"{folder}/{path.name}"
        for pattern, folder in SHIPPED
        for path in ROOT.glob(pattern)
        if path.is_file()
    }
    expected |= {p.relative_to(ROOT / "src").as_posix() for p in (ROOT / "src").rglob("*.py")}
    return expected


def test_resource_paths_exist() -> None:
    assert (resources.parameter_set_dir() / "larsson_drugge_table1.yaml").is_file()
    assert resources.table2_ranges_file().is_file()
    assert resources.experiments_dir().is_dir() and resources.measurements_dir().is_dir()
    assert "larsson_drugge_table3" in resources.shipped_studies()
    assert "quick_check" in resources.shipped_studies()
    assert "free_decay_friction" in resources.shipped_experiments()
    assert set(load_table2_ranges()) == {"C", "K", "F", "S"}
    assert "larsson_drugge_table1" in list_parameter_sets()
    assert load_parameter_set("larsson_drugge_table1").name


def test_shipped_study_loads_by_name_from_any_folder(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    loaded = load_study("larsson_drugge_table3")
    assert loaded.file == resources.studies_dir() / "larsson_drugge_table3.yaml"
    assert load_study("quick_check.yaml").study.name == "quick_check"


def test_shipped_experiment_loads_by_name_with_its_relative_data(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    path = resources.resolve_experiment("free_decay_friction")
    experiment = load_experiment(path)
    assert experiment.runs[0].data_path.resolve() == (
        resources.measurements_dir() / "free_decay_friction.csv"
    )


def test_a_path_is_never_replaced_by_a_shipped_file(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "larsson_drugge_table3.yaml").write_text("name: mine\n")
    assert resources.resolve_study("larsson_drugge_table3.yaml") == Path(
        "larsson_drugge_table3.yaml"
    )
    with pytest.raises(InputError, match="give 'quick_check' alone"):
        resources.resolve_study("elsewhere/quick_check.yaml")


@pytest.mark.parametrize("command", ["run", "validate", "design"])
def test_unknown_study_name_is_bad_input(command, tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    assert main([command, "larsson_druge_table3"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "did you mean 'larsson_drugge_table3'" in err and "quick_check" in err


def test_unknown_experiment_name_is_bad_input(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["discrepancy", "free_decay_frictoin", "--out", "x"]) == EXIT_BAD_INPUT
    assert "did you mean 'free_decay_friction'" in capsys.readouterr().err


def test_package_list_covers_every_source_folder() -> None:
    """pyproject.toml lists the packages explicitly (two roots): a new folder of src/ or of
    shipped data must be added there, or the wheel would silently lack it."""
    listed = set(PYPROJECT["tool"]["setuptools"]["packages"])
    src = ROOT / "src"
    code = {
        ".".join(p.parent.relative_to(src).parts)
        for p in src.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and ".egg-info" not in str(p)
    }
    data = {f"panto_doe.{'.'.join(Path(folder).parts[1:])}" for _, folder in SHIPPED}
    assert code | data == listed


def test_wheel_contains_the_data(tmp_path) -> None:
    """Build the wheel from a copy of the files a build reads (the checkout stays clean) and
    compare its file list with data/, studies/ and src/."""
    tree = tmp_path / "tree"
    tree.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, tree / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "*.pyc")
    for name in ("src", "data", "studies"):
        shutil.copytree(ROOT / name, tree / name, ignore=ignore)
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(tree), "--no-deps", "-q", "-w", str(tmp_path)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (wheel,) = tmp_path.glob("panto_doe-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = _expected_wheel_files() - names
    assert not missing, sorted(missing)
    # the analyses and calibration records are repository material, not package data
    assert not any(n.startswith("panto_doe/data/calibration/") for n in names)
