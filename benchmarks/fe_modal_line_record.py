"""How far the reduced FE line is from the full one, sample by sample, on a line record.

The channels a line test compares (synthetic.FE_LINE_REDUCED: larsson_drugge_table1_fe, four
spans, evaluation window 60–180 m, unfiltered, sampled every 2 ms) at 250 km/h without a
hidden effect: the RMS difference of each strip's contact force from the full line at a
quarter of its verified unfiltered step, for the full line at that step and the reduced
line at several cut-offs and steps (docs/fe_modal.md, line tests). The cut-off of a row is
set by replacing ``fe_modal.cutoff_hz`` for that run; "rule" is the kind's own
(``band_hz``: the record's Nyquist band). Beside it, each strip's white-noise level of the
synthetic records (0.3 % of its range) and each run's CPU seconds.

    python benchmarks/fe_modal_line_record.py
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import time
from pathlib import Path
from unittest import mock

from panto_doe.doe.executors.sandbox import SINGLE_THREADED_BLAS  # imports no numpy

for _name, _value in SINGLE_THREADED_BLAS.items():
    os.environ.setdefault(_name, _value)  # one BLAS thread, as the DOE workers
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))  # the generators

import numpy as np  # noqa: E402
from generators.synthetic import FE_LINE_REDUCED, LINE_CONDITIONS  # noqa: E402

from panto_doe.discrepancy.line_problem import STRIPS  # noqa: E402
from panto_doe.model import RunConditions, load_parameter_set, simulate  # noqa: E402
from panto_doe.model.catenary import fe_modal  # noqa: E402

SPEED_KMH = 250.0
OUTPUT_PERIOD_S = 0.002  # the synthetic records' sampling
#: (label, catenary kind, step [s] or None for the verified one, cut-off [Hz] or None: rule)
ROWS = (
    ("full, verified unfiltered step", "fe", None, None),
    ("reduced, every mode", "fe_modal", None, math.inf),
    ("reduced, rule (Nyquist band)", "fe_modal", None, None),
    ("reduced, 300 Hz", "fe_modal", None, 300.0),
    ("reduced, 150 Hz", "fe_modal", None, 150.0),
    ("reduced, the 0-20 Hz band's cut-off", "fe_modal", None, -20.0),
    ("reduced, every mode, half step", "fe_modal", 2.5e-4, math.inf),
    ("reduced, rule, 1e-3 s", "fe_modal", 1e-3, None),
)


def _run(kind: str, rc: RunConditions, cutoff_hz: float | None) -> tuple[dict, float]:
    params = load_parameter_set(FE_LINE_REDUCED.parameter_set).with_catenary_kind(kind)
    rule = fe_modal.cutoff_hz
    if cutoff_hz is None:
        chosen = rule
    elif cutoff_hz < 0:  # the filtered band's rule at that band
        chosen = lambda cp, v, band: rule(cp, v, -cutoff_hz)  # noqa: E731
    else:
        chosen = lambda cp, v, band: cutoff_hz  # noqa: E731
    c0 = time.process_time()
    with mock.patch.object(fe_modal, "cutoff_hz", chosen):
        columns = simulate(params, rc).columns
    return columns, time.process_time() - c0


def main() -> None:
    rc = RunConditions(
        speed_kmh=SPEED_KMH,
        n_spans=FE_LINE_REDUCED.n_spans,
        eval_spans=tuple(LINE_CONDITIONS["eval_spans"]),
        output_period_s=OUTPUT_PERIOD_S,
        lowpass_hz=0.0,
    )
    step = rc.resolved("fe").time_step_s
    reference, _ = _run("fe", dataclasses.replace(rc, time_step_s=step / 4), None)
    x = reference["position_m"]
    span = load_parameter_set(FE_LINE_REDUCED.parameter_set).catenary.span_length_m
    window = (x >= rc.eval_spans[0] * span) & (x <= rc.eval_spans[1] * span)
    truth = {s: reference[f"contact_force_{s}_N"][window] for s in STRIPS}
    noise = " / ".join(f"{0.003 * np.ptp(truth[s]):.3f}" for s in STRIPS)
    cp = load_parameter_set(FE_LINE_REDUCED.parameter_set).with_catenary_kind("fe_modal").catenary
    f_hz = fe_modal.modal_line(cp, rc.n_spans, math.inf).omega_rad_per_s / (2 * math.pi)
    band = fe_modal.band_hz(0.0, OUTPUT_PERIOD_S)
    for top in (200.0, *(fe_modal.cutoff_hz(cp, v / 3.6, band) for v in (200.0, 250.0))):
        print(f"modes below {top:.0f} Hz: {(f_hz <= top).sum()} of {f_hz.size}")
    print(f"{SPEED_KMH:g} km/h, against the full line at {step / 4:g} s; noise {noise} N")
    print("| run | step [s] | RMS front / rear [N] | CPU s |")
    print("|---|---|---|---|")
    for label, kind, dt, cutoff in ROWS:
        run = dataclasses.replace(rc, time_step_s=dt) if dt else rc
        columns, cpu = _run(kind, run, cutoff)
        rms = [
            np.sqrt(np.mean((np.interp(x, columns["position_m"], columns[f"contact_force_{s}_N"])
                             [window] - truth[s]) ** 2))
            for s in STRIPS
        ]  # fmt: skip
        used = run.resolved(kind).time_step_s
        print(f"| {label} | {used:g} | {rms[0]:.3f} / {rms[1]:.3f} | {cpu:.1f} |", flush=True)


if __name__ == "__main__":
    main()
