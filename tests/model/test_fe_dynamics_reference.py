"""The Exudyn FE line's dynamics against an independent transient (slow: two runs a speed).

The EN 50318 reference line (10 spans) under a force of constant magnitude moving at 250 and
300 km/h: the contact-wire uplift at the supports and mid-spans of the evaluation window
from the Exudyn FE line (``fe.py``, Hermite beams, consistent masses, generalized-α) and
from ``catenary_dynamics_reference`` (finite differences, lumped masses, explicit central
differences, written without fe.py's code). The force on the Exudyn side: the lumped
pantograph reduced to one 5 g head with no spring or damper, lifted by the set's static
force, so the contact force is the static force less 5 g times the head's acceleration
(checked below: its 0–20 Hz content stays within 1 % of the static force).
"""

from __future__ import annotations

import dataclasses

import catenary_dynamics_reference as cdr
import numpy as np
import pytest

from panto_doe.model import RunConditions, load_parameter_set
from panto_doe.model.assembly import build_model
from panto_doe.model.catenary import fe
from panto_doe.model.filters import lowpass
from panto_doe.model.simulate import end_time_s, run_model

pytestmark = pytest.mark.slow

SET = "en50318_2002_reference"
N_SPANS = 10  # the reference line, as panto-doe en50318
TIME_STEP_S = 2.5e-4  # set explicitly: the step panto-doe en50318 runs with today
HEAD_MASS_KG = 0.005  # 0.05 kg gives the same uplifts to 0.01 mm, with 3x the force ripple
WALL_LIMIT_S = 1800.0  # a guard against a hung solve, not a timing: a run is ~25 CPU-s
FILTER_EDGE_S = 0.25  # ends of the record left out of the force check (filter edges)
FD_DX_M = 0.25  # FD uplifts at 0.5 m differ from these by <= 0.6 %: converged well inside 2 %


def _probes(p) -> tuple[float, ...]:
    """The window's supports and the mid-spans between them [m]."""
    first, last = RunConditions(speed_kmh=250.0, n_spans=N_SPANS).eval_spans
    span = p.catenary.span_length_m
    return tuple(float(span * k) for k in np.arange(first, last + 0.5, 0.5))


def _constant_force_parameters():
    return load_parameter_set(SET).with_overrides(
        {
            "lumped_pantograph.masses_kg": [HEAD_MASS_KG],
            "lumped_pantograph.stiffnesses_N_per_m": [0.0],
            "lumped_pantograph.dampings_Ns_per_m": [0.0],
        }
    )


def _exudyn(speed_kmh: float) -> dict:
    """Largest CW uplift at the probes [m], the contact force and the run's extent."""
    import exudyn as exu

    p = _constant_force_parameters()
    run = RunConditions(
        speed_kmh=speed_kmh,
        n_spans=N_SPANS,
        time_step_s=TIME_STEP_S,
        time_limit_s=WALL_LIMIT_S,
    )
    model = build_model(p, run)
    try:
        mbs = model.mbs
        x = fe.mesh(p.catenary, N_SPANS).x_m
        first = int(mbs.GetSensor(model.sensors["support_0"])["nodeNumber"])
        sensors = []
        for probe in _probes(p):
            i = int(np.argmin(np.abs(x - probe)))
            assert abs(x[i] - probe) < 1e-9  # a mesh node (supports and mid-spans are)
            sensors.append(
                mbs.AddSensor(
                    exu.itemInterface.SensorNode(
                        nodeNumber=first + i,  # the line's nodes are added in mesh order
                        outputVariableType=exu.OutputVariableType.Coordinates,
                        storeInternal=True,
                        writeToFile=False,
                    )
                )
            )
        mbs.Assemble()
        ts = run_model(model)
        uplift = []
        for s in sensors:
            w = mbs.GetSensorStoredData(s)[:, 1 + fe.CW_W]
            uplift.append(np.max(w - w[0]))
        return {
            "uplift_m": np.array(uplift),
            "time_s": ts["time_s"],
            "force_N": ts["contact_force_head_N"],
            "x0_m": model.contacts[0].x0_m,
            "end_s": end_time_s(model),
        }
    finally:
        model.reset()


@pytest.fixture(scope="module", params=[250.0, 300.0], ids=["250kmh", "300kmh"])
def both(request):
    speed = request.param
    ex = _exudyn(speed)
    p = load_parameter_set(SET)
    cat = dataclasses.asdict(p.catenary)
    line = cdr.build_line(cat, N_SPANS, FD_DX_M)
    fd = cdr.moving_force(
        line,
        p.lumped_pantograph.static_force_N,
        speed / 3.6,
        ex["x0_m"],
        ex["end_s"],
        _probes(p),
        cat["rayleigh_mass_coefficient_per_s"],
        cat["rayleigh_stiffness_coefficient_s"],
    )
    return speed, ex, fd


def test_exudyn_force_is_constant_in_the_band_that_moves_the_line(both):
    _, ex, _ = both
    force = load_parameter_set(SET).lumped_pantograph.static_force_N
    band = lowpass(ex["time_s"], ex["force_N"], 20.0)
    # away from the record's two ends, where the zero-phase filter has its edge transients
    # (2.2 % in the last 0.2 s at 300 km/h, measured; the head is then past every probe)
    time_s = ex["time_s"]
    inner = (time_s > FILTER_EDGE_S) & (time_s < time_s[-1] - FILTER_EDGE_S)
    # 1 %: what the comparison below may not blame on the force; measured at 300 km/h:
    # 0.11 % (raw force σ 2.2-3.4 N: the 5 g head on the 50 kN/m contact rings at ~500 Hz)
    assert np.max(np.abs(band[inner] / force - 1)) < 0.01


def test_uplift_at_supports_and_mid_spans_agrees_within_2_percent(both):
    speed, ex, fd = both
    ratio = ex["uplift_m"] / fd.max_uplift_m
    print(
        f"{speed:g} km/h at {fd.probes_m} m: Exudyn {np.round(1e3 * ex['uplift_m'], 2)} mm, "
        f"FD {np.round(1e3 * fd.max_uplift_m, 2)} mm (step {fd.time_step_s:.1e} s), "
        f"ratio {np.round(ratio, 4)}"
    )
    # 2 %: the agreement asked of two formulations of the same line. What it catches,
    # measured on the FD side at 300 km/h: the CW tension 5 % low, the CW clamp masses
    # lost, the steady-arm mass doubled move one probe's uplift by 8.0, 4.7, 7.1 %
    assert np.all(np.abs(ratio - 1) < 0.02)
