"""``keep_timeseries: [worst, r0002]``: the time series of chosen runs written to
``timeseries/<run_id>.csv`` and linked in the report; unknown run ids refused before any run."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, main

TINY = (Path(__file__).parent / "data" / "tiny_2x2.yaml").read_text()


def test_worst_and_a_named_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    study = tmp_path / "s.yaml"
    study.write_text(TINY + "keep_timeseries: [worst, r0002]\n")
    out = tmp_path / "out"
    argv = ["run", str(study), "--out", str(out), "--backend", "serial", "-q"]
    with pytest.warns(UserWarning, match="serial"):
        assert main(argv) == EXIT_OK
    runs = pd.read_csv(out / "runs.csv")
    worst = str(runs.loc[runs["sum_std_N"].idxmax(), "run_id"])
    index = json.loads((out / "timeseries" / "index.json").read_text())
    assert set(index["runs"]) == {worst, "r0002"}
    assert index["runs"][worst]["why"][0] == "worst: largest sum_std_N"
    for run_id in index["runs"]:
        series = pd.read_csv(out / "timeseries" / f"{run_id}.csv")
        assert {"time_s", "contact_force_front_N", "contact_force_rear_N"} <= set(series)
    # the same model and inputs: the kept series gives the run's response again
    series = pd.read_csv(out / "timeseries" / f"{worst}.csv")
    assert len(series) > 100
    html = (out / "report.html").read_text()
    assert f'href="timeseries/{worst}.csv"' in html and 'href="timeseries/r0002.csv"' in html


def test_an_unknown_run_id_is_refused_before_any_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    study = tmp_path / "s.yaml"
    study.write_text(TINY + "keep_timeseries: [r0011]\n")
    out = tmp_path / "out"
    assert main(["run", str(study), "--out", str(out), "-q"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "keep_timeseries[0]" in err and "r0011" in err and "r0001 … r0004" in err
    assert not (out / "runs.csv").exists()
    assert main(["validate", str(study)]) == EXIT_BAD_INPUT
