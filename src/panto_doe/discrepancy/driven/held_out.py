"""The frozen model on a held-out record (``validate:``): its prediction and its gap."""

from __future__ import annotations

import numpy as np
import pandas as pd

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.driven.filtering import InverseDynamics
from panto_doe.discrepancy.driven.law import position_response
from panto_doe.discrepancy.driven.problem import DrivenSetup
from panto_doe.discrepancy.driven.schema import DrivenExperiment, record_arrays


def predict_record(exp: DrivenExperiment, setup: DrivenSetup, table: pd.DataFrame, values):
    """(time, measured, predicted) of the frozen model on another record, same method."""
    t, u, x, dt = record_arrays(table)
    inv = InverseDynamics(t, u, x, dt, width=setup.window)
    own, chain = measurement.split(values)
    if setup.method == "inverse_dynamics":
        return (
            inv.t,
            inv.y,
            measurement.apply_chain(chain, inv.t, inv.predict(own), np.zeros(inv.t.size, int)),
        )
    span = (float(np.min(x)), float(np.max(x)))
    pred = position_response(
        {**own, "force_bias_N": 0.0, "force_drift_N": 0.0},
        u - own.get("force_bias_N", 0.0),
        dt,
        inv.Lx[0],
        inv.Lv[0],
        setup.substeps,
        span,
        setup.v_reg,
        setup.smoothing,
        setup.interpolation,
    )
    return t, x, measurement.apply_chain(chain, t, pred, np.zeros(t.size, int))


def gap_of(measured: np.ndarray, predicted: np.ndarray, sigma: float) -> dict[str, float]:
    """Gap of a prediction: noise-removed and raw NRMSE, RMS error (record units)."""
    r = measured - predicted
    rng = max(float(np.ptp(measured)), 1e-300)
    rms = float(np.sqrt(np.mean(r**2)))
    return {
        "nrmse": float(np.sqrt(max(rms**2 - sigma**2, 0.0)) / rng),
        "nrmse_raw": rms / rng,
        "rms": rms,
        "rms_noise_removed": float(np.sqrt(max(rms**2 - sigma**2, 0.0))),
    }
