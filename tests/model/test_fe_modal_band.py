"""The band the reduced FE line keeps modes for (fe_modal.band_hz, docs/fe_modal.md).

A filtered run keeps the modes its statistics' band needs; an unfiltered run that reports
its force every ``output_period_s`` keeps those the sampled record can carry (0 to its
Nyquist frequency); one that reports every step keeps every mode.
"""

from __future__ import annotations

import math

import pytest

from panto_doe.model import load_parameter_set
from panto_doe.model.catenary import fe_modal

CP = load_parameter_set("larsson_drugge_table1_fe_modal").catenary


def test_a_filtered_run_reads_its_statistics_band():
    assert fe_modal.band_hz(20.0, 0.002) == 20.0


def test_an_unfiltered_run_reads_its_records_nyquist_frequency():
    # a record sampled every 2 ms (the synthetic line tests') carries 0-250 Hz; at 250 km/h
    # (69.44 m/s, c = 121.72 m/s) the wire carries 250 Hz ahead of the contact at
    # 250 · 121.72 / 52.28 = 582.1 Hz, with the 1.72 margin 1001.2 Hz
    assert fe_modal.band_hz(0.0, 0.002) == pytest.approx(250.0)
    band = fe_modal.band_hz(0.0, 0.002)
    assert fe_modal.cutoff_hz(CP, 250 / 3.6, band) == pytest.approx(1001.2, abs=0.1)


def test_a_run_reporting_every_step_keeps_every_mode():
    assert fe_modal.cutoff_hz(CP, 250 / 3.6, fe_modal.band_hz(0.0, 0.0)) == math.inf
