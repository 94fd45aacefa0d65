"""(d) One force law, three backends: Python, numpy and Exudyn symbolic give the same forces."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.forces import (
    NUMPY_MATH,
    PYTHON_MATH,
    contact_force,
    frame_force,
    suspension_force,
    symbolic_math,
)

PARAMS = load_parameter_set("larsson_drugge_table1")
# every optional term switched on, so no branch of the law goes untested
HS = dataclasses.replace(
    PARAMS.head_suspension, progressive_stiffness_N_per_m3=2.0e5, quadratic_damping_Ns2_per_m2=30.0
)
FRAME = dataclasses.replace(PARAMS.frame, friction_N=2.0)
Z = np.linspace(-0.002, 0.05, 41)
ZDOT = np.linspace(-0.3, 0.3, 13)


def _symbolic_value(expression_of_real) -> float:
    return float(expression_of_real.Evaluate())


def test_numpy_equals_python_on_a_grid():
    zz, vv = np.meshgrid(Z, ZDOT)
    vector = suspension_force(NUMPY_MATH, zz, vv, HS)
    scalar = np.vectorize(lambda z, v: suspension_force(PYTHON_MATH, z, v, HS))(zz, vv)
    np.testing.assert_allclose(vector, scalar, rtol=1e-13, atol=1e-12)


def test_symbolic_equals_python_on_a_grid():
    import exudyn as exu

    sym = symbolic_math()
    for z in Z[::4]:
        for v in ZDOT[::3]:
            expected = suspension_force(PYTHON_MATH, z, v, HS)
            got = _symbolic_value(
                suspension_force(sym, exu.symbolic.Real(z), exu.symbolic.Real(v), HS)
            )
            assert got == pytest.approx(expected, rel=1e-12, abs=1e-9)
            fr = frame_force(PYTHON_MATH, v, FRAME)
            assert _symbolic_value(frame_force(sym, exu.symbolic.Real(v), FRAME)) == pytest.approx(
                fr, rel=1e-12, abs=1e-12
            )
    for pen in (-1e-3, 0.0, 1e-5, 3e-5, 1e-3):
        expected = contact_force(PYTHON_MATH, pen, PARAMS.catenary)
        got = _symbolic_value(contact_force(sym, exu.symbolic.Real(pen), PARAMS.catenary))
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_suspension_law_matches_seed_piecewise_linear_law():
    hs = PARAMS.head_suspension
    e = hs.end_stop_smoothing_m
    z = np.array(
        [0.002, 0.01, hs.end_stop_distance_m - 2 * e, hs.end_stop_distance_m + 2 * e, 0.045]
    )
    static = suspension_force(NUMPY_MATH, z, np.zeros_like(z), hs)
    kink = np.maximum(z - hs.end_stop_distance_m, 0.0)
    seed = (
        hs.preload_N
        + hs.stiffness_N_per_m * z
        + (hs.end_stop_stiffness_N_per_m - hs.stiffness_N_per_m) * kink
    )
    # outside the ±e rounding the smoothed law equals the paper's P + K z | K_B beyond S exactly
    np.testing.assert_allclose(static, seed, rtol=1e-12)
    # friction: far from zero velocity tanh saturates to ±F
    fast = suspension_force(NUMPY_MATH, 0.01, np.array([-0.1, 0.1]), hs) - suspension_force(
        NUMPY_MATH, 0.01, 0.0, hs
    )
    np.testing.assert_allclose(
        fast, np.array([-1, 1]) * (hs.viscous_damping_Ns_per_m * 0.1 + hs.friction_N), rtol=1e-9
    )
    # top stop: zero force above z=0 is impossible, the stop pushes back hard
    assert suspension_force(PYTHON_MATH, -0.002, 0.0, hs) < -50.0
    assert suspension_force(PYTHON_MATH, 0.0, 0.0, hs) == pytest.approx(hs.preload_N)


def test_python_and_symbolic_user_functions_give_the_same_run():
    run = dict(speed_kmh=250.0, n_spans=3, eval_spans=(1, 3))
    params = PARAMS.with_overrides({"head_suspension.friction_N": 1.0, "frame.friction_N": 0.5})
    py = simulate(params, RunConditions(force_backend="python", **run))
    sy = simulate(params, RunConditions(force_backend="symbolic", **run))
    for column in ("contact_force_front_N", "contact_force_rear_N", "travel_front_left_m"):
        # the same law in double precision either way; 1e-9 N leaves room for FMA rounding
        np.testing.assert_allclose(py.timeseries[column], sy.timeseries[column], rtol=0, atol=1e-9)
