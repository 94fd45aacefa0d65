"""Time series of chosen runs: ``keep_timeseries: [worst, r0011]`` in a study file.

The run cache keeps only each run's flat responses; the time series of the kept runs are
made again after the batch by simulating those runs once more with the same inputs (the
model is deterministic), so the cache format and the runner stay as they are. ``worst`` is
the ok run with the largest first response. Written to ``timeseries/<run_id>.csv`` with
``timeseries/index.json`` (which run is which, and why); the report links them.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pandas as pd

from panto_doe.io import atomic_write_text, timeseries_csv, write_json
from panto_doe.study.binding import DesignTable, run_inputs
from panto_doe.study.loading import LoadedStudy

TIMESERIES_DIR = "timeseries"
TIMESERIES_INDEX = "index.json"
#: Files of ``timeseries/`` (glob patterns, for study/output_files.py).
TIMESERIES_FILES = ("r*.csv", TIMESERIES_INDEX)


def check_kept_runs(loaded: LoadedStudy, table: DesignTable) -> None:
    """Each run id of ``keep_timeseries`` is a run of the design (InputError at its line)."""
    ids = set(table.run_ids)
    for index, item in enumerate(loaded.study.keep_timeseries):
        if item != "worst" and item not in ids:
            first, last = table.run_ids[0], table.run_ids[-1]
            raise loaded.error(
                ("keep_timeseries", index),
                "no run of the design has this id",
                value=item,
                allowed=f"'worst' or a run id {first} … {last}",
            )


def kept_runs(loaded: LoadedStudy, runs: pd.DataFrame) -> dict[str, list[str]]:
    """``{run_id: [why, ...]}`` of the runs to keep (failed runs left out)."""
    ok = runs[runs["status"] == "ok"]
    kept: dict[str, list[str]] = {}
    response = loaded.study.responses[0]
    for item in loaded.study.keep_timeseries:
        if item == "worst":
            values = pd.to_numeric(ok.get(response), errors="coerce")
            if values is None or values.dropna().empty:
                continue
            run_id = str(ok.loc[values.idxmax(), "run_id"])
            kept.setdefault(run_id, []).append(f"worst: largest {response}")
        elif item in set(ok["run_id"]):
            kept.setdefault(item, []).append("named in keep_timeseries")
    return kept


def _simulate(inputs: dict[str, Any]) -> pd.DataFrame:
    """The time series of one run, from the runner's inputs (as model.evaluate reads them)."""
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model import RunConditions, load_parameter_set, simulate

    parameters = load_parameter_set(inputs["parameter_set"]).with_overrides(
        dict(inputs.get("overrides") or {})
    )
    return simulate(parameters, RunConditions.from_dict(inputs["run"])).timeseries


def keep_timeseries(
    loaded: LoadedStudy, table: DesignTable, runs: pd.DataFrame, out_dir: Path
) -> list[Path]:
    """Simulate the kept runs again and write their time series; returns the files written.

    Earlier ``timeseries/r*.csv`` of runs no longer kept are removed, so the folder shows
    this run's choice only. Nothing is done when the study keeps none.
    """
    if not loaded.study.keep_timeseries:
        return []
    folder = out_dir / TIMESERIES_DIR
    folder.mkdir(parents=True, exist_ok=True)
    kept = kept_runs(loaded, runs)
    inputs = dict(zip(table.run_ids, run_inputs(loaded, table), strict=True))
    # deferred: panto_doe.model is slow to import (scipy, the catenary kinds)
    from panto_doe.model import SimulationError

    written = []
    index: dict[str, Any] = {"response": loaded.study.responses[0], "runs": {}}
    not_kept: dict[str, str] = {}
    for run_id, why in list(kept.items()):
        try:
            series = _simulate(inputs[run_id])
        except SimulationError as error:
            not_kept[run_id] = f"the run failed when simulated again: {error}"
            del kept[run_id]
            continue
        written.append(atomic_write_text(folder / f"{run_id}.csv", timeseries_csv(series)))
        row = runs.loc[runs["run_id"] == run_id].iloc[0]
        value = float(row[index["response"]])
        index["runs"][run_id] = {
            "file": f"{run_id}.csv",
            "why": why,
            index["response"]: value if math.isfinite(value) else None,
        }
    missing = [i for i in loaded.study.keep_timeseries if i != "worst" and i not in kept]
    not_kept.update({run_id: "the run failed or timed out" for run_id in missing})
    index["not_kept"] = not_kept
    for old in folder.glob("r*.csv"):
        if old.stem not in kept:
            old.unlink(missing_ok=True)
    written.append(write_json(folder / TIMESERIES_INDEX, index))
    return written
