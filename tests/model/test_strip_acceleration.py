"""The strips' acceleration columns (the input of the line test's load-cell inertia effect,
panto_doe.discrepancy.measurement): Newton's law of each strip holds at every output sample.

A strip is guided on the head in heave and roll; vertically only its two suspensions, its
weight and the contact force act on it, so Σ suspension force − m g − F_contact = m a_z.
Tolerance 0.01 N: Newton's iteration stops at the relative tolerance 1e-4 of forces of
≈ 100 N (measured: 1.8 mN); a second difference of the 2 ms strip height instead of the
solver's acceleration misses by ≈ 0.4 N RMS (measured 0.36 N), so the test tells them apart.
"""

from __future__ import annotations

import numpy as np

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.builder import GRAVITY_M_PER_S2
from panto_doe.model.pantograph.wbl88 import STRIPS, strip_acceleration_column


def test_strip_acceleration_satisfies_the_strips_force_balance():
    params = load_parameter_set("larsson_drugge_table1")
    run = RunConditions(speed_kmh=200.0, n_spans=3, eval_spans=(1, 3), output_period_s=0.002)
    columns = simulate(params, run).columns
    m = params.head.strip_mass_kg
    for strip in STRIPS:
        a = columns[strip_acceleration_column(strip)]
        support = sum(columns[f"suspension_force_{strip}_{side}_N"] for side in ("left", "right"))
        balance = support - m * GRAVITY_M_PER_S2 - columns[f"contact_force_{strip}_N"]
        assert np.std(m * a) > 1.0  # the strip does accelerate (measured 5 N RMS)
        assert np.max(np.abs(balance - m * a)) < 0.01
