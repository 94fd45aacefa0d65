"""A line record of the full FE line read by the reduced one (docs/fe_modal.md, line tests),
and the score table of such records (line_test_fe_reduced) reproduced in part.

The analysing model of a line test compares its contact forces with the record's sample by
sample, so the reduced line must carry the band the record does: for an unfiltered run, its
output's Nyquist frequency (fe_modal.band_hz). At the 0–20 Hz band of the statistics its
cut-off (80 Hz at 250 km/h) leaves it several newtons RMS off the full line, ten times the
record's noise; at the Nyquist band it is inside the noise.
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from generators.synthetic import FE_LINE_REDUCED, write_line_experiment

from panto_doe.discrepancy.fitting import fit
from panto_doe.discrepancy.line_problem import STRIPS, line_case, line_problem
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.search import nrmse

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"

#: the synthetic records' white noise, a fraction of each channel's range (synthetic.py)
NOISE_FRACTION = 0.003


@pytest.mark.slow
def test_the_reduced_line_reads_a_full_line_record_inside_its_noise(tmp_path):
    """Noise-free full-line run (the record's truth) against the analysing model's
    prediction of it, per channel, inside the evaluation window, at 250 km/h."""
    runs = tmp_path / "runs"
    path = write_line_experiment(
        (), 0, tmp_path, tmp_path, "r", (250.0,), line=FE_LINE_REDUCED, cache=runs
    )
    problem = line_problem(load_experiment(path))
    reduced = problem.predict({})
    (truth_file,) = runs.glob("*.csv")  # the one noise-free run of the full line
    truth = pd.read_csv(truth_file)
    for channel, strip in enumerate(STRIPS):
        at = problem.channel == channel
        full = np.interp(problem.t[at], truth["time_s"], truth[f"contact_force_{strip}_N"])
        rms = float(np.sqrt(np.mean((reduced[at] - full) ** 2)))
        # the record's own white noise: below it the reduced line's error is no larger than
        # what every sample of the record already carries (measured 0.29 N of 0.45 N)
        assert rms < NOISE_FRACTION * np.ptp(full), (strip, rms)


def _script(name: str):
    if str(SCRIPTS) not in sys.path:
        sys.path.insert(0, str(SCRIPTS))
    return importlib.import_module(name)


@pytest.mark.slow
def test_the_tables_first_records_and_base_fits_come_out_the_same(tmp_path):
    """The first control and the first hidden effect of line_test_fe_reduced, regenerated
    from their seeds: the same hidden values and the same base-model gap as the table's
    rows. A rerun of the whole search is minutes of CPU a record (the table's ``cpu_s``),
    beyond a slow test's budget; the records and the base model's fit are what it checks."""
    scores, tables = _script("discrepancy_scores"), _script("score_tables")
    rows = pd.read_csv(tables.csv_path("line_test_fe_reduced", False))
    cases = {(g, label, sc.seed): sc for g, label, sc in scores.scenarios("line_test", 3, 0, 10)}
    for group in ("fe_nothing", "fe_single"):
        row = rows[rows["group"] == group].sort_values("seed").iloc[0]
        sc = cases[(group, row["label"], int(row["seed"]))]
        line = scores.LINE_OF_GROUP[group]
        path = write_line_experiment(sc.effects, sc.seed, tmp_path, tmp_path, group, line=line)
        assert scores._values_text(scores._hidden_values(path)) == row["truth"]
        case = line_case(load_experiment(path))
        null = fit(case.problem, list(case.refit), [{}], max_nfev=case.max_nfev, tol=case.tol)
        # 1e-6: the same record and fit on the same code; the fit stops at its tolerance,
        # so only a different BLAS could move the last digits
        assert nrmse(case.problem, null) == pytest.approx(row["gap_before"], rel=1e-6)
