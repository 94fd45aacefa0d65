"""A line record of the full FE line read by the reduced one (docs/fe_modal.md, line tests).

The analysing model of a line test compares its contact forces with the record's sample by
sample, so the reduced line must carry the band the record does: for an unfiltered run, its
output's Nyquist frequency (fe_modal.band_hz). At the 0–20 Hz band of the statistics its
cut-off (80 Hz at 250 km/h) leaves it several newtons RMS off the full line, ten times the
record's noise; at the Nyquist band it is inside the noise.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from panto_doe.discrepancy.experiment import load_experiment
from panto_doe.discrepancy.line_problem import STRIPS, line_problem
from panto_doe.discrepancy.synthetic import FE_LINE_REDUCED, write_line_experiment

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
