"""Convergence and discrimination of the FE catenary at 300 km/h (slow).

The EN 50318 reference set on its 10-span line at 300 km/h (evaluation window: the two
middle spans, σ of the 0–20 Hz filtered total contact force, the FE kind's default):

- convergence: halving ``catenary.element_length_m`` and, separately, ``run.time_step_s``
  each change σ by < 2 % and the actual maximum by < 3 %;
- discrimination: −10 % contact-wire tension moves σ or the support uplift by more than
  those tolerances (so the convergence tolerances are small against a real change).

The base run is shared (module-scoped cache). ``pytest -s`` prints the numbers.
"""

from __future__ import annotations

import time

import pytest

from panto_doe.model import RunConditions, load_parameter_set, simulate

PARAMS = load_parameter_set("en50318_2002_reference")
RUN = RunConditions.from_dict({"speed_kmh": 300.0, "n_spans": 10}).resolved("fe")  # middle spans
SIGMA_TOL = 0.02  # the convergence tolerance on σ (0–20 Hz)
MAX_TOL = 0.03  # the convergence tolerance on the actual maximum

pytestmark = pytest.mark.slow


def _run(params, run, label):
    start = time.perf_counter()
    m = simulate(params, run).metrics
    wall = time.perf_counter() - start
    out = {
        "std_N": m["total"]["std_N"],
        "max_N": m["total"]["max_N"],
        "uplift_mm": m["uplift_at_support_max_mm"],
        "loss_share": m["total"]["loss_share"],
    }
    print(
        f"\n{label}: sigma {out['std_N']:.3f} N, max {out['max_N']:.2f} N, "
        f"uplift {out['uplift_mm']:.2f} mm, loss {out['loss_share']:.3f} (wall {wall:.1f} s)"
    )
    return out


@pytest.fixture(scope="module")
def base():
    h, le = RUN.time_step_s, PARAMS.catenary.element_length_m
    return _run(PARAMS, RUN, f"base (element {le} m, step {h} s)")


def _change(new, old, key):
    return new[key] / old[key] - 1.0


def _report(label, new, old):
    print(
        f"{label}: sigma {100 * _change(new, old, 'std_N'):+.3f} %, "
        f"max {100 * _change(new, old, 'max_N'):+.3f} %, "
        f"uplift {100 * _change(new, old, 'uplift_mm'):+.3f} %"
    )


def test_halving_the_element_length_changes_sigma_and_max_little(base):
    le = PARAMS.catenary.element_length_m
    fine = _run(
        PARAMS.with_overrides({"catenary.element_length_m": le / 2}), RUN, f"element {le / 2} m"
    )
    _report("element length halved", fine, base)
    assert abs(_change(fine, base, "std_N")) < SIGMA_TOL
    assert abs(_change(fine, base, "max_N")) < MAX_TOL


def test_halving_the_time_step_changes_sigma_and_max_little(base):
    h = RUN.time_step_s
    fine = _run(
        PARAMS,
        RunConditions.from_dict({**RUN.to_dict(), "time_step_s": h / 2}),
        f"step {h / 2} s",
    )
    _report("time step halved", fine, base)
    assert abs(_change(fine, base, "std_N")) < SIGMA_TOL
    assert abs(_change(fine, base, "max_N")) < MAX_TOL


def test_ten_percent_less_contact_wire_tension_is_discriminated(base):
    t = PARAMS.catenary.contact_wire_tension_N
    low = _run(
        PARAMS.with_overrides({"catenary.contact_wire_tension_N": 0.9 * t}),
        RUN,
        f"contact-wire tension {0.9 * t:.0f} N",
    )
    _report("tension -10 %", low, base)
    # larger than the convergence tolerances: the model resolves a real design change
    assert (
        abs(_change(low, base, "std_N")) > SIGMA_TOL
        or abs(_change(low, base, "uplift_mm")) > SIGMA_TOL
    )
