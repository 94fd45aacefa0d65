"""The stages around the runs: the responses analysed side by side on forked processes write
the same files, byte for byte (figures included), as analysed one after the other; the
workers started with the command preload the module of the runs' function."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.report.reference import TABLE3_VALUES_N
from panto_doe.study import design, validate
from panto_doe.study.analysis import analyse

STUDY = Path(__file__).parents[2] / "studies" / "larsson_drugge_table3.yaml"


def seeded_runs(folder: Path) -> pd.DataFrame:
    """Runs of the Table 3 study designed in ``folder``, without simulating: the paper's
    values as ``sum_std_N`` and two functions of them and the factors as the other two
    responses (also used by benchmarks/bench_analysis.py)."""
    runs = pd.read_csv(folder / "design.csv").sort_values("std_order")
    runs["sum_std_N"] = np.asarray(TABLE3_VALUES_N, dtype=float)
    runs["total.mean_N"] = 100.0 + 0.5 * runs["sum_std_N"] + 3.0 * runs["C"]
    runs["total.std_N"] = runs["sum_std_N"] / 2.0 - 0.1 * runs["K"]
    runs["status"] = "ok"
    return runs


def analysed(out: Path, workers: int) -> Path:
    """The Table 3 study with :func:`seeded_runs`, analysed with ``workers``."""
    folder = design(STUDY, out)
    loaded, table = validate(STUDY)
    assert analyse(loaded, folder, seeded_runs(folder), table, workers=workers) == []
    return folder


def contents(folder: Path) -> dict[str, bytes | dict]:
    """Every file the analysis wrote; summary.json without its source path (the folder)."""
    files: dict[str, bytes | dict] = {}
    for path in sorted(folder.rglob("*")):
        name = str(path.relative_to(folder))
        if path.name == "summary.json":
            files[name] = {k: v for k, v in json.loads(path.read_text()).items() if k != "source"}
        elif path.is_file():
            files[name] = path.read_bytes()
    return files


def test_forked_analysis_writes_what_the_serial_one_writes(tmp_path: Path) -> None:
    serial = contents(analysed(tmp_path / "serial", workers=1))
    forked = contents(analysed(tmp_path / "forked", workers=3))
    assert sorted(serial) == sorted(forked)
    assert sum(name.endswith(".png") for name in serial) == 15  # 5 figures of 3 responses
    different = [name for name in serial if serial[name] != forked[name]]
    assert different == []


def test_the_workers_preload_the_module_of_the_runs_function() -> None:
    from panto_doe.model.parameters import load_parameter_set
    from panto_doe.resources import DEFAULT_PARAMETER_SET
    from panto_doe.study.pipeline import WORKER_PRELOAD, _evaluate

    function = _evaluate(load_parameter_set(DEFAULT_PARAMETER_SET))
    assert function.func.__module__ in WORKER_PRELOAD
